//! The memo key of a configuration of the exact search: what its future
//! depends on (see `ExactSettings::memo`).

use super::Pending;
use opmodel::{CommandRecord, Domain, Earned, Entry, Instance, Seconds};
use serde::Serialize;

/// One item of the open-task stack's history.
#[derive(Serialize)]
#[serde(bound = "")]
enum Token<'a, D: Domain> {
    Task(&'a D::Task),
    Choose(&'a Instance<D>),
    End(bool),
    Command(&'a CommandRecord<D>),
    /// A sub-task that succeeded, with the state and time it ended in
    /// (`None`: no command past the decision point yet, so those of the
    /// decision point, which every configuration shares).
    Done(&'a D::Task, Option<&'a D::State>, Option<Seconds>),
}

/// What the pending step asks.
#[derive(Serialize)]
#[serde(bound = "")]
enum Asked<'a, D: Domain> {
    Choice(&'a D::Task, &'a [Instance<D>]),
    Command(&'a D::Command),
}

#[derive(Serialize)]
#[serde(bound = "")]
struct Key<'a, D: Domain> {
    full: bool,
    history: Vec<Token<'a, D>>,
    state: &'a D::State,
    time: u64,
    cost: u64,
    raw: u64,
    decayed: u64,
    asked: Asked<'a, D>,
}

/// The key of the configuration whose entries past the decision point are
/// `tail`, at its pending step in state, time and earnings `now`. With
/// `wrote` (a body wrote the state between steps) every sub-task's history
/// stays in full.
pub(super) fn of<D: Domain>(
    tail: &[Entry<D>],
    wrote: bool,
    now: (&D::State, Seconds, Earned),
    pending: &Pending<D>,
) -> Option<Vec<u8>> {
    let mut history: Vec<Token<'_, D>> = Vec::with_capacity(tail.len());
    // Each task opened past the decision point and still open: where its
    // history begins.
    let mut open: Vec<(usize, &D::Task)> = Vec::new();
    let mut last: Option<&CommandRecord<D>> = None;
    // A failed attempt: its task goes on with another (a `Choose` next) or
    // has failed and closed (anything else next).
    let mut failed = false;
    for e in tail {
        if std::mem::take(&mut failed) && !matches!(e, Entry::Choose(_)) {
            open.pop();
        }
        match e {
            Entry::Task(t) => {
                open.push((history.len(), t));
                history.push(Token::Task(t));
            }
            Entry::Choose(i) => history.push(Token::Choose(i)),
            Entry::Command(c) => {
                last = Some(c);
                history.push(Token::Command(c));
            }
            Entry::AttemptEnd { ok: true } => match open.pop() {
                Some((start, task)) if !wrote => {
                    history.truncate(start);
                    let (state, time) = match last {
                        Some(c) => (Some(&*c.state_after), Some(c.time_after)),
                        None => (None, None),
                    };
                    history.push(Token::Done(task, state, time));
                }
                // Kept in full, or a task opened before the decision point.
                _ => history.push(Token::End(true)),
            },
            Entry::AttemptEnd { ok: false } => {
                failed = true;
                history.push(Token::End(false));
            }
        }
    }
    let asked = match pending {
        Pending::Choice { task, candidates } => Asked::Choice(task, candidates),
        Pending::Command { command, .. } => Asked::Command(command),
    };
    let (state, time, earned) = now;
    let key = Key {
        full: wrote,
        history,
        state,
        time: time.0.to_bits(),
        cost: earned.cost.0.to_bits(),
        raw: earned.raw.to_bits(),
        decayed: earned.decayed.to_bits(),
        asked,
    };
    // Domain data is serialisable (`opmodel::Data`); should a value fail,
    // the configuration is not shared.
    serde_json::to_vec(&key).ok()
}
