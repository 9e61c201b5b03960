//! The wrist camera's intrinsics ([`Camera`]) and its view volume ([`Frustum`]).
//!
//! Camera frame convention (optical frame): +z is the viewing direction,
//! +x points right in the image and +y down. The horizontal field of view
//! spans the camera's x axis, the vertical one its y axis.

use crate::error::GeometryError;
use crate::math::{Iso3, Vec3};
use crate::obb::Obb;
use serde::{Deserialize, Serialize};

/// Tolerance (m) for points exactly on a frustum face.
const EPS: f64 = 1e-9;

/// A pinhole depth camera: full fields of view (degrees) and clip range (m).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Camera {
    /// Full horizontal field of view (deg).
    pub hfov_deg: f64,
    /// Full vertical field of view (deg).
    pub vfov_deg: f64,
    /// Near clip distance along the optical axis (m).
    pub near: f64,
    /// Far clip distance along the optical axis (m).
    pub far: f64,
}

impl Default for Camera {
    fn default() -> Self {
        Camera::ASTRA_MINI_S
    }
}

impl Camera {
    /// Orbbec Astra Mini S, Mobipick's wrist camera: calibrated 62.8 x 49.7 deg, clip 0.05-3.5 m.
    pub const ASTRA_MINI_S: Camera =
        Camera { hfov_deg: 62.8, vfov_deg: 49.7, near: 0.05, far: 3.5 };
    /// Intel RealSense D435 colour sensor (optional on Mobipick): 69.4 x 42.5 deg, same clip range.
    pub const D435_COLOR: Camera = Camera { hfov_deg: 69.4, vfov_deg: 42.5, near: 0.05, far: 3.5 };

    /// Checks that both fields of view are in (0, 180) deg and `0 < near < far < inf`.
    pub fn validate(&self) -> Result<(), GeometryError> {
        for (axis, degrees) in [("horizontal", self.hfov_deg), ("vertical", self.vfov_deg)] {
            if !(degrees.is_finite() && degrees > 0.0 && degrees < 180.0) {
                return Err(GeometryError::FieldOfView { axis, degrees });
            }
        }
        let (near, far) = (self.near, self.far);
        if !(near.is_finite() && far.is_finite() && near > 0.0 && near < far) {
            return Err(GeometryError::ClipRange { near, far });
        }
        Ok(())
    }
}

/// A half-space `normal . p <= offset` (one face of a frustum, inside below).
#[derive(Clone, Copy, Debug, PartialEq)]
struct HalfSpace {
    normal: Vec3,
    offset: f64,
}

/// The truncated view pyramid of a camera at a given pose.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frustum {
    camera_to_world: Iso3,
    world_to_camera: Iso3,
    tan_half_h: f64,
    tan_half_v: f64,
    near: f64,
    far: f64,
    /// The six faces in the world, with the same tolerance as [`Frustum::contains`].
    faces: [HalfSpace; 6],
}

impl Frustum {
    /// Builds the frustum of `camera` whose optical frame has pose `pose` in the world.
    pub fn new(pose: Iso3, camera: &Camera) -> Result<Frustum, GeometryError> {
        camera.validate()?;
        if !pose.translation().is_finite() || !(0..3).all(|i| pose.axis(i).is_finite()) {
            return Err(GeometryError::NotFinite { what: "camera pose" });
        }
        let tan_half_h = (camera.hfov_deg.to_radians() / 2.0).tan();
        let tan_half_v = (camera.vfov_deg.to_radians() / 2.0).tan();
        let (x, y, z, apex) = (pose.axis(0), pose.axis(1), pose.axis(2), pose.translation());
        // Each face as `n . (p - apex) <= e`, the point test's inequalities.
        let face = |normal: Vec3, e: f64| HalfSpace { normal, offset: e + normal.dot(apex) };
        // Side faces first: a box out of view is most often out to a side.
        let faces = [
            face(x - z.scale(tan_half_h), EPS),
            face(-x - z.scale(tan_half_h), EPS),
            face(y - z.scale(tan_half_v), EPS),
            face(-y - z.scale(tan_half_v), EPS),
            face(-z, EPS - camera.near),
            face(z, camera.far + EPS),
        ];
        Ok(Frustum {
            camera_to_world: pose,
            world_to_camera: pose.inverse(),
            tan_half_h,
            tan_half_v,
            near: camera.near,
            far: camera.far,
            faces,
        })
    }

    /// The camera's pose (optical frame in the world).
    pub fn pose(&self) -> Iso3 {
        self.camera_to_world
    }

    /// The camera centre (pyramid apex) in the world.
    pub fn apex(&self) -> Vec3 {
        self.camera_to_world.translation()
    }

    /// Unit viewing direction in the world.
    pub fn direction(&self) -> Vec3 {
        self.camera_to_world.axis(2)
    }

    /// A world point in camera-frame coordinates.
    pub fn to_camera(&self, p: Vec3) -> Vec3 {
        self.world_to_camera.apply(p)
    }

    /// True iff `p` lies inside the frustum (faces included).
    pub fn contains(&self, p: Vec3) -> bool {
        let q = self.to_camera(p);
        q.z >= self.near - EPS
            && q.z <= self.far + EPS
            && q.x.abs() <= q.z * self.tan_half_h + EPS
            && q.y.abs() <= q.z * self.tan_half_v + EPS
    }

    /// True iff all 8 vertices of the box are inside (the frustum is convex,
    /// so then the whole box is). Tested face by face with the box's support
    /// (its farthest vertex along the face normal) instead of vertex by vertex.
    pub fn contains_box(&self, obb: &Obb) -> bool {
        let (s, c) = crate::trig::sin_cos(obb.yaw);
        // Half extents; a negative size spans the same box as its absolute value.
        let h = Vec3::new(obb.size.x.abs(), obb.size.y.abs(), obb.size.z.abs()).scale(0.5);
        self.faces.iter().all(|f| {
            let n = f.normal;
            // Box axes (c, s, 0), (-s, c, 0), (0, 0, 1).
            let reach =
                h.x * (n.x * c + n.y * s).abs() + h.y * (n.y * c - n.x * s).abs() + h.z * n.z.abs();
            n.dot(obb.center) + reach <= f.offset
        })
    }

    /// How many of the box's 8 vertices are inside.
    pub fn vertices_inside(&self, obb: &Obb) -> usize {
        obb.vertices().iter().filter(|&&v| self.contains(v)).count()
    }

    /// True iff every vertex of the box is within Euclidean distance `d_max`
    /// of the camera centre (a detector's working range, see [`DEFAULT_D_MAX`]).
    pub fn within_range(&self, obb: &Obb, d_max: f64) -> bool {
        let c = self.apex();
        obb.vertices().iter().all(|v| v.distance(c) <= d_max)
    }

    /// Fully inside the frustum and within `d_max` of the camera.
    pub fn contains_box_within(&self, obb: &Obb, d_max: f64) -> bool {
        self.contains_box(obb) && self.within_range(obb, d_max)
    }

    /// The 8 corners of the frustum in the world: near face then far face,
    /// each ordered (-x,-y), (+x,-y), (+x,+y), (-x,+y) in camera coordinates.
    pub fn corners(&self) -> [Vec3; 8] {
        let mut out = [Vec3::ZERO; 8];
        for (k, d) in [self.near, self.far].into_iter().enumerate() {
            let (w, h) = (d * self.tan_half_h, d * self.tan_half_v);
            let face = [(-w, -h), (w, -h), (w, h), (-w, h)];
            for (i, (x, y)) in face.into_iter().enumerate() {
                out[4 * k + i] = self.camera_to_world.apply(Vec3::new(x, y, d));
            }
        }
        out
    }
}

/// Assumed working range (m) of the object-pose detector (DOPE): beyond this
/// the camera may see an object but detection is unreliable. An assumption of
/// this crate, not a figure from the references; pass your own to the `_within` helpers.
pub const DEFAULT_D_MAX: f64 = 1.5;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::tests::Lcg;
    use crate::math::Pose2;

    fn at_origin() -> Frustum {
        Frustum::new(Iso3::IDENTITY, &Camera::ASTRA_MINI_S).unwrap()
    }

    #[test]
    fn camera_validation() {
        assert!(Camera::default().validate().is_ok());
        assert!(Camera::D435_COLOR.validate().is_ok());
        let bad = |c: Camera| Frustum::new(Iso3::IDENTITY, &c).unwrap_err();
        let c = Camera::default();
        assert!(matches!(
            bad(Camera { hfov_deg: 0.0, ..c }),
            GeometryError::FieldOfView { axis: "horizontal", .. }
        ));
        assert!(matches!(
            bad(Camera { vfov_deg: 180.0, ..c }),
            GeometryError::FieldOfView { axis: "vertical", .. }
        ));
        assert!(matches!(
            bad(Camera { vfov_deg: f64::NAN, ..c }),
            GeometryError::FieldOfView { .. }
        ));
        assert!(matches!(bad(Camera { near: 0.0, ..c }), GeometryError::ClipRange { .. }));
        assert!(matches!(
            bad(Camera { near: 2.0, far: 1.0, ..c }),
            GeometryError::ClipRange { .. }
        ));
        assert!(matches!(bad(Camera { far: f64::INFINITY, ..c }), GeometryError::ClipRange { .. }));
        let nan_pose = Iso3::from_translation(Vec3::new(f64::NAN, 0.0, 0.0));
        assert!(matches!(
            Frustum::new(nan_pose, &c),
            Err(GeometryError::NotFinite { what: "camera pose" })
        ));
    }

    #[test]
    fn axis_points() {
        let f = at_origin();
        for i in 0..=100 {
            let d = 0.05 + (3.5 - 0.05) * i as f64 / 100.0;
            assert!(f.contains(Vec3::new(0.0, 0.0, d)), "axis point at {d}");
        }
        assert!(!f.contains(Vec3::new(0.0, 0.0, 0.04)), "closer than near");
        assert!(!f.contains(Vec3::new(0.0, 0.0, -1.0)), "behind the camera");
        assert!(!f.contains(Vec3::new(0.0, 0.0, 3.6)), "beyond far");
        assert!(!f.contains(Vec3::new(f64::NAN, 0.0, 1.0)), "NaN is never inside");
    }

    #[test]
    fn side_faces_follow_the_fields_of_view() {
        let f = at_origin();
        let th = (31.4f64).to_radians().tan();
        let tv = (24.85f64).to_radians().tan();
        // Just inside / just outside each side face at 1 m.
        assert!(f.contains(Vec3::new(0.999 * th, 0.0, 1.0)));
        assert!(!f.contains(Vec3::new(1.001 * th, 0.0, 1.0)));
        assert!(f.contains(Vec3::new(0.0, -0.999 * tv, 1.0)));
        assert!(!f.contains(Vec3::new(0.0, -1.001 * tv, 1.0)));
        // Frustum corners are inside (faces included).
        for c in f.corners() {
            assert!(f.contains(c), "{c:?}");
        }
    }

    #[test]
    fn moved_camera_matches_camera_frame_test() {
        // Any pose: a point is inside iff its camera-frame image is inside the origin frustum.
        let mut g = Lcg::new(5);
        let origin = at_origin();
        for _ in 0..300 {
            let pose = g.iso3();
            let f = Frustum::new(pose, &Camera::default()).unwrap();
            let q = Vec3::new(g.range(-2.0, 2.0), g.range(-2.0, 2.0), g.range(-1.0, 4.0));
            assert_eq!(f.contains(pose.apply(q)), origin.contains(q));
        }
    }

    #[test]
    fn box_inside_partly_outside() {
        let f = at_origin();
        let sz = Vec3::new(0.1, 0.1, 0.2);
        let inside = Obb::new(Vec3::new(0.0, 0.0, 1.0), 0.3, sz);
        assert!(f.contains_box(&inside));
        assert_eq!(f.vertices_inside(&inside), 8);
        // Straddling the right face at 1 m (half width there is ~0.61 m).
        let partial = Obb::new(Vec3::new(0.61, 0.0, 1.0), 0.0, sz);
        let n = f.vertices_inside(&partial);
        assert!(n > 0 && n < 8, "{n}");
        assert!(!f.contains_box(&partial));
        // Straddling the near plane.
        let near = Obb::new(Vec3::new(0.0, 0.0, 0.05), 0.0, Vec3::new(0.01, 0.01, 0.02));
        assert!(!f.contains_box(&near) && f.vertices_inside(&near) == 4);
        // Entirely out (behind the camera, and far off to the side).
        for c in [Vec3::new(0.0, 0.0, -1.0), Vec3::new(3.0, 0.0, 1.0)] {
            let out = Obb::new(c, 0.0, sz);
            assert_eq!(f.vertices_inside(&out), 0);
        }
    }

    #[test]
    fn box_test_agrees_with_the_vertex_test() {
        // The support test must say what "all eight vertices inside" says.
        let mut g = Lcg::new(11);
        let (mut inside, mut total) = (0, 0);
        for _ in 0..200 {
            let f = Frustum::new(g.iso3(), &Camera::default()).unwrap();
            for _ in 0..50 {
                let q = Vec3::new(g.range(-1.5, 1.5), g.range(-1.5, 1.5), g.range(-0.5, 3.8));
                let size = Vec3::new(g.range(-0.4, 0.4), g.range(-0.4, 0.4), g.range(-0.4, 0.4));
                let b = Obb::new(f.pose().apply(q), g.range(-4.0, 4.0), size);
                let by_vertex = f.vertices_inside(&b) == 8;
                assert_eq!(f.contains_box(&b), by_vertex, "{b:?} in {f:?}");
                inside += usize::from(by_vertex);
                total += 1;
            }
        }
        assert!(inside > total / 10 && inside < total * 9 / 10, "{inside} of {total}");
    }

    #[test]
    fn max_distance_helper() {
        let f = at_origin();
        let sz = Vec3::new(0.1, 0.1, 0.1);
        let near = Obb::new(Vec3::new(0.0, 0.0, 1.0), 0.0, sz);
        let far = Obb::new(Vec3::new(0.0, 0.0, 2.5), 0.0, sz);
        assert!(f.contains_box(&far), "inside the 3.5 m clip range");
        assert!(f.contains_box_within(&near, DEFAULT_D_MAX));
        assert!(!f.within_range(&far, DEFAULT_D_MAX));
        assert!(!f.contains_box_within(&far, DEFAULT_D_MAX));
        assert!(f.contains_box_within(&far, 3.0));
        // A box whose far vertices just pass d_max: corner distance sqrt(0.05^2*2 + 1.05^2).
        let d = (0.05f64.powi(2) * 2.0 + 1.05f64.powi(2)).sqrt();
        assert!(f.within_range(&near, d + 1e-9) && !f.within_range(&near, d - 1e-6));
        assert!(!f.within_range(&near, f64::NAN));
    }

    #[test]
    fn camera_above_table_looking_down() {
        // Camera 1 m above a table top, looking straight down (optical z = -world z).
        let pose = Iso3::from_rpy(Vec3::new(0.0, 0.0, 1.72), std::f64::consts::PI, 0.0, 0.0);
        let f = Frustum::new(pose, &Camera::default()).unwrap();
        assert!((f.direction().z + 1.0).abs() < 1e-12);
        let on_table = |x, y| Obb::on_table(Pose2::new(x, y, 0.0), 0.72, Vec3::new(0.1, 0.1, 0.2));
        assert!(f.contains_box(&on_table(0.0, 0.0)));
        // At the box top (0.8 m below the camera) half-widths are 0.49 m (x) and 0.37 m (y).
        assert!(f.contains_box(&on_table(0.40, 0.0)));
        assert!(!f.contains_box(&on_table(0.0, 0.40)));
        assert!(!f.contains_box(&on_table(1.0, 0.0)));
    }
}
