//! The top view of a panel: table, robot base and heading, the frustum's
//! cross-sections at the table top and the box top, and the box's corners.

use super::geom::{clip_polygon, fmax, fmean, fmin, rect_corners, section};
use super::{FrustumFigure, FrustumScene, BASE_SIZE, IN, OUT, PARTLY, ROBOT, TABLE, VIEW};
use crate::error::FigureError;
use crate::render::{label, Target, FONT};
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

impl FrustumFigure {
    pub(super) fn draw_top<DB: DrawingBackend>(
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
