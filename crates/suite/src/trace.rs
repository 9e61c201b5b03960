//! What a run leaves for the figures, written without the domain's types:
//! the rollouts of every planner call and the refinement tree of the first
//! root task, so that the CLI draws the heatmap and the tree of any
//! benchmark domain the same way.

use crate::RunResult;
use opmodel::{labelled, refinement_tree, Domain, LabelTree};
use rae::RunReport;

/// A run's measures and what its figures are drawn from.
#[derive(Clone, Debug)]
pub struct RunTrace {
    /// The reference's measures of the run.
    pub result: RunResult,
    /// Every planner call that ran rollouts, with those it recorded (none
    /// unless the planner's settings ask for `record_rollouts`).
    pub calls: Vec<Vec<upom::RolloutRecord>>,
    /// The refinement tree of the first root task that is not an event.
    pub tree: Option<LabelTree>,
}

impl RunTrace {
    /// The trace of `report`, a run of `domain`, whose measures are `result`.
    pub fn new<D: Domain>(domain: &D, report: &RunReport<D>, result: RunResult) -> RunTrace {
        let calls = report.rollout_calls();
        let tree = report
            .roots
            .iter()
            .find(|r| !r.event)
            .map(|r| labelled(domain, &refinement_tree(&r.record)));
        RunTrace { result, calls, tree }
    }
}
