//! What a domain tells the bridge: which action server each command goes
//! to and with what goal, how a finished goal becomes observations, and how
//! robot events become tasks. The generic [`JsonBindings`] sends every
//! command as a `rae_interfaces/action/Command` goal; a domain crate writes
//! its own bindings for standard interfaces (Nav2's `NavigateToPose`).

use crate::msgs::{
    CommandGoal, CommandResult, NavigateToPoseFeedback, NavigateToPoseGoal, NavigateToPoseResult,
    ObjectSighting,
};
use crate::names;
use opmodel::{Domain, Seconds};
use std::collections::BTreeMap;
use std::marker::PhantomData;

/// The kinds of action server the bridge speaks.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ServerKind {
    /// `rae_interfaces/action/Command`.
    Command,
    /// `nav2_msgs/action/NavigateToPose`.
    NavigateToPose,
}

/// One action server the robot must provide.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Server {
    /// Its full name (`/mobipick/grasp`).
    pub name: String,
    /// Its action type.
    pub kind: ServerKind,
}

/// A goal for one command.
#[derive(Clone, Debug, PartialEq)]
pub enum Goal {
    /// A generic command goal to the `Command` server named.
    Command {
        /// The server's full name.
        server: String,
        /// The goal.
        goal: CommandGoal,
    },
    /// A drive goal to the `NavigateToPose` server named.
    Navigate {
        /// The server's full name.
        server: String,
        /// The goal.
        goal: NavigateToPoseGoal,
    },
}

impl Goal {
    /// The server this goal goes to.
    pub fn server(&self) -> Server {
        match self {
            Goal::Command { server, .. } => {
                Server { name: server.clone(), kind: ServerKind::Command }
            }
            Goal::Navigate { server, .. } => {
                Server { name: server.clone(), kind: ServerKind::NavigateToPose }
            }
        }
    }
}

/// How the server ended a goal (the `action_msgs/GoalStatus` end states).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EndStatus {
    /// Succeeded.
    Succeeded,
    /// Aborted by the server.
    Aborted,
    /// Cancelled.
    Canceled,
    /// Anything else the server said.
    Other,
}

/// A finished goal as the robot reported it.
#[derive(Clone, Debug, PartialEq)]
pub enum Ended {
    /// A `Command` goal's end.
    Command {
        /// Its status.
        status: EndStatus,
        /// Its result.
        result: CommandResult,
    },
    /// A `NavigateToPose` goal's end, with the last feedback seen.
    Navigate {
        /// Its status.
        status: EndStatus,
        /// Its result.
        result: NavigateToPoseResult,
        /// The last feedback before the result (the base's pose).
        last_feedback: Option<NavigateToPoseFeedback>,
    },
}

impl Ended {
    /// Why a goal that ended this way failed, in words (the actor books it
    /// with its command): its end status, Nav2 error code or own message.
    pub fn why_failed(&self) -> String {
        match self {
            Ended::Command { status: EndStatus::Succeeded, result } => {
                format!("the robot answered ok=false: {:?}", result.message)
            }
            Ended::Command { status, result } => {
                format!("the goal ended {status:?}: {:?}", result.message)
            }
            Ended::Navigate { status, result, .. } => format!(
                "the drive ended {status:?}, Nav2 error code {}: {:?}",
                result.error_code, result.error_msg
            ),
        }
    }
}

/// A command, result or event that does not fit the domain.
#[derive(Debug, thiserror::Error, PartialEq)]
#[error("{0}")]
pub struct BindError(pub String);

impl From<names::NameError> for BindError {
    fn from(e: names::NameError) -> Self {
        BindError(e.to_string())
    }
}

/// A task and observations (an event for the actor).
pub type EventOf<D> = (<D as Domain>::Task, Vec<<D as Domain>::Observation>);

/// How a domain's commands and events travel over ROS 2.
pub trait Bindings<D: Domain>: Send + Sync + 'static {
    /// Every server the robot must provide (waited for at start).
    fn servers(&self) -> Vec<Server>;
    /// The goal for `command`.
    fn goal(&self, command: &D::Command) -> Result<Goal, BindError>;
    /// Whether `command` succeeded and what it observed, from its end.
    fn ended(
        &self,
        command: &D::Command,
        ended: &Ended,
    ) -> Result<(bool, Vec<D::Observation>), BindError>;
    /// The robot's timeout for `command` (`None`: the domain's).
    fn timeout(&self, _command: &D::Command) -> Option<Seconds> {
        None
    }
    /// The event task for an e-stop engaged (true) or released (false).
    fn estop(&self, _engaged: bool) -> Result<Option<EventOf<D>>, BindError> {
        Ok(None)
    }
    /// Observations of an object sighting.
    fn sighting(&self, _sighting: &ObjectSighting) -> Result<Vec<D::Observation>, BindError> {
        Err(BindError("this domain has no object sightings".into()))
    }
    /// The event for a robot found restarted mid-run (its `/clock` jumped
    /// back, or its servers are answered by a new participant): its world
    /// may be a fresh one, so a domain marks what it believes stale and
    /// looks again. `None`: the restart is only warned of.
    fn restarted(&self) -> Option<EventOf<D>> {
        None
    }
}

/// Every command as a generic `Command` goal (name and JSON arguments from
/// its serde form); results' `observations_json` parsed as the domain's
/// observations; an aborted or cancelled goal, or `ok: false`, fails.
pub struct JsonBindings<D> {
    /// The server of each command name; others go to `default_server`.
    pub servers: BTreeMap<String, String>,
    /// The server of commands not in `servers`.
    pub default_server: String,
    /// Per-command timeouts (by name), s.
    pub timeouts: BTreeMap<String, f64>,
    _domain: PhantomData<fn() -> D>,
}

impl<D> JsonBindings<D> {
    /// All commands to one server.
    pub fn new(default_server: &str) -> Self {
        JsonBindings {
            servers: BTreeMap::new(),
            default_server: default_server.to_string(),
            timeouts: BTreeMap::new(),
            _domain: PhantomData,
        }
    }
}

impl<D: Domain> Bindings<D> for JsonBindings<D> {
    fn servers(&self) -> Vec<Server> {
        let mut names: Vec<&String> = self.servers.values().collect();
        names.push(&self.default_server);
        names.sort();
        names.dedup();
        names.into_iter().map(|n| Server { name: n.clone(), kind: ServerKind::Command }).collect()
    }

    fn goal(&self, command: &D::Command) -> Result<Goal, BindError> {
        let (name, args_json) = names::split(command)?;
        let server = self.servers.get(&name).unwrap_or(&self.default_server).clone();
        Ok(Goal::Command { server, goal: CommandGoal { name, args_json } })
    }

    fn ended(
        &self,
        _command: &D::Command,
        ended: &Ended,
    ) -> Result<(bool, Vec<D::Observation>), BindError> {
        command_ended::<D>(ended)
    }

    fn timeout(&self, command: &D::Command) -> Option<Seconds> {
        let (name, _) = names::split(command).ok()?;
        self.timeouts.get(&name).map(|&s| Seconds(s))
    }
}

/// The generic reading of a `Command` goal's end: ok when it succeeded and
/// said ok; its observations as the domain's.
pub fn command_ended<D: Domain>(ended: &Ended) -> Result<(bool, Vec<D::Observation>), BindError> {
    match ended {
        Ended::Command { status, result } => {
            let observations = names::observations::<D::Observation>(&result.observations_json)?;
            Ok((*status == EndStatus::Succeeded && result.ok, observations))
        }
        Ended::Navigate { .. } => {
            Err(BindError("a NavigateToPose result for a generic command".into()))
        }
    }
}
