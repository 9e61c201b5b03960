//! Scenario files (TOML): the layout, the expert's estimates, the world's
//! truth, injected faults and settings of one trial, checked field by field
//! with the line of anything wrong.

use crate::config::{Estimates, Exploration, Layout, Methods, ObjectSpec, Perception, TableSpec};
use crate::state::Pose;
use crate::types::{ObjectClass, TableId, MAX_OBJECTS, MAX_TABLES};
use opmodel::{Decay, Seconds};
use serde::{Deserialize, Serialize};
use std::path::Path;
use thiserror::Error;

mod events;
mod ranges;
mod raw;
pub use events::{Change, Trigger, WorldEvent};
pub use ranges::{pattern_of, range_of, Bound, FieldRange, Kind, FIELD_RANGES};
use raw::{check_settings, Checker, RawFault, RawScenario};

/// Longest name (of the trial, the scenario, a table or an object), bytes:
/// names end up in logs, figures and terminals.
pub const NAME_CAP: usize = 256;

/// Largest scenario file, bytes: eight tables, sixteen objects and
/// [`MAX_EVENTS`] events fit in it with room to spare; a larger (or an
/// endless) file is refused before it is parsed.
pub const MAX_SCENARIO_BYTES: u64 = 8 << 20;

/// Most world events a scenario may list (checking is linear in them, and
/// so is a run's bookkeeping of them).
pub const MAX_EVENTS: usize = 100_000;

/// Most camera views (`pan_set` x `lift_set`) a scenario may declare: a
/// perception may be offered, and by Retry walk, every one of them, and a
/// run's cost grows faster than linearly in them (trial 1.1 in `--mode
/// first`: 0.7 s at 4,332 views, 5 s at 17,328, over 120 s at 80,503).
pub const MAX_VIEWS: usize = 4_096;

/// Longest message of a scenario error, bytes: a parser's message may
/// echo a key or value from the file, which can be any length.
const MESSAGE_CAP: usize = 400;

/// `file:line`, or only `file` where no line is known (0).
fn at_line(file: &str, line: usize) -> String {
    if line == 0 {
        file.to_string()
    } else {
        format!("{file}:{line}")
    }
}

/// `message`, cut in its middle to at most about [`MESSAGE_CAP`] bytes.
fn clipped(message: String) -> String {
    if message.len() <= MESSAGE_CAP {
        return message;
    }
    let floor = |mut i: usize| {
        while !message.is_char_boundary(i) {
            i -= 1;
        }
        i
    };
    let head = floor(MESSAGE_CAP / 2);
    let tail = floor(message.len() - MESSAGE_CAP / 4);
    let cut = tail - head;
    format!("{} … ({cut} bytes cut) … {}", &message[..head], &message[tail..])
}

/// A scenario file could not be used.
#[derive(Debug, Error)]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("{file}: {cause}")]
    Io {
        /// The file.
        file: String,
        /// The cause (shown in the message, so not a `source` to repeat).
        cause: std::io::Error,
    },
    /// The file is not valid TOML or a field has the wrong type or name.
    #[error("{}: {message}", at_line(file, *line))]
    Parse {
        /// The file.
        file: String,
        /// Line of the problem (1-based; 0 if unknown).
        line: usize,
        /// What the parser said.
        message: String,
    },
    /// A field has a value that makes no sense.
    #[error("{}: `{field}`: {message}", at_line(file, *line))]
    Invalid {
        /// The file.
        file: String,
        /// Line of the field.
        line: usize,
        /// The field, as a path (`objects[2].reward`).
        field: String,
        /// What is wrong with it.
        message: String,
    },
}

/// The world's truth: how the simulated robot really behaves (the planner
/// never sees these numbers).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Truth {
    /// True base speed, m/s.
    pub speed: f64,
    /// True fixed time per drive, s.
    pub drive_overhead: f64,
    /// Probability that a drive fails on its own (besides injected faults).
    pub nav_failure: f64,
    /// Standard deviation of the localisation error after a drive, m.
    pub localization_noise: f64,
    /// Standard deviation of the heading error after a drive, rad.
    pub heading_noise: f64,
    /// Standard deviation of pose estimates from the wide scan, m.
    pub scan_noise: f64,
    /// Standard deviation of pose estimates from fine perception, m.
    pub fine_noise: f64,
    /// Farthest distance at which the detector ever fires, m.
    pub detect_range: f64,
    /// Relative spread of command durations (uniform ±).
    pub duration_jitter: f64,
    /// True time of arm motions, s.
    pub arm_time: f64,
    /// True time of perceive_table, s.
    pub perceive_time: f64,
    /// True time of read_current_pose, s.
    pub read_time: f64,
    /// True time of a grasp, s.
    pub grasp_time: f64,
    /// True time of a place, s.
    pub place_time: f64,
    /// True time of storing into the box, s.
    pub store_time: f64,
    /// Probability that a place or store works.
    pub place_success: f64,
    /// Grasp success lost per centimetre of pose error.
    pub grasp_error_penalty: f64,
    /// Factor on grasp success for a box holding objects.
    pub loaded_box_grasp: f64,
}

impl Default for Truth {
    fn default() -> Self {
        Truth {
            speed: 0.35,
            drive_overhead: 8.0,
            nav_failure: 0.02,
            localization_noise: 0.03,
            heading_noise: 0.02,
            scan_noise: 0.06,
            fine_noise: 0.008,
            detect_range: 3.2,
            duration_jitter: 0.15,
            arm_time: 5.0,
            perceive_time: 6.0,
            read_time: 3.0,
            grasp_time: 16.0,
            place_time: 11.0,
            store_time: 6.0,
            place_success: 0.98,
            grasp_error_penalty: 0.04,
            loaded_box_grasp: 0.75,
        }
    }
}

/// Where an object really is, and how it really behaves.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ObjectTruth {
    /// The table it stands on.
    pub table: TableId,
    /// Its true pose (world frame).
    pub pose: Pose,
    /// True probability that a grasp of it works (with a perfect estimate).
    pub grasp: f64,
    /// Detection confidence at the best distance and angle (0..1).
    pub visibility: f64,
    /// How fast confidence falls with the viewing angle (0: not at all).
    pub angle_sensitivity: f64,
    /// Distance of the best detections, m.
    pub best_distance: f64,
}

/// A fault injected into the world.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Fault {
    /// The next `count` drives to a table fail: to its base pose, and
    /// unless `after_explore`, to its scan pose as well.
    Navigation {
        /// The table.
        table: TableId,
        /// How many drives fail.
        count: u32,
        /// Only drives to collect count (exploration's drives to the scan
        /// pose pass): the table becomes unreachable after exploration.
        after_explore: bool,
    },
    /// The e-stop engages at `at` and the operator releases it `duration` later.
    EStop {
        /// When, simulated seconds.
        at: f64,
        /// For how long, simulated seconds.
        duration: f64,
    },
}

/// Planner settings in a scenario.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlannerSpec {
    /// Rollouts per decision.
    pub rollouts: u32,
    /// Depth limit, in steps (method choices and commands) from the decision point.
    pub depth: u32,
    /// Where the depth limit cuts a rollout: `any_step` (a choice or a
    /// command past it) or `task_entry` (only entering a task, as the
    /// reference does).
    pub depth_cut: upom::DepthCut,
    /// UCB exploration constant, on the scale `ucb` puts Q on: utility
    /// units for `raw`, the utility range seen for `normalised` (where
    /// [`upom::NORMALISED_EXPLORATION`], sqrt 2, is the textbook value).
    pub exploration: f64,
    /// How Q enters UCB: `raw` (the reference: C must match the utility
    /// scale) or `normalised` (Q mapped into [0, 1] by the range of the
    /// utilities the search has seen: C needs no tuning per domain).
    pub ucb: upom::Ucb,
    /// Parallel workers (at most [`upom::MAX_WORKERS`]).
    pub workers: usize,
    /// Per-decision planning deadline, wall-clock seconds: the planner
    /// answers with the best candidate so far when it passes, whatever is
    /// left of `rollouts`. A deadline-bound run is not byte-reproducible.
    pub deadline_s: Option<f64>,
    /// Whether rollouts retry failed instances as the actor does. The
    /// reference lets failures propagate; here a badly chosen camera pose
    /// would then end most rollouts early, so the scenarios retry.
    pub simulate_retries: bool,
    /// Which nodes a rollout adds to the search tree: `all` (the reference)
    /// or `one` (classic MCTS: faster, and memory grows by one node per rollout).
    pub expansion: upom::Expansion,
    /// What tells a command's sampled outcomes apart in the search tree:
    /// `label` (the model's outcome label alone) or `state` (the label and
    /// the resulting state, as the reference keys them).
    pub outcome_keys: upom::OutcomeKeys,
    /// Calibrate the estimates while acting: each ended command is
    /// evidence (as `rae calibrate` reads it from a log), the planner's
    /// next decisions use the updated values, and the log records each
    /// update. Off by default (and in the six trial files).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub calibrate_online: bool,
    /// How fast online calibration forgets, per observation of an
    /// estimate: each new one multiplies the weight of the earlier ones by
    /// `1 - forgetting` ([`calibrate::DEFAULT_FORGETTING`], 0.05, unless set).
    #[serde(skip_serializing_if = "is_default_forgetting")]
    pub forgetting: f64,
}

/// Whether a forgetting rate is the default one (then a file need not say it).
fn is_default_forgetting(f: &f64) -> bool {
    *f == calibrate::DEFAULT_FORGETTING
}

impl Default for PlannerSpec {
    fn default() -> Self {
        PlannerSpec {
            rollouts: 100,
            depth: 250,
            depth_cut: upom::DepthCut::default(),
            exploration: 2.0,
            ucb: upom::Ucb::Raw,
            workers: 1,
            deadline_s: None,
            simulate_retries: true,
            expansion: upom::Expansion::All,
            outcome_keys: upom::OutcomeKeys::default(),
            calibrate_online: false,
            forgetting: calibrate::DEFAULT_FORGETTING,
        }
    }
}

/// A checked scenario.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Scenario {
    /// Trial id ("1.1").
    pub trial: String,
    /// Description.
    pub name: String,
    /// Seed of the run.
    pub seed: u64,
    /// The layout the domain knows.
    pub layout: Layout,
    /// The expert's estimates.
    pub estimates: Estimates,
    /// Camera and views.
    pub perception: Perception,
    /// The world's truth.
    pub truth: Truth,
    /// Per-object truth, by object id.
    pub objects: Vec<ObjectTruth>,
    /// Injected faults.
    pub faults: Vec<Fault>,
    /// Changes of the lab the robot does not make (people, objects).
    #[serde(default)]
    pub events: Vec<WorldEvent>,
    /// Utility constants.
    pub decay: Decay,
    /// LIMIT of the collection loop, s.
    pub limit: Seconds,
    /// Planner settings.
    pub planner: PlannerSpec,
    /// The paper's methods and belief, or the learning ones (`methods = "paper"`).
    #[serde(default)]
    pub methods: crate::config::Methods,
    /// How the learning methods explore (`explore = "tour"` for the
    /// paper's fixed tour; the paper's methods always tour).
    #[serde(default)]
    pub explore: crate::config::Exploration,
}

/// Whether two table tops overlap (touching edges do not): the separating
/// axis test on their rectangles.
fn tops_overlap(a: &TableSpec, b: &TableSpec) -> bool {
    let corners = |t: &TableSpec| {
        let (hx, hy) = (t.depth / 2.0, t.width / 2.0);
        [(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)].map(|(x, y)| {
            let p = t.local(x, y, 0.0);
            (p.x, p.y)
        })
    };
    let (ca, cb) = (corners(a), corners(b));
    let axes = [a.center.theta, b.center.theta].into_iter().flat_map(|th| {
        let (s, c) = geometry::sin_cos(th);
        [(c, s), (-s, c)]
    });
    for (ux, uy) in axes {
        let project = |cs: &[(f64, f64); 4]| {
            cs.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &(x, y)| {
                let d = x * ux + y * uy;
                (lo.min(d), hi.max(d))
            })
        };
        let ((alo, ahi), (blo, bhi)) = (project(&ca), project(&cb));
        // A gap (or mere contact, to a micrometre) along any axis separates them.
        if ahi <= blo + 1e-6 || bhi <= alo + 1e-6 {
            return false;
        }
    }
    true
}

impl Scenario {
    /// Read and check a scenario file.
    pub fn load(path: &Path) -> Result<Scenario, ScenarioError> {
        let file = path.display().to_string();
        let bytes = opmodel::read_capped(path, MAX_SCENARIO_BYTES).map_err(|e| match e {
            opmodel::ReadError::Io(cause) => ScenarioError::Io { file: file.clone(), cause },
            too_large => {
                ScenarioError::Parse { file: file.clone(), line: 0, message: too_large.to_string() }
            }
        })?;
        let text = std::str::from_utf8(&bytes).map_err(|e| {
            let good = &bytes[..e.valid_up_to()];
            let line = good.iter().filter(|&&b| b == b'\n').count() + 1;
            let column = good.iter().rev().take_while(|&&b| b != b'\n').count() + 1;
            ScenarioError::Parse {
                file: file.clone(),
                line,
                message: format!("not UTF-8 text: the byte at column {column} is not valid UTF-8"),
            }
        })?;
        Scenario::parse(&file, text)
    }

    /// Check a scenario given as text (`file` names it in errors).
    pub fn parse(file: &str, text: &str) -> Result<Scenario, ScenarioError> {
        // Editors on some systems start UTF-8 files with a byte-order mark.
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        if text.trim().is_empty() {
            let message = "the file is empty: a scenario needs at least `trial`, `name`, `limit`, `[utility]`, tables and objects".to_string();
            return Err(ScenarioError::Parse { file: file.to_string(), line: 0, message });
        }
        let ck = Checker::new(file, text);
        let raw: RawScenario = toml::from_str(text).map_err(|e| {
            let line = e.span().map_or(0, |s| ck.line(s));
            let message = match ck.field_on_line(line) {
                Some(field) if !e.message().contains(&format!("`{field}`")) => {
                    format!("`{field}`: {}", e.message())
                }
                _ => e.message().to_string(),
            };
            ScenarioError::Parse { file: file.to_string(), line, message: clipped(message) }
        })?;
        let mut names: Vec<(String, &toml::Spanned<String>)> =
            vec![("trial".into(), &raw.trial), ("name".into(), &raw.name)];
        for (i, t) in raw.tables.iter().enumerate() {
            names.push((format!("tables[{i}].name"), &t.name));
        }
        for (i, o) in raw.objects.iter().enumerate() {
            names.push((format!("objects[{i}].name"), &o.name));
            names.push((format!("objects[{i}].table"), &o.table));
        }
        // A fault's fields carry no spans of their own (serde buffers a
        // tagged enum): a long table name there is blamed on the fault.
        let fault_names = raw.faults.iter().enumerate().filter_map(|(i, f)| match f.get_ref() {
            RawFault::Navigation { table, .. } => {
                Some((format!("faults[{i}].table"), toml::Spanned::new(f.span(), table.clone())))
            }
            RawFault::EStop { .. } => None,
        });
        let fault_names: Vec<_> = fault_names.collect();
        names.extend(fault_names.iter().map(|(k, v)| (k.clone(), v)));
        for (field, v) in names {
            let len = v.get_ref().len();
            // The trial has its own message below; the scenario's title may be empty.
            if field.contains('[') && v.get_ref().trim().is_empty() {
                return ck.invalid(field, v.span(), "must not be empty");
            }
            if len > NAME_CAP {
                return ck.invalid(
                    field,
                    v.span(),
                    format!("is {len} bytes long; names may have at most {NAME_CAP}"),
                );
            }
        }
        let trial = raw.trial.get_ref().trim().to_string();
        if trial.is_empty() {
            return ck.invalid("trial", raw.trial.span(), "must name the trial, e.g. \"1.1\"");
        }
        let u = raw.utility.get_ref();
        for (key, v) in [("c1", u.c1), ("c2", u.c2), ("k", u.k), ("eta", u.eta)] {
            ck.range_at(&format!("utility.{key}"), v, ck.key_line("utility", key))?;
        }
        let decay = Decay { c1: u.c1, c2: u.c2, k: u.k, eta: Seconds(u.eta) };
        if let Err(e) = opmodel::Utility::decayed(decay) {
            return ck.invalid("utility", raw.utility.span(), e.to_string());
        }
        let limit = ck.range("limit", &raw.limit)?;
        let explore = match (&raw.explore, raw.methods) {
            (Some(e), Methods::Paper) if *e.get_ref() == Exploration::Planned => {
                return ck.invalid(
                    "explore",
                    e.span(),
                    "\"planned\" needs the learning methods: the paper's explore by a fixed \
                     tour (leave `explore` out, or set \"tour\")",
                );
            }
            (Some(e), _) => *e.get_ref(),
            (None, Methods::Paper) => Exploration::Tour,
            (None, Methods::Learning) => Exploration::default(),
        };

        if raw.tables.is_empty() || raw.tables.len() > MAX_TABLES {
            return Err(ScenarioError::Invalid {
                file: ck.file.clone(),
                line: ck.array_line("tables", MAX_TABLES),
                field: "tables".into(),
                message: format!(
                    "between 1 and {MAX_TABLES} tables are needed, got {}",
                    raw.tables.len()
                ),
            });
        }
        let mut tables = Vec::new();
        let mut target = None;
        for (i, t) in raw.tables.iter().enumerate() {
            let name = t.name.get_ref().clone();
            if tables.iter().any(|x: &TableSpec| x.name == name) {
                return ck.invalid(
                    format!("tables[{i}].name"),
                    t.name.span(),
                    format!("table `{name}` is defined twice"),
                );
            }
            let x = ck.range(&format!("tables[{i}].x"), &t.x)?;
            let y = ck.range(&format!("tables[{i}].y"), &t.y)?;
            let yaw = ck.range_or(&format!("tables[{i}].yaw_deg"), &t.yaw_deg, t.name.span())?;
            let depth = ck.range(&format!("tables[{i}].depth"), &t.depth)?;
            let width = ck.range(&format!("tables[{i}].width"), &t.width)?;
            let height = ck.range_or(&format!("tables[{i}].height"), &t.height, t.name.span())?;
            if t.target {
                if target.is_some() {
                    return ck.invalid(
                        format!("tables[{i}].target"),
                        t.name.span(),
                        "only one table can be the target",
                    );
                }
                target = Some(TableId(i as u8));
            }
            let sides = t.sides.get_ref().clone();
            if let Some(k) = (1..sides.len()).find(|&k| sides[..k].contains(&sides[k])) {
                return ck.invalid(
                    format!("tables[{i}].sides"),
                    t.sides.span(),
                    format!("side `{}` is listed twice", sides[k].name()),
                );
            }
            tables.push(TableSpec {
                name,
                center: Pose::new(x, y, yaw.to_radians()),
                depth,
                width,
                height,
                sides,
            });
        }
        for (i, t) in tables.iter().enumerate() {
            if let Some(j) = tables[..i].iter().position(|o| tops_overlap(o, t)) {
                return ck.invalid(
                    format!("tables[{i}]"),
                    raw.tables[i].name.span(),
                    format!("table `{}` overlaps table `{}`", t.name, tables[j].name),
                );
            }
            // A declared side must be floor the base can stand on.
            for &side in &t.sides {
                let at = t.facing_side(side, raw.perception.base_standoff);
                if let Some(other) = tables.iter().find(|o| o.contains(at.x, at.y, 0.0)) {
                    return ck.invalid(
                        format!("tables[{i}].sides"),
                        raw.tables[i].sides.span(),
                        format!(
                            "the {} side of table `{}` is at ({:.2}, {:.2}), on table `{}`",
                            side.name(),
                            t.name,
                            at.x,
                            at.y,
                            other.name
                        ),
                    );
                }
            }
            if t.contains(raw.start.x, raw.start.y, 0.0) {
                return ck.invalid(
                    format!("tables[{i}]"),
                    raw.tables[i].name.span(),
                    format!(
                        "the start pose ({}, {}) is on table `{}`",
                        raw.start.x, raw.start.y, t.name
                    ),
                );
            }
        }
        let Some(target) = target else {
            return Err(ScenarioError::Invalid {
                file: ck.file.clone(),
                line: ck.array_line("tables", 0),
                field: "tables".into(),
                message: "no table has `target = true`".into(),
            });
        };

        if raw.objects.is_empty() || raw.objects.len() > MAX_OBJECTS {
            return Err(ScenarioError::Invalid {
                file: ck.file.clone(),
                line: ck.array_line("objects", MAX_OBJECTS),
                field: "objects".into(),
                message: format!(
                    "between 1 and {MAX_OBJECTS} objects are needed, got {}",
                    raw.objects.len()
                ),
            });
        }
        let mut objects = Vec::new();
        let mut truths = Vec::new();
        for (i, o) in raw.objects.iter().enumerate() {
            let name = o.name.get_ref().clone();
            if objects.iter().any(|x: &ObjectSpec| x.name == name) {
                return ck.invalid(
                    format!("objects[{i}].name"),
                    o.name.span(),
                    format!("object `{name}` is defined twice (each type appears once)"),
                );
            }
            let (reward, rspan) =
                o.reward.as_ref().map_or((0.0, o.name.span()), |r| (*r.get_ref(), r.span()));
            ck.range_at(&format!("objects[{i}].reward"), reward, ck.line(rspan.clone()))?;
            if o.class == ObjectClass::Box && reward != 0.0 {
                return ck.invalid(
                    format!("objects[{i}].reward"),
                    rspan,
                    "a box carries no reward of its own",
                );
            }
            let success = ck.range(&format!("objects[{i}].success"), &o.success)?;
            let grasp = ck.range(&format!("objects[{i}].grasp"), &o.grasp)?;
            let visibility =
                ck.range_or(&format!("objects[{i}].visibility"), &o.visibility, o.name.span())?;
            let angle_sensitivity = ck.range_or(
                &format!("objects[{i}].angle_sensitivity"),
                &o.angle_sensitivity,
                o.name.span(),
            )?;
            let best_distance = ck.range_or(
                &format!("objects[{i}].best_distance"),
                &o.best_distance,
                o.name.span(),
            )?;
            let yaw_deg =
                ck.range_or(&format!("objects[{i}].yaw_deg"), &o.yaw_deg, o.name.span())?;
            let size = match &o.size {
                Some(s) => {
                    let v = *s.get_ref();
                    for (k, &x) in v.iter().enumerate() {
                        ck.range_at(&format!("objects[{i}].size[{k}]"), x, ck.line(s.span()))?;
                    }
                    v
                }
                None => match geometry::sizes::by_name(&name) {
                    Some(v) => [v.x, v.y, v.z],
                    None => {
                        return ck.invalid(
                            format!("objects[{i}].size"),
                            o.name.span(),
                            format!(
                                "no known size for `{name}`: give `size = [x, y, z]` in metres"
                            ),
                        );
                    }
                },
            };
            let tname = o.table.get_ref();
            let Some(ti) = tables.iter().position(|t| &t.name == tname) else {
                return ck.invalid(
                    format!("objects[{i}].table"),
                    o.table.span(),
                    format!("no table named `{tname}`"),
                );
            };
            let table = &tables[ti];
            let (lx, ly) = (
                ck.range(&format!("objects[{i}].x"), &o.x)?,
                ck.range(&format!("objects[{i}].y"), &o.y)?,
            );
            if lx.abs() > table.depth / 2.0 {
                return ck.invalid(
                    format!("objects[{i}].x"),
                    o.x.span(),
                    format!("{lx} m is off table `{tname}` (depth {} m)", table.depth),
                );
            }
            if ly.abs() > table.width / 2.0 {
                return ck.invalid(
                    format!("objects[{i}].y"),
                    o.y.span(),
                    format!("{ly} m is off table `{tname}` (width {} m)", table.width),
                );
            }
            // The footprint must fit the top in some orientation: its
            // shorter side within the top's shorter, its longer within the
            // longer (a 5 m object cannot stand on a 0.8 x 1.2 m table).
            let (short, long) = (size[0].min(size[1]), size[0].max(size[1]));
            if short > table.depth.min(table.width) || long > table.depth.max(table.width) {
                let at = o.size.as_ref().map_or(o.name.span(), |s| s.span());
                return ck.invalid(
                    format!("objects[{i}].size"),
                    at,
                    format!(
                        "a {} x {} m footprint does not fit on table `{tname}` ({} x {} m)",
                        size[0], size[1], table.depth, table.width
                    ),
                );
            }
            objects.push(ObjectSpec { name, class: o.class, reward, success, size });
            truths.push(ObjectTruth {
                table: TableId(ti as u8),
                // yaw 0 faces the robot's side of the table (the table's -x).
                pose: table.local(lx, ly, std::f64::consts::PI + yaw_deg.to_radians()),
                grasp,
                visibility,
                angle_sensitivity,
                best_distance,
            });
        }

        let mut faults = Vec::new();
        for (i, f) in raw.faults.iter().enumerate() {
            faults.push(match f.get_ref() {
                RawFault::Navigation { table, count, after_explore } => {
                    ck.range_at(
                        &format!("faults[{i}].count"),
                        f64::from(*count),
                        ck.line(f.span()),
                    )?;
                    let Some(ti) = tables.iter().position(|t| &t.name == table) else {
                        return ck.invalid(
                            format!("faults[{i}].table"),
                            f.span(),
                            format!("no table named `{table}`"),
                        );
                    };
                    Fault::Navigation {
                        table: TableId(ti as u8),
                        count: *count,
                        after_explore: *after_explore,
                    }
                }
                RawFault::EStop { at, duration } => {
                    ck.range_at(&format!("faults[{i}].at"), *at, ck.line(f.span()))?;
                    ck.range_at(&format!("faults[{i}].duration"), *duration, ck.line(f.span()))?;
                    Fault::EStop { at: *at, duration: *duration }
                }
            });
        }
        let names = events::Names {
            tables: tables.iter().map(|t| (t.name.as_str(), t.depth, t.width)).collect(),
            objects: objects.iter().map(|o| o.name.as_str()).collect(),
        };
        let events = events::resolve(&ck, &raw.events, &names)?;
        check_settings(&ck, &raw)?;
        Ok(Scenario {
            trial,
            name: raw.name.into_inner(),
            seed: raw.seed,
            layout: Layout {
                tables,
                objects,
                target,
                start: Pose::new(raw.start.x, raw.start.y, raw.start.theta),
            },
            estimates: raw.estimates,
            perception: raw.perception,
            truth: raw.truth,
            objects: truths,
            faults,
            events,
            decay,
            limit: Seconds(limit),
            planner: raw.planner,
            methods: raw.methods,
            explore,
        })
    }

    /// The domain this scenario describes.
    pub fn domain(&self) -> crate::Mobipick {
        crate::Mobipick::new(
            self.layout.clone(),
            self.estimates.clone(),
            self.perception.clone(),
            self.limit,
        )
        .with_exploration(self.explore)
        .with_methods(self.methods)
    }

    /// The utility of this scenario (Eq. 1 with its constants).
    pub fn utility(&self) -> opmodel::Utility {
        opmodel::Utility::decayed(self.decay).expect("checked when the scenario was loaded")
    }
}
