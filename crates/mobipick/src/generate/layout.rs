//! Where tables, the start and objects go. The lab is a grid of square
//! cells, one per table and one for the start; a table's claim (a disc
//! around its centre holding its top, every pose the base may stand at and
//! the robot's clearance) stays inside its cell. Disjoint cells make
//! disjoint claims, so no top overlaps another and no standing pose or the
//! start is on a table, whatever the yaws: the validator's rules hold by
//! construction, with no drawing again.

use super::file::{FilePose, FileTable};
use super::{r1, r3, GeneratorSettings};
use crate::config::Perception;
use crate::types::Side;
use opmodel::Rng;

/// Free floor kept around every pose the base stands at, m (a little more
/// than the Mobipick's footprint radius).
pub const ROBOT_CLEARANCE: f64 = 0.5;

/// Distance between neighbouring object slots on a top, m (more than
/// most objects' footprint).
const SLOT_PITCH: f64 = 0.2;

/// Distance from a slot to the edge of its top, m: the largest known
/// object's footprint radius (the KLT box, turned any way), so that every
/// object stands wholly on its table.
const EDGE_MARGIN: f64 = 0.18;

/// Heights of table tops, m.
const HEIGHT: (f64, f64) = (0.68, 0.78);

/// Radius of a table's claim: its top's corners, its scan and base poses
/// on every side, and the clearance around them.
fn claim(depth: f64, width: f64, p: &Perception) -> f64 {
    let corner = 0.5 * depth.hypot(width);
    let front_back = depth / 2.0 + p.scan_standoff.max(p.base_standoff);
    let left_right = width / 2.0 + p.base_standoff;
    corner.max(front_back).max(left_right) + ROBOT_CLEARANCE
}

/// The claim of the largest table the settings allow (claims grow with both sides).
pub fn max_claim(s: &GeneratorSettings, p: &Perception) -> f64 {
    claim(s.table_depth.max, s.table_width.max, p)
}

/// Cells along each side of the lab.
pub fn cells_per_side(s: &GeneratorSettings, p: &Perception) -> usize {
    // A hair of slack: a lab sized to fit exactly must not lose a cell to rounding.
    ((s.lab_size + 1e-9) / (2.0 * max_claim(s, p))).floor() as usize
}

/// Slot positions (table-local x, y) on a top: a grid, centred, kept
/// [`EDGE_MARGIN`] from the edges.
pub fn slots(depth: f64, width: f64) -> Vec<(f64, f64)> {
    let along = |extent: f64| {
        let room = extent - 2.0 * EDGE_MARGIN;
        if room < 0.0 {
            return Vec::new();
        }
        let n = ((room + 1e-9) / SLOT_PITCH).floor() as usize + 1;
        // Rounded: the file then says 0.3, not 0.30000000000000004.
        (0..n).map(|k| r3((k as f64 - (n - 1) as f64 / 2.0) * SLOT_PITCH)).collect::<Vec<_>>()
    };
    let (xs, ys) = (along(depth), along(width));
    xs.iter().flat_map(|&x| ys.iter().map(move |&y| (x, y))).collect()
}

/// Shuffle in place (Fisher-Yates), every draw from `rng`.
pub fn shuffle<T>(items: &mut [T], rng: &mut Rng) {
    for i in (1..items.len()).rev() {
        items.swap(i, rng.below(i + 1));
    }
}

/// The tables, the start and the free slots of each table.
pub struct Lab {
    /// Tables, named as asked.
    pub tables: Vec<FileTable>,
    /// Where the robot starts.
    pub start: FilePose,
    /// Free object slots of each table (table-local x, y).
    pub free: Vec<Vec<(f64, f64)>>,
}

/// Draw a lab of `names.len()` tables (`target` is the target table).
pub fn draw(
    s: &GeneratorSettings,
    p: &Perception,
    names: &[String],
    target: usize,
    rng: &mut Rng,
) -> Lab {
    let n = cells_per_side(s, p);
    let cell = s.lab_size / n as f64;
    let mut cells: Vec<usize> = (0..n * n).collect();
    shuffle(&mut cells, rng);
    let centre = |c: usize| {
        let (i, j) = ((c % n) as f64, (c / n) as f64);
        (-s.lab_size / 2.0 + (i + 0.5) * cell, -s.lab_size / 2.0 + (j + 0.5) * cell)
    };
    let mut tables = Vec::with_capacity(names.len());
    let mut free = Vec::with_capacity(names.len());
    for (k, name) in names.iter().enumerate() {
        let depth = r3(rng.uniform(s.table_depth.min, s.table_depth.max));
        let width = r3(rng.uniform(s.table_width.min, s.table_width.max));
        // The settings' check made every cell at least two largest claims
        // wide, so the slack is never negative; rounding to a millimetre
        // moves a centre less than the clearance.
        let slack = (cell / 2.0 - claim(depth, width, p)).max(0.0);
        let (cx, cy) = centre(cells[k]);
        let x = r3(cx + rng.uniform(-slack, slack));
        let y = r3(cy + rng.uniform(-slack, slack));
        let yaw_deg = r1(rng.uniform(-180.0, 180.0));
        let height = r3(rng.uniform(HEIGHT.0, HEIGHT.1));
        let sides = Side::ALL.into_iter().filter(|_| rng.chance(s.side_chance)).collect();
        free.push(slots(depth, width));
        tables.push(FileTable {
            name: name.clone(),
            x,
            y,
            yaw_deg,
            depth,
            width,
            height,
            target: k == target,
            sides,
        });
    }
    // The start has a cell of its own (the check counted it).
    let (cx, cy) = centre(cells[names.len()]);
    let slack = cell / 2.0 - ROBOT_CLEARANCE;
    let start = FilePose {
        x: r3(cx + rng.uniform(-slack, slack)),
        y: r3(cy + rng.uniform(-slack, slack)),
        theta: r3(rng.uniform(-std::f64::consts::PI, std::f64::consts::PI)),
    };
    Lab { tables, start, free }
}
