//! The robot side of the actor: the command execution queue (actor to
//! robot) and the command status queue (robot to actor), behind one trait,
//! and a channel bridge for a real robot's middleware.

use opmodel::{Domain, Seconds};
use serde::{Deserialize, Serialize};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError, Sender};
use std::time::{Duration, Instant};
use thiserror::Error;

/// The id of one dispatched command.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(transparent)]
pub struct CommandId(pub u64);

/// A message on the command status queue.
#[derive(Serialize, Deserialize)]
#[serde(bound = "")]
pub enum Status<D: Domain> {
    /// A command ended, with what the robot observed.
    Done {
        /// Which command.
        id: CommandId,
        /// Whether it succeeded.
        ok: bool,
        /// State changes the robot reports.
        observations: Vec<D::Observation>,
    },
    /// A command failed and the robot (or its bridge) says why: an aborted
    /// goal, an error code. Booked as a failed `Done`, with the reason.
    Failed {
        /// Which command.
        id: CommandId,
        /// Why, in words naming what the robot reported.
        why: String,
        /// State changes the robot reports.
        observations: Vec<D::Observation>,
    },
    /// The robot saw something (a state change without a task), e.g. an
    /// object someone else moved.
    Observed {
        /// The state changes.
        observations: Vec<D::Observation>,
    },
    /// Something happened that methods handle like a task (an event).
    Event {
        /// The event, as a task of the domain.
        event: D::Task,
        /// State changes that come with it.
        observations: Vec<D::Observation>,
    },
}

impl<D: Domain> std::fmt::Debug for Status<D> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Status::Done { id, ok, observations } => {
                write!(f, "done #{} ok={ok} {observations:?}", id.0)
            }
            Status::Failed { id, why, observations } => {
                write!(f, "failed #{} ({why}) {observations:?}", id.0)
            }
            Status::Observed { observations } => write!(f, "observed {observations:?}"),
            Status::Event { event, observations } => write!(f, "event {event:?} {observations:?}"),
        }
    }
}

/// The platform could not do what the actor asked.
#[derive(Debug, Error)]
pub enum PlatformError {
    /// The link to the robot is gone: the run ends.
    #[error("the robot link is closed: {0}")]
    Disconnected(String),
    /// The robot refused a command outright: the actor books it as that
    /// command's failure and goes on.
    #[error("the robot refused command #{id}: {why}")]
    Refused {
        /// Which command.
        id: u64,
        /// Why.
        why: String,
    },
}

/// A robot (real or simulated) as the actor sees it. The platform owns the
/// clock: a real robot's is the wall clock; a simulated one jumps.
pub trait Platform<D: Domain> {
    /// The current time.
    fn now(&self) -> Seconds;
    /// Put a command on the command execution queue.
    fn dispatch(&mut self, id: CommandId, command: &D::Command) -> Result<(), PlatformError>;
    /// The actor gave up waiting for a command (timeout); stop it if possible.
    fn cancel(&mut self, _id: CommandId) {}
    /// The robot's own timeout for `command`, overriding the domain's (a
    /// robot configuration may set one per command); `None`: the domain's.
    fn timeout(&self, _command: &D::Command) -> Option<Seconds> {
        None
    }
    /// Wait for the next status until `until`; `Ok(None)` when none came by
    /// then. With `until` = [`Seconds::NEVER`] (no deadline) it blocks until
    /// a status comes; `Ok(None)` then means that none ever will. A robot
    /// that refuses a command it took may say so here
    /// ([`PlatformError::Refused`]): that command fails, the run goes on.
    /// A platform may also answer `Ok(None)` before `until` when woken from
    /// outside (new work for the actor); `wait(now())` polls.
    fn wait(&mut self, until: Seconds) -> Result<Option<Status<D>>, PlatformError>;
}

/// The robot's end of a [`ChannelPlatform`]: what a middleware bridge holds.
pub struct RobotLink<D: Domain> {
    /// Commands to execute, with their ids.
    pub commands: Receiver<(CommandId, D::Command)>,
    /// Where to report statuses and events.
    pub status: Sender<Status<D>>,
}

/// A platform over two channels and the wall clock: plug a real robot's
/// bridge (ROS 2, zenoh, a socket) into the other end.
pub struct ChannelPlatform<D: Domain> {
    commands: Sender<(CommandId, D::Command)>,
    status: Receiver<Status<D>>,
    start: Instant,
}

impl<D: Domain> ChannelPlatform<D> {
    /// A platform and the robot's end of its queues.
    pub fn new() -> (ChannelPlatform<D>, RobotLink<D>) {
        let (ctx, crx) = mpsc::channel();
        let (stx, srx) = mpsc::channel();
        (
            ChannelPlatform { commands: ctx, status: srx, start: Instant::now() },
            RobotLink { commands: crx, status: stx },
        )
    }
}

impl<D: Domain> Platform<D> for ChannelPlatform<D> {
    fn now(&self) -> Seconds {
        Seconds(self.start.elapsed().as_secs_f64())
    }

    fn dispatch(&mut self, id: CommandId, command: &D::Command) -> Result<(), PlatformError> {
        self.commands
            .send((id, command.clone()))
            .map_err(|_| PlatformError::Disconnected("command execution queue".into()))
    }

    fn wait(&mut self, until: Seconds) -> Result<Option<Status<D>>, PlatformError> {
        let left = (until - self.now()).0;
        let result = if left.is_finite() {
            self.status.recv_timeout(Duration::from_secs_f64(left.max(0.0)))
        } else {
            self.status.recv().map_err(|_| RecvTimeoutError::Disconnected)
        };
        match result {
            Ok(s) => Ok(Some(s)),
            Err(RecvTimeoutError::Timeout) => Ok(None),
            Err(RecvTimeoutError::Disconnected) => {
                Err(PlatformError::Disconnected("command status queue".into()))
            }
        }
    }
}
