//! The problem format (TOML, written by `tools/reference/convert_nav.py`):
//! parsing with serde, then validation into a [`Problem`] whose ids all
//! exist. Every error names the file and the field.

use std::collections::{BTreeMap, BTreeSet};

use crate::map::{Durations, Map, HELP_ROBOT_COST};
use crate::types::{
    Door, DoorKind, DoorStatus, Load, Loc, Obj, Place, Robot, State, Status, Target, Task,
};
use serde::Deserialize;
use thiserror::Error;

/// A problem file that cannot be read.
#[derive(Debug, Error, PartialEq)]
pub enum ProblemError {
    /// Not TOML, or not this format (the TOML parser's message: line, column, key).
    #[error("{origin}: {message}")]
    Parse { origin: String, message: String },
    /// A field with a value that makes no sense.
    #[error("{origin}: {field}: {message}")]
    Invalid { origin: String, field: String, message: String },
}

/// One duration table as a file writes it (the reference's keys).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DurationTable {
    pub unlatch1: f64,
    pub unlatch2: f64,
    #[serde(rename = "holdDoor")]
    pub hold_door: f64,
    #[serde(rename = "passDoor")]
    pub pass_door: f64,
    #[serde(rename = "releaseDoor")]
    pub release_door: f64,
    /// A command no nav method has (kept as the source lists it).
    #[serde(rename = "closeDoors", default)]
    pub close_doors: Option<f64>,
    #[serde(rename = "move")]
    pub r#move: f64,
    pub take: f64,
    pub put: f64,
    /// Absent from every source file (the reference books 7).
    #[serde(rename = "helpRobot", default)]
    pub help_robot: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct DurationsFile {
    counter: DurationTable,
    time: DurationTable,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct EdgeFile {
    at: u32,
    to: Vec<u32>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct DoorLocationFile {
    between: [u32; 2],
    door: String,
}

#[derive(Clone, Copy, Deserialize)]
#[serde(rename_all = "snake_case")]
enum TrueKind {
    Spring,
    Ordinary,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MapFile {
    locations: Vec<u32>,
    robots: Vec<String>,
    #[serde(default)]
    doors: Vec<String>,
    #[serde(default)]
    door_types: BTreeMap<String, TrueKind>,
    #[serde(default)]
    edges: Vec<EdgeFile>,
    #[serde(default)]
    door_locations: Vec<DoorLocationFile>,
}

#[derive(Clone, Copy, Deserialize)]
#[serde(rename_all = "snake_case")]
enum StatusFile {
    Free,
    Busy,
}

#[derive(Clone, Copy, Deserialize)]
#[serde(rename_all = "snake_case")]
enum DoorStatusFile {
    Closed,
    Opened,
    Held,
}

#[derive(Clone, Copy, Deserialize)]
#[serde(rename_all = "snake_case")]
enum KindFile {
    Unknown,
    Spring,
    Ordinary,
}

#[derive(Deserialize)]
#[serde(untagged)]
enum PosFile {
    At(u32),
    With(String),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StateFile {
    load: BTreeMap<String, String>,
    status: BTreeMap<String, StatusFile>,
    loc: BTreeMap<String, u32>,
    pos: BTreeMap<String, PosFile>,
    #[serde(default)]
    door_status: BTreeMap<String, DoorStatusFile>,
    #[serde(default)]
    door_type: BTreeMap<String, KindFile>,
}

#[derive(Deserialize)]
#[serde(tag = "task", rename_all = "snake_case", deny_unknown_fields)]
enum TaskFile {
    Fetch { at: u32, robot: String, object: String, to: u32 },
    MoveTo { at: u32, robot: String, to: u32 },
    Collision { at: u32, robot: String },
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    domain: String,
    name: String,
    source: String,
    durations: DurationsFile,
    map: MapFile,
    state: StateFile,
    #[serde(default)]
    tasks: Vec<TaskFile>,
}

/// A root task and when it arrives.
#[derive(Clone, Debug, PartialEq)]
pub struct Arrival {
    /// The reference's arrival key (`tasks = {5: ...}`): the actor's round
    /// in which it arrives (see [`crate`] for how our clock maps it).
    pub at: u32,
    /// The task.
    pub task: Task,
}

/// A validated problem.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    /// The reference's file stem, e.g. `problem1000`.
    pub name: String,
    /// The source file in the reference, e.g. `domains/nav/problems/auto/problem1000_SD.py`.
    pub source: String,
    /// The static map, names and the COUNTER durations.
    pub map: Map,
    /// `DURATION.TIME` (read, checked and kept; the reference's counter mode never uses it).
    pub time_table: DurationTable,
    /// The initial state.
    pub state: State,
    /// Root tasks by arrival, in the file's order.
    pub tasks: Vec<Arrival>,
}

struct V<'a> {
    origin: &'a str,
}

impl V<'_> {
    fn err<T>(
        &self,
        field: impl Into<String>,
        message: impl Into<String>,
    ) -> Result<T, ProblemError> {
        Err(ProblemError::Invalid {
            origin: self.origin.to_string(),
            field: field.into(),
            message: message.into(),
        })
    }

    fn names(&self, field: &str, names: &[String]) -> Result<(), ProblemError> {
        let mut seen = BTreeSet::new();
        for (i, n) in names.iter().enumerate() {
            if n.is_empty() || !seen.insert(n) {
                return self.err(format!("{field}[{i}]"), format!("{n:?} is empty or repeated"));
            }
        }
        if names.len() > u8::MAX as usize {
            return self.err(field, "too many");
        }
        Ok(())
    }

    fn index(
        &self,
        field: &str,
        names: &[String],
        name: &str,
        what: &str,
    ) -> Result<u8, ProblemError> {
        match names.iter().position(|n| n == name) {
            Some(i) => Ok(i as u8),
            None => self.err(field, format!("{name:?} is not a {what} of the map")),
        }
    }

    fn loc(&self, field: &str, locations: &[Loc], l: u32) -> Result<Loc, ProblemError> {
        if locations.contains(&Loc(l)) {
            Ok(Loc(l))
        } else {
            self.err(field, format!("{l} is not one of map.locations"))
        }
    }

    /// The map's names as keys, each exactly once.
    fn keys<T>(
        &self,
        field: &str,
        map: &BTreeMap<String, T>,
        names: &[String],
    ) -> Result<(), ProblemError> {
        for k in map.keys() {
            if !names.contains(k) {
                return self.err(format!("{field}.{k}"), "not on the map");
            }
        }
        for n in names {
            if !map.contains_key(n) {
                return self.err(field, format!("{n:?} is missing"));
            }
        }
        Ok(())
    }

    fn durations(&self, field: &str, t: &DurationTable) -> Result<(), ProblemError> {
        let all = [
            ("unlatch1", Some(t.unlatch1)),
            ("unlatch2", Some(t.unlatch2)),
            ("holdDoor", Some(t.hold_door)),
            ("passDoor", Some(t.pass_door)),
            ("releaseDoor", Some(t.release_door)),
            ("closeDoors", t.close_doors),
            ("move", Some(t.r#move)),
            ("take", Some(t.take)),
            ("put", Some(t.put)),
            ("helpRobot", t.help_robot),
        ];
        for (k, v) in all {
            if let Some(v) = v {
                if !(v.is_finite() && v > 0.0) {
                    return self.err(format!("{field}.{k}"), format!("{v} is not a duration > 0"));
                }
            }
        }
        Ok(())
    }
}

impl Problem {
    /// Parse and validate a problem file's text; `origin` names it in errors.
    pub fn parse(text: &str, origin: &str) -> Result<Problem, ProblemError> {
        let f: File = toml::from_str(text).map_err(|e| ProblemError::Parse {
            origin: origin.to_string(),
            message: e.to_string().trim_end().to_string(),
        })?;
        let v = V { origin };
        if f.domain != "nav" {
            return v.err("domain", format!("{:?} is not \"nav\"", f.domain));
        }
        if f.name.is_empty() {
            return v.err("name", "empty");
        }
        v.durations("durations.counter", &f.durations.counter)?;
        v.durations("durations.time", &f.durations.time)?;
        let m = &f.map;
        let mut seen = BTreeSet::new();
        for (i, l) in m.locations.iter().enumerate() {
            if !seen.insert(*l) {
                return v.err(format!("map.locations[{i}]"), format!("{l} is repeated"));
            }
        }
        let locations: Vec<Loc> = m.locations.iter().map(|&l| Loc(l)).collect();
        v.names("map.robots", &m.robots)?;
        v.names("map.doors", &m.doors)?;
        if m.robots.is_empty() {
            return v.err("map.robots", "no robots");
        }
        v.keys("map.door_types", &m.door_types, &m.doors)?;
        let door_types = m
            .doors
            .iter()
            .map(|d| match m.door_types[d] {
                TrueKind::Spring => DoorKind::Spring,
                TrueKind::Ordinary => DoorKind::Ordinary,
            })
            .collect();
        let mut edges = Vec::new();
        for (i, e) in m.edges.iter().enumerate() {
            let field = format!("map.edges[{i}]");
            let at = v.loc(&format!("{field}.at"), &locations, e.at)?;
            if edges.iter().any(|(a, _): &(Loc, Vec<Loc>)| *a == at) {
                return v.err(format!("{field}.at"), format!("{} has two entries", at));
            }
            let to =
                e.to.iter()
                    .enumerate()
                    .map(|(j, &l)| v.loc(&format!("{field}.to[{j}]"), &locations, l))
                    .collect::<Result<Vec<_>, _>>()?;
            edges.push((at, to));
        }
        for l in &locations {
            if !edges.iter().any(|(a, _)| a == l) {
                // The reference's path search reads `rv.EDGES[l]` for every location.
                return v.err("map.edges", format!("location {l} has no entry"));
            }
        }
        let mut door_locations = Vec::new();
        for (i, dl) in m.door_locations.iter().enumerate() {
            let field = format!("map.door_locations[{i}]");
            let a = v.loc(&format!("{field}.between[0]"), &locations, dl.between[0])?;
            let b = v.loc(&format!("{field}.between[1]"), &locations, dl.between[1])?;
            let d = v.index(&format!("{field}.door"), &m.doors, &dl.door, "door")?;
            door_locations.push(((a, b), Door(d)));
        }

        let s = &f.state;
        v.keys("state.load", &s.load, &m.robots)?;
        v.keys("state.status", &s.status, &m.robots)?;
        v.keys("state.loc", &s.loc, &m.robots)?;
        v.keys("state.door_status", &s.door_status, &m.doors)?;
        v.keys("state.door_type", &s.door_type, &m.doors)?;
        let objects: Vec<String> = s.pos.keys().cloned().collect();
        v.names("state.pos", &objects)?;
        let mut state = State {
            load: Vec::new(),
            status: Vec::new(),
            loc: Vec::new(),
            pos: Vec::new(),
            door_status: Vec::new(),
            door_type: Vec::new(),
        };
        for r in &m.robots {
            let load = match s.load[r].as_str() {
                "nil" => Load::Nil,
                "H" => Load::Door,
                o => {
                    Load::Object(Obj(v.index(&format!("state.load.{r}"), &objects, o, "object")?))
                }
            };
            state.load.push(load);
            state.status.push(match s.status[r] {
                StatusFile::Free => Status::Free,
                StatusFile::Busy => Status::Busy,
            });
            state.loc.push(v.loc(&format!("state.loc.{r}"), &locations, s.loc[r])?);
        }
        for o in &objects {
            let field = format!("state.pos.{o}");
            state.pos.push(match &s.pos[o] {
                PosFile::At(l) => Place::At(v.loc(&field, &locations, *l)?),
                PosFile::With(r) => Place::With(Robot(v.index(&field, &m.robots, r, "robot")?)),
            });
        }
        for d in &m.doors {
            state.door_status.push(match s.door_status[d] {
                DoorStatusFile::Closed => DoorStatus::Closed,
                DoorStatusFile::Opened => DoorStatus::Opened,
                DoorStatusFile::Held => DoorStatus::Held,
            });
            state.door_type.push(match s.door_type[d] {
                KindFile::Unknown => DoorKind::Unknown,
                KindFile::Spring => DoorKind::Spring,
                KindFile::Ordinary => DoorKind::Ordinary,
            });
        }

        let mut tasks = Vec::new();
        for (i, t) in f.tasks.iter().enumerate() {
            let field = format!("tasks[{i}]");
            let robot = |name: &str| -> Result<Robot, ProblemError> {
                Ok(Robot(v.index(&format!("{field}.robot"), &m.robots, name, "robot")?))
            };
            let (at, task) = match t {
                TaskFile::Fetch { at, robot: r, object, to } => {
                    let o = v.index(&format!("{field}.object"), &objects, object, "object")?;
                    let to = v.loc(&format!("{field}.to"), &locations, *to)?;
                    (*at, Task::Fetch { robot: robot(r)?, object: Obj(o), to })
                }
                TaskFile::MoveTo { at, robot: r, to } => {
                    let to = v.loc(&format!("{field}.to"), &locations, *to)?;
                    (*at, Task::MoveTo { robot: robot(r)?, to: Target::Loc(to) })
                }
                TaskFile::Collision { at, robot: r } => (*at, Task::Collision { robot: robot(r)? }),
            };
            if at == 0 {
                return v.err(format!("{field}.at"), "arrivals count from 1");
            }
            tasks.push(Arrival { at, task });
        }

        let c = &f.durations.counter;
        let durations = Durations {
            unlatch1: c.unlatch1,
            unlatch2: c.unlatch2,
            hold_door: c.hold_door,
            pass_door: c.pass_door,
            release_door: c.release_door,
            r#move: c.r#move,
            take: c.take,
            put: c.put,
            help_robot: c.help_robot.unwrap_or(HELP_ROBOT_COST),
        };
        let map = Map {
            locations,
            edges,
            door_locations,
            door_types,
            robots: m.robots.clone(),
            doors: m.doors.clone(),
            objects,
            durations,
        };
        Ok(Problem {
            name: f.name,
            source: f.source,
            map,
            time_table: f.durations.time,
            state,
            tasks,
        })
    }
}
