//! One frame in picture coordinates: the floor and its grid, the cubes'
//! visible faces in painting order (far to near), the lines' visible
//! stretches, and the labels.

use super::camera::{bounds, Camera};
use super::hide::{order, strokes, visible_faces};
use super::labels::{layout, Placed};
use super::model::{Model, Rgba, Size};
use super::View;
use geometry::Vec3;

/// A point in the picture, pixels (y down).
pub(super) type Px = (f64, f64);

/// A filled polygon with its outline.
#[derive(Clone, Debug)]
pub(super) struct Poly {
    pub pts: Vec<Px>,
    pub fill: Rgba,
    pub edge: Rgba,
}

/// A straight stroke.
#[derive(Clone, Debug)]
pub(super) struct Stroke {
    pub a: Px,
    pub b: Px,
    pub colour: Rgba,
    pub width: f64,
    /// Whether each end is the end of the scene's segment (and is rounded).
    pub ends: (bool, bool),
}

/// What the picture shows, ready to paint.
#[derive(Clone, Debug)]
pub(super) struct Frame {
    pub width: u32,
    pub height: u32,
    pub floor: Option<Poly>,
    pub grid: Vec<Stroke>,
    pub faces: Vec<Poly>,
    pub lines: Vec<Stroke>,
    pub labels: Vec<Placed>,
}

const FLOOR: Rgba = Rgba::new(0.955, 0.955, 0.945, 1.0);
const GRID: Rgba = Rgba::new(0.80, 0.80, 0.78, 1.0);
/// Pixels of picture margin kept free, per side (x, y), as fractions of
/// the width and height: room for labels at the scene's edge.
const MARGIN: (f64, f64) = (0.05, 0.07);
/// Labels are this much larger than their font size says, lines this
/// much thinner (the lab's objects are small beside the lab).
const LABEL_SCALE: f64 = 1.15;
const LINE_SCALE: f64 = 0.8;
/// Lines at least this wide (pixels; the arm) are kept clear of labels.
const THICK: f64 = 4.0;

impl Frame {
    /// The frame of `model` seen from `view` in a `width` x `height` picture.
    pub fn new(model: &Model, view: &View, width: u32, height: u32) -> Frame {
        let (w, h) = (f64::from(width), f64::from(height));
        let (cam, pts) = camera(model, view, width, height);
        // Sizes in pixels are meant for a picture about 800 pixels high,
        // and the labels' a little larger than Foxglove draws them.
        let k = h / 800.0;
        let px_of = |s: Size, at: Vec3, lo: f64, hi: f64, by: f64| {
            let v = match s {
                Size::Px(v) => v * k * by,
                Size::Metres(m) => cam.focal * m / cam.depth(at).max(1e-6),
            };
            if v.is_finite() {
                v.clamp(lo, hi)
            } else {
                lo
            }
        };
        let view = (-10.0, -10.0, w + 10.0, h + 10.0);
        let (floor, grid) = floor_and_grid(&cam, &pts, view);
        let seen = order(visible_faces(&cam, &model.faces));
        let mut lines = Vec::new();
        for s in &model.segs {
            let width = px_of(s.width, (s.a + s.b).scale(0.5), 0.5, 40.0, LINE_SCALE);
            lines.extend(strokes(&cam, &seen, s.a, s.b, s.colour, width));
        }
        let lines: Vec<Stroke> = lines.into_iter().filter_map(|s| clip_stroke(s, view)).collect();
        let labels = model
            .labels
            .iter()
            .filter_map(|l| {
                Some((
                    cam.project(l.at)?,
                    l.text.as_str(),
                    l.colour,
                    px_of(l.size, l.at, 6.0, 64.0, LABEL_SCALE),
                ))
            })
            .collect::<Vec<_>>();
        let marks: Vec<_> = model
            .marks
            .iter()
            .filter_map(|c| {
                let px: Vec<Px> = c.iter().filter_map(|&p| cam.project(p)).collect();
                let (lo, hi) =
                    px.iter().fold(((f64::MAX, f64::MAX), (f64::MIN, f64::MIN)), |(lo, hi), p| {
                        ((lo.0.min(p.0), lo.1.min(p.1)), (hi.0.max(p.0), hi.1.max(p.1)))
                    });
                (px.len() == 8).then_some((lo.0, lo.1, hi.0, hi.1))
            })
            .collect();
        let bars: Vec<_> = lines
            .iter()
            .filter(|s: &&Stroke| s.width >= THICK)
            .map(|s| (s.a, s.b, s.width / 2.0))
            .collect();
        let labels = layout(&labels, &marks, &bars, (w, h));
        let faces = seen
            .into_iter()
            .filter_map(|s| {
                let pts = clip_polygon_2d(&s.px, view);
                (pts.len() >= 3).then_some(Poly { pts, ..s.poly })
            })
            .collect();
        Frame { width, height, floor, grid, faces, lines, labels }
    }
}

/// The camera of `model`'s picture and the points it was fitted to.
pub(super) fn camera(model: &Model, view: &View, width: u32, height: u32) -> (Camera, Vec<Vec3>) {
    let (w, h) = (f64::from(width), f64::from(height));
    let mut pts = model.points();
    if pts.is_empty() {
        let (lo, hi) = bounds(&pts);
        pts = vec![lo, hi, Vec3::new(lo.x, hi.y, lo.z), Vec3::new(hi.x, lo.y, hi.z)];
    }
    (Camera::fit(&pts, view, (w, h), (MARGIN.0 * w, MARGIN.1 * h)), pts)
}

/// The floor under the scene and its one-metre grid, a metre beyond the
/// scene on each side.
fn floor_and_grid(
    cam: &Camera,
    pts: &[Vec3],
    view: (f64, f64, f64, f64),
) -> (Option<Poly>, Vec<Stroke>) {
    let (lo, hi) = bounds(pts);
    let (x0, x1) = ((lo.x - 1.0).floor(), (hi.x + 1.0).ceil());
    let (y0, y1) = ((lo.y - 1.0).floor(), (hi.y + 1.0).ceil());
    let corners = [
        Vec3::new(x0, y0, 0.0),
        Vec3::new(x1, y0, 0.0),
        Vec3::new(x1, y1, 0.0),
        Vec3::new(x0, y1, 0.0),
    ];
    let floor: Vec<Px> =
        cam.clip_polygon(&corners).into_iter().filter_map(|p| cam.project(p)).collect();
    let floor = clip_polygon_2d(&floor, view);
    let floor = (floor.len() >= 3).then_some(Poly { pts: floor, fill: FLOOR, edge: GRID });
    let mut grid = Vec::new();
    let mut line = |a: Vec3, b: Vec3| {
        let Some((a, b)) = cam.clip_segment(a, b) else { return };
        if let (Some(a), Some(b)) = (cam.project(a), cam.project(b)) {
            grid.extend(clip_stroke(
                Stroke { a, b, colour: GRID, width: 1.0, ends: (false, false) },
                view,
            ));
        }
    };
    // Bounded so that a scene spread over kilometres still draws quickly.
    let step = ((x1 - x0).max(y1 - y0) / 200.0).ceil().max(1.0);
    let mut x = x0;
    while x <= x1 {
        line(Vec3::new(x, y0, 0.0), Vec3::new(x, y1, 0.0));
        x += step;
    }
    let mut y = y0;
    while y <= y1 {
        line(Vec3::new(x0, y, 0.0), Vec3::new(x1, y, 0.0));
        y += step;
    }
    (floor, grid)
}

/// Sutherland-Hodgman: a polygon cut to the rectangle (x0, y0, x1, y1).
fn clip_polygon_2d(poly: &[Px], (x0, y0, x1, y1): (f64, f64, f64, f64)) -> Vec<Px> {
    let mut out = poly.to_vec();
    for (axis, bound, keep_above) in [(0, x0, true), (0, x1, false), (1, y0, true), (1, y1, false)]
    {
        let input = std::mem::take(&mut out);
        let c = |p: Px| if axis == 0 { p.0 } else { p.1 };
        let keep = |p: Px| if keep_above { c(p) >= bound } else { c(p) <= bound };
        for i in 0..input.len() {
            let (cur, prev) = (input[i], input[(i + input.len() - 1) % input.len()]);
            let cut = |p: Px, q: Px| {
                let t = (bound - c(p)) / (c(q) - c(p));
                (p.0 + (q.0 - p.0) * t, p.1 + (q.1 - p.1) * t)
            };
            if keep(cur) != keep(prev) {
                out.push(cut(prev, cur));
            }
            if keep(cur) {
                out.push(cur);
            }
        }
    }
    out
}

/// Liang-Barsky: the part of a stroke inside the rectangle.
fn clip_stroke(s: Stroke, (x0, y0, x1, y1): (f64, f64, f64, f64)) -> Option<Stroke> {
    let (dx, dy) = (s.b.0 - s.a.0, s.b.1 - s.a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (num, den) in [(s.a.0 - x0, -dx), (x1 - s.a.0, dx), (s.a.1 - y0, -dy), (y1 - s.a.1, dy)] {
        if den == 0.0 {
            if num < 0.0 {
                return None;
            }
        } else if den < 0.0 {
            t0 = t0.max(num / den);
        } else {
            t1 = t1.min(num / den);
        }
    }
    (t0 <= t1).then_some(Stroke {
        a: (s.a.0 + dx * t0, s.a.1 + dy * t0),
        b: (s.a.0 + dx * t1, s.a.1 + dy * t1),
        ends: (s.ends.0 && t0 == 0.0, s.ends.1 && t1 == 1.0),
        ..s
    })
}
