//! What the summary of an evaluation holds: per pair of arms first, then
//! per arm, and apart the wall-clock figures. Every interval in it is over
//! the generated scenarios (`plan.interval_over`); it is computed in
//! `summarise.rs`.

use crate::plan::{Arm, Mode};
use serde::{Deserialize, Serialize};
use upom::Ucb;

/// What an evaluation found.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// What was run.
    pub plan: PlanInfo,
    /// Every other arm against RAE alone, run for run (first: the paired
    /// differences are what the evaluation is about).
    pub paired: Vec<Paired>,
    /// Normalised UCB against raw UCB at the same budget, run for run (one
    /// entry per normalised arm and raw arm of a budget).
    #[serde(default)]
    pub paired_ucb: Vec<Paired>,
    /// One entry per arm, in arm order.
    pub modes: Vec<ModeSummary>,
    /// Wall-clock figures: they differ from run to run, and between a
    /// sharded and an unsharded evaluation.
    pub timing: Timing,
}

/// The plan behind a summary.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlanInfo {
    /// The master seed.
    pub seed: u64,
    /// Generated scenarios.
    pub scenarios: usize,
    /// Seeds per scenario.
    pub seeds: usize,
    /// Runs in all.
    pub runs: usize,
    /// How `ci95` is computed.
    pub interval: String,
    /// The population every interval is about.
    pub interval_over: IntervalOver,
    /// Scenarios the intervals are over (the `n` of their t intervals).
    pub n_scenarios: usize,
    /// Resamples of `bootstrap95`.
    pub bootstrap_resamples: usize,
}

/// The population an interval is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum IntervalOver {
    /// The generated scenarios: t over the scenarios' seed means, and a
    /// bootstrap that resamples whole scenarios (their seeds are not
    /// independent draws).
    Scenarios,
}

/// One arm over every (scenario, seed) pair.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModeSummary {
    /// `first`, `random`, `upom` or `learned`.
    pub mode: Mode,
    /// Rollouts per decision (none without planning or by deadline).
    pub rollouts: Option<u32>,
    /// Deadline per decision, s (its figures hang on the machine).
    pub deadline_s: Option<f64>,
    /// UPOM's UCB rule, `raw` or `normalised` (none without planning).
    pub ucb: Option<Ucb>,
    /// UPOM's exploration constant, on the rule's scale.
    pub exploration: Option<f64>,
    /// Runs.
    pub runs: usize,
    /// Scenarios its intervals are over.
    pub n_scenarios: usize,
    /// Mean utility.
    pub mean_utility: f64,
    /// Half-width of the 95 % t interval of the mean utility over the
    /// scenarios' seed means.
    pub ci95: Option<f64>,
    /// The t interval's lower end.
    pub ci95_low: Option<f64>,
    /// The t interval's upper end.
    pub ci95_high: Option<f64>,
    /// The seeded cluster bootstrap interval (scenarios resampled) of the
    /// mean utility.
    pub bootstrap95: Option<[f64; 2]>,
    /// The mean of the actor's own view of the utility (what its record
    /// booked; `mean_utility` is the world's).
    #[serde(default)]
    pub mean_actor_utility: f64,
    /// Tools collected over tools there were to collect, all runs pooled.
    pub collected_share: f64,
    /// The cluster bootstrap interval of `collected_share`.
    #[serde(default)]
    pub collected_interval95: Option<[f64; 2]>,
    /// Share of runs whose root task ended in success.
    pub success_ratio: f64,
    /// The cluster bootstrap interval of `success_ratio`.
    pub success_interval95: Option<[f64; 2]>,
    /// Retries per root task.
    pub retry_ratio: f64,
    /// The cluster bootstrap interval of `retry_ratio`.
    pub retry_interval95: Option<[f64; 2]>,
    /// Mean acting time (simulated), s.
    pub mean_acting_s: f64,
    /// Mean decisions between several instances per run.
    pub mean_decisions: f64,
}

/// One arm minus RAE alone on the same scenario and seed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Paired {
    /// The arm's mode.
    pub mode: Mode,
    /// Its rollouts.
    pub rollouts: Option<u32>,
    /// Its deadline, s.
    pub deadline_s: Option<f64>,
    /// Its UCB rule.
    pub ucb: Option<Ucb>,
    /// Its exploration constant.
    pub exploration: Option<f64>,
    /// The mode of the arm it is compared with (`first`, or `upom` at the
    /// same budget under another rule).
    pub versus: Mode,
    /// That arm's UCB rule (none for `first`).
    pub versus_ucb: Option<Ucb>,
    /// That arm's exploration constant.
    pub versus_exploration: Option<f64>,
    /// Pairs.
    pub pairs: usize,
    /// Scenarios its intervals are over.
    pub n_scenarios: usize,
    /// Mean utility difference (this arm minus `versus`).
    pub mean_difference: f64,
    /// Half-width of its 95 % t interval over the scenarios' mean
    /// differences.
    pub ci95: Option<f64>,
    /// The interval's lower end.
    pub ci95_low: Option<f64>,
    /// The interval's upper end.
    pub ci95_high: Option<f64>,
    /// The seeded cluster bootstrap interval (scenarios resampled) of the
    /// difference.
    pub bootstrap95: Option<[f64; 2]>,
    /// Pairs where this arm did better.
    pub better: usize,
    /// Pairs where it did worse.
    pub worse: usize,
    /// Pairs with the same utility.
    pub same: usize,
}

/// The wall-clock figures.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Timing {
    /// The shares the rows came from.
    pub shards: Vec<ShardTiming>,
    /// Per arm.
    pub modes: Vec<ModeTiming>,
}

/// One share as it ran.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ShardTiming {
    /// `K/N`.
    pub shard: String,
    /// Runs in it.
    pub runs: usize,
    /// Threads it ran on.
    pub jobs: usize,
    /// Its wall time, s.
    pub wall_s: f64,
}

/// One arm's wall-clock figures.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModeTiming {
    /// The mode.
    pub mode: Mode,
    /// Its rollouts.
    pub rollouts: Option<u32>,
    /// Its deadline, s.
    pub deadline_s: Option<f64>,
    /// Its UCB rule.
    pub ucb: Option<Ucb>,
    /// Its exploration constant.
    pub exploration: Option<f64>,
    /// Planner wall time per decision, s (none without decisions).
    pub planning_s_per_decision: Option<f64>,
    /// Mean planner wall time per run, s.
    pub planning_s_per_run: f64,
    /// Mean wall time per run, s.
    pub wall_s_per_run: f64,
}

impl Summary {
    /// What must agree between any two evaluations of one plan (sharded
    /// or not, on any machine): everything but the timing and the arms by
    /// deadline, whose results hang on the wall clock.
    pub fn comparable(&self) -> Summary {
        Summary {
            plan: self.plan.clone(),
            modes: self.modes.iter().filter(|m| m.deadline_s.is_none()).cloned().collect(),
            paired: self.paired.iter().filter(|p| p.deadline_s.is_none()).cloned().collect(),
            paired_ucb: self
                .paired_ucb
                .iter()
                .filter(|p| p.deadline_s.is_none())
                .cloned()
                .collect(),
            timing: Timing { shards: Vec::new(), modes: Vec::new() },
        }
    }

    /// The entry of an arm, if it was run.
    pub fn mode(&self, arm: Arm) -> Option<&ModeSummary> {
        self.modes.iter().find(|m| m.arm() == arm)
    }
}

impl ModeSummary {
    /// The arm it summarises.
    pub fn arm(&self) -> Arm {
        Arm {
            mode: self.mode,
            rollouts: self.rollouts,
            deadline_s: self.deadline_s,
            ucb: self.ucb,
            exploration: self.exploration,
        }
    }
}

impl Paired {
    /// The arm compared.
    pub fn arm(&self) -> Arm {
        Arm {
            mode: self.mode,
            rollouts: self.rollouts,
            deadline_s: self.deadline_s,
            ucb: self.ucb,
            exploration: self.exploration,
        }
    }

    /// The arm it is compared with.
    pub fn versus_arm(&self) -> Arm {
        match self.versus {
            Mode::Upom => {
                Arm { ucb: self.versus_ucb, exploration: self.versus_exploration, ..self.arm() }
            }
            Mode::First => Arm::FIRST,
            Mode::Random => Arm::RANDOM,
            Mode::Learned => Arm::LEARNED,
        }
    }
}
