//! The rescue domain's values: ids, locations, statuses, the state (the
//! reference's `state.*` variables), tasks, commands and observations.

use serde::{Deserialize, Serialize};
use std::fmt;

/// A robot, by its index in the problem's robot table (`Map::robots`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub struct Robot(pub u8);

/// A person, by its index in the problem's person table (`Map::persons`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub struct Person(pub u8);

/// A point of the area, as the reference writes it: `(x, y)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub struct Loc(pub i64, pub i64);

/// An obstacle's position: the reference's problems place some between grid
/// points (`(2.5, 2.5)`).
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd, Serialize, Deserialize)]
pub struct Point(pub f64, pub f64);

impl Loc {
    /// The base, where supplies are replenished and robots are ranked from
    /// (the reference hard-codes `(1,1)`).
    pub const BASE: Loc = Loc(1, 1);

    /// Straight-line distance (the reference's `SR_GETDISTANCE_Euclidean`).
    pub fn euclidean(self, to: Loc) -> f64 {
        let (dx, dy) = ((to.0 - self.0) as f64, (to.1 - self.1) as f64);
        (dx * dx + dy * dy).sqrt()
    }

    /// Grid distance (`SR_GETDISTANCE_Manhattan`).
    pub fn manhattan(self, to: Loc) -> f64 {
        ((to.0 - self.0).abs() + (to.1 - self.1).abs()) as f64
    }

    /// Half a circle over the straight line (`SR_GETDISTANCE_Curved`).
    pub fn curved(self, to: Loc) -> f64 {
        std::f64::consts::PI * self.euclidean(to) / 2.0
    }
}

impl fmt::Display for Loc {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "({},{})", self.0, self.1)
    }
}

/// What kind of robot (`state.robotType`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RobotKind {
    /// A ground robot: moves on paths, carries medicine.
    Wheeled,
    /// A drone: flies, surveys with its cameras.
    Uav,
}

/// A robot's availability (`state.status[r]`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RobotStatus {
    /// Not said (the reference's `UNK`, or no entry).
    Unknown,
    /// Free to be sent to help.
    Free,
    /// Taken by a rescue.
    Busy,
}

/// A person's health, believed (`state.status[p]`) or real (`state.realStatus[p]`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PersonStatus {
    /// Not inspected yet (`UNK`).
    Unknown,
    /// Unhurt (`'OK'`).
    Ok,
    /// Needs support (`'injured'`).
    Injured,
    /// Could not be saved (`'dead'`).
    Dead,
}

/// A location's condition, believed or real.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LocStatus {
    /// Not inspected yet (`UNK`).
    Unknown,
    /// Debris traps someone there (`'hasDebri'`).
    HasDebri,
    /// Nothing to clear (`'clear'`).
    Clear,
    /// Four manual problems write `'OK'` for a location; the methods treat
    /// it as anything but debris, so it acts like `Clear`.
    Ok,
}

/// The weather over a location (`state.weather`), which decides what a camera sees.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Weather {
    /// Every camera sees, at any altitude.
    Clear,
    /// Only the bottom camera, flying low.
    Rainy,
    /// Only the front camera, flying low.
    Foggy,
    /// Any camera, flying low.
    DustStorm,
}

/// A drone's altitude (`state.altitude`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Altitude {
    /// Flying high.
    High,
    /// Flying low.
    Low,
}

/// A drone's camera.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Camera {
    /// `'frontCamera'`.
    Front,
    /// `'bottomCamera'`.
    Bottom,
}

/// What a captured image shows (`{'loc': ..., 'person': ...}`): nothing
/// when the weather hid the ground.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Image {
    /// The location seen, if any.
    pub loc: Option<Loc>,
    /// The person seen there, if any.
    pub person: Option<Person>,
}

/// The state variables: the reference's `state`, split by what they are
/// about. Rigid facts (robot kinds, weather, who is really where) live in
/// the domain's [`crate::Map`]. As in the reference, the state holds the
/// real statuses too: the planner's rollouts read them.
#[derive(Debug, PartialEq, Serialize, Deserialize)]
pub struct State {
    /// Where each robot is, by robot index (`state.loc[r]`).
    pub loc: Vec<Loc>,
    /// Medicine units each robot carries (`state.hasMedicine`).
    pub medicine: Vec<u32>,
    /// Each robot's availability (`state.status[r]`).
    pub robot_status: Vec<RobotStatus>,
    /// Each person's believed health (`state.status[p]`).
    pub person_status: Vec<PersonStatus>,
    /// Each person's real health (`state.realStatus[p]`).
    pub person_real: Vec<PersonStatus>,
    /// Believed condition of locations (`state.status[l]`), sorted by location.
    pub loc_status: Vec<(Loc, LocStatus)>,
    /// Real condition of locations (`state.realStatus[l]`), sorted by location.
    pub loc_real: Vec<(Loc, LocStatus)>,
    /// Each robot's altitude, for drones (`state.altitude`).
    pub altitude: Vec<Option<Altitude>>,
    /// Each robot's last image (`state.currentImage`).
    pub image: Vec<Option<Image>>,
    /// The wheeled robot picked to help (`state.newRobot[1]`).
    pub new_robot: Option<Robot>,
}

// Field-wise clone_from: the planner resets a rollout's state with it.
opmodel::clone_reusing!(State {
    loc,
    medicine,
    robot_status,
    person_status,
    person_real,
    loc_status,
    loc_real,
    altitude,
    image,
    new_robot
});

/// A location's entry in a sorted table, if it has one.
pub fn lookup(table: &[(Loc, LocStatus)], at: Loc) -> Option<LocStatus> {
    table.binary_search_by_key(&at, |e| e.0).ok().map(|i| table[i].1)
}

/// Set a location's entry in a sorted table, adding it if needed.
pub fn assign(table: &mut Vec<(Loc, LocStatus)>, at: Loc, status: LocStatus) {
    match table.binary_search_by_key(&at, |e| e.0) {
        Ok(i) => table[i].1 = status,
        Err(i) => table.insert(i, (at, status)),
    }
}

/// The tasks (the reference's `declare_task`s), with their arguments.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Task {
    /// `moveTo(r, l)`.
    MoveTo { robot: Robot, to: Loc },
    /// `rescue(r, p)`.
    Rescue { robot: Robot, person: Person },
    /// `helpPerson(r, p)`.
    HelpPerson { robot: Robot, person: Person },
    /// `getSupplies(r)`.
    GetSupplies { robot: Robot },
    /// `survey(r, l)`.
    Survey { robot: Robot, at: Loc },
    /// `getRobot()`.
    GetRobot,
    /// `adjustAltitude(r)`.
    AdjustAltitude { robot: Robot },
}

/// The commands, with the reference's arguments.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Command {
    /// `fail()`: a method's way to give up (always fails).
    Fail,
    /// `deadEnd(p)`: the person could not be saved (marks them dead, fails).
    DeadEnd { person: Person },
    /// `moveEuclidean(r, l1, l2, dist)`: the straight path.
    MoveEuclidean { robot: Robot, from: Loc, to: Loc, dist: f64 },
    /// `moveCurved(r, l1, l2, dist)`: half a circle.
    MoveCurved { robot: Robot, from: Loc, to: Loc, dist: f64 },
    /// `moveManhattan(r, l1, l2, dist)`: along x, then along y.
    MoveManhattan { robot: Robot, from: Loc, to: Loc, dist: f64 },
    /// `fly(r, l1, l2)`.
    Fly { robot: Robot, from: Loc, to: Loc },
    /// `inspectPerson(r, p)`: learn the person's real health.
    InspectPerson { robot: Robot, person: Person },
    /// `giveSupportToPerson(r, p)`.
    GiveSupportToPerson { robot: Robot, person: Person },
    /// `inspectLocation(r, l)`: learn the location's real condition.
    InspectLocation { robot: Robot, at: Loc },
    /// `clearLocation(r, l)`: clear the debris.
    ClearLocation { robot: Robot, at: Loc },
    /// `replenishSupplies(r)`: five units of medicine, at the base.
    ReplenishSupplies { robot: Robot },
    /// `transfer(r1, r2)`: one unit of medicine from `from` to `to`.
    Transfer { from: Robot, to: Robot },
    /// `captureImage(r, camera, l)`.
    CaptureImage { robot: Robot, camera: Camera, at: Loc },
    /// `changeAltitude(r, newAltitude)`.
    ChangeAltitude { robot: Robot, to: Altitude },
}

impl Command {
    /// The reference's name of the command (the key of its duration tables).
    pub fn name(&self) -> &'static str {
        match self {
            Command::Fail => "fail",
            Command::DeadEnd { .. } => "deadEnd",
            Command::MoveEuclidean { .. } => "moveEuclidean",
            Command::MoveCurved { .. } => "moveCurved",
            Command::MoveManhattan { .. } => "moveManhattan",
            Command::Fly { .. } => "fly",
            Command::InspectPerson { .. } => "inspectPerson",
            Command::GiveSupportToPerson { .. } => "giveSupportToPerson",
            Command::InspectLocation { .. } => "inspectLocation",
            Command::ClearLocation { .. } => "clearLocation",
            Command::ReplenishSupplies { .. } => "replenishSupplies",
            Command::Transfer { .. } => "transfer",
            Command::CaptureImage { .. } => "captureImage",
            Command::ChangeAltitude { .. } => "changeAltitude",
        }
    }

    /// Whether it is a wheeled move, whose cost is a function of its
    /// distance (the moves after which the reference reseeds its world).
    pub fn is_wheeled_move(&self) -> bool {
        matches!(
            self,
            Command::MoveEuclidean { .. }
                | Command::MoveCurved { .. }
                | Command::MoveManhattan { .. }
        )
    }
}

/// What the simulated robots report: each state variable a command changed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Observation {
    /// The robot is at this location.
    RobotAt { robot: Robot, at: Loc },
    /// The robot carries this much medicine.
    Medicine { robot: Robot, units: u32 },
    /// The person's believed health.
    PersonStatus { person: Person, status: PersonStatus },
    /// The person's real health.
    PersonReal { person: Person, status: PersonStatus },
    /// The location's believed condition.
    LocStatus { at: Loc, status: LocStatus },
    /// The location's real condition.
    LocReal { at: Loc, status: LocStatus },
    /// The drone's altitude.
    Altitude { robot: Robot, altitude: Altitude },
    /// The drone's last image.
    Image { robot: Robot, image: Image },
}

/// Method parameters: every rescue method's arguments are its task's, so
/// there is only the default.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Params {
    /// No parameters of its own.
    #[default]
    Default,
}
