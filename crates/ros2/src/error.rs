//! What can go wrong between the actor and ROS 2.

use thiserror::Error;

/// A bridge error.
#[derive(Debug, Error)]
pub enum Ros2Error {
    /// A setting or name makes no sense.
    #[error("ROS 2 configuration: {0}")]
    Config(String),
    /// The middleware failed (a participant, endpoint or write).
    #[error("ROS 2: {0}")]
    Ros(String),
    /// Servers the robot must provide are not there.
    #[error("the robot's action servers did not appear within {waited_s} s: {}", missing.join(", "))]
    MissingServers {
        /// How long we waited.
        waited_s: f64,
        /// The servers not found.
        missing: Vec<String>,
    },
    /// The actor failed.
    #[error(transparent)]
    Actor(#[from] rae::ActorError),
}
