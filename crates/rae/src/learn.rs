//! Learning the planner's command models while acting: a [`Learner`] sees
//! every command as it ends and may hand the planner another model of the
//! domain for its next decisions (the same domain type with other
//! estimates); the actor logs what it changed ([`ModelUpdate`]).
//!
//! Only the planner's rollouts use the learned model. The actor's own
//! bodies and its adoption of observations keep the domain it was made
//! with: it re-runs each root task from its record after every command,
//! and a body whose numbers changed under it could take another branch
//! than the one recorded.

use opmodel::{Domain, Seconds};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// How an ended command ended, as a learner sees it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ending {
    /// It succeeded.
    Ok,
    /// It failed.
    Failed,
    /// The actor stopped waiting for it.
    TimedOut,
    /// It never ran (refused by the robot, or without a valid timeout).
    Refused,
}

/// One command that ended, with the states around it.
#[derive(Debug)]
pub struct CommandEnd<'a, D: Domain> {
    /// Its root task (index into the report's roots).
    pub root: usize,
    /// Its index in the report's commands.
    pub index: usize,
    /// The command.
    pub command: &'a D::Command,
    /// How it ended.
    pub ending: Ending,
    /// How long it ran, s (end - dispatch).
    pub seconds: f64,
    /// When it ended (platform time).
    pub at: Seconds,
    /// The state its root last resumed with before it (what the log's
    /// last state line of the root holds when the command goes out).
    pub before: &'a D::State,
    /// The state after it, the robot's observations adopted.
    pub after: &'a D::State,
}

/// One value a learner changed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModelValue {
    /// Its name, as the domain declares it (`grasp_time`, `mustard.success`).
    pub name: String,
    /// Its new value.
    pub value: f64,
    /// Its new spread (σ of the log), for a value the model samples.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spread: Option<f64>,
    /// The evidence behind it, as observations' worth (older ones count
    /// less when the learner forgets).
    pub evidence: f64,
}

/// What a learner changed after one command.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModelUpdate {
    /// The command's root task.
    pub root: usize,
    /// The command (index into the report's commands).
    pub command: usize,
    /// When (platform time).
    pub at: Seconds,
    /// The values that moved.
    pub values: Vec<ModelValue>,
}

/// Learns the planner's model from the commands as they end.
pub trait Learner<D: Domain> {
    /// A command ended: the values this moved (empty: none), or why the
    /// model could not be updated (reported as a planner problem; the
    /// planner keeps the model it had).
    fn ended(&mut self, end: &CommandEnd<'_, D>) -> Result<Vec<ModelValue>, String>;

    /// The model the planner's next decision uses (`None`: the actor's domain).
    fn model(&mut self) -> Option<Arc<D>>;
}
