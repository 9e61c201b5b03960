//! The problem format (TOML, converted from the reference's problem files by
//! `tools/reference/convert_explore.py`): parsing with serde, then checks
//! that name the file and the field at fault.

use crate::ids::{Activity, Loc, Robot, Thing, Where};
use crate::methods::Task;
use crate::state::{Bot, State};
use crate::terrain::{Durations, Terrain};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::sync::Arc;
use thiserror::Error;

/// What is wrong with a problem file.
#[derive(Debug, Error, PartialEq)]
pub enum ProblemError {
    /// Not TOML, or not of this format (a missing or unknown field, a wrong type).
    #[error("{origin}: {message}")]
    Parse {
        /// The file.
        origin: String,
        /// The TOML reader's message (it names the line and the key).
        message: String,
    },
    /// A field whose value makes no sense.
    #[error("{origin}: {field}: {why}")]
    Invalid {
        /// The file.
        origin: String,
        /// The field, as a path (`robots[1].at`).
        field: String,
        /// What is wrong.
        why: String,
    },
}

/// One converted problem, checked.
#[derive(Clone, Debug)]
pub struct Problem {
    /// The reference's problem name (`problem12`).
    pub name: String,
    /// The reference's file it was converted from.
    pub source: String,
    /// Whether a storm is on (flights then succeed half the time); `None`
    /// when the reference's file sets none.
    pub storm: Option<bool>,
    /// The rigid data.
    pub terrain: Arc<Terrain>,
    /// The initial state.
    pub state: State,
    /// Root tasks with their arrival times, in the file's order.
    pub tasks: Vec<(f64, Task)>,
    /// The environment's events with their times.
    pub events: Vec<(f64, Task)>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    domain: String,
    name: String,
    source: String,
    storm: Option<bool>,
    durations: Durations,
    durations_time: Durations,
    map: MapFile,
    equipment: BTreeMap<String, String>,
    equipment_type: BTreeMap<String, String>,
    robots: Vec<RobotFile>,
    things: Vec<ThingFile>,
    #[serde(default)]
    tasks: Vec<TaskFile>,
    #[serde(default)]
    events: Vec<EventFile>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MapFile {
    locations: Vec<String>,
    edges: Vec<EdgeFile>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct EdgeFile {
    from: String,
    to: String,
    length: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RobotFile {
    name: String,
    at: String,
    charge: f64,
    data: u32,
    load: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ThingFile {
    name: String,
    at: String,
}

#[derive(Clone, Copy, Deserialize)]
#[serde(rename_all = "camelCase")]
enum TaskName {
    DoActivities,
    Explore,
    GetEquipment,
    FlyTo,
    MoveTo,
    Recharge,
    DepositData,
    HandleEmergency,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TaskFile {
    at: f64,
    task: TaskName,
    robot: String,
    activities: Option<Vec<(Activity, String)>>,
    activity: Option<Activity>,
    location: Option<String>,
}

#[derive(Clone, Copy, Deserialize)]
enum EventName {
    #[serde(rename = "alienSpotted")]
    AlienSpotted,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct EventFile {
    at: f64,
    event: EventName,
    location: String,
}

/// The file's `NIL` load.
const NIL: &str = "nil";

struct Checker<'a> {
    origin: &'a str,
    locations: &'a [String],
    robots: Vec<String>,
    things: Vec<String>,
}

impl Checker<'_> {
    fn bad(&self, field: impl Into<String>, why: impl Into<String>) -> ProblemError {
        ProblemError::Invalid { origin: self.origin.into(), field: field.into(), why: why.into() }
    }
    fn loc(&self, field: impl Into<String>, name: &str) -> Result<Loc, ProblemError> {
        match self.locations.iter().position(|l| l == name) {
            Some(i) => Ok(Loc(i as u8)),
            None => Err(self.bad(field, format!("unknown location {name:?}"))),
        }
    }
    fn robot(&self, field: impl Into<String>, name: &str) -> Result<Robot, ProblemError> {
        match self.robots.iter().position(|l| l == name) {
            Some(i) => Ok(Robot(i as u8)),
            None => Err(self.bad(field, format!("unknown robot {name:?}"))),
        }
    }
    fn thing(&self, field: impl Into<String>, name: &str) -> Result<Thing, ProblemError> {
        match self.things.iter().position(|l| l == name) {
            Some(i) => Ok(Thing(i as u8)),
            None => Err(self.bad(field, format!("unknown thing {name:?}"))),
        }
    }
    fn time(&self, field: String, at: f64) -> Result<f64, ProblemError> {
        if at.is_finite() && at >= 0.0 {
            Ok(at)
        } else {
            Err(self.bad(field, format!("must be a finite time >= 0, got {at}")))
        }
    }
}

fn unique(names: &[String]) -> Option<&String> {
    names.iter().enumerate().find(|(i, n)| names[..*i].contains(n)).map(|(_, n)| n)
}

impl Problem {
    /// Parse and check a problem file's text; `origin` names it in errors.
    pub fn parse(text: &str, origin: &str) -> Result<Problem, ProblemError> {
        let f: File = toml::from_str(text)
            .map_err(|e| ProblemError::Parse { origin: origin.into(), message: e.to_string() })?;
        Problem::check(f, origin)
    }

    fn check(f: File, origin: &str) -> Result<Problem, ProblemError> {
        let bad = |field: &str, why: String| ProblemError::Invalid {
            origin: origin.into(),
            field: field.into(),
            why,
        };
        if f.domain != "explore" {
            return Err(bad("domain", format!("must be \"explore\", got {:?}", f.domain)));
        }
        if f.name.is_empty() {
            return Err(bad("name", "must not be empty".into()));
        }
        for (table, d) in [("durations", &f.durations), ("durations_time", &f.durations_time)] {
            for (k, v) in d.entries() {
                if !(v.is_finite() && v >= 0.0) {
                    return Err(bad(&format!("{table}.{k}"), format!("must be >= 0, got {v}")));
                }
            }
        }
        let locations = f.map.locations.clone();
        if locations.is_empty() || locations.len() > 255 {
            return Err(bad("map.locations", "must list 1 to 255 locations".into()));
        }
        if let Some(n) = unique(&locations) {
            return Err(bad("map.locations", format!("{n:?} is listed twice")));
        }
        let robots: Vec<String> = f.robots.iter().map(|r| r.name.clone()).collect();
        let things: Vec<String> = f.things.iter().map(|t| t.name.clone()).collect();
        for (field, names) in [("robots", &robots), ("things", &things)] {
            if names.len() > 255 {
                return Err(bad(field, "at most 255".into()));
            }
            if let Some(n) = unique(names) {
                return Err(bad(field, format!("{n:?} is named twice")));
            }
        }
        // Thing positions name a location or a robot: the names must not clash.
        if let Some(r) = robots.iter().find(|r| locations.contains(r)) {
            return Err(bad("robots", format!("{r:?} is also a location")));
        }
        let c = Checker { origin, locations: &locations, robots, things };
        let mut edges = Vec::with_capacity(f.map.edges.len());
        for (i, e) in f.map.edges.iter().enumerate() {
            let a = c.loc(format!("map.edges[{i}].from"), &e.from)?;
            let b = c.loc(format!("map.edges[{i}].to"), &e.to)?;
            if !(e.length.is_finite() && e.length >= 0.0) {
                return Err(c.bad(format!("map.edges[{i}].length"), "must be >= 0"));
            }
            edges.push((a, b, e.length));
        }
        let mut equipment = [None; 5];
        for (k, v) in &f.equipment {
            let a = Activity::ALL
                .into_iter()
                .find(|a| a.name() == k)
                .ok_or_else(|| c.bad(format!("equipment.{k}"), "not an activity"))?;
            equipment[a.index()] = Some(c.thing(format!("equipment.{k}"), v)?);
        }
        let mut equipment_type = vec![None; c.things.len()];
        for (k, v) in &f.equipment_type {
            let t = c.thing(format!("equipment_type.{k}"), k)?;
            let a = Activity::ALL.into_iter().find(|a| a.name() == v).ok_or_else(|| {
                c.bad(format!("equipment_type.{k}"), format!("{v:?} is not an activity"))
            })?;
            equipment_type[t.0 as usize] = Some(a);
        }
        let mut bots = Vec::with_capacity(f.robots.len());
        for (i, r) in f.robots.iter().enumerate() {
            let at = c.loc(format!("robots[{i}].at"), &r.at)?;
            if !r.charge.is_finite() {
                return Err(c.bad(format!("robots[{i}].charge"), "must be a number"));
            }
            let load = if r.load == NIL {
                None
            } else {
                Some(c.thing(format!("robots[{i}].load"), &r.load)?)
            };
            bots.push(Bot { at, charge: r.charge, data: r.data, load });
        }
        let mut pos = Vec::with_capacity(f.things.len());
        for (i, t) in f.things.iter().enumerate() {
            let field = format!("things[{i}].at");
            let w = match c.loc(field.clone(), &t.at) {
                Ok(l) => Where::At(l),
                Err(_) => Where::With(c.robot(field, &t.at).map_err(|_| {
                    c.bad(
                        format!("things[{i}].at"),
                        format!("{:?} is neither a location nor a robot", t.at),
                    )
                })?),
            };
            pos.push(w);
        }
        let mut tasks = Vec::with_capacity(f.tasks.len());
        for (i, t) in f.tasks.iter().enumerate() {
            tasks.push((c.time(format!("tasks[{i}].at"), t.at)?, task(&c, i, t)?));
        }
        let mut events = Vec::with_capacity(f.events.len());
        for (i, e) in f.events.iter().enumerate() {
            let at = c.time(format!("events[{i}].at"), e.at)?;
            let EventName::AlienSpotted = e.event;
            let l = c.loc(format!("events[{i}].location"), &e.location)?;
            events.push((at, Task::AlienSpotted { at: l }));
        }
        let terrain = Terrain::new(
            locations.clone(),
            &edges,
            c.robots.clone(),
            c.things.clone(),
            equipment,
            equipment_type,
            f.durations,
        );
        Ok(Problem {
            name: f.name,
            source: f.source,
            storm: f.storm,
            terrain: Arc::new(terrain),
            state: State { robots: bots, things: pos },
            tasks,
            events,
        })
    }
}

/// A task entry: the fields its kind takes, and no others.
fn task(c: &Checker, i: usize, t: &TaskFile) -> Result<Task, ProblemError> {
    let robot = c.robot(format!("tasks[{i}].robot"), &t.robot)?;
    let need = |present: bool, field: &str| {
        if present {
            Ok(())
        } else {
            Err(c.bad(format!("tasks[{i}].{field}"), "missing for this task"))
        }
    };
    let (wants_acts, wants_act, wants_loc) = match t.task {
        TaskName::DoActivities => (true, false, false),
        TaskName::Explore => (false, true, true),
        TaskName::GetEquipment => (false, true, false),
        TaskName::FlyTo | TaskName::MoveTo | TaskName::HandleEmergency => (false, false, true),
        TaskName::Recharge | TaskName::DepositData => (false, false, false),
    };
    for (wanted, present, field) in [
        (wants_acts, t.activities.is_some(), "activities"),
        (wants_act, t.activity.is_some(), "activity"),
        (wants_loc, t.location.is_some(), "location"),
    ] {
        need(!wanted || present, field)?;
        if present && !wanted {
            return Err(c.bad(format!("tasks[{i}].{field}"), "not an argument of this task"));
        }
    }
    let loc = || c.loc(format!("tasks[{i}].location"), t.location.as_deref().unwrap_or(""));
    let activity = t.activity.unwrap_or(Activity::Survey);
    Ok(match t.task {
        TaskName::DoActivities => {
            let mut acts = Vec::new();
            for (k, (a, l)) in t.activities.iter().flatten().enumerate() {
                acts.push((*a, c.loc(format!("tasks[{i}].activities[{k}]"), l)?));
            }
            Task::DoActivities { robot, activities: acts.into() }
        }
        TaskName::Explore => Task::Explore { robot, activity, at: loc()? },
        TaskName::GetEquipment => Task::GetEquipment { robot, activity },
        TaskName::FlyTo => Task::FlyTo { robot, to: loc()? },
        TaskName::MoveTo => Task::MoveTo { robot, to: loc()? },
        TaskName::HandleEmergency => Task::HandleEmergency { robot, at: loc()? },
        TaskName::Recharge => Task::Recharge { robot },
        TaskName::DepositData => Task::DepositData { robot },
    })
}
