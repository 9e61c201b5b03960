//! The problem format (TOML, one file per reference problem; README.md
//! lists every field) and its reading: parse with serde, refusing unknown
//! fields, then check every name and location, and build the map, the
//! initial state and the timed root tasks.

use crate::map::{Duration, Durations, Map, PersonInfo, RobotInfo};
use crate::types::{
    Altitude, Loc, LocStatus, Person, PersonStatus, Point, Robot, RobotKind, RobotStatus, State,
    Task, Weather,
};
use serde::Deserialize;
use std::sync::Arc;
use thiserror::Error;

/// A problem file that cannot be used: which file, which field, why.
#[derive(Debug, Error, PartialEq)]
#[error("{origin}: {field}: {why}")]
pub struct ProblemError {
    /// The file (as the caller names it).
    pub origin: String,
    /// The field, as a path (`tasks[0].robot`); `file` for TOML syntax.
    pub field: String,
    /// What is wrong.
    pub why: String,
}

/// A problem file as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    domain: String,
    name: String,
    source: String,
    map: MapFile,
    durations: DurationsFile,
    robots: Vec<RobotFile>,
    #[serde(default)]
    persons: Vec<PersonFile>,
    #[serde(default)]
    locations: Vec<LocationFile>,
    #[serde(default)]
    tasks: Vec<TaskFile>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MapFile {
    wheeled: Vec<String>,
    #[serde(default)]
    drones: Option<Vec<String>>,
    #[serde(default)]
    large: Option<Vec<String>>,
    #[serde(default)]
    obstacles: Vec<Point>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct DurationsFile {
    counter: Durations,
    #[serde(default)]
    time: Option<Durations>,
}

/// A robot's real status: the reference writes one, nothing reads it.
#[derive(Debug, Deserialize, Clone, Copy)]
#[serde(rename_all = "snake_case")]
enum RobotReal {
    Ok,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RobotFile {
    name: String,
    kind: RobotKind,
    at: Loc,
    #[serde(default)]
    medicine: u32,
    #[serde(default = "unknown_robot")]
    status: RobotStatus,
    #[serde(default)]
    #[allow(dead_code)] // read for completeness; the domain never uses it
    real_status: Option<RobotReal>,
    #[serde(default)]
    altitude: Option<Altitude>,
}

fn unknown_robot() -> RobotStatus {
    RobotStatus::Unknown
}

fn unknown_person() -> PersonStatus {
    PersonStatus::Unknown
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PersonFile {
    name: String,
    #[serde(default)]
    at: Option<Loc>,
    #[serde(default = "unknown_person")]
    status: PersonStatus,
    #[serde(default = "unknown_person")]
    real_status: PersonStatus,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct LocationFile {
    at: Loc,
    #[serde(default)]
    status: Option<LocStatus>,
    #[serde(default)]
    real_status: Option<LocStatus>,
    #[serde(default)]
    person: Option<String>,
    #[serde(default)]
    weather: Option<Weather>,
}

/// A task's kind in a file (the reference's task names in snake case).
#[derive(Debug, Deserialize, Clone, Copy, PartialEq)]
#[serde(rename_all = "snake_case")]
enum TaskKind {
    MoveTo,
    Rescue,
    HelpPerson,
    GetSupplies,
    Survey,
    GetRobot,
    AdjustAltitude,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct TaskFile {
    at: f64,
    task: TaskKind,
    #[serde(default)]
    robot: Option<String>,
    #[serde(default)]
    person: Option<String>,
    #[serde(default)]
    location: Option<Loc>,
}

/// A problem, read and checked.
#[derive(Clone, Debug)]
pub struct Problem {
    /// The reference's problem name (`problem19`).
    pub name: String,
    /// The reference file it came from.
    pub source: String,
    /// Rigid facts and duration tables.
    pub map: Arc<Map>,
    /// The state at the start.
    pub initial: State,
    /// Root tasks with their arrival times (the reference's `tasks` keys,
    /// which count its actor's rounds; here seconds of platform time).
    pub tasks: Vec<(f64, Task)>,
}

impl Problem {
    /// Read and check a problem file's text; `origin` names it in errors.
    pub fn parse(text: &str, origin: &str) -> Result<Problem, ProblemError> {
        let err = |field: &str, why: String| ProblemError {
            origin: origin.to_string(),
            field: field.to_string(),
            why,
        };
        let file: File = toml::from_str(text)
            .map_err(|e| err("file", e.to_string().trim_end().replace('\n', " / ")))?;
        if file.domain != "rescue" {
            return Err(err("domain", format!("{:?} is not \"rescue\"", file.domain)));
        }
        if file.robots.len() > u8::MAX as usize || file.persons.len() > u8::MAX as usize {
            return Err(err("robots", "at most 255 robots and 255 persons".into()));
        }
        let robot_by_name = |name: &str, field: &str| -> Result<Robot, ProblemError> {
            file.robots
                .iter()
                .position(|r| r.name == name)
                .map(|i| Robot(i as u8))
                .ok_or_else(|| err(field, format!("no robot named {name:?} in [[robots]]")))
        };
        let person_by_name = |name: &str, field: &str| -> Result<Person, ProblemError> {
            file.persons
                .iter()
                .position(|p| p.name == name)
                .map(|i| Person(i as u8))
                .ok_or_else(|| err(field, format!("no person named {name:?} in [[persons]]")))
        };
        for (i, r) in file.robots.iter().enumerate() {
            if file.robots[..i].iter().any(|o| o.name == r.name) {
                return Err(err(&format!("robots[{i}].name"), format!("{:?} twice", r.name)));
            }
        }
        for (i, p) in file.persons.iter().enumerate() {
            if file.persons[..i].iter().any(|o| o.name == p.name)
                || robot_by_name(&p.name, "").is_ok()
            {
                return Err(err(
                    &format!("persons[{i}].name"),
                    format!("{:?} names another", p.name),
                ));
            }
        }
        let mut wheeled = Vec::new();
        for (i, name) in file.map.wheeled.iter().enumerate() {
            let field = format!("map.wheeled[{i}]");
            // Two manual problems list a wheeled robot with no state at
            // all; the reference fails with a KeyError when it reaches it.
            // Such a name is left out (README, known differences).
            let Ok(r) = robot_by_name(name, &field) else {
                continue;
            };
            if file.robots[r.0 as usize].kind != RobotKind::Wheeled {
                return Err(err(&field, format!("{name:?} is not a wheeled robot")));
            }
            wheeled.push(r);
        }
        for (key, list) in [("map.drones", &file.map.drones), ("map.large", &file.map.large)] {
            for (i, name) in list.iter().flatten().enumerate() {
                robot_by_name(name, &format!("{key}[{i}]"))?;
            }
        }
        for (table, d) in std::iter::once(("durations.counter", &file.durations.counter))
            .chain(file.durations.time.as_ref().map(|t| ("durations.time", t)))
        {
            check_durations(d).map_err(|(f, why)| err(&format!("{table}.{f}"), why))?;
        }

        let mut real_person = Vec::new();
        let mut weather = Vec::new();
        let mut loc_status = Vec::new();
        let mut loc_real = Vec::new();
        for (i, l) in file.locations.iter().enumerate() {
            if file.locations[..i].iter().any(|o| o.at == l.at) {
                return Err(err(&format!("locations[{i}].at"), format!("{} twice", l.at)));
            }
            if let Some(name) = &l.person {
                real_person.push((l.at, person_by_name(name, &format!("locations[{i}].person"))?));
            }
            if let Some(w) = l.weather {
                weather.push((l.at, w));
            }
            if let Some(s) = l.status {
                loc_status.push((l.at, s));
            }
            if let Some(s) = l.real_status {
                loc_real.push((l.at, s));
            }
        }
        for v in [&mut loc_status, &mut loc_real] {
            v.sort_by_key(|e| e.0);
        }
        real_person.sort_by_key(|e| e.0);
        weather.sort_by_key(|e| e.0);

        let mut tasks = Vec::new();
        for (i, t) in file.tasks.iter().enumerate() {
            let f = |name: &str| format!("tasks[{i}].{name}");
            if !t.at.is_finite() || t.at < 0.0 {
                return Err(err(&f("at"), format!("{} is not a time", t.at)));
            }
            let robot = || -> Result<Robot, ProblemError> {
                let name = t.robot.as_deref().ok_or_else(|| err(&f("robot"), "missing".into()))?;
                robot_by_name(name, &f("robot"))
            };
            let person = || -> Result<Person, ProblemError> {
                let name =
                    t.person.as_deref().ok_or_else(|| err(&f("person"), "missing".into()))?;
                person_by_name(name, &f("person"))
            };
            let location = || t.location.ok_or_else(|| err(&f("location"), "missing".into()));
            let (task, uses) = match t.task {
                TaskKind::MoveTo => {
                    (Task::MoveTo { robot: robot()?, to: location()? }, (true, false, true))
                }
                TaskKind::Rescue => {
                    (Task::Rescue { robot: robot()?, person: person()? }, (true, true, false))
                }
                TaskKind::HelpPerson => {
                    (Task::HelpPerson { robot: robot()?, person: person()? }, (true, true, false))
                }
                TaskKind::GetSupplies => {
                    (Task::GetSupplies { robot: robot()? }, (true, false, false))
                }
                TaskKind::Survey => {
                    (Task::Survey { robot: robot()?, at: location()? }, (true, false, true))
                }
                TaskKind::GetRobot => (Task::GetRobot, (false, false, false)),
                TaskKind::AdjustAltitude => {
                    (Task::AdjustAltitude { robot: robot()? }, (true, false, false))
                }
            };
            for (given, used, name) in [
                (t.robot.is_some(), uses.0, "robot"),
                (t.person.is_some(), uses.1, "person"),
                (t.location.is_some(), uses.2, "location"),
            ] {
                if given && !used {
                    return Err(err(&f(name), format!("{:?} takes no {name}", t.task)));
                }
            }
            tasks.push((t.at, task));
        }

        let initial = State {
            loc: file.robots.iter().map(|r| r.at).collect(),
            medicine: file.robots.iter().map(|r| r.medicine).collect(),
            robot_status: file.robots.iter().map(|r| r.status).collect(),
            person_status: file.persons.iter().map(|p| p.status).collect(),
            person_real: file.persons.iter().map(|p| p.real_status).collect(),
            loc_status,
            loc_real,
            altitude: file.robots.iter().map(|r| r.altitude).collect(),
            image: vec![None; file.robots.len()],
            new_robot: None,
        };
        let map = Map {
            robots: file
                .robots
                .iter()
                .map(|r| RobotInfo { name: r.name.clone(), kind: r.kind })
                .collect(),
            persons: file
                .persons
                .iter()
                .map(|p| PersonInfo { name: p.name.clone(), at: p.at })
                .collect(),
            wheeled,
            obstacles: file.map.obstacles.clone(),
            real_person,
            weather,
            counter: file.durations.counter,
            time: file.durations.time,
        };
        Ok(Problem { name: file.name, source: file.source, map: Arc::new(map), initial, tasks })
    }
}

/// A `"distance"` only for the moves, figures finite and not negative.
fn check_durations(d: &Durations) -> Result<(), (String, String)> {
    let entries = [
        ("giveSupportToPerson", d.give_support_to_person, false),
        ("clearLocation", d.clear_location, false),
        ("inspectPerson", d.inspect_person, false),
        ("moveEuclidean", d.move_euclidean, true),
        ("moveCurved", d.move_curved, true),
        ("moveManhattan", d.move_manhattan, true),
        ("fly", d.fly, false),
        ("inspectLocation", d.inspect_location, false),
        ("transfer", d.transfer, false),
        ("replenishSupplies", d.replenish_supplies, false),
        ("captureImage", d.capture_image, false),
        ("changeAltitude", d.change_altitude, false),
        ("deadEnd", d.dead_end, false),
    ];
    for (name, entry, is_move) in entries {
        match entry {
            Some(Duration::Fixed(x)) if !(x.is_finite() && x >= 0.0) => {
                return Err((name.into(), format!("{x} is not a duration")))
            }
            Some(Duration::Distance(_)) if !is_move => {
                return Err((name.into(), "only moves cost their distance".into()))
            }
            _ => {}
        }
    }
    Ok(())
}
