//! The planner's knobs.

use serde::{Deserialize, Serialize};

/// Most parallel workers a call may use: each is a thread (kept in a pool
/// per worker count for the process's life), and more threads
/// than cores only share them (this bound keeps a typo from asking for
/// thousands).
pub const MAX_WORKERS: usize = 64;

/// Most rollouts a call may be asked for (at about 150,000 rollouts per
/// second and core, some ten minutes); a longer search wants a deadline.
pub const MAX_ROLLOUTS: u32 = 100_000_000;

/// Longest per-call deadline, seconds (an hour).
pub const MAX_DEADLINE_S: f64 = 3600.0;

/// How a planner call searches and when it stops.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Settings {
    /// Rollouts per call (over all workers); `None` runs until the deadline.
    pub rollouts: Option<u32>,
    /// Wall-clock budget per call in seconds; on it the best so far is returned.
    pub deadline_s: Option<f64>,
    /// UCB1 exploration constant C (the reference uses 2, Q not normalised).
    pub exploration: f64,
    /// Depth limit over tasks and commands, counted from the decision point.
    pub depth: u32,
    /// Context calls one rollout may make before it is stopped (runaway bodies).
    pub step_budget: u64,
    /// Whether rollouts retry failed instances like the actor does; the
    /// reference lets the failure propagate (false).
    pub simulate_retries: bool,
    /// Parallel workers (root parallelisation, merged in worker order), on
    /// persistent threads; a call with fewer than
    /// [`crate::MIN_ROLLOUTS_PER_WORKER`] rollouts per worker runs as one
    /// worker, and answers as `workers = 1` would.
    pub workers: usize,
    /// Seed of the call's random generators.
    pub seed: u64,
    /// Keep a record of every rollout in the answer (for logs and figures).
    pub record_rollouts: bool,
    /// Most search-tree nodes per worker (24 bytes each); past it, rollouts
    /// go on off the tree, choosing as at a fresh node and storing nothing.
    pub max_tree_nodes: u32,
    /// Which nodes a rollout adds to the tree.
    pub expansion: Expansion,
    /// What tells a command's sampled outcomes apart in the tree.
    pub outcome_keys: OutcomeKeys,
}

/// What keys a command's children in the search tree.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum OutcomeKeys {
    /// The model's outcome label (the reference): every outcome sampled
    /// under one label shares a node and its statistics, whatever state it
    /// left; two outcomes of different value under one label are merged.
    #[default]
    Label,
    /// The label and the resulting state (a hash of its serialised form):
    /// outcomes that leave different states get nodes of their own. For
    /// models that sample continuous values, whose states rarely repeat,
    /// the tree then grows by a node per such outcome; serialising each
    /// sampled state costs time.
    State,
}

/// Which nodes a rollout adds to the search tree.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Expansion {
    /// Every node the rollout visits (the reference implementation).
    #[default]
    All,
    /// The first new node only (classic MCTS); below it the rollout goes on
    /// off the tree, choosing as at a fresh node and storing nothing.
    One,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            rollouts: Some(100),
            deadline_s: None,
            exploration: 2.0,
            depth: 50,
            step_budget: 100_000,
            simulate_retries: false,
            workers: 1,
            seed: 0,
            record_rollouts: false,
            max_tree_nodes: 4_000_000,
            expansion: Expansion::All,
            outcome_keys: OutcomeKeys::Label,
        }
    }
}

impl Settings {
    /// These settings with `n` rollouts.
    pub fn with_rollouts(mut self, n: u32) -> Self {
        self.rollouts = Some(n);
        self
    }

    /// These settings with seed `seed`.
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// A description of what is wrong with these settings, if anything.
    pub fn problem(&self) -> Option<String> {
        if self.rollouts.is_none() && self.deadline_s.is_none() {
            return Some(
                "neither `rollouts` nor `deadline_s` is set: the call would never end".into(),
            );
        }
        if let Some(n) = self.rollouts {
            if !(1..=MAX_ROLLOUTS).contains(&n) {
                return Some(format!("`rollouts` must be in [1, {MAX_ROLLOUTS}], got {n}"));
            }
        }
        if let Some(d) = self.deadline_s {
            if !(d.is_finite() && d > 0.0 && d <= MAX_DEADLINE_S) {
                return Some(format!(
                    "`deadline_s` must be a number of seconds in (0, {MAX_DEADLINE_S}], got {d}"
                ));
            }
        }
        if !(self.exploration.is_finite() && self.exploration >= 0.0) {
            return Some(format!("`exploration` must be >= 0, got {}", self.exploration));
        }
        if self.depth == 0 {
            return Some("`depth` must be at least 1".into());
        }
        if !(1..=MAX_WORKERS).contains(&self.workers) {
            return Some(format!("`workers` must be in [1, {MAX_WORKERS}], got {}", self.workers));
        }
        if self.step_budget == 0 {
            return Some("`step_budget` must be at least 1".into());
        }
        if self.max_tree_nodes == 0 {
            return Some("`max_tree_nodes` must be at least 1".into());
        }
        None
    }
}
