//! A pinhole camera placed from the scene's extent: from the view's
//! bearing and height, looking at the middle, as close as the picture
//! lets it.

use super::View;
use geometry::Vec3;

/// Nothing nearer the camera than this is drawn, m.
pub(super) const NEAR: f64 = 0.05;

/// A perspective camera, in pixels of a `width` x `height` picture (y down).
#[derive(Clone, Debug)]
pub(super) struct Camera {
    pub eye: Vec3,
    right: Vec3,
    up: Vec3,
    fwd: Vec3,
    /// Focal length, pixels.
    pub focal: f64,
    /// Where the line of sight meets the picture, pixels.
    centre: (f64, f64),
}

impl Camera {
    /// The camera of `view` that sees all of `pts` inside a `w` x `h`
    /// picture less `margin` pixels on each side (x, y), looking at their
    /// middle.
    pub fn fit(pts: &[Vec3], view: &View, (w, h): (f64, f64), margin: (f64, f64)) -> Camera {
        let (lo, hi) = bounds(pts);
        let mid = (lo + hi).scale(0.5);
        let (az, el) = (view.azimuth_deg.to_radians(), view.elevation_deg.to_radians());
        let fwd = -Vec3::new(el.cos() * az.cos(), el.cos() * az.sin(), el.sin());
        let right = fwd.cross(Vec3::Z).normalized().unwrap_or(Vec3::X);
        let up = right.cross(fwd);
        let focal = h / 2.0 / (view.fov_deg.to_radians() / 2.0).tan();
        let (room_w, room_h) =
            ((w - 2.0 * margin.0).max(w / 4.0), (h - 2.0 * margin.1).max(h / 4.0));
        let rel: Vec<Vec3> = pts.iter().map(|&p| p - mid).collect();
        // The extent in the picture at distance d, in pixels, and whether it fits.
        let extent = |d: f64| {
            let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
            for p in &rel {
                let z = d + p.dot(fwd);
                let (x, y) = (focal * p.dot(right) / z, focal * p.dot(up) / z);
                (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
            }
            (x0, x1, y0, y1)
        };
        let fits = |d: f64| {
            let (x0, x1, y0, y1) = extent(d);
            x1 - x0 <= room_w && y1 - y0 <= room_h
        };
        // Nearest: every point in front of the camera; farthest: surely fits.
        let radius = rel.iter().map(|p| p.norm()).fold(0.5, f64::max);
        let mut near = rel.iter().map(|p| NEAR * 2.0 - p.dot(fwd)).fold(NEAR * 2.0, f64::max);
        let mut far = near + 100.0 * radius;
        if !fits(near) {
            for _ in 0..60 {
                let d = (near + far) / 2.0;
                if fits(d) {
                    far = d;
                } else {
                    near = d;
                }
            }
            near = far;
        }
        let d = near;
        let (x0, x1, y0, y1) = extent(d);
        // Shift the picture so that the scene sits in its middle.
        let centre = (w / 2.0 - (x0 + x1) / 2.0, h / 2.0 + (y0 + y1) / 2.0);
        Camera { eye: mid - fwd.scale(d), right, up, fwd, focal, centre }
    }

    /// Depth in front of the camera along its line of sight, m.
    pub fn depth(&self, p: Vec3) -> f64 {
        (p - self.eye).dot(self.fwd)
    }

    /// Where `p` falls in the picture, pixels (`None` behind the near plane).
    pub fn project(&self, p: Vec3) -> Option<(f64, f64)> {
        let v = p - self.eye;
        let z = v.dot(self.fwd);
        if !z.is_finite() || z < NEAR * 0.999 {
            return None;
        }
        Some((
            self.centre.0 + self.focal * v.dot(self.right) / z,
            self.centre.1 - self.focal * v.dot(self.up) / z,
        ))
    }

    /// The part of segment a-b in front of the near plane.
    pub fn clip_segment(&self, a: Vec3, b: Vec3) -> Option<(Vec3, Vec3)> {
        let (da, db) = (self.depth(a) - NEAR, self.depth(b) - NEAR);
        match (da >= 0.0, db >= 0.0) {
            (true, true) => Some((a, b)),
            (false, false) => None,
            (true, false) => Some((a, a + (b - a).scale(da / (da - db)))),
            (false, true) => Some((a + (b - a).scale(da / (da - db)), b)),
        }
    }

    /// The part of a flat polygon in front of the near plane.
    pub fn clip_polygon(&self, pts: &[Vec3]) -> Vec<Vec3> {
        let mut out = Vec::with_capacity(pts.len() + 1);
        for (i, &cur) in pts.iter().enumerate() {
            let prev = pts[(i + pts.len() - 1) % pts.len()];
            let (dc, dp) = (self.depth(cur) - NEAR, self.depth(prev) - NEAR);
            if (dc >= 0.0) != (dp >= 0.0) {
                out.push(prev + (cur - prev).scale(dp / (dp - dc)));
            }
            if dc >= 0.0 {
                out.push(cur);
            }
        }
        out
    }
}

/// The box around `pts` (a unit box at the origin when there are none).
pub(super) fn bounds(pts: &[Vec3]) -> (Vec3, Vec3) {
    if pts.is_empty() {
        return (Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, 1.0, 1.0));
    }
    let mut lo = Vec3::new(f64::MAX, f64::MAX, f64::MAX);
    let mut hi = Vec3::new(f64::MIN, f64::MIN, f64::MIN);
    for p in pts {
        lo = Vec3::new(lo.x.min(p.x), lo.y.min(p.y), lo.z.min(p.z));
        hi = Vec3::new(hi.x.max(p.x), hi.y.max(p.y), hi.z.max(p.z));
    }
    (lo, hi)
}
