//! The vocabulary: ids, state variables, tasks, commands, method
//! parameters and observations, each as the reference names them
//! (`domain_nav.py`), in types that say what they mean.

use serde::{Deserialize, Serialize};
use std::fmt;

/// A location, by the reference's number (`rv.LOCATIONS`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Loc(pub u32);

/// A robot, by its index in the problem's `rv.ROBOTS`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Robot(pub u8);

/// A door, by its index in the problem's `rv.DOORS`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Door(pub u8);

/// An object, by its index in the problem's `state.pos` (file order).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Obj(pub u8);

impl fmt::Display for Loc {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.0)
    }
}

/// What a robot's one arm holds (`state.load`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Load {
    /// Nothing (`NIL`).
    Nil,
    /// An object.
    Object(Obj),
    /// A door (`'H'`): which door is not recorded, as in the reference.
    Door,
}

/// Whether a robot is taken by a task (`state.status`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Status {
    /// `'free'`.
    Free,
    /// `'busy'`.
    Busy,
}

/// How a door stands (`state.doorStatus`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum DoorStatus {
    /// `'closed'`: latched; unlatch it first.
    Closed,
    /// `'opened'`: unlatched, not held.
    Opened,
    /// `'held'`: held open by a robot.
    Held,
}

/// A door's kind (`state.doorType` in the belief, `rv.DOORTYPES` in truth).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum DoorKind {
    /// `UNK`: not found out yet.
    Unknown,
    /// Swings shut unless held.
    Spring,
    /// Stays open once unlatched.
    Ordinary,
}

/// Where an object is (`state.pos`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Place {
    /// At a location.
    At(Loc),
    /// With a robot.
    With(Robot),
}

/// The state variables, each indexed by its id.
#[derive(Debug, PartialEq, Serialize, Deserialize)]
pub struct State {
    /// `state.load`, by [`Robot`].
    pub load: Vec<Load>,
    /// `state.status`, by [`Robot`].
    pub status: Vec<Status>,
    /// `state.loc`, by [`Robot`].
    pub loc: Vec<Loc>,
    /// `state.pos`, by [`Obj`].
    pub pos: Vec<Place>,
    /// `state.doorStatus`, by [`Door`].
    pub door_status: Vec<DoorStatus>,
    /// `state.doorType`, by [`Door`].
    pub door_type: Vec<DoorKind>,
}

// Field-wise clone_from: the planner resets a rollout's state with it.
opmodel::clone_reusing!(State { load, status, loc, pos, door_status, door_type });

/// Where `moveTo` goes: a location, or wherever a robot is (the
/// reference's `moveTo` accepts both; `fetch` moves to `state.pos[o]`,
/// which is a robot while one carries the object).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Target {
    /// A location.
    Loc(Loc),
    /// A robot's location.
    Robot(Robot),
}

/// Tasks (the reference's `fetch`, `moveTo`, `moveThroughDoorway`,
/// `unlatch`, `collision`) and one of ours, `Recover`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Task {
    /// `fetch(r, o, l)`: bring object `object` to `to` with `robot`.
    Fetch { robot: Robot, object: Obj, to: Loc },
    /// `moveTo(r, l)`.
    MoveTo { robot: Robot, to: Target },
    /// `moveThroughDoorway(r, d, l)`. `helpers` are the robots other than
    /// `robot` that were free when the task began: the reference lists the
    /// instances of `MoveThroughDoorway_Method2` once, at the task's start,
    /// and retries from that list; ours re-lists after a failure, so the
    /// list travels with the task to keep the reference's.
    Doorway { robot: Robot, door: Door, to: Loc, helpers: Vec<Robot> },
    /// `unlatch(r, d)`.
    Unlatch { robot: Robot, door: Door },
    /// `collision(r)`: robot `robot` collided and needs another's help
    /// (the domain's event, which the problems submit as a task).
    Collision { robot: Robot },
    /// The collision's recovery with the helpers free when it began (ours:
    /// `collision` lists them, as the reference lists `Recover_Method1`'s
    /// instances once at the task's start).
    Recover { robot: Robot, helpers: Vec<Robot> },
}

/// Commands (the reference's, with its names in the docs).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Command {
    /// `unlatch1(r, d)`: succeeds 8 times in 10.
    Unlatch1 { robot: Robot, door: Door },
    /// `unlatch2(r, d)`: succeeds 1 time in 2.
    Unlatch2 { robot: Robot, door: Door },
    /// `holdDoor(r, d)`.
    HoldDoor { robot: Robot, door: Door },
    /// `passDoor(r, d, l)`.
    PassDoor { robot: Robot, door: Door, to: Loc },
    /// `releaseDoor(r, d)`.
    ReleaseDoor { robot: Robot, door: Door },
    /// `move(r, l1, l2)`: succeeds 19 times in 20.
    Move { robot: Robot, from: Loc, to: Loc },
    /// `take(r, o)`.
    Take { robot: Robot, object: Obj },
    /// `put(r, o)`.
    Put { robot: Robot, object: Obj },
    /// `helpRobot(r1, r2)`: `helper` helps `robot`, if they are together.
    HelpRobot { helper: Robot, robot: Robot },
    /// `fail()`: how a reference method body says it does not apply.
    Fail,
}

impl Command {
    /// The reference's name of the command (its duration table's key).
    pub fn name(&self) -> &'static str {
        match self {
            Command::Unlatch1 { .. } => "unlatch1",
            Command::Unlatch2 { .. } => "unlatch2",
            Command::HoldDoor { .. } => "holdDoor",
            Command::PassDoor { .. } => "passDoor",
            Command::ReleaseDoor { .. } => "releaseDoor",
            Command::Move { .. } => "move",
            Command::Take { .. } => "take",
            Command::Put { .. } => "put",
            Command::HelpRobot { .. } => "helpRobot",
            Command::Fail => "fail",
        }
    }
}

/// Method arguments a task does not bind.
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Params {
    /// None.
    #[default]
    None,
    /// `r2` of `MoveThroughDoorway_Method2` and `Recover_Method1`.
    Helper(Robot),
}

/// What the simulated robots report after a command: the state variables
/// commands change, each entry as it stands now (the reference's robots
/// act on the one state the methods read, so the belief is the truth).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Observation {
    /// A robot's arm.
    Load(Robot, Load),
    /// A robot's location.
    Loc(Robot, Loc),
    /// An object's place.
    Pos(Obj, Place),
    /// A door's stance.
    DoorStatus(Door, DoorStatus),
    /// A door's kind as now known.
    DoorType(Door, DoorKind),
}

impl Task {
    /// The task's variant, numbered in declaration order: the planner's
    /// task class and the features' one-hot column.
    pub fn variant(&self) -> u16 {
        match self {
            Task::Fetch { .. } => 0,
            Task::MoveTo { .. } => 1,
            Task::Doorway { .. } => 2,
            Task::Unlatch { .. } => 3,
            Task::Collision { .. } => 4,
            Task::Recover { .. } => 5,
        }
    }
}
