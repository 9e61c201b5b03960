//! The interface between the interpreter and what runs past the record's
//! frontier (the planner's sampler or the actor's dispatcher), and the
//! ways a run can end.

use crate::context::Outcome;
use crate::domain::{Domain, Instance, Label};
use crate::time::{Cost, Seconds};
use serde::{Deserialize, Serialize};
use std::fmt;

/// Why a run was stopped from outside its bodies.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AbortKind {
    /// The planner's depth limit was reached.
    Depth,
    /// Simulated time passed the utility's time limit.
    TimeLimit,
    /// The step budget ran out (a body that loops forever).
    Steps,
    /// The live driver needs the outside world (the actor: a command was
    /// dispatched or a decision needs the planner).
    Stop,
    /// A body did not do what its record says it did.
    Diverged,
}

/// A body that diverged from its record: a domain bug.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Divergence {
    /// The innermost method running when it happened (`<root>` if none).
    pub method: String,
    /// Index of the record entry that was expected.
    pub entry: usize,
    /// What the record holds there.
    pub expected: String,
    /// What the body did instead.
    pub got: String,
    /// The last body that ran before it in the same run (the last attempt
    /// that ended, or else the body that called the diverging one), if
    /// any: the body that diverged is the one that *read* a value, and
    /// hidden state kept by the body before it is often what changed.
    pub previous: Option<String>,
}

impl fmt::Display for Divergence {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "method `{}` diverged from its record at entry {}: expected {}, but the body did {}",
            self.method, self.entry, self.expected, self.got
        )?;
        match &self.previous {
            Some(p) => write!(
                f,
                "; the last body that ran before it was `{p}` (hidden state a body keeps, \
                 written on replay again, is read by the next one)"
            ),
            None => write!(f, "; no other body ran before it in this run"),
        }
    }
}

/// A panic in domain code, caught and attributed.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct DomainPanic {
    /// The method (or `model`, `reward`, ... of a command) that panicked.
    pub method: String,
    /// The panic message.
    pub message: String,
}

/// A command run by a live driver.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Executed {
    /// Whether it succeeded.
    pub ok: bool,
    /// What it cost.
    pub cost: Cost,
    /// Its outcome class.
    pub label: Label,
}

/// What happens past the frontier of the record.
pub trait Live<D: Domain> {
    /// Whether a failed attempt past the frontier is retried with the next
    /// instance (the actor), or its failure propagates at once (the
    /// planner's rollouts, as in the reference).
    fn retries_failures(&self) -> bool;

    /// Time after which the run stops (the planner's η).
    fn time_limit(&self) -> Option<Seconds> {
        None
    }

    /// The cost booked for `command`, which ended (`ok` or not) after
    /// `took` seconds: `took` unless the driver books by another rule (the
    /// planner's rollouts book by the actor's [`crate::CostRule`]).
    fn booked_cost(&self, _domain: &D, _command: &D::Command, _ok: bool, took: Cost) -> Cost {
        took
    }

    /// Choose one of `candidates` (never empty) for `task` in `state`.
    fn choose(
        &mut self,
        task: &D::Task,
        candidates: &[Instance<D>],
        state: &D::State,
    ) -> Result<usize, AbortKind>;

    /// Run `command` on `state`.
    fn command(
        &mut self,
        domain: &D,
        command: &D::Command,
        state: &mut D::State,
    ) -> Result<Executed, AbortKind>;
}

/// How a run ended.
#[derive(Clone, Debug, PartialEq)]
pub enum Ended {
    /// The root task returned.
    Done(Outcome),
    /// The run was stopped from outside.
    Aborted(AbortKind),
}

/// A live driver that stops at the record's frontier: a replay with it uses
/// recorded entries only (validation, the test kit).
pub struct Frontier;

impl<D: Domain> Live<D> for Frontier {
    fn retries_failures(&self) -> bool {
        false
    }

    fn choose(&mut self, _: &D::Task, _: &[Instance<D>], _: &D::State) -> Result<usize, AbortKind> {
        Err(AbortKind::Stop)
    }

    fn command(&mut self, _: &D, _: &D::Command, _: &mut D::State) -> Result<Executed, AbortKind> {
        Err(AbortKind::Stop)
    }
}
