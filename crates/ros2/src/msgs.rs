//! The wire types: `rae_interfaces` (ros2/rae_interfaces), the
//! `geometry_msgs`/`builtin_interfaces` pieces they use, and Nav2's
//! `NavigateToPose`. Plain serde structs whose fields follow the `.msg` /
//! `.action` files in order (CDR encodes by position); the layout test
//! (tests/layouts.rs) compares both sides.

use ros2_client::Message;
use serde::{Deserialize, Serialize};

/// `builtin_interfaces/Time`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Time {
    /// Seconds.
    pub sec: i32,
    /// Nanoseconds within the second.
    pub nanosec: u32,
}
impl Message for Time {}

/// `builtin_interfaces/Duration`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Duration {
    /// Seconds.
    pub sec: i32,
    /// Nanoseconds within the second.
    pub nanosec: u32,
}

impl Time {
    /// A time from seconds (clamped to the message's range).
    pub fn from_secs(s: f64) -> Time {
        let s = if s.is_finite() { s.clamp(0.0, i32::MAX as f64) } else { 0.0 };
        let sec = s.floor();
        Time { sec: sec as i32, nanosec: (((s - sec) * 1e9) as u32).min(999_999_999) }
    }
    /// The time in seconds.
    pub fn secs(&self) -> f64 {
        self.sec as f64 + self.nanosec as f64 * 1e-9
    }
}

impl Duration {
    /// A duration from seconds (clamped to the message's range).
    pub fn from_secs(s: f64) -> Duration {
        let t = Time::from_secs(s);
        Duration { sec: t.sec, nanosec: t.nanosec }
    }
}

/// `std_msgs/Header`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Header {
    /// When.
    pub stamp: Time,
    /// The frame the data is in.
    pub frame_id: String,
}

/// `geometry_msgs/Point`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Point {
    /// x, m.
    pub x: f64,
    /// y, m.
    pub y: f64,
    /// z, m.
    pub z: f64,
}

/// `geometry_msgs/Quaternion`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Quaternion {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
    /// w.
    pub w: f64,
}

impl Default for Quaternion {
    fn default() -> Self {
        Quaternion { x: 0.0, y: 0.0, z: 0.0, w: 1.0 }
    }
}

/// `geometry_msgs/Pose`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// Position.
    pub position: Point,
    /// Orientation.
    pub orientation: Quaternion,
}

/// `geometry_msgs/PoseStamped`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PoseStamped {
    /// Frame and time.
    pub header: Header,
    /// The pose.
    pub pose: Pose,
}

impl PoseStamped {
    /// A planar pose (x, y, heading in radians) in `frame`.
    pub fn planar(frame: &str, x: f64, y: f64, yaw: f64) -> PoseStamped {
        let (s, c) = (yaw / 2.0).sin_cos();
        PoseStamped {
            header: Header { stamp: Time::default(), frame_id: frame.to_string() },
            pose: Pose {
                position: Point { x, y, z: 0.0 },
                orientation: Quaternion { x: 0.0, y: 0.0, z: s, w: c },
            },
        }
    }

    /// The heading (rotation about z), radians.
    pub fn yaw(&self) -> f64 {
        let q = self.pose.orientation;
        (2.0 * (q.w * q.z + q.x * q.y)).atan2(1.0 - 2.0 * (q.y * q.y + q.z * q.z))
    }
}

/// `rae_interfaces/action/RunTask` goal.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RunTaskGoal {
    /// The domain's task name (snake_case).
    pub task: String,
    /// Its arguments as JSON.
    pub args_json: String,
}
impl Message for RunTaskGoal {}

/// `rae_interfaces/action/RunTask` result.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RunTaskResult {
    /// "succeeded", "failed", "cancelled", "aborted" (the actor shut down
    /// while it ran) or "rejected".
    pub outcome: String,
    /// The root task's utility.
    pub utility: f64,
    /// The actor's report of the root task, JSON.
    pub report_json: String,
}
impl Message for RunTaskResult {}

/// `rae_interfaces/action/RunTask` feedback.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RunTaskFeedback {
    /// The refinement stack, outermost first.
    pub stack: Vec<String>,
    /// The last command dispatched.
    pub last_command: String,
    /// How it ended ("running", "ok", "failed", "timed_out", "").
    pub last_outcome: String,
    /// Utility earned so far.
    pub utility_so_far: f64,
}
impl Message for RunTaskFeedback {}

/// `rae_interfaces/action/Command` goal.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CommandGoal {
    /// The command's name (snake_case).
    pub name: String,
    /// Its arguments as JSON.
    pub args_json: String,
}
impl Message for CommandGoal {}

/// `rae_interfaces/action/Command` result.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CommandResult {
    /// Whether it succeeded.
    pub ok: bool,
    /// The domain's observations, a JSON array.
    pub observations_json: String,
    /// Why, for a human.
    pub message: String,
}
impl Message for CommandResult {}

/// `rae_interfaces/action/Command` feedback.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CommandFeedback {
    /// 0 to 1.
    pub progress: f32,
    /// For a human.
    pub message: String,
}
impl Message for CommandFeedback {}

/// `rae_interfaces/msg/EStop`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct EStop {
    /// Engaged (true) or released (false).
    pub engaged: bool,
    /// Who reports it.
    pub source: String,
}
impl Message for EStop {}

/// `rae_interfaces/msg/ObjectSighting`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ObjectSighting {
    /// [`ObjectSighting::SEEN`] or [`ObjectSighting::MOVED`].
    pub kind: u8,
    /// The object's name.
    pub object: String,
    /// Where, in the map frame.
    pub pose: PoseStamped,
    /// A fine (close-up) estimate.
    pub fine: bool,
}
impl Message for ObjectSighting {}

impl ObjectSighting {
    /// An object was seen.
    pub const SEEN: u8 = 0;
    /// An object was moved by someone else.
    pub const MOVED: u8 = 1;
}

/// `rae_interfaces/msg/Event`: a generic domain event.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Event {
    /// The event task's name (empty: observations only).
    pub task: String,
    /// Its arguments as JSON.
    pub args_json: String,
    /// Observations, a JSON array.
    pub observations_json: String,
}
impl Message for Event {}

/// `rae_interfaces/msg/Progress`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Progress {
    /// The RunTask goal's id (hex), empty for an event's root.
    pub goal_id: String,
    /// The root's index in the run.
    pub root: u32,
    /// The root task.
    pub task: String,
    /// "queued", "running", "paused", "succeeded", "failed", "cancelled".
    pub state: String,
    /// The refinement stack, outermost first.
    pub stack: Vec<String>,
    /// The last command.
    pub last_command: String,
    /// How it ended.
    pub last_outcome: String,
    /// Utility so far.
    pub utility_so_far: f64,
    /// The actor's clock, s.
    pub time: f64,
}
impl Message for Progress {}

/// `rae_interfaces/srv/SetPaused` request.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SetPausedRequest {
    /// Pause (true) or resume (false).
    pub paused: bool,
}
impl Message for SetPausedRequest {}

/// `rae_interfaces/srv/SetPaused` response.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SetPausedResponse {
    /// Done.
    pub ok: bool,
    /// For a human.
    pub message: String,
}
impl Message for SetPausedResponse {}

/// `nav2_msgs/action/NavigateToPose` goal (Jazzy/Kilted layout).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct NavigateToPoseGoal {
    /// Where to go.
    pub pose: PoseStamped,
    /// A behaviour tree to use (empty: the navigator's default).
    pub behavior_tree: String,
}
impl Message for NavigateToPoseGoal {}

/// `nav2_msgs/action/NavigateToPose` result.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct NavigateToPoseResult {
    /// 0 (NONE) on success; Nav2's codes otherwise.
    pub error_code: u16,
    /// Why.
    pub error_msg: String,
}
impl Message for NavigateToPoseResult {}

impl NavigateToPoseResult {
    /// No error.
    pub const NONE: u16 = 0;
    /// An error Nav2 does not classify.
    pub const UNKNOWN: u16 = 9000;
    /// The navigation took too long.
    pub const TIMEOUT: u16 = 9003;
}

/// `nav2_msgs/action/NavigateToPose` feedback.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct NavigateToPoseFeedback {
    /// Where the base is.
    pub current_pose: PoseStamped,
    /// Time driving so far.
    pub navigation_time: Duration,
    /// Time left, estimated.
    pub estimated_time_remaining: Duration,
    /// Recoveries so far.
    pub number_of_recoveries: i16,
    /// Distance left, m.
    pub distance_remaining: f32,
}
impl Message for NavigateToPoseFeedback {}
