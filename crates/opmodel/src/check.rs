//! Checks of domain data that comes from outside the program (files, logs,
//! a robot's middleware messages) against the domain it is used with, before
//! any of it reaches a body or a command model.
//!
//! A domain says what its own values may be through the `check_*` hooks of
//! [`Domain`] (ids in range, numbers finite and within bounds, facts that
//! agree with each other); this module adds what holds for every domain: an
//! instance's method exists and refines its task, and a [`Record`] is a
//! well-formed refinement whose costs, times and rewards make sense.
//!
//! Errors name the field as a JSON path into the value's serde form
//! (`entries[6].command.state_after.objects[4].on`), so that a reader can
//! point at the place in the file the value came from.

use crate::domain::{Domain, Instance};
use crate::record::{CommandRecord, Entry, Record};
use std::panic::{catch_unwind, AssertUnwindSafe};
use thiserror::Error;

/// Longest cost or time a record may hold, in seconds (about 31 years): a
/// larger one is no robot's, and keeping sums of times far below 2^53 keeps
/// them exact to the microsecond.
pub const MAX_SECONDS: f64 = 1e9;

/// Largest reward (in absolute value) a record may hold.
pub const MAX_REWARD: f64 = 1e12;

/// A value that does not fit its domain: which field, and what is wrong.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
#[error("`{field}`: {message}")]
pub struct Invalid {
    /// The field, as a JSON path into the checked value (`objects[7].on`;
    /// empty for the value itself).
    pub field: String,
    /// What is wrong with it.
    pub message: String,
}

impl Invalid {
    /// A problem with `field`.
    pub fn new(field: impl Into<String>, message: impl Into<String>) -> Invalid {
        Invalid { field: field.into(), message: message.into() }
    }

    /// The same problem seen from a value that holds the checked one at
    /// `prefix`: `objects[7].on` within `state` is `state.objects[7].on`.
    pub fn within(mut self, prefix: &str) -> Invalid {
        self.field = join(prefix, &self.field);
        self
    }
}

/// `prefix` and `field` as one JSON path.
fn join(prefix: &str, field: &str) -> String {
    if prefix.is_empty() {
        field.to_string()
    } else if field.is_empty() {
        prefix.to_string()
    } else if field.starts_with('[') {
        format!("{prefix}{field}")
    } else {
        format!("{prefix}.{field}")
    }
}

/// `v` if it is a finite number within `[lo, hi]`.
pub fn within_range(field: impl Into<String>, v: f64, lo: f64, hi: f64) -> Result<f64, Invalid> {
    if v.is_finite() && (lo..=hi).contains(&v) {
        Ok(v)
    } else {
        Err(Invalid::new(field, format!("must be a number in [{lo}, {hi}], got {v}")))
    }
}

/// `v` if it is a probability (a number in `[0, 1]`).
pub fn probability(field: impl Into<String>, v: f64) -> Result<f64, Invalid> {
    within_range(field, v, 0.0, 1.0)
}

/// Ok if `id` indexes a collection of `len` things called `what` ("tables").
pub fn index(field: impl Into<String>, id: usize, len: usize, what: &str) -> Result<(), Invalid> {
    if id < len {
        return Ok(());
    }
    let range = if len == 0 { String::new() } else { format!(" (0 to {})", len - 1) };
    Err(Invalid::new(field, format!("{id} is out of range: the domain has {len} {what}{range}")))
}

/// Check an instance chosen for `task`: its method exists and refines the
/// task, and the domain accepts its parameters ([`Domain::check_params`]).
pub fn check_instance<D: Domain>(
    domain: &D,
    task: &D::Task,
    instance: &Instance<D>,
) -> Result<(), Invalid> {
    let id = instance.method;
    let Some(method) = domain.method(id) else {
        let n = domain.methods().len();
        return Err(Invalid::new(
            "method",
            format!("no method #{} (the domain has {n} methods, #0 to #{})", id.0, n.max(1) - 1),
        ));
    };
    if !method.refines(task) {
        return Err(Invalid::new(
            "method",
            format!("method #{} `{}` does not refine {task:?}", id.0, method.name()),
        ));
    }
    domain.check_params(task, id, &instance.params).map_err(|e| e.within("params"))
}

/// Check a record against its domain: the root task, the start state, and
/// every entry, in order. Entries must form a refinement (the record starts
/// with its root task; a choice refines the task waiting for an attempt; a
/// sub-task, a command or an attempt's end happens inside a running
/// attempt; nothing follows the root's end); each task, instance, command
/// and state passes the domain's checks; costs and times are finite,
/// non-negative and at most [`MAX_SECONDS`], times never go back, and each
/// reward is the one the domain gives for that command and outcome.
pub fn check_record<D: Domain>(domain: &D, record: &Record<D>) -> Result<(), Invalid> {
    domain.check_task(&record.root).map_err(|e| e.within("root"))?;
    domain.check_state(&record.start).map_err(|e| e.within("start"))?;
    // The open tasks, outermost first, each with whether it waits for an
    // attempt (none yet, or the last failed): as `refinement_tree` reads it.
    let mut open: Vec<(&D::Task, bool)> = Vec::new();
    let mut root_ended = false;
    let mut last_time = 0.0;
    for (i, entry) in record.entries.iter().enumerate() {
        let at = || format!("entries[{i}]");
        if root_ended {
            return Err(Invalid::new(at(), "the record goes on after its root task ended"));
        }
        if i == 0 {
            if !matches!(entry, Entry::Task(t) if *t == record.root) {
                return Err(Invalid::new(
                    at(),
                    format!("a record starts with its root task {:?}", record.root),
                ));
            }
            open.push((&record.root, true));
            continue;
        }
        if !matches!(entry, Entry::Choose(_)) {
            // A sub-task waiting for an attempt that the record moves on
            // from failed: its parent's attempt goes on.
            while open.len() > 1 && open.last().is_some_and(|t| t.1) {
                open.pop();
            }
            if open.last().is_none_or(|t| t.1) {
                return Err(Invalid::new(at(), "no attempt of the root task is running here"));
            }
        }
        match entry {
            Entry::Task(t) => {
                domain.check_task(t).map_err(|e| e.within(&format!("{}.task", at())))?;
                open.push((t, true));
            }
            Entry::Choose(instance) => {
                let Some(top) = open.last_mut().filter(|t| t.1) else {
                    return Err(Invalid::new(
                        at(),
                        "a choice while an attempt is running (a new choice needs a task first)",
                    ));
                };
                check_instance(domain, top.0, instance)
                    .map_err(|e| e.within(&format!("{}.choose", at())))?;
                top.1 = false;
            }
            Entry::AttemptEnd { ok } => {
                if *ok {
                    open.pop();
                    root_ended = open.is_empty();
                } else if let Some(top) = open.last_mut() {
                    top.1 = true;
                }
            }
            Entry::Command(c) => {
                check_command_record(domain, c, last_time)
                    .map_err(|e| e.within(&format!("{}.command", at())))?;
                last_time = c.time_after.0;
            }
        }
    }
    Ok(())
}

/// Check one command of a record, which ended no earlier than `previous`
/// (seconds since the root started).
fn check_command_record<D: Domain>(
    domain: &D,
    c: &CommandRecord<D>,
    previous: f64,
) -> Result<(), Invalid> {
    domain.check_command(&c.command).map_err(|e| e.within("command"))?;
    let cost = within_range("cost", c.cost.0, 0.0, MAX_SECONDS)?;
    let after = within_range("time_after", c.time_after.0, 0.0, MAX_SECONDS)?;
    if after < previous {
        return Err(Invalid::new(
            "time_after",
            format!("{after} s is before the previous command ended ({previous} s)"),
        ));
    }
    if after < cost {
        return Err(Invalid::new(
            "time_after",
            format!("{after} s since the root started, but the command alone took {cost} s"),
        ));
    }
    if let Some(ended) = c.ended_at {
        // The command ended after the body's previous resumption and no
        // later than this one.
        let ended = within_range("ended_at", ended.0, 0.0, MAX_SECONDS)?;
        if ended < previous || ended > after {
            return Err(Invalid::new(
                "ended_at",
                format!("{ended} s is not between the previous resumption ({previous} s) and this one ({after} s)"),
            ));
        }
    }
    domain.check_state(&c.state_after).map_err(|e| e.within("state_after"))?;
    let reward = within_range("reward", c.reward, -MAX_REWARD, MAX_REWARD)?;
    // The actor books the domain's reward for the command in the state it
    // left: a different one was edited in.
    let (command, ok, state) = (&c.command, c.ok, &*c.state_after);
    let expected = catch_unwind(AssertUnwindSafe(|| domain.reward(command, ok, state)))
        .map_err(|_| Invalid::new("reward", "the domain's reward function panicked here"))?;
    if (reward - expected).abs() > 1e-9 * expected.abs().max(1.0) {
        return Err(Invalid::new(
            "reward",
            format!("{reward}, but the domain gives {expected} for this command and outcome"),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::CommandRecord;
    use crate::{Context, Method, MethodId, MethodInstance, Outcome, Rng, Sampled, Seconds};
    use serde::{Deserialize, Serialize};
    use std::sync::Arc;

    #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
    enum T {
        Root,
        Sub(u8),
    }

    /// A toy with three slots: ids are `u8`s below 3, the state a charge in [0, 1].
    struct Toy {
        methods: Vec<Method<Toy>>,
    }

    impl Domain for Toy {
        type State = f64;
        type Task = T;
        type Command = u8;
        type Params = u8;
        type Observation = ();
        fn methods(&self) -> &[Method<Toy>] {
            &self.methods
        }
        fn model(&self, _c: &u8, _s: &mut f64, _rng: &mut Rng) -> Sampled {
            Sampled::success(1.0)
        }
        fn reward(&self, c: &u8, ok: bool, _s: &f64) -> f64 {
            if ok {
                f64::from(*c)
            } else {
                0.0
            }
        }
        fn observe(&self, _s: &mut f64, _o: &()) {}
        fn check_state(&self, s: &f64) -> Result<(), Invalid> {
            probability("", *s).map(|_| ())
        }
        fn check_task(&self, t: &T) -> Result<(), Invalid> {
            match t {
                T::Root => Ok(()),
                T::Sub(k) => index("Sub", usize::from(*k), 3, "slots"),
            }
        }
        fn check_command(&self, c: &u8) -> Result<(), Invalid> {
            index("", usize::from(*c), 3, "slots")
        }
        fn check_params(&self, _t: &T, _m: MethodId, p: &u8) -> Result<(), Invalid> {
            index("", usize::from(*p), 3, "slots")
        }
    }

    fn body(_cx: &mut dyn Context<Toy>, _t: &T, _p: &u8) -> Outcome {
        Ok(())
    }

    fn toy() -> Toy {
        Toy {
            methods: vec![
                Method::new("root", |t| *t == T::Root, body),
                Method::new("sub", |t| matches!(t, T::Sub(_)), body),
            ],
        }
    }

    fn choose(method: u16, params: u8) -> Entry<Toy> {
        Entry::Choose(MethodInstance { method: MethodId(method), params })
    }

    fn command(c: u8, time_after: f64) -> Entry<Toy> {
        Entry::Command(CommandRecord {
            command: c,
            ok: true,
            cost: Seconds(1.0),
            reward: f64::from(c),
            time_after: Seconds(time_after),
            ended_at: None,
            state_after: Arc::new(0.5),
        })
    }

    /// Root, choose root, Sub(1), choose sub, command 2, end sub, end root.
    fn good() -> Record<Toy> {
        let mut r = Record::new(T::Root, 0.5);
        r.entries = vec![
            Entry::Task(T::Root),
            choose(0, 0),
            Entry::Task(T::Sub(1)),
            choose(1, 2),
            command(2, 1.0),
            Entry::AttemptEnd { ok: true },
            Entry::AttemptEnd { ok: true },
        ];
        r
    }

    fn field_of(r: &Record<Toy>) -> String {
        check_record(&toy(), r).expect_err("the record is invalid").field
    }

    #[test]
    fn a_well_formed_record_passes_and_each_broken_part_is_named() {
        let d = toy();
        check_record(&d, &good()).expect("valid");
        check_record(&d, &Record::new(T::Root, 0.0)).expect("an empty record is valid");
        type Edit = fn(&mut Record<Toy>);
        let broken: [(&str, Edit); 13] = [
            ("root.Sub", |r| r.root = T::Sub(9)),
            ("start", |r| r.start = Arc::new(f64::NAN)),
            ("entries[0]", |r| r.entries[0] = Entry::Task(T::Sub(0))),
            ("entries[2].task.Sub", |r| r.entries[2] = Entry::Task(T::Sub(3))),
            ("entries[3].choose.method", |r| r.entries[3] = choose(7, 0)),
            ("entries[3].choose.method", |r| r.entries[3] = choose(0, 0)),
            ("entries[3].choose.params", |r| r.entries[3] = choose(1, 3)),
            ("entries[4].command.command", |r| r.entries[4] = command(5, 1.0)),
            ("entries[4].command.time_after", |r| r.entries[4] = command(2, -1.0)),
            ("entries[4].command.time_after", |r| r.entries[4] = command(2, 0.5)),
            ("entries[4].command.ended_at", |r| {
                if let Entry::Command(c) = &mut r.entries[4] {
                    c.ended_at = Some(c.time_after + Seconds(1.0));
                }
            }),
            ("entries[4].command.reward", |r| {
                if let Entry::Command(c) = &mut r.entries[4] {
                    c.reward = 7.0;
                }
            }),
            ("entries[4].command.state_after", |r| {
                if let Entry::Command(c) = &mut r.entries[4] {
                    c.state_after = Arc::new(2.0);
                }
            }),
        ];
        for (field, edit) in broken {
            let mut r = good();
            edit(&mut r);
            assert_eq!(field_of(&r), field);
        }
    }

    #[test]
    fn the_structure_of_a_refinement_is_checked() {
        let mut r = good();
        r.entries.push(command(1, 2.0));
        assert_eq!(field_of(&r), "entries[7]", "nothing after the root's end");
        let mut r = good();
        r.entries.insert(1, command(1, 1.0));
        assert_eq!(field_of(&r), "entries[1]", "a command needs a running attempt");
        let mut r = good();
        r.entries.insert(4, choose(1, 0));
        assert_eq!(field_of(&r), "entries[4]", "a choice needs a task waiting for one");
        // A failed attempt is retried; a sub-task that found no instance fails
        // and its parent goes on.
        let mut r = good();
        r.entries
            .splice(3..3, [choose(1, 1), Entry::AttemptEnd { ok: false }, Entry::Task(T::Sub(2))]);
        r.entries.insert(6, Entry::Task(T::Sub(1)));
        check_record(&toy(), &r).expect("retries and failed sub-tasks are well formed");
    }

    #[test]
    fn costs_and_times_must_be_finite_and_bounded() {
        for bad in [f64::NAN, f64::INFINITY, -1.0, 1e300] {
            let mut r = good();
            if let Entry::Command(c) = &mut r.entries[4] {
                c.cost = Seconds(bad);
            }
            assert_eq!(field_of(&r), "entries[4].command.cost", "cost {bad}");
        }
    }

    #[test]
    fn fields_join_into_json_paths() {
        assert_eq!(Invalid::new("on", "x").within("objects[7]").field, "objects[7].on");
        assert_eq!(Invalid::new("[2]", "x").within("Move").field, "Move[2]");
        assert_eq!(Invalid::new("", "x").within("state").field, "state");
        assert_eq!(Invalid::new("a", "x").within("").field, "a");
        assert!(index("t", 4, 4, "tables").unwrap_err().message.contains("0 to 3"));
        assert!(within_range("p", 1.5, 0.0, 1.0).is_err());
        assert!(probability("p", f64::NAN).is_err());
    }
}
