//! Benchmark support: a real decision from trial 1.1, and the short
//! measurements `rae bench` prints (the full ones are `cargo bench`).

use mobipick::{Mobipick, Scenario, Task};
use opmodel::Utility;
use serde::{Deserialize, Serialize};
use std::time::{Duration, Instant};
use upom::{Decision, PlanError, Settings};

/// Why a benchmark could not be measured.
#[derive(Debug, thiserror::Error)]
pub enum BenchError {
    /// The planner refused the benchmark decision.
    #[error(transparent)]
    Plan(#[from] PlanError),
    /// The large-view run could not be made.
    #[error("the run with 361 x 3 views: {0}")]
    Run(#[from] rae::ActorError),
}

/// The planner input at a run's first `collect_objs_from_table` decision
/// (the first collection decision), replaying everything done before it.
pub fn first_collection_decision(sc: &Scenario, seed: u64) -> Option<Decision<Mobipick>> {
    let opts = crate::RunOptions {
        seed: Some(seed),
        keep_decisions: true,
        ..crate::RunOptions::default()
    };
    let run = crate::run(sc, &opts).ok()?;
    run.report
        .decisions
        .into_iter()
        .find(|d| matches!(d.task, Task::CollectObjsFromTable(_)))
        .and_then(|d| d.input)
}

/// The figures `rae bench --json` prints.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Figures {
    /// Rollouts per second, one thread, at 10,000 rollouts.
    pub rollouts_per_s: f64,
    /// Median wall time of a 100-rollout call, ms.
    pub call_ms_nro100: f64,
    /// Speed-up of 2 workers over 1 at 10,000 rollouts.
    pub parallel_speedup: f64,
    /// Search-tree memory after 100,000 rollouts, MB.
    pub tree_mb_100k: f64,
    /// Tree nodes after 100,000 rollouts.
    pub tree_nodes_100k: usize,
    /// How far a 50 ms deadline call overran or underran, percent.
    pub deadline_error_pct: f64,
    /// Entries in the decision's record (the replayed prefix).
    pub record_entries: usize,
    /// The tree expansion the figures were measured with.
    pub expansion: upom::Expansion,
    /// Wall time of one planner run of the scenario (its own rollouts and
    /// seed) with [`large_view_scenario`]'s 361 x 3 camera views, s.
    #[serde(default)]
    pub large_views_run_s: f64,
    /// One and two workers per call size (medians of interleaved calls).
    #[serde(default)]
    pub workers: Vec<WorkersRow>,
}

/// One call size of the workers table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WorkersRow {
    /// Rollouts per call.
    pub rollouts: u32,
    /// Calls measured with each worker count (interleaved).
    pub calls: u32,
    /// Median wall time of a call with one worker, ms.
    pub one_ms: f64,
    /// Median wall time of a call with two workers, ms.
    pub two_ms: f64,
}

impl WorkersRow {
    /// How much faster two workers are (above 1: faster).
    pub fn speedup(&self) -> f64 {
        self.one_ms / self.two_ms
    }
}

/// Call sizes of the workers table, and how many interleaved calls each.
const WORKER_SIZES: [(u32, u32); 4] = [(10, 400), (100, 200), (1_000, 100), (10_000, 24)];

/// The median of `v` (sorted in place).
fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// One and two workers at each of [`WORKER_SIZES`], interleaved call by
/// call so that both see the same moments of a shared host's load.
pub fn workers_table(
    sc: &Scenario,
    dec: &Decision<Mobipick>,
) -> Result<Vec<WorkersRow>, BenchError> {
    let (d, u) = (sc.domain(), sc.utility());
    let mut rows = Vec::new();
    for (rollouts, calls) in WORKER_SIZES {
        let (mut one, mut two) = (Vec::new(), Vec::new());
        for seed in 0..u64::from(calls) {
            for (workers, times) in [(1, &mut one), (2, &mut two)] {
                let s = Settings { seed, ..settings_of(sc, rollouts, workers) };
                let (t, _) = timed(&d, &u, dec, &s)?;
                times.push(t.as_secs_f64() * 1e3);
            }
        }
        rows.push(WorkersRow {
            rollouts,
            calls,
            one_ms: median(&mut one),
            two_ms: median(&mut two),
        });
    }
    Ok(rows)
}

/// Pan values of [`large_view_scenario`]: every degree, all the way round.
pub const LARGE_PAN_SET: std::ops::RangeInclusive<i16> = -180..=180;

/// `sc` with a large camera view set: 361 pan values ([`LARGE_PAN_SET`])
/// times the three default lift values, 1,083 views per perception, and
/// the paper's methods, which offer every view to each perception (the
/// learning ones offer only those that can show the object where it is
/// believed).
pub fn large_view_scenario(sc: &Scenario) -> Scenario {
    let mut large = sc.clone();
    large.methods = mobipick::Methods::Paper;
    large.perception.pan_set = LARGE_PAN_SET.collect();
    large.perception.lift_set = vec![-95, -85, -75];
    large
}

/// The scenario's planner settings with this budget.
pub fn settings_of(sc: &Scenario, rollouts: u32, workers: usize) -> Settings {
    Settings {
        rollouts: Some(rollouts),
        workers,
        depth: sc.planner.depth,
        exploration: sc.planner.exploration,
        simulate_retries: sc.planner.simulate_retries,
        expansion: sc.planner.expansion,
        ..Settings::default()
    }
}

fn timed(
    d: &Mobipick,
    u: &Utility,
    dec: &Decision<Mobipick>,
    s: &Settings,
) -> Result<(Duration, upom::Answer<Mobipick>), PlanError> {
    let t = Instant::now();
    let a = upom::plan(d, u, dec, s)?;
    Ok((t.elapsed(), a))
}

/// How many 10,000-rollout calls the throughput figures take the best of.
const REPEATS: u64 = 12;

/// The short measurements, on `dec` (well under a minute).
pub fn quick(sc: &Scenario, dec: &Decision<Mobipick>) -> Result<Figures, BenchError> {
    let (d, u) = (sc.domain(), sc.utility());
    let mut calls: Vec<f64> = Vec::new();
    for seed in 0..200 {
        let (t, _) = timed(&d, &u, dec, &Settings { seed, ..settings_of(sc, 100, 1) })?;
        calls.push(t.as_secs_f64() * 1e3);
    }
    let call_ms_nro100 = median(&mut calls);
    // Best of several, one and two workers interleaved so that both see the
    // same moments of a shared host's load.
    let (mut one, mut two) = (f64::INFINITY, f64::INFINITY);
    for seed in 0..REPEATS {
        for (workers, best) in [(1, &mut one), (2, &mut two)] {
            let (t, _) =
                timed(&d, &u, dec, &Settings { seed, ..settings_of(sc, 10_000, workers) })?;
            *best = best.min(t.as_secs_f64());
        }
    }
    let (_, big) = timed(&d, &u, dec, &settings_of(sc, 100_000, 1))?;
    let large = large_view_scenario(sc);
    let t = Instant::now();
    crate::run(&large, &crate::RunOptions::default())?;
    let large_views_run_s = t.elapsed().as_secs_f64();
    let deadline = 0.05;
    let (t, _) = timed(
        &d,
        &u,
        dec,
        &Settings { rollouts: None, deadline_s: Some(deadline), ..settings_of(sc, 1, 1) },
    )?;
    Ok(Figures {
        rollouts_per_s: 10_000.0 / one,
        call_ms_nro100,
        parallel_speedup: one / two,
        tree_mb_100k: big.tree_bytes as f64 / 1e6,
        tree_nodes_100k: big.tree_nodes,
        deadline_error_pct: 100.0 * (t.as_secs_f64() - deadline) / deadline,
        record_entries: dec.record.entries.len(),
        expansion: sc.planner.expansion,
        large_views_run_s,
        workers: workers_table(sc, dec)?,
    })
}
