//! The 3D view of a panel: floor grid, robot, table, the frustum's edges and
//! footprint on the table top, and the object's box with its vertices.

use super::geom::{clip_polygon, clip_segment, fmax, fmin, rect_corners, section, Projection};
use super::{FrustumFigure, FrustumScene, BASE_HEIGHT, BASE_SIZE, IN, OUT, ROBOT, TABLE, VIEW};
use crate::error::FigureError;
use crate::render::{label, Target};
use geometry::Vec3;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

impl FrustumFigure {
    pub(super) fn draw_3d<DB: DrawingBackend>(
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
}
