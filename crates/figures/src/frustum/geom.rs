//! The geometry behind the drawings: the frustum's horizontal
//! cross-sections, convex hulls, polygon and segment clipping, rectangle
//! corners, the orthographic projection of the 3D view and small numeric
//! helpers.

use geometry::Vec3;

/// Convex cross-section of the frustum (corners as [`Frustum::corners`]
/// orders them) with the plane at height `z`.
///
/// [`Frustum::corners`]: geometry::Frustum::corners
pub(super) fn section(c: &[Vec3; 8], z: f64) -> Vec<(f64, f64)> {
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
pub(super) fn clip_polygon(
    poly: &[(f64, f64)],
    (x0, y0, x1, y1): (f64, f64, f64, f64),
) -> Vec<(f64, f64)> {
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
pub(super) fn clip_segment(p: Vec3, q: Vec3, lo: Vec3, hi: Vec3) -> Option<(Vec3, Vec3)> {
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
pub(super) fn rect_corners(cx: f64, cy: f64, yaw: f64, len: f64, wid: f64) -> [(f64, f64); 4] {
    let (s, c) = yaw.sin_cos();
    [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)].map(|(a, b)| {
        let (dx, dy) = (a * len / 2.0, b * wid / 2.0);
        (cx + c * dx - s * dy, cy + s * dx + c * dy)
    })
}

/// Orthographic view from beside and above the robot (its right side), so
/// the robot stands on the left of the drawing and the table on the right.
pub(super) struct Projection {
    right: Vec3,
    up: Vec3,
    scale: f64,
    offset: (f64, f64),
}

impl Projection {
    pub(super) fn looking(heading: f64, azimuth: f64, elevation: f64) -> Projection {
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
    pub(super) fn fit(&mut self, pts: &[Vec3], (w, h): (u32, u32), margin: f64) {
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

    pub(super) fn px(&self, p: Vec3) -> (i32, i32) {
        let (x, y) = self.raw(p);
        (
            (self.offset.0 + x * self.scale).round() as i32,
            (self.offset.1 - y * self.scale).round() as i32,
        )
    }
}

pub(super) fn fmin(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::INFINITY, f64::min)
}

pub(super) fn fmean(v: &[(f64, f64)], f: impl Fn(&(f64, f64)) -> f64) -> f64 {
    v.iter().map(f).sum::<f64>() / v.len().max(1) as f64
}

pub(super) fn fmax(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::NEG_INFINITY, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use geometry::Frustum;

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
