//! The benchmark decision of the fetch domain: the first decision of
//! `problems/reference/fetch/auto/problem1.toml` (fetch an object of unknown
//! place on a map of 4 locations in a line, the robot with full charge at
//! the first, beside the charger), a fresh root, planned with our rules. The engine's benchmark and profile
//! (`examples/profile_engine.rs`) and the bare loop's
//! (`benches/bare_loop.rs`, `examples/profile_bare.rs`) all take it from here.

use crate::bare::{BareError, BareLoop};
use crate::domain::Fetch;
use crate::problem::{parse, Problem, ProblemError};
use opmodel::{ActingCost, CostRule, Utility};
use std::sync::Arc;
use upom::{Decision, Settings};

/// The problem file's text (compiled in, so the benchmarks need no path).
const PROBLEM: &str = include_str!("../../../../problems/reference/fetch/auto/problem1.toml");

/// Where [`PROBLEM`] comes from.
pub const PROBLEM_ID: &str = "auto/problem1";

/// The benchmark decision with its domain and utility.
pub struct BenchDecision {
    /// The domain (our clock).
    pub domain: Fetch,
    /// The reference's utility: efficiency.
    pub utility: Utility,
    /// The problem's first root task, fresh, in its initial state.
    pub decision: Decision<Fetch>,
}

impl BenchDecision {
    /// The decision of [`PROBLEM_ID`].
    pub fn new() -> Result<BenchDecision, ProblemError> {
        BenchDecision::of(PROBLEM, PROBLEM_ID)
    }

    /// The first decision of another problem (its text, and where it is from).
    pub fn of(text: &str, origin: &str) -> Result<BenchDecision, ProblemError> {
        let problem: Arc<Problem> = Arc::new(parse(text, origin)?);
        let Some(first) = problem.tasks.first() else {
            return Err(ProblemError::Invalid {
                origin: origin.to_string(),
                field: "task".to_string(),
                message: "a decision needs a task".to_string(),
            });
        };
        let decision = Decision::fresh(first.task.clone(), problem.initial.clone());
        Ok(BenchDecision { domain: Fetch::new(problem), utility: Utility::efficiency(), decision })
    }

    /// The planner's settings for `rollouts` on one worker: the defaults
    /// (our rules, `suite::Rules::ours`), costs booked as the fetch actor
    /// books them (the reference's COUNTER table, `ActingCost::Model`).
    pub fn settings(rollouts: u32, seed: u64) -> Settings {
        Settings {
            cost: CostRule { acting: ActingCost::Model, failure: None },
            ..Settings::default().with_rollouts(rollouts).with_seed(seed)
        }
    }

    /// [`BenchDecision::settings`] with a search tree of one node: full
    /// from the start, so every choice is made as at a fresh node, uniformly
    /// at random, and the rollouts are the bare loop's, draw for draw.
    pub fn flat_settings(rollouts: u32, seed: u64) -> Settings {
        Settings { max_tree_nodes: 1, ..BenchDecision::settings(rollouts, seed) }
    }

    /// The bare loop of this decision under `settings`.
    pub fn bare_loop(&self, settings: &Settings) -> Result<BareLoop<'_>, BareError> {
        let d = &self.decision;
        BareLoop::new(&self.domain, &self.utility, &d.record.root, &d.state, d.time, settings)
    }
}
