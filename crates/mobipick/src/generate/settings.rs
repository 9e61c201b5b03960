//! What the generator draws from, and the checks that make every draw
//! valid: a setting that could produce a scenario the parser refuses is
//! refused itself, before anything is drawn.

use super::layout::{self, ROBOT_CLEARANCE};
use super::GenerateError;
use crate::config::{Exploration, Methods, Perception};
use crate::scenario::{range_of, PlannerSpec};
use crate::types::{MAX_OBJECTS, MAX_TABLES};
use serde::{Deserialize, Serialize};

/// A closed interval `[min, max]` to draw uniformly from.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Interval<T> {
    /// Lowest value.
    pub min: T,
    /// Highest value.
    pub max: T,
}

/// `Interval { min, max }`, shorter.
const fn between<T>(min: T, max: T) -> Interval<T> {
    Interval { min, max }
}

/// How often each kind of fault is injected.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FaultRates {
    /// Chance per table that drives to it fail 1 to 3 times (a
    /// `navigation` fault, half of them only after exploration).
    pub navigation: f64,
    /// Chance per object that it stands turned away from the front of its
    /// table and its detection collapses off-axis (trial 3.3's form).
    pub perception: f64,
    /// Chance per object that its true grasp success is 5-30 % of what the
    /// expert believes (the expert's `success` does not know).
    pub grasp: f64,
    /// Chance of an e-stop in each third of the time limit (so at most
    /// three, never overlapping).
    pub e_stop: f64,
}

impl Default for FaultRates {
    fn default() -> Self {
        FaultRates { navigation: 0.1, perception: 0.05, grasp: 0.05, e_stop: 0.1 }
    }
}

impl FaultRates {
    /// No faults at all.
    pub const NONE: FaultRates =
        FaultRates { navigation: 0.0, perception: 0.0, grasp: 0.0, e_stop: 0.0 };
}

/// What the scenario generator draws from (every field has a default).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GeneratorSettings {
    /// Number of tables, the target included (at least 2: one source).
    pub tables: Interval<usize>,
    /// Number of tools (objects with a reward; the box comes on top).
    pub tools: Interval<usize>,
    /// Reward of one tool.
    pub reward: Interval<f64>,
    /// True grasp success of an object without a fault; the expert's
    /// `success` is it moved by up to `estimate_gap`.
    pub grasp: Interval<f64>,
    /// Chance that the lab has a box (the KLT box, on a source table).
    pub box_chance: f64,
    /// Side of the square lab centred on the origin, m: the tables and the
    /// start spread over it, so it sets the distances.
    pub lab_size: f64,
    /// Table depth (along the robot's approach), m.
    pub table_depth: Interval<f64>,
    /// Table width, m.
    pub table_width: Interval<f64>,
    /// Chance per table and per other side (left, right, back) that the
    /// base can stand there too.
    pub side_chance: f64,
    /// LIMIT of the collection loop, s; the utility's eta is 50-100 % of it.
    pub limit: Interval<f64>,
    /// True probability that a drive fails on its own (`truth.nav_failure`).
    pub nav_failure: Interval<f64>,
    /// Injected faults.
    pub faults: FaultRates,
    /// Chance per object and per source table of one world event
    /// concerning it: an object moved, appearing late or taken away; a
    /// table blocked for 30-300 s.
    pub event_rate: f64,
    /// How far the planner's estimates may be from the world's truth: a
    /// time or speed is off by a factor up to `1 + gap` either way, a
    /// probability by up to `gap`; 0 makes the estimates exact.
    pub estimate_gap: f64,
    /// The methods the scenarios run.
    pub methods: Methods,
    /// How the learning methods explore (`None`: their default).
    pub explore: Option<Exploration>,
    /// Planner settings written into every scenario.
    pub planner: PlannerSpec,
}

impl Default for GeneratorSettings {
    fn default() -> Self {
        GeneratorSettings {
            tables: between(2, 5),
            tools: between(1, 6),
            reward: between(5.0, 40.0),
            grasp: between(0.8, 0.98),
            box_chance: 0.5,
            lab_size: 16.0,
            table_depth: between(0.8, 1.2),
            table_width: between(1.0, 1.6),
            side_chance: 0.15,
            limit: between(600.0, 1200.0),
            nav_failure: between(0.0, 0.05),
            faults: FaultRates::default(),
            event_rate: 0.05,
            estimate_gap: 0.2,
            methods: Methods::default(),
            explore: None,
            planner: PlannerSpec::default(),
        }
    }
}

/// Largest `estimate_gap`: estimated speeds and times stay inside their
/// accepted ranges (a speed below 5 m/s) with room to spare.
pub const MAX_ESTIMATE_GAP: f64 = 4.0;

/// Largest lab, m: drives stay minutes, not hours.
pub const MAX_LAB_SIZE: f64 = 200.0;

/// Shortest time limit, s: each third holds an e-stop of at least a few seconds.
pub const MIN_LIMIT: f64 = 60.0;

impl GeneratorSettings {
    /// A crowded lab of the paper's kind: 8 tables, 15 tools beside the box,
    /// faults and events often.
    pub fn crowded() -> GeneratorSettings {
        GeneratorSettings {
            tables: between(8, 8),
            tools: between(15, 15),
            box_chance: 1.0,
            side_chance: 0.5,
            faults: FaultRates { navigation: 0.3, perception: 0.2, grasp: 0.2, e_stop: 0.3 },
            event_rate: 0.3,
            ..GeneratorSettings::default()
        }
    }

    /// Exactly `tools` tools and a box on `tables` tables (the target
    /// included), the rest the defaults: the lab grows to give every table
    /// a cell, the tables' tops to hold every object on the sources, and
    /// the time limit with the work (a tenth of the default limit more per
    /// tool past six, a fifth per table past five: exploring scans every
    /// source table).
    pub fn sized(tools: usize, tables: usize) -> Result<GeneratorSettings, GenerateError> {
        let mut s = GeneratorSettings {
            tables: between(tables, tables),
            tools: between(tools, tools),
            box_chance: 1.0,
            ..GeneratorSettings::default()
        };
        let count = |field: &'static str, n: usize, lo: usize, hi: usize, what: &str| {
            if (lo..=hi).contains(&n) {
                return Ok(());
            }
            let message = format!("{n} {field}: {lo} to {hi} {what}");
            Err(GenerateError::Settings { field, message })
        };
        count("tables", tables, 2, MAX_TABLES, "(the target and at least one source)")?;
        count("tools", tools, 1, MAX_OBJECTS - 1, "(the box is one more object)")?;
        // The smallest tops (grown from the defaults' smallest, deeper up to
        // the defaults' deepest, wider without end) whose slots hold the
        // objects on the sources, spread evenly.
        let per_source = (tools + 1).div_ceil(tables - 1);
        let (d, w) = (0..=190)
            .map(|k| {
                let grow = 0.1 * f64::from(k);
                ((s.table_depth.min + grow).min(s.table_depth.max), s.table_width.min + grow)
            })
            .find(|&(d, w)| layout::slots(d, w).len() >= per_source)
            .ok_or_else(|| GenerateError::Settings {
                field: "tools",
                message: format!(
                    "{tools} tools and a box do not fit on {} source tables",
                    tables - 1
                ),
            })?;
        s.table_depth = between(d, d.max(s.table_depth.max));
        s.table_width = between(w, w.max(s.table_width.max));
        let perception = Perception::default();
        let cell = 2.0 * layout::max_claim(&s, &perception);
        let per_side = ((tables + 1) as f64).sqrt().ceil();
        s.lab_size = s.lab_size.max(per_side * cell);
        let more =
            1.0 + (tools.saturating_sub(6) as f64) / 10.0 + (tables.saturating_sub(5) as f64) / 5.0;
        s.limit = between(s.limit.min * more, s.limit.max * more);
        s.check()?;
        Ok(s)
    }

    /// Refuse settings that could draw an invalid scenario.
    pub fn check(&self) -> Result<(), GenerateError> {
        let bad = |field: &'static str, message: String| GenerateError::Settings { field, message };
        whole("tables", self.tables, 2, MAX_TABLES)?;
        whole("tools", self.tools, 1, MAX_OBJECTS - 1)?;
        real("reward", self.reward, "objects[].reward")?;
        real("grasp", self.grasp, "objects[].grasp")?;
        real("table_depth", self.table_depth, "tables[].depth")?;
        real("table_width", self.table_width, "tables[].width")?;
        real("limit", self.limit, "limit")?;
        real("nav_failure", self.nav_failure, "truth.nav_failure")?;
        if self.limit.min < MIN_LIMIT {
            return Err(bad("limit", format!("must start at {MIN_LIMIT} s or later")));
        }
        for (field, p) in [
            ("box_chance", self.box_chance),
            ("side_chance", self.side_chance),
            ("event_rate", self.event_rate),
            ("faults.navigation", self.faults.navigation),
            ("faults.perception", self.faults.perception),
            ("faults.grasp", self.faults.grasp),
            ("faults.e_stop", self.faults.e_stop),
        ] {
            if !(0.0..=1.0).contains(&p) {
                return Err(bad(field, format!("is a chance: must be in [0, 1], got {p}")));
            }
        }
        if !(0.0..=MAX_ESTIMATE_GAP).contains(&self.estimate_gap) {
            return Err(bad(
                "estimate_gap",
                format!("must be in [0, {MAX_ESTIMATE_GAP}], got {}", self.estimate_gap),
            ));
        }
        if self.methods == Methods::Paper && self.explore == Some(Exploration::Planned) {
            return Err(bad("explore", "\"planned\" needs the learning methods".into()));
        }
        let p = &self.planner;
        for (key, v) in [
            ("rollouts", f64::from(p.rollouts)),
            ("depth", f64::from(p.depth)),
            ("workers", p.workers as f64),
            ("exploration", p.exploration),
        ] {
            in_range("planner", &format!("planner.{key}"), v)?;
        }
        if let Some(d) = p.deadline_s {
            in_range("planner", "planner.deadline_s", d)?;
        }
        if !(self.lab_size > 0.0 && self.lab_size <= MAX_LAB_SIZE) {
            return Err(bad("lab_size", format!("must be in (0, {MAX_LAB_SIZE}] m")));
        }
        // Every table (and the start) gets a cell of its own: enough cells
        // for the most tables, each wide enough for the largest table.
        let perception = Perception::default();
        let cells = layout::cells_per_side(self, &perception);
        if cells * cells < self.tables.max + 1 {
            let cell = 2.0 * layout::max_claim(self, &perception);
            return Err(bad(
                "lab_size",
                format!(
                    "{} tables and the start need {} cells of {cell:.2} m (a table, its scan \
                     pose and {ROBOT_CLEARANCE} m around), a {} m lab has {}",
                    self.tables.max,
                    self.tables.max + 1,
                    self.lab_size,
                    cells * cells
                ),
            ));
        }
        // Objects get slots of their own on the source tables' tops.
        let slots = layout::slots(self.table_depth.min, self.table_width.min).len();
        let room = slots * (self.tables.min - 1);
        if room < self.tools.max + 1 {
            return Err(bad(
                "tools",
                format!(
                    "{} tools and a box need as many slots; {} source table(s) of {} x {} m \
                     hold {room}",
                    self.tools.max,
                    self.tables.min - 1,
                    self.table_depth.min,
                    self.table_width.min
                ),
            ));
        }
        Ok(())
    }
}

fn whole(
    field: &'static str,
    i: Interval<usize>,
    lo: usize,
    hi: usize,
) -> Result<(), GenerateError> {
    if lo <= i.min && i.min <= i.max && i.max <= hi {
        return Ok(());
    }
    Err(GenerateError::Settings {
        field,
        message: format!("needs {lo} <= min <= max <= {hi}, got [{}, {}]", i.min, i.max),
    })
}

/// An interval inside the accepted range of the scenario field `pattern`.
fn real(field: &'static str, i: Interval<f64>, pattern: &str) -> Result<(), GenerateError> {
    if i.min.is_nan() || i.max.is_nan() || i.min > i.max {
        return Err(GenerateError::Settings {
            field,
            message: format!("min ({}) must not exceed max ({})", i.min, i.max),
        });
    }
    in_range(field, pattern, i.min)?;
    in_range(field, pattern, i.max)
}

fn in_range(field: &'static str, pattern: &str, v: f64) -> Result<(), GenerateError> {
    // Every pattern named here is listed; a missing one is refused, not skipped.
    let Some(r) = range_of(pattern) else {
        return Err(GenerateError::Settings {
            field,
            message: format!("`{pattern}` has no range"),
        });
    };
    if r.contains(v) {
        return Ok(());
    }
    Err(GenerateError::Settings {
        field,
        message: format!("{v} is outside `{pattern}`'s accepted {} {}", r.interval(), r.unit),
    })
}
