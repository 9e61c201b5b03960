//! The runs of `rae learn data`: each run of the plan's share with its
//! planner decisions recorded, collected in plan order beside the rows
//! `rae_eval::run_share` keeps (its threads and sharding are reused).

use crate::mobipick_eval::{self, GeneratedRuns};
use learn::{RunInfo, RunRows};
use opmodel::FeatureSchema;
use rae::examples::DecisionRow;
use rae::{ChoiceBy, RunReport};
use rae_eval::{Arm, EvalError, Plan, Row, RunSpec, Shard};
use std::collections::BTreeMap;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::Mutex;
use std::time::Instant;
use suite::{Suite, SuiteError};

/// One run's dataset rows, its domain's schema, and how many planner
/// decisions its log holds.
pub struct RunData {
    /// The domain's feature schema.
    pub schema: FeatureSchema,
    /// The rows.
    pub rows: RunRows,
    /// The planner decisions of its decision log.
    pub decisions: usize,
}

/// A domain's side: one recorded run.
pub trait DataRunner: Sync {
    /// Run `spec` with its decisions recorded: its data and its eval row.
    fn run(&self, spec: &RunSpec) -> Result<(RunData, Row), EvalError>;
}

/// A run's index in its plan: unique over the shards of one plan.
fn run_index(plan: &Plan, spec: &RunSpec) -> u64 {
    (spec.scenario * plan.seeds + spec.seed_index) as u64
}

/// The planner decisions of a report (the baselines' are not examples).
fn planner_decisions<D: opmodel::Domain>(report: &RunReport<D>) -> usize {
    report
        .decisions
        .iter()
        .filter(|d| matches!(d.by, ChoiceBy::Planner | ChoiceBy::Tie | ChoiceBy::Fallback))
        .count()
}

/// The runs of one share, collected by run index.
pub struct Collect<R> {
    runner: R,
    out: Mutex<BTreeMap<u64, RunData>>,
}

impl<R: DataRunner> Collect<R> {
    /// Collect what `runner` records.
    pub fn new(runner: R) -> Self {
        Collect { runner, out: Mutex::new(BTreeMap::new()) }
    }

    /// Run the share `shard` of `plan` on `jobs` threads; its runs' data
    /// in plan order.
    pub fn run(self, plan: &Plan, shard: Shard, jobs: usize) -> Result<Vec<RunData>, EvalError> {
        let bar = std::io::stderr().is_terminal();
        let started = Instant::now();
        rae_eval::run_share(plan, shard, jobs, &self, &|done, total| {
            if bar {
                let s = started.elapsed().as_secs_f64();
                eprint!("\rrae learn data {shard}: {done}/{total} runs, {s:.0} s");
            }
        })?;
        if bar {
            eprint!("\r{:<79}\r", "");
        }
        let out = self.out.into_inner().unwrap_or_else(|p| p.into_inner());
        Ok(out.into_values().collect())
    }
}

impl<R: DataRunner> rae_eval::Runner for Collect<R> {
    fn run(&self, spec: &RunSpec) -> Result<Row, EvalError> {
        let (data, row) = self.runner.run(spec)?;
        let mut out = self.out.lock().unwrap_or_else(|p| p.into_inner());
        out.insert(data.rows.info.run, data);
        Ok(row)
    }
}

/// Mobipick's generated labs.
pub struct MobipickRuns<'a> {
    /// The share's labs.
    pub runs: &'a GeneratedRuns,
    /// The plan.
    pub plan: &'a Plan,
}

impl DataRunner for MobipickRuns<'_> {
    fn run(&self, spec: &RunSpec) -> Result<(RunData, Row), EvalError> {
        let failed = |message: String| EvalError::Run { what: spec.what(), message };
        let sc = self
            .runs
            .scenario(spec.scenario)
            .ok_or_else(|| failed("its scenario is not of this share".into()))?;
        let opts = simrobot::RunOptions {
            record_examples: true,
            ..mobipick_eval::options(&spec.arm, spec.seed)
        };
        let sc = mobipick_eval::under_arm(sc, &spec.arm);
        let started = Instant::now();
        let run = simrobot::run(&sc, &opts).map_err(|e| failed(e.to_string()))?;
        let row = mobipick_eval::row_of(spec, &run, started.elapsed().as_secs_f64());
        let schema = opmodel::Domain::features(&sc.domain())
            .map(|f| f.schema())
            .ok_or_else(|| failed("Mobipick declares no features".into()))?;
        let rows: Vec<DecisionRow> =
            rae::examples::rows(&run.report).map_err(|e| failed(e.to_string()))?;
        let info = RunInfo {
            run: run_index(self.plan, spec),
            problem: spec.scenario as u32,
            problem_name: format!("generated-{}", spec.scenario),
            problem_seed: spec.scenario_seed,
            seed: spec.seed,
            rollouts: spec.arm.rollouts.unwrap_or(0),
            run_utility: run.result.utility,
        };
        let decisions = planner_decisions(&run.report);
        Ok((RunData { schema, rows: RunRows { info, rows }, decisions }, row))
    }
}

/// A benchmark domain's problem files.
pub struct ProblemRuns<'a> {
    suite: &'static dyn Suite,
    files: &'a [PathBuf],
    texts: &'a [String],
    plan: &'a Plan,
    arm: Arm,
}

impl<'a> ProblemRuns<'a> {
    /// The runs of `plan` over `files` (with their `texts`) under `arm`.
    pub fn new(
        suite: &'static dyn Suite,
        files: &'a [PathBuf],
        texts: &'a [String],
        plan: &'a Plan,
        arm: Arm,
    ) -> Self {
        ProblemRuns { suite, files, texts, plan, arm }
    }
}

impl DataRunner for ProblemRuns<'_> {
    fn run(&self, spec: &RunSpec) -> Result<(RunData, Row), EvalError> {
        let file = &self.files[spec.scenario];
        let origin = file.display().to_string();
        let run_spec = crate::suites::spec_of(&self.arm, spec.seed, &suite::Rules::ours(), None)?;
        let started = Instant::now();
        let r = match self.suite.examples(&self.texts[spec.scenario], &origin, &run_spec) {
            Ok(r) => r,
            Err(SuiteError::Run(m)) => {
                return Err(EvalError::Run {
                    what: format!("{origin} (seed {})", spec.seed),
                    message: m,
                })
            }
            // A file the domain refuses, or a domain without features: bad input.
            Err(e) => return Err(EvalError::Plan(e.to_string())),
        };
        let row = crate::suites::row_of(spec, &r.result, started.elapsed().as_secs_f64());
        let name = file.file_stem().and_then(|s| s.to_str()).unwrap_or("").to_string();
        let info = RunInfo {
            run: run_index(self.plan, spec),
            problem: spec.scenario as u32,
            problem_name: name,
            problem_seed: 0,
            seed: spec.seed,
            rollouts: self.arm.rollouts.unwrap_or(0),
            run_utility: r.result.efficiency,
        };
        let decisions = r.result.decisions;
        Ok((RunData { schema: r.schema, rows: RunRows { info, rows: r.rows }, decisions }, row))
    }
}
