//! # geometry: robot geometry for the simulated Mobipick
//!
//! Planar poses ([`Pose2`]), rigid transforms ([`Iso3`], [`Vec3`]), UR5
//! forward kinematics ([`ur5_fk`]) with Mobipick's [`JointLimits`], where the
//! arm and the wrist camera are mounted ([`Mount`], [`CameraMount`]), the
//! camera's view volume ([`Camera`], [`Frustum`]), object bounding boxes
//! ([`Obb`], [`sizes`]) and the paper's observation-pose family
//! ([`ArmPose`]: pan and lift chosen by the planner, the other joints fixed),
//! bundled for convenience in [`RobotGeometry`] so a simulator can answer
//! "which of these boxes are fully inside the camera frustum from here?".
//!
//! It must not know about planning, acting, tasks or any domain types
//! (objects, tables, robots as symbols): it deals in metres, radians and
//! boxes only, and those crates depend on it, never the reverse.
//!
//! ```
//! use geometry::{sizes, ArmPose, Obb, Pose2, RobotGeometry};
//!
//! let robot = RobotGeometry::mobipick();
//! // Robot at the origin facing +x, a 0.72 m high table whose centre is 1.1 m ahead.
//! let base = Pose2::new(0.0, 0.0, 0.0);
//! let mustard = Obb::on_table(Pose2::new(1.1, 0.0, 0.3), 0.72, sizes::MUSTARD);
//! let q = robot.observation_joints(ArmPose::DEFAULT);
//! assert_eq!(robot.visible(base, &q, &[mustard]).unwrap(), vec![true]);
//! ```

mod camera;
mod error;
mod math;
mod mount;
mod obb;
mod observe;
mod trig;
mod ur5;

pub use camera::{Camera, Frustum, DEFAULT_D_MAX};
pub use error::GeometryError;
pub use math::{wrap_angle, Iso3, Pose2, Vec3};
pub use mount::{camera_pose, tool_pose, CameraMount, Mount};
pub use obb::{sizes, Obb};
pub use observe::{
    ArmPose, ObservationPosture, RobotGeometry, DEFAULT_LIFT, DEFAULT_PAN, LIFT_SET, PAN_SET,
    SCAN_JOINTS_DEG,
};
pub use trig::sin_cos;
pub use ur5::{
    joints_from_deg, ur5_fk, ur5_link_frames, Joint, JointLimits, Joints, A2, A3, D1, D4, D5, D6,
};
