//! A problem's rigid data: names, the map with the reference's shortest
//! paths, which equipment serves which activity, and the duration table.

use crate::ids::{Activity, Loc, Robot, Thing};
use serde::{Deserialize, Serialize};

/// The reference's `DURATION.COUNTER` table: how long each command runs and
/// what it costs. The reference's actor runs in its `Counter` clock mode by
/// default, where a command advances the clock by its COUNTER entry and the
/// efficiency books `1 / COUNTER` entry for a success (`GetEfficiency` in
/// `RAE1Stack.py`); the TIME table is read only in its wall-clock mode.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Durations {
    /// `survey`.
    pub survey: f64,
    /// `monitor`.
    pub monitor: f64,
    /// `screen`.
    pub screen: f64,
    /// `sample`.
    pub sample: f64,
    /// `process`.
    pub process: f64,
    /// `fly`.
    pub fly: f64,
    /// `deposit`.
    pub deposit: f64,
    /// `transferData`.
    #[serde(rename = "transferData")]
    pub transfer_data: f64,
    /// `take`.
    pub take: f64,
    /// `put`.
    pub put: f64,
    /// `move` (one edge, whatever its length).
    #[serde(rename = "move")]
    pub move_: f64,
    /// `charge`.
    pub charge: f64,
    /// `negotiate` (listed by the files, used by no command).
    pub negotiate: f64,
    /// `handleAlien`.
    #[serde(rename = "handleAlien")]
    pub handle_alien: f64,
}

impl Durations {
    /// The entry of an activity's command.
    pub fn activity(&self, a: Activity) -> f64 {
        match a {
            Activity::Survey => self.survey,
            Activity::Monitor => self.monitor,
            Activity::Screen => self.screen,
            Activity::Sample => self.sample,
            Activity::Process => self.process,
        }
    }

    /// Every entry with its name, to check them.
    pub fn entries(&self) -> [(&'static str, f64); 14] {
        [
            ("survey", self.survey),
            ("monitor", self.monitor),
            ("screen", self.screen),
            ("sample", self.sample),
            ("process", self.process),
            ("fly", self.fly),
            ("deposit", self.deposit),
            ("transferData", self.transfer_data),
            ("take", self.take),
            ("put", self.put),
            ("move", self.move_),
            ("charge", self.charge),
            ("negotiate", self.negotiate),
            ("handleAlien", self.handle_alien),
        ]
    }
}

/// The rigid data of one problem (the reference's `rv`), shared by the
/// domain's methods, its models and the simulated world.
#[derive(Clone, Debug, PartialEq)]
pub struct Terrain {
    /// Location names, in the file's order (the shortest paths' tie order).
    pub locations: Vec<String>,
    /// Robot names.
    pub robots: Vec<String>,
    /// Thing names.
    pub things: Vec<String>,
    /// `base`, where data is deposited (the reference names it).
    pub base: Option<Loc>,
    /// The robot named `UAV`, the only one that flies.
    pub uav: Option<Robot>,
    /// The thing named `c1`, the charger the recharge methods use.
    pub charger: Option<Thing>,
    /// The equipment each activity needs (`rv.EQUIPMENT`), by [`Activity::index`].
    pub equipment: [Option<Thing>; 5],
    /// The activity each thing serves, if it is an equipment (`rv.EQUIPMENTTYPE`).
    pub equipment_type: Vec<Option<Activity>>,
    /// The command durations and costs.
    pub durations: Durations,
    /// Shortest distance from each location to each (None: unreachable).
    dist: Vec<Vec<Option<f64>>>,
    /// The reference's path from each location to each: the locations
    /// after the start, the target last (empty when they are the same).
    route: Vec<Vec<Option<Vec<Loc>>>>,
}

impl Terrain {
    /// The terrain of a map given as directed edges `(from, to, length)` in
    /// the file's order, with the other tables.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        locations: Vec<String>,
        edges: &[(Loc, Loc, f64)],
        robots: Vec<String>,
        things: Vec<String>,
        equipment: [Option<Thing>; 5],
        equipment_type: Vec<Option<Activity>>,
        durations: Durations,
    ) -> Terrain {
        let n = locations.len();
        let mut adjacent: Vec<Vec<(Loc, f64)>> = vec![Vec::new(); n];
        for &(a, b, len) in edges {
            adjacent[a.0 as usize].push((b, len));
        }
        let mut dist = Vec::with_capacity(n);
        let mut route = Vec::with_capacity(n);
        for from in 0..n {
            let (d, pred) = dijkstra(n, &adjacent, from);
            route.push((0..n).map(|to| path(&pred, from, to)).collect());
            dist.push(d);
        }
        let find = |names: &[String], name: &str| names.iter().position(|x| x == name);
        Terrain {
            base: find(&locations, "base").map(|i| Loc(i as u8)),
            uav: find(&robots, "UAV").map(|i| Robot(i as u8)),
            charger: find(&things, "c1").map(|i| Thing(i as u8)),
            locations,
            robots,
            things,
            equipment,
            equipment_type,
            durations,
            dist,
            route,
        }
    }

    /// The shortest distance from `a` to `b` (the reference's `EE_GETDISTANCE`).
    pub fn distance(&self, a: Loc, b: Loc) -> Option<f64> {
        self.dist[a.0 as usize][b.0 as usize]
    }

    /// The reference's path from `a` to `b` (`EE_GETPATH`): the locations
    /// to move through, `b` last; empty when `a == b`.
    pub fn route(&self, a: Loc, b: Loc) -> Option<&[Loc]> {
        self.route[a.0 as usize][b.0 as usize].as_deref()
    }

    /// Whether `r` is the UAV.
    pub fn is_uav(&self, r: Robot) -> bool {
        self.uav == Some(r)
    }

    /// A location's name.
    pub fn loc_name(&self, l: Loc) -> &str {
        &self.locations[l.0 as usize]
    }
}

/// Dijkstra's algorithm as the reference runs it: the next location is the
/// first, in the map's order, of those with the least tentative distance;
/// edges are relaxed in the file's order and only on a strict improvement.
/// So equal-length paths are broken exactly as the reference breaks them.
fn dijkstra(
    n: usize,
    adjacent: &[Vec<(Loc, f64)>],
    from: usize,
) -> (Vec<Option<f64>>, Vec<Option<usize>>) {
    let mut visited: Vec<Option<f64>> = vec![None; n];
    let mut pred: Vec<Option<usize>> = vec![None; n];
    visited[from] = Some(0.0);
    let mut left: Vec<usize> = (0..n).collect();
    loop {
        let mut best: Option<(usize, f64)> = None;
        for (k, &l) in left.iter().enumerate() {
            if let Some(d) = visited[l] {
                if best.is_none_or(|(_, bd)| d < bd) {
                    best = Some((k, d));
                }
            }
        }
        let Some((k, d)) = best else { break };
        let here = left.remove(k);
        for &(to, len) in &adjacent[here] {
            let t = to.0 as usize;
            let nd = d + len;
            if visited[t].is_none_or(|old| nd < old) {
                visited[t] = Some(nd);
                pred[t] = Some(here);
            }
        }
        if left.is_empty() {
            break;
        }
    }
    (visited, pred)
}

/// The path from `from` to `to` along the predecessors.
fn path(pred: &[Option<usize>], from: usize, to: usize) -> Option<Vec<Loc>> {
    let mut out = Vec::new();
    let mut at = to;
    while at != from {
        out.push(Loc(at as u8));
        at = pred[at]?;
        if out.len() > pred.len() {
            return None;
        }
    }
    out.reverse();
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn durations() -> Durations {
        Durations {
            survey: 5.0,
            monitor: 5.0,
            screen: 5.0,
            sample: 5.0,
            process: 5.0,
            fly: 3.0,
            deposit: 1.0,
            transfer_data: 1.0,
            take: 2.0,
            put: 2.0,
            move_: 10.0,
            charge: 5.0,
            negotiate: 5.0,
            handle_alien: 5.0,
        }
    }

    #[test]
    fn paths_break_ties_in_the_maps_order_and_follow_directed_edges() {
        // base -> a -> c and base -> b -> c are both 2 long; a comes first.
        let names = ["base", "a", "b", "c", "d"].map(String::from).to_vec();
        let (base, a, b, c, d) = (Loc(0), Loc(1), Loc(2), Loc(3), Loc(4));
        let edges =
            [(base, a, 1.0), (base, b, 1.0), (a, c, 1.0), (b, c, 1.0), (c, d, 5.0), (d, base, 1.0)];
        let t = Terrain::new(names, &edges, vec![], vec![], [None; 5], vec![], durations());
        assert_eq!(t.route(base, c), Some(&[a, c][..]));
        assert_eq!(t.distance(base, c), Some(2.0));
        assert_eq!(t.route(base, base), Some(&[][..]));
        // Directed: d reaches base in 1, base reaches d in 7.
        assert_eq!(t.distance(d, base), Some(1.0));
        assert_eq!(t.distance(base, d), Some(7.0));
        assert_eq!(t.route(d, c), Some(&[base, a, c][..]));
    }

    #[test]
    fn an_unreachable_location_has_no_path() {
        let names = ["base", "island"].map(String::from).to_vec();
        let t = Terrain::new(names, &[], vec![], vec![], [None; 5], vec![], durations());
        assert_eq!(t.route(Loc(0), Loc(1)), None);
        assert_eq!(t.distance(Loc(0), Loc(1)), None);
    }
}
