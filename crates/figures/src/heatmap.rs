//! The rollout heatmap of the paper's section V: one row per trial, one
//! column per planner call, each column a stacked bar of rollout clusters
//! (identical paths), bar height by how often the cluster was simulated,
//! colour by outcome (red failure, green success, i.e. utility above a
//! threshold; shade by utility), and a red dot for the number of clusters
//! of each call.
//!
//! The input is domain-free: rows of planner calls, each a list of
//! [`RolloutRecord`]s.

use crate::error::FigureError;
use crate::render::{label, lerp, outputs, Draw, Target, FONT};
use opmodel::Domain;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};
use rae::RunReport;
use std::collections::HashMap;
use upom::{RolloutEnd, RolloutRecord};

/// One row of the heatmap: a trial (or run) and its planner calls in order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct HeatmapRow {
    /// The row's name ("1.1 box used").
    pub label: String,
    /// Every planner call's rollouts, in call order.
    pub calls: Vec<Vec<RolloutRecord>>,
}

impl HeatmapRow {
    /// A row from its label and calls.
    pub fn new(label: impl Into<String>, calls: Vec<Vec<RolloutRecord>>) -> HeatmapRow {
        HeatmapRow { label: label.into(), calls }
    }

    /// The planner calls of a run ([`RunReport::rollout_calls`]).
    pub fn from_report<D: Domain>(label: impl Into<String>, report: &RunReport<D>) -> HeatmapRow {
        HeatmapRow { label: label.into(), calls: report.rollout_calls() }
    }
}

/// Rollouts that took the same path (same worker, same signature): a
/// "rollout container" of the paper.
#[derive(Clone, Debug, PartialEq)]
pub struct Cluster {
    /// The worker whose search tree the rollouts ran in.
    pub worker: u32,
    /// The path signature shared by the rollouts.
    pub signature: u64,
    /// The candidate the path chose at the decision point (of its first rollout).
    pub choice: u32,
    /// How many rollouts took this path.
    pub count: u32,
    /// Mean utility of those rollouts.
    pub mean_utility: f64,
    /// Least utility among them.
    pub min_utility: f64,
    /// Greatest utility among them.
    pub max_utility: f64,
    /// How the first of them ended.
    pub end: RolloutEnd,
    /// Index of the first of them in the call's records.
    pub first: usize,
    /// Clusters drawn as this one segment: 1, or more for a bundle of
    /// clusters too small to see apart (see [`CallSummary::new`]); a
    /// bundle's worker, signature, choice, end and first are its first
    /// member's, its count and utilities all its members'.
    pub members: u32,
}

impl Cluster {
    /// Whether the cluster counts as a success: mean utility above `threshold`.
    pub fn success(&self, threshold: f64) -> bool {
        self.mean_utility > threshold
    }
}

/// Group a planner call's rollouts into clusters of identical paths, keyed
/// by (worker, signature). Largest clusters first; equal sizes in the order
/// their first rollout appears.
pub fn clusters(records: &[RolloutRecord]) -> Vec<Cluster> {
    let mut b = ClusterBuilder::default();
    records.iter().for_each(|r| b.push(r));
    b.finish()
}

/// The clusters of one planner call, built one rollout at a time: a call
/// read from a log need not be held (memory grows with its clusters, not
/// its rollouts).
#[derive(Clone, Debug, Default)]
pub struct ClusterBuilder {
    index: HashMap<(u32, u64), usize>,
    out: Vec<Cluster>,
    sums: Vec<f64>,
    seen: usize,
}

impl ClusterBuilder {
    /// Count the call's next rollout.
    pub fn push(&mut self, r: &RolloutRecord) {
        let key = (r.worker, r.signature);
        match self.index.get(&key) {
            Some(&k) => {
                let c = &mut self.out[k];
                c.count += 1;
                c.min_utility = c.min_utility.min(r.utility);
                c.max_utility = c.max_utility.max(r.utility);
                self.sums[k] += r.utility;
            }
            None => {
                self.index.insert(key, self.out.len());
                self.out.push(Cluster {
                    worker: r.worker,
                    signature: r.signature,
                    choice: r.choice,
                    count: 1,
                    mean_utility: r.utility,
                    min_utility: r.utility,
                    max_utility: r.utility,
                    end: r.end,
                    first: self.seen,
                    members: 1,
                });
                self.sums.push(r.utility);
            }
        }
        self.seen += 1;
    }

    /// Rollouts counted so far.
    pub fn rollouts(&self) -> usize {
        self.seen
    }

    /// The clusters: largest first; equal sizes in the order their first
    /// rollout appeared.
    pub fn finish(self) -> Vec<Cluster> {
        let mut out = self.out;
        for (c, s) in out.iter_mut().zip(self.sums) {
            c.mean_utility = s / f64::from(c.count);
        }
        out.sort_by(|a, b| b.count.cmp(&a.count).then(a.first.cmp(&b.first)));
        out
    }
}

/// How the heatmap looks.
#[derive(Clone, Debug, PartialEq)]
pub struct HeatmapOptions {
    /// A cluster is a success when its mean utility is above this (the paper: 1.0).
    pub threshold: f64,
    /// Figure width, pixels (widened when there are many calls).
    pub width: u32,
    /// Height of each row, pixels.
    pub row_height: u32,
    /// A title above the rows.
    pub title: Option<String>,
    /// Draw the legend below the rows.
    pub legend: bool,
}

impl Default for HeatmapOptions {
    fn default() -> Self {
        HeatmapOptions {
            threshold: 1.0,
            width: 1200,
            row_height: 300,
            title: Some("Rollout clusters per planner call".into()),
            legend: true,
        }
    }
}

/// A call's clusters smaller than its rollouts over this are bundled with
/// their neighbours in the stack, up to that size: no segment drawn is
/// smaller than a 4096th of the bar, so a call of 200,000 rollouts that took
/// as many paths is drawn with a few thousand segments, not one per path.
pub const BUNDLE_FRACTION: usize = 4096;

/// One planner call, clustered.
#[derive(Clone, Debug, PartialEq)]
pub struct CallSummary {
    /// Rollouts recorded.
    pub rollouts: usize,
    /// Its clusters (the red dot's height).
    pub distinct: usize,
    /// Its segments, in stacking order (bottom first): best mean utility
    /// first, equal utilities largest first; each a cluster, or a bundle of
    /// small neighbouring ones (see [`Cluster::members`]).
    pub clusters: Vec<Cluster>,
}

impl CallSummary {
    /// A call from its clusters (largest first, as [`clusters`] gives them),
    /// put in stacking order, the smallest bundled (see [`BUNDLE_FRACTION`]).
    pub fn new(mut clusters: Vec<Cluster>) -> CallSummary {
        // Stack by utility, best at the bottom (stable: sizes stay ordered).
        clusters.sort_by(|a, b| b.mean_utility.total_cmp(&a.mean_utility));
        let rollouts: usize = clusters.iter().map(|c| c.count as usize).sum();
        let distinct = clusters.len();
        let small = u32::try_from(rollouts / BUNDLE_FRACTION).unwrap_or(u32::MAX);
        let mut segments: Vec<Cluster> = Vec::new();
        for c in clusters {
            match segments.last_mut() {
                Some(b) if c.count < small && b.count < small => {
                    let n = f64::from(b.count) + f64::from(c.count);
                    b.mean_utility = (b.mean_utility * f64::from(b.count)
                        + c.mean_utility * f64::from(c.count))
                        / n;
                    b.min_utility = b.min_utility.min(c.min_utility);
                    b.max_utility = b.max_utility.max(c.max_utility);
                    b.count += c.count;
                    b.members += c.members;
                }
                _ => segments.push(c),
            }
        }
        CallSummary { rollouts, distinct, clusters: segments }
    }
}

/// One row, clustered.
#[derive(Clone, Debug, PartialEq)]
pub struct RowSummary {
    /// The row's label.
    pub label: String,
    /// Its calls.
    pub calls: Vec<CallSummary>,
}

impl RowSummary {
    /// A row of clustered calls (e.g. read from a log with a
    /// [`ClusterBuilder`] per call).
    pub fn new(label: impl Into<String>, calls: Vec<CallSummary>) -> RowSummary {
        RowSummary { label: label.into(), calls }
    }
}

/// Rectangles the legend draws (one failure swatch and the success gradient).
pub const LEGEND_RECTS: usize = 1 + GRADIENT_STEPS;
/// Circles one cluster-count marker is drawn with (a dark ring under the red dot).
pub const CIRCLES_PER_MARKER: usize = 2;
const GRADIENT_STEPS: usize = 8;

const FAIL: RGBColor = RGBColor(215, 48, 39);
const FAIL_DARK: RGBColor = RGBColor(127, 0, 0);
const OK_LIGHT: RGBColor = RGBColor(161, 217, 155);
const OK_DARK: RGBColor = RGBColor(0, 90, 50);
const DOT: RGBColor = RGBColor(230, 0, 0);

/// A heatmap ready to draw: the rows clustered and checked.
#[derive(Clone, Debug)]
pub struct Heatmap {
    rows: Vec<RowSummary>,
    opts: HeatmapOptions,
    max_utility: f64,
    max_rollouts: usize,
    max_calls: usize,
}

impl Heatmap {
    /// Cluster every call of `rows` and check the input: at least one row, a
    /// finite threshold, finite utilities, sane sizes.
    pub fn new(rows: &[HeatmapRow], opts: HeatmapOptions) -> Result<Heatmap, FigureError> {
        let rows = rows
            .iter()
            .map(|r| {
                let calls = r.calls.iter().map(|c| CallSummary::new(clusters(c))).collect();
                RowSummary::new(r.label.clone(), calls)
            })
            .collect();
        Heatmap::from_summaries(rows, opts)
    }

    /// A heatmap of rows already clustered, checked as [`Heatmap::new`]
    /// checks its rows.
    pub fn from_summaries(
        rows: Vec<RowSummary>,
        opts: HeatmapOptions,
    ) -> Result<Heatmap, FigureError> {
        if rows.is_empty() {
            return Err(FigureError::Empty("a heatmap needs at least one row".into()));
        }
        if !opts.threshold.is_finite() {
            return Err(FigureError::Invalid(format!("threshold {}", opts.threshold)));
        }
        if !(200..=crate::render::MAX_SIDE).contains(&opts.width)
            || !(120..=4000).contains(&opts.row_height)
        {
            return Err(FigureError::Invalid(format!(
                "width {} (200 or more) or row height {} (120 to 4000)",
                opts.width, opts.row_height
            )));
        }
        for row in &rows {
            for (k, call) in row.calls.iter().enumerate() {
                // A non-finite utility makes its cluster's mean non-finite.
                if let Some(c) = call.clusters.iter().find(|c| !c.mean_utility.is_finite()) {
                    return Err(FigureError::Invalid(format!(
                        "row `{}`, call {}: utility {}",
                        row.label,
                        k + 1,
                        c.mean_utility
                    )));
                }
            }
        }
        let all = || rows.iter().flat_map(|r| &r.calls);
        let max_utility = all()
            .flat_map(|c| &c.clusters)
            .map(|c| c.mean_utility)
            .fold(f64::NEG_INFINITY, f64::max);
        let max_rollouts = all().map(|c| c.rollouts).max().unwrap_or(0);
        let max_calls = rows.iter().map(|r| r.calls.len()).max().unwrap_or(0);
        Ok(Heatmap { rows, opts, max_utility, max_rollouts, max_calls })
    }

    /// The clustered rows.
    pub fn rows(&self) -> &[RowSummary] {
        &self.rows
    }

    /// The options.
    pub fn options(&self) -> &HeatmapOptions {
        &self.opts
    }

    /// Bar segments drawn: one per cluster.
    pub fn segments(&self) -> usize {
        self.rows.iter().flat_map(|r| &r.calls).map(|c| c.clusters.len()).sum()
    }

    /// Cluster-count markers drawn: one per call.
    pub fn markers(&self) -> usize {
        self.rows.iter().map(|r| r.calls.len()).sum()
    }

    /// The colour of a cluster: red shades for failures (darker towards the
    /// threshold), green shades for successes (darker for higher utility,
    /// the darkest at the figure's best cluster).
    pub fn colour(&self, c: &Cluster) -> (u8, u8, u8) {
        let thr = self.opts.threshold;
        let u = c.mean_utility;
        let rgb = if c.success(thr) {
            let span = self.max_utility - thr;
            let t = if span > 0.0 { (u - thr) / span } else { 1.0 };
            lerp(OK_LIGHT, OK_DARK, t)
        } else {
            let t = if thr > 0.0 { u / thr } else { 0.0 };
            lerp(FAIL, FAIL_DARK, t)
        };
        (rgb.0, rgb.1, rgb.2)
    }

    fn title_height(&self) -> u32 {
        if self.opts.title.is_some() {
            40
        } else {
            0
        }
    }

    fn legend_height(&self) -> u32 {
        if self.opts.legend {
            60
        } else {
            0
        }
    }

    fn draw_row<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        row: &RowSummary,
        target: Target,
    ) -> Result<(), FigureError> {
        let cols = self.max_calls.max(1);
        let ymax = (self.max_rollouts.max(1) as f64 * 1.08).ceil();
        let rollouts: usize = row.calls.iter().map(|c| c.rollouts).sum();
        let caption =
            format!("{}: {} planner calls, {} rollouts", row.label, row.calls.len(), rollouts);
        let (w, _) = area.dim_in_pixel();
        let centre = (HPos::Center, VPos::Center);
        area.draw(&label(target, caption, (w as i32 / 2, 16), 18.0, BLACK, centre))?;
        let area = area.margin(30, 0, 0, 0);
        let mut chart = ChartBuilder::on(&area)
            .margin(8)
            .margin_right(24)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(0.5f64..(cols as f64 + 0.5), 0f64..ymax)?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(cols.min(25) + 1)
            .x_label_formatter(&|x| {
                if (x - x.round()).abs() < 1e-6 && *x >= 1.0 {
                    format!("{}", x.round() as i64)
                } else {
                    String::new()
                }
            })
            .y_labels(6)
            .y_label_formatter(&|y| format!("{}", y.round() as i64))
            .x_desc("planner call")
            .y_desc("rollouts / clusters")
            .label_style((FONT, 13))
            .axis_desc_style((FONT, 14))
            .max_light_lines(0)
            .bold_line_style(RGBColor(225, 225, 225))
            .draw()?;
        // One pixel of white above each segment at least 4 pixels tall, so
        // large clusters stand apart (single rollouts are too thin for it).
        let (_, plot_h) = chart.plotting_area().dim_in_pixel();
        let px_per_rollout = f64::from(plot_h) / ymax;
        let mut bars = Vec::new();
        for (j, call) in row.calls.iter().enumerate() {
            let x = (j + 1) as f64;
            let mut y = 0.0;
            for c in &call.clusters {
                let top = y + f64::from(c.count);
                let (r, g, b) = self.colour(c);
                let mut rect =
                    Rectangle::new([(x - 0.4, y), (x + 0.4, top)], RGBColor(r, g, b).filled());
                let gap = u32::from(f64::from(c.count) * px_per_rollout >= 4.0);
                rect.set_margin(gap, 0, 0, 0);
                bars.push(rect);
                y = top;
            }
        }
        chart.draw_series(bars)?;
        if row.calls.is_empty() {
            let middle = ((cols as f64 + 1.0) / 2.0, ymax / 2.0);
            let grey = RGBColor(120, 120, 120);
            chart.draw_series([label(target, "no planner calls", middle, 16.0, grey, centre)])?;
        }
        let dots = |r: i32, style: ShapeStyle| {
            row.calls
                .iter()
                .enumerate()
                .map(move |(j, c)| Circle::new(((j + 1) as f64, c.distinct as f64), r, style))
        };
        chart.draw_series(dots(5, BLACK.filled()))?;
        chart.draw_series(dots(4, DOT.filled()))?;
        Ok(())
    }

    fn draw_legend<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        target: Target,
    ) -> Result<(), FigureError> {
        let left = (HPos::Left, VPos::Center);
        let text = |s: String, x: i32, y: i32| label(target, s, (x, y), 14.0, BLACK, left);
        let thr = self.opts.threshold;
        let (y, h) = (22, 16);
        let mut x = 70;
        area.draw(&Rectangle::new([(x, y - h / 2), (x + 24, y + h / 2)], FAIL.filled()))?;
        area.draw(&text(format!("failure: utility ≤ {thr}"), x + 32, y))?;
        x += 250;
        for i in 0..GRADIENT_STEPS {
            let t = i as f64 / (GRADIENT_STEPS - 1) as f64;
            let x0 = x + 14 * i as i32;
            area.draw(&Rectangle::new(
                [(x0, y - h / 2), (x0 + 14, y + h / 2)],
                lerp(OK_LIGHT, OK_DARK, t).filled(),
            ))?;
        }
        let best = if self.max_utility > thr {
            format!("success: utility > {thr}, darker = higher (up to {:.1})", self.max_utility)
        } else {
            format!("success: utility > {thr} (none here)")
        };
        area.draw(&text(best, x + 14 * GRADIENT_STEPS as i32 + 8, y))?;
        x += 14 * GRADIENT_STEPS as i32 + 400;
        area.draw(&Circle::new((x, y), 5, BLACK.filled()))?;
        area.draw(&Circle::new((x, y), 4, DOT.filled()))?;
        area.draw(&text("clusters per call".into(), x + 12, y))?;
        area.draw(&label(
            target,
            "bar height: how often a path (worker, signature) was simulated",
            (70, y + 24),
            14.0,
            RGBColor(90, 90, 90),
            left,
        ))?;
        Ok(())
    }
}

impl Draw for Heatmap {
    fn size(&self) -> (u32, u32) {
        let min_width = 120 + 14 * self.max_calls as u32;
        let width = self.opts.width.max(min_width);
        let rows = self.rows.len() as u32;
        let height = self
            .title_height()
            .saturating_add(rows.saturating_mul(self.opts.row_height))
            .saturating_add(self.legend_height());
        (width, height)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        target: Target,
    ) -> Result<(), FigureError> {
        let (_, height) = self.size();
        let mut body = root.clone();
        if let Some(title) = &self.opts.title {
            let (top, rest) = body.split_vertically(self.title_height());
            let (w, _) = top.dim_in_pixel();
            let centre = (HPos::Center, VPos::Center);
            top.draw(&label(target, title.clone(), (w as i32 / 2, 22), 22.0, BLACK, centre))?;
            body = rest;
        }
        let (rows_area, legend) =
            body.split_vertically(height - self.title_height() - self.legend_height());
        let areas = rows_area.split_evenly((self.rows.len(), 1));
        for (area, row) in areas.iter().zip(&self.rows) {
            self.draw_row(area, row, target)?;
        }
        if self.opts.legend {
            self.draw_legend(&legend, target)?;
        }
        Ok(())
    }
}

outputs!(Heatmap);

#[cfg(test)]
mod tests {
    use super::*;

    fn rec(worker: u32, signature: u64, utility: f64) -> RolloutRecord {
        RolloutRecord {
            worker,
            choice: (signature % 3) as u32,
            signature,
            utility,
            end: if utility > 0.0 { RolloutEnd::Success } else { RolloutEnd::Failure },
        }
    }

    #[test]
    fn clustering_groups_identical_paths() {
        let records = vec![
            rec(0, 7, 0.0),
            rec(0, 9, 3.0),
            rec(0, 7, 0.0),
            rec(1, 7, 0.0), // same signature, other worker: another cluster
            rec(0, 9, 5.0),
            rec(0, 9, 4.0),
            rec(0, 11, 2.0),
        ];
        let cs = clusters(&records);
        assert_eq!(cs.len(), 4);
        assert_eq!(cs.iter().map(|c| c.count).sum::<u32>(), records.len() as u32);
        // Largest first, then by first appearance.
        assert_eq!((cs[0].signature, cs[0].count), (9, 3));
        assert_eq!((cs[1].worker, cs[1].signature, cs[1].count), (0, 7, 2));
        assert_eq!((cs[2].worker, cs[2].signature, cs[2].first), (1, 7, 3));
        assert_eq!((cs[3].signature, cs[3].first), (11, 6));
        assert!((cs[0].mean_utility - 4.0).abs() < 1e-12);
        assert_eq!((cs[0].min_utility, cs[0].max_utility), (3.0, 5.0));
        assert!(cs[0].success(1.0) && !cs[1].success(1.0));
        assert!(!cs[0].success(4.0), "strictly above the threshold");
        assert!(clusters(&[]).is_empty());
    }

    #[test]
    fn summaries_built_one_rollout_at_a_time_make_the_same_heatmap() {
        let calls = vec![
            vec![rec(0, 7, 0.0), rec(0, 9, 3.0), rec(1, 7, 2.0), rec(0, 9, 5.0)],
            vec![rec(0, 1, 1.5)],
        ];
        let whole = Heatmap::new(&[HeatmapRow::new("r", calls.clone())], HeatmapOptions::default())
            .unwrap();
        let streamed: Vec<CallSummary> = calls
            .iter()
            .map(|c| {
                let mut b = ClusterBuilder::default();
                c.iter().for_each(|r| b.push(r));
                assert_eq!(b.rollouts(), c.len());
                CallSummary::new(b.finish())
            })
            .collect();
        let h = Heatmap::from_summaries(
            vec![RowSummary::new("r", streamed)],
            HeatmapOptions::default(),
        )
        .unwrap();
        assert_eq!(h.rows(), whole.rows());
        assert_eq!(h.rows()[0].calls[0].rollouts, 4);
        // A non-finite utility is refused there too.
        let mut b = ClusterBuilder::default();
        b.push(&rec(0, 1, 2.0));
        b.push(&rec(0, 1, f64::INFINITY));
        let row = RowSummary::new("x", vec![CallSummary::new(b.finish())]);
        assert!(matches!(
            Heatmap::from_summaries(vec![row], HeatmapOptions::default()),
            Err(FigureError::Invalid(_))
        ));
    }

    #[test]
    fn clusters_too_small_to_see_are_bundled_with_their_neighbours() {
        // 8192 rollouts: one cluster of 4096 and 4096 single paths.
        let mut call: Vec<RolloutRecord> = (0..4096).map(|_| rec(0, 1, 50.0)).collect();
        call.extend((0..4096u32).map(|k| rec(0, 100 + u64::from(k), f64::from(k) / 100.0)));
        let s = CallSummary::new(clusters(&call));
        assert_eq!((s.rollouts, s.distinct), (8192, 4097));
        // Singles are under 8192 / 4096 = 2 rollouts: bundled in pairs.
        assert_eq!(s.clusters.len(), 1 + 2048, "{}", s.clusters.len());
        assert_eq!((s.clusters[0].count, s.clusters[0].members), (4096, 1));
        assert!(s.clusters[1..].iter().all(|c| c.count == 2 && c.members == 2));
        assert_eq!(s.clusters.iter().map(|c| c.count as usize).sum::<usize>(), 8192);
        // A bundle's utilities are its members'.
        let b = &s.clusters[1];
        assert_eq!((b.max_utility, b.min_utility), (40.95, 40.94));
        assert!((b.mean_utility - 40.945).abs() < 1e-9);
        // Small calls are drawn cluster by cluster.
        let s = CallSummary::new(clusters(&call[4000..4200]));
        assert_eq!(s.clusters.len(), s.distinct);
    }

    #[test]
    fn colours_follow_outcome_and_utility() {
        let rows = [HeatmapRow::new(
            "t",
            vec![vec![rec(0, 1, 0.0), rec(0, 2, 0.9), rec(0, 3, 1.5), rec(0, 4, 30.0)]],
        )];
        let h = Heatmap::new(&rows, HeatmapOptions::default()).unwrap();
        let cs = &h.rows()[0].calls[0].clusters;
        let col = |sig| h.colour(cs.iter().find(|c| c.signature == sig).unwrap());
        let (fail0, fail09, ok_low, ok_best) = (col(1), col(2), col(3), col(4));
        // Failures red, successes green.
        assert!(fail0.0 > fail0.1 && fail09.0 > fail09.1);
        assert!(ok_low.1 > ok_low.0 && ok_best.1 > ok_best.0);
        // Shade: darker with utility.
        let lum = |c: (u8, u8, u8)| u32::from(c.0) + u32::from(c.1) + u32::from(c.2);
        assert!(lum(fail09) < lum(fail0));
        assert!(lum(ok_best) < lum(ok_low));
        assert_eq!(ok_best, (OK_DARK.0, OK_DARK.1, OK_DARK.2));
    }

    #[test]
    fn bad_input_is_an_error() {
        let opts = HeatmapOptions::default;
        assert!(matches!(Heatmap::new(&[], opts()), Err(FigureError::Empty(_))));
        let row = HeatmapRow::new("x", vec![vec![rec(0, 1, f64::NAN)]]);
        assert!(matches!(Heatmap::new(&[row], opts()), Err(FigureError::Invalid(_))));
        let row = HeatmapRow::new("x", vec![]);
        let bad = HeatmapOptions { threshold: f64::INFINITY, ..opts() };
        assert!(Heatmap::new(std::slice::from_ref(&row), bad).is_err());
        let bad = HeatmapOptions { width: 10, ..opts() };
        assert!(Heatmap::new(std::slice::from_ref(&row), bad).is_err());
        // A row without calls is drawn (empty), not refused.
        let h = Heatmap::new(&[row], opts()).unwrap();
        assert_eq!((h.segments(), h.markers()), (0, 0));
        assert!(h.svg().is_ok());
    }
}
