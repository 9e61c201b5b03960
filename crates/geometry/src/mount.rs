//! Where the arm sits on the mobile base ([`Mount`]), where the camera sits on
//! the flange ([`CameraMount`]), and the resulting world pose of the camera.
//!
//! Frames: world (floor, z up) <- robot base (`base_footprint`, at [`Pose2`])
//! <- UR base frame (by [`Mount`]) <- `tool0` (by [`ur5_fk`]) <- camera optical
//! frame (by [`CameraMount`]).

use crate::error::GeometryError;
use crate::math::{Iso3, Pose2, Vec3};
use crate::ur5::{ur5_fk, Joints};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Pose of the UR base frame on the mobile base: offset (m) from `base_footprint`
/// (on the floor, between the drive wheels) and yaw (rad) about the vertical.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Mount {
    /// Forward offset (m).
    pub x: f64,
    /// Leftward offset (m).
    pub y: f64,
    /// Height of the arm base above the floor (m).
    pub z: f64,
    /// Yaw of the UR base frame relative to the robot's heading (rad).
    pub yaw: f64,
}

impl Default for Mount {
    fn default() -> Self {
        Mount::MOBIPICK
    }
}

impl Mount {
    /// Mobipick (UR5 on a MiR100 with the v2 middle part), summed from the
    /// `DFKI-NI/mobipick` URDF: MiR100 surface at x 0.0376, z 0.352, structure
    /// 0.098 + 0.44 + 0.2291, arm flange plate 0.0025, so the arm base is
    /// 1.12 m above the floor. Yaw is pi because the UR "base" frame used by the
    /// DH kinematics is `ur5_base_link` turned by 180 degrees: with shoulder_pan
    /// at 0 the arm reaches forward, over the robot's front.
    pub const MOBIPICK: Mount = Mount { x: 0.0376, y: 0.0, z: 1.1216, yaw: PI };

    /// The mount as a transform from the robot base frame to the UR base frame.
    pub fn to_iso3(&self) -> Iso3 {
        Pose2::new(self.x, self.y, self.yaw).to_iso3(self.z)
    }

    /// Checks all fields are finite.
    pub fn validate(&self) -> Result<(), GeometryError> {
        if [self.x, self.y, self.z, self.yaw].iter().all(|v| v.is_finite()) {
            Ok(())
        } else {
            Err(GeometryError::NotFinite { what: "arm mount" })
        }
    }
}

/// Pose of the camera's optical frame in `tool0`: offset (m) and URDF-style
/// roll/pitch/yaw (rad). With zero rotation the camera looks along `tool0`'s +z,
/// image x along `tool0` x.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CameraMount {
    /// Camera centre in `tool0` coordinates (m).
    pub offset: Vec3,
    /// Rotation about `tool0` x (rad).
    pub roll: f64,
    /// Rotation about `tool0` y (rad).
    pub pitch: f64,
    /// Rotation about `tool0` z (rad).
    pub yaw: f64,
}

impl Default for CameraMount {
    fn default() -> Self {
        CameraMount::MOBIPICK
    }
}

impl CameraMount {
    /// Mobipick's Astra on its sensor mount beside the gripper: the rgb optical
    /// centre is about 1.2 cm along x, 10 cm to the side (y) and 4.25 cm in front
    /// of the flange (FT-300 sensor, sensor mount and camera offsets in the
    /// `DFKI-NI/mobipick` URDF). The URDF also tilts the camera 30 deg towards the
    /// gripper axis; this default keeps it parallel to `tool0` z (set
    /// `roll: 30f64.to_radians()` to reproduce the tilt).
    pub const MOBIPICK: CameraMount =
        CameraMount { offset: Vec3::new(0.012, 0.10, 0.0425), roll: 0.0, pitch: 0.0, yaw: 0.0 };

    /// The mount as a transform from `tool0` to the camera optical frame.
    pub fn to_iso3(&self) -> Iso3 {
        Iso3::from_rpy(self.offset, self.roll, self.pitch, self.yaw)
    }

    /// Checks all fields are finite.
    pub fn validate(&self) -> Result<(), GeometryError> {
        if self.offset.is_finite()
            && [self.roll, self.pitch, self.yaw].iter().all(|v| v.is_finite())
        {
            Ok(())
        } else {
            Err(GeometryError::NotFinite { what: "camera mount" })
        }
    }
}

/// Pose of `tool0` in the world for a robot base at `base` with arm `joints`.
pub fn tool_pose(base: Pose2, mount: &Mount, joints: &Joints) -> Iso3 {
    base.to_iso3(0.0).compose(&mount.to_iso3()).compose(&ur5_fk(joints))
}

/// Pose of the camera optical frame in the world (no limit checks; see
/// [`crate::RobotGeometry::camera_pose`] for the checked version).
pub fn camera_pose(base: Pose2, mount: &Mount, camera: &CameraMount, joints: &Joints) -> Iso3 {
    tool_pose(base, mount, joints).compose(&camera.to_iso3())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::tests::close;
    use crate::ur5::{joints_from_deg, A2, A3, D1, D4, D5, D6};

    #[test]
    fn zero_joints_reach_forward() {
        // UR base turned by pi: all-zero arm stretches along the robot's +x.
        let p = tool_pose(Pose2::default(), &Mount::MOBIPICK, &[0.0; 6]).translation();
        let m = Mount::MOBIPICK;
        let expect = Vec3::new(m.x - (A2 + A3), D4 + D6, m.z + D1 - D5);
        assert!(close(p, expect, 1e-9), "{p:?}");
    }

    #[test]
    fn base_pose_moves_everything_rigidly() {
        let q = joints_from_deg([20.0, -70.0, 100.0, -120.0, -90.0, 90.0]);
        let (m, c) = (Mount::MOBIPICK, CameraMount::MOBIPICK);
        let here = camera_pose(Pose2::default(), &m, &c, &q);
        let base = Pose2::new(2.0, -1.0, 1.2);
        let there = camera_pose(base, &m, &c, &q);
        let expect = base.to_iso3(0.0).compose(&here);
        assert!(close(there.translation(), expect.translation(), 1e-9));
        assert!(close(there.axis(2), expect.axis(2), 1e-9));
    }

    #[test]
    fn identity_camera_mount_looks_along_tool_z() {
        let q = joints_from_deg([10.0, -60.0, 90.0, -100.0, -90.0, 45.0]);
        let m = Mount::MOBIPICK;
        let cm = CameraMount { offset: Vec3::new(0.0, 0.0, 0.1), roll: 0.0, pitch: 0.0, yaw: 0.0 };
        let tool = tool_pose(Pose2::default(), &m, &q);
        let cam = camera_pose(Pose2::default(), &m, &cm, &q);
        assert!(close(cam.axis(2), tool.axis(2), 1e-12));
        assert!(close(cam.translation(), tool.apply(Vec3::new(0.0, 0.0, 0.1)), 1e-12));
        assert!(Mount { z: f64::NAN, ..m }.validate().is_err());
        assert!(CameraMount { roll: f64::INFINITY, ..cm }.validate().is_err());
    }
}
