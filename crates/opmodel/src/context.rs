//! What a method body sees: sub-tasks, commands, state, time.

use crate::domain::Domain;
use crate::time::Seconds;
use serde::{Deserialize, Serialize};
use std::borrow::Cow;
use std::fmt;

/// What a body, a sub-task or a command ends with.
pub type Outcome = Result<(), Fail>;

/// Why something failed.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "kind", content = "why", rename_all = "snake_case")]
pub enum Fail {
    /// A command reported failure (or timed out).
    Command,
    /// No applicable method instance was left for a task.
    NoMethod,
    /// A body gave up, saying why.
    Body(Cow<'static, str>),
    /// Domain code panicked; the panic was caught and reported.
    Panicked,
    /// The run was stopped from outside the body (planner depth cut-off,
    /// deadline, divergence, the actor waiting on the robot). Not a failure
    /// of the body: whatever the body returns after this is ignored.
    Aborted,
}

impl Fail {
    /// A body's own failure, with its reason.
    pub fn because(why: impl Into<Cow<'static, str>>) -> Fail {
        Fail::Body(why.into())
    }

    /// Whether this is a stop from outside rather than a real failure.
    pub fn is_abort(&self) -> bool {
        matches!(self, Fail::Aborted)
    }
}

impl fmt::Display for Fail {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Fail::Command => f.write_str("command failed"),
            Fail::NoMethod => f.write_str("no applicable method instance left"),
            Fail::Body(why) => write!(f, "method gave up: {why}"),
            Fail::Panicked => f.write_str("domain code panicked"),
            Fail::Aborted => f.write_str("run aborted"),
        }
    }
}

impl std::error::Error for Fail {}

/// The interface a method body runs against. The actor's and the planner's
/// implementations answer differently; the body cannot tell which it has.
pub trait Context<D: Domain> {
    /// Perform a sub-task (refined by one of its methods).
    fn task(&mut self, task: D::Task) -> Outcome;
    /// Run a command.
    fn command(&mut self, command: D::Command) -> Outcome;
    /// Read the state variables.
    fn state(&self) -> &D::State;
    /// Assign state variables.
    fn state_mut(&mut self) -> &mut D::State;
    /// Time passed since the root task started.
    fn time(&self) -> Seconds;
    /// The domain (its settings).
    fn domain(&self) -> &D;
}
