//! The rigid variables of a problem (`rv.*`) and its duration table, and
//! the reference's path search over them (`SD_GETPATH`, `SD_GETDOOR`).

use crate::types::{Command, Door, DoorKind, Loc};
use serde::{Deserialize, Serialize};

/// The reference's duration of a command in seconds (`DURATION.COUNTER`;
/// see [`crate`] for why COUNTER and not TIME).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Durations {
    /// `unlatch1`.
    pub unlatch1: f64,
    /// `unlatch2`.
    pub unlatch2: f64,
    /// `holdDoor`.
    pub hold_door: f64,
    /// `passDoor`.
    pub pass_door: f64,
    /// `releaseDoor`.
    pub release_door: f64,
    /// `move`.
    pub r#move: f64,
    /// `take`.
    pub take: f64,
    /// `put`.
    pub put: f64,
    /// `helpRobot`: no problem file has it; the reference books 7
    /// ("kluge because I forgot to add this cost in the auto-gen problems").
    pub help_robot: f64,
}

/// The cost the reference books for `helpRobot` when the table has none.
pub const HELP_ROBOT_COST: f64 = 7.0;

impl Durations {
    /// The table's figure for `c` (`None` for `fail`, which has none).
    pub fn of(&self, c: &Command) -> Option<f64> {
        Some(match c {
            Command::Unlatch1 { .. } => self.unlatch1,
            Command::Unlatch2 { .. } => self.unlatch2,
            Command::HoldDoor { .. } => self.hold_door,
            Command::PassDoor { .. } => self.pass_door,
            Command::ReleaseDoor { .. } => self.release_door,
            Command::Move { .. } => self.r#move,
            Command::Take { .. } => self.take,
            Command::Put { .. } => self.put,
            Command::HelpRobot { .. } => self.help_robot,
            Command::Fail => return None,
        })
    }
}

/// The static map and names of one problem.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Map {
    /// `rv.LOCATIONS`, in the file's order (the path search scans it).
    pub locations: Vec<Loc>,
    /// `rv.EDGES`: each location's neighbours, in the file's order.
    pub edges: Vec<(Loc, Vec<Loc>)>,
    /// `rv.DOORLOCATIONS`: ordered location pairs and their door.
    pub door_locations: Vec<((Loc, Loc), Door)>,
    /// `rv.DOORTYPES`, by [`Door`]: the truth (the belief starts unknown).
    pub door_types: Vec<DoorKind>,
    /// Robot names (`rv.ROBOTS`), by index.
    pub robots: Vec<String>,
    /// Door names (`rv.DOORS`), by index.
    pub doors: Vec<String>,
    /// Object names (`state.pos`'s keys), by index.
    pub objects: Vec<String>,
    /// The duration table.
    pub durations: Durations,
}

impl Map {
    /// The neighbours of `l` (`rv.EDGES[l]`; none if it has no entry).
    pub fn neighbours(&self, l: Loc) -> &[Loc] {
        self.edges.iter().find(|(a, _)| *a == l).map(|(_, n)| n.as_slice()).unwrap_or(&[])
    }

    /// `SD_GETDOOR` where a door is between: the door of `(a, b)`, else of
    /// `(b, a)`, as the reference looks them up.
    pub fn door_between(&self, a: Loc, b: Loc) -> Option<Door> {
        let find = |x: Loc, y: Loc| {
            self.door_locations.iter().find(|((p, q), _)| *p == x && *q == y).map(|(_, d)| *d)
        };
        find(a, b).or_else(|| find(b, a))
    }

    /// Whether `l` is one of the map's locations.
    pub fn has(&self, l: Loc) -> bool {
        self.locations.contains(&l)
    }

    /// `SD_GETPATH(from, to)` as the rooms to walk through after `from`
    /// (empty when `from == to`), or `None` when `to` cannot be reached
    /// (the reference then fails with a `KeyError`). Dijkstra with unit
    /// lengths, exactly as the reference breaks ties: the first location in
    /// `rv.LOCATIONS` order among the nearest, the first predecessor found.
    pub fn path(&self, from: Loc, to: Loc) -> Option<Vec<Loc>> {
        if from == to {
            return Some(Vec::new());
        }
        let n = self.locations.len();
        let index = |l: Loc| self.locations.iter().position(|x| *x == l);
        // Distances and predecessors by location index; `from` may be off
        // the list (the reference then still starts from it).
        let mut dist: Vec<Option<u32>> = vec![None; n];
        let mut pred: Vec<Option<Loc>> = vec![None; n];
        let mut done = vec![false; n];
        let start = index(from);
        if let Some(i) = start {
            dist[i] = Some(0);
        } else {
            // A start off the list is never scanned: nothing is reached.
            return None;
        }
        loop {
            let mut best: Option<usize> = None;
            for i in 0..n {
                if done[i] {
                    continue;
                }
                if let Some(d) = dist[i] {
                    if best.is_none_or(|b| d < dist[b].unwrap_or(u32::MAX)) {
                        best = Some(i);
                    }
                }
            }
            let Some(b) = best else { break };
            done[b] = true;
            let here = self.locations[b];
            let d = dist[b].unwrap_or(0) + 1;
            for &l in self.neighbours(here) {
                let Some(j) = index(l) else { continue };
                if dist[j].is_none_or(|old| d < old) {
                    dist[j] = Some(d);
                    pred[j] = Some(here);
                }
            }
        }
        let mut back = vec![to];
        let mut at = to;
        while at != from {
            let p = pred[index(at)?]?;
            back.push(p);
            at = p;
            if back.len() > n + 1 {
                return None;
            }
        }
        back.pop();
        back.reverse();
        Some(back)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn durations() -> Durations {
        Durations {
            unlatch1: 5.0,
            unlatch2: 5.0,
            hold_door: 2.0,
            pass_door: 3.0,
            release_door: 2.0,
            r#move: 7.0,
            take: 2.0,
            put: 2.0,
            help_robot: HELP_ROBOT_COST,
        }
    }

    /// A square 1-2-4-3-1 plus a tail 4-5: two shortest paths from 1 to 4.
    fn square(order: &[u32]) -> Map {
        let e = |a: u32, to: &[u32]| (Loc(a), to.iter().map(|&x| Loc(x)).collect());
        Map {
            locations: order.iter().map(|&x| Loc(x)).collect(),
            edges: vec![e(1, &[2, 3]), e(2, &[1, 4]), e(3, &[1, 4]), e(4, &[2, 3, 5]), e(5, &[4])],
            door_locations: vec![((Loc(4), Loc(2)), Door(0))],
            door_types: vec![DoorKind::Spring],
            robots: vec!["r1".into()],
            doors: vec!["d1".into()],
            objects: vec![],
            durations: durations(),
        }
    }

    #[test]
    fn paths_break_ties_as_the_reference_does() {
        let m = square(&[1, 2, 3, 4, 5]);
        // 2 is scanned before 3 and reaches 4 first.
        assert_eq!(m.path(Loc(1), Loc(4)), Some(vec![Loc(2), Loc(4)]));
        assert_eq!(m.path(Loc(1), Loc(5)), Some(vec![Loc(2), Loc(4), Loc(5)]));
        assert_eq!(m.path(Loc(3), Loc(3)), Some(vec![]));
        // With 3 listed before 2, 3 is the nearest scanned first.
        let m = square(&[1, 3, 2, 4, 5]);
        assert_eq!(m.path(Loc(1), Loc(4)), Some(vec![Loc(3), Loc(4)]));
        assert_eq!(m.path(Loc(1), Loc(9)), None);
    }

    #[test]
    fn doors_are_found_in_either_orientation() {
        let m = square(&[1, 2, 3, 4, 5]);
        assert_eq!(m.door_between(Loc(2), Loc(4)), Some(Door(0)));
        assert_eq!(m.door_between(Loc(4), Loc(2)), Some(Door(0)));
        assert_eq!(m.door_between(Loc(1), Loc(2)), None);
        assert_eq!(m.durations.of(&Command::Fail), None);
    }
}
