//! The problem format (TOML, converted from the reference's problem files
//! by `tools/reference/convert_deliver.py`), its parsing and its checks.
//!
//! A parsed file is checked whole before anything runs: every location,
//! robot, object and class it names exists, every road of the map has a
//! length, the durations the domain draws are of kinds it can draw. An
//! error names the file and the field (`robot[2].at`).

use serde::Deserialize;
use thiserror::Error;

pub use crate::durations::{Chance, Duration, DurationTable, Durations};
pub use crate::map::FloorMap;
use crate::map::{build_map, MapFile};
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

pub(crate) fn invalid(origin: &str, field: &str, message: impl Into<String>) -> ProblemError {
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
