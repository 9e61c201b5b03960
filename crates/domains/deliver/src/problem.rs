//! The problem format (TOML, converted from the reference's problem files
//! by `tools/reference/convert_deliver.py`), its parsing and its checks.
//!
//! A parsed file is checked whole before anything runs: every location,
//! robot, object and class it names exists, every road of the map has a
//! length, the durations the domain draws are of kinds it can draw. An
//! error names the file and the field (`robot[2].at`).

use std::collections::BTreeMap;

use serde::Deserialize;
use thiserror::Error;

use crate::mt::NumpyLegacy;
use crate::types::{ClassId, Loc, Machine, ObjId, Object, Place, Robot, State};

/// What is wrong with a problem file.
#[derive(Debug, Error, PartialEq)]
pub enum ProblemError {
    /// Not TOML of this format (the message has the line and column).
    #[error("{origin}: {message}")]
    Parse {
        /// The file.
        origin: String,
        /// The parser's message.
        message: String,
    },
    /// A field holds a value that makes no sense.
    #[error("{origin}: {field}: {message}")]
    Invalid {
        /// The file.
        origin: String,
        /// The field, as a path (`robot[2].at`).
        field: String,
        /// What is wrong.
        message: String,
    },
}

/// How long a command takes, as the reference's `DURATION` tables say.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Duration {
    /// A fixed number of seconds.
    Fixed {
        /// Seconds.
        seconds: f64,
    },
    /// `seconds + dist` (the reference's `1 + dist` for a move).
    PlusDistance {
        /// Seconds added to the distance.
        seconds: f64,
    },
    /// `max(min, normal(mean, sd))`.
    Normal {
        /// Mean.
        mean: f64,
        /// Standard deviation.
        sd: f64,
        /// Lower clip, if any.
        min: Option<f64>,
    },
    /// `max(min, beta(a, b))` (only the unused `lookupDB` has one).
    Beta {
        /// Shape a.
        a: f64,
        /// Shape b.
        b: f64,
        /// Lower clip, if any.
        min: Option<f64>,
    },
    /// `max(min, uniform(low, high))`.
    Uniform {
        /// Low end.
        low: f64,
        /// High end.
        high: f64,
        /// Lower clip, if any.
        min: Option<f64>,
    },
}

/// Where the draws of [`Duration::sample`] and of the commands' outcomes come from.
pub trait Chance {
    /// A normal draw.
    fn normal(&mut self, mean: f64, sd: f64) -> f64;
    /// The reference's `Sense`: true (success) with probability `p_ok / (p_ok + p_fail)`.
    fn sense(&mut self, p_ok: f64, p_fail: f64) -> bool;
}

impl Chance for opmodel::Rng {
    fn normal(&mut self, mean: f64, sd: f64) -> f64 {
        opmodel::Rng::normal(self, mean, sd)
    }
    fn sense(&mut self, p_ok: f64, p_fail: f64) -> bool {
        self.chance(p_ok / (p_ok + p_fail))
    }
}

impl Chance for NumpyLegacy {
    fn normal(&mut self, mean: f64, sd: f64) -> f64 {
        NumpyLegacy::normal(self, mean, sd)
    }
    fn sense(&mut self, p_ok: f64, p_fail: f64) -> bool {
        NumpyLegacy::sense(self, p_ok, p_fail)
    }
}

impl Duration {
    /// A draw of it, for a move of `dist` (ignored by the other kinds).
    /// Only fixed, plus-distance and normal durations are drawn (the
    /// checks refuse the others for the commands the domain has).
    pub fn sample(&self, dist: f64, chance: &mut impl Chance) -> f64 {
        match *self {
            Duration::Fixed { seconds } => seconds,
            Duration::PlusDistance { seconds } => seconds + dist,
            Duration::Normal { mean, sd, min } => {
                let x = chance.normal(mean, sd);
                min.map_or(x, |m| x.max(m))
            }
            // Refused by `check_drawable` for every command of the domain.
            Duration::Beta { .. } | Duration::Uniform { .. } => 0.0,
        }
    }

    /// Whether drawing it needs a normal draw (the reference's cost
    /// functions that call `numpy.random.normal`).
    pub fn draws(&self) -> bool {
        matches!(self, Duration::Normal { .. })
    }

    /// Whether the reference's table holds a function here (a fixed number
    /// is not one: booking it does not reseed numpy).
    pub fn is_function(&self) -> bool {
        !matches!(self, Duration::Fixed { .. })
    }

    /// The cost the reference books for it: the table's function called
    /// right after `numpy.random.seed(5000)` (its `GetEfficiency`), so one
    /// fixed figure per command kind (plus the distance for a move).
    pub fn reference_cost(&self, dist: f64) -> f64 {
        self.sample(dist, &mut NumpyLegacy::seeded(5000))
    }

    fn check_drawable(&self, origin: &str, field: &str) -> Result<(), ProblemError> {
        let finite = |x: f64| x.is_finite() && x >= 0.0;
        let ok = match *self {
            Duration::Fixed { seconds } | Duration::PlusDistance { seconds } => finite(seconds),
            Duration::Normal { mean, sd, min } => {
                mean.is_finite() && finite(sd) && min.is_none_or(finite)
            }
            Duration::Beta { .. } | Duration::Uniform { .. } => {
                return Err(invalid(
                    origin,
                    field,
                    "this command's duration must be fixed, plus_distance or normal",
                ));
            }
        };
        if ok {
            Ok(())
        } else {
            Err(invalid(origin, field, "durations must be finite and not negative"))
        }
    }
}

/// One of the reference's `DURATION` tables.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DurationTable {
    /// `lookupDB` (no command of the domain uses it).
    pub lookup_db: Option<Duration>,
    /// `wrap`.
    pub wrap: Duration,
    /// `pickup`.
    pub pickup: Duration,
    /// `putdown`.
    pub putdown: Duration,
    /// `loadMachine`.
    pub load_machine: Duration,
    /// `moveRobot`.
    pub move_robot: Duration,
    /// `acquireRobot`.
    pub acquire_robot: Duration,
    /// `freeRobot`.
    pub free_robot: Duration,
    /// `wait`.
    pub wait: Duration,
}

impl DurationTable {
    fn check(&self, origin: &str, table: &str) -> Result<(), ProblemError> {
        let entries = [
            ("wrap", &self.wrap),
            ("pickup", &self.pickup),
            ("putdown", &self.putdown),
            ("load_machine", &self.load_machine),
            ("move_robot", &self.move_robot),
            ("acquire_robot", &self.acquire_robot),
            ("free_robot", &self.free_robot),
            ("wait", &self.wait),
        ];
        for (name, d) in entries {
            d.check_drawable(origin, &format!("durations.{table}.{name}"))?;
        }
        Ok(())
    }
}

/// Both tables: the reference runs in its `Counter` clock mode, where
/// `COUNTER` gives both the simulated time and the booked cost; `TIME` is
/// for its wall-clock mode only (kept, not used).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Durations {
    /// `DURATION.COUNTER`.
    pub counter: DurationTable,
    /// `DURATION.TIME`.
    pub time: DurationTable,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Adjacent {
    from: u32,
    to: Vec<u32>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Road {
    between: [u32; 2],
    length: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MapFile {
    locations: Vec<u32>,
    #[serde(default)]
    adjacent: Vec<Adjacent>,
    #[serde(default)]
    road: Vec<Road>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RobotFile {
    name: String,
    capacity: f64,
    at: u32,
    busy: bool,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MachineFile {
    name: String,
    at: u32,
    uses: u32,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PalletFile {
    name: String,
    at: Option<u32>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ObjectFile {
    name: String,
    weight: f64,
    at: u32,
    available: bool,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ClassFile {
    name: String,
    objects: Vec<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct TaskFile {
    round: u32,
    order: Vec<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ProblemFile {
    domain: String,
    name: String,
    source: String,
    shipping_doc: u32,
    map: MapFile,
    #[serde(default)]
    robot: Vec<RobotFile>,
    #[serde(default)]
    machine: Vec<MachineFile>,
    #[serde(default)]
    pallet: Vec<PalletFile>,
    #[serde(default)]
    object: Vec<ObjectFile>,
    #[serde(default)]
    class: Vec<ClassFile>,
    durations: Durations,
    #[serde(default)]
    task: Vec<TaskFile>,
}

/// A robot's fixed data.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotSpec {
    /// Its name in the reference (`r0`).
    pub name: String,
    /// The heaviest item it can pick up.
    pub capacity: f64,
}

/// A machine's fixed data.
#[derive(Clone, Debug, PartialEq)]
pub struct MachineSpec {
    /// Its name (`m0`).
    pub name: String,
    /// Where it stands.
    pub at: Loc,
}

/// A pallet's fixed data.
#[derive(Clone, Debug, PartialEq)]
pub struct PalletSpec {
    /// Its name (`p0`).
    pub name: String,
    /// Where it stands (`None`: the reference's problem gives it no
    /// location, and a method that goes there fails).
    pub at: Option<Loc>,
}

/// An object's fixed data.
#[derive(Clone, Debug, PartialEq)]
pub struct ObjectSpec {
    /// Its name (`o0`).
    pub name: String,
    /// Its weight.
    pub weight: f64,
}

/// An object class.
#[derive(Clone, Debug, PartialEq)]
pub struct ClassSpec {
    /// Its name (`type0`).
    pub name: String,
    /// Its objects, in the file's order.
    pub objects: Vec<ObjId>,
}

/// A root task and when it arrives.
#[derive(Clone, Debug, PartialEq)]
pub struct Arrival {
    /// The reference's arrival: the round of its round-robin loop (1 = at once).
    pub round: u32,
    /// The classes ordered.
    pub order: Vec<ClassId>,
}

/// The floor plan: locations and shortest ground distances.
#[derive(Clone, Debug, PartialEq)]
pub struct FloorMap {
    /// The locations, in the file's order.
    pub locations: Vec<Loc>,
    index: BTreeMap<Loc, usize>,
    /// `dist[i][j]`: shortest distance from location i to j, if reachable.
    dist: Vec<Vec<Option<f64>>>,
}

impl FloorMap {
    /// The shortest ground distance from `a` to `b` (the reference's
    /// Dijkstra), if both are locations and `b` can be reached.
    pub fn distance(&self, a: Loc, b: Loc) -> Option<f64> {
        let (i, j) = (*self.index.get(&a)?, *self.index.get(&b)?);
        self.dist[i][j]
    }
}

/// A checked problem.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    /// The reference's name (`problem12`).
    pub name: String,
    /// The reference's file it was converted from.
    pub source: String,
    /// The map.
    pub map: FloorMap,
    /// Where packages are shipped from.
    pub shipping_doc: Loc,
    /// Robots.
    pub robots: Vec<RobotSpec>,
    /// Machines.
    pub machines: Vec<MachineSpec>,
    /// Pallets, in the order the reference's set literal writes them.
    pub pallets: Vec<PalletSpec>,
    /// Objects.
    pub objects: Vec<ObjectSpec>,
    /// Classes.
    pub classes: Vec<ClassSpec>,
    /// The duration tables.
    pub durations: Durations,
    /// The root tasks, by arrival (stable for equal rounds).
    pub tasks: Vec<Arrival>,
    /// The initial state.
    pub start: State,
}

fn invalid(origin: &str, field: &str, message: impl Into<String>) -> ProblemError {
    ProblemError::Invalid { origin: origin.into(), field: field.into(), message: message.into() }
}

impl Problem {
    /// Parse and check a problem file's text; `origin` names it in errors.
    pub fn parse(text: &str, origin: &str) -> Result<Problem, ProblemError> {
        let f: ProblemFile = toml::from_str(text)
            .map_err(|e| ProblemError::Parse { origin: origin.into(), message: e.to_string() })?;
        if f.domain != "deliver" {
            return Err(invalid(
                origin,
                "domain",
                format!("expected \"deliver\", got {:?}", f.domain),
            ));
        }
        let map = build_map(&f.map, origin)?;
        let loc = |l: u32, field: &str| -> Result<Loc, ProblemError> {
            if map.index.contains_key(&Loc(l)) {
                Ok(Loc(l))
            } else {
                Err(invalid(origin, field, format!("location {l} is not on the map")))
            }
        };
        let shipping_doc = loc(f.shipping_doc, "shipping_doc")?;
        let mut names = std::collections::BTreeSet::new();
        let mut unique = |name: &str, field: String| -> Result<(), ProblemError> {
            if names.insert(name.to_string()) {
                Ok(())
            } else {
                Err(invalid(origin, &field, format!("the name {name:?} is used twice")))
            }
        };
        let weight_ok = |x: f64| x.is_finite() && x >= 0.0;
        let mut robots = Vec::new();
        let mut robot_states = Vec::new();
        for (i, r) in f.robot.iter().enumerate() {
            unique(&r.name, format!("robot[{i}].name"))?;
            if !weight_ok(r.capacity) {
                return Err(invalid(
                    origin,
                    &format!("robot[{i}].capacity"),
                    "must be finite and not negative",
                ));
            }
            let at = loc(r.at, &format!("robot[{i}].at"))?;
            robots.push(RobotSpec { name: r.name.clone(), capacity: r.capacity });
            robot_states.push(Robot { at, load: None, busy: r.busy });
        }
        let mut machines = Vec::new();
        let mut machine_states = Vec::new();
        for (i, m) in f.machine.iter().enumerate() {
            unique(&m.name, format!("machine[{i}].name"))?;
            let at = loc(m.at, &format!("machine[{i}].at"))?;
            machines.push(MachineSpec { name: m.name.clone(), at });
            machine_states.push(Machine { busy: None, uses: m.uses });
        }
        let mut pallets = Vec::new();
        for (i, p) in f.pallet.iter().enumerate() {
            unique(&p.name, format!("pallet[{i}].name"))?;
            let at = match p.at {
                Some(l) => Some(loc(l, &format!("pallet[{i}].at"))?),
                None => None,
            };
            pallets.push(PalletSpec { name: p.name.clone(), at });
        }
        let mut objects = Vec::new();
        let mut object_states = Vec::new();
        for (i, o) in f.object.iter().enumerate() {
            unique(&o.name, format!("object[{i}].name"))?;
            if !weight_ok(o.weight) {
                return Err(invalid(
                    origin,
                    &format!("object[{i}].weight"),
                    "must be finite and not negative",
                ));
            }
            let at = loc(o.at, &format!("object[{i}].at"))?;
            objects.push(ObjectSpec { name: o.name.clone(), weight: o.weight });
            object_states.push(Object { at: Place::At(at), available: o.available });
        }
        let object_id = |name: &str, field: &str| -> Result<ObjId, ProblemError> {
            objects
                .iter()
                .position(|o| o.name == name)
                .map(|i| ObjId(i as u16))
                .ok_or_else(|| invalid(origin, field, format!("no object is called {name:?}")))
        };
        let mut classes: Vec<ClassSpec> = Vec::new();
        for (i, c) in f.class.iter().enumerate() {
            if classes.iter().any(|k| k.name == c.name) {
                return Err(invalid(
                    origin,
                    &format!("class[{i}].name"),
                    format!("the class {:?} is given twice", c.name),
                ));
            }
            let objs = c
                .objects
                .iter()
                .enumerate()
                .map(|(j, o)| object_id(o, &format!("class[{i}].objects[{j}]")))
                .collect::<Result<Vec<_>, _>>()?;
            classes.push(ClassSpec { name: c.name.clone(), objects: objs });
        }
        f.durations.counter.check(origin, "counter")?;
        let mut tasks = Vec::new();
        for (i, t) in f.task.iter().enumerate() {
            if t.round == 0 {
                return Err(invalid(origin, &format!("task[{i}].round"), "rounds count from 1"));
            }
            if t.order.is_empty() {
                return Err(invalid(
                    origin,
                    &format!("task[{i}].order"),
                    "an order names at least one class",
                ));
            }
            let order = t
                .order
                .iter()
                .enumerate()
                .map(|(j, c)| {
                    classes.iter().position(|k| &k.name == c).map(|x| ClassId(x as u16)).ok_or_else(
                        || {
                            invalid(
                                origin,
                                &format!("task[{i}].order[{j}]"),
                                format!("no class is called {c:?}"),
                            )
                        },
                    )
                })
                .collect::<Result<Vec<_>, _>>()?;
            tasks.push(Arrival { round: t.round, order });
        }
        tasks.sort_by_key(|t| t.round);
        let too_many = |n: usize| n > u16::MAX as usize;
        if too_many(robots.len())
            || too_many(machines.len())
            || too_many(pallets.len())
            || too_many(objects.len())
        {
            return Err(invalid(origin, "robot", "at most 65535 of each kind"));
        }
        Ok(Problem {
            name: f.name,
            source: f.source,
            map,
            shipping_doc,
            robots,
            machines,
            pallets,
            objects,
            classes,
            durations: f.durations,
            tasks,
            start: State {
                robots: robot_states,
                machines: machine_states,
                objects: object_states,
                packages: Vec::new(),
                next_order: 0,
                next_redo: 1,
                redo: Vec::new(),
            },
        })
    }

    /// Where every machine stands, by [`crate::MachineId`].
    pub fn machine_locations(&self) -> Vec<Loc> {
        self.machines.iter().map(|m| m.at).collect()
    }
}

/// The map, with every shortest distance (the reference's Dijkstra: only
/// the listed locations are expanded; each listed neighbour's road must have
/// a length, keyed by its two ends in increasing order).
fn build_map(m: &MapFile, origin: &str) -> Result<FloorMap, ProblemError> {
    let mut index = BTreeMap::new();
    for (i, &l) in m.locations.iter().enumerate() {
        if index.insert(Loc(l), i).is_some() {
            return Err(invalid(
                origin,
                &format!("map.locations[{i}]"),
                format!("location {l} is listed twice"),
            ));
        }
    }
    let mut roads = BTreeMap::new();
    for (i, r) in m.road.iter().enumerate() {
        if !(r.length.is_finite() && r.length >= 0.0) {
            return Err(invalid(
                origin,
                &format!("map.road[{i}].length"),
                "must be finite and not negative",
            ));
        }
        let (a, b) = (r.between[0].min(r.between[1]), r.between[0].max(r.between[1]));
        roads.insert((a, b), r.length);
    }
    let n = m.locations.len();
    let mut adj: Vec<Vec<(usize, f64)>> = vec![Vec::new(); n];
    for (i, a) in m.adjacent.iter().enumerate() {
        let Some(&from) = index.get(&Loc(a.from)) else {
            return Err(invalid(
                origin,
                &format!("map.adjacent[{i}].from"),
                format!("location {} is not on the map", a.from),
            ));
        };
        for (j, &t) in a.to.iter().enumerate() {
            let field = format!("map.adjacent[{i}].to[{j}]");
            let Some(&to) = index.get(&Loc(t)) else {
                return Err(invalid(origin, &field, format!("location {t} is not on the map")));
            };
            let Some(&len) = roads.get(&(a.from.min(t), a.from.max(t))) else {
                return Err(invalid(
                    origin,
                    &field,
                    format!("no map.road between {} and {t}", a.from),
                ));
            };
            adj[from].push((to, len));
        }
    }
    let dist = (0..n)
        .map(|s| {
            let mut d: Vec<Option<f64>> = vec![None; n];
            let mut done = vec![false; n];
            d[s] = Some(0.0);
            loop {
                let next = (0..n)
                    .filter(|&i| !done[i] && d[i].is_some())
                    .min_by(|&a, &b| d[a].partial_cmp(&d[b]).unwrap_or(std::cmp::Ordering::Equal));
                let Some(u) = next else { break };
                done[u] = true;
                let du = d[u].unwrap_or(0.0);
                for &(v, len) in &adj[u] {
                    if d[v].is_none_or(|dv| du + len < dv) {
                        d[v] = Some(du + len);
                    }
                }
            }
            d
        })
        .collect();
    Ok(FloorMap { locations: m.locations.iter().map(|&l| Loc(l)).collect(), index, dist })
}

#[cfg(test)]
mod tests {
    use super::*;

    const SMALL: &str = r#"
domain = "deliver"
name = "t"
source = "x"
shipping_doc = 1
[map]
locations = [1, 2, 3]
[[map.adjacent]]
from = 1
to = [2]
[[map.adjacent]]
from = 2
to = [1, 3]
[[map.adjacent]]
from = 3
to = [2]
[[map.road]]
between = [1, 2]
length = 1.5
[[map.road]]
between = [2, 3]
length = 2.0
[[robot]]
name = "r1"
capacity = 3
at = 2
busy = false
[[machine]]
name = "m1"
at = 3
uses = 1
[[object]]
name = "o1"
weight = 5
at = 2
available = true
[[class]]
name = "type1"
objects = ["o1"]
[durations.counter]
wrap = { kind = "normal", mean = 5.0, sd = 0.5, min = 1.0 }
pickup = { kind = "normal", mean = 4.0, sd = 1.0, min = 1.0 }
putdown = { kind = "normal", mean = 4.0, sd = 1.0, min = 1.0 }
load_machine = { kind = "normal", mean = 3.0, sd = 0.5, min = 1.0 }
move_robot = { kind = "plus_distance", seconds = 1 }
acquire_robot = { kind = "fixed", seconds = 1 }
free_robot = { kind = "fixed", seconds = 1 }
wait = { kind = "fixed", seconds = 5 }
[durations.time]
wrap = { kind = "normal", mean = 5.0, sd = 0.5, min = 1.0 }
pickup = { kind = "normal", mean = 4.0, sd = 1.0, min = 1.0 }
putdown = { kind = "normal", mean = 4.0, sd = 1.0, min = 1.0 }
load_machine = { kind = "normal", mean = 3.0, sd = 0.5, min = 1.0 }
move_robot = { kind = "plus_distance", seconds = 1 }
acquire_robot = { kind = "fixed", seconds = 1 }
free_robot = { kind = "fixed", seconds = 1 }
wait = { kind = "fixed", seconds = 5 }
[[task]]
round = 1
order = ["type1"]
"#;

    #[test]
    fn a_small_problem_parses_with_its_distances() {
        let p = Problem::parse(SMALL, "small.toml").unwrap();
        assert_eq!(p.map.distance(Loc(1), Loc(3)), Some(3.5));
        assert_eq!(p.map.distance(Loc(3), Loc(3)), Some(0.0));
        assert_eq!(p.map.distance(Loc(3), Loc(9)), None);
        assert_eq!(p.tasks, vec![Arrival { round: 1, order: vec![ClassId(0)] }]);
        assert_eq!(p.start.robots[0].at, Loc(2));
    }

    #[test]
    fn errors_name_the_file_and_the_field() {
        let bad = SMALL.replace("at = 2\nbusy", "at = 9\nbusy");
        let e = Problem::parse(&bad, "small.toml").unwrap_err();
        assert_eq!(e.to_string(), "small.toml: robot[0].at: location 9 is not on the map");
        let bad = SMALL.replace("order = [\"type1\"]", "order = [\"type7\"]");
        let e = Problem::parse(&bad, "small.toml").unwrap_err().to_string();
        assert!(e.contains("task[0].order[0]") && e.contains("type7"), "{e}");
        let bad = SMALL.replace("between = [2, 3]", "between = [1, 3]");
        let e = Problem::parse(&bad, "small.toml").unwrap_err().to_string();
        assert!(e.contains("map.adjacent[1].to[1]"), "{e}");
        let bad = SMALL.replace("uses = 1", "uses = 1\ncolour = 3");
        let e = Problem::parse(&bad, "small.toml").unwrap_err().to_string();
        assert!(e.starts_with("small.toml: ") && e.contains("colour"), "{e}");
        let bad = SMALL.replace(
            "wrap = { kind = \"normal\", mean = 5.0, sd = 0.5, min = 1.0 }\npickup",
            "wrap = { kind = \"beta\", a = 2.0, b = 2.0 }\npickup",
        );
        let e = Problem::parse(&bad, "small.toml").unwrap_err().to_string();
        assert!(e.contains("durations.counter.wrap"), "{e}");
    }

    #[test]
    fn the_reference_cost_is_the_draw_after_seed_5000() {
        let p = Problem::parse(SMALL, "small.toml").unwrap();
        let c = &p.durations.counter;
        // numpy.random.seed(5000); max(1, numpy.random.normal(4, 1)) = 3.3562831926370715
        assert_eq!(c.pickup.reference_cost(0.0), 3.3562831926370715);
        assert_eq!(c.wrap.reference_cost(0.0), 4.678141596318536);
        assert_eq!(c.move_robot.reference_cost(2.5), 3.5);
        assert_eq!(c.wait.reference_cost(0.0), 5.0);
    }
}
