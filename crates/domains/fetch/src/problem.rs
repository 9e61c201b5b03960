//! The problem format (TOML, converted from the reference's problem files by
//! `tools/reference/convert_fetch.py`), its parser and its checks.

use crate::types::{Loc, Pos, Robot, RobotState, State, Task, Thing};
use serde::Deserialize;
use std::collections::BTreeMap;
use thiserror::Error;

/// What is wrong with a problem file; every message names the file.
#[derive(Debug, Error, PartialEq)]
pub enum ProblemError {
    /// Not TOML, or not this format (an unknown field, a missing one, a wrong type).
    #[error("{origin}: {message}")]
    Format {
        /// The file.
        origin: String,
        /// The TOML parser's message, with the line and the field.
        message: String,
    },
    /// Well-formed, but a value makes no sense (an id nobody defines, ...).
    #[error("{origin}: {field}: {message}")]
    Invalid {
        /// The file.
        origin: String,
        /// The field, as a path into the file.
        field: String,
        /// What is wrong.
        message: String,
    },
}

// ---------------------------------------------------------------------------
// The file, as serde reads it
// ---------------------------------------------------------------------------

/// Events the fetch domain defines: none (every `eventsEnv` is empty).
#[derive(Debug, Deserialize)]
pub enum NoEvent {}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    domain: String,
    name: String,
    source: String,
    robots: Vec<String>,
    objects: Vec<String>,
    events: Vec<NoEvent>,
    emergency_handling: BTreeMap<String, bool>,
    duration: DurationTables,
    location: Vec<LocationEntry>,
    robot: Vec<RobotEntry>,
    item: Vec<ItemEntry>,
    #[serde(default)]
    task: Vec<TaskEntry>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct DurationTables {
    counter: Durations,
    time: Durations,
}

/// A DURATION table of the reference: seconds per command (also its cost).
#[derive(Clone, Copy, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Durations {
    /// `put`.
    pub put: f64,
    /// `take`.
    pub take: f64,
    /// `perceive`.
    pub perceive: f64,
    /// `charge`.
    pub charge: f64,
    /// `move`.
    #[serde(rename = "move")]
    pub mv: f64,
    /// `moveToEmergency`.
    pub move_to_emergency: f64,
    /// `moveCharger` (no command of the domain uses it).
    pub move_charger: f64,
    /// `addressEmergency`.
    pub address_emergency: f64,
    /// `wait`.
    pub wait: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct LocationEntry {
    id: u32,
    edges: Vec<u32>,
    contains: Option<Vec<String>>,
    viewed: bool,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RobotEntry {
    name: String,
    loc: u32,
    charge: i32,
    load: String,
}

#[derive(Debug, Deserialize)]
#[serde(rename_all = "snake_case")]
enum PosEntry {
    Unknown,
    Location(u32),
    Robot(String),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ItemEntry {
    name: String,
    pos: PosEntry,
}

#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(rename_all = "snake_case")]
enum TaskKind {
    Fetch,
    Search,
    Emergency,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct TaskEntry {
    at: f64,
    kind: TaskKind,
    robot: String,
    object: Option<String>,
    location: Option<u32>,
    emergency: Option<u32>,
}

// ---------------------------------------------------------------------------
// The problem, checked
// ---------------------------------------------------------------------------

/// The static map (`rv`): locations in the reference's order, and distances.
#[derive(Clone, Debug, PartialEq)]
pub struct Map {
    /// `rv.LOCATIONS`, in order (the search visits them in it).
    pub locations: Vec<Loc>,
    /// `rv.EDGES`, by location index.
    pub edges: Vec<Vec<Loc>>,
    /// Shortest path lengths in edges (the reference's GETDISTANCE), by index.
    dist: Vec<Vec<Option<u32>>>,
}

impl Map {
    /// The index of a location in `rv.LOCATIONS`.
    pub fn index(&self, l: Loc) -> Option<usize> {
        self.locations.iter().position(|&x| x == l)
    }

    /// The reference's GETDISTANCE: edges on a shortest path (`None`: no path,
    /// where the reference raises KeyError).
    pub fn distance(&self, from: Loc, to: Loc) -> Option<u32> {
        self.dist[self.index(from)?][self.index(to)?]
    }
}

/// A root task and when it arrives.
#[derive(Clone, Debug, PartialEq)]
pub struct Arrival {
    /// The reference's task counter value, used as seconds of platform time.
    pub at: f64,
    /// The root task.
    pub task: Task,
}

/// A problem, parsed and checked: everything its reference file holds.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    /// `problem12`.
    pub name: String,
    /// The reference file it was converted from.
    pub source: String,
    /// Robot names, by [`Robot`] index.
    pub robot_names: Vec<String>,
    /// `rv.ROBOTS` as given (may name robots the state does not place).
    pub rv_robots: Vec<String>,
    /// Object and charger names, by [`Thing`] index.
    pub thing_names: Vec<String>,
    /// `rv.OBJECTS`, in order (the planner's perceive samples them in it).
    pub objects: Vec<Thing>,
    /// The charger the reference's methods name (`'c1'`).
    pub charger: Thing,
    /// The map.
    pub map: Map,
    /// `DURATION.COUNTER`: the cost of each command and, in the reference's
    /// default clock mode, its duration.
    pub counter: Durations,
    /// `DURATION.TIME` (the reference's wall-clock mode only; kept as data).
    pub time: Durations,
    /// The initial belief.
    pub initial: State,
    /// `state.containers`: what each location really holds, by location
    /// index (`None`: the file gives no entry for it).
    pub containers: Vec<Option<Vec<Thing>>>,
    /// Root tasks in the order they arrive (ties in the file's order).
    pub tasks: Vec<Arrival>,
}

struct Ctx<'a> {
    origin: &'a str,
}

impl Ctx<'_> {
    fn err(&self, field: impl Into<String>, message: impl Into<String>) -> ProblemError {
        ProblemError::Invalid {
            origin: self.origin.to_string(),
            field: field.into(),
            message: message.into(),
        }
    }
}

/// Parse and check a problem file's text; `origin` names it in errors.
pub fn parse(text: &str, origin: &str) -> Result<Problem, ProblemError> {
    let file: File = toml::from_str(text)
        .map_err(|e| ProblemError::Format { origin: origin.to_string(), message: e.to_string() })?;
    let cx = Ctx { origin };
    if file.domain != "fetch" {
        return Err(cx.err("domain", format!("is {:?}, not \"fetch\"", file.domain)));
    }
    // `events` is a list of `NoEvent`, which has no values: a non-empty list
    // does not parse, and an empty one has nothing to check.
    if let Some(e) = file.events.first() {
        match *e {}
    }
    let counter = check_durations(&cx, "duration.counter", file.duration.counter)?;
    let time = check_durations(&cx, "duration.time", file.duration.time)?;

    // Locations and the map.
    let locations: Vec<Loc> = file.location.iter().map(|l| Loc(l.id)).collect();
    if locations.is_empty() {
        return Err(cx.err("location", "a problem needs at least one location"));
    }
    for (i, l) in locations.iter().enumerate() {
        if locations[..i].contains(l) {
            return Err(
                cx.err(format!("location[{i}].id"), format!("location {} is listed twice", l.0))
            );
        }
    }
    let index = |l: u32| locations.iter().position(|&x| x.0 == l);
    let mut edges = Vec::new();
    for (i, l) in file.location.iter().enumerate() {
        let mut out = Vec::new();
        for (j, &e) in l.edges.iter().enumerate() {
            index(e).ok_or_else(|| {
                cx.err(format!("location[{i}].edges[{j}]"), format!("no location {e}"))
            })?;
            out.push(Loc(e));
        }
        edges.push(out);
    }
    let dist = distances(&locations, &edges);

    // Things: objects and chargers.
    let thing_names: Vec<String> = file.item.iter().map(|t| t.name.clone()).collect();
    for (i, n) in thing_names.iter().enumerate() {
        if thing_names[..i].contains(n) {
            return Err(cx.err(format!("item[{i}].name"), format!("{n:?} is listed twice")));
        }
    }
    let thing = |field: String, n: &str| -> Result<Thing, ProblemError> {
        thing_names.iter().position(|x| x == n).map(|i| Thing(i as u8)).ok_or_else(|| {
            cx.err(field, format!("no item {n:?} (the [[item]] tables name the things)"))
        })
    };
    if thing_names.len() > u8::MAX as usize || file.robot.len() > u8::MAX as usize {
        return Err(cx.err("item", "at most 255 items and 255 robots"));
    }
    let objects = file
        .objects
        .iter()
        .enumerate()
        .map(|(i, o)| thing(format!("objects[{i}]"), o))
        .collect::<Result<Vec<_>, _>>()?;
    let charger = thing("item".into(), "c1")
        .map_err(|_| cx.err("item", "no charger \"c1\" (the reference's methods name it)"))?;
    if objects.contains(&charger) {
        return Err(cx.err("objects", "the charger c1 is not an object"));
    }

    // Robots.
    let robot_names: Vec<String> = file.robot.iter().map(|r| r.name.clone()).collect();
    let robot = |field: String, n: &str| -> Result<Robot, ProblemError> {
        robot_names.iter().position(|x| x == n).map(|i| Robot(i as u8)).ok_or_else(|| {
            cx.err(field, format!("no robot {n:?} (the [[robot]] tables place the robots)"))
        })
    };
    let mut robots = Vec::new();
    for (i, r) in file.robot.iter().enumerate() {
        if robot_names[..i].contains(&r.name) {
            return Err(cx.err(format!("robot[{i}].name"), format!("{:?} is listed twice", r.name)));
        }
        if !file.robots.contains(&r.name) {
            return Err(
                cx.err(format!("robot[{i}].name"), format!("{:?} is not in `robots`", r.name))
            );
        }
        index(r.loc)
            .ok_or_else(|| cx.err(format!("robot[{i}].loc"), format!("no location {}", r.loc)))?;
        if !(0..=1000).contains(&r.charge) {
            return Err(
                cx.err(format!("robot[{i}].charge"), format!("{} is not in 0..=1000", r.charge))
            );
        }
        let load = match r.load.as_str() {
            "nil" => None,
            n => Some(thing(format!("robot[{i}].load"), n)?),
        };
        let emergency = *file.emergency_handling.get(&r.name).ok_or_else(|| {
            cx.err("emergency_handling", format!("no entry for robot {:?}", r.name))
        })?;
        robots.push(RobotState { loc: Loc(r.loc), charge: r.charge, load, emergency });
    }

    // Where things are.
    let mut pos = Vec::new();
    for (i, t) in file.item.iter().enumerate() {
        let field = format!("item[{i}].pos");
        pos.push(match &t.pos {
            PosEntry::Unknown => Pos::Unknown,
            PosEntry::Location(l) => {
                index(*l).ok_or_else(|| cx.err(field, format!("no location {l}")))?;
                Pos::At(Loc(*l))
            }
            PosEntry::Robot(n) => Pos::With(robot(field, n)?),
        });
    }
    for (i, r) in robots.iter().enumerate() {
        if let Some(t) = r.load {
            if pos[t.0 as usize] != Pos::With(Robot(i as u8)) {
                return Err(cx.err(
                    format!("robot[{i}].load"),
                    format!("carries {:?}, whose pos does not say so", thing_names[t.0 as usize]),
                ));
            }
        }
    }

    // What the locations really hold.
    let mut containers = Vec::new();
    for (i, l) in file.location.iter().enumerate() {
        containers.push(match &l.contains {
            None => None,
            Some(list) => Some(
                list.iter()
                    .enumerate()
                    .map(|(j, o)| thing(format!("location[{i}].contains[{j}]"), o))
                    .collect::<Result<Vec<_>, _>>()?,
            ),
        });
    }
    let viewed = file.location.iter().map(|l| l.viewed).collect();

    // Tasks.
    let mut tasks = Vec::new();
    for (i, t) in file.task.iter().enumerate() {
        let field = |f: &str| format!("task[{i}].{f}");
        if !(t.at.is_finite() && t.at >= 0.0) {
            return Err(cx.err(field("at"), format!("{} is not a time >= 0", t.at)));
        }
        let r = robot(field("robot"), &t.robot)?;
        let unused = |f: &str, present: bool| {
            if present {
                Err(cx.err(field(f), format!("a {:?} task has no {f}", t.kind)))
            } else {
                Ok(())
            }
        };
        let task = match t.kind {
            TaskKind::Fetch | TaskKind::Search => {
                unused("location", t.location.is_some())?;
                unused("emergency", t.emergency.is_some())?;
                let n = t.object.as_ref().ok_or_else(|| cx.err(field("object"), "missing"))?;
                let o = thing(field("object"), n)?;
                if t.kind == TaskKind::Fetch {
                    Task::Fetch { r, o }
                } else {
                    Task::Search { r, o }
                }
            }
            TaskKind::Emergency => {
                unused("object", t.object.is_some())?;
                let l = t.location.ok_or_else(|| cx.err(field("location"), "missing"))?;
                index(l).ok_or_else(|| cx.err(field("location"), format!("no location {l}")))?;
                let e = t.emergency.ok_or_else(|| cx.err(field("emergency"), "missing"))?;
                Task::Emergency { r, l: Loc(l), i: e }
            }
        };
        tasks.push(Arrival { at: t.at, task });
    }
    // Stable: tasks at one time keep the file's order, as the reference's lists do.
    tasks.sort_by(|a, b| a.at.total_cmp(&b.at));

    Ok(Problem {
        name: file.name,
        source: file.source,
        robot_names,
        rv_robots: file.robots,
        thing_names,
        objects,
        charger,
        map: Map { locations, edges, dist },
        counter,
        time,
        initial: State { robots, pos, viewed },
        containers,
        tasks,
    })
}

fn check_durations(cx: &Ctx, table: &str, d: Durations) -> Result<Durations, ProblemError> {
    let all = [
        ("put", d.put),
        ("take", d.take),
        ("perceive", d.perceive),
        ("charge", d.charge),
        ("move", d.mv),
        ("move_to_emergency", d.move_to_emergency),
        ("move_charger", d.move_charger),
        ("address_emergency", d.address_emergency),
        ("wait", d.wait),
    ];
    for (name, v) in all {
        // The reference divides by each (efficiency is 1 / cost): zero is refused.
        if !(v.is_finite() && v > 0.0 && v <= opmodel::MAX_SECONDS) {
            return Err(cx.err(format!("{table}.{name}"), format!("{v} is not a duration > 0")));
        }
    }
    Ok(d)
}

/// Breadth-first distances over the directed edges (GETDISTANCE's unit costs).
fn distances(locations: &[Loc], edges: &[Vec<Loc>]) -> Vec<Vec<Option<u32>>> {
    let n = locations.len();
    let idx = |l: Loc| locations.iter().position(|&x| x == l);
    let mut all = Vec::with_capacity(n);
    for start in 0..n {
        let mut d = vec![None; n];
        d[start] = Some(0);
        let mut queue = std::collections::VecDeque::from([start]);
        while let Some(i) = queue.pop_front() {
            let next = d[i].map(|x| x + 1);
            for &e in &edges[i] {
                if let Some(j) = idx(e) {
                    if d[j].is_none() {
                        d[j] = next;
                        queue.push_back(j);
                    }
                }
            }
        }
        all.push(d);
    }
    all
}

#[cfg(test)]
mod tests {
    use super::*;

    const SMALL: &str = r#"
domain = "fetch"
name = "p"
source = "x.py"
robots = ["r1"]
objects = ["o1"]
events = []
[emergency_handling]
r1 = false
[duration.counter]
put = 2
take = 2
perceive = 3
charge = 5
move = 10
move_to_emergency = 5
move_charger = 15
address_emergency = 10
wait = 5
[duration.time]
put = 2
take = 2
perceive = 3
charge = 5
move = 10
move_to_emergency = 5
move_charger = 15
address_emergency = 10
wait = 5
[[location]]
id = 1
edges = [2]
contains = []
viewed = false
[[location]]
id = 2
edges = [1, 3]
contains = ["o1"]
viewed = false
[[location]]
id = 3
edges = [2]
contains = []
viewed = false
[[robot]]
name = "r1"
loc = 1
charge = 4
load = "nil"
[[item]]
name = "c1"
pos = { location = 1 }
[[item]]
name = "o1"
pos = "unknown"
[[task]]
at = 3
kind = "fetch"
robot = "r1"
object = "o1"
"#;

    #[test]
    fn a_small_problem_parses_with_its_distances() {
        let p = parse(SMALL, "small.toml").unwrap();
        assert_eq!(p.map.distance(Loc(1), Loc(3)), Some(2));
        assert_eq!(p.map.distance(Loc(2), Loc(2)), Some(0));
        assert_eq!(p.charger, Thing(0));
        assert_eq!(p.initial.pos, vec![Pos::At(Loc(1)), Pos::Unknown]);
        assert_eq!(p.containers[1], Some(vec![Thing(1)]));
        assert_eq!(
            p.tasks,
            vec![Arrival { at: 3.0, task: Task::Fetch { r: Robot(0), o: Thing(1) } }]
        );
    }

    #[test]
    fn errors_name_the_file_and_the_field() {
        let e = parse(&SMALL.replace("edges = [2]\n", "edges = [9]\n"), "f.toml").unwrap_err();
        assert_eq!(e.to_string(), "f.toml: location[0].edges[0]: no location 9");
        let e = parse(&SMALL.replace("object = \"o1\"", "object = \"o7\""), "f.toml").unwrap_err();
        assert!(e.to_string().starts_with("f.toml: task[0].object: no item \"o7\""), "{e}");
        let e = parse(
            &SMALL.replace(
                "viewed = false\n[[location]]\nid = 3",
                "viewd = false\n[[location]]\nid = 3",
            ),
            "f.toml",
        )
        .unwrap_err();
        assert!(e.to_string().contains("f.toml") && e.to_string().contains("viewd"), "{e}");
        let e = parse(&SMALL.replace("events = []", "events = [1]"), "f.toml").unwrap_err();
        assert!(matches!(e, ProblemError::Format { .. }), "{e}");
        let e = parse(&SMALL.replace("move = 10\n", "move = 0\n"), "f.toml").unwrap_err();
        assert_eq!(e.to_string(), "f.toml: duration.counter.move: 0 is not a duration > 0");
        let e = parse(&SMALL.replace("r1 = false", "r2 = false"), "f.toml").unwrap_err();
        assert_eq!(e.to_string(), "f.toml: emergency_handling: no entry for robot \"r1\"");
    }
}
