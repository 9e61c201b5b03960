//! UR5 forward kinematics (standard DH) and Mobipick's joint limits.
//!
//! DH parameters are those of `ur_kinematics/src/ur_kin.cpp`
//! (`ros-industrial/universal_robot`). The FK maps joint angles to the pose of
//! `tool0` in the UR controller's "base" frame, which is ROS `base_link`
//! rotated by 180 degrees about z: at all-zero joints the arm stretches
//! along the base frame's -x axis. `tool0`'s z axis is the flange normal.

use crate::error::GeometryError;
use crate::math::Iso3;
use serde::{Deserialize, Serialize};
use std::f64::consts::FRAC_PI_2;
use std::fmt;

/// Joint angles in radians, ordered shoulder_pan, shoulder_lift, elbow, wrist_1, wrist_2, wrist_3.
pub type Joints = [f64; 6];

/// DH `d1` (m): shoulder height above the arm base.
pub const D1: f64 = 0.089159;
/// DH `a2` (m): upper-arm length (negative in UR's convention).
pub const A2: f64 = -0.425;
/// DH `a3` (m): forearm length (negative in UR's convention).
pub const A3: f64 = -0.39225;
/// DH `d4` (m): wrist_1 lateral offset.
pub const D4: f64 = 0.10915;
/// DH `d5` (m): wrist_2 offset.
pub const D5: f64 = 0.09465;
/// DH `d6` (m): wrist_3 to flange (`tool0`).
pub const D6: f64 = 0.0823;

const D: [f64; 6] = [D1, 0.0, 0.0, D4, D5, D6];
const A: [f64; 6] = [0.0, A2, A3, 0.0, 0.0, 0.0];
const ALPHA: [f64; 6] = [FRAC_PI_2, 0.0, 0.0, FRAC_PI_2, -FRAC_PI_2, 0.0];

/// One of the six UR5 joints.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Joint {
    /// Rotation of the whole arm about the vertical axis ("pan").
    ShoulderPan,
    /// Elevation of the upper arm ("lift").
    ShoulderLift,
    /// Elbow.
    Elbow,
    /// First wrist joint (parallel to shoulder_lift and elbow).
    Wrist1,
    /// Second wrist joint.
    Wrist2,
    /// Third wrist joint (rotation about the flange normal).
    Wrist3,
}

impl Joint {
    /// All joints in chain order.
    pub const ALL: [Joint; 6] = [
        Joint::ShoulderPan,
        Joint::ShoulderLift,
        Joint::Elbow,
        Joint::Wrist1,
        Joint::Wrist2,
        Joint::Wrist3,
    ];

    /// The ROS joint name (without the `ur5_` prefix).
    pub fn name(self) -> &'static str {
        match self {
            Joint::ShoulderPan => "shoulder_pan_joint",
            Joint::ShoulderLift => "shoulder_lift_joint",
            Joint::Elbow => "elbow_joint",
            Joint::Wrist1 => "wrist_1_joint",
            Joint::Wrist2 => "wrist_2_joint",
            Joint::Wrist3 => "wrist_3_joint",
        }
    }

    /// Position of this joint in a [`Joints`] array.
    pub fn index(self) -> usize {
        self as usize
    }
}

impl fmt::Display for Joint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Pose of `tool0` in the UR base frame for the given joint angles (radians).
pub fn ur5_fk(q: &Joints) -> Iso3 {
    (0..6).fold(Iso3::IDENTITY, |t, i| t.compose(&Iso3::dh(q[i], D[i], A[i], ALPHA[i])))
}

/// The frames along the arm in the UR base frame: the base itself, then
/// the frame after each joint (the last is `tool0`): where to draw links.
pub fn ur5_link_frames(q: &Joints) -> [Iso3; 7] {
    let mut out = [Iso3::IDENTITY; 7];
    for i in 0..6 {
        out[i + 1] = out[i].compose(&Iso3::dh(q[i], D[i], A[i], ALPHA[i]));
    }
    out
}

/// Converts degrees to radians for all six joints.
pub fn joints_from_deg(deg: [f64; 6]) -> Joints {
    deg.map(f64::to_radians)
}

/// Lower and upper limits (radians) for each joint.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct JointLimits {
    /// Lower limits, in [`Joint::ALL`] order.
    pub lower: Joints,
    /// Upper limits, in [`Joint::ALL`] order.
    pub upper: Joints,
}

impl Default for JointLimits {
    fn default() -> Self {
        JointLimits::mobipick()
    }
}

impl JointLimits {
    /// Mobipick's limits (`DFKI-NI/mobipick`, `config/joint_limits.yaml`):
    /// pan +-180, lift -180..42.4, elbow 0..167.88, wrist_1 -180..0,
    /// wrist_2 +-180, wrist_3 30..275 degrees.
    pub fn mobipick() -> JointLimits {
        JointLimits {
            lower: joints_from_deg([-180.0, -180.0, 0.0, -180.0, -180.0, 30.0]),
            upper: joints_from_deg([180.0, 42.4, 167.88, 0.0, 180.0, 275.0]),
        }
    }

    /// Checks that the limits themselves are finite and ordered.
    pub fn validate(&self) -> Result<(), GeometryError> {
        for j in Joint::ALL {
            let (lo, hi) = (self.lower[j.index()], self.upper[j.index()]);
            if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                return Err(GeometryError::InvalidLimits { joint: j });
            }
        }
        Ok(())
    }

    /// Checks every joint value, naming the first joint that is not finite or out of range.
    pub fn check(&self, q: &Joints) -> Result<(), GeometryError> {
        self.validate()?;
        for j in Joint::ALL {
            let (v, lo, hi) = (q[j.index()], self.lower[j.index()], self.upper[j.index()]);
            if !v.is_finite() {
                return Err(GeometryError::JointNotFinite { joint: j });
            }
            // A small tolerance so degree-valued settings converted to radians
            // exactly at a limit are accepted.
            let eps = 1e-9;
            if v < lo - eps || v > hi + eps {
                return Err(GeometryError::JointOutOfRange {
                    joint: j,
                    value_deg: v.to_degrees(),
                    lower_deg: lo.to_degrees(),
                    upper_deg: hi.to_degrees(),
                });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::tests::{close, Lcg};
    use crate::math::Vec3;

    #[test]
    fn link_frames_end_at_tool0() {
        let q = [0.3, -1.2, 0.8, -0.5, 1.1, 0.2];
        let f = ur5_link_frames(&q);
        assert!(close(f[0].translation(), Vec3::ZERO, 1e-12));
        assert!(close(f[6].translation(), ur5_fk(&q).translation(), 1e-12));
        // The shoulder sits d1 above the base whatever the joints.
        assert!(close(f[1].translation(), Vec3::new(0.0, 0.0, D1), 1e-12));
    }

    #[test]
    fn fk_all_zero_by_hand() {
        // Standard DH at q = 0: the links a2, a3 lie along base x, d4 and d6
        // along -y, d1 up and d5 down: (a2 + a3, -(d4 + d6), d1 - d5).
        let t = ur5_fk(&[0.0; 6]);
        let p = t.translation();
        assert!(close(p, Vec3::new(-0.81725, -0.19145, -0.005491), 1e-9), "{p:?}");
        assert!(close(p, Vec3::new(A2 + A3, -(D4 + D6), D1 - D5), 1e-12));
        // tool0 axes at zero: x = base x, y = base z, z = -base y.
        assert!(close(t.axis(0), Vec3::X, 1e-12));
        assert!(close(t.axis(1), Vec3::Z, 1e-12));
        assert!(close(t.axis(2), -Vec3::Y, 1e-12));
    }

    #[test]
    fn fk_pan_90_rotates_about_z() {
        // Pan is a rotation about the base z axis: (x, y) -> (-y, x).
        let p = ur5_fk(&joints_from_deg([90.0, 0.0, 0.0, 0.0, 0.0, 0.0])).translation();
        assert!(close(p, Vec3::new(0.19145, -0.81725, -0.005491), 1e-9), "{p:?}");
        let mut g = Lcg::new(11);
        for _ in 0..200 {
            let mut q: Joints = [0.0; 6];
            for v in q.iter_mut().skip(1) {
                *v = g.range(-3.0, 3.0);
            }
            let base = ur5_fk(&q).translation();
            q[0] = g.range(-3.0, 3.0);
            let panned = ur5_fk(&q).translation();
            assert!(close(panned, Iso3::rot_z(q[0]).apply(base), 1e-9));
        }
    }

    #[test]
    fn fk_lift_minus_90_points_arm_up() {
        // Lift -90: the upper arm and forearm (a2 + a3 < 0 along x2 = -z0) point
        // straight up: the wrist centre sits at d1 + 0.81725 above the base.
        // Wrist_1 frame then has z4 = -x0, so d5 goes along -x, while d4 and d6
        // still go along -y: tool0 = (-d5, -(d4 + d6), d1 - a2 - a3).
        let t = ur5_fk(&joints_from_deg([0.0, -90.0, 0.0, 0.0, 0.0, 0.0]));
        let p = t.translation();
        assert!(close(p, Vec3::new(-0.09465, -0.19145, 0.906409), 1e-9), "{p:?}");
        // The flange still faces -y.
        assert!(close(t.axis(2), -Vec3::Y, 1e-12));
    }

    #[test]
    fn fk_elbow_90_folds_forearm_forward() {
        // Lift -90 and elbow +90: upper arm up, forearm horizontal. The elbow sits
        // at (0, 0, d1 - a2); x3 = +x0, so the forearm adds a3 = -0.39225 along x
        // (forwards in the UR base frame). Then z4 = -z0: d5 goes down, and d4, d6
        // go along -y as at zero.
        let p = ur5_fk(&joints_from_deg([0.0, -90.0, 90.0, 0.0, 0.0, 0.0])).translation();
        let expect = Vec3::new(A3, -(D4 + D6), D1 - A2 - D5);
        assert!(close(p, expect, 1e-9), "{p:?} vs {expect:?}");
    }

    #[test]
    fn joint_limits_accept_and_name_offenders() {
        let l = JointLimits::mobipick();
        assert!(l.validate().is_ok());
        let ok = joints_from_deg([0.0, -90.0, 90.0, -90.0, -90.0, 90.0]);
        assert!(l.check(&ok).is_ok());
        // Exactly at the limits is fine.
        assert!(l.check(&joints_from_deg([180.0, 42.4, 167.88, 0.0, -180.0, 30.0])).is_ok());

        let mut bad = ok;
        bad[2] = (-5.0f64).to_radians();
        match l.check(&bad) {
            Err(GeometryError::JointOutOfRange { joint, value_deg, lower_deg, upper_deg }) => {
                assert_eq!(joint, Joint::Elbow);
                assert!((value_deg + 5.0).abs() < 1e-9);
                assert!(lower_deg.abs() < 1e-9 && (upper_deg - 167.88).abs() < 1e-9);
            }
            other => panic!("unexpected {other:?}"),
        }
        let mut bad = ok;
        bad[5] = 0.0;
        let e = l.check(&bad).unwrap_err();
        assert!(matches!(e, GeometryError::JointOutOfRange { joint: Joint::Wrist3, .. }));
        assert!(e.to_string().contains("wrist_3_joint"), "{e}");
        let mut bad = ok;
        bad[1] = 50f64.to_radians();
        assert!(matches!(
            l.check(&bad),
            Err(GeometryError::JointOutOfRange { joint: Joint::ShoulderLift, .. })
        ));
        let mut bad = ok;
        bad[3] = f64::NAN;
        assert_eq!(l.check(&bad), Err(GeometryError::JointNotFinite { joint: Joint::Wrist1 }));

        let mut broken = l;
        broken.lower[4] = 4.0;
        assert_eq!(broken.check(&ok), Err(GeometryError::InvalidLimits { joint: Joint::Wrist2 }));
    }
}
