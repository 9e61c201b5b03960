//! The domain's vocabulary: ids, the belief, tasks, commands, observations.

use serde::{Deserialize, Serialize};

/// A location, by the number the reference's problem gives it (`rv.LOCATIONS`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Loc(pub u32);

/// A robot, by its index in the problem's `[[robot]]` tables.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Robot(pub u8);

/// An object or a charger, by its index in the problem's `[[item]]` tables.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Thing(pub u8);

/// Where a thing is (the reference's `state.pos`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Pos {
    /// Not known yet (`UNK`): some unviewed location holds it.
    Unknown,
    /// At a location.
    At(Loc),
    /// Carried by a robot.
    With(Robot),
}

/// One robot's state variables.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct RobotState {
    /// `state.loc`.
    pub loc: Loc,
    /// `state.charge`: moves left, one per edge (full is 4).
    pub charge: i32,
    /// `state.load`: what it carries (`None` is the reference's `NIL`).
    pub load: Option<Thing>,
    /// `state.emergencyHandling`: busy with an emergency.
    pub emergency: bool,
}

/// The belief: the reference's state variables without `containers`, which
/// is the truth of where unseen objects are and lives in the world only.
#[derive(Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct State {
    /// Per robot, by [`Robot`] index.
    pub robots: Vec<RobotState>,
    /// `state.pos`, by [`Thing`] index.
    pub pos: Vec<Pos>,
    /// `state.view`, by location index (the order of `rv.LOCATIONS`).
    pub viewed: Vec<bool>,
}

// Field-wise clone_from: the planner resets a rollout's state with it.
opmodel::clone_reusing!(State { robots, pos, viewed });

impl State {
    /// A robot's variables (ids are checked when the problem is read).
    pub fn robot(&self, r: Robot) -> &RobotState {
        &self.robots[r.0 as usize]
    }
    /// A robot's variables, to change them.
    pub fn robot_mut(&mut self, r: Robot) -> &mut RobotState {
        &mut self.robots[r.0 as usize]
    }
    /// Where a thing is.
    pub fn pos(&self, t: Thing) -> Pos {
        self.pos[t.0 as usize]
    }
}

/// The reference's tasks, with their arguments.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Task {
    /// `fetch(r, o)`: get object `o` into robot `r`'s hand.
    Fetch { r: Robot, o: Thing },
    /// `search(r, o)`: look for `o` location by location and take it.
    Search { r: Robot, o: Thing },
    /// `recharge(r, c)`: charge `r` at charger `c`.
    Recharge { r: Robot, c: Thing },
    /// `moveTo(r, l)`.
    MoveTo { r: Robot, l: Loc },
    /// `emergency(r, l, i)`: go to `l` and address emergency `i`.
    Emergency { r: Robot, l: Loc, i: u32 },
    /// `nonEmergencyMove(r, l1, l2, dist)`.
    NonEmergencyMove { r: Robot, l1: Loc, l2: Loc, dist: u32 },
}

/// Why a body gives up through the reference's `fail` command.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum FailWhy {
    /// `search`: every location is viewed and the object is not found.
    NotFound,
    /// `emergency`: the robot is already handling another one.
    Busy,
    /// `moveTo`: too little charge for the distance; the reference sets the
    /// robot's charge to 0 (in its one state, the truth), so the world does too.
    Drained(Robot),
}

/// The reference's commands, with their arguments.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Command {
    /// `put(r, o)`: put down what `r` carries where it is.
    Put { r: Robot, o: Thing },
    /// `take(r, o)`: pick `o` up where `r` is.
    Take { r: Robot, o: Thing },
    /// `perceive(l)`: look at location `l` (the robot need not be there).
    Perceive { l: Loc },
    /// `charge(r, c)`: charge `r` at `c` (there, or carrying it).
    Charge { r: Robot, c: Thing },
    /// `moveToEmergency(r, l1, l2, dist)`.
    MoveToEmergency { r: Robot, l1: Loc, l2: Loc, dist: u32 },
    /// `addressEmergency(r, l, i)`.
    AddressEmergency { r: Robot, l: Loc, i: u32 },
    /// `move(r, l1, l2, dist)`.
    Move { r: Robot, l1: Loc, l2: Loc, dist: u32 },
    /// `wait(r)`: until `r` is no longer handling an emergency (a wait on
    /// the belief: never sent to the robot).
    Wait { r: Robot },
    /// `fail`: fails at once.
    Fail(FailWhy),
    /// One turn of the reference's round-robin at the start of a method
    /// (its `CallMethod_OperationalModel` yields before running a body):
    /// issued only on the reference's step clock ([`crate::Clock::Steps`]);
    /// it costs nothing and always succeeds.
    Step,
}

/// What the robot reports: one changed state variable.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Observation {
    /// `state.loc[r]`.
    RobotAt(Robot, Loc),
    /// `state.charge[r]`.
    Charge(Robot, i32),
    /// `state.load[r]`.
    Load(Robot, Option<Thing>),
    /// `state.pos[t]`.
    ThingAt(Thing, Pos),
    /// `state.view[l] = True` (location index).
    Viewed(usize),
    /// `state.emergencyHandling[r] = False`.
    EmergencyOver(Robot),
}

impl Task {
    /// The task's variant, numbered in declaration order: the planner's
    /// task class and the features' one-hot column.
    pub fn variant(&self) -> u16 {
        match self {
            Task::Fetch { .. } => 0,
            Task::Search { .. } => 1,
            Task::Recharge { .. } => 2,
            Task::MoveTo { .. } => 3,
            Task::Emergency { .. } => 4,
            Task::NonEmergencyMove { .. } => 5,
        }
    }
}
