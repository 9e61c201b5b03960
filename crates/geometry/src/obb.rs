//! Oriented bounding boxes of objects standing on tables, and the object sizes.

use crate::error::GeometryError;
use crate::math::{Pose2, Vec3};
use serde::{Deserialize, Serialize};

/// A box rotated about the vertical axis: centre, yaw (rad) and full edge lengths.
///
/// `size.x` runs along the box's heading, `size.y` across it, `size.z` is its height.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Obb {
    /// Box centre in the world (m).
    pub center: Vec3,
    /// Rotation about world z (rad).
    pub yaw: f64,
    /// Full edge lengths (m).
    pub size: Vec3,
}

impl Obb {
    /// Builds a box from its centre, yaw and full edge lengths.
    pub const fn new(center: Vec3, yaw: f64, size: Vec3) -> Obb {
        Obb { center, yaw, size }
    }

    /// A box resting on a surface at height `table_height`, placed at planar pose `pose`:
    /// its centre is at `table_height + size.z / 2`.
    pub fn on_table(pose: Pose2, table_height: f64, size: Vec3) -> Obb {
        Obb {
            center: Vec3::new(pose.x, pose.y, table_height + size.z / 2.0),
            yaw: pose.theta,
            size,
        }
    }

    /// Checks that everything is finite and the sizes are non-negative.
    pub fn validate(&self) -> Result<(), GeometryError> {
        let s = self.size;
        if !(self.center.is_finite() && self.yaw.is_finite() && s.is_finite()) {
            return Err(GeometryError::NotFinite { what: "bounding box" });
        }
        if s.x < 0.0 || s.y < 0.0 || s.z < 0.0 {
            return Err(GeometryError::NegativeSize { what: "bounding box" });
        }
        Ok(())
    }

    /// The 8 corners in the world: bottom face first, counter-clockwise seen from above.
    pub fn vertices(&self) -> [Vec3; 8] {
        let (s, c) = self.yaw.sin_cos();
        let (hx, hy, hz) = (self.size.x / 2.0, self.size.y / 2.0, self.size.z / 2.0);
        let quad = [(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)];
        let mut out = [Vec3::ZERO; 8];
        for (k, dz) in [-hz, hz].into_iter().enumerate() {
            for (i, (dx, dy)) in quad.into_iter().enumerate() {
                out[4 * k + i] = self.center + Vec3::new(c * dx - s * dy, s * dx + c * dy, dz);
            }
        }
        out
    }
}

/// Upright bounding-box sizes (m) of the known objects: x along the object's
/// heading, y across, z up.
///
/// The references list each mesh's own x y z (reference.md section 3). The YCB
/// meshes used by DOPE (mustard, cracker, sugar, soup, drill) are y-up, so
/// their upright size is (x, z, y); the `pbr_objects` multimeter, relay and
/// screwdriver are listed z-up and kept as given (multimeter and screwdriver
/// lying flat); the KLT mesh has its 14.7 cm height along x (a KLT 3147 is
/// 300 x 200 x 147 mm), so its upright size is (z, y, x).
pub mod sizes {
    use super::Vec3;

    const fn cm(x: f64, y: f64, z: f64) -> Vec3 {
        Vec3::new(x / 100.0, y / 100.0, z / 100.0)
    }

    /// Mustard bottle (mesh 9.60 x 19.13 x 5.82 cm, y-up), standing.
    pub const MUSTARD: Vec3 = cm(9.60, 5.82, 19.13);
    /// Cracker box (mesh 16.40 x 21.34 x 7.18 cm, y-up), standing.
    pub const CRACKER_BOX: Vec3 = cm(16.40, 7.18, 21.34);
    /// Sugar box (mesh 9.27 x 17.63 x 4.51 cm, y-up), standing.
    pub const SUGAR_BOX: Vec3 = cm(9.27, 4.51, 17.63);
    /// Tomato soup can (mesh 6.77 x 10.19 x 6.77 cm, y-up), standing.
    pub const TOMATO_SOUP_CAN: Vec3 = cm(6.77, 6.77, 10.19);
    /// Power drill (mesh 18.44 x 18.68 x 5.72 cm, y-up), standing on its battery.
    pub const POWER_DRILL: Vec3 = cm(18.44, 5.72, 18.68);
    /// Multimeter (17.95 x 8.75 x 4.21 cm, z-up), lying face up.
    pub const MULTIMETER: Vec3 = cm(17.95, 8.75, 4.21);
    /// Relay (5.75 x 4.51 x 10.44 cm, z-up).
    pub const RELAY: Vec3 = cm(5.75, 4.51, 10.44);
    /// Screwdriver (24.5 x 3.44 x 3.44 cm, z-up), lying.
    pub const SCREWDRIVER: Vec3 = cm(24.5, 3.44, 3.44);
    /// KLT box (mesh 14.7 x 19.7 x 29.7 cm, x-up), standing on its base.
    pub const KLT_BOX: Vec3 = cm(29.7, 19.7, 14.7);

    /// All sizes with a lowercase snake_case name.
    pub const ALL: [(&str, Vec3); 9] = [
        ("mustard", MUSTARD),
        ("cracker_box", CRACKER_BOX),
        ("sugar_box", SUGAR_BOX),
        ("tomato_soup_can", TOMATO_SOUP_CAN),
        ("power_drill", POWER_DRILL),
        ("multimeter", MULTIMETER),
        ("relay", RELAY),
        ("screwdriver", SCREWDRIVER),
        ("klt_box", KLT_BOX),
    ];

    /// Looks a size up by name (as in [`ALL`]; `-`, spaces and case are ignored).
    pub fn by_name(name: &str) -> Option<Vec3> {
        let key: String = name
            .chars()
            .map(|c| if c == '-' || c == ' ' { '_' } else { c.to_ascii_lowercase() })
            .collect();
        ALL.iter().find(|(n, _)| *n == key).map(|(_, v)| *v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::tests::close;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn vertices_axis_aligned() {
        let b = Obb::new(Vec3::new(1.0, 2.0, 3.0), 0.0, Vec3::new(0.2, 0.4, 0.6));
        let v = b.vertices();
        assert!(close(v[0], Vec3::new(0.9, 1.8, 2.7), 1e-12));
        assert!(close(v[6], Vec3::new(1.1, 2.2, 3.3), 1e-12));
        let mean = v.iter().fold(Vec3::ZERO, |a, &p| a + p).scale(1.0 / 8.0);
        assert!(close(mean, b.center, 1e-12));
    }

    #[test]
    fn vertices_rotated_quarter_turn_swap_extents() {
        let b = Obb::new(Vec3::ZERO, FRAC_PI_2, Vec3::new(0.2, 0.4, 0.6));
        let v = b.vertices();
        let max_x = v.iter().map(|p| p.x).fold(f64::MIN, f64::max);
        let max_y = v.iter().map(|p| p.y).fold(f64::MIN, f64::max);
        assert!((max_x - 0.2).abs() < 1e-12 && (max_y - 0.1).abs() < 1e-12);
    }

    #[test]
    fn on_table_rests_on_surface() {
        let b = Obb::on_table(Pose2::new(1.0, 0.5, 0.3), 0.72, sizes::MUSTARD);
        assert!((b.center.z - (0.72 + 0.1913 / 2.0)).abs() < 1e-12);
        let min_z = b.vertices().iter().map(|p| p.z).fold(f64::MAX, f64::min);
        assert!((min_z - 0.72).abs() < 1e-12);
        assert!(b.validate().is_ok());
        assert!(Obb::new(Vec3::ZERO, f64::NAN, sizes::RELAY).validate().is_err());
        assert!(Obb::new(Vec3::ZERO, 0.0, Vec3::new(-0.1, 0.1, 0.1)).validate().is_err());
    }

    #[test]
    fn sizes_table() {
        assert_eq!(sizes::by_name("KLT box"), Some(sizes::KLT_BOX));
        assert_eq!(sizes::by_name("tomato-soup-can"), Some(sizes::TOMATO_SOUP_CAN));
        assert_eq!(sizes::by_name("banana"), None);
        assert!((sizes::CRACKER_BOX.z - 0.2134).abs() < 1e-12);
        assert!(sizes::ALL.iter().all(|(_, s)| s.x > 0.0 && s.y > 0.0 && s.z > 0.0 && s.z < 0.3));
    }
}
