//! `rae sweep` and `rae plot heatmap|tree` for the benchmark domains: many
//! seeds of each problem of a folder, summarised with the reference's
//! measures, and the figures drawn from any domain's runs the same way as
//! from Mobipick's.

use crate::suites;
use crate::sweep::{over_seeds, standard_error};
use anyhow::{anyhow, Result};
use figures::{Heatmap, HeatmapOptions, HeatmapRow, RefinementGraph, TreeFigure, TreeOptions};
use rae_cli::exit::BadInput;
use std::path::{Path, PathBuf};
use suite::{RunResult, RunSpec, RunTrace, Suite};

/// A benchmark problem file: its domain's suite and its text.
pub type Found = (&'static dyn Suite, String);

/// The benchmark domain of every file in `files`, or `None` when they are
/// Mobipick scenarios. Mobipick's among others are refused naming the odd
/// file, and so are two benchmark domains unless `mixed` (a heatmap's rows
/// may come from several).
pub fn domain_of_files(files: &[PathBuf], mixed: bool) -> Result<Option<Vec<Found>>> {
    let mut found: Vec<Option<Found>> = Vec::new();
    for f in files {
        found.push(suites::benchmark_file(f)?);
    }
    let name = |x: &Option<Found>| match x {
        None => "mobipick".to_string(),
        Some(_) if mixed => "benchmark".to_string(),
        Some((s, _)) => s.name().to_string(),
    };
    if let Some(k) = found.iter().position(|x| name(x) != name(&found[0])) {
        return Err(BadInput(format!(
            "{}: a {} file among {} files like {} (one domain at a time)",
            files[k].display(),
            name(&found[k]),
            name(&found[0]),
            files[0].display()
        ))
        .into());
    }
    Ok(found.into_iter().collect())
}

/// A benchmark rollout succeeded when its utility is above this.
pub const BENCHMARK_THRESHOLD: f64 = 0.0;

/// The column names of [`line`].
pub fn header() -> String {
    format!(
        "{:<16} {:>6} {:>8} {:>6} {:>10} {:>7} {:>8} {:>9} {:>9} {:>9}",
        "problem",
        "seeds",
        "success",
        "se",
        "efficiency",
        "se",
        "retries",
        "commands",
        "rollouts",
        "plan s"
    )
}

/// Seeds `1..=seeds` of one problem on `jobs` threads, in seed order.
pub fn sweep(
    s: &dyn Suite,
    text: &str,
    path: &Path,
    spec: &RunSpec,
    seeds: u64,
    jobs: usize,
) -> Result<Vec<RunResult>> {
    let origin = path.display().to_string();
    over_seeds(seeds, jobs, |seed| {
        s.run(text, &origin, &RunSpec { seed, ..spec.clone() }).map_err(|e| match e {
            // A file the domain refuses is bad input, as with `rae run`.
            suite::SuiteError::Problem(m) => BadInput(m).into(),
            e => anyhow!("{origin}, seed {seed}: {e}"),
        })
    })
}

/// One summary line: the reference's measures over the seeds (success
/// ratio and efficiency with their standard errors; retries per root task,
/// commands, rollouts and planning seconds per run).
pub fn line(path: &Path, rows: &[RunResult]) -> String {
    let n = rows.len().max(1) as f64;
    let mean = |f: &dyn Fn(&RunResult) -> f64| rows.iter().map(f).sum::<f64>() / n;
    let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("?");
    format!(
        "{:<16} {:>6} {:>8.3} {:>6.3} {:>10.4} {:>7.4} {:>8.2} {:>9.1} {:>9.0} {:>9.3}",
        stem,
        rows.len(),
        mean(&|r| r.success_ratio()),
        standard_error(rows.iter().map(|r| r.success_ratio())),
        mean(&|r| r.efficiency),
        standard_error(rows.iter().map(|r| r.efficiency)),
        mean(&|r| r.retry_ratio()),
        mean(&|r| r.commands as f64),
        mean(&|r| r.rollouts as f64),
        mean(&|r| r.planning_s),
    )
}

/// Runs of benchmark problems with their rollouts recorded (for figures).
pub fn traces(
    files: &[PathBuf],
    found: &[Found],
    spec: &RunSpec,
) -> Result<Vec<(String, RunTrace)>> {
    let mut spec = spec.clone();
    if let rae::Mode::Plan(p) = &mut spec.mode {
        p.record_rollouts = true;
    }
    files
        .iter()
        .zip(found)
        .map(|(f, (s, text))| {
            let origin = f.display().to_string();
            let t = s.trace(text, &origin, &spec).map_err(|e| BadInput(e.to_string()))?;
            let stem = f.file_stem().and_then(|x| x.to_str()).unwrap_or("?");
            Ok((format!("{} {stem}", s.name()), t))
        })
        .collect()
}

/// The rollout heatmap of benchmark runs (one row each).
pub fn heatmap(runs: &[(String, RunTrace)]) -> Result<Heatmap> {
    let rows: Vec<HeatmapRow> =
        runs.iter().map(|(label, t)| HeatmapRow::new(label.clone(), t.calls.clone())).collect();
    if rows.iter().all(|r| r.calls.is_empty()) {
        return Err(BadInput(
            "no planner call ran rollouts in these runs (a heatmap needs --mode planner and a \
             choice between methods)"
                .into(),
        )
        .into());
    }
    // Their utility is an efficiency, 0 for a failed task: any positive
    // rollout succeeded (Mobipick's threshold of 1 would call all failures).
    let opts = HeatmapOptions { threshold: BENCHMARK_THRESHOLD, ..HeatmapOptions::default() };
    Ok(Heatmap::new(&rows, opts)?)
}

/// The refinement tree of a benchmark run's first root task.
pub fn tree(label: &str, run: &RunTrace) -> Result<TreeFigure> {
    let tree = run
        .tree
        .as_ref()
        .ok_or_else(|| BadInput(format!("{label}: the run has no root task (only events)")))?;
    let opts = TreeOptions {
        title: Some(format!("Refinement tree of {label}")),
        ..TreeOptions::default()
    };
    Ok(TreeFigure::from_graph(RefinementGraph::from_labels(tree), opts)?)
}
