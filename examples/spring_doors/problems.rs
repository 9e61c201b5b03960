//! The problems: layouts, robots, objects and their goals, and which doors
//! are really spring doors (the world's truth; the belief starts with every
//! kind unknown).
//!
//! Five follow published SD problem files (rooms, passages, doors, robots,
//! object and goal as there); one (`ring`) is ours, to give the route
//! choice a loop. Where a published file gives no door types (the older
//! `rae_release` files) the types are ours, and so are all rewards.

use serde::{Deserialize, Serialize};

use super::{
    Bot, Door, DoorId, Item, Kind, Load, Loc, Model, Obj, Place, Robot, SpringDoors, State, Status,
    Task,
};

/// The fixed map: rooms and the passages between them, some with a door.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Layout {
    /// Number of rooms (`Loc(1)` to `Loc(rooms)`).
    pub rooms: u8,
    /// Passages: two rooms and the door between them, if any.
    pub edges: Vec<(Loc, Loc, Option<DoorId>)>,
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
#[derive(Clone, Debug)]
pub struct Problem {
    /// Short name.
    pub name: &'static str,
    /// Which published problem it follows.
    pub source: &'static str,
    /// The map.
    pub layout: Layout,
    /// The true kind of each door (never `Unknown`).
    pub truth: Vec<Kind>,
    /// The initial belief.
    pub start: State,
    /// The root tasks.
    pub roots: Vec<Task>,
}

impl Problem {
    /// The domain for this problem's map, with the default estimates.
    pub fn domain(&self) -> SpringDoors {
        SpringDoors::new(self.layout.clone(), Model::default())
    }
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
        name,
        source,
        layout,
        truth: truth.to_vec(),
        start,
        roots: vec![Task::Fetch { robot: Robot(0), item: Obj(0) }],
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
