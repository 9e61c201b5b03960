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
    /// UCB1 exploration constant C, on the scale [`Settings::ucb`] puts Q
    /// on: utility units for [`Ucb::Raw`] (the reference uses 2), the
    /// search's utility range for [`Ucb::Normalised`] (see
    /// [`Ucb::default_exploration`]).
    pub exploration: f64,
    /// Depth limit over tasks and commands, counted from the decision point;
    /// where it may cut a rollout is [`Settings::depth_cut`].
    pub depth: u32,
    /// Where the depth limit cuts: at any step past it, or only on
    /// entering a task (the reference).
    pub depth_cut: DepthCut,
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
    /// How Q enters UCB1 at a task node: as it is, or scaled by the utility
    /// range seen.
    pub ucb: Ucb,
    /// How a rollout books a command's cost ("measured": the model's sampled
    /// time). The actor sets its own rule here in every call, so that the
    /// rollouts book what the actor reports.
    pub cost: opmodel::CostRule,
    /// Which of equally scored children a rollout's UCB1 pick descends to.
    #[serde(default)]
    pub ties: Ties,
    /// Whether rollouts see the decision's other root tasks
    /// ([`crate::Decision::others`]): their stacks advance beside the
    /// decision's as the actor interleaves them, and a rollout scores the
    /// utility summed over all of them. Off (the default): each root task
    /// is planned as if it were alone.
    #[serde(skip_serializing_if = "SharedRoots::is_off")]
    pub shared_roots: SharedRoots,
}

/// Which other root tasks a planner call's rollouts see.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SharedRoots {
    /// None: each root task is planned as if it were alone.
    #[default]
    Off,
    /// The open ones (started and not ended).
    Open,
    /// The open ones and those submitted to arrive later
    /// (`Actor::submit_at`), from their arrival times.
    Scheduled,
}

impl SharedRoots {
    /// Whether rollouts plan each root alone (so that settings without the
    /// setting serialise as before).
    pub fn is_off(&self) -> bool {
        *self == SharedRoots::Off
    }
}

/// The exploration constant [`Ucb::Normalised`] is meant to be used with:
/// UCB1's own `sqrt(2)` for rewards in [0, 1] (Auer et al. 2002; UCT's
/// `2 C_p` with `C_p = 1/sqrt(2)`).
pub const NORMALISED_EXPLORATION: f64 = std::f64::consts::SQRT_2;

/// How a task node's Q values enter UCB1 `Q_i + C sqrt(ln N / n_i)`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Ucb {
    /// Q as it is, in utility units (the reference): C must be tuned to
    /// each domain's utility scale.
    #[default]
    Raw,
    /// Q mapped into [0, 1] by the lowest and highest rollout utility this
    /// worker's search has seen so far: `(Q - min) / (max - min)`. Any
    /// positive scaling or shift of the utility leaves every choice as it
    /// was, so one C (such as [`NORMALISED_EXPLORATION`]) suits every
    /// domain. While every utility seen is the same, Q carries no
    /// information and the rule explores as UCB1 with C does.
    Normalised,
}

impl Ucb {
    /// The exploration constant this rule is meant to be used with: the
    /// reference's 2 for [`Ucb::Raw`] (tune it to the utility), and
    /// [`NORMALISED_EXPLORATION`] for [`Ucb::Normalised`].
    pub fn default_exploration(self) -> f64 {
        match self {
            Ucb::Raw => 2.0,
            Ucb::Normalised => NORMALISED_EXPLORATION,
        }
    }
}

/// What keys a command's children in the search tree.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum OutcomeKeys {
    /// The model's outcome label alone: every outcome sampled under one
    /// label shares a node and its statistics, whatever state it left; two
    /// outcomes of different value under one label are merged. The
    /// default: on the far-table lab (trial 3.2 mirrored, exploration
    /// planned, `crates/simrobot/tests/far_table.rs`) state keys split each
    /// look into dozens of nodes whose rollouts run on at random, and the
    /// planner ends exploring at once (19.7 against 35.6 over 10 seeds);
    /// elsewhere the two are within each other's intervals
    /// (EVALUATION.md, "Outcome keys and depth").
    #[default]
    Label,
    /// The label and the resulting state (a hash of its serialised form),
    /// as the reference keys them (its UPOM finds a command's child by the
    /// state the command left, `FindAmongChildren(nextState)`): outcomes
    /// that leave different states get nodes of their own. For models that
    /// sample continuous values, whose states rarely repeat, the tree then
    /// grows by a node per such outcome; hashing each sampled state costs
    /// time.
    State,
}

/// Among children whose UCB1 scores are equal, which one a rollout takes.
/// It decides the order in which equally promising instances are explored
/// (and, with a constant C of 0, which is exploited).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Ties {
    /// The first in the method order.
    #[default]
    First,
    /// The last, as the reference's `v >= vmax` comparison does.
    Last,
}

/// Where a rollout past the depth limit is cut. Both count every method
/// choice (a task entered, or entered again to retry) and every command
/// from the decision point; they differ in which steps check the count.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DepthCut {
    /// At the first step past the limit, a choice or a command: a body
    /// that runs many commands is cut in the middle, with the heuristic of
    /// the task whose body it is.
    #[default]
    AnyStep,
    /// Only on entering a task past the limit, as the reference does (its
    /// `do_command` counts the step, only `DoTaskUPOM` checks): commands
    /// past the limit still run, and the cut takes the entered task's
    /// heuristic. A body that never enters a task is never cut.
    TaskEntry,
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
            exploration: Ucb::Raw.default_exploration(),
            depth: 50,
            depth_cut: DepthCut::AnyStep,
            step_budget: 100_000,
            simulate_retries: false,
            workers: 1,
            seed: 0,
            record_rollouts: false,
            max_tree_nodes: 4_000_000,
            expansion: Expansion::All,
            outcome_keys: OutcomeKeys::Label,
            ucb: Ucb::Raw,
            cost: opmodel::CostRule::default(),
            ties: Ties::First,
            shared_roots: SharedRoots::Off,
        }
    }
}

impl Settings {
    /// These settings with `n` rollouts.
    pub fn with_rollouts(mut self, n: u32) -> Self {
        self.rollouts = Some(n);
        self
    }

    /// These settings with UCB rule `ucb` at its own default constant
    /// ([`Ucb::default_exploration`]).
    pub fn with_ucb(mut self, ucb: Ucb) -> Self {
        self.ucb = ucb;
        self.exploration = ucb.default_exploration();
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
        if let Some(problem) = self.cost.problem() {
            return Some(format!("`cost`: {problem}"));
        }
        None
    }
}
