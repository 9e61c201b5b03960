//! # mobipick-foxglove: the lab in Foxglove
//!
//! This room is for watching a Mobipick run in Foxglove (or any viewer of
//! its well-known schemas): the lab as a `foxglove.SceneUpdate` (tables,
//! the target table, objects at their true poses and at their believed
//! place with the belief's probability as opacity, the box, the base, the
//! arm's links from the forward kinematics, the camera frustum of the
//! latest perceptions coloured by whether what they looked for was in
//! view), the robot's frames as `foxglove.FrameTransforms`, the actor's
//! events and failures as `foxglove.Log`, and the utility so far as a
//! plottable JSON number. The messages are the SDK's (`foxglove` crate),
//! encoded as it encodes them (protobuf).
//!
//! The same [`Feed`] serves two ways: [`LineFeed`] turns a run's log lines
//! into messages for the MCAP export (written between the lines by
//! runlog's writer, [`raw_channels`]), and [`LiveServer`] sends them over
//! the Foxglove WebSocket protocol while the run happens, paced on the
//! wall clock. [`render`] draws a decoded scene in perspective, so the
//! picture in the README can be made without Foxglove.
//!
//! It must not know how runs are made or driven (the actor, the planner,
//! the command line): it is told what happened. The truth it shows comes
//! from the simulator through [`Truth`]; a real robot has none, and then
//! only the belief is drawn.

mod export;
mod feed;
mod live;
mod prim;
pub mod render;
mod scene;
mod truth;
mod watch;

pub use export::{raw_channels, save_mcap, write_line, write_line_with, LineFeed};
pub use feed::{Feed, Level, Message, Topic};
pub use foxglove;
pub use live::{LiveServer, LiveSettings, LINGER};
pub use prim::stamp;
pub use scene::{LabScene, Look, LOOKS_SHOWN, WORLD_FRAME};
pub use truth::{Truth, TruthLog};
pub use watch::ReportFeed;

/// What can go wrong making or serving the view.
#[derive(Debug, thiserror::Error)]
pub enum ViewError {
    /// A log line's payload is not what a Mobipick log holds.
    #[error("log line {seq}: its {what} is not a Mobipick {what}: {cause}")]
    Payload {
        /// The line's number.
        seq: u64,
        /// Which payload.
        what: &'static str,
        /// Why it does not decode.
        cause: serde_json::Error,
    },
    /// Writing the MCAP file failed.
    #[error(transparent)]
    Log(#[from] runlog::LogError),
    /// The live server could not start.
    #[error("the Foxglove server: {0}")]
    Server(String),
    /// A setting is out of range.
    #[error("{0}")]
    Setting(String),
    /// A recorded scene cannot be read or drawn.
    #[error("the scene: {0}")]
    Scene(String),
}
