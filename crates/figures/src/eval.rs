//! The evaluation's figures (issue 13): mean utility against UPOM's
//! rollout budget with 95 % bands, success and retry ratios per arm with
//! their intervals, and UPOM's regret against the exact optimum.
//!
//! The inputs are the files `rae eval` and the regret example write, read
//! as JSON here (this crate does not depend on the evaluation's): of a
//! summary only `plan.scenarios`, `plan.seeds` and, per entry of `modes`,
//! `mode`, `rollouts`, `deadline_s`, `ucb`, `exploration`, `mean_utility`,
//! `ci95_low`, `ci95_high`, `success_ratio`, `success_interval95`,
//! `retry_ratio` and `retry_interval95` are read (the intervals may be
//! missing or null: then none is drawn); of a regret file, one JSON object
//! a line, `rollouts`, `mean_regret` and `se`. Anything else is ignored.

use crate::error::FigureError;
use crate::render::{label, outputs, Draw, Format, Target, FONT};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};
use serde_json::Value;
use std::path::Path;

/// One arm of an evaluation summary: what the figures need of it.
#[derive(Clone, Debug, PartialEq)]
pub struct EvalArm {
    /// `first`, `random` or `upom`.
    pub mode: String,
    /// UPOM's rollouts per decision.
    pub rollouts: Option<f64>,
    /// UPOM's deadline per decision, s.
    pub deadline_s: Option<f64>,
    /// UPOM's UCB rule (`raw`, `normalised`).
    pub ucb: Option<String>,
    /// UPOM's exploration constant.
    pub exploration: Option<f64>,
    /// Mean utility.
    pub mean_utility: f64,
    /// Its 95 % interval, if there is one.
    pub utility_interval: Option<[f64; 2]>,
    /// Share of runs that succeeded.
    pub success_ratio: f64,
    /// Its 95 % interval, if given.
    pub success_interval: Option<[f64; 2]>,
    /// Retries per root task.
    pub retry_ratio: f64,
    /// Its 95 % interval, if given.
    pub retry_interval: Option<[f64; 2]>,
}

impl EvalArm {
    /// Whether UPOM plans for it.
    fn planned(&self) -> bool {
        self.mode == "upom"
    }

    /// The rule's name with its constant ("raw UCB, C = 15").
    fn rule(&self) -> String {
        let ucb = self.ucb.as_deref().unwrap_or("?");
        match self.exploration {
            Some(c) => format!("{ucb} UCB, C = {}", short(c)),
            None => format!("{ucb} UCB"),
        }
    }

    /// A short name for a row of bars ("upom 1,000 normalised").
    fn name(&self) -> String {
        let budget = match (self.rollouts, self.deadline_s) {
            (Some(n), _) => format!(" {}", thousands(n)),
            (None, Some(d)) => format!(" {d} s"),
            (None, None) => String::new(),
        };
        let rule = match (&self.ucb, self.exploration) {
            (Some(u), Some(c)) => format!(" {u} C={}", short(c)),
            (Some(u), None) => format!(" {u}"),
            _ => String::new(),
        };
        format!("{}{budget}{rule}", self.mode)
    }
}

/// A paired difference of a summary: an arm minus another on the same
/// scenarios and seeds.
#[derive(Clone, Debug, PartialEq)]
pub struct EvalPair {
    /// The arm's mode.
    pub mode: String,
    /// Its rollouts.
    pub rollouts: Option<f64>,
    /// Its deadline, s.
    pub deadline_s: Option<f64>,
    /// Its UCB rule.
    pub ucb: Option<String>,
    /// Its exploration constant.
    pub exploration: Option<f64>,
    /// The mode it is compared with (`first`, or `upom` under another rule).
    pub versus: String,
    /// That arm's rule.
    pub versus_ucb: Option<String>,
    /// That arm's constant.
    pub versus_exploration: Option<f64>,
    /// Mean difference.
    pub mean_difference: f64,
    /// Its 95 % interval, if there is one.
    pub interval: Option<[f64; 2]>,
}

/// The arms of a `rae eval` summary, with its sizes and paired differences.
#[derive(Clone, Debug, PartialEq)]
pub struct EvalSummary {
    /// Generated scenarios, if the summary says.
    pub scenarios: Option<u64>,
    /// Seeds per scenario, if the summary says.
    pub seeds: Option<u64>,
    /// Its `modes`, in order.
    pub arms: Vec<EvalArm>,
    /// Its `paired` and `paired_ucb` entries, in order (none if it has none).
    pub paired: Vec<EvalPair>,
}

fn bad(what: impl Into<String>) -> FigureError {
    FigureError::Invalid(what.into())
}

/// A required number of `v`.
fn number(v: &Value, key: &str, at: &str) -> Result<f64, FigureError> {
    match v.get(key) {
        Some(x) => x
            .as_f64()
            .filter(|x| x.is_finite())
            .ok_or_else(|| bad(format!("{at}: `{key}` is not a finite number: {x}"))),
        None => Err(bad(format!("{at}: no `{key}`"))),
    }
}

/// An optional number of `v` (missing or null: none).
fn maybe(v: &Value, key: &str, at: &str) -> Result<Option<f64>, FigureError> {
    match v.get(key) {
        None | Some(Value::Null) => Ok(None),
        Some(_) => number(v, key, at).map(Some),
    }
}

/// An optional `[low, high]` of `v` (missing or null: none).
fn interval(v: &Value, key: &str, at: &str) -> Result<Option<[f64; 2]>, FigureError> {
    let pair = match v.get(key) {
        None | Some(Value::Null) => return Ok(None),
        Some(p) => p,
    };
    let ends = pair.as_array().filter(|a| a.len() == 2).and_then(|a| {
        let lo = a[0].as_f64().filter(|x| x.is_finite())?;
        let hi = a[1].as_f64().filter(|x| x.is_finite())?;
        (lo <= hi).then_some([lo, hi])
    });
    ends.map(Some).ok_or_else(|| bad(format!("{at}: `{key}` is not [low, high]: {pair}")))
}

/// An optional string of `v`.
fn text(v: &Value, key: &str, at: &str) -> Result<Option<String>, FigureError> {
    match v.get(key) {
        None | Some(Value::Null) => Ok(None),
        Some(Value::String(s)) => Ok(Some(s.clone())),
        Some(x) => Err(bad(format!("{at}: `{key}` is not a string: {x}"))),
    }
}

impl EvalSummary {
    /// Read a `rae eval` summary (its JSON text); an error names what is
    /// missing or wrong.
    pub fn from_json(json: &str) -> Result<EvalSummary, FigureError> {
        let v: Value =
            serde_json::from_str(json).map_err(|e| bad(format!("summary: not JSON: {e}")))?;
        let modes = v.get("modes").and_then(Value::as_array).ok_or_else(|| {
            bad("summary: no `modes` array (is this the summary.json of `rae eval`?)")
        })?;
        let plan = v.get("plan");
        let size = |k: &str| plan.and_then(|p| p.get(k)).and_then(Value::as_u64);
        let mut arms = Vec::new();
        for (i, m) in modes.iter().enumerate() {
            let at = format!("summary: modes[{i}]");
            let mode = text(m, "mode", &at)?.ok_or_else(|| bad(format!("{at}: no `mode`")))?;
            let low = maybe(m, "ci95_low", &at)?;
            let high = maybe(m, "ci95_high", &at)?;
            arms.push(EvalArm {
                rollouts: maybe(m, "rollouts", &at)?,
                deadline_s: maybe(m, "deadline_s", &at)?,
                ucb: text(m, "ucb", &at)?,
                exploration: maybe(m, "exploration", &at)?,
                mean_utility: number(m, "mean_utility", &at)?,
                utility_interval: low.zip(high).map(|(l, h)| [l, h]),
                success_ratio: number(m, "success_ratio", &at)?,
                success_interval: interval(m, "success_interval95", &at)?,
                retry_ratio: number(m, "retry_ratio", &at)?,
                retry_interval: interval(m, "retry_interval95", &at)?,
                mode,
            });
        }
        if arms.is_empty() {
            return Err(FigureError::Empty("summary: `modes` is empty".into()));
        }
        let mut paired = Vec::new();
        for list in ["paired", "paired_ucb"] {
            let entries = match v.get(list) {
                None | Some(Value::Null) => continue,
                Some(Value::Array(a)) => a,
                Some(x) => return Err(bad(format!("summary: `{list}` is not an array: {x}"))),
            };
            for (i, p) in entries.iter().enumerate() {
                let at = format!("summary: {list}[{i}]");
                let low = maybe(p, "ci95_low", &at)?;
                let high = maybe(p, "ci95_high", &at)?;
                paired.push(EvalPair {
                    mode: text(p, "mode", &at)?.ok_or_else(|| bad(format!("{at}: no `mode`")))?,
                    rollouts: maybe(p, "rollouts", &at)?,
                    deadline_s: maybe(p, "deadline_s", &at)?,
                    ucb: text(p, "ucb", &at)?,
                    exploration: maybe(p, "exploration", &at)?,
                    versus: text(p, "versus", &at)?
                        .ok_or_else(|| bad(format!("{at}: no `versus`")))?,
                    versus_ucb: text(p, "versus_ucb", &at)?,
                    versus_exploration: maybe(p, "versus_exploration", &at)?,
                    mean_difference: number(p, "mean_difference", &at)?,
                    interval: low.zip(high).map(|(l, h)| [l, h]),
                });
            }
        }
        Ok(EvalSummary { scenarios: size("scenarios"), seeds: size("seeds"), arms, paired })
    }

    /// "60 scenarios x 2 seeds", if the summary says.
    fn size_note(&self) -> String {
        match (self.scenarios, self.seeds) {
            (Some(a), Some(b)) => format!("{a} generated scenarios x {b} seeds"),
            _ => "generated scenarios".into(),
        }
    }
}

/// A number with thousands separators ("10,000"), or in short form when
/// it is not whole.
fn thousands(x: f64) -> String {
    if x.fract() != 0.0 || x.abs() >= 1e15 {
        return short(x);
    }
    let digits = format!("{}", x.abs() as u64);
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    if x < 0.0 {
        out.insert(0, '-');
    }
    out
}

/// At most two decimals, trailing zeros dropped (sqrt 2 as 1.41).
fn short(x: f64) -> String {
    let s = format!("{x:.2}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// The label of a log axis tick: powers of ten only, the light lines
/// between them stay unlabelled.
fn power_of_ten(x: f64) -> String {
    // Also NaN: no label.
    if x.is_nan() || x <= 0.0 {
        return String::new();
    }
    let e = x.log10();
    if (e - e.round()).abs() > 1e-6 {
        return String::new();
    }
    let e = e.round() as i32;
    if e >= 0 {
        thousands(10f64.powi(e))
    } else {
        format!("{:.*}", (-e) as usize, 10f64.powi(e))
    }
}

/// A log range from `lo` to `hi` (both > 0) padded by the factor `pad`
/// either way, and widened down to the next power of ten if it holds
/// none (so that the axis has a labelled tick).
fn log_range(lo: f64, hi: f64, pad: f64) -> (f64, f64) {
    let (mut a, b) = (lo / pad, hi * pad);
    if a.log10().ceil() > b.log10().floor() {
        a = 10f64.powf(a.log10().floor());
    }
    (a, if b > a { b } else { a * 10.0 })
}

/// A linear range around `[lo, hi]` with 6 % room either way.
fn padded(lo: f64, hi: f64) -> (f64, f64) {
    let span = (hi - lo).abs().max(1e-9 + lo.abs() * 0.05);
    (lo - 0.06 * span, hi + 0.06 * span)
}

const FIRST: RGBColor = RGBColor(80, 80, 80);
const RANDOM: RGBColor = RGBColor(166, 118, 29);
/// Colours of the UPOM rules in order of appearance: raw blue and
/// normalised orange first (the default rules), then more.
const RULES: [RGBColor; 5] = [
    RGBColor(31, 119, 180),
    RGBColor(230, 85, 13),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(214, 39, 40),
];

/// The colour of an arm's rule: raw blue, normalised orange, any other
/// (rule, constant) the next free colour.
fn rule_colour(rules: &[(Option<String>, Option<u64>)], arm: &EvalArm) -> RGBColor {
    let key = (arm.ucb.clone(), arm.exploration.map(f64::to_bits));
    let k = rules.iter().position(|r| *r == key).unwrap_or(0);
    RULES[k % RULES.len()]
}

/// The rules of the planned arms, raw ones first, each once.
fn rules_of(arms: &[&EvalArm]) -> Vec<(Option<String>, Option<u64>)> {
    let mut out: Vec<(Option<String>, Option<u64>)> = Vec::new();
    for a in arms.iter().filter(|a| a.planned()) {
        let key = (a.ucb.clone(), a.exploration.map(f64::to_bits));
        if !out.contains(&key) {
            out.push(key);
        }
    }
    // Raw blue, normalised orange, whatever order the summary lists them in.
    out.sort_by_key(|(u, _)| match u.as_deref() {
        Some("raw") => 0,
        Some("normalised") => 1,
        _ => 2,
    });
    out
}

/// A marker: circles for raw, squares for normalised, triangles for the rest.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Shape {
    Circle,
    Square,
    Triangle,
    Diamond,
}

fn shape_of(ucb: Option<&str>) -> Shape {
    match ucb {
        Some("raw") => Shape::Circle,
        Some("normalised") => Shape::Square,
        _ => Shape::Triangle,
    }
}

/// A filled marker at pixel `(x, y)`, with a white rim so that markers
/// on top of each other stay apart.
fn marker<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (x, y): (i32, i32),
    shape: Shape,
    colour: RGBColor,
    hollow: bool,
) -> Result<(), FigureError> {
    let r = 5;
    let fill = if hollow { WHITE.filled() } else { colour.filled() };
    let rim = ShapeStyle { color: colour.to_rgba(), filled: false, stroke_width: 2 };
    match shape {
        Shape::Circle => {
            area.draw(&Circle::new((x, y), r + 1, WHITE.filled()))?;
            area.draw(&Circle::new((x, y), r, fill))?;
            area.draw(&Circle::new((x, y), r, rim))?;
        }
        Shape::Square => {
            area.draw(&Rectangle::new(
                [(x - r - 1, y - r - 1), (x + r + 1, y + r + 1)],
                WHITE.filled(),
            ))?;
            area.draw(&Rectangle::new([(x - r, y - r), (x + r, y + r)], fill))?;
            area.draw(&Rectangle::new([(x - r, y - r), (x + r, y + r)], rim))?;
        }
        Shape::Triangle | Shape::Diamond => {
            let pts = if shape == Shape::Triangle {
                vec![(x, y - r - 1), (x + r + 1, y + r), (x - r - 1, y + r)]
            } else {
                vec![(x, y - r - 1), (x + r + 1, y), (x, y + r + 1), (x - r - 1, y)]
            };
            area.draw(&Polygon::new(pts.clone(), fill))?;
            let mut closed = pts.clone();
            closed.push(pts[0]);
            area.draw(&PathElement::new(closed, rim))?;
        }
    }
    Ok(())
}

/// A horizontal dashed line in pixels from `from` to `to` (the drawing
/// library's dashed series is behind a feature this crate leaves off).
fn dashed<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    from: (i32, i32),
    to: (i32, i32),
    style: ShapeStyle,
) -> Result<(), FigureError> {
    let (dash, gap) = (9, 5);
    let mut x = from.0;
    while x < to.0 {
        let end = (x + dash).min(to.0);
        area.draw(&PathElement::new(vec![(x, from.1), (end, to.1)], style))?;
        x = end + gap;
    }
    Ok(())
}

/// One entry of a legend drawn by hand (the drawing library's own legend
/// text would not use the bundled font's spacing).
struct Entry {
    text: String,
    colour: RGBColor,
    shape: Option<Shape>,
    dashed: bool,
    band: bool,
}

fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[Entry],
    (x, y): (i32, i32),
    target: Target,
) -> Result<(), FigureError> {
    let left = (HPos::Left, VPos::Center);
    for (i, e) in entries.iter().enumerate() {
        let cy = y + 26 * i as i32;
        if e.band {
            area.draw(&Rectangle::new(
                [(x, cy - 7), (x + 34, cy + 7)],
                e.colour.mix(0.18).filled(),
            ))?;
        }
        let style = e.colour.stroke_width(2);
        if e.dashed {
            for k in 0..3 {
                let x0 = x + 12 * k;
                area.draw(&PathElement::new(vec![(x0, cy), (x0 + 7, cy)], style))?;
            }
        } else {
            area.draw(&PathElement::new(vec![(x, cy), (x + 34, cy)], style))?;
        }
        if let Some(s) = e.shape {
            marker(area, (x + 17, cy), s, e.colour, false)?;
        }
        area.draw(&label(target, e.text.clone(), (x + 44, cy), 14.0, BLACK, left))?;
    }
    Ok(())
}

fn title<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    target: Target,
    main: &str,
    sub: &str,
) -> Result<(), FigureError> {
    let (w, _) = area.dim_in_pixel();
    let centre = (HPos::Center, VPos::Center);
    area.draw(&label(target, main, (w as i32 / 2, 20), 20.0, BLACK, centre))?;
    area.draw(&label(target, sub, (w as i32 / 2, 44), 14.0, RGBColor(90, 90, 90), centre))?;
    Ok(())
}

/// One line of a panel of the utility figure: a UCB rule's points
/// (rollouts, mean, interval), or a baseline's level across the panel.
struct Line {
    colour: RGBColor,
    shape: Shape,
    points: Vec<(f64, f64, Option<[f64; 2]>)>,
    level: Option<(f64, Option<[f64; 2]>)>,
}

/// Mean utility against UPOM's rollouts per decision (log scale), in up
/// to three panels sharing the axis: (a) the mean utility of each arm, a
/// line per UCB rule with its 95 % band, RAE alone (`first`) and `random`
/// as horizontal lines with theirs; (b) each arm minus `first` on the
/// same scenario and seed, with the paired 95 % band (the summary's
/// `paired`); (c) normalised minus raw UCB at each budget, paired (its
/// `paired_ucb`). The unpaired bands of (a) are wide because scenarios
/// differ far more than modes do: (b) and (c) are the comparisons. Arms
/// by deadline have no place on a rollouts axis and are left out (the
/// subtitle says how many).
#[derive(Clone, Debug, PartialEq)]
pub struct UtilityFigure {
    summary: EvalSummary,
}

impl UtilityFigure {
    /// The figure of a summary: it needs an arm by rollouts or a baseline.
    pub fn new(summary: EvalSummary) -> Result<UtilityFigure, FigureError> {
        let drawn = summary.arms.iter().filter(|a| a.rollouts.is_some() || !a.planned()).count();
        if drawn == 0 {
            return Err(FigureError::Empty(
                "summary: no arm by rollouts, nor first or random, to draw".into(),
            ));
        }
        let below_one = |n: Option<f64>| n.is_some_and(|n| n < 1.0);
        if summary.arms.iter().any(|a| below_one(a.rollouts))
            || summary.paired.iter().any(|p| below_one(p.rollouts))
        {
            return Err(bad("summary: a rollouts budget below 1 has no place on a log axis"));
        }
        Ok(UtilityFigure { summary })
    }

    /// The figure of a summary's JSON text.
    pub fn from_json(json: &str) -> Result<UtilityFigure, FigureError> {
        UtilityFigure::new(EvalSummary::from_json(json)?)
    }

    fn planned(&self) -> Vec<&EvalArm> {
        self.summary.arms.iter().filter(|a| a.planned() && a.rollouts.is_some()).collect()
    }

    /// The pairs with `first` (versus `first`) or between rules (versus `upom`).
    fn pairs(&self, versus: &str) -> Vec<&EvalPair> {
        self.summary
            .paired
            .iter()
            .filter(|p| p.versus == versus && (p.rollouts.is_some() || p.mode != "upom"))
            .collect()
    }

    fn panels(&self) -> usize {
        1 + usize::from(!self.pairs("first").is_empty())
            + usize::from(!self.pairs("upom").is_empty())
    }

    fn x_range(&self) -> (f64, f64) {
        let budgets: Vec<f64> = self.planned().iter().filter_map(|a| a.rollouts).collect();
        if budgets.is_empty() {
            return (1.0, 10_000.0);
        }
        let lo = budgets.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = budgets.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        log_range(lo, hi, 1.6)
    }

    /// The lines of a rule's arms (or pairs), by rollouts.
    fn rule_lines<'a, T: 'a>(
        &self,
        items: impl Iterator<Item = &'a T>,
        key: impl Fn(&T) -> (Option<String>, Option<u64>),
        point: impl Fn(&T) -> (f64, f64, Option<[f64; 2]>),
    ) -> Vec<Line> {
        let planned = self.planned();
        let rules = rules_of(&planned);
        let items: Vec<&T> = items.collect();
        let mut out = Vec::new();
        for (k, rule) in rules.iter().enumerate() {
            let mut points: Vec<_> =
                items.iter().filter(|t| key(t) == *rule).map(|t| point(t)).collect();
            if points.is_empty() {
                continue;
            }
            points.sort_by(|a, b| a.0.total_cmp(&b.0));
            out.push(Line {
                colour: RULES[k % RULES.len()],
                shape: shape_of(rule.0.as_deref()),
                points,
                level: None,
            });
        }
        out
    }
}

fn baseline_colour(mode: &str) -> RGBColor {
    if mode == "first" {
        FIRST
    } else {
        RANDOM
    }
}

/// One panel of the utility figure on `area`: `lines` against the shared
/// log x range, a dotted zero line when `zero`, the heading at its top left.
#[allow(clippy::too_many_arguments)]
fn utility_panel<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    area: &DrawingArea<DB, Shift>,
    target: Target,
    (xlo, xhi): (f64, f64),
    heading: &str,
    y_desc: &str,
    lines: &[Line],
    zero: bool,
) -> Result<(), FigureError> {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for l in lines {
        let values = l.points.iter().map(|p| (p.1, p.2)).chain(l.level);
        for (m, ci) in values {
            let [a, b] = ci.unwrap_or([m, m]);
            lo = lo.min(a.min(m));
            hi = hi.max(b.max(m));
        }
    }
    if zero {
        lo = lo.min(0.0);
        hi = hi.max(0.0);
    }
    let (ylo, yhi) = padded(lo, hi);
    let left = (HPos::Left, VPos::Center);
    area.draw(&label(target, heading, (90, 12), 15.0, BLACK, left))?;
    let plot = area.margin(24, 0, 0, 0);
    let mut chart = ChartBuilder::on(&plot)
        .margin(8)
        .margin_right(20)
        .x_label_area_size(30)
        .y_label_area_size(72)
        .build_cartesian_2d((xlo..xhi).log_scale(), ylo..yhi)?;
    chart
        .configure_mesh()
        .x_label_formatter(&|x| power_of_ten(*x))
        .y_labels(6)
        .y_max_light_lines(1)
        .y_label_formatter(&|y| short(*y))
        .y_desc(y_desc)
        .label_style((FONT, 14))
        .axis_desc_style((FONT, 14))
        .bold_line_style(RGBColor(215, 215, 215))
        .light_line_style(RGBColor(242, 242, 242))
        .draw()?;
    if zero {
        let from = chart.backend_coord(&(xlo, 0.0));
        let to = chart.backend_coord(&(xhi, 0.0));
        root.draw(&PathElement::new(vec![from, to], BLACK.stroke_width(1)))?;
    }
    // Baselines first (bands under everything), then the rules' bands,
    // their lines and markers.
    for l in lines {
        if let Some((m, ci)) = l.level {
            if let Some([a, b]) = ci {
                chart.draw_series([Rectangle::new(
                    [(xlo, a), (xhi, b)],
                    l.colour.mix(0.08).filled(),
                )])?;
                for e in [a, b] {
                    let from = chart.backend_coord(&(xlo, e));
                    let to = chart.backend_coord(&(xhi, e));
                    root.draw(&PathElement::new(
                        vec![from, to],
                        l.colour.mix(0.35).stroke_width(1),
                    ))?;
                }
            }
            let from = chart.backend_coord(&(xlo, m));
            let to = chart.backend_coord(&(xhi, m));
            dashed(root, from, to, l.colour.stroke_width(2))?;
        }
    }
    for l in lines.iter().filter(|l| l.points.len() >= 2) {
        let banded: Vec<_> = l.points.iter().filter_map(|p| p.2.map(|ci| (p.0, ci))).collect();
        if banded.len() >= 2 {
            let mut band: Vec<(f64, f64)> = banded.iter().map(|(x, ci)| (*x, ci[1])).collect();
            band.extend(banded.iter().rev().map(|(x, ci)| (*x, ci[0])));
            chart.draw_series([Polygon::new(band, l.colour.mix(0.15).filled())])?;
        }
    }
    for l in lines.iter().filter(|l| !l.points.is_empty()) {
        for (x, _, ci) in &l.points {
            if let Some([a, b]) = ci {
                let style = l.colour.mix(0.7).stroke_width(1);
                chart.draw_series([PathElement::new(vec![(*x, *a), (*x, *b)], style)])?;
                for e in [*a, *b] {
                    let (px, py) = chart.backend_coord(&(*x, e));
                    root.draw(&PathElement::new(vec![(px - 4, py), (px + 4, py)], style))?;
                }
            }
        }
        let path: Vec<(f64, f64)> = l.points.iter().map(|p| (p.0, p.1)).collect();
        chart.draw_series([PathElement::new(path, l.colour.stroke_width(2))])?;
        // Markers in pixels on the root (whose pixels are the backend's).
        for (x, m, _) in &l.points {
            marker(root, chart.backend_coord(&(*x, *m)), l.shape, l.colour, false)?;
        }
    }
    Ok(())
}

impl Draw for UtilityFigure {
    fn size(&self) -> (u32, u32) {
        let panels = self.panels() as u32;
        let main = 400;
        let more = 230 * (panels - 1);
        (1150, 60 + main + more + 50)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        target: Target,
    ) -> Result<(), FigureError> {
        let planned = self.planned();
        let rules = rules_of(&planned);
        let deadline = self.summary.arms.iter().filter(|a| a.deadline_s.is_some()).count();
        let mut sub = format!(
            "{}; shaded and whiskers: 95 % t intervals over scenarios",
            self.summary.size_note()
        );
        if deadline > 0 {
            sub.push_str(&format!("; {deadline} arm(s) by deadline not shown"));
        }
        let (_, height) = self.size();
        let (top, body) = root.split_vertically(60);
        title(&top, target, "Utility against UPOM's rollouts per decision", &sub)?;
        let (body, bottom) = body.split_vertically(height - 60 - 50);
        let (plots, side) = body.split_horizontally(840);
        let x = self.x_range();
        let key = |ucb: &Option<String>, c: Option<f64>| (ucb.clone(), c.map(f64::to_bits));

        // (a) The means.
        let mut lines: Vec<Line> = self
            .summary
            .arms
            .iter()
            .filter(|a| !a.planned())
            .map(|a| Line {
                colour: baseline_colour(&a.mode),
                shape: Shape::Diamond,
                points: Vec::new(),
                level: Some((a.mean_utility, a.utility_interval)),
            })
            .collect();
        lines.extend(self.rule_lines(
            planned.iter().copied(),
            |a| key(&a.ucb, a.exploration),
            |a| (a.rollouts.unwrap_or(x.0), a.mean_utility, a.utility_interval),
        ));
        let (main, rest) = plots.split_vertically(400);
        utility_panel(
            root,
            &main,
            target,
            x,
            "(a) mean utility per run (intervals unpaired: scenarios differ more than modes)",
            "mean utility",
            &lines,
            false,
        )?;

        // (b) Paired with first.
        let mut rest = rest;
        let with_first = self.pairs("first");
        if !with_first.is_empty() {
            let (area, more) = rest.split_vertically(230);
            rest = more;
            let mut lines: Vec<Line> = with_first
                .iter()
                .filter(|p| p.mode != "upom")
                .map(|p| Line {
                    colour: baseline_colour(&p.mode),
                    shape: Shape::Diamond,
                    points: Vec::new(),
                    level: Some((p.mean_difference, p.interval)),
                })
                .collect();
            lines.extend(self.rule_lines(
                with_first.iter().copied().filter(|p| p.mode == "upom"),
                |p| key(&p.ucb, p.exploration),
                |p| (p.rollouts.unwrap_or(x.0), p.mean_difference, p.interval),
            ));
            let heading =
                "(b) each mode minus first on the same scenario and seed (paired); 0 is first";
            utility_panel(root, &area, target, x, heading, "utility difference", &lines, true)?;
        }

        // (c) Normalised minus raw.
        let between = self.pairs("upom");
        if !between.is_empty() {
            let (area, _) = rest.split_vertically(230);
            let mut lines = Vec::new();
            let mut versus: Vec<String> = Vec::new();
            for (k, rule) in rules.iter().enumerate() {
                // One line per (rule, rule compared with) pair of rules.
                for against in &rules {
                    let pts: Vec<(f64, f64, Option<[f64; 2]>)> = between
                        .iter()
                        .filter(|p| key(&p.ucb, p.exploration) == *rule)
                        .filter(|p| key(&p.versus_ucb, p.versus_exploration) == *against)
                        .map(|p| (p.rollouts.unwrap_or(x.0), p.mean_difference, p.interval))
                        .collect();
                    if pts.is_empty() {
                        continue;
                    }
                    let name = |r: &(Option<String>, Option<u64>)| {
                        let c =
                            r.1.map(f64::from_bits)
                                .map_or(String::new(), |c| format!(" C={}", short(c)));
                        format!("{}{c}", r.0.as_deref().unwrap_or("?"))
                    };
                    versus.push(format!("{} minus {}", name(rule), name(against)));
                    let mut pts = pts;
                    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
                    lines.push(Line {
                        colour: RULES[k % RULES.len()],
                        shape: shape_of(rule.0.as_deref()),
                        points: pts,
                        level: None,
                    });
                }
            }
            let heading =
                format!("(c) {} at the same budget, scenario and seed (paired)", versus.join(", "));
            utility_panel(root, &area, target, x, &heading, "utility difference", &lines, true)?;
        }
        // Under the plots' middle: they run from 8 + 72 to 840 - 8 - 20 pixels.
        bottom.draw(&label(
            target,
            "UPOM rollouts per decision (log scale)",
            (446, 14),
            15.0,
            BLACK,
            (HPos::Center, VPos::Center),
        ))?;

        let mut legend: Vec<Entry> = self
            .summary
            .arms
            .iter()
            .filter(|a| !a.planned())
            .map(|a| Entry {
                text: if a.mode == "first" { "first (RAE alone)".into() } else { a.mode.clone() },
                colour: baseline_colour(&a.mode),
                shape: None,
                dashed: true,
                band: a.utility_interval.is_some(),
            })
            .collect();
        for (k, rule) in rules.iter().enumerate() {
            let Some(a) = planned.iter().find(|a| key(&a.ucb, a.exploration) == *rule) else {
                continue;
            };
            legend.push(Entry {
                text: format!("UPOM, {}", a.rule()),
                colour: RULES[k % RULES.len()],
                shape: Some(shape_of(rule.0.as_deref())),
                dashed: false,
                band: true,
            });
        }
        draw_legend(&side, &legend, (10, 40), target)?;
        Ok(())
    }
}

outputs!(UtilityFigure);

/// A bar's value and its interval, if any.
type ValueAndInterval = (f64, Option<[f64; 2]>);

/// Success ratio and retries per root task per arm, as horizontal bars
/// with their 95 % intervals (cluster bootstrap over the scenarios) where
/// the summary gives them.
#[derive(Clone, Debug, PartialEq)]
pub struct RatiosFigure {
    summary: EvalSummary,
}

impl RatiosFigure {
    /// The figure of a summary (every arm, by deadline too).
    pub fn new(summary: EvalSummary) -> Result<RatiosFigure, FigureError> {
        if let Some(a) = summary.arms.iter().find(|a| !(0.0..=1.0).contains(&a.success_ratio)) {
            return Err(bad(format!(
                "summary: {}: success_ratio {} is not in [0, 1]",
                a.name(),
                a.success_ratio
            )));
        }
        if let Some(a) = summary.arms.iter().find(|a| a.retry_ratio < 0.0) {
            return Err(bad(format!(
                "summary: {}: retry_ratio {} is negative",
                a.name(),
                a.retry_ratio
            )));
        }
        Ok(RatiosFigure { summary })
    }

    /// The figure of a summary's JSON text.
    pub fn from_json(json: &str) -> Result<RatiosFigure, FigureError> {
        RatiosFigure::new(EvalSummary::from_json(json)?)
    }

    fn colour(&self, arm: &EvalArm) -> RGBColor {
        match arm.mode.as_str() {
            "first" => FIRST,
            "random" => RANDOM,
            _ => {
                let arms: Vec<&EvalArm> = self.summary.arms.iter().collect();
                rule_colour(&rules_of(&arms), arm)
            }
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn panel<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        target: Target,
        heading: &str,
        x_desc: &str,
        xmax: f64,
        percent: bool,
        value: &dyn Fn(&EvalArm) -> ValueAndInterval,
    ) -> Result<(), FigureError> {
        let n = self.summary.arms.len();
        let (w, _) = area.dim_in_pixel();
        let centre = (HPos::Center, VPos::Center);
        area.draw(&label(target, heading, (w as i32 / 2, 12), 16.0, BLACK, centre))?;
        let area = area.margin(24, 0, 0, 0);
        let mut chart = ChartBuilder::on(&area)
            .margin(8)
            .margin_right(30)
            .x_label_area_size(46)
            .y_label_area_size(4)
            .build_cartesian_2d(0f64..xmax, 0f64..n as f64)?;
        // Shares stop at 100 %: the room past it is for the values' text.
        let fmt = |x: &f64| match percent {
            true if *x > 1.0 + 1e-9 => String::new(),
            true => format!("{:.0} %", 100.0 * x),
            false => short(*x),
        };
        chart
            .configure_mesh()
            .disable_y_mesh()
            .disable_y_axis()
            .x_labels(7)
            .x_label_formatter(&fmt)
            .label_style((FONT, 13))
            .axis_desc_style((FONT, 14))
            .bold_line_style(RGBColor(220, 220, 220))
            .light_line_style(RGBColor(243, 243, 243))
            .draw()?;
        let (_, h) = area.dim_in_pixel();
        area.draw(&label(target, x_desc, (w as i32 / 2, h as i32 - 12), 14.0, BLACK, centre))?;
        if percent {
            let top = n as f64;
            chart.draw_series([PathElement::new(
                vec![(1.0, 0.0), (1.0, top)],
                BLACK.stroke_width(1),
            )])?;
        }
        for (i, a) in self.summary.arms.iter().enumerate() {
            // First arm on top.
            let y = (n - 1 - i) as f64;
            let (v, ci) = value(a);
            let colour = self.colour(a);
            chart.draw_series([Rectangle::new(
                [(0.0, y + 0.18), (v, y + 0.82)],
                colour.mix(0.75).filled(),
            )])?;
            let mid = y + 0.5;
            let whisker = BLACK.stroke_width(1);
            let mut right = v;
            if let Some([lo, hi]) = ci {
                let (lo, hi) = (lo.max(0.0), hi.min(xmax));
                chart.draw_series([PathElement::new(vec![(lo, mid), (hi, mid)], whisker)])?;
                for e in [lo, hi] {
                    chart.draw_series([PathElement::new(
                        vec![(e, y + 0.32), (e, y + 0.68)],
                        whisker,
                    )])?;
                }
                right = hi;
            }
            let text = if percent { format!("{:.0} %", 100.0 * v) } else { format!("{v:.2}") };
            let at = chart.backend_coord(&(right, mid));
            let left = (HPos::Left, VPos::Center);
            let grey = RGBColor(60, 60, 60);
            // In pixels, past the whisker's end.
            let (ax, ay) = area.get_base_pixel();
            area.draw(&label(target, text, (at.0 - ax + 5, at.1 - ay), 12.0, grey, left))?;
        }
        Ok(())
    }
}

impl Draw for RatiosFigure {
    fn size(&self) -> (u32, u32) {
        (1100, 170 + 36 * self.summary.arms.len() as u32)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        target: Target,
    ) -> Result<(), FigureError> {
        let any_ci = self
            .summary
            .arms
            .iter()
            .any(|a| a.success_interval.is_some() || a.retry_interval.is_some());
        let sub = format!(
            "{}; {}",
            self.summary.size_note(),
            if any_ci {
                "whiskers: 95 % intervals over scenarios (cluster bootstrap)"
            } else {
                "the summary gives no intervals"
            }
        );
        let (top, body) = root.split_vertically(64);
        title(&top, target, "Success and retries per acting mode", &sub)?;
        let (names, panels) = body.split_horizontally(230);
        let (left, right) = panels.split_horizontally(435);
        self.panel(&left, target, "root task succeeded", "share of runs", 1.14, true, &|a| {
            (a.success_ratio, a.success_interval)
        })?;
        let rmax = self
            .summary
            .arms
            .iter()
            .map(|a| a.retry_interval.map_or(a.retry_ratio, |i| i[1]).max(a.retry_ratio))
            .fold(0.0, f64::max);
        let rmax = if rmax > 0.0 { rmax * 1.15 } else { 1.0 };
        self.panel(
            &right,
            target,
            "retries per root task",
            "retries (mean per root task)",
            rmax,
            false,
            &|a| (a.retry_ratio, a.retry_interval),
        )?;
        // The arms' names, level with their bars (the panels' plots start
        // 24 + 8 pixels down and end 46 + 8 above the bottom).
        let (_, h) = names.dim_in_pixel();
        let n = self.summary.arms.len();
        let (y0, y1) = (32.0, f64::from(h) - 54.0);
        let right_edge = (HPos::Right, VPos::Center);
        for (i, a) in self.summary.arms.iter().enumerate() {
            let y = y0 + (y1 - y0) * (i as f64 + 0.5) / n as f64;
            area_label(
                &names,
                target,
                &a.name(),
                (222, y.round() as i32),
                self.colour(a),
                right_edge,
            )?;
        }
        Ok(())
    }
}

fn area_label<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    target: Target,
    text: &str,
    at: (i32, i32),
    colour: RGBColor,
    anchor: (HPos, VPos),
) -> Result<(), FigureError> {
    // Darker than the bar, so that pale colours still read as text.
    let dark = crate::render::lerp(colour, BLACK, 0.35);
    area.draw(&label(target, text, at, 14.0, dark, anchor))?;
    Ok(())
}

outputs!(RatiosFigure);

/// One budget of a regret file.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RegretPoint {
    /// Rollouts per planner call.
    pub rollouts: f64,
    /// Mean regret over the calls.
    pub mean_regret: f64,
    /// Its standard error.
    pub se: f64,
    /// Decisions (problem instances) the calls were spread over, if given.
    pub instances: Option<u64>,
    /// Planner calls, if given.
    pub samples: Option<u64>,
}

/// A regret file (one JSON object a line, as the regret example prints
/// with `--json`) under a name for the legend.
#[derive(Clone, Debug, PartialEq)]
pub struct RegretSeries {
    /// Its legend entry.
    pub label: String,
    /// Its rows, as given.
    pub points: Vec<RegretPoint>,
}

impl RegretSeries {
    /// Read the rows of a regret file's text; an error names the line and
    /// what is missing there.
    pub fn from_jsonl(label: impl Into<String>, text: &str) -> Result<RegretSeries, FigureError> {
        let mut points = Vec::new();
        for (i, line) in text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty()) {
            let at = format!("regret rows: line {}", i + 1);
            let v: Value =
                serde_json::from_str(line).map_err(|e| bad(format!("{at}: not JSON: {e}")))?;
            let p = RegretPoint {
                rollouts: number(&v, "rollouts", &at)?,
                mean_regret: number(&v, "mean_regret", &at)?,
                se: number(&v, "se", &at)?,
                instances: v.get("instances").and_then(Value::as_u64),
                samples: v.get("samples").and_then(Value::as_u64),
            };
            if p.rollouts < 1.0 || p.mean_regret < 0.0 || p.se < 0.0 {
                return Err(bad(format!("{at}: rollouts must be >= 1, mean_regret and se >= 0")));
            }
            points.push(p);
        }
        if points.is_empty() {
            return Err(FigureError::Empty("regret rows: no rows".into()));
        }
        points.sort_by(|a, b| a.rollouts.total_cmp(&b.rollouts));
        Ok(RegretSeries { label: label.into(), points })
    }
}

/// Mean regret (best exact value minus the exact value of UPOM's choice)
/// against rollouts per call, log-log, a line per series with ± one
/// standard error. A mean of 0 has no place on a log axis: it is drawn
/// hollow on the bottom edge, and an interval reaching 0 is cut there.
#[derive(Clone, Debug, PartialEq)]
pub struct RegretFigure {
    series: Vec<RegretSeries>,
}

impl RegretFigure {
    /// The figure of some series (at most five: one colour each).
    pub fn new(series: Vec<RegretSeries>) -> Result<RegretFigure, FigureError> {
        if series.is_empty() {
            return Err(FigureError::Empty("no regret series".into()));
        }
        if series.len() > RULES.len() {
            return Err(bad(format!(
                "{} regret series: at most {} are told apart",
                series.len(),
                RULES.len()
            )));
        }
        if series.iter().all(|s| s.points.iter().all(|p| p.mean_regret <= 0.0)) {
            return Err(bad("every mean regret is 0: nothing to draw on a log axis"));
        }
        Ok(RegretFigure { series })
    }

    /// What was measured, with the instances and calls when every point
    /// says the same.
    fn subtitle(&self) -> String {
        let mut sizes =
            self.series.iter().flat_map(|s| &s.points).map(|p| (p.instances, p.samples));
        let first = sizes.next();
        let size = match first {
            Some((Some(i), Some(n))) if sizes.all(|s| s == (Some(i), Some(n))) => {
                format!(", {i} instances, {} planner calls a point", thousands(n as f64))
            }
            _ => String::new(),
        };
        format!(
            "small random domains{size}; mean regret of the first decision, whiskers ± one standard error"
        )
    }

    fn ranges(&self) -> ((f64, f64), (f64, f64)) {
        let pts = || self.series.iter().flat_map(|s| &s.points);
        let xlo = pts().map(|p| p.rollouts).fold(f64::INFINITY, f64::min);
        let xhi = pts().map(|p| p.rollouts).fold(f64::NEG_INFINITY, f64::max);
        let positive = |y: f64| (y > 0.0).then_some(y);
        let ylo = pts()
            .filter_map(|p| positive(p.mean_regret - p.se).or(positive(p.mean_regret)))
            .fold(f64::INFINITY, f64::min);
        let yhi = pts().map(|p| p.mean_regret + p.se).fold(0.0, f64::max);
        (log_range(xlo, xhi, 1.6), log_range(ylo, yhi, 1.3))
    }
}

impl Draw for RegretFigure {
    fn size(&self) -> (u32, u32) {
        (1000, 600)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        target: Target,
    ) -> Result<(), FigureError> {
        let (top, body) = root.split_vertically(60);
        title(&top, target, "UPOM's regret against the exact optimum", &self.subtitle())?;
        let (plot, side) = body.split_horizontally(720);
        let ((xlo, xhi), (ylo, yhi)) = self.ranges();
        let mut chart = ChartBuilder::on(&plot)
            .margin(12)
            .margin_right(20)
            .x_label_area_size(56)
            .y_label_area_size(80)
            .build_cartesian_2d((xlo..xhi).log_scale(), (ylo..yhi).log_scale())?;
        chart
            .configure_mesh()
            .x_label_formatter(&|x| power_of_ten(*x))
            .y_label_formatter(&|y| power_of_ten(*y))
            .y_desc("mean regret, utility units (log scale)")
            .label_style((FONT, 14))
            .axis_desc_style((FONT, 15))
            .bold_line_style(RGBColor(215, 215, 215))
            .light_line_style(RGBColor(240, 240, 240))
            .draw()?;
        // The x axis's name in the bundled font's spacing, under the plot's
        // middle (it runs from 12 + 80 to 720 - 12 - 20 pixels).
        let (_, ph) = plot.dim_in_pixel();
        let centre = (HPos::Center, VPos::Center);
        let name = "rollouts per planner call (log scale)";
        plot.draw(&label(target, name, (380, ph as i32 - 14), 15.0, BLACK, centre))?;
        let shapes = [Shape::Circle, Shape::Square, Shape::Triangle, Shape::Diamond, Shape::Circle];
        let mut legend = Vec::new();
        let mut zeros = false;
        for (k, s) in self.series.iter().enumerate() {
            let colour = RULES[k];
            let y = |v: f64| v.max(ylo);
            for p in &s.points {
                let (lo, hi) = (y(p.mean_regret - p.se), y(p.mean_regret + p.se));
                let style = colour.mix(0.8).stroke_width(2);
                chart.draw_series([PathElement::new(
                    vec![(p.rollouts, lo), (p.rollouts, hi)],
                    style,
                )])?;
                for e in [lo, hi] {
                    let (px, py) = chart.backend_coord(&(p.rollouts, e));
                    root.draw(&PathElement::new(vec![(px - 5, py), (px + 5, py)], style))?;
                }
            }
            let line: Vec<(f64, f64)> =
                s.points.iter().map(|p| (p.rollouts, y(p.mean_regret))).collect();
            chart.draw_series([PathElement::new(line, colour.stroke_width(2))])?;
            for p in &s.points {
                let hollow = p.mean_regret <= 0.0;
                zeros |= hollow;
                let at = chart.backend_coord(&(p.rollouts, y(p.mean_regret)));
                marker(root, at, shapes[k], colour, hollow)?;
            }
            legend.push(Entry {
                text: s.label.clone(),
                colour,
                shape: Some(shapes[k]),
                dashed: false,
                band: false,
            });
        }
        draw_legend(&side, &legend, (10, 40), target)?;
        if zeros {
            let grey = RGBColor(90, 90, 90);
            let left = (HPos::Left, VPos::Center);
            let y = 40 + 26 * legend.len() as i32 + 10;
            side.draw(&label(target, "hollow on the bottom edge:", (10, y), 13.0, grey, left))?;
            side.draw(&label(target, "mean regret 0", (10, y + 18), 13.0, grey, left))?;
        }
        Ok(())
    }
}

outputs!(RegretFigure);

/// Draw the utility figure of a `rae eval` summary (its JSON text) into
/// `out` (.svg or .png).
pub fn utility_figure(summary_json: &str, out: &Path) -> Result<Format, FigureError> {
    UtilityFigure::from_json(summary_json)?.write(out)
}

/// Draw the success and retry ratios of a `rae eval` summary into `out`.
pub fn ratios_figure(summary_json: &str, out: &Path) -> Result<Format, FigureError> {
    RatiosFigure::from_json(summary_json)?.write(out)
}

/// Draw regret series into `out`.
pub fn regret_figure(series: Vec<RegretSeries>, out: &Path) -> Result<Format, FigureError> {
    RegretFigure::new(series)?.write(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check;

    /// A small summary as `rae eval` writes it, with fields the figures do
    /// not read (they must be ignored).
    pub(crate) const SUMMARY: &str = r#"{
      "plan": {"seed": 1, "scenarios": 4, "seeds": 2, "runs": 48, "interval": "student-t"},
      "modes": [
        {"mode": "first", "rollouts": null, "deadline_s": null, "ucb": null, "exploration": null,
         "runs": 8, "mean_utility": 20.0, "ci95": 4.0, "ci95_low": 16.0, "ci95_high": 24.0,
         "bootstrap95": [16.5, 23.5], "collected_share": 0.6, "success_ratio": 0.75,
         "success_interval95": [0.41, 0.93], "retry_ratio": 3.0, "retry_interval95": [1.5, 4.5],
         "mean_acting_s": 500.0, "mean_decisions": 4.0},
        {"mode": "random", "rollouts": null, "deadline_s": null, "ucb": null, "exploration": null,
         "runs": 8, "mean_utility": 18.0, "ci95_low": 13.0, "ci95_high": 23.0,
         "success_ratio": 0.625, "success_interval95": [0.31, 0.86], "retry_ratio": 4.0,
         "retry_interval95": [2.0, 6.0]},
        {"mode": "upom", "rollouts": 10, "deadline_s": null, "ucb": "raw", "exploration": 15.0,
         "runs": 8, "mean_utility": 24.0, "ci95_low": 19.0, "ci95_high": 29.0,
         "success_ratio": 1.0, "success_interval95": [0.68, 1.0], "retry_ratio": 2.0,
         "retry_interval95": [1.0, 3.0]},
        {"mode": "upom", "rollouts": 10, "deadline_s": null, "ucb": "normalised",
         "exploration": 1.4142135623730951, "runs": 8, "mean_utility": 25.0, "ci95_low": 20.0,
         "ci95_high": 30.0, "success_ratio": 1.0, "success_interval95": [0.68, 1.0],
         "retry_ratio": 1.5, "retry_interval95": [0.5, 2.5]},
        {"mode": "upom", "rollouts": 1000, "deadline_s": null, "ucb": "raw", "exploration": 15.0,
         "runs": 8, "mean_utility": 27.0, "ci95_low": 22.0, "ci95_high": 32.0,
         "success_ratio": 1.0, "success_interval95": [0.68, 1.0], "retry_ratio": 1.0,
         "retry_interval95": [0.2, 1.8]},
        {"mode": "upom", "rollouts": 1000, "deadline_s": null, "ucb": "normalised",
         "exploration": 1.4142135623730951, "runs": 8, "mean_utility": 28.0, "ci95_low": 23.0,
         "ci95_high": 33.0, "success_ratio": 0.875, "success_interval95": [0.53, 0.98],
         "retry_ratio": 0.5, "retry_interval95": [0.0, 1.2]},
        {"mode": "upom", "rollouts": null, "deadline_s": 0.05, "ucb": "raw", "exploration": 15.0,
         "runs": 8, "mean_utility": 26.0, "ci95_low": 21.0, "ci95_high": 31.0,
         "success_ratio": 1.0, "retry_ratio": 1.0}
      ],
      "paired": [
        {"mode": "random", "rollouts": null, "deadline_s": null, "ucb": null, "exploration": null,
         "versus": "first", "versus_ucb": null, "versus_exploration": null, "pairs": 8,
         "mean_difference": -2.0, "ci95_low": -4.0, "ci95_high": 0.0},
        {"mode": "upom", "rollouts": 10, "deadline_s": null, "ucb": "raw", "exploration": 15.0,
         "versus": "first", "mean_difference": 4.0, "ci95_low": 2.0, "ci95_high": 6.0},
        {"mode": "upom", "rollouts": 10, "deadline_s": null, "ucb": "normalised",
         "exploration": 1.4142135623730951, "versus": "first", "mean_difference": 5.0,
         "ci95_low": 3.0, "ci95_high": 7.0},
        {"mode": "upom", "rollouts": 1000, "deadline_s": null, "ucb": "raw", "exploration": 15.0,
         "versus": "first", "mean_difference": 7.0, "ci95_low": 5.0, "ci95_high": 9.0},
        {"mode": "upom", "rollouts": 1000, "deadline_s": null, "ucb": "normalised",
         "exploration": 1.4142135623730951, "versus": "first", "mean_difference": 8.0,
         "ci95_low": 6.0, "ci95_high": 10.0}
      ],
      "paired_ucb": [
        {"mode": "upom", "rollouts": 10, "deadline_s": null, "ucb": "normalised",
         "exploration": 1.4142135623730951, "versus": "upom", "versus_ucb": "raw",
         "versus_exploration": 15.0, "mean_difference": 1.0, "ci95_low": -0.5, "ci95_high": 2.5},
        {"mode": "upom", "rollouts": 1000, "deadline_s": null, "ucb": "normalised",
         "exploration": 1.4142135623730951, "versus": "upom", "versus_ucb": "raw",
         "versus_exploration": 15.0, "mean_difference": 1.0, "ci95_low": -1.0, "ci95_high": 3.0}
      ],
      "timing": {"shards": [], "modes": []}
    }"#;

    const REGRET: &str = r#"{"rollouts":10,"mean_regret":0.04,"se":0.003,"instances":40,"samples":800}
{"rollouts":100,"mean_regret":0.0065,"se":0.0008,"instances":40,"samples":800}

{"rollouts":1000,"mean_regret":0.0011,"se":0.0002,"instances":40,"samples":800}
{"rollouts":10000,"mean_regret":0.0,"se":0.0,"instances":40,"samples":800}
"#;

    /// The RGB pixels of a PNG.
    fn pixels(png: &[u8]) -> (u32, Vec<[u8; 3]>) {
        let decoder = png::Decoder::new(std::io::Cursor::new(png));
        let mut reader = decoder.read_info().expect("a PNG");
        let mut buf = vec![0; reader.output_buffer_size().expect("a size")];
        let info = reader.next_frame(&mut buf).expect("a frame");
        assert_eq!(info.color_type, png::ColorType::Rgb);
        let px = buf[..info.buffer_size()].chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
        (info.width, px)
    }

    /// How many pixels are within 12 per channel of `c`.
    fn near(px: &[[u8; 3]], c: RGBColor) -> usize {
        let close = |a: u8, b: u8| a.abs_diff(b) <= 12;
        px.iter().filter(|p| close(p[0], c.0) && close(p[1], c.1) && close(p[2], c.2)).count()
    }

    fn drawn(png: &[u8], colours: &[RGBColor]) {
        let (_, px) = pixels(png);
        let ink = px.iter().filter(|p| **p != [255, 255, 255]).count();
        assert!(ink > px.len() / 50, "{ink} of {} pixels drawn", px.len());
        for &c in colours {
            assert!(near(&px, c) > 100, "too few pixels of {c:?}: {}", near(&px, c));
        }
    }

    #[test]
    fn a_summary_renders_as_svg_and_png() {
        let s = EvalSummary::from_json(SUMMARY).expect("the fixture");
        assert_eq!((s.scenarios, s.seeds, s.arms.len(), s.paired.len()), (Some(4), Some(2), 7, 7));
        assert_eq!(s.arms[3].name(), "upom 10 normalised C=1.41");
        assert_eq!(s.arms[4].name(), "upom 1,000 raw C=15");
        let u = UtilityFigure::new(s.clone()).expect("utility");
        assert_eq!(u.panels(), 3, "means, minus first, normalised minus raw");
        let svg = check::check_svg(&u.svg().expect("svg")).expect("well-formed");
        assert!(svg.count("polygon") >= 4, "bands of two rules in two panels and one in the third");
        let png = u.png().expect("png");
        assert_eq!(check::check_png(&png).expect("png").width, u.dimensions().0);
        drawn(&png, &[RULES[0], RULES[1], FIRST, RANDOM]);
        let text = u.svg().expect("svg");
        assert!(text.contains("1 arm(s) by deadline not shown"), "the deadline arm is owned up to");
        assert!(text.contains("normalised C=1.41 minus raw C=15"));

        let r = RatiosFigure::new(s).expect("ratios");
        let svg = r.svg().expect("svg");
        check::check_svg(&svg).expect("well-formed");
        assert!(svg.contains("upom 0.05 s raw C=15"), "every arm has a row");
        assert!(svg.contains("88 %") && svg.contains("0.50"), "values are written at the bars");
        // Bars are three quarters their colour over white.
        let bar = |c| crate::render::lerp(c, WHITE, 0.25);
        drawn(&r.png().expect("png"), &[RULES[0], RULES[1], FIRST, RANDOM].map(bar));
    }

    #[test]
    fn a_summary_without_pairs_or_intervals_draws_what_it_has() {
        let old = r#"{"modes": [
            {"mode": "first", "mean_utility": 3.0, "success_ratio": 1.0, "retry_ratio": 0.0},
            {"mode": "upom", "rollouts": 100, "mean_utility": 4.0, "ci95_low": null,
             "success_ratio": 0.5, "retry_ratio": 1.0}]}"#;
        let u = UtilityFigure::from_json(old).expect("utility");
        assert_eq!(u.panels(), 1);
        drawn(&u.png().expect("png"), &[FIRST]);
        let r = RatiosFigure::from_json(old).expect("ratios");
        assert!(r.svg().expect("svg").contains("the summary gives no intervals"));
    }

    #[test]
    fn regret_rows_render_log_log_with_zeros_on_the_floor() {
        let a = RegretSeries::from_jsonl("two levels", REGRET).expect("rows");
        assert_eq!(a.points.len(), 4, "the blank line is skipped");
        let deep = REGRET.replace("0.0,\"se\":0.0", "0.009,\"se\":0.001");
        let b = RegretSeries::from_jsonl("three levels", &deep).expect("rows");
        let f = RegretFigure::new(vec![a.clone(), b]).expect("figure");
        let ((xlo, xhi), (ylo, yhi)) = f.ranges();
        assert!(xlo < 10.0 && xhi > 10_000.0, "{xlo} {xhi}");
        assert!(ylo > 0.0 && ylo < 0.0009 && yhi > 0.043, "{ylo} {yhi}");
        let svg = f.svg().expect("svg");
        check::check_svg(&svg).expect("well-formed");
        assert!(svg.contains("mean regret 0"), "the zero is explained");
        assert!(svg.contains("40 instances, 800 planner calls a point"), "sizes are shown");
        drawn(&f.png().expect("png"), &[RULES[0], RULES[1]]);
        let zeros = RegretSeries::from_jsonl("z", "{\"rollouts\":5,\"mean_regret\":0,\"se\":0}")
            .expect("a row");
        assert!(RegretFigure::new(vec![zeros]).is_err(), "nothing above 0 to draw");
        assert!(RegretFigure::new(vec![]).is_err());
        assert!(RegretFigure::new(vec![a; 6]).is_err(), "six series, five colours");
    }

    #[test]
    fn bad_input_names_what_is_missing() {
        let err = |r: Result<EvalSummary, FigureError>| r.expect_err("bad").to_string();
        assert!(err(EvalSummary::from_json("{")).contains("not JSON"));
        assert!(err(EvalSummary::from_json("[]")).contains("no `modes` array"));
        assert!(matches!(EvalSummary::from_json(r#"{"modes": []}"#), Err(FigureError::Empty(_))));
        let no_mean = SUMMARY.replacen("\"mean_utility\": 18.0,", "", 1);
        let e = err(EvalSummary::from_json(&no_mean));
        assert!(e.contains("modes[1]") && e.contains("no `mean_utility`"), "{e}");
        let text_mean = SUMMARY.replacen("\"mean_utility\": 18.0", "\"mean_utility\": \"18\"", 1);
        assert!(err(EvalSummary::from_json(&text_mean)).contains("not a finite number"));
        let bad_ci = SUMMARY.replacen("[0.31, 0.86]", "[0.9, 0.1]", 1);
        let e = err(EvalSummary::from_json(&bad_ci));
        assert!(e.contains("modes[1]") && e.contains("success_interval95"), "{e}");
        let bad_pair = SUMMARY.replacen("\"mean_difference\": -2.0,", "", 1);
        let e = err(EvalSummary::from_json(&bad_pair));
        assert!(e.contains("paired[0]") && e.contains("mean_difference"), "{e}");
        let over = SUMMARY.replacen("\"success_ratio\": 0.75", "\"success_ratio\": 1.5", 1);
        assert!(RatiosFigure::from_json(&over).is_err());
        let only_deadline = r#"{"modes": [{"mode": "upom", "deadline_s": 0.1,
            "mean_utility": 1.0, "success_ratio": 1.0, "retry_ratio": 0.0}]}"#;
        assert!(matches!(UtilityFigure::from_json(only_deadline), Err(FigureError::Empty(_))));

        let e = RegretSeries::from_jsonl("r", "{\"rollouts\":10,\"mean_regret\":0.1,\"se\":0.0}\n{\"rollouts\":100,\"mean_regret\":0.1}")
            .expect_err("no se");
        assert!(e.to_string().contains("line 2") && e.to_string().contains("`se`"), "{e}");
        assert!(RegretSeries::from_jsonl("r", "nope")
            .expect_err("x")
            .to_string()
            .contains("line 1"));
        assert!(matches!(RegretSeries::from_jsonl("r", "\n"), Err(FigureError::Empty(_))));
        let neg = "{\"rollouts\":10,\"mean_regret\":-0.1,\"se\":0.0}";
        assert!(RegretSeries::from_jsonl("r", neg).is_err());
    }

    #[test]
    fn axis_numbers_read_well() {
        assert_eq!(thousands(10_000.0), "10,000");
        assert_eq!(thousands(100.0), "100");
        assert_eq!(thousands(1_234_567.0), "1,234,567");
        assert_eq!(thousands(0.5), "0.5");
        assert_eq!(short(std::f64::consts::SQRT_2), "1.41");
        assert_eq!(short(15.0), "15");
        assert_eq!(power_of_ten(1000.0), "1,000");
        assert_eq!(power_of_ten(0.001), "0.001");
        assert_eq!(power_of_ten(200.0), "");
        assert_eq!(power_of_ten(0.0), "");
        // Padded, and holding a power of ten to label.
        let (a, b) = log_range(10.0, 10_000.0, 1.6);
        assert!((a - 6.25).abs() < 1e-9 && (b - 16_000.0).abs() < 1e-6);
        let (a, b) = log_range(30.0, 40.0, 1.2);
        assert!(a <= 10.0 && b >= 40.0, "{a} {b}");
    }
}
