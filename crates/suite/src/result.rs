//! The reference's measures of one run, computed alike for every domain.

use opmodel::{Domain, Entry, Record};
use serde::{Deserialize, Serialize};

/// What one run of a problem gave, in the reference's measures.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunResult {
    /// Root tasks and events the run had.
    pub roots: usize,
    /// Of them, those that succeeded.
    pub succeeded: usize,
    /// Mean over root tasks of their efficiency: 1 / total cost of the
    /// root's commands when it succeeded, 0 when it failed (the reference's
    /// default utility).
    pub efficiency: f64,
    /// Retries over all roots: attempts of a task begun after a failed one.
    pub retries: u64,
    /// Commands the run dispatched.
    pub commands: usize,
    /// Planner calls.
    pub decisions: usize,
    /// Rollouts over all planner calls.
    pub rollouts: u64,
    /// Planner time over all calls, seconds of wall clock.
    pub planning_s: f64,
    /// The run's utility as the actor reported it (the domain's own).
    pub utility: f64,
    /// When the last root task ended, on the simulated clock, s.
    pub acting_s: f64,
}

impl RunResult {
    /// Succeeded roots over all roots (1 for a run without roots).
    pub fn success_ratio(&self) -> f64 {
        if self.roots == 0 {
            1.0
        } else {
            self.succeeded as f64 / self.roots as f64
        }
    }

    /// Retries per root task (the reference's retry ratio).
    pub fn retry_ratio(&self) -> f64 {
        if self.roots == 0 {
            0.0
        } else {
            self.retries as f64 / self.roots as f64
        }
    }
}

/// Retries in one root's record: each attempt of a task that begins right
/// after a failed attempt (Retry choosing another instance, or the same one
/// again while its retries last).
pub fn retries_of<D: Domain>(record: &Record<D>) -> u64 {
    let mut retries = 0;
    let mut after_failure = false;
    for e in &record.entries {
        match e {
            Entry::AttemptEnd { ok } => after_failure = !ok,
            Entry::Choose(_) if after_failure => {
                retries += 1;
                after_failure = false;
            }
            _ => after_failure = false,
        }
    }
    retries
}

/// The reference's measures of a run's report.
pub fn summarise<D: Domain>(report: &rae::RunReport<D>) -> RunResult {
    let roots = report.roots.len();
    let mut succeeded = 0;
    let mut efficiency = 0.0;
    let mut retries = 0;
    for r in &report.roots {
        retries += retries_of(&r.record);
        if matches!(r.outcome, Some(Ok(()))) {
            succeeded += 1;
            let cost: f64 = r.record.commands().map(|c| c.cost.0).sum();
            // A root that succeeded without a command cost nothing: as the
            // reference, count it fully efficient.
            efficiency += if cost > 0.0 { 1.0 / cost } else { 1.0 };
        }
    }
    RunResult {
        roots,
        succeeded,
        efficiency: if roots == 0 { 0.0 } else { efficiency / roots as f64 },
        retries,
        commands: report.commands.len(),
        decisions: report.decisions.len(),
        rollouts: report.decisions.iter().map(|d| d.rollouts as u64).sum(),
        planning_s: report.planning_s(),
        utility: report.utility(),
        acting_s: report.finished_at().0,
    }
}
