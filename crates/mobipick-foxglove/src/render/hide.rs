//! Hidden surfaces: which faces the camera sees and in which order to
//! paint them, and which stretches of each line no face hides.

use super::camera::Camera;
use super::frame::{Poly, Px, Stroke};
use super::model::{Face, Rgba};
use geometry::Vec3;

/// The light comes from above, a little from the south-west, so that
/// the faces a south-west camera sees differ in shade.
const LIGHT: Vec3 = Vec3::new(-0.35, -0.6, 1.0);
/// How much of a line under the floor shows through it.
const UNDERGROUND: f64 = 0.2;
/// A line is tested for hiding in pieces no longer than this, pixels.
const PIECE_PX: f64 = 4.0;

/// A face the camera sees.
pub(super) struct Seen {
    pub world: Vec<Vec3>,
    /// Unit normal, towards the camera.
    pub normal: Vec3,
    pub px: Vec<Px>,
    pub depth: f64,
    pub poly: Poly,
}

/// The faces turned towards the camera, shaded, in picture coordinates.
pub(super) fn visible_faces(cam: &Camera, faces: &[Face]) -> Vec<Seen> {
    let light = LIGHT.normalized().unwrap_or(Vec3::Z);
    let mut out = Vec::new();
    for f in faces {
        let centre = f.pts.iter().fold(Vec3::ZERO, |s, &p| s + p).scale(0.25);
        let Some(normal) = f.normal.normalized() else { continue };
        if normal.dot(cam.eye - centre) <= 1e-9 || f.colour.a <= 0.0 {
            continue;
        }
        let world = cam.clip_polygon(&f.pts);
        let px: Vec<Px> = world.iter().filter_map(|&p| cam.project(p)).collect();
        if px.len() < 3 || px.len() != world.len() || area(&px).abs() < 0.05 {
            continue;
        }
        let shade = 0.55 + 0.45 * normal.dot(light).max(0.0);
        let fill = f.colour.times(shade);
        let poly = Poly { pts: Vec::new(), fill, edge: f.colour.times(shade * 0.72) };
        out.push(Seen { depth: cam.depth(centre), world, normal, px, poly });
    }
    out
}

/// Painting order, far to near: a face goes before every face it
/// overlaps in the picture and that lies wholly on the camera's side of
/// its plane (or whose plane it lies wholly behind); what these tests
/// cannot settle (boxes that cut into each other) goes by depth.
pub(super) fn order(mut faces: Vec<Seen>) -> Vec<Seen> {
    let n = faces.len();
    let mut after: Vec<Vec<usize>> = vec![Vec::new(); n];
    let mut waits = vec![0usize; n];
    for i in 0..n {
        for j in i + 1..n {
            if !overlap(&faces[i].px, &faces[j].px) {
                continue;
            }
            let first = match (side(&faces[i], &faces[j]), side(&faces[j], &faces[i])) {
                (Some(true), _) | (_, Some(false)) => Some((i, j)),
                (Some(false), _) | (_, Some(true)) => Some((j, i)),
                _ => None,
            };
            if let Some((a, b)) = first {
                after[a].push(b);
                waits[b] += 1;
            }
        }
    }
    let mut done = vec![false; n];
    let mut out_idx = Vec::with_capacity(n);
    for _ in 0..n {
        // The farthest face nothing waits on; in a cycle, the farthest left.
        let pick = |ready: bool| {
            (0..n)
                .filter(|&k| !done[k] && (!ready || waits[k] == 0))
                .max_by(|&a, &b| faces[a].depth.total_cmp(&faces[b].depth))
        };
        let Some(k) = pick(true).or_else(|| pick(false)) else { break };
        done[k] = true;
        for &b in &after[k] {
            waits[b] = waits[b].saturating_sub(1);
        }
        out_idx.push(k);
    }
    let mut slots: Vec<Option<Seen>> = faces.drain(..).map(Some).collect();
    out_idx.into_iter().filter_map(|k| slots[k].take()).collect()
}

/// Where `q` lies from `p`'s plane: wholly on the camera's side (`true`:
/// drawn after `p`), wholly behind (`false`), or across it or in it.
fn side(p: &Seen, q: &Seen) -> Option<bool> {
    const EPS: f64 = 1e-4;
    let d: Vec<f64> = q.world.iter().map(|&v| p.normal.dot(v - p.world[0])).collect();
    let front = d.iter().all(|&x| x >= -EPS);
    let back = d.iter().all(|&x| x <= EPS);
    match (front, back) {
        (true, false) => Some(true),
        (false, true) => Some(false),
        _ => None,
    }
}

/// Twice the signed area of a polygon.
fn area(p: &[Px]) -> f64 {
    (0..p.len())
        .map(|i| {
            let (a, b) = (p[i], p[(i + 1) % p.len()]);
            a.0 * b.1 - b.0 * a.1
        })
        .sum()
}

/// Whether two convex polygons overlap by more than a sliver (separating
/// axes: the edges' normals of both).
fn overlap(a: &[Px], b: &[Px]) -> bool {
    const SLIVER: f64 = 0.25;
    for poly in [a, b] {
        for i in 0..poly.len() {
            let (p, q) = (poly[i], poly[(i + 1) % poly.len()]);
            let axis = (q.1 - p.1, p.0 - q.0);
            let len = (axis.0 * axis.0 + axis.1 * axis.1).sqrt();
            if len < 1e-9 {
                continue;
            }
            let range = |s: &[Px]| {
                s.iter()
                    .map(|v| (v.0 * axis.0 + v.1 * axis.1) / len)
                    .fold((f64::MAX, f64::MIN), |r, x| (r.0.min(x), r.1.max(x)))
            };
            let ((a0, a1), (b0, b1)) = (range(a), range(b));
            if a1 - b0 < SLIVER || b1 - a0 < SLIVER {
                return false;
            }
        }
    }
    true
}

/// Whether `p` is inside a convex polygon (either winding).
fn inside(poly: &[Px], p: Px) -> bool {
    let mut sign = 0.0f64;
    for i in 0..poly.len() {
        let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
        let c = (b.0 - a.0) * (p.1 - a.1) - (b.1 - a.1) * (p.0 - a.0);
        if c.abs() < 1e-9 {
            continue;
        }
        if sign == 0.0 {
            sign = c.signum();
        } else if c.signum() != sign {
            return false;
        }
    }
    true
}

/// How much of a point shows through the faces before it: 0 behind an
/// opaque face, else the product of the transparent faces' clearness.
fn showing(cam: &Camera, faces: &[Seen], m: Vec3, at: Px) -> f64 {
    let dir = m - cam.eye;
    let dist = dir.norm();
    // Lines on a face (a box's edges) are not hidden by it.
    let eps = 0.005 + 0.0015 * dist;
    // The floor is not in the scene, but what lies under it is seen
    // through it, faintly (a camera's frustum reaches through it).
    let mut clear = if m.z < -0.005 && cam.eye.z > 0.0 { UNDERGROUND } else { 1.0 };
    for f in faces {
        if !inside(&f.px, at) {
            continue;
        }
        let den = f.normal.dot(dir);
        if den.abs() < 1e-12 {
            continue;
        }
        let t = f.normal.dot(f.world[0] - cam.eye) / den;
        if t > 0.0 && t * dist < dist - eps {
            clear *= 1.0 - f.poly.fill.a;
            if clear <= 0.02 {
                return 0.0;
            }
        }
    }
    clear
}

/// The visible stretches of segment a-b, each as one stroke, fainter
/// where seen through transparent faces.
pub(super) fn strokes(
    cam: &Camera,
    faces: &[Seen],
    a: Vec3,
    b: Vec3,
    colour: Rgba,
    width: f64,
) -> Vec<Stroke> {
    let Some((a, b)) = cam.clip_segment(a, b) else { return Vec::new() };
    let (Some(pa), Some(pb)) = (cam.project(a), cam.project(b)) else { return Vec::new() };
    let len = ((pb.0 - pa.0).powi(2) + (pb.1 - pa.1).powi(2)).sqrt();
    let n = ((len / PIECE_PX).ceil() as usize).clamp(1, 400);
    let mut out: Vec<Stroke> = Vec::new();
    // The stretch being drawn: where it starts, at which piece, how clear.
    let mut run: Option<(Px, usize, f64)> = None;
    let at = |t: f64| a + (b - a).scale(t);
    for k in 0..=n {
        let level = if k < n {
            let t = (k as f64 + 0.5) / n as f64;
            let m = at(t);
            cam.project(m).map_or(0.0, |p| showing(cam, faces, m, p))
        } else {
            -1.0
        };
        // Quantised, so that a stretch seen through one face is one stroke.
        let level = if level < 0.0 { -1.0 } else { (level * 16.0).round() / 16.0 };
        let here = cam.project(at(k as f64 / n as f64));
        match run {
            Some((start, from, l)) if l != level => {
                if let Some(end) = here {
                    if l > 0.0 {
                        let colour = Rgba { a: colour.a * l, ..colour };
                        out.push(Stroke {
                            a: start,
                            b: end,
                            colour,
                            width,
                            ends: (from == 0, k == n),
                        });
                    }
                }
                run = here.map(|p| (p, k, level));
            }
            None => run = here.map(|p| (p, k, level)),
            _ => {}
        }
    }
    out
}
