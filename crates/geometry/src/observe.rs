//! Observation poses and the bundled robot geometry.
//!
//! The paper's `perceive_method(r, o, pan, lift)` lets the planner choose two
//! arm joints "while the remaining joints are fixed to position the camera
//! toward the center of the tables". Pan is `shoulder_pan_joint`. The paper's
//! params line names the lift range "ELBOW LIFT JOINT"; this crate takes lift
//! to be `shoulder_lift_joint`, which raises and lowers the whole arm (and so
//! sweeps the view along the table's depth) without changing its shape.

use crate::camera::{Camera, Frustum};
use crate::error::GeometryError;
use crate::math::{Iso3, Pose2};
use crate::mount::{camera_pose, CameraMount, Mount};
use crate::obb::Obb;
use crate::ur5::{joints_from_deg, JointLimits, Joints};
use serde::{Deserialize, Serialize};

/// Default pan (deg): straight ahead over the robot's front.
pub const DEFAULT_PAN: f64 = 0.0;
/// Default lift (deg): upper arm 5 deg forward of vertical. With
/// [`ObservationPosture::MOBIPICK`] and the robot 0.6-0.8 m from the edge of a
/// 0.72 m high table, facing it, the camera is about 0.68 m above the table top,
/// roughly above its near edge (0.63 m ahead of the base), looking 59 deg down at
/// the table centre: objects there are in view, objects near the far corners are not.
pub const DEFAULT_LIFT: f64 = -85.0;
/// Pan values (deg) the planner chooses from: each 15 deg step swings the view
/// about 0.25 m across the table, so +-30 deg reaches the corners of a 1.2 m wide table.
pub const PAN_SET: [f64; 5] = [-30.0, -15.0, 0.0, 15.0, 30.0];
/// Lift values (deg) the planner chooses from. Lift turns the whole arm about the
/// shoulder, so the camera pitch changes with it: -95 looks 49 deg down at the far
/// half of the table, -85 at its centre, -75 looks 69 deg down at the near half.
/// With [`PAN_SET`] they cover every object standing at least 10 cm inside the
/// edges of a 0.8 x 1.2 m table 0.7-0.8 m in front of the robot (from 0.6-0.65 m
/// the KLT box right at the near edge is missed).
pub const LIFT_SET: [f64; 3] = [-95.0, -85.0, -75.0];

/// Joint angles (deg) of the wide-angle exploration scan: the arm nearly
/// stretched upwards (lift -110, elbow 30) holds the camera about 2.05 m above the
/// floor looking 40 deg down, so a whole 0.8 x 1.2 m table is in view when its near
/// edge is 1.0-2.2 m ahead. wrist_2 -95 and wrist_3 180 as in
/// [`ObservationPosture::MOBIPICK`] keep the image's long side across the table.
pub const SCAN_JOINTS_DEG: [f64; 6] = [0.0, -110.0, 30.0, -60.0, -95.0, 180.0];

/// A member of the observation family: the two joints the planner chooses (deg).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ArmPose {
    /// shoulder_pan_joint (deg).
    pub pan_deg: f64,
    /// shoulder_lift_joint (deg).
    pub lift_deg: f64,
}

impl Default for ArmPose {
    fn default() -> Self {
        ArmPose::DEFAULT
    }
}

impl ArmPose {
    /// [`DEFAULT_PAN`], [`DEFAULT_LIFT`].
    pub const DEFAULT: ArmPose = ArmPose { pan_deg: DEFAULT_PAN, lift_deg: DEFAULT_LIFT };

    /// Builds a pose from pan and lift in degrees.
    pub const fn new(pan_deg: f64, lift_deg: f64) -> ArmPose {
        ArmPose { pan_deg, lift_deg }
    }

    /// Every combination of [`PAN_SET`] x [`LIFT_SET`], pan-major.
    pub fn candidates() -> Vec<ArmPose> {
        PAN_SET.iter().flat_map(|&p| LIFT_SET.iter().map(move |&l| ArmPose::new(p, l))).collect()
    }
}

/// The fixed joints (deg) of the observation family.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ObservationPosture {
    /// elbow_joint (deg).
    pub elbow_deg: f64,
    /// wrist_1_joint (deg).
    pub wrist_1_deg: f64,
    /// wrist_2_joint (deg).
    pub wrist_2_deg: f64,
    /// wrist_3_joint (deg).
    pub wrist_3_deg: f64,
}

impl Default for ObservationPosture {
    fn default() -> Self {
        ObservationPosture::MOBIPICK
    }
}

impl ObservationPosture {
    /// The default fixed joints, chosen so that the default pose centres the
    /// table in the image (see [`DEFAULT_LIFT`]): elbow 120 folds the forearm 35 deg
    /// below horizontal in front of the robot; wrist_1 -155 (with wrist_2 near -90)
    /// turns the flange, and so the camera, 59 deg down (Mobipick's wrist_1 limit
    /// -180..0 rules out the unflipped wrist for such downward views); wrist_2 -95
    /// rather than -90 cancels the camera's 11 cm leftward offset so the optical
    /// axis meets the robot's centre line near the table centre; wrist_3 180 puts
    /// the image's 62.8 deg side across the table.
    pub const MOBIPICK: ObservationPosture = ObservationPosture {
        elbow_deg: 120.0,
        wrist_1_deg: -155.0,
        wrist_2_deg: -95.0,
        wrist_3_deg: 180.0,
    };

    /// The full joint vector (rad) for a pan/lift choice.
    pub fn joints(&self, pose: ArmPose) -> Joints {
        joints_from_deg([
            pose.pan_deg,
            pose.lift_deg,
            self.elbow_deg,
            self.wrist_1_deg,
            self.wrist_2_deg,
            self.wrist_3_deg,
        ])
    }
}

/// Everything needed to place the camera in the world: mounts, camera, limits
/// and the observation posture.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RobotGeometry {
    /// Arm base on the mobile base.
    pub mount: Mount,
    /// Camera on `tool0`.
    pub camera_mount: CameraMount,
    /// Camera intrinsics.
    pub camera: Camera,
    /// Arm joint limits.
    pub limits: JointLimits,
    /// Fixed joints of the observation family.
    pub posture: ObservationPosture,
}

impl RobotGeometry {
    /// Mobipick defaults for every part.
    pub fn mobipick() -> RobotGeometry {
        RobotGeometry::default()
    }

    /// Checks every setting (finite mounts, valid camera, ordered limits).
    pub fn validate(&self) -> Result<(), GeometryError> {
        self.mount.validate()?;
        self.camera_mount.validate()?;
        self.camera.validate()?;
        self.limits.validate()
    }

    /// Joint vector (rad) of an observation pose.
    pub fn observation_joints(&self, pose: ArmPose) -> Joints {
        self.posture.joints(pose)
    }

    /// Joint vector (rad) of the exploration scan posture.
    pub fn scan_joints(&self) -> Joints {
        joints_from_deg(SCAN_JOINTS_DEG)
    }

    /// World pose of the camera optical frame; errors on bad settings, a
    /// non-finite base pose or joints outside the limits.
    pub fn camera_pose(&self, base: Pose2, joints: &Joints) -> Result<Iso3, GeometryError> {
        self.validate()?;
        if !base.is_finite() {
            return Err(GeometryError::NotFinite { what: "base pose" });
        }
        self.limits.check(joints)?;
        Ok(camera_pose(base, &self.mount, &self.camera_mount, joints))
    }

    /// The camera frustum in the world (checked like [`RobotGeometry::camera_pose`]).
    pub fn frustum(&self, base: Pose2, joints: &Joints) -> Result<Frustum, GeometryError> {
        Frustum::new(self.camera_pose(base, joints)?, &self.camera)
    }

    /// The candidate observation poses ([`ArmPose::candidates`]) from which `obb` is fully visible.
    pub fn poses_seeing(&self, base: Pose2, obb: &Obb) -> Result<Vec<ArmPose>, GeometryError> {
        obb.validate()?;
        let mut out = Vec::new();
        for pose in ArmPose::candidates() {
            if self.frustum(base, &self.observation_joints(pose))?.contains_box(obb) {
                out.push(pose);
            }
        }
        Ok(out)
    }

    /// For each box, whether it is fully inside the frustum.
    pub fn visible(
        &self,
        base: Pose2,
        joints: &Joints,
        boxes: &[Obb],
    ) -> Result<Vec<bool>, GeometryError> {
        let f = self.frustum(base, joints)?;
        boxes.iter().map(|b| b.validate().map(|()| f.contains_box(b))).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec3;
    use crate::obb::sizes;
    use crate::ur5::Joint;
    use std::f64::consts::FRAC_PI_4;

    /// Table top height (m) used in these scenarios.
    const TABLE_Z: f64 = 0.72;
    /// Table top: 0.8 m deep (along x) and 1.2 m wide.
    const DEPTH: f64 = 0.8;
    const HALF_WIDTH: f64 = 0.6;

    /// The robot at the origin facing +x; the table's near edge `edge` m ahead.
    /// Returns the table centre (x).
    fn centre_x(edge: f64) -> f64 {
        edge + DEPTH / 2.0
    }

    fn on_table(x: f64, y: f64, yaw: f64, size: Vec3) -> Obb {
        Obb::on_table(Pose2::new(x, y, yaw), TABLE_Z, size)
    }

    /// Every known object at (x, y) with yaw 0, 45 and 90 deg.
    fn all_objects_at(x: f64, y: f64) -> Vec<Obb> {
        sizes::ALL
            .iter()
            .flat_map(|&(_, s)| [0.0, FRAC_PI_4, 2.0 * FRAC_PI_4].map(|yaw| on_table(x, y, yaw, s)))
            .collect()
    }

    fn default_frustum(r: &RobotGeometry) -> Frustum {
        r.frustum(Pose2::default(), &r.observation_joints(ArmPose::DEFAULT)).unwrap()
    }

    #[test]
    fn all_poses_are_within_joint_limits() {
        let r = RobotGeometry::mobipick();
        assert!(r.validate().is_ok());
        assert_eq!(ArmPose::candidates().len(), PAN_SET.len() * LIFT_SET.len());
        assert!(PAN_SET.contains(&DEFAULT_PAN) && LIFT_SET.contains(&DEFAULT_LIFT));
        for p in ArmPose::candidates() {
            assert!(r.limits.check(&r.observation_joints(p)).is_ok(), "{p:?}");
        }
        assert!(r.limits.check(&r.scan_joints()).is_ok());
    }

    #[test]
    fn default_pose_looks_down_at_table_centre_from_above_and_behind() {
        let r = RobotGeometry::mobipick();
        let f = default_frustum(&r);
        let (c, d) = (f.apex(), f.direction());
        assert!(c.x < 0.7, "camera short of the near edge at the nominal stand-off: {c:?}");
        assert!(c.z - TABLE_Z > 0.6 && c.z - TABLE_Z < 0.75, "{c:?}");
        let pitch = (-d.z).asin().to_degrees();
        assert!((55.0..62.0).contains(&pitch), "{pitch}");
        // Where the optical axis meets the table plane: near the centre for a 0.7 m stand-off.
        let hit = c + d.scale((TABLE_Z - c.z) / d.z);
        assert!((hit.x - centre_x(0.7)).abs() < 0.1 && hit.y.abs() < 0.05, "{hit:?}");
        // Image x (the 62.8 deg side) runs across the table.
        assert!(f.pose().axis(0).y.abs() > 0.99);
    }

    #[test]
    fn lift_sweeps_the_view_along_the_table() {
        let r = RobotGeometry::mobipick();
        let hit_x = |lift: f64| {
            let f = r.frustum(Pose2::default(), &r.observation_joints(ArmPose::new(0.0, lift)));
            let f = f.unwrap();
            let (c, d) = (f.apex(), f.direction());
            (c + d.scale((TABLE_Z - c.z) / d.z)).x
        };
        let xs: Vec<f64> = LIFT_SET.iter().map(|&l| hit_x(l)).collect();
        // Lift -95 looks farthest, -75 nearest.
        assert!(xs[0] > xs[1] && xs[1] > xs[2], "{xs:?}");
        assert!(xs[0] > 1.2 && xs[2] < 0.9, "{xs:?}");
    }

    #[test]
    fn default_sees_centre_but_not_far_corners_which_other_poses_see() {
        let r = RobotGeometry::mobipick();
        let base = Pose2::default();
        let q = r.observation_joints(ArmPose::DEFAULT);
        for edge in [0.6, 0.7, 0.8] {
            let cx = centre_x(edge);
            let centred = all_objects_at(cx, 0.0);
            assert!(r.visible(base, &q, &centred).unwrap().iter().all(|&v| v), "edge {edge}");
            // Nothing centred 5 cm in from a far corner is fully in view.
            for y in [HALF_WIDTH - 0.05, -(HALF_WIDTH - 0.05)] {
                let far = all_objects_at(edge + DEPTH - 0.05, y);
                assert!(r.visible(base, &q, &far).unwrap().iter().all(|&v| !v), "edge {edge}");
            }
            // A cracker box 10 cm in from each far corner: not seen by default, but by others.
            for y in [HALF_WIDTH - 0.1, -(HALF_WIDTH - 0.1)] {
                let corner = on_table(edge + DEPTH - 0.1, y, 0.0, sizes::CRACKER_BOX);
                assert_eq!(
                    r.visible(base, &q, &[corner]).unwrap(),
                    vec![false],
                    "edge {edge} y {y}"
                );
                let seeing = r.poses_seeing(base, &corner).unwrap();
                assert!(!seeing.is_empty(), "edge {edge} y {y}");
                assert!(!seeing.contains(&ArmPose::DEFAULT));
                // Never by panning away from it.
                assert!(seeing.iter().all(|p| p.pan_deg * y >= 0.0), "{seeing:?}");
            }
        }
        // Concretely, at 0.7 m: pan +15 / lift -95 sees the far-left cracker box.
        let corner = on_table(1.4, 0.5, 0.0, sizes::CRACKER_BOX);
        let q = r.observation_joints(ArmPose::new(15.0, -95.0));
        assert_eq!(r.visible(base, &q, &[corner]).unwrap(), vec![true]);
    }

    #[test]
    fn pan_and_lift_sets_cover_the_table() {
        let r = RobotGeometry::mobipick();
        let base = Pose2::default();
        let frusta: Vec<Frustum> = ArmPose::candidates()
            .into_iter()
            .map(|p| r.frustum(base, &r.observation_joints(p)).unwrap())
            .collect();
        for edge in [0.7, 0.75, 0.8] {
            // Every object centred at least 10 cm inside the table edges is fully
            // visible from some candidate pose.
            for i in 0..=12 {
                for j in 0..=20 {
                    let x = edge + 0.1 + 0.05 * i as f64;
                    let y = -HALF_WIDTH + 0.1 + 0.05 * j as f64;
                    for b in all_objects_at(x, y) {
                        assert!(
                            frusta.iter().any(|f| f.contains_box(&b)),
                            "edge {edge}: {b:?} unseen"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn scan_pose_sees_a_whole_table_from_a_distance() {
        let r = RobotGeometry::mobipick();
        let f = r.frustum(Pose2::default(), &r.scan_joints()).unwrap();
        assert!(f.apex().z > 1.9, "camera held high: {:?}", f.apex());
        for edge in [1.0, 1.5, 2.0] {
            for i in 0..=6 {
                for j in 0..=10 {
                    let (x, y) = (edge + 0.1 + 0.1 * i as f64, -0.5 + 0.1 * j as f64);
                    for b in all_objects_at(x, y) {
                        assert!(f.contains_box(&b), "edge {edge}: {b:?}");
                    }
                }
            }
        }
        // From the observation stand-off the scan pose looks over the near half.
        let near = on_table(0.8, 0.0, 0.0, sizes::MUSTARD);
        assert!(!f.contains_box(&near));
    }

    #[test]
    fn base_pose_is_respected() {
        // The same scene rotated and shifted gives the same answers.
        let r = RobotGeometry::mobipick();
        let base = Pose2::new(3.0, -2.0, 2.0);
        let q = r.observation_joints(ArmPose::DEFAULT);
        let local = [
            on_table(1.1, 0.0, 0.2, sizes::POWER_DRILL),
            on_table(1.4, 0.5, 0.0, sizes::CRACKER_BOX),
        ];
        let world: Vec<Obb> = local
            .iter()
            .map(|b| {
                let p = base.compose(&Pose2::new(b.center.x, b.center.y, b.yaw));
                Obb::on_table(p, TABLE_Z, b.size)
            })
            .collect();
        let fw = r.frustum(base, &q).unwrap();
        let fl = r.frustum(Pose2::default(), &q).unwrap();
        eprintln!(
            "{:?} {:?}",
            world.iter().map(|b| fw.vertices_inside(b)).collect::<Vec<_>>(),
            local.iter().map(|b| fl.vertices_inside(b)).collect::<Vec<_>>()
        );
        eprintln!("{:?} {:?}", fw.apex(), base.to_iso3(0.0).apply(fl.apex()));
        assert_eq!(r.visible(base, &q, &world).unwrap(), vec![true, false]);
        assert_eq!(r.visible(Pose2::default(), &q, &local).unwrap(), vec![true, false]);
    }

    #[test]
    fn bad_inputs_are_errors_not_panics() {
        let r = RobotGeometry::mobipick();
        let base = Pose2::default();
        let b = [on_table(1.1, 0.0, 0.0, sizes::RELAY)];
        let mut q = r.observation_joints(ArmPose::DEFAULT);
        q[0] = 200f64.to_radians();
        assert!(matches!(
            r.visible(base, &q, &b),
            Err(GeometryError::JointOutOfRange { joint: Joint::ShoulderPan, .. })
        ));
        let q = r.observation_joints(ArmPose::new(0.0, 60.0));
        assert!(matches!(
            r.camera_pose(base, &q),
            Err(GeometryError::JointOutOfRange { joint: Joint::ShoulderLift, .. })
        ));
        let q = r.observation_joints(ArmPose::DEFAULT);
        let nan_base = Pose2::new(f64::NAN, 0.0, 0.0);
        assert_eq!(
            r.visible(nan_base, &q, &b),
            Err(GeometryError::NotFinite { what: "base pose" })
        );
        let bad_cam = RobotGeometry { camera: Camera { near: -1.0, ..Camera::default() }, ..r };
        assert!(matches!(bad_cam.visible(base, &q, &b), Err(GeometryError::ClipRange { .. })));
        let bad_box = Obb::new(Vec3::new(1.0, f64::INFINITY, 0.8), 0.0, sizes::RELAY);
        assert!(r.visible(base, &q, &[bad_box]).is_err());
        assert!(r.poses_seeing(base, &bad_box).is_err());
        let bad_mount = RobotGeometry { mount: Mount { yaw: f64::NAN, ..Mount::MOBIPICK }, ..r };
        assert!(bad_mount.frustum(base, &q).is_err());
    }
}
