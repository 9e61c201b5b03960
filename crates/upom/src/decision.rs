//! A decision as the planner sees it: a root task, what it did so far, the
//! current state and time. Saveable, so tests and benchmarks can replay a
//! real decision without an actor.

use crate::PlanError;
use opmodel::{Domain, Record, Seconds};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// One decision point: choose an instance for the task at the record's frontier.
#[derive(Serialize, Deserialize)]
#[serde(bound = "")]
pub struct Decision<D: Domain> {
    /// The root task and what it has done so far.
    pub record: opmodel::Record<D>,
    /// The state now.
    pub state: D::State,
    /// Time since the root task started.
    pub time: Seconds,
}

impl<D: Domain> Decision<D> {
    /// The first decision of a fresh root task in `state`.
    pub fn fresh(root: D::Task, state: D::State) -> Decision<D> {
        Decision { record: Record::new(root, state.clone()), state, time: Seconds::ZERO }
    }

    /// Write the decision as JSON.
    pub fn save(&self, path: &Path) -> Result<(), PlanError> {
        let text = serde_json::to_string(self)
            .map_err(|source| PlanError::Json { path: path.display().to_string(), source })?;
        std::fs::write(path, text)
            .map_err(|source| PlanError::Io { path: path.display().to_string(), source })
    }

    /// Read a decision written by [`Decision::save`].
    pub fn load(path: &Path) -> Result<Decision<D>, PlanError> {
        let text = std::fs::read_to_string(path)
            .map_err(|source| PlanError::Io { path: path.display().to_string(), source })?;
        serde_json::from_str(&text)
            .map_err(|source| PlanError::Json { path: path.display().to_string(), source })
    }
}

impl<D: Domain> Clone for Decision<D> {
    fn clone(&self) -> Self {
        Decision { record: self.record.clone(), state: self.state.clone(), time: self.time }
    }
}

impl<D: Domain> std::fmt::Debug for Decision<D> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Decision")
            .field("record", &self.record)
            .field("state", &self.state)
            .field("time", &self.time)
            .finish()
    }
}
