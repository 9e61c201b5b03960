//! The accepted range of every numeric field of a scenario file, in one
//! table: the checks read it, `RELIABILITY.md` prints it (with the `rae`
//! command's flags), and a test walks it (a value just inside and just
//! outside each range).
//!
//! Bounds say what can be meant, not what is typical: a value outside is
//! physically impossible, breaks the model, or is a typo by orders of
//! magnitude. Rules between fields (c1 + c2 = 1, far beyond near, tables
//! that do not overlap, ...) are checked where the fields are read, and
//! listed in `RELIABILITY.md`.

/// One end of a range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Bound {
    /// The value itself is allowed.
    Closed(f64),
    /// Only values beyond it are allowed.
    Open(f64),
}

impl Bound {
    /// The bound's value.
    pub fn value(self) -> f64 {
        match self {
            Bound::Closed(v) | Bound::Open(v) => v,
        }
    }
}

/// Whether a field holds reals or whole numbers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A real number (TOML float or integer).
    Real,
    /// A whole number (TOML integer).
    Integer,
}

/// The accepted range of one numeric field.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FieldRange {
    /// The field as written in errors, with `[]` for any index
    /// (`objects[].reward`, `perception.pan_set[]`).
    pub field: &'static str,
    /// Real or whole.
    pub kind: Kind,
    /// Lowest value.
    pub min: Bound,
    /// Highest value.
    pub max: Bound,
    /// Unit, for people.
    pub unit: &'static str,
}

impl FieldRange {
    /// Whether `x` is in range (NaN never is).
    pub fn contains(&self, x: f64) -> bool {
        let lo = match self.min {
            Bound::Closed(v) => x >= v,
            Bound::Open(v) => x > v,
        };
        let hi = match self.max {
            Bound::Closed(v) => x <= v,
            Bound::Open(v) => x < v,
        };
        lo && hi
    }

    /// The range in interval notation, `[0, 1]`, `(0, 3600]`.
    pub fn interval(&self) -> String {
        let (l, lv) = match self.min {
            Bound::Closed(v) => ('[', v),
            Bound::Open(v) => ('(', v),
        };
        let (h, hv) = match self.max {
            Bound::Closed(v) => (']', v),
            Bound::Open(v) => (')', v),
        };
        format!("{l}{}, {}{h}", number(lv), number(hv))
    }
}

/// A number as the table prints it (shortest text that reads back exactly).
pub fn number(v: f64) -> String {
    if v == v.trunc() && v.abs() < 1e15 {
        format!("{}", v as i64)
    } else {
        format!("{v}")
    }
}

use Bound::{Closed as C, Open as O};
use Kind::{Integer as I, Real as R};

const fn f(
    field: &'static str,
    kind: Kind,
    min: Bound,
    max: Bound,
    unit: &'static str,
) -> FieldRange {
    FieldRange { field, kind, min, max, unit }
}

/// A lab is at most this far from its origin, metres: the bound the
/// domain's own checks use for every pose.
const LAB_RADIUS_M: f64 = crate::check::LAB_BOUND_M;
/// Longest duration any setting may have, seconds (a bit over 11 days).
pub const MAX_DURATION_S: f64 = 1.0e6;
/// Longest single command time, seconds (an hour).
pub const MAX_COMMAND_S: f64 = 3600.0;

/// Largest spread (σ of the log) of a sampled time: a factor of e^5 (150)
/// either way is nonsense already.
pub const MAX_SPREAD: f64 = 5.0;
/// Largest reward of one object.
pub const MAX_REWARD: f64 = 1.0e6;
/// A full turn in radians (headings are accepted within one turn each way).
pub const TURN: f64 = std::f64::consts::TAU;

/// Every numeric field of a scenario file and its accepted range.
pub const FIELD_RANGES: &[FieldRange] = &[
    f("limit", R, O(0.0), C(MAX_DURATION_S), "s"),
    f("start.x", R, C(-LAB_RADIUS_M), C(LAB_RADIUS_M), "m"),
    f("start.y", R, C(-LAB_RADIUS_M), C(LAB_RADIUS_M), "m"),
    f("start.theta", R, C(-TURN), C(TURN), "rad"),
    f("utility.c1", R, C(0.0), C(1.0), "-"),
    f("utility.c2", R, C(0.0), C(1.0), "-"),
    f("utility.k", R, C(0.0), C(10.0), "1/s"),
    f("utility.eta", R, O(0.0), C(MAX_DURATION_S), "s"),
    f("planner.rollouts", I, C(1.0), C(upom::MAX_ROLLOUTS as f64), "rollouts"),
    f("planner.depth", I, C(1.0), C(100_000.0), "steps"),
    f("planner.exploration", R, C(0.0), C(1.0e6), "utility"),
    f("planner.workers", I, C(1.0), C(upom::MAX_WORKERS as f64), "threads"),
    f("planner.deadline_s", R, O(0.0), C(upom::MAX_DEADLINE_S), "s"),
    f("planner.forgetting", R, C(0.0), O(1.0), "per observation"),
    f("estimates.speed", R, O(0.0), C(5.0), "m/s"),
    f("estimates.drive_overhead", R, C(0.0), C(MAX_COMMAND_S), "s"),
    f("estimates.nav_success", R, C(0.0), C(1.0), "probability"),
    f("estimates.arm_time", R, O(0.0), C(MAX_COMMAND_S), "s"),
    f("estimates.perceive_time", R, O(0.0), C(MAX_COMMAND_S), "s"),
    f("estimates.read_time", R, O(0.0), C(MAX_COMMAND_S), "s"),
    f("estimates.grasp_time", R, O(0.0), C(MAX_COMMAND_S), "s"),
    f("estimates.place_time", R, O(0.0), C(MAX_COMMAND_S), "s"),
    f("estimates.store_time", R, O(0.0), C(MAX_COMMAND_S), "s"),
    f("estimates.place_success", R, C(0.0), C(1.0), "probability"),
    f("estimates.loaded_box_grasp", R, C(0.0), C(1.0), "factor"),
    f("estimates.resume_per_wait", R, C(0.0), C(1.0), "probability"),
    f("estimates.wait_time", I, C(1.0), C(MAX_COMMAND_S), "s"),
    f("estimates.read_detect", R, C(0.0), C(1.0), "probability"),
    f("estimates.table_detect", R, C(0.0), C(1.0), "probability"),
    f("estimates.stays", R, C(0.0), C(1.0), "probability"),
    f("estimates.prior_on_tables", R, C(0.0), C(1.0), "probability"),
    f("estimates.side_visible", R, C(0.0), C(1.0), "probability"),
    f("estimates.speed_spread", R, C(0.0), C(MAX_SPREAD), "σ of ln"),
    f("estimates.arm_time_spread", R, C(0.0), C(MAX_SPREAD), "σ of ln"),
    f("estimates.perceive_time_spread", R, C(0.0), C(MAX_SPREAD), "σ of ln"),
    f("estimates.read_time_spread", R, C(0.0), C(MAX_SPREAD), "σ of ln"),
    f("estimates.grasp_time_spread", R, C(0.0), C(MAX_SPREAD), "σ of ln"),
    f("estimates.place_time_spread", R, C(0.0), C(MAX_SPREAD), "σ of ln"),
    f("estimates.store_time_spread", R, C(0.0), C(MAX_SPREAD), "σ of ln"),
    f("perception.hfov_deg", R, O(0.0), O(180.0), "deg"),
    f("perception.vfov_deg", R, O(0.0), O(180.0), "deg"),
    f("perception.near", R, O(0.0), C(10.0), "m"),
    f("perception.far", R, O(0.0), C(100.0), "m"),
    f("perception.d_max", R, O(0.0), C(100.0), "m"),
    // The Mobipick's joint limits: shoulder pan +-180, shoulder lift -180..42.4.
    f("perception.pan_set[]", I, C(-180.0), C(180.0), "deg"),
    f("perception.lift_set[]", I, C(-180.0), C(42.0), "deg"),
    f("perception.scan_joints_deg[]", R, C(-360.0), C(360.0), "deg"),
    f("perception.base_standoff", R, O(0.0), C(10.0), "m"),
    f("perception.scan_standoff", R, O(0.0), C(20.0), "m"),
    f("truth.speed", R, O(0.0), C(5.0), "m/s"),
    f("truth.drive_overhead", R, C(0.0), C(MAX_COMMAND_S), "s"),
    f("truth.nav_failure", R, C(0.0), C(1.0), "probability"),
    f("truth.localization_noise", R, C(0.0), C(1.0), "m"),
    f("truth.heading_noise", R, C(0.0), C(std::f64::consts::PI), "rad"),
    f("truth.scan_noise", R, C(0.0), C(1.0), "m"),
    f("truth.fine_noise", R, C(0.0), C(1.0), "m"),
    f("truth.detect_range", R, O(0.0), C(100.0), "m"),
    f("truth.duration_jitter", R, C(0.0), C(1.0), "fraction"),
    f("truth.arm_time", R, O(0.0), C(MAX_COMMAND_S), "s"),
    f("truth.perceive_time", R, O(0.0), C(MAX_COMMAND_S), "s"),
    f("truth.read_time", R, O(0.0), C(MAX_COMMAND_S), "s"),
    f("truth.grasp_time", R, O(0.0), C(MAX_COMMAND_S), "s"),
    f("truth.place_time", R, O(0.0), C(MAX_COMMAND_S), "s"),
    f("truth.store_time", R, O(0.0), C(MAX_COMMAND_S), "s"),
    f("truth.place_success", R, C(0.0), C(1.0), "probability"),
    f("truth.grasp_error_penalty", R, C(0.0), C(100.0), "1/m"),
    f("truth.loaded_box_grasp", R, C(0.0), C(1.0), "factor"),
    f("tables[].x", R, C(-LAB_RADIUS_M), C(LAB_RADIUS_M), "m"),
    f("tables[].y", R, C(-LAB_RADIUS_M), C(LAB_RADIUS_M), "m"),
    f("tables[].yaw_deg", R, C(-360.0), C(360.0), "deg"),
    f("tables[].depth", R, O(0.0), C(20.0), "m"),
    f("tables[].width", R, O(0.0), C(20.0), "m"),
    f("tables[].height", R, O(0.0), C(3.0), "m"),
    f("objects[].reward", R, C(0.0), C(MAX_REWARD), "utility"),
    f("objects[].success", R, C(0.0), C(1.0), "probability"),
    f("objects[].grasp", R, C(0.0), C(1.0), "probability"),
    f("objects[].visibility", R, C(0.0), C(1.0), "factor"),
    f("objects[].angle_sensitivity", R, C(0.0), C(100.0), "-"),
    f("objects[].best_distance", R, C(0.1), C(10.0), "m"),
    f("objects[].size[]", R, O(0.0), C(5.0), "m"),
    f("objects[].x", R, C(-10.0), C(10.0), "m"),
    f("objects[].y", R, C(-10.0), C(10.0), "m"),
    f("objects[].yaw_deg", R, C(-360.0), C(360.0), "deg"),
    f("faults[].count", I, C(1.0), C(1000.0), "drives"),
    f("faults[].at", R, C(0.0), C(MAX_DURATION_S), "s"),
    f("faults[].duration", R, O(0.0), C(MAX_DURATION_S), "s"),
    f("events[].at", R, C(0.0), C(MAX_DURATION_S), "s"),
    f("events[].duration", R, O(0.0), C(MAX_DURATION_S), "s"),
];

/// The range of a field, by its pattern (`objects[].reward`).
pub fn range_of(pattern: &str) -> Option<&'static FieldRange> {
    FIELD_RANGES.iter().find(|r| r.field == pattern)
}

/// The pattern of a concrete field: every index becomes `[]`
/// (`objects[2].size[0]` -> `objects[].size[]`).
pub fn pattern_of(field: &str) -> String {
    let mut out = String::with_capacity(field.len());
    let mut in_index = false;
    for ch in field.chars() {
        match ch {
            '[' => {
                in_index = true;
                out.push('[');
            }
            ']' => {
                in_index = false;
                out.push(']');
            }
            _ if in_index => {}
            _ => out.push(ch),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn patterns_drop_indices() {
        assert_eq!(pattern_of("objects[2].size[0]"), "objects[].size[]");
        assert_eq!(pattern_of("limit"), "limit");
        assert!(range_of("objects[].reward").is_some());
    }

    #[test]
    fn every_field_appears_once_and_its_bounds_are_ordered() {
        for (i, r) in FIELD_RANGES.iter().enumerate() {
            assert!(r.min.value() < r.max.value(), "{}", r.field);
            assert!(FIELD_RANGES[..i].iter().all(|o| o.field != r.field), "{} twice", r.field);
        }
    }

    #[test]
    fn bounds_are_open_or_closed() {
        let r = range_of("limit").expect("listed");
        assert!(!r.contains(0.0) && r.contains(1e-9) && r.contains(MAX_DURATION_S));
        assert!(!r.contains(f64::NAN) && !r.contains(f64::INFINITY));
        assert_eq!(r.interval(), "(0, 1000000]");
    }
}
