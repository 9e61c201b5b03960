//! # upom: the UCT-like planner for operational models
//!
//! This room is for choosing: given a [`Decision`] (a root task, the record
//! of what it did so far, the current state), [`plan`] runs Monte Carlo
//! rollouts of the domain's own method bodies, replaying the record up to the
//! decision point and simulating from there with the command models, and
//! recommends the method instance with the highest expected utility.
//!
//! Faithful to the reference implementation: untried children first,
//! uniformly at random; then UCB1 `Q + C sqrt(ln N / n)` with C = 2; Q the
//! running mean of whole-rollout utilities at every task node on the path;
//! statistics keyed by tree path (instances at task nodes, outcome labels at
//! command nodes); a depth limit from the decision point with a per-task
//! heuristic at the cut-off.
//!
//! It must not know about the actor, robots, queues or any concrete domain.

mod decision;
mod plan;
mod settings;
mod sim;
mod tree;

pub use decision::Decision;
pub use plan::{plan, Answer, Candidate, RolloutEnd, RolloutRecord};
pub use settings::{Expansion, Settings};
pub use sim::ucb;

use thiserror::Error;

/// Why a planner call could not answer.
#[derive(Debug, Error)]
pub enum PlanError {
    /// The settings make no sense.
    #[error("bad planner settings: {0}")]
    Settings(String),
    /// A body did not follow its record during replay (a domain bug).
    #[error("replay failed: {0}")]
    Diverged(opmodel::Divergence),
    /// The first step past the record is a command, not a choice.
    #[error("not a decision: the first step past the record is a command, not a choice between method instances")]
    NotADecision,
    /// No method instance is applicable at the decision point.
    #[error("no applicable method instance at the decision point")]
    NoCandidates,
    /// A parallel worker failed.
    #[error("planner worker: {0}")]
    Worker(String),
    /// A decision file could not be read or written.
    #[error("decision file {path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// A decision file is not valid JSON for this domain.
    #[error("decision file {path}: {source}")]
    Json {
        /// The file.
        path: String,
        /// The cause.
        source: serde_json::Error,
    },
}

impl PlanError {
    /// Whether the error is the input's fault (an unreadable, malformed or
    /// invalid decision file, or settings that make no sense).
    pub fn is_bad_input(&self) -> bool {
        matches!(self, PlanError::Settings(_) | PlanError::Io { .. } | PlanError::Json { .. })
    }
}
