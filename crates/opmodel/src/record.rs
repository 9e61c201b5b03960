//! The record of one root task's execution: what its bodies asked and what
//! they were answered, in order. The actor writes it; the planner replays it.

use crate::domain::{Domain, Instance};
use crate::time::{Cost, Seconds};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::sync::Arc;

/// Everything one root task has done so far.
#[derive(Serialize, Deserialize)]
#[serde(bound = "", deny_unknown_fields)]
pub struct Record<D: Domain> {
    /// The root task.
    pub root: D::Task,
    /// The state when the root task started.
    pub start: Arc<D::State>,
    /// The events of its refinement, in execution order.
    pub entries: Vec<Entry<D>>,
}

/// One event of a refinement, as a body's context saw it.
#[derive(Serialize, Deserialize)]
#[serde(bound = "", rename_all = "snake_case")]
pub enum Entry<D: Domain> {
    /// A body (or the actor, for the root) asked for this task.
    Task(D::Task),
    /// An attempt of the current task with this instance began.
    Choose(Instance<D>),
    /// The current attempt's body returned.
    AttemptEnd {
        /// Whether it succeeded.
        ok: bool,
    },
    /// A command ran and ended.
    Command(CommandRecord<D>),
}

/// A command that ran: its outcome and the state and time the body resumed with.
#[derive(Serialize, Deserialize)]
#[serde(bound = "", deny_unknown_fields)]
pub struct CommandRecord<D: Domain> {
    /// The command.
    pub command: D::Command,
    /// Whether it succeeded.
    pub ok: bool,
    /// What it cost.
    pub cost: Cost,
    /// The reward it earned.
    pub reward: f64,
    /// Time since the root task started, when the body resumed: what the
    /// body reads on replay ([`crate::Context::time`]).
    pub time_after: Seconds,
    /// Time since the root task started, when the command ended, if the
    /// body resumed later (the actor was paused, or planned for another
    /// root task first); `None`: at `time_after`. Its reward counts at this
    /// time ([`CommandRecord::ended`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ended_at: Option<Seconds>,
    /// The state the body resumed with.
    pub state_after: Arc<D::State>,
}

impl<D: Domain> CommandRecord<D> {
    /// Time since the root task started, when the command ended: where its
    /// reward is booked.
    pub fn ended(&self) -> Seconds {
        self.ended_at.unwrap_or(self.time_after)
    }
}

impl<D: Domain> Record<D> {
    /// A fresh record for `root`, started in `start`.
    pub fn new(root: D::Task, start: D::State) -> Record<D> {
        Record { root, start: Arc::new(start), entries: Vec::new() }
    }

    /// The commands in the record, in order.
    pub fn commands(&self) -> impl Iterator<Item = &CommandRecord<D>> {
        self.entries.iter().filter_map(|e| match e {
            Entry::Command(c) => Some(c),
            _ => None,
        })
    }
}

impl<D: Domain> Clone for Record<D> {
    fn clone(&self) -> Self {
        Record { root: self.root.clone(), start: self.start.clone(), entries: self.entries.clone() }
    }
}

impl<D: Domain> Clone for Entry<D> {
    fn clone(&self) -> Self {
        match self {
            Entry::Task(t) => Entry::Task(t.clone()),
            Entry::Choose(i) => Entry::Choose(i.clone()),
            Entry::AttemptEnd { ok } => Entry::AttemptEnd { ok: *ok },
            Entry::Command(c) => Entry::Command(c.clone()),
        }
    }
}

impl<D: Domain> Clone for CommandRecord<D> {
    fn clone(&self) -> Self {
        CommandRecord {
            command: self.command.clone(),
            ok: self.ok,
            cost: self.cost,
            reward: self.reward,
            time_after: self.time_after,
            ended_at: self.ended_at,
            state_after: self.state_after.clone(),
        }
    }
}

impl<D: Domain> fmt::Debug for Entry<D> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Entry::Task(t) => write!(f, "task {t:?}"),
            Entry::Choose(i) => write!(f, "choose method #{} {:?}", i.method.0, i.params),
            Entry::AttemptEnd { ok } => write!(f, "attempt ended (ok = {ok})"),
            Entry::Command(c) => write!(f, "command {:?} (ok = {})", c.command, c.ok),
        }
    }
}

impl<D: Domain> fmt::Debug for Record<D> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Record")
            .field("root", &self.root)
            .field("entries", &self.entries)
            .finish_non_exhaustive()
    }
}
