//! [`MobipickBindings`]: what Mobipick's commands are on a ROS 2 robot.
//! A drive is a Nav2 `NavigateToPose` goal to the pose of its target place;
//! every other command is a generic `rae_interfaces/Command` goal to its
//! configured server. Results become the observations the in-process
//! simulator (`simrobot::SimWorld`) reports for the same outcome.

use crate::config::{ConfigError, ResolvedConfig, RobotConfig};
use mobipick::{ArmPose, Command, Mobipick, ObjId, Observation, Place, Pose, Robot, Task};
use opmodel::Seconds;
use rae_ros2::bindings::command_ended;
use rae_ros2::msgs::{NavigateToPoseGoal, NavigateToPoseResult, ObjectSighting, PoseStamped};
use rae_ros2::{names, BindError, Bindings, EndStatus, Ended, EventOf, Goal, Server};
use std::sync::Mutex;

/// Mobipick's commands and events over ROS 2, for one scenario's layout.
pub struct MobipickBindings {
    config: ResolvedConfig,
    robot: Robot,
    /// Object names, by id.
    objects: Vec<String>,
    /// The base pose last reported (a failed drive without feedback keeps it).
    last_base: Mutex<Pose>,
}

/// A planar pose from a stamped one.
pub fn planar(p: &PoseStamped) -> Pose {
    Pose::new(p.pose.position.x, p.pose.position.y, p.yaw())
}

/// A stamped pose in `frame` from a planar one.
pub fn stamped(frame: &str, p: Pose) -> PoseStamped {
    PoseStamped::planar(frame, p.x, p.y, p.theta)
}

impl MobipickBindings {
    /// The bindings of `config` for `domain`'s layout.
    pub fn new(config: &RobotConfig, domain: &Mobipick) -> Result<Self, ConfigError> {
        Ok(MobipickBindings::resolved(config.resolve(domain)?, domain))
    }

    /// The bindings of a configuration already resolved for `domain`.
    pub fn resolved(config: ResolvedConfig, domain: &Mobipick) -> Self {
        let start = config.place_pose(Place::Start).unwrap_or(domain.layout.start);
        MobipickBindings {
            config,
            robot: domain.robot,
            objects: domain.layout.objects.iter().map(|o| o.name.clone()).collect(),
            last_base: Mutex::new(start),
        }
    }

    /// The resolved configuration.
    pub fn config(&self) -> &ResolvedConfig {
        &self.config
    }

    fn frame(&self) -> &str {
        &self.config.config.frame
    }

    fn remember(&self, pose: Pose) {
        // A poisoned lock only means another thread panicked mid-store of a Pose (Copy).
        *self.last_base.lock().unwrap_or_else(|e| e.into_inner()) = pose;
    }

    fn in_frame(&self, p: &PoseStamped, what: &str) -> Result<Pose, BindError> {
        let frame = &p.header.frame_id;
        if !frame.is_empty() && frame != self.frame() {
            return Err(BindError(format!(
                "{what} is in frame `{frame}`, not the configured `{}`",
                self.frame()
            )));
        }
        Ok(planar(p))
    }

    fn drive_ended(&self, to: Place, ended: &Ended) -> Result<(bool, Vec<Observation>), BindError> {
        let Ended::Navigate { status, result, last_feedback } = ended else {
            return Err(BindError(
                "a Command result for a drive (move goes to NavigateToPose)".into(),
            ));
        };
        if *status == EndStatus::Succeeded && result.error_code == NavigateToPoseResult::NONE {
            // As the simulator: the base is believed at the place it was sent to.
            let pose = self.config.place_pose(to).ok_or_else(|| not_a_place(to))?;
            self.remember(pose);
            return Ok((true, vec![Observation::Base(pose, Some(to))]));
        }
        let pose = match last_feedback {
            Some(f) => self.in_frame(&f.current_pose, "the drive's last feedback")?,
            None => *self.last_base.lock().unwrap_or_else(|e| e.into_inner()),
        };
        self.remember(pose);
        Ok((false, vec![Observation::Base(pose, None)]))
    }
}

fn not_a_place(p: Place) -> BindError {
    BindError(format!("{p:?} is not a place of the scenario's layout"))
}

impl Bindings<Mobipick> for MobipickBindings {
    fn servers(&self) -> Vec<Server> {
        self.config.server_list()
    }

    fn goal(&self, command: &Command) -> Result<Goal, BindError> {
        let server = self.config.server_of(command).name.clone();
        match *command {
            Command::Move(_, _, to) => {
                let pose = self.config.place_pose(to).ok_or_else(|| not_a_place(to))?;
                let goal = NavigateToPoseGoal {
                    pose: stamped(self.frame(), pose),
                    behavior_tree: String::new(),
                };
                Ok(Goal::Navigate { server, goal })
            }
            _ => {
                let (name, args_json) = names::split(command)?;
                Ok(Goal::Command { server, goal: rae_ros2::msgs::CommandGoal { name, args_json } })
            }
        }
    }

    fn ended(
        &self,
        command: &Command,
        ended: &Ended,
    ) -> Result<(bool, Vec<Observation>), BindError> {
        match *command {
            Command::Move(_, _, to) => self.drive_ended(to, ended),
            _ => command_ended::<Mobipick>(ended),
        }
    }

    fn timeout(&self, command: &Command) -> Option<Seconds> {
        self.config.server_of(command).timeout.map(|t| t.seconds())
    }

    fn estop(&self, engaged: bool) -> Result<Option<EventOf<Mobipick>>, BindError> {
        let r = self.robot;
        // What the simulator's world reports with its e-stop events.
        Ok(Some(if engaged {
            (Task::EStopEngaged(r), vec![Observation::EStop(true)])
        } else {
            (Task::EStopReleased(r), vec![Observation::EStop(false)])
        }))
    }

    fn restarted(&self) -> Option<EventOf<Mobipick>> {
        // A restarted robot is a fresh world: its base at the start, its
        // hands empty, its arm folded; what was believed of the objects is
        // forgotten and the tables are looked at again, the collection
        // held until then (`Observation::Restarted`).
        let r = self.robot;
        let start =
            self.config().places.iter().find(|(p, _)| *p == Place::Start).map(|(_, p)| *p)?;
        Some((
            Task::Explore(r),
            vec![
                Observation::Restarted,
                Observation::Base(start, Some(Place::Start)),
                Observation::Holding(None),
                Observation::Arm(0, 0, ArmPose::Transport),
            ],
        ))
    }

    fn sighting(&self, s: &ObjectSighting) -> Result<Vec<Observation>, BindError> {
        if s.kind != ObjectSighting::SEEN && s.kind != ObjectSighting::MOVED {
            return Err(BindError(format!(
                "object sighting of kind {}: only SEEN (0) and MOVED (1) exist",
                s.kind
            )));
        }
        let Some(i) = self.objects.iter().position(|n| *n == s.object) else {
            return Err(BindError(format!(
                "object sighting of `{}`: no such object in the scenario (its objects: {})",
                s.object,
                self.objects.join(", ")
            )));
        };
        let pose = self.in_frame(&s.pose, &format!("the sighting of `{}`", s.object))?;
        Ok(vec![Observation::Object(ObjId(i as u8), pose, s.fine)])
    }
}
