//! The floor plan of a problem file (`[map]`) and its shortest ground
//! distances.

use std::collections::BTreeMap;

use serde::Deserialize;

use crate::problem::{invalid, ProblemError};
use crate::types::Loc;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct Adjacent {
    pub(crate) from: u32,
    pub(crate) to: Vec<u32>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct Road {
    pub(crate) between: [u32; 2],
    pub(crate) length: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct MapFile {
    pub(crate) locations: Vec<u32>,
    #[serde(default)]
    pub(crate) adjacent: Vec<Adjacent>,
    #[serde(default)]
    pub(crate) road: Vec<Road>,
}

/// The floor plan: locations and shortest ground distances.
#[derive(Clone, Debug, PartialEq)]
pub struct FloorMap {
    /// The locations, in the file's order.
    pub locations: Vec<Loc>,
    pub(crate) index: BTreeMap<Loc, usize>,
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

/// The map, with every shortest distance (the reference's Dijkstra: only
/// the listed locations are expanded; each listed neighbour's road must have
/// a length, keyed by its two ends in increasing order).
pub(crate) fn build_map(m: &MapFile, origin: &str) -> Result<FloorMap, ProblemError> {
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
