//! The robot's side of the bindings: a goal that arrived at one of the
//! simulated robot's servers, back to the Mobipick command it stands for.
//! Kept apart from the ROS node so that the round trip command → goal →
//! command is testable without ROS.

use crate::bindings::planar;
use crate::config::{command_name, ResolvedConfig};
use mobipick::{Command, Mobipick, Place};
use opmodel::Domain;
use rae_ros2::msgs::{CommandGoal, NavigateToPoseGoal};
use rae_ros2::names;
use thiserror::Error;

/// How far (m) a drive goal may be from a place's pose and still mean it.
pub const PLACE_TOLERANCE_M: f64 = 0.05;
/// How far (rad) a drive goal's heading may be from a place's and still mean it.
pub const PLACE_TOLERANCE_RAD: f64 = 0.05;

/// A goal the robot cannot take (it is rejected), and why.
#[derive(Debug, Error, PartialEq)]
#[error("{0}")]
pub struct Undecodable(pub String);

/// Turns goals back into commands, for one scenario's domain and configuration.
pub struct GoalDecoder<'a> {
    /// The domain (its layout and checks).
    pub domain: &'a Mobipick,
    /// The configuration the actor's bindings use.
    pub config: &'a ResolvedConfig,
}

/// `a - b` wrapped into [-π, π].
fn angle_between(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(std::f64::consts::TAU);
    if d > std::f64::consts::PI {
        std::f64::consts::TAU - d
    } else {
        d
    }
}

impl GoalDecoder<'_> {
    /// The command of a `Command` goal that arrived at `server`: its name
    /// must be one the configuration sends there, its arguments must fit,
    /// and the command must pass the domain's checks.
    pub fn command(&self, server: &str, goal: &CommandGoal) -> Result<Command, Undecodable> {
        let command: Command = names::join("command", &goal.name, &goal.args_json)
            .map_err(|e| Undecodable(e.to_string()))?;
        let name = command_name(&command);
        let here = self.config.server_of(&command);
        if here.name != server || here.kind != rae_ros2::ServerKind::Command {
            return Err(Undecodable(format!(
                "command `{name}` does not go to {server} (it goes to the {:?} server {})",
                here.kind, here.name
            )));
        }
        self.checked(command)
    }

    /// The drive a `NavigateToPose` goal stands for: to the place whose
    /// configured pose is nearest, within [`PLACE_TOLERANCE_M`] and
    /// [`PLACE_TOLERANCE_RAD`]; `from` is where the robot is now.
    pub fn navigate(&self, goal: &NavigateToPoseGoal, from: Place) -> Result<Command, Undecodable> {
        let frame = &goal.pose.header.frame_id;
        let want = &self.config.config.frame;
        if frame != want {
            return Err(Undecodable(format!("the goal pose is in frame `{frame}`, not `{want}`")));
        }
        let p = planar(&goal.pose);
        if !(p.x.is_finite() && p.y.is_finite() && p.theta.is_finite()) {
            return Err(Undecodable(format!(
                "the goal pose ({}, {}, {}) is not finite",
                p.x, p.y, p.theta
            )));
        }
        let nearest = self
            .config
            .places
            .iter()
            .map(|(place, pose)| (*place, pose.distance(&p), angle_between(pose.theta, p.theta)))
            .min_by(|a, b| a.1.total_cmp(&b.1).then(a.2.total_cmp(&b.2)));
        let Some((place, d, a)) = nearest else {
            return Err(Undecodable("the layout has no places".into()));
        };
        if d > PLACE_TOLERANCE_M || a > PLACE_TOLERANCE_RAD {
            return Err(Undecodable(format!(
                "the goal pose ({:.3}, {:.3}, yaw {:.3}) is no place of the layout: the nearest, \
                 {place:?}, is {d:.3} m and {a:.3} rad away (tolerance {PLACE_TOLERANCE_M} m, \
                 {PLACE_TOLERANCE_RAD} rad)",
                p.x, p.y, p.theta
            )));
        }
        self.checked(Command::Move(self.domain.robot, from, place))
    }

    fn checked(&self, command: Command) -> Result<Command, Undecodable> {
        self.domain
            .check_command(&command)
            .map_err(|e| Undecodable(format!("{command:?} does not fit the scenario: {e}")))?;
        Ok(command)
    }
}

#[cfg(test)]
mod tests {
    use super::angle_between;

    #[test]
    fn angles_wrap() {
        let pi = std::f64::consts::PI;
        assert!(angle_between(pi - 0.01, -pi + 0.01) < 0.021);
        assert!((angle_between(0.0, pi) - pi).abs() < 1e-12);
        assert!(angle_between(0.3, 0.3 + 4.0 * pi) < 1e-9);
    }
}
