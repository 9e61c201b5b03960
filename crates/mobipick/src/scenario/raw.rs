//! The scenario file as written (spans kept for error lines) and the
//! checks of its settings; `Scenario::parse` turns it into a [`Scenario`].
//!
//! [`Scenario`]: super::Scenario

use super::ranges::{pattern_of, range_of};
use super::{PlannerSpec, ScenarioError, Truth};
use crate::config::{Estimates, Perception};
use crate::types::ObjectClass;
use serde::Deserialize;
use toml::Spanned;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawScenario {
    pub(super) trial: Spanned<String>,
    pub(super) name: Spanned<String>,
    #[serde(default)]
    pub(super) seed: u64,
    #[serde(default)]
    pub(super) methods: crate::config::Methods,
    #[serde(default)]
    pub(super) explore: Option<Spanned<crate::config::Exploration>>,
    pub(super) utility: Spanned<RawUtility>,
    pub(super) limit: Spanned<f64>,
    #[serde(default)]
    pub(super) planner: PlannerSpec,
    pub(super) start: RawPose,
    #[serde(default)]
    pub(super) estimates: Estimates,
    #[serde(default)]
    pub(super) perception: Perception,
    #[serde(default)]
    pub(super) truth: Truth,
    pub(super) tables: Vec<RawTable>,
    pub(super) objects: Vec<RawObject>,
    #[serde(default)]
    pub(super) faults: Vec<Spanned<RawFault>>,
    #[serde(default)]
    pub(super) events: Vec<Spanned<super::events::RawEvent>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawUtility {
    pub(super) c1: f64,
    pub(super) c2: f64,
    pub(super) k: f64,
    pub(super) eta: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawPose {
    pub(super) x: f64,
    pub(super) y: f64,
    #[serde(default)]
    pub(super) theta: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawTable {
    pub(super) name: Spanned<String>,
    pub(super) x: Spanned<f64>,
    pub(super) y: Spanned<f64>,
    #[serde(default = "zero")]
    pub(super) yaw_deg: Spanned<f64>,
    pub(super) depth: Spanned<f64>,
    pub(super) width: Spanned<f64>,
    #[serde(default = "default_height")]
    pub(super) height: Spanned<f64>,
    #[serde(default)]
    pub(super) target: bool,
    /// Other sides the base can stand at.
    #[serde(default = "no_sides")]
    pub(super) sides: Spanned<Vec<crate::types::Side>>,
}

fn no_sides() -> Spanned<Vec<crate::types::Side>> {
    Spanned::new(0..0, Vec::new())
}

fn default_height() -> Spanned<f64> {
    Spanned::new(0..0, 0.72)
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawObject {
    pub(super) name: Spanned<String>,
    pub(super) class: ObjectClass,
    pub(super) reward: Option<Spanned<f64>>,
    pub(super) success: Spanned<f64>,
    pub(super) size: Option<Spanned<[f64; 3]>>,
    pub(super) table: Spanned<String>,
    pub(super) x: Spanned<f64>,
    pub(super) y: Spanned<f64>,
    /// Degrees from facing the robot's side of the table.
    #[serde(default = "zero")]
    pub(super) yaw_deg: Spanned<f64>,
    pub(super) grasp: Spanned<f64>,
    #[serde(default = "one")]
    pub(super) visibility: Spanned<f64>,
    #[serde(default = "zero")]
    pub(super) angle_sensitivity: Spanned<f64>,
    #[serde(default = "best_distance")]
    pub(super) best_distance: Spanned<f64>,
}

fn zero() -> Spanned<f64> {
    Spanned::new(0..0, 0.0)
}

fn one() -> Spanned<f64> {
    Spanned::new(0..0, 1.0)
}

fn best_distance() -> Spanned<f64> {
    Spanned::new(0..0, 1.0)
}

/// A fault as written: one flat table, so that the parser keeps each
/// field's position (a tagged enum would buffer it away) and a wrong type
/// is reported on its own line, naming its field.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFaultFields {
    kind: FaultKind,
    table: Option<String>,
    count: Option<u32>,
    after_explore: Option<bool>,
    at: Option<f64>,
    duration: Option<f64>,
}

#[derive(Deserialize)]
#[serde(rename_all = "snake_case")]
enum FaultKind {
    Navigation,
    EStop,
}

impl TryFrom<RawFaultFields> for RawFault {
    type Error = String;

    fn try_from(f: RawFaultFields) -> Result<RawFault, String> {
        let needs =
            |what: &str, field: &str| format!("missing field `{field}` (of a `{what}` fault)");
        let refuses =
            |what: &str, field: &str| format!("unknown field `{field}` (of a `{what}` fault)");
        match f.kind {
            FaultKind::Navigation => {
                if f.at.is_some() {
                    return Err(refuses("navigation", "at"));
                }
                if f.duration.is_some() {
                    return Err(refuses("navigation", "duration"));
                }
                Ok(RawFault::Navigation {
                    table: f.table.ok_or_else(|| needs("navigation", "table"))?,
                    count: f.count.ok_or_else(|| needs("navigation", "count"))?,
                    after_explore: f.after_explore.unwrap_or(false),
                })
            }
            FaultKind::EStop => {
                for (field, given) in [
                    ("table", f.table.is_some()),
                    ("count", f.count.is_some()),
                    ("after_explore", f.after_explore.is_some()),
                ] {
                    if given {
                        return Err(refuses("e_stop", field));
                    }
                }
                Ok(RawFault::EStop {
                    at: f.at.ok_or_else(|| needs("e_stop", "at"))?,
                    duration: f.duration.ok_or_else(|| needs("e_stop", "duration"))?,
                })
            }
        }
    }
}

#[derive(Deserialize)]
#[serde(try_from = "RawFaultFields")]
pub(super) enum RawFault {
    Navigation {
        table: String,
        count: u32,
        #[serde(default)]
        after_explore: bool,
    },
    EStop {
        at: f64,
        duration: f64,
    },
}

impl Default for RawPose {
    fn default() -> Self {
        RawPose { x: 0.0, y: 0.0, theta: 0.0 }
    }
}

pub(super) struct Checker<'s> {
    pub(super) file: String,
    pub(super) text: &'s str,
    /// Byte offsets of the text's line ends: a span's line by binary
    /// search, so that checking a file is linear in its size (counting
    /// newlines per field made 16,000 events take 16 s).
    newlines: Vec<usize>,
}

impl<'s> Checker<'s> {
    /// A checker of `text`, naming `file` in its errors.
    pub(super) fn new(file: &str, text: &'s str) -> Checker<'s> {
        let newlines =
            text.bytes().enumerate().filter(|(_, b)| *b == b'\n').map(|(i, _)| i).collect();
        Checker { file: file.to_string(), text, newlines }
    }

    pub(super) fn line(&self, span: std::ops::Range<usize>) -> usize {
        if span.start == 0 && span.end == 0 {
            return 0;
        }
        let at = span.start.min(self.text.len());
        // Newlines before `at` (a newline at `at` itself ends this line).
        self.newlines.partition_point(|&n| n < at) + 1
    }

    pub(super) fn invalid<T>(
        &self,
        field: impl Into<String>,
        span: std::ops::Range<usize>,
        message: impl Into<String>,
    ) -> Result<T, ScenarioError> {
        Err(ScenarioError::Invalid {
            file: self.file.clone(),
            line: self.line(span),
            field: field.into(),
            message: message.into(),
        })
    }

    /// The line of `key = ...` inside `[section]` (the header's line if the
    /// key is not written there, 0 if the section is absent).
    pub(super) fn key_line(&self, section: &str, key: &str) -> usize {
        let header = format!("[{section}]");
        let mut in_section = false;
        let mut header_line = 0;
        for (i, line) in self.text.lines().enumerate() {
            let t = line.trim();
            if t.starts_with('[') {
                in_section = t.starts_with(&header);
                if in_section {
                    header_line = i + 1;
                }
                continue;
            }
            if in_section {
                if let Some(rest) = t.strip_prefix(key) {
                    if rest.trim_start().starts_with('=') {
                        return i + 1;
                    }
                }
            }
        }
        header_line
    }

    /// The line of the `n`-th (0-based) `[[name]]` header, else of a
    /// top-level `name = ...`, else 0.
    pub(super) fn array_line(&self, name: &str, n: usize) -> usize {
        let header = format!("[[{name}]]");
        let headers = self.text.lines().enumerate().filter(|(_, l)| l.trim().starts_with(&header));
        if let Some((i, _)) = headers.clone().nth(n).or_else(|| headers.last()) {
            return i + 1;
        }
        self.text
            .lines()
            .position(|l| {
                l.trim().strip_prefix(name).is_some_and(|r| r.trim_start().starts_with('='))
            })
            .map_or(0, |i| i + 1)
    }

    /// The field written on `line` (1-based), as a path: `planner.rollouts`,
    /// `objects[2].x`; `None` when the line assigns no key.
    pub(super) fn field_on_line(&self, line: usize) -> Option<String> {
        let lines: Vec<&str> = self.text.lines().collect();
        let here = lines.get(line.checked_sub(1)?)?.trim();
        let key = here.split_once('=')?.0.trim().trim_matches('"');
        if key.is_empty() || key.starts_with('[') || key.starts_with('#') {
            return None;
        }
        for (i, l) in lines[..line - 1].iter().enumerate().rev() {
            let t = l.trim();
            if let Some(name) = t.strip_prefix("[[").and_then(|r| r.split_once("]]")).map(|p| p.0) {
                let name = name.trim();
                let header = format!("[[{name}]]");
                let index = lines[..i].iter().filter(|l| l.trim().starts_with(&header)).count();
                return Some(format!("{name}[{index}].{key}"));
            }
            if let Some(name) = t.strip_prefix('[').and_then(|r| r.split_once(']')).map(|p| p.0) {
                return Some(format!("{}.{key}", name.trim()));
            }
        }
        Some(key.to_string())
    }

    pub(super) fn bad<T>(
        &self,
        section: &str,
        key: &str,
        message: impl Into<String>,
    ) -> Result<T, ScenarioError> {
        Err(ScenarioError::Invalid {
            file: self.file.clone(),
            line: self.key_line(section, key),
            field: format!("{section}.{key}"),
            message: message.into(),
        })
    }

    /// Check `x` against the range listed for `field` in
    /// [`super::ranges::FIELD_RANGES`], blaming `line`.
    pub(super) fn range_at(&self, field: &str, x: f64, line: usize) -> Result<f64, ScenarioError> {
        let invalid = |message: String| ScenarioError::Invalid {
            file: self.file.clone(),
            line,
            field: field.to_string(),
            message,
        };
        let Some(r) = range_of(&pattern_of(field)) else {
            return Err(invalid("no accepted range is listed for this field (a bug)".into()));
        };
        if !r.contains(x) {
            return Err(invalid(format!("must be in {} {}, got {x}", r.interval(), r.unit)));
        }
        Ok(x)
    }

    /// [`Checker::range_at`] on the line of a spanned value.
    pub(super) fn range(&self, field: &str, v: &Spanned<f64>) -> Result<f64, ScenarioError> {
        self.range_at(field, *v.get_ref(), self.line(v.span()))
    }

    /// [`Checker::range_at`] on the line of a spanned value, or of `fallback`
    /// for a value the file does not write (a default).
    pub(super) fn range_or(
        &self,
        field: &str,
        v: &Spanned<f64>,
        fallback: std::ops::Range<usize>,
    ) -> Result<f64, ScenarioError> {
        let span = if v.span() == (0..0) { fallback } else { v.span() };
        self.range_at(field, *v.get_ref(), self.line(span))
    }

    /// [`Checker::range_at`] for `key` of `[section]`.
    fn key_range(&self, section: &str, key: &str, x: f64) -> Result<f64, ScenarioError> {
        self.range_at(&format!("{section}.{key}"), x, self.key_line(section, key))
    }
}

/// Check the settings sections: each bad value named with its line.
pub(super) fn check_settings(ck: &Checker<'_>, raw: &RawScenario) -> Result<(), ScenarioError> {
    // Fixed-length arrays: the parser would drop extra values silently.
    if let Ok(doc) = ck.text.parse::<toml::Table>() {
        let perception = doc.get("perception").and_then(|v| v.as_table());
        for (key, len) in [("default_view", 2), ("scan_view", 2), ("scan_joints_deg", 6)] {
            let given = perception.and_then(|t| t.get(key)).and_then(|v| v.as_array());
            if let Some(a) = given.filter(|a| a.len() != len) {
                return ck.bad(
                    "perception",
                    key,
                    format!("needs exactly {len} values, got {}", a.len()),
                );
            }
        }
    }
    let p = &raw.perception;
    for (key, set) in [("pan_set", &p.pan_set), ("lift_set", &p.lift_set)] {
        if set.is_empty() {
            return ck.bad("perception", key, "needs at least one value (degrees)");
        }
        let line = ck.key_line("perception", key);
        for (i, &v) in set.iter().enumerate() {
            ck.range_at(&format!("perception.{key}[{i}]"), f64::from(v), line)?;
        }
        let mut sorted = set.clone();
        sorted.sort_unstable();
        sorted.dedup();
        if sorted.len() != set.len() {
            return ck.bad("perception", key, "lists a value twice");
        }
    }
    let views = p.pan_set.len() * p.lift_set.len();
    if views > super::MAX_VIEWS {
        return ck.bad(
            "perception",
            "lift_set",
            format!(
                "{} pan x {} lift values make {views} camera views; at most {} are accepted (each perception may walk them all)",
                p.pan_set.len(),
                p.lift_set.len(),
                super::MAX_VIEWS
            ),
        );
    }
    let line = ck.key_line("perception", "scan_joints_deg");
    for (i, &v) in p.scan_joints_deg.iter().enumerate() {
        ck.range_at(&format!("perception.scan_joints_deg[{i}]"), v, line)?;
    }
    let (pan, lift) = p.default_view;
    if !p.pan_set.contains(&pan) || !p.lift_set.contains(&lift) {
        return ck.bad(
            "perception",
            "default_view",
            format!("({pan}, {lift}) is not a view of `pan_set` x `lift_set`"),
        );
    }
    let joints = (p.scan_joints_deg[0], p.scan_joints_deg[1]);
    if (f64::from(p.scan_view.0), f64::from(p.scan_view.1)) != joints {
        return ck.bad(
            "perception",
            "scan_view",
            format!(
                "({}, {}) must name the scan posture's pan and lift, `scan_joints_deg` = \
                 ({}, {}, ...)",
                p.scan_view.0, p.scan_view.1, joints.0, joints.1
            ),
        );
    }
    for (key, v) in [
        ("hfov_deg", p.hfov_deg),
        ("vfov_deg", p.vfov_deg),
        ("near", p.near),
        ("far", p.far),
        ("d_max", p.d_max),
        ("base_standoff", p.base_standoff),
        ("scan_standoff", p.scan_standoff),
    ] {
        ck.key_range("perception", key, v)?;
    }
    if p.far <= p.near {
        return ck.bad(
            "perception",
            "far",
            format!("must be beyond near ({}), got {}", p.near, p.far),
        );
    }
    let pl = &raw.planner;
    for (key, v) in [
        ("rollouts", f64::from(pl.rollouts)),
        ("depth", f64::from(pl.depth)),
        ("workers", pl.workers as f64),
        ("exploration", pl.exploration),
        ("forgetting", pl.forgetting),
    ] {
        ck.key_range("planner", key, v)?;
    }
    if let Some(d) = pl.deadline_s {
        ck.key_range("planner", "deadline_s", d)?;
    }
    let e = &raw.estimates;
    let t = &raw.truth;
    let values = [
        ("estimates", "speed", e.speed),
        ("estimates", "drive_overhead", e.drive_overhead),
        ("estimates", "nav_success", e.nav_success),
        ("estimates", "arm_time", e.arm_time),
        ("estimates", "perceive_time", e.perceive_time),
        ("estimates", "read_time", e.read_time),
        ("estimates", "grasp_time", e.grasp_time),
        ("estimates", "place_time", e.place_time),
        ("estimates", "store_time", e.store_time),
        ("estimates", "place_success", e.place_success),
        ("estimates", "loaded_box_grasp", e.loaded_box_grasp),
        ("estimates", "resume_per_wait", e.resume_per_wait),
        ("estimates", "wait_time", f64::from(e.wait_time)),
        ("estimates", "read_detect", e.read_detect),
        ("estimates", "table_detect", e.table_detect),
        ("estimates", "stays", e.stays),
        ("estimates", "prior_on_tables", e.prior_on_tables),
        ("estimates", "side_visible", e.side_visible),
        ("truth", "speed", t.speed),
        ("truth", "drive_overhead", t.drive_overhead),
        ("truth", "nav_failure", t.nav_failure),
        ("truth", "localization_noise", t.localization_noise),
        ("truth", "heading_noise", t.heading_noise),
        ("truth", "scan_noise", t.scan_noise),
        ("truth", "fine_noise", t.fine_noise),
        ("truth", "detect_range", t.detect_range),
        ("truth", "duration_jitter", t.duration_jitter),
        ("truth", "arm_time", t.arm_time),
        ("truth", "perceive_time", t.perceive_time),
        ("truth", "read_time", t.read_time),
        ("truth", "grasp_time", t.grasp_time),
        ("truth", "place_time", t.place_time),
        ("truth", "store_time", t.store_time),
        ("truth", "place_success", t.place_success),
        ("truth", "grasp_error_penalty", t.grasp_error_penalty),
        ("truth", "loaded_box_grasp", t.loaded_box_grasp),
    ];
    for (section, key, v) in values {
        ck.key_range(section, key, v)?;
    }
    // The spreads the models sample times from, when given.
    let spreads = [
        ("speed_spread", e.speed_spread),
        ("arm_time_spread", e.arm_time_spread),
        ("perceive_time_spread", e.perceive_time_spread),
        ("read_time_spread", e.read_time_spread),
        ("grasp_time_spread", e.grasp_time_spread),
        ("place_time_spread", e.place_time_spread),
        ("store_time_spread", e.store_time_spread),
    ];
    for (key, v) in spreads {
        if let Some(v) = v {
            ck.key_range("estimates", key, v)?;
        }
    }
    // `start = { x = .. }` on one line, or a `[start]` section.
    let start_line = ck
        .text
        .lines()
        .position(|l| {
            l.trim_start().strip_prefix("start").is_some_and(|r| r.trim_start().starts_with('='))
        })
        .map_or(0, |i| i + 1);
    for (key, v) in [("x", raw.start.x), ("y", raw.start.y), ("theta", raw.start.theta)] {
        let line = match ck.key_line("start", key) {
            0 => start_line,
            n => n,
        };
        ck.range_at(&format!("start.{key}"), v, line)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::{Scenario, ScenarioError};

    const TRIAL_1_1: &str = include_str!("../../../../scenarios/1.1-box-used.toml");

    /// Trial 1.1 with `line` added at the top of its `[planner]` section.
    fn with_planner_line(line: &str) -> String {
        assert!(TRIAL_1_1.contains("\n[planner]\n"), "trial 1.1 has a planner section");
        TRIAL_1_1.replacen("\n[planner]\n", &format!("\n[planner]\n{line}\n"), 1)
    }

    /// `key = "value"` in trial 1.1's `[planner]`: parsed, or the parse
    /// error's line and message.
    fn planner_value(key: &str, value: &str) -> Result<Scenario, (usize, usize, String)> {
        let text = with_planner_line(&format!("{key} = \"{value}\""));
        let want = text.lines().position(|l| l.starts_with(key)).map_or(0, |i| i + 1);
        match Scenario::parse("1.1.toml", &text) {
            Ok(sc) => Ok(sc),
            Err(ScenarioError::Parse { line, message, .. }) => Err((line, want, message)),
            Err(other) => panic!("{key} = {value}: not a parse error: {other}"),
        }
    }

    /// `[planner] key` takes each of `named` to its value (read back by
    /// `get`), and refuses `bad` on its line naming the accepted names.
    fn two_names<T: PartialEq + std::fmt::Debug>(
        key: &str,
        named: [(&str, T); 2],
        bad: &str,
        get: impl Fn(&Scenario) -> T,
    ) {
        for (name, want) in named.iter() {
            let sc = planner_value(key, name).expect("a named value parses");
            assert_eq!(&get(&sc), want, "{key} = {name}");
        }
        let (line, want, message) = planner_value(key, bad).expect_err("refused");
        assert_eq!(line, want, "{message}");
        for (name, _) in named {
            assert!(message.contains(&format!("`{name}`")), "{message}");
        }
    }

    #[test]
    fn outcome_keys_and_the_depth_cut_are_planner_settings_of_two_names() {
        let sc = Scenario::parse("1.1.toml", TRIAL_1_1).expect("the shipped trial parses");
        assert_eq!(sc.planner.outcome_keys, upom::Settings::default().outcome_keys, "the default");
        assert_eq!(sc.planner.depth_cut, upom::DepthCut::AnyStep, "today's rule by default");
        let keys = [("label", upom::OutcomeKeys::Label), ("state", upom::OutcomeKeys::State)];
        two_names("outcome_keys", keys, "hash", |sc| sc.planner.outcome_keys);
        let cuts =
            [("any_step", upom::DepthCut::AnyStep), ("task_entry", upom::DepthCut::TaskEntry)];
        two_names("depth_cut", cuts, "tasks", |sc| sc.planner.depth_cut);
    }

    #[test]
    fn the_ucb_rule_is_raw_unless_the_file_names_another() {
        let sc = Scenario::parse("1.1.toml", TRIAL_1_1).expect("the shipped trial parses");
        assert_eq!((sc.planner.ucb, sc.planner.exploration), (upom::Ucb::Raw, 15.0));
        let text = with_planner_line(r#"ucb = "normalised""#);
        let sc = Scenario::parse("1.1.toml", &text).expect("a named rule parses");
        assert_eq!(sc.planner.ucb, upom::Ucb::Normalised);
        let text = with_planner_line(r#"ucb = "normalized""#);
        let err = Scenario::parse("1.1.toml", &text).expect_err("only the two names");
        let line = text.lines().position(|l| l.starts_with("ucb")).map(|i| i + 1);
        match &err {
            ScenarioError::Parse { line: at, message, .. } => {
                assert_eq!(Some(*at), line, "{err}");
                assert!(message.contains("raw") && message.contains("normalised"), "{err}");
            }
            other => panic!("not a parse error: {other}"),
        }
    }
}
