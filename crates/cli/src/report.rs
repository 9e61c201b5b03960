//! `rae trials --report DIR` and `rae plot`: the Table II reproduction and
//! the paper's figures, written from real runs.

use crate::paper;
use anyhow::{Context, Result};
use figures::heatmap::RowSummary;
use figures::{FrustumFigure, Heatmap, HeatmapOptions, HeatmapRow, TreeFigure, TreeOptions};
use mobipick::Scenario;
use rae_cli::exit::BadInput;
use rae_cli::heatmap_log::{self, RowError};
use simrobot::{TrialResult, TrialRun};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Table II as Markdown, ours beside the paper's.
pub fn table_markdown(results: &[TrialResult]) -> String {
    let mut s = String::from(
        "| trial | description | utility | objects | planning (s) | acting (s) | box | paper utility | paper objects | paper planning (s) | paper acting (s) |\n|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in results {
        let p = paper::row(&r.trial);
        let _ = writeln!(
            s,
            "| {} | {} | {:.2} | {}/{} | {:.3} | {:.0} | {} | {} | {} | {} | {} |",
            r.trial,
            r.name,
            r.utility,
            r.collected,
            r.total,
            r.planning_s,
            r.acting_s,
            if r.box_used { "yes" } else { "no" },
            p.map_or("-".into(), |p| format!("{:.2}", p.utility)),
            p.map_or("-".into(), |p| format!("{}/4", p.collected)),
            p.map_or("-".into(), |p| p.planning_s.map_or("N/A".into(), |x| format!("{x:.2}"))),
            p.map_or("-".into(), |p| format!("{:.0}", p.acting_s)),
        );
    }
    s
}

/// Table II as CSV, ours beside the paper's.
pub fn table_csv(results: &[TrialResult]) -> String {
    let mut s = String::from("trial,utility,actor_utility,collected,total,planning_s,acting_s,box_used,first_table,paper_utility,paper_collected,paper_planning_s,paper_acting_s\n");
    for r in results {
        let p = paper::row(&r.trial);
        let _ = writeln!(
            s,
            "{},{:.4},{:.4},{},{},{:.4},{:.2},{},{},{},{},{},{}",
            r.trial,
            r.utility,
            r.actor_utility,
            r.collected,
            r.total,
            r.planning_s,
            r.acting_s,
            r.box_used,
            r.first_table.clone().unwrap_or_default(),
            p.map_or(String::new(), |p| p.utility.to_string()),
            p.map_or(String::new(), |p| p.collected.to_string()),
            p.and_then(|p| p.planning_s).map_or(String::new(), |x| x.to_string()),
            p.map_or(String::new(), |p| p.acting_s.to_string()),
        );
    }
    s
}

/// The rollout heatmap of several runs (one row each).
pub fn heatmap(runs: &[(String, &TrialRun)]) -> Result<Heatmap> {
    let rows: Vec<HeatmapRow> = runs
        .iter()
        .map(|(label, run)| HeatmapRow::from_report(label.clone(), &run.report))
        .collect();
    Ok(Heatmap::new(&rows, HeatmapOptions::default())?)
}

/// The refinement tree of a run's root task.
pub fn tree(sc: &Scenario, run: &TrialRun) -> Result<TreeFigure> {
    let domain = sc.domain();
    let root = run.report.roots.iter().find(|r| !r.event).context("the run has no root task")?;
    let tree = opmodel::refinement_tree(&root.record);
    let opts = TreeOptions {
        title: Some(format!("Refinement tree of trial {}", sc.trial)),
        ..TreeOptions::default()
    };
    Ok(TreeFigure::new(&domain, &tree, opts)?)
}

/// The two-panel frustum figure for an object of a scenario.
pub fn frustum(sc: &Scenario, object: &str) -> Result<FrustumFigure> {
    Ok(FrustumFigure::paper(sc, object)?)
}

/// Write the Table II reproduction and every figure into `dir`.
pub fn write_report(dir: &Path, runs: &[(Scenario, TrialRun)]) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let results: Vec<TrialResult> = runs.iter().map(|(_, r)| r.result.clone()).collect();
    let mut written = Vec::new();
    let mut put = |name: &str, text: String| -> Result<()> {
        let path = dir.join(name);
        std::fs::write(&path, text).with_context(|| format!("writing {}", path.display()))?;
        written.push(path);
        Ok(())
    };
    put("table2.md", table_markdown(&results))?;
    put("table2.csv", table_csv(&results))?;
    let labelled: Vec<(String, &TrialRun)> =
        runs.iter().map(|(sc, r)| (format!("Trial {} ({})", sc.trial, sc.name), r)).collect();
    let mut figs = Vec::new();
    figs.extend(heatmap(&labelled)?.write_both(&dir.join("heatmap"))?);
    if let Some((sc, run)) = runs.first() {
        let t = tree(sc, run)?;
        put("tree.dot", t.dot())?;
        figs.extend(t.write_both(&dir.join("tree"))?);
        let object = sc
            .layout
            .objects
            .iter()
            .find(|o| o.name == "mustard")
            .or_else(|| sc.layout.objects.first())
            .map(|o| o.name.clone())
            .context("the scenario has no objects")?;
        figs.extend(frustum(sc, &object)?.write_both(&dir.join("frustum"))?);
    }
    written.extend(figs);
    Ok(written)
}

/// The rollout heatmap of runs' JSON-lines logs (`--log`), one row each,
/// read line by line: each planner call's rollouts are clustered as they
/// come, so memory grows with the clusters of one call, not with the log.
pub fn heatmap_from_logs(files: &[PathBuf]) -> Result<Heatmap> {
    let rows = files.iter().map(|f| heatmap_summary_from_log(f)).collect::<Result<Vec<_>>>()?;
    Ok(Heatmap::from_summaries(rows, HeatmapOptions::default())?)
}

/// A log's heatmap row, clustered as it is read (see [`heatmap_from_logs`]).
fn heatmap_summary_from_log(path: &Path) -> Result<RowSummary> {
    let lines = runlog::open_jsonl(path)?;
    match heatmap_log::row_from_lines(lines, path.display().to_string(), &mut |_, _| Ok(())) {
        Ok(row) => Ok(row),
        Err(RowError::NoRollouts) => Err(BadInput(format!(
            "{} holds no rollouts (was it written with --log from a planner run?)",
            path.display()
        ))
        .into()),
        Err(RowError::Log(e)) => Err(anyhow::Error::new(e).context(path.display().to_string())),
    }
}
