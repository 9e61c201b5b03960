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
//! statistics keyed by tree path (instances at task nodes; at command nodes
//! the outcome's label, or, with [`OutcomeKeys::State`], its label and the
//! state it left, as the reference keys them); a depth limit from the
//! decision point with a per-task heuristic at the cut-off, checked at every
//! step or, with [`DepthCut::TaskEntry`], only on entering a task, as the
//! reference does. [`Settings::ucb`] can instead normalise Q by
//! the range of utilities seen ([`Ucb::Normalised`]), so that the
//! exploration constant needs no tuning to a domain's utility scale.
//!
//! A decision read from a file goes through [`Decision::load_for`] (or
//! [`Decision::parse_for`]): it is parsed (errors give line, column and JSON
//! path) and checked against the domain it will be planned with
//! ([`Decision::validate`]: the domain's `check_*` hooks on every task,
//! instance, command and state, finite times, and a replay of the record),
//! so that no id out of range or impossible value reaches a body.
//!
//! On decisions small enough to enumerate (commands that list their
//! outcomes, [`opmodel::Domain::outcomes`]), [`exact::best`] computes every
//! candidate's exact value by expectation, and [`exact::regret`] how much
//! a planner answer gives away.
//!
//! It must not know about the actor, robots, queues or any concrete domain.

mod decision;
pub mod exact;
mod plan;
mod pool;
mod profile;
mod settings;
mod shared;
mod sim;
mod statehash;
mod tree;

pub use decision::{json_path_at, Decision, MAX_DECISION_BYTES};
pub use plan::{
    plan, plan_with_clock, Answer, Candidate, Clock, RolloutEnd, RolloutRecord, WallClock,
};
pub use pool::{effective_workers, MIN_ROLLOUTS_PER_WORKER};
pub use profile::{profile, TreeProfile};
pub use settings::{
    DepthCut, Expansion, OutcomeKeys, Settings, SharedRoots, Ties, Ucb, MAX_DEADLINE_S,
    MAX_ROLLOUTS, MAX_WORKERS, NORMALISED_EXPLORATION,
};
pub use shared::{Doing, OtherRoot};
pub use sim::{ucb, ucb_normalised};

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
    /// A decision file could not be read.
    #[error("decision file {path}: {cause}")]
    Io {
        /// The file.
        path: String,
        /// The cause (not a `source`: the message holds it already).
        cause: std::io::Error,
    },
    /// A decision file could not be written (a failure of the run, not of
    /// its input).
    #[error("decision file {path}: cannot write it: {cause}")]
    Write {
        /// The file.
        path: String,
        /// The cause (not a `source`: the message holds it already).
        cause: std::io::Error,
    },
    /// A decision could not be written as JSON.
    #[error("decision file {path}: {cause}")]
    Json {
        /// The file.
        path: String,
        /// The cause.
        cause: serde_json::Error,
    },
    /// A decision file is not the JSON of a decision (or not UTF-8 text).
    #[error("decision file {}: {}{message}", at(file, *line, *column), near(field))]
    Parse {
        /// The file.
        file: String,
        /// Line of the problem (1-based; 0 if unknown).
        line: usize,
        /// Column of the problem (1-based; 0 if unknown).
        column: usize,
        /// The JSON path of the value around it (empty: the whole text).
        field: String,
        /// What is wrong.
        message: String,
    },
    /// A decision does not fit the domain it is planned with (an id out of
    /// range, a number that cannot be meant, facts that contradict each other).
    #[error("{}: `{field}`: {message}", match file { Some(f) => format!("decision file {}", at(f, *line, *column)), None => "decision".to_string() })]
    Invalid {
        /// The file, if the decision came from one.
        file: Option<String>,
        /// Line of the field's value in the file (1-based; 0 if unknown).
        line: usize,
        /// Column of the field's value (1-based; 0 if unknown).
        column: usize,
        /// The field, as a JSON path into the decision (`state.objects[7].on`).
        field: String,
        /// What is wrong with it.
        message: String,
    },
}

/// `file:line:column`, as far as known.
fn at(file: &str, line: usize, column: usize) -> String {
    match (line, column) {
        (0, _) => file.to_string(),
        (l, 0) => format!("{file}:{l}"),
        (l, c) => format!("{file}:{l}:{c}"),
    }
}

/// "at `field`: " before a parse error's message, when the place has a path.
fn near(field: &str) -> String {
    if field.is_empty() {
        String::new()
    } else {
        format!("at `{field}`: ")
    }
}

impl PlanError {
    /// Whether the error is the input's fault (an unreadable, malformed or
    /// invalid decision file or decision, or settings that make no sense).
    pub fn is_bad_input(&self) -> bool {
        matches!(
            self,
            PlanError::Settings(_)
                | PlanError::Io { .. }
                | PlanError::Json { .. }
                | PlanError::Parse { .. }
                | PlanError::Invalid { .. }
        )
    }
}
