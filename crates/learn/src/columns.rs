//! The dataset's columns: one row per planner decision, built from the
//! rows of each run (see `docs/learning-data.md` for their meaning).

use crate::file::{DataError, Meta};
use arrow_array::builder::{
    BooleanBuilder, FixedSizeListBuilder, Float32Builder, Float64Builder, ListBuilder,
    StringBuilder, UInt16Builder, UInt32Builder, UInt64Builder,
};
use arrow_array::{ArrayRef, RecordBatch};
use opmodel::features::checked;
use opmodel::FeaturePart;
use rae::examples::DecisionRow;
use rae::ChoiceBy;
use std::sync::Arc;

/// The facts of the run a decision came from.
#[derive(Clone, Debug, PartialEq)]
pub struct RunInfo {
    /// The run's index in its plan (scenario x seeds + seed): unique in a
    /// dataset made of the shards of one plan.
    pub run: u64,
    /// The problem's index in the plan (a generated scenario or a file).
    pub problem: u32,
    /// The problem's name (the file's stem, or the generated scenario's).
    pub problem_name: String,
    /// The seed the problem was generated from (0 for a problem file).
    pub problem_seed: u64,
    /// The run's seed.
    pub seed: u64,
    /// The planner's rollouts per decision.
    pub rollouts: u32,
    /// The utility the whole run earned, as the domain's evaluation
    /// measures it (Mobipick: Eq. 1 over the tools truly delivered; a
    /// benchmark domain: the reference's efficiency).
    pub run_utility: f64,
}

/// One run's decisions.
#[derive(Clone, Debug, PartialEq)]
pub struct RunRows {
    /// The run.
    pub info: RunInfo,
    /// Its planner decisions, in order.
    pub rows: Vec<DecisionRow>,
}

fn by_name(by: ChoiceBy) -> &'static str {
    match by {
        ChoiceBy::Planner => "planner",
        ChoiceBy::Fallback => "fallback",
        ChoiceBy::Tie => "tie",
        ChoiceBy::First => "first",
        ChoiceBy::Random => "random",
        ChoiceBy::Policy => "policy",
    }
}

/// An id or count as a column value (ids past u32 are refused, not cut).
fn u32_of(what: &'static str, v: usize) -> Result<u32, DataError> {
    u32::try_from(v).map_err(|_| DataError::TooLarge { what, value: v })
}

/// The record batch of `runs`, every feature vector checked against the
/// schema of `meta`.
pub fn batch(meta: &Meta, runs: &[RunRows]) -> Result<RecordBatch, DataError> {
    let schema = &meta.features;
    let n_context = u32_of("context features", schema.context.len())? as i32;
    let n_candidate = u32_of("candidate features", schema.candidate.len())? as i32;
    let mut run = UInt64Builder::new();
    let mut problem = UInt32Builder::new();
    let mut problem_name = StringBuilder::new();
    let mut problem_seed = UInt64Builder::new();
    let mut seed = UInt64Builder::new();
    let mut rollouts = UInt32Builder::new();
    let mut decision = UInt32Builder::new();
    let mut root = UInt32Builder::new();
    let mut root_task = StringBuilder::new();
    let mut task = StringBuilder::new();
    let mut context = FixedSizeListBuilder::new(Float32Builder::new(), n_context);
    let mut n_candidates = UInt32Builder::new();
    let mut method = ListBuilder::new(UInt16Builder::new());
    let mut instance = ListBuilder::new(StringBuilder::new());
    let mut features =
        ListBuilder::new(FixedSizeListBuilder::new(Float32Builder::new(), n_candidate));
    let mut q = ListBuilder::new(Float64Builder::new());
    let mut visits = ListBuilder::new(UInt32Builder::new());
    let mut chosen = UInt32Builder::new();
    let mut by = StringBuilder::new();
    let mut root_utility = Float64Builder::new();
    let mut root_ok = BooleanBuilder::new();
    let mut run_utility = Float64Builder::new();
    for r in runs {
        for row in &r.rows {
            let at =
                |source| DataError::Features { run: r.info.run, decision: row.decision, source };
            checked(schema, FeaturePart::Context, &row.context).map_err(at)?;
            run.append_value(r.info.run);
            problem.append_value(r.info.problem);
            problem_name.append_value(&r.info.problem_name);
            problem_seed.append_value(r.info.problem_seed);
            seed.append_value(r.info.seed);
            rollouts.append_value(r.info.rollouts);
            decision.append_value(u32_of("decision index", row.decision)?);
            root.append_value(u32_of("root index", row.root)?);
            root_task.append_value(&row.root_task);
            task.append_value(&row.task);
            context.values().append_slice(&row.context);
            context.append(true);
            n_candidates.append_value(u32_of("candidates", row.candidates.len())?);
            for c in &row.candidates {
                checked(schema, FeaturePart::Candidate, &c.features).map_err(at)?;
                method.values().append_value(c.method.0);
                instance.values().append_value(&c.instance);
                features.values().values().append_slice(&c.features);
                features.values().append(true);
                q.values().append_value(c.q);
                visits.values().append_value(c.visits);
            }
            method.append(true);
            instance.append(true);
            features.append(true);
            q.append(true);
            visits.append(true);
            chosen.append_value(u32_of("chosen index", row.chosen)?);
            by.append_value(by_name(row.by));
            root_utility.append_value(row.root_utility);
            root_ok.append_value(row.root_ok);
            run_utility.append_value(r.info.run_utility);
        }
    }
    let columns: Vec<(&str, ArrayRef)> = vec![
        ("run", Arc::new(run.finish())),
        ("problem", Arc::new(problem.finish())),
        ("problem_name", Arc::new(problem_name.finish())),
        ("problem_seed", Arc::new(problem_seed.finish())),
        ("seed", Arc::new(seed.finish())),
        ("rollouts", Arc::new(rollouts.finish())),
        ("decision", Arc::new(decision.finish())),
        ("root", Arc::new(root.finish())),
        ("root_task", Arc::new(root_task.finish())),
        ("task", Arc::new(task.finish())),
        ("context", Arc::new(context.finish())),
        ("n_candidates", Arc::new(n_candidates.finish())),
        ("candidate_method", Arc::new(method.finish())),
        ("candidate_instance", Arc::new(instance.finish())),
        ("candidate_features", Arc::new(features.finish())),
        ("q", Arc::new(q.finish())),
        ("visits", Arc::new(visits.finish())),
        ("chosen", Arc::new(chosen.finish())),
        ("by", Arc::new(by.finish())),
        ("root_utility", Arc::new(root_utility.finish())),
        ("root_ok", Arc::new(root_ok.finish())),
        ("run_utility", Arc::new(run_utility.finish())),
    ];
    let batch = RecordBatch::try_from_iter(columns)?;
    let with_meta = batch.schema().as_ref().clone().with_metadata(meta.arrow_metadata()?);
    Ok(batch.with_schema(Arc::new(with_meta))?)
}
