//! A run log read for calibration: each ended command with the states
//! around it, handed to the domain for its evidence.

use crate::declare::{Calibrate, Ended, Evidence, Outcome};
use crate::CalibrateError;
use runlog::Event;
use serde::de::DeserializeOwned;
use std::collections::HashMap;
use std::path::Path;

/// The run a log must be of: its header's values.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Expect {
    /// `header.trial`.
    pub trial: String,
    /// `header.name`.
    pub name: String,
    /// `header.domain`.
    pub domain: String,
}

/// What one log gave.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct LogSummary {
    /// Commands that ended.
    pub commands: usize,
    /// Of them, those followed by the state their root resumed with
    /// (the others, cut off by the end of the run, give no evidence).
    pub with_state: usize,
    /// Pieces of evidence the domain made of them.
    pub evidence: usize,
}

/// A command between its dispatch and the state after it.
struct Pending<C, S> {
    command: C,
    before: Option<std::rc::Rc<S>>,
    ended: Option<(Outcome, f64)>,
}

fn decode<T: DeserializeOwned>(
    path: &Path,
    line: usize,
    field: &'static str,
    v: &serde_json::Value,
) -> Result<T, CalibrateError> {
    T::deserialize(v).map_err(|e| CalibrateError::Payload {
        path: path.to_path_buf(),
        line,
        field,
        message: e.to_string(),
    })
}

/// Read the log at `path` (checked line by line against the log schema:
/// a truncated log is refused naming its last line), refuse it unless its
/// header is of `expect`'s run, and add the evidence `domain` makes of
/// each ended command to `out`.
pub fn read_log<D: Calibrate>(
    domain: &D,
    path: &Path,
    expect: &Expect,
    out: &mut Vec<Evidence>,
) -> Result<LogSummary, CalibrateError> {
    let named = |source| CalibrateError::Log { path: path.to_path_buf(), source };
    let reader = runlog::open_jsonl(path).map_err(named)?;
    let mut summary = LogSummary::default();
    // The last state of each root, shared by the commands that start from it.
    let mut last: HashMap<usize, std::rc::Rc<D::State>> = HashMap::new();
    // By command id; and per root, the id of the command that ended and
    // waits for its state.
    let mut pending: HashMap<u64, Pending<D::Command, D::State>> = HashMap::new();
    let mut waiting: HashMap<usize, u64> = HashMap::new();
    let mut found = Vec::new();
    for item in reader {
        let (line, l) = item.map_err(named)?;
        match l.event {
            Event::Run { header, .. } => {
                for (field, found, expected) in [
                    ("trial", &header.trial, &expect.trial),
                    ("name", &header.name, &expect.name),
                    ("domain", &header.domain, &expect.domain),
                ] {
                    if found != expected {
                        return Err(CalibrateError::OtherRun {
                            path: path.to_path_buf(),
                            field,
                            found: found.clone(),
                            expected: expected.clone(),
                        });
                    }
                }
            }
            Event::RootSubmitted { root, state, .. } | Event::EventRoot { root, state, .. } => {
                last.insert(root, std::rc::Rc::new(decode(path, line, "state", &state)?));
            }
            Event::CommandDispatched { id, root, command, .. } => {
                let command = decode(path, line, "command", &command)?;
                pending
                    .insert(id, Pending { command, before: last.get(&root).cloned(), ended: None });
            }
            Event::CommandEnded { id, root, ok, timed_out, dispatched, refused } => {
                let outcome = match (ok, timed_out, refused.is_some()) {
                    (true, ..) => Outcome::Ok,
                    (false, true, _) => Outcome::TimedOut,
                    (false, false, true) => Outcome::Refused,
                    (false, false, false) => Outcome::Failed,
                };
                summary.commands += 1;
                if let Some(p) = pending.get_mut(&id) {
                    p.ended = Some((outcome, l.t - dispatched));
                    waiting.insert(root, id);
                }
            }
            Event::Observation { root, id, state, .. } => {
                let after: std::rc::Rc<D::State> =
                    std::rc::Rc::new(decode(path, line, "state", &state)?);
                let ended = waiting.remove(&root).filter(|w| id.is_none_or(|id| id == *w));
                if let Some(p) = ended.and_then(|w| pending.remove(&w)) {
                    if let (Some(before), Some((outcome, seconds))) = (&p.before, p.ended) {
                        summary.with_state += 1;
                        let e = Ended {
                            command: &p.command,
                            outcome,
                            seconds,
                            before: &**before,
                            after: &*after,
                        };
                        let n = found.len();
                        domain.evidence(&e, &mut found);
                        summary.evidence += found.len() - n;
                    }
                }
                last.insert(root, after);
            }
            _ => {}
        }
    }
    out.extend(found);
    Ok(summary)
}
