//! The scenario file as written (spans kept for error lines) and the
//! checks of its settings; `Scenario::parse` turns it into a [`Scenario`].
//!
//! [`Scenario`]: super::Scenario

use super::{PlannerSpec, ScenarioError, Truth};
use crate::config::{Estimates, Perception};
use crate::types::ObjectClass;
use serde::Deserialize;
use toml::Spanned;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawScenario {
    pub(super) trial: Spanned<String>,
    pub(super) name: String,
    #[serde(default)]
    pub(super) seed: u64,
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
    pub(super) x: f64,
    pub(super) y: f64,
    #[serde(default)]
    pub(super) yaw_deg: f64,
    pub(super) depth: Spanned<f64>,
    pub(super) width: Spanned<f64>,
    #[serde(default = "default_height")]
    pub(super) height: Spanned<f64>,
    #[serde(default)]
    pub(super) target: bool,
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
    #[serde(default)]
    pub(super) yaw_deg: f64,
    pub(super) grasp: Spanned<f64>,
    #[serde(default = "one")]
    pub(super) visibility: Spanned<f64>,
    #[serde(default)]
    pub(super) angle_sensitivity: f64,
    #[serde(default = "best_distance")]
    pub(super) best_distance: f64,
}

fn one() -> Spanned<f64> {
    Spanned::new(0..0, 1.0)
}

fn best_distance() -> f64 {
    1.0
}

#[derive(Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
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
}

impl Checker<'_> {
    pub(super) fn line(&self, span: std::ops::Range<usize>) -> usize {
        if span.start == 0 && span.end == 0 {
            return 0;
        }
        self.text[..span.start.min(self.text.len())].matches('\n').count() + 1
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

    pub(super) fn finite(&self, field: String, v: &Spanned<f64>) -> Result<f64, ScenarioError> {
        let x = *v.get_ref();
        if x.is_finite() {
            Ok(x)
        } else {
            self.invalid(field, v.span(), format!("must be a finite number, got {x}"))
        }
    }

    pub(super) fn probability(
        &self,
        field: String,
        v: &Spanned<f64>,
    ) -> Result<f64, ScenarioError> {
        let x = *v.get_ref();
        if (0.0..=1.0).contains(&x) {
            Ok(x)
        } else {
            self.invalid(field, v.span(), format!("must be a probability in [0, 1], got {x}"))
        }
    }

    pub(super) fn positive(&self, field: String, v: &Spanned<f64>) -> Result<f64, ScenarioError> {
        let x = *v.get_ref();
        if x.is_finite() && x > 0.0 {
            Ok(x)
        } else {
            self.invalid(field, v.span(), format!("must be a positive number, got {x}"))
        }
    }
}

/// Check the settings sections: each bad value named with its line.
pub(super) fn check_settings(ck: &Checker<'_>, raw: &RawScenario) -> Result<(), ScenarioError> {
    let p = &raw.perception;
    for (key, set) in [("pan_set", &p.pan_set), ("lift_set", &p.lift_set)] {
        if set.is_empty() {
            return ck.bad("perception", key, "needs at least one value (degrees)");
        }
        let mut sorted = set.clone();
        sorted.sort_unstable();
        sorted.dedup();
        if sorted.len() != set.len() {
            return ck.bad("perception", key, "lists a value twice");
        }
    }
    for (key, v) in [("hfov_deg", p.hfov_deg), ("vfov_deg", p.vfov_deg)] {
        if !(v > 0.0 && v < 180.0) {
            return ck.bad("perception", key, format!("must be in (0, 180) degrees, got {v}"));
        }
    }
    if !(p.near.is_finite() && p.near > 0.0) {
        return ck.bad(
            "perception",
            "near",
            format!("must be a positive distance, got {}", p.near),
        );
    }
    if !(p.far.is_finite() && p.far > p.near) {
        return ck.bad(
            "perception",
            "far",
            format!("must be finite and beyond near ({}), got {}", p.near, p.far),
        );
    }
    for (key, v) in
        [("d_max", p.d_max), ("base_standoff", p.base_standoff), ("scan_standoff", p.scan_standoff)]
    {
        if !(v.is_finite() && v > 0.0) {
            return ck.bad("perception", key, format!("must be a positive distance, got {v}"));
        }
    }
    let pl = &raw.planner;
    for (key, v) in [
        ("rollouts", pl.rollouts as u64),
        ("depth", pl.depth as u64),
        ("workers", pl.workers as u64),
    ] {
        if v == 0 {
            return ck.bad("planner", key, "must be at least 1");
        }
    }
    if !(pl.exploration.is_finite() && pl.exploration >= 0.0) {
        return ck.bad("planner", "exploration", format!("must be >= 0, got {}", pl.exploration));
    }
    let e = &raw.estimates;
    let t = &raw.truth;
    let probabilities = [
        ("estimates", "nav_success", e.nav_success),
        ("estimates", "place_success", e.place_success),
        ("estimates", "loaded_box_grasp", e.loaded_box_grasp),
        ("estimates", "resume_per_wait", e.resume_per_wait),
        ("truth", "nav_failure", t.nav_failure),
        ("truth", "place_success", t.place_success),
        ("truth", "loaded_box_grasp", t.loaded_box_grasp),
        ("truth", "duration_jitter", t.duration_jitter),
    ];
    for (section, key, v) in probabilities {
        if !(0.0..=1.0).contains(&v) {
            return ck.bad(section, key, format!("must be in [0, 1], got {v}"));
        }
    }
    let positive = [
        ("estimates", "speed", e.speed),
        ("estimates", "arm_time", e.arm_time),
        ("estimates", "perceive_time", e.perceive_time),
        ("estimates", "read_time", e.read_time),
        ("estimates", "grasp_time", e.grasp_time),
        ("estimates", "place_time", e.place_time),
        ("estimates", "store_time", e.store_time),
        ("truth", "speed", t.speed),
        ("truth", "arm_time", t.arm_time),
        ("truth", "perceive_time", t.perceive_time),
        ("truth", "read_time", t.read_time),
        ("truth", "grasp_time", t.grasp_time),
        ("truth", "place_time", t.place_time),
        ("truth", "store_time", t.store_time),
        ("truth", "detect_range", t.detect_range),
    ];
    for (section, key, v) in positive {
        if !(v.is_finite() && v > 0.0) {
            return ck.bad(section, key, format!("must be a positive number, got {v}"));
        }
    }
    let non_negative = [
        ("estimates", "drive_overhead", e.drive_overhead),
        ("truth", "drive_overhead", t.drive_overhead),
        ("truth", "localization_noise", t.localization_noise),
        ("truth", "heading_noise", t.heading_noise),
        ("truth", "scan_noise", t.scan_noise),
        ("truth", "fine_noise", t.fine_noise),
        ("truth", "grasp_error_penalty", t.grasp_error_penalty),
    ];
    for (section, key, v) in non_negative {
        if !(v.is_finite() && v >= 0.0) {
            return ck.bad(section, key, format!("must be a finite number >= 0, got {v}"));
        }
    }
    if e.wait_time == 0 {
        return ck.bad("estimates", "wait_time", "must be at least 1 second");
    }
    for (key, v) in [("x", raw.start.x), ("y", raw.start.y), ("theta", raw.start.theta)] {
        if !v.is_finite() {
            return Err(ScenarioError::Invalid {
                file: ck.file.clone(),
                line: ck
                    .text
                    .lines()
                    .position(|l| l.trim_start().starts_with("start"))
                    .map_or(0, |i| i + 1),
                field: format!("start.{key}"),
                message: format!("must be a finite number, got {v}"),
            });
        }
    }
    Ok(())
}
