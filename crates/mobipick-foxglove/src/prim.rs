//! Small builders of Foxglove primitives from the project's geometry.

use foxglove::messages::{
    line_primitive, Color, CubePrimitive, KeyValuePair, LinePrimitive, Point3, Pose, Quaternion,
    TextPrimitive, Timestamp, Vector3,
};
use geometry::{Iso3, Obb, Vec3};

/// Simulated seconds as a Foxglove timestamp (negative or not finite: 0).
pub fn stamp(t: f64) -> Timestamp {
    let ns = if t.is_finite() && t > 0.0 { (t * 1e9).round() as u64 } else { 0 };
    let sec = u32::try_from(ns / 1_000_000_000).unwrap_or(u32::MAX);
    Timestamp::new(sec, (ns % 1_000_000_000) as u32)
}

pub(crate) fn v3(v: Vec3) -> Vector3 {
    Vector3 { x: v.x, y: v.y, z: v.z }
}

pub(crate) fn p3(v: Vec3) -> Point3 {
    Point3 { x: v.x, y: v.y, z: v.z }
}

/// A rotation about z as a quaternion.
pub(crate) fn yaw_quat(yaw: f64) -> Quaternion {
    let (s, c) = (yaw / 2.0).sin_cos();
    Quaternion { x: 0.0, y: 0.0, z: s, w: c }
}

/// The rotation of an isometry as a unit quaternion (Shepperd's method:
/// the largest diagonal term keeps the square root away from zero).
pub(crate) fn quat(t: &Iso3) -> Quaternion {
    let m = t.rotation();
    let tr = m[0][0] + m[1][1] + m[2][2];
    let (x, y, z, w) = if tr > 0.0 {
        let s = (tr + 1.0).sqrt() * 2.0;
        ((m[2][1] - m[1][2]) / s, (m[0][2] - m[2][0]) / s, (m[1][0] - m[0][1]) / s, s / 4.0)
    } else if m[0][0] > m[1][1] && m[0][0] > m[2][2] {
        let s = (1.0 + m[0][0] - m[1][1] - m[2][2]).sqrt() * 2.0;
        (s / 4.0, (m[0][1] + m[1][0]) / s, (m[0][2] + m[2][0]) / s, (m[2][1] - m[1][2]) / s)
    } else if m[1][1] > m[2][2] {
        let s = (1.0 + m[1][1] - m[0][0] - m[2][2]).sqrt() * 2.0;
        ((m[0][1] + m[1][0]) / s, s / 4.0, (m[1][2] + m[2][1]) / s, (m[0][2] - m[2][0]) / s)
    } else {
        let s = (1.0 + m[2][2] - m[0][0] - m[1][1]).sqrt() * 2.0;
        ((m[0][2] + m[2][0]) / s, (m[1][2] + m[2][1]) / s, s / 4.0, (m[1][0] - m[0][1]) / s)
    };
    Quaternion { x, y, z, w }
}

/// A pose at `at`, turned by `yaw` about z.
pub(crate) fn pose_yaw(at: Vec3, yaw: f64) -> Pose {
    Pose { position: Some(v3(at)), orientation: Some(yaw_quat(yaw)) }
}

/// A box.
pub(crate) fn cube(obb: &Obb, color: Color) -> CubePrimitive {
    CubePrimitive {
        pose: Some(pose_yaw(obb.center, obb.yaw)),
        size: Some(v3(obb.size)),
        color: Some(color),
    }
}

/// The twelve edges of a box's vertices in [`Obb::vertices`] order (bottom
/// face then top face, each around).
const BOX_EDGES: [(usize, usize); 12] = [
    (0, 1),
    (1, 2),
    (2, 3),
    (3, 0),
    (4, 5),
    (5, 6),
    (6, 7),
    (7, 4),
    (0, 4),
    (1, 5),
    (2, 6),
    (3, 7),
];

/// Line segments (pairs of points) in the world frame.
pub(crate) fn segments(points: Vec<Vec3>, thickness: f64, color: Color) -> LinePrimitive {
    LinePrimitive {
        r#type: line_primitive::Type::LineList as i32,
        pose: Some(Pose::default_identity()),
        thickness,
        scale_invariant: true,
        points: points.into_iter().map(p3).collect(),
        color: Some(color),
        colors: Vec::new(),
        indices: Vec::new(),
    }
}

/// A box's edges, as a wireframe.
pub(crate) fn wireframe(vertices: &[Vec3; 8], color: Color) -> LinePrimitive {
    let pts = BOX_EDGES.iter().flat_map(|&(a, b)| [vertices[a], vertices[b]]).collect();
    segments(pts, 1.5, color)
}

/// A label floating at `at`.
pub(crate) fn text(at: Vec3, s: &str, color: Color) -> TextPrimitive {
    TextPrimitive {
        pose: Some(pose_yaw(at, 0.0)),
        billboard: true,
        font_size: 12.0,
        scale_invariant: true,
        color: Some(color),
        text: s.to_string(),
    }
}

/// A metadata pair.
pub(crate) fn kv(key: &str, value: impl ToString) -> KeyValuePair {
    KeyValuePair { key: key.to_string(), value: value.to_string() }
}

/// The identity pose.
trait Identity {
    fn default_identity() -> Self;
}

impl Identity for Pose {
    fn default_identity() -> Pose {
        pose_yaw(Vec3::ZERO, 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quaternions_of_rotations() {
        for (k, t) in [
            Iso3::rot_z(0.7),
            Iso3::rot_x(2.9),
            Iso3::rot_y(-3.0),
            Iso3::rot_z(1.0).compose(&Iso3::rot_x(-2.0)).compose(&Iso3::rot_y(0.4)),
        ]
        .iter()
        .enumerate()
        {
            let q = quat(t);
            let n = (q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w).sqrt();
            assert!((n - 1.0).abs() < 1e-12, "{k}: norm {n}");
            // Rotate the x axis by q and compare with the matrix's first column.
            let (x, y, z, w) = (q.x, q.y, q.z, q.w);
            let col = [1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y + w * z), 2.0 * (x * z - w * y)];
            let a = t.axis(0);
            assert!((col[0] - a.x).abs() + (col[1] - a.y).abs() + (col[2] - a.z).abs() < 1e-12);
        }
        let q = yaw_quat(std::f64::consts::PI);
        assert!(q.z > 0.999 && q.w.abs() < 1e-12);
    }

    #[test]
    fn stamps() {
        assert_eq!(stamp(1.5), Timestamp::new(1, 500_000_000));
        assert_eq!(stamp(-2.0), Timestamp::new(0, 0));
        assert_eq!(stamp(f64::NAN), Timestamp::new(0, 0));
    }
}
