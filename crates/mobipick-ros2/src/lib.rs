//! # mobipick-ros2: Mobipick over ROS 2
//!
//! This room binds the Mobipick domain to a ROS 2 robot through the generic
//! bridge (`rae-ros2`): the robot configuration ([`RobotConfig`], the
//! shipped `ros2/robot.toml`), the domain's [`MobipickBindings`] (drives as
//! Nav2 `NavigateToPose` goals, every other command as a
//! `rae_interfaces/Command` goal, results as the observations the
//! simulator reports), and the simulated Mobipick as a ROS 2 node
//! ([`serve_robot`]) for trials without hardware.
//!
//! [`contract`] generates the JSON forms on the robot contract page
//! (`docs/robot-contract.md`) from the types.
//!
//! The `mobipick` crate itself knows nothing of ROS: what its commands are
//! on a robot lives here.

pub mod bindings;
pub mod config;
pub mod contract;
pub mod decode;
pub mod robot_sim;
pub mod summary;

pub use bindings::MobipickBindings;
pub use config::{
    ConfigError, PlaceSetting, ResolvedConfig, ResolvedServer, RobotConfig, ServerSetting, Timeout,
};
pub use decode::{GoalDecoder, Undecodable};
pub use robot_sim::{serve_robot, Error, RobotSimOptions, RobotSimSummary};
