//! The problems: layouts, robots, objects and their goals, which doors
//! are really spring doors (the world's truth; the belief starts with every
//! kind unknown), the expert's estimates and the world's physics; a
//! problem as a TOML file, and its checks.
//!
//! Five follow published SD problem files (rooms, passages, doors, robots,
//! object and goal as there); one (`ring`) is ours, to give the route
//! choice a loop. Where a published file gives no door types (the older
//! `rae_release` files) the types are ours, and so are all rewards.

use std::fmt;

use opmodel::check::{probability, within_range};
use opmodel::Invalid;
use serde::{Deserialize, Serialize};

use super::{
    building_physics, Bot, Door, DoorId, Item, Kind, Load, Loc, Model, Obj, Place, Robot,
    SpringDoors, State, Status, Task,
};

/// The fixed map: rooms and the passages between them, some with a door.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Layout {
    /// Number of rooms (`Loc(1)` to `Loc(rooms)`).
    pub rooms: u8,
    /// Passages: two rooms and the door between them, if any.
    #[serde(with = "passages")]
    pub edges: Vec<Edge>,
}

/// A passage: two rooms and the door between them, if any.
pub type Edge = (Loc, Loc, Option<DoorId>);

/// The passages as a file writes them, one table each (`a`, `b` and, for a
/// passage with a door, `door`): TOML has no "none" inside an array.
mod passages {
    use super::{DoorId, Edge, Loc};
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    #[derive(Serialize, Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Passage {
        a: Loc,
        b: Loc,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        door: Option<DoorId>,
    }

    pub fn serialize<S: Serializer>(edges: &[Edge], s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(edges.iter().map(|&(a, b, door)| Passage { a, b, door }))
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<Edge>, D::Error> {
        let v = Vec::<Passage>::deserialize(d)?;
        Ok(v.into_iter().map(|p| (p.a, p.b, p.door)).collect())
    }
}

impl Layout {
    /// The passage between `a` and `b`, if they are neighbours.
    pub fn edge(&self, a: Loc, b: Loc) -> Option<Option<DoorId>> {
        self.edges
            .iter()
            .find(|(x, y, _)| (*x == a && *y == b) || (*x == b && *y == a))
            .map(|e| e.2)
    }

    /// The room on the other side of `door`, seen from `from`.
    pub fn through(&self, door: DoorId, from: Loc) -> Option<Loc> {
        self.edges.iter().find_map(|&(a, b, d)| match d {
            Some(d) if d == door && a == from => Some(b),
            Some(d) if d == door && b == from => Some(a),
            _ => None,
        })
    }

    /// The neighbours of `room`, in edge order.
    pub fn neighbours(&self, room: Loc) -> impl Iterator<Item = Loc> + '_ {
        self.edges.iter().filter_map(move |&(a, b, _)| {
            if a == room {
                Some(b)
            } else if b == room {
                Some(a)
            } else {
                None
            }
        })
    }

    /// Every simple route from `from` to `to` (the rooms after `from`), the
    /// cheapest by nominal time first, at most [`MAX_ROUTES`]. Ties keep the
    /// depth-first order of the edges, so the enumeration is stable.
    pub fn routes(&self, m: &Model, from: Loc, to: Loc) -> Vec<Vec<Loc>> {
        fn walk(l: &Layout, at: Loc, to: Loc, path: &mut Vec<Loc>, out: &mut Vec<Vec<Loc>>) {
            if at == to {
                out.push(path[1..].to_vec());
                return;
            }
            let next: Vec<Loc> = l.neighbours(at).collect();
            for n in next {
                if !path.contains(&n) {
                    path.push(n);
                    walk(l, n, to, path, out);
                    path.pop();
                }
            }
        }
        let mut out = Vec::new();
        if from != to {
            walk(self, from, to, &mut vec![from], &mut out);
        }
        let cost = |r: &Vec<Loc>| -> f64 {
            let mut at = from;
            let mut s = 0.0;
            for &n in r {
                s += match self.edge(at, n) {
                    Some(Some(_)) => m.door_s,
                    _ => m.move_s,
                };
                at = n;
            }
            s
        };
        out.sort_by(|a, b| cost(a).total_cmp(&cost(b)));
        out.truncate(MAX_ROUTES);
        out
    }
}

/// At most this many routes are offered to `via` (ours: the layouts are small).
pub const MAX_ROUTES: usize = 3;

/// One problem.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Problem {
    /// Short name.
    pub name: String,
    /// Which published problem it follows.
    pub source: String,
    /// The map.
    pub layout: Layout,
    /// The true kind of each door (never `Unknown`).
    pub truth: Vec<Kind>,
    /// The initial belief.
    pub start: State,
    /// The root tasks (run side by side, one robot each).
    pub roots: Vec<Task>,
    /// The expert's estimates, which the planner samples from.
    pub estimates: Model,
    /// How the simulated building's commands really go (its `p_spring` is
    /// unused: every kind is known in the truth).
    pub physics: Model,
}

/// Most rooms a problem may have.
pub const MAX_ROOMS: u8 = 16;
/// Most robots a problem may have.
pub const MAX_ROBOTS: usize = 8;
/// Most objects a problem may have.
pub const MAX_OBJECTS: usize = 8;
/// Longest time a command may take in a model, in seconds.
pub const MAX_COMMAND_S: f64 = 3600.0;
/// Most an object may be worth.
pub const MAX_REWARD: f64 = 1e6;

/// Why a problem file was refused.
#[allow(dead_code)] // files are read and written by the generator and its test
#[derive(Clone, Debug, PartialEq)]
pub enum ProblemError {
    /// The text is not a problem (TOML syntax, a missing or unknown field).
    Parse(String),
    /// The problem could not be written as TOML.
    Write(String),
    /// The problem is not valid (see [`Problem::check`]).
    Invalid(Invalid),
}

impl fmt::Display for ProblemError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ProblemError::Parse(e) => write!(f, "not a spring-door problem: {e}"),
            ProblemError::Write(e) => write!(f, "the problem cannot be written as TOML: {e}"),
            ProblemError::Invalid(e) => write!(f, "invalid spring-door problem: {e}"),
        }
    }
}

impl std::error::Error for ProblemError {}

impl Problem {
    /// The domain for this problem's map, with its estimates.
    pub fn domain(&self) -> SpringDoors {
        SpringDoors::new(self.layout.clone(), self.estimates.clone())
    }

    /// The problem as TOML.
    #[allow(dead_code)] // files are read and written by the generator and its test
    pub fn to_toml(&self) -> Result<String, ProblemError> {
        toml::to_string(self).map_err(|e| ProblemError::Write(e.to_string()))
    }

    /// A problem from TOML text, checked.
    #[allow(dead_code)] // files are read and written by the generator and its test
    pub fn parse(text: &str) -> Result<Problem, ProblemError> {
        let p: Problem = toml::from_str(text).map_err(|e| ProblemError::Parse(e.to_string()))?;
        p.check().map_err(ProblemError::Invalid)?;
        Ok(p)
    }

    /// Whether the problem can be run (and its indices used without fear):
    /// 2 to [`MAX_ROOMS`] rooms, passages between two different rooms each
    /// pair once, door ids `0..n` on one passage each, every room reachable;
    /// a true kind per door, never `Unknown`; 1 to [`MAX_ROBOTS`] robots
    /// and 1 to [`MAX_OBJECTS`] objects in rooms of the map, arms and doors
    /// that agree (a carried object is with its robot, a held door is held
    /// by a robot at it), no object at its goal yet; root tasks that fetch
    /// distinct objects with distinct robots; a second robot whenever a
    /// door is a spring door (a loaded robot needs a helper there); and
    /// finite, non-negative times and probabilities in both models.
    pub fn check(&self) -> Result<(), Invalid> {
        layout(&self.layout).map_err(|e| e.within("layout"))?;
        let doors = self.truth.len();
        let n_doors = self.layout.edges.iter().filter(|e| e.2.is_some()).count();
        if doors != n_doors {
            return Err(Invalid::new(
                "truth",
                format!("{doors} kinds for the layout's {n_doors} doors"),
            ));
        }
        if let Some(i) = self.truth.iter().position(|k| *k == Kind::Unknown) {
            return Err(Invalid::new(format!("truth[{i}]"), "the truth knows every kind"));
        }
        start(&self.layout, &self.start).map_err(|e| e.within("start"))?;
        let (robots, items) = (self.start.robots.len(), self.start.items.len());
        if self.roots.is_empty() {
            return Err(Invalid::new("roots", "a problem has a root task"));
        }
        let (mut fetched, mut busy) = (Vec::new(), Vec::new());
        for (i, t) in self.roots.iter().enumerate() {
            let Task::Fetch { robot, item } = *t else {
                return Err(Invalid::new(format!("roots[{i}]"), "a root task is a Fetch"));
            };
            if usize::from(robot.0) >= robots || usize::from(item.0) >= items {
                return Err(Invalid::new(format!("roots[{i}]"), "no such robot or object"));
            }
            if fetched.contains(&item) || busy.contains(&robot) {
                return Err(Invalid::new(
                    format!("roots[{i}]"),
                    "each root fetches another object with another robot",
                ));
            }
            fetched.push(item);
            busy.push(robot);
        }
        if robots < 2 && self.truth.contains(&Kind::Spring) {
            return Err(Invalid::new(
                "start.robots",
                "a spring door needs a second robot to hold it for a loaded one",
            ));
        }
        model(&self.estimates).map_err(|e| e.within("estimates"))?;
        model(&self.physics).map_err(|e| e.within("physics"))?;
        Ok(())
    }
}

/// A layout's rooms and passages (see [`Problem::check`]).
fn layout(l: &Layout) -> Result<(), Invalid> {
    if !(2..=MAX_ROOMS).contains(&l.rooms) {
        return Err(Invalid::new("rooms", format!("{} rooms: 2 to {MAX_ROOMS}", l.rooms)));
    }
    let mut doors = 0;
    for (i, &(a, b, door)) in l.edges.iter().enumerate() {
        for (end, r) in [(0, a), (1, b)] {
            loc(l, &format!("edges[{i}][{end}]"), r)?;
        }
        if a == b {
            return Err(Invalid::new(format!("edges[{i}]"), "a passage joins two rooms"));
        }
        let twice = l.edges[..i].iter().any(|&(x, y, _)| (x, y) == (a, b) || (x, y) == (b, a));
        if twice {
            return Err(Invalid::new(format!("edges[{i}]"), "a second passage between two rooms"));
        }
        doors += usize::from(door.is_some());
    }
    for d in 0..doors {
        let on = l.edges.iter().filter(|e| e.2 == Some(DoorId(d as u8))).count();
        if on != 1 {
            return Err(Invalid::new("edges", format!("door {d} is on {on} passages, not one")));
        }
    }
    let mut reached = vec![Loc(1)];
    let mut k = 0;
    while k < reached.len() {
        for n in l.neighbours(reached[k]).collect::<Vec<_>>() {
            if !reached.contains(&n) {
                reached.push(n);
            }
        }
        k += 1;
    }
    if reached.len() != usize::from(l.rooms) {
        return Err(Invalid::new("edges", "some room cannot be reached from room 1"));
    }
    Ok(())
}

/// `r` is a room of `l`.
fn loc(l: &Layout, field: &str, r: Loc) -> Result<(), Invalid> {
    if r.0 >= 1 && r.0 <= l.rooms {
        return Ok(());
    }
    Err(Invalid::new(field, format!("room {} is not one of 1 to {}", r.0, l.rooms)))
}

/// The start state against the layout (see [`Problem::check`]).
fn start(l: &Layout, s: &State) -> Result<(), Invalid> {
    let (robots, items) = (s.robots.len(), s.items.len());
    if !(1..=MAX_ROBOTS).contains(&robots) {
        return Err(Invalid::new("robots", format!("{robots} robots: 1 to {MAX_ROBOTS}")));
    }
    if !(1..=MAX_OBJECTS).contains(&items) {
        return Err(Invalid::new("items", format!("{items} objects: 1 to {MAX_OBJECTS}")));
    }
    let n_doors = l.edges.iter().filter(|e| e.2.is_some()).count();
    if s.doors.len() != n_doors {
        return Err(Invalid::new(
            "doors",
            format!("{} door states for the layout's {n_doors} doors", s.doors.len()),
        ));
    }
    for (r, b) in s.robots.iter().enumerate() {
        let at = |f: &str| format!("robots[{r}].{f}");
        loc(l, &at("at"), b.at)?;
        let me = Robot(r as u8);
        let agrees = match b.load {
            Load::Free => true,
            Load::Carrying(o) => {
                s.items.get(usize::from(o.0)).is_some_and(|i| i.at == Place::With(me))
            }
            Load::Holding(d) => {
                s.doors.get(usize::from(d.0)).is_some_and(|x| x.status == Status::Held(me))
                    && l.through(d, b.at).is_some()
            }
        };
        if !agrees {
            return Err(Invalid::new(at("load"), "the arm and what it carries or holds disagree"));
        }
    }
    for (d, x) in s.doors.iter().enumerate() {
        if let Status::Held(r) = x.status {
            let holds = s.robots.get(usize::from(r.0)).map(|b| b.load);
            if holds != Some(Load::Holding(DoorId(d as u8))) {
                return Err(Invalid::new(
                    format!("doors[{d}].status"),
                    "held by a robot not holding it",
                ));
            }
        }
    }
    for (o, it) in s.items.iter().enumerate() {
        let at = |f: &str| format!("items[{o}].{f}");
        match it.at {
            Place::In(r) => loc(l, &at("at"), r)?,
            Place::With(r) => {
                let load = s.robots.get(usize::from(r.0)).map(|b| b.load);
                if load != Some(Load::Carrying(Obj(o as u8))) {
                    return Err(Invalid::new(at("at"), "with a robot that does not carry it"));
                }
            }
        }
        loc(l, &at("goal"), it.goal)?;
        if it.at == Place::In(it.goal) {
            return Err(Invalid::new(at("at"), "already at its goal"));
        }
        within_range(at("reward"), it.reward, 0.0, MAX_REWARD)?;
    }
    Ok(())
}

/// A model's times and probabilities.
fn model(m: &Model) -> Result<(), Invalid> {
    for (field, t) in [
        ("move_s", m.move_s),
        ("unlatch_s[0]", m.unlatch_s[0]),
        ("unlatch_s[1]", m.unlatch_s[1]),
        ("hold_s", m.hold_s),
        ("pass_s", m.pass_s),
        ("release_s", m.release_s),
        ("take_s", m.take_s),
        ("put_s", m.put_s),
        ("door_s", m.door_s),
    ] {
        within_range(field, t, 0.0, MAX_COMMAND_S)?;
    }
    for (field, p) in [
        ("p_move", m.p_move),
        ("p_unlatch[0]", m.p_unlatch[0]),
        ("p_unlatch[1]", m.p_unlatch[1]),
        ("p_spring", m.p_spring),
    ] {
        probability(field, p)?;
    }
    Ok(())
}

/// Build a problem: `edges` as (room, room, door index), robots' rooms,
/// one object in `item_at` to go to `goal` with robot 0.
#[allow(clippy::too_many_arguments)]
fn problem(
    name: &'static str,
    source: &'static str,
    rooms: u8,
    edges: &[(u8, u8, Option<u8>)],
    truth: &[Kind],
    robots: &[u8],
    item_at: u8,
    goal: u8,
) -> Problem {
    let layout = Layout {
        rooms,
        edges: edges.iter().map(|&(a, b, d)| (Loc(a), Loc(b), d.map(DoorId))).collect(),
    };
    let start = State {
        robots: robots.iter().map(|&r| Bot { at: Loc(r), load: Load::Free }).collect(),
        doors: truth.iter().map(|_| Door { status: Status::Closed, kind: Kind::Unknown }).collect(),
        items: vec![Item { at: Place::In(Loc(item_at)), goal: Loc(goal), reward: 10.0 }],
    };
    Problem {
        name: name.into(),
        source: source.into(),
        layout,
        truth: truth.to_vec(),
        start,
        roots: vec![Task::Fetch { robot: Robot(0), item: Obj(0) }],
        estimates: Model::default(),
        physics: building_physics(),
    }
}

use Kind::{Ordinary as O, Spring as S};

/// Every problem, in a fixed order.
pub fn problems() -> Vec<Problem> {
    vec![
        // Three rooms over a hallway 4-5-6, a door into each (1-4, 2-5,
        // 3-6); r1 in 1, r2 in 2; o1 in 3 goes to 5. Door types ours.
        problem(
            "hallway",
            "rae_release problems/problem1_SD.py",
            6,
            &[(1, 4, Some(0)), (2, 5, Some(1)), (3, 6, Some(2)), (4, 5, None), (5, 6, None)],
            &[S, O, S],
            &[1, 2],
            3,
            5,
        ),
        // A line 1-2-3-4 with spring doors on 3-4 and 1-2; r1 in 2, r2 in 1,
        // r3 in 3; o1 in 1 goes to 4 (types as published).
        problem(
            "line",
            "ICAPS 2020 summer school problems/SD/auto/problem1000_SD.py",
            4,
            &[(1, 2, Some(1)), (2, 3, None), (3, 4, Some(0))],
            &[S, S],
            &[2, 1, 3],
            1,
            4,
        ),
        // The hallway map again with published types (3-6 ordinary, 2-5 and
        // 1-4 spring) and four robots: r1 in 4, r2 in 6, r3 in 5, r4 in 2;
        // o1 in 2 goes to 3.
        problem(
            "hallway4",
            "ICAPS 2020 summer school problems/SD/auto/problem1050_SD.py",
            6,
            &[(1, 4, Some(2)), (2, 5, Some(1)), (3, 6, Some(0)), (4, 5, None), (5, 6, None)],
            &[O, S, S],
            &[4, 6, 5, 2],
            2,
            3,
        ),
        // Branches off room 2 (doors on 1-2, 2-3, 2-4) and a wing 4-6-5,
        // 6-7 with a door on 6-7; four robots: r1 in 1, r2 in 4, r3 in 2, r4
        // in 7; o1 in 7 goes to 2. The published file also names a door
        // between 7 and 4, which is not a passage of its map: left out.
        // Door types ours.
        problem(
            "branches",
            "rae_release problems/problem4_SD.py (its first task)",
            7,
            &[
                (1, 2, Some(0)),
                (2, 3, Some(1)),
                (2, 4, Some(2)),
                (4, 6, None),
                (5, 6, None),
                (6, 7, Some(3)),
            ],
            &[O, S, S, O],
            &[1, 4, 2, 7],
            7,
            2,
        ),
        // Rooms around 3: 1-3 (door), 2-3, 2-5 (door), 3-4, 4-6 (door); r1
        // in 5, r2 in 6; o1 in 4 goes to 2. Door types ours.
        problem(
            "star",
            "rae_release problems/problem7_SD.py",
            6,
            &[(1, 3, Some(2)), (2, 3, None), (2, 5, Some(0)), (3, 4, None), (4, 6, Some(1))],
            &[S, S, O],
            &[5, 6],
            4,
            2,
        ),
        // Ours: a ring of five rooms. From 1 to 4 the way first enumerated
        // (nominally 24 s) passes two spring doors (1-2, 2-4); the other,
        // 1-5-3-4 (26 s), one ordinary door (3-4). r1 in 1 with the
        // object, r2 in 2.
        problem(
            "ring",
            "ours (a loop, so that routes differ)",
            5,
            &[(1, 2, Some(0)), (2, 4, Some(1)), (4, 3, Some(2)), (3, 5, None), (5, 1, None)],
            &[S, S, O],
            &[1, 2],
            1,
            4,
        ),
    ]
}
