//! The frustum visibility check of the paper's section III, as its two-panel
//! figure: from a Mobipick scenario and a camera pose (pan, lift), the wrist
//! camera's frustum ([`Frustum::corners`]) and an object's bounding box
//! ([`Obb::vertices`]), drawn in a 3D view and a top view, with each vertex
//! marked inside (green) or outside (red). An object is visible only when
//! all eight vertices are inside.
//!
//! This is the one module that knows the Mobipick domain; it uses the
//! scenario's layout and the objects' true poses.

use crate::error::FigureError;
use crate::render::{label, outputs, Draw, Target, FONT};
use geometry::{Frustum, Obb, Vec3};
use mobipick::{ArmPose, Place, Pose, Scenario, Viewer};
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

/// Length and width of Mobipick's base (a MiR100), metres.
const BASE_SIZE: (f64, f64) = (0.89, 0.58);
/// Height of the base's top, metres.
const BASE_HEIGHT: f64 = 0.35;

/// One panel: the camera at (pan, lift) from the base pose in front of the
/// object's table, and the object's true bounding box.
#[derive(Clone, Debug, PartialEq)]
pub struct FrustumScene {
    /// The object's name.
    pub object: String,
    /// Its table's name.
    pub table: String,
    /// Shoulder pan, degrees.
    pub pan: i16,
    /// Shoulder lift, degrees.
    pub lift: i16,
    /// The base pose (in front of the table).
    pub base: Pose,
    /// The camera frustum.
    pub frustum: Frustum,
    /// The object's bounding box.
    pub obb: Obb,
    /// Whether each of `obb.vertices()` is inside the frustum.
    pub inside: [bool; 8],
    /// Planar distance from the base to the object, metres.
    pub distance: f64,
    /// The scenario's d_MAX, metres.
    pub d_max: f64,
    /// Height of the table top, metres.
    pub table_height: f64,
    /// The table top's corners (at `table_height`).
    pub table_corners: [Vec3; 4],
    /// Where the arm is mounted on the base, in the world.
    pub arm_mount: Vec3,
}

fn scenario_err(s: impl Into<String>) -> FigureError {
    FigureError::Scenario(s.into())
}

impl FrustumScene {
    /// The scene of `object` (by name) seen at (pan, lift) from the base pose
    /// in front of its table.
    pub fn new(
        sc: &Scenario,
        object: &str,
        pan: i16,
        lift: i16,
    ) -> Result<FrustumScene, FigureError> {
        let i = sc
            .layout
            .objects
            .iter()
            .position(|o| o.name == object)
            .ok_or_else(|| scenario_err(format!("no object named `{object}`")))?;
        let spec = &sc.layout.objects[i];
        let truth =
            sc.objects.get(i).ok_or_else(|| scenario_err(format!("no truth for `{object}`")))?;
        let table = sc
            .layout
            .tables
            .get(truth.table.0 as usize)
            .ok_or_else(|| scenario_err(format!("`{object}` stands on an unknown table")))?;
        let base = sc.layout.place(Place::Base(truth.table), &sc.perception);
        let viewer = Viewer::new(&sc.perception);
        let frustum = viewer
            .frustum(base, ArmPose::Observe, pan, lift)
            .ok_or_else(|| scenario_err(format!("no camera frustum at pan {pan}, lift {lift}")))?;
        let obb = Viewer::obb(truth.pose, spec.size, table.height);
        obb.validate()?;
        let vertices = obb.vertices();
        let inside = vertices.map(|v| frustum.contains(v));
        let h = table.height;
        let table_corners = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)].map(|(sx, sy)| {
            let p = table.local(sx * table.depth / 2.0, sy * table.width / 2.0, 0.0);
            Vec3::new(p.x, p.y, h)
        });
        let mount = geometry::Mount::MOBIPICK.to_iso3().translation();
        let arm_mount = base.to_geometry().to_iso3(0.0).apply(mount);
        Ok(FrustumScene {
            object: object.to_string(),
            table: table.name.clone(),
            pan,
            lift,
            base,
            frustum,
            obb,
            inside,
            distance: truth.pose.distance(&base),
            d_max: sc.perception.d_max,
            table_height: h,
            table_corners,
            arm_mount,
        })
    }

    /// Whether the object is fully inside the frustum (all eight vertices).
    pub fn visible(&self) -> bool {
        self.inside.iter().all(|&b| b)
    }

    /// How many of the eight vertices are inside.
    pub fn vertices_inside(&self) -> usize {
        self.inside.iter().filter(|&&b| b).count()
    }

    /// The frustum's cross-section with the horizontal plane at height `z`:
    /// a convex polygon (counter-clockwise, seen from above), empty when the
    /// plane misses the frustum.
    pub fn section(&self, z: f64) -> Vec<(f64, f64)> {
        section(&self.frustum.corners(), z)
    }
}

/// The two views of the paper's figure for `object`: one of the planner's
/// (pan, lift) choices that sees it fully (the default view when it does),
/// and one that does not (the one with the most vertices inside, so the box
/// straddles the frustum's boundary).
pub fn contrasting_views(sc: &Scenario, object: &str) -> Result<[(i16, i16); 2], FigureError> {
    let p = &sc.perception;
    let mut views = vec![p.default_view];
    for &pan in &p.pan_set {
        for &lift in &p.lift_set {
            if !views.contains(&(pan, lift)) {
                views.push((pan, lift));
            }
        }
    }
    let mut seen = None;
    let mut missed: Option<((i16, i16), usize)> = None;
    for &(pan, lift) in &views {
        let s = FrustumScene::new(sc, object, pan, lift)?;
        if s.visible() {
            seen.get_or_insert((pan, lift));
        } else if missed.is_none_or(|(_, n)| s.vertices_inside() > n) {
            missed = Some(((pan, lift), s.vertices_inside()));
        }
    }
    match (seen, missed) {
        (Some(a), Some((b, _))) => Ok([a, b]),
        (None, _) => Err(scenario_err(format!("no view sees `{object}` fully"))),
        (_, None) => Err(scenario_err(format!("every view sees `{object}` fully"))),
    }
}

/// Convex cross-section of the frustum (corners as [`Frustum::corners`]
/// orders them) with the plane at height `z`.
fn section(c: &[Vec3; 8], z: f64) -> Vec<(f64, f64)> {
    let mut pts = Vec::new();
    let edges = (0..4).flat_map(|i| [(i, (i + 1) % 4), (4 + i, 4 + (i + 1) % 4), (i, 4 + i)]);
    for (a, b) in edges {
        let (p, q) = (c[a], c[b]);
        let (dp, dq) = (p.z - z, q.z - z);
        if dp == 0.0 {
            pts.push((p.x, p.y));
        }
        if dp * dq < 0.0 {
            let t = dp / (dp - dq);
            pts.push((p.x + (q.x - p.x) * t, p.y + (q.y - p.y) * t));
        }
    }
    convex_hull(pts)
}

/// Andrew's monotone chain; counter-clockwise, no repeated points.
fn convex_hull(mut pts: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    pts.retain(|p| p.0.is_finite() && p.1.is_finite());
    pts.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    pts.dedup_by(|a, b| (a.0 - b.0).abs() < 1e-12 && (a.1 - b.1).abs() < 1e-12);
    if pts.len() < 3 {
        return pts;
    }
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    let mut hull: Vec<(f64, f64)> = Vec::new();
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &(f64, f64)>> =
            if pass == 0 { Box::new(pts.iter()) } else { Box::new(pts.iter().rev()) };
        for &p in iter {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    hull
}

/// Sutherland-Hodgman: clip a polygon to the rectangle [x0, x1] x [y0, y1].
fn clip_polygon(poly: &[(f64, f64)], (x0, y0, x1, y1): (f64, f64, f64, f64)) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = poly.to_vec();
    let sides: [(usize, f64, bool); 4] =
        [(0, x0, true), (0, x1, false), (1, y0, true), (1, y1, false)];
    for (axis, bound, keep_above) in sides {
        let input = std::mem::take(&mut out);
        let n = input.len();
        let coord = |p: (f64, f64)| if axis == 0 { p.0 } else { p.1 };
        let inside = |p: (f64, f64)| if keep_above { coord(p) >= bound } else { coord(p) <= bound };
        for i in 0..n {
            let (cur, prev) = (input[i], input[(i + n - 1) % n]);
            let cut = |a: (f64, f64), b: (f64, f64)| {
                let t = (bound - coord(a)) / (coord(b) - coord(a));
                (a.0 + (b.0 - a.0) * t, a.1 + (b.1 - a.1) * t)
            };
            match (inside(cur), inside(prev)) {
                (true, true) => out.push(cur),
                (true, false) => {
                    out.push(cut(prev, cur));
                    out.push(cur);
                }
                (false, true) => out.push(cut(prev, cur)),
                (false, false) => {}
            }
        }
    }
    out
}

/// Liang-Barsky: the part of segment p-q inside the box [lo, hi], if any.
fn clip_segment(p: Vec3, q: Vec3, lo: Vec3, hi: Vec3) -> Option<(Vec3, Vec3)> {
    let d = q - p;
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (pi, di, l, h) in [(p.x, d.x, lo.x, hi.x), (p.y, d.y, lo.y, hi.y), (p.z, d.z, lo.z, hi.z)] {
        for (num, den) in [(pi - l, -di), (h - pi, di)] {
            if den == 0.0 {
                if num < 0.0 {
                    return None;
                }
            } else {
                let t = num / den;
                if den < 0.0 {
                    t0 = t0.max(t);
                } else {
                    t1 = t1.min(t);
                }
            }
        }
    }
    (t0 <= t1).then(|| (p + d.scale(t0), p + d.scale(t1)))
}

/// A rectangle's corners: centre, yaw, lengths along and across the heading.
fn rect_corners(cx: f64, cy: f64, yaw: f64, len: f64, wid: f64) -> [(f64, f64); 4] {
    let (s, c) = yaw.sin_cos();
    [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)].map(|(a, b)| {
        let (dx, dy) = (a * len / 2.0, b * wid / 2.0);
        (cx + c * dx - s * dy, cy + s * dx + c * dy)
    })
}

/// Orthographic view from beside and above the robot (its right side), so
/// the robot stands on the left of the drawing and the table on the right.
struct Projection {
    right: Vec3,
    up: Vec3,
    scale: f64,
    offset: (f64, f64),
}

impl Projection {
    fn looking(heading: f64, azimuth: f64, elevation: f64) -> Projection {
        let yaw = heading + azimuth;
        let (ce, se) = (elevation.cos(), elevation.sin());
        let f = Vec3::new(ce * yaw.cos(), ce * yaw.sin(), -se);
        let right = Vec3::new(f.y, -f.x, 0.0).normalized().unwrap_or(Vec3::Y);
        let up = right.cross(f);
        Projection { right, up, scale: 1.0, offset: (0.0, 0.0) }
    }

    fn raw(&self, p: Vec3) -> (f64, f64) {
        (p.dot(self.right), p.dot(self.up))
    }

    /// Scale and shift so that `pts` fill `(w, h)` less a margin.
    fn fit(&mut self, pts: &[Vec3], (w, h): (u32, u32), margin: f64) {
        let (mut lo, mut hi) = ((f64::MAX, f64::MAX), (f64::MIN, f64::MIN));
        for &p in pts {
            let (x, y) = self.raw(p);
            lo = (lo.0.min(x), lo.1.min(y));
            hi = (hi.0.max(x), hi.1.max(y));
        }
        let (dx, dy) = ((hi.0 - lo.0).max(1e-6), (hi.1 - lo.1).max(1e-6));
        let (aw, ah) =
            ((f64::from(w) - 2.0 * margin).max(10.0), (f64::from(h) - 2.0 * margin).max(10.0));
        self.scale = (aw / dx).min(ah / dy);
        let (cx, cy) = ((lo.0 + hi.0) / 2.0, (lo.1 + hi.1) / 2.0);
        self.offset = (f64::from(w) / 2.0 - cx * self.scale, f64::from(h) / 2.0 + cy * self.scale);
    }

    fn px(&self, p: Vec3) -> (i32, i32) {
        let (x, y) = self.raw(p);
        (
            (self.offset.0 + x * self.scale).round() as i32,
            (self.offset.1 - y * self.scale).round() as i32,
        )
    }
}

const IN: RGBColor = RGBColor(0, 150, 60);
const OUT: RGBColor = RGBColor(220, 20, 20);
const PARTLY: RGBColor = RGBColor(240, 150, 0);
const VIEW: RGBColor = RGBColor(40, 90, 200);
const TABLE: RGBColor = RGBColor(222, 196, 150);
const ROBOT: RGBColor = RGBColor(110, 110, 110);

/// Circles one panel draws: eight vertices and the camera in the 3D view,
/// four corner markers and the camera in the top view.
pub const CIRCLES_PER_PANEL: usize = 8 + 1 + 4 + 1;

/// The figure: one column per scene (the paper has two), each with a 3D
/// view above and a top view below.
#[derive(Clone, Debug)]
pub struct FrustumFigure {
    scenes: Vec<FrustumScene>,
    title: Option<String>,
}

const PANEL_W: u32 = 660;
const HEAD_H: u32 = 56;
const VIEW3D_H: u32 = 440;
const TOP_H: u32 = 440;
const TITLE_H: u32 = 44;

impl FrustumFigure {
    /// A figure of one to four scenes, side by side (checked: every
    /// coordinate finite).
    pub fn new(
        scenes: Vec<FrustumScene>,
        title: Option<String>,
    ) -> Result<FrustumFigure, FigureError> {
        if scenes.is_empty() || scenes.len() > 4 {
            return Err(FigureError::Invalid(format!("1 to 4 scenes, not {}", scenes.len())));
        }
        for s in &scenes {
            s.obb.validate()?;
            let finite = [s.base.x, s.base.y, s.base.theta, s.table_height, s.distance]
                .iter()
                .all(|v| v.is_finite())
                && s.table_corners.iter().chain(&s.frustum.corners()).all(|v| v.is_finite())
                && s.arm_mount.is_finite();
            if !finite {
                return Err(FigureError::Invalid(format!("scene of `{}`: not finite", s.object)));
            }
        }
        Ok(FrustumFigure { scenes, title })
    }

    /// The paper's figure for `object` of `sc`: left a view that sees it
    /// fully, right one that does not (see [`contrasting_views`]).
    pub fn paper(sc: &Scenario, object: &str) -> Result<FrustumFigure, FigureError> {
        let [a, b] = contrasting_views(sc, object)?;
        let scenes = vec![
            FrustumScene::new(sc, object, a.0, a.1)?,
            FrustumScene::new(sc, object, b.0, b.1)?,
        ];
        let title = format!(
            "Visibility check of read_current_pose (trial {}): are all 8 vertices of the {object}'s bounding box inside the camera frustum?",
            sc.trial
        );
        FrustumFigure::new(scenes, Some(title))
    }

    /// The scenes.
    pub fn scenes(&self) -> &[FrustumScene] {
        &self.scenes
    }

    fn draw_scene<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        s: &FrustumScene,
        target: Target,
    ) -> Result<(), FigureError> {
        let (head, rest) = area.split_vertically(HEAD_H);
        let (view3d, top) = rest.split_vertically(VIEW3D_H);
        let n = s.vertices_inside();
        let verdict = if s.visible() {
            "all 8 vertices inside: visible, detection likely".to_string()
        } else {
            format!("{n} of 8 vertices inside: not visible, detection fails")
        };
        let colour = if s.visible() { IN } else { OUT };
        let centred = |text: String, y: i32, size: f64, c: RGBColor| {
            label(target, text, (PANEL_W as i32 / 2, y), size, c, (HPos::Center, VPos::Center))
        };
        let head_line = format!("pan {}°, lift {}°: {verdict}", s.pan, s.lift);
        head.draw(&centred(head_line, 16, 16.0, colour))?;
        let range = if s.distance <= s.d_max { "within" } else { "beyond" };
        let where_ = format!(
            "{} on {}: {:.2} m from the base ({range} d_MAX = {} m)",
            s.object, s.table, s.distance, s.d_max
        );
        head.draw(&centred(where_, 40, 13.0, RGBColor(80, 80, 80)))?;
        self.draw_3d(&view3d, s, target)?;
        self.draw_top(&top, s, target)?;
        Ok(())
    }

    fn draw_3d<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        s: &FrustumScene,
        target: Target,
    ) -> Result<(), FigureError> {
        let h = s.table_height;
        let corners = s.frustum.corners();
        let apex = s.frustum.apex();
        let (bx, by, bt) = (s.base.x, s.base.y, s.base.theta);
        let base_quad = rect_corners(bx, by, bt, BASE_SIZE.0, BASE_SIZE.1);
        let verts = s.obb.vertices();
        // The region drawn: table and robot, a margin around them.
        let mut xs: Vec<f64> = s.table_corners.iter().map(|p| p.x).collect();
        let mut ys: Vec<f64> = s.table_corners.iter().map(|p| p.y).collect();
        xs.extend(base_quad.iter().map(|p| p.0));
        ys.extend(base_quad.iter().map(|p| p.1));
        let m = 0.35;
        let lo = Vec3::new(fmin(&xs) - m, fmin(&ys) - m, 0.0);
        let hi = Vec3::new(fmax(&xs) + m, fmax(&ys) + m, apex.z.max(s.arm_mount.z) + 0.2);
        // Frustum side edges, from the apex down to the table-top plane (or
        // the far clip), kept to a generous region around the scene.
        let reach = Vec3::new(1.2, 1.2, 0.0);
        let (flo, fhi) = (Vec3::new(lo.x, lo.y, h) - reach, hi + reach);
        let mut rays = Vec::new();
        for i in 0..4 {
            if let Some((a, b)) = clip_segment(corners[i], corners[4 + i], flo, fhi) {
                rays.push((apex, a, b));
            }
        }
        let sec = clip_polygon(&section(&corners, h), (flo.x, flo.y, fhi.x, fhi.y));
        let sec3: Vec<Vec3> = sec.iter().map(|&(x, y)| Vec3::new(x, y, h)).collect();

        let mut proj = Projection::looking(bt, 1.25, 0.42);
        let mut pts: Vec<Vec3> = vec![apex, s.arm_mount];
        pts.extend(s.table_corners);
        pts.extend(s.table_corners.iter().map(|p| Vec3::new(p.x, p.y, 0.0)));
        pts.extend(base_quad.iter().map(|&(x, y)| Vec3::new(x, y, 0.0)));
        pts.extend(&sec3);
        pts.extend(rays.iter().map(|r| r.2));
        proj.fit(&pts, area.dim_in_pixel(), 24.0);
        let line = |a: Vec3, b: Vec3, style: ShapeStyle| {
            PathElement::new(vec![proj.px(a), proj.px(b)], style)
        };

        // Floor grid.
        let grid = RGBColor(228, 228, 228);
        let step = 0.5;
        let (gx0, gx1) = ((lo.x / step).floor() * step, (hi.x / step).ceil() * step);
        let (gy0, gy1) = ((lo.y / step).floor() * step, (hi.y / step).ceil() * step);
        let mut g = gx0;
        while g <= gx1 + 1e-9 {
            area.draw(&line(Vec3::new(g, gy0, 0.0), Vec3::new(g, gy1, 0.0), grid.stroke_width(1)))?;
            g += step;
        }
        let mut g = gy0;
        while g <= gy1 + 1e-9 {
            area.draw(&line(Vec3::new(gx0, g, 0.0), Vec3::new(gx1, g, 0.0), grid.stroke_width(1)))?;
            g += step;
        }
        // The robot: base box, mast to the arm mount, a schematic arm to the camera.
        let base_top: Vec<Vec3> =
            base_quad.iter().map(|&(x, y)| Vec3::new(x, y, BASE_HEIGHT)).collect();
        let base_bot: Vec<Vec3> = base_quad.iter().map(|&(x, y)| Vec3::new(x, y, 0.0)).collect();
        area.draw(&Polygon::new(
            base_top.iter().map(|&p| proj.px(p)).collect::<Vec<_>>(),
            ROBOT.mix(0.35).filled(),
        ))?;
        for i in 0..4 {
            let j = (i + 1) % 4;
            area.draw(&line(base_top[i], base_top[j], ROBOT.stroke_width(1)))?;
            area.draw(&line(base_bot[i], base_bot[j], ROBOT.stroke_width(1)))?;
            area.draw(&line(base_bot[i], base_top[i], ROBOT.stroke_width(1)))?;
        }
        let mast_foot = Vec3::new(s.arm_mount.x, s.arm_mount.y, BASE_HEIGHT);
        area.draw(&line(mast_foot, s.arm_mount, ROBOT.stroke_width(4)))?;
        area.draw(&DashedPathElement::new(
            vec![proj.px(s.arm_mount), proj.px(apex)],
            6,
            4,
            ROBOT.stroke_width(2),
        ))?;
        // The table: legs and top.
        for p in &s.table_corners {
            area.draw(&line(
                *p,
                Vec3::new(p.x, p.y, 0.0),
                RGBColor(170, 140, 100).stroke_width(2),
            ))?;
        }
        let top: Vec<(i32, i32)> = s.table_corners.iter().map(|&p| proj.px(p)).collect();
        area.draw(&Polygon::new(top.clone(), TABLE.filled()))?;
        let mut outline = top.clone();
        outline.push(top[0]);
        area.draw(&PathElement::new(outline, RGBColor(150, 120, 80).stroke_width(1)))?;
        // The frustum's footprint on the table-top plane and its edges.
        if sec3.len() >= 3 {
            let poly: Vec<(i32, i32)> = sec3.iter().map(|&p| proj.px(p)).collect();
            area.draw(&Polygon::new(poly.clone(), VIEW.mix(0.18).filled()))?;
            let mut o = poly.clone();
            o.push(poly[0]);
            area.draw(&PathElement::new(o, VIEW.stroke_width(1)))?;
        }
        for (apex, a, b) in &rays {
            area.draw(&line(*apex, *a, VIEW.mix(0.9).stroke_width(1)))?;
            area.draw(&line(*a, *b, VIEW.stroke_width(1)))?;
        }
        // The object's box: 12 edges, 8 vertices.
        let edge_c = if s.visible() { IN } else { OUT };
        for i in 0..4 {
            let j = (i + 1) % 4;
            for (a, b) in [(i, j), (4 + i, 4 + j), (i, 4 + i)] {
                area.draw(&line(verts[a], verts[b], edge_c.stroke_width(2)))?;
            }
        }
        for (v, &ok) in verts.iter().zip(&s.inside) {
            area.draw(&Circle::new(proj.px(*v), 4, (if ok { IN } else { OUT }).filled()))?;
        }
        area.draw(&Circle::new(proj.px(apex), 5, VIEW.filled()))?;
        let (ax, ay) = proj.px(apex);
        let left = (HPos::Left, VPos::Center);
        area.draw(&label(target, "camera", (ax + 9, ay - 8), 13.0, VIEW, left))?;
        area.draw(&label(target, "3D view", (10, 14), 13.0, RGBColor(90, 90, 90), left))?;
        Ok(())
    }

    fn draw_top<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        s: &FrustumScene,
        target: Target,
    ) -> Result<(), FigureError> {
        let h = s.table_height;
        let corners = s.frustum.corners();
        let apex = s.frustum.apex();
        let base_quad = rect_corners(s.base.x, s.base.y, s.base.theta, BASE_SIZE.0, BASE_SIZE.1);
        let mut xs: Vec<f64> = s.table_corners.iter().map(|p| p.x).collect();
        let mut ys: Vec<f64> = s.table_corners.iter().map(|p| p.y).collect();
        xs.extend(base_quad.iter().map(|p| p.0));
        ys.extend(base_quad.iter().map(|p| p.1));
        xs.push(apex.x);
        ys.push(apex.y);
        let m = 0.25;
        let (mut x0, mut x1, mut y0, mut y1) =
            (fmin(&xs) - m, fmax(&xs) + m, fmin(&ys) - m, fmax(&ys) + m);
        // Equal scales on both axes.
        let (label_x, label_y, margin) = (36u32, 50u32, 12u32);
        let (w, hh) = area.dim_in_pixel();
        let pw = f64::from(w.saturating_sub(label_y + 2 * margin).max(10));
        let top_margin = 52u32;
        let ph = f64::from(hh.saturating_sub(label_x + margin + top_margin).max(10));
        let per_px = ((x1 - x0) / pw).max((y1 - y0) / ph);
        let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
        (x0, x1) = (cx - per_px * pw / 2.0, cx + per_px * pw / 2.0);
        (y0, y1) = (cy - per_px * ph / 2.0, cy + per_px * ph / 2.0);
        let bounds = (x0, y0, x1, y1);
        let left = (HPos::Left, VPos::Center);
        area.draw(&label(target, "top view", (10, 10), 13.0, RGBColor(90, 90, 90), left))?;
        let key = [
            ("blue: frustum at the table top (filled) and at the box top (dashed)", VIEW),
            ("box corners: green both vertices inside, orange one, red none", BLACK),
        ];
        for (k, (text, c)) in key.into_iter().enumerate() {
            area.draw(&label(
                target,
                text,
                (label_y as i32 + 16, 28 + 14 * k as i32),
                12.0,
                c,
                left,
            ))?;
        }
        let mut chart = ChartBuilder::on(area)
            .margin(margin)
            .margin_top(top_margin)
            .x_label_area_size(label_x)
            .y_label_area_size(label_y)
            .build_cartesian_2d(x0..x1, y0..y1)?;
        chart
            .configure_mesh()
            .x_desc("x (m)")
            .y_desc("y (m)")
            .label_style((FONT, 12))
            .axis_desc_style((FONT, 12))
            .max_light_lines(0)
            .bold_line_style(RGBColor(225, 225, 225))
            .draw()?;
        let closed = |p: &[(f64, f64)]| {
            let mut v = p.to_vec();
            if let Some(&f) = p.first() {
                v.push(f);
            }
            v
        };
        let table: Vec<(f64, f64)> = s.table_corners.iter().map(|p| (p.x, p.y)).collect();
        let base = clip_polygon(&base_quad, bounds);
        chart.draw_series([Polygon::new(clip_polygon(&table, bounds), TABLE.filled())])?;
        chart.draw_series([Polygon::new(base.clone(), ROBOT.mix(0.3).filled())])?;
        chart.draw_series([PathElement::new(closed(&base), ROBOT.stroke_width(1))])?;
        // Heading arrow of the base.
        let (s_, c_) = s.base.theta.sin_cos();
        let tip = (s.base.x + 0.35 * c_, s.base.y + 0.35 * s_);
        chart.draw_series([PathElement::new(
            vec![(s.base.x, s.base.y), tip],
            ROBOT.stroke_width(2),
        )])?;
        // Cross-sections at the table top (filled) and at the box top (dashed).
        let sec_lo = clip_polygon(&section(&corners, h), bounds);
        if sec_lo.len() >= 3 {
            chart.draw_series([Polygon::new(sec_lo.clone(), VIEW.mix(0.15).filled())])?;
            chart.draw_series([PathElement::new(closed(&sec_lo), VIEW.stroke_width(1))])?;
        }
        let top_z = s.obb.center.z + s.obb.size.z / 2.0;
        let sec_hi = clip_polygon(&section(&corners, top_z), bounds);
        if sec_hi.len() >= 3 {
            chart.draw_series([DashedPathElement::new(
                closed(&sec_hi),
                5,
                4,
                VIEW.stroke_width(1),
            )])?;
        }
        // The box and its corners: green when both vertices (bottom, top) are inside.
        let verts = s.obb.vertices();
        let foot: Vec<(f64, f64)> = verts[..4].iter().map(|v| (v.x, v.y)).collect();
        let edge_c = if s.visible() { IN } else { OUT };
        chart.draw_series([PathElement::new(closed(&foot), edge_c.stroke_width(2))])?;
        let marks = (0..4).map(|i| {
            let c = match (s.inside[i], s.inside[4 + i]) {
                (true, true) => IN,
                (false, false) => OUT,
                _ => PARTLY,
            };
            Circle::new(foot[i], 4, c.filled())
        });
        chart.draw_series(marks)?;
        chart.draw_series([Circle::new((apex.x, apex.y), 5, VIEW.filled())])?;
        // Names: the table's near its (+x, +y) corner, the robot's on its base.
        let grey = RGBColor(70, 70, 70);
        let centre = (HPos::Center, VPos::Center);
        let (tx, ty) = (fmean(&table, |p| p.0), fmean(&table, |p| p.1));
        let name_at = (tx + 0.7 * (table[2].0 - tx), ty + 0.85 * (table[2].1 - ty));
        chart.draw_series([label(target, s.table.clone(), name_at, 12.0, grey, centre)])?;
        let base_at = (s.base.x - 0.2 * c_, s.base.y - 0.2 * s_);
        chart.draw_series([label(target, "robot base", base_at, 12.0, grey, centre)])?;
        Ok(())
    }
}

fn fmin(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::INFINITY, f64::min)
}

fn fmean(v: &[(f64, f64)], f: impl Fn(&(f64, f64)) -> f64) -> f64 {
    v.iter().map(f).sum::<f64>() / v.len().max(1) as f64
}

fn fmax(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::NEG_INFINITY, f64::max)
}

impl Draw for FrustumFigure {
    fn size(&self) -> (u32, u32) {
        let title = if self.title.is_some() { TITLE_H } else { 0 };
        (PANEL_W * self.scenes.len() as u32, title + HEAD_H + VIEW3D_H + TOP_H)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        target: Target,
    ) -> Result<(), FigureError> {
        let mut body = root.clone();
        if let Some(title) = &self.title {
            let (top, rest) = body.split_vertically(TITLE_H);
            let (w, _) = top.dim_in_pixel();
            let centre = (HPos::Center, VPos::Center);
            top.draw(&label(target, title.clone(), (w as i32 / 2, 22), 17.0, BLACK, centre))?;
            body = rest;
        }
        let panels = body.split_evenly((1, self.scenes.len()));
        for (area, s) in panels.iter().zip(&self.scenes) {
            self.draw_scene(area, s, target)?;
        }
        Ok(())
    }
}

outputs!(FrustumFigure);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hull_and_clipping() {
        let sq = convex_hull(vec![
            (0.0, 0.0),
            (1.0, 0.0),
            (1.0, 1.0),
            (0.0, 1.0),
            (0.5, 0.5),
            (1.0, 0.0),
        ]);
        assert_eq!(sq.len(), 4);
        let area: f64 = (0..sq.len())
            .map(|i| {
                let (a, b) = (sq[i], sq[(i + 1) % sq.len()]);
                a.0 * b.1 - b.0 * a.1
            })
            .sum::<f64>()
            / 2.0;
        assert!((area - 1.0).abs() < 1e-12, "counter-clockwise unit square: {area}");
        let clipped = clip_polygon(&sq, (0.5, -1.0, 2.0, 2.0));
        assert_eq!(clipped.len(), 4);
        assert!(clipped.iter().all(|p| p.0 >= 0.5 - 1e-12));
        assert!(clip_polygon(&sq, (3.0, 3.0, 4.0, 4.0)).is_empty());
        let (lo, hi) = (Vec3::ZERO, Vec3::new(1.0, 1.0, 1.0));
        let (a, b) =
            clip_segment(Vec3::new(-1.0, 0.5, 0.5), Vec3::new(2.0, 0.5, 0.5), lo, hi).unwrap();
        assert!((a.x - 0.0).abs() < 1e-12 && (b.x - 1.0).abs() < 1e-12);
        assert!(clip_segment(Vec3::new(-1.0, 2.0, 0.5), Vec3::new(2.0, 2.0, 0.5), lo, hi).is_none());
    }

    #[test]
    fn section_of_a_downward_camera() {
        // Camera 1 m up looking straight down: the section at the floor is a rectangle
        // of half-widths tan(31.4 deg) and tan(24.85 deg).
        let pose =
            geometry::Iso3::from_rpy(Vec3::new(0.0, 0.0, 1.0), std::f64::consts::PI, 0.0, 0.0);
        let f = Frustum::new(pose, &geometry::Camera::default()).unwrap();
        let s = section(&f.corners(), 0.0);
        assert_eq!(s.len(), 4);
        let mx = s.iter().map(|p| p.0.abs()).fold(0.0, f64::max);
        let my = s.iter().map(|p| p.1.abs()).fold(0.0, f64::max);
        assert!((mx - 31.4f64.to_radians().tan()).abs() < 1e-9, "{mx}");
        assert!((my - 24.85f64.to_radians().tan()).abs() < 1e-9, "{my}");
        assert!(section(&f.corners(), 2.0).is_empty(), "above the camera");
    }
}
