//! A problem's rigid facts (the reference's `rv` and the state variables
//! no command changes) and its duration tables.

use crate::types::{Command, Loc, Person, Point, Robot, RobotKind, Weather};
use serde::{Deserialize, Serialize};

/// A robot's name and kind.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RobotInfo {
    /// The reference's name (`w1`, `a1`).
    pub name: String,
    /// Wheeled or drone (`state.robotType`, which no command changes).
    pub kind: RobotKind,
}

/// A person's name and where they are (`state.loc[p]`, which never changes).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PersonInfo {
    /// The reference's name (`p1`).
    pub name: String,
    /// Where the person is (five manual problems name a person without a
    /// location; the reference fails with a KeyError where it is needed).
    pub at: Option<Loc>,
}

/// One entry of a duration table: a number of ticks, or the move's distance
/// (the reference's `GetCostOfMove`, which returns its `dist` argument).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Duration {
    /// A fixed figure.
    Fixed(f64),
    /// The distance the move command carries.
    Distance(DistanceWord),
}

/// The word `"distance"` in a duration table.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DistanceWord {
    /// The move's own distance.
    Distance,
}

/// A duration table (`DURATION.COUNTER` or `DURATION.TIME`), by the
/// reference's command names; a command without an entry has none.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "camelCase")]
pub struct Durations {
    /// `giveSupportToPerson`.
    pub give_support_to_person: Option<Duration>,
    /// `clearLocation`.
    pub clear_location: Option<Duration>,
    /// `inspectPerson`.
    pub inspect_person: Option<Duration>,
    /// `moveEuclidean`.
    pub move_euclidean: Option<Duration>,
    /// `moveCurved`.
    pub move_curved: Option<Duration>,
    /// `moveManhattan`.
    pub move_manhattan: Option<Duration>,
    /// `fly`.
    pub fly: Option<Duration>,
    /// `inspectLocation`.
    pub inspect_location: Option<Duration>,
    /// `transfer`.
    pub transfer: Option<Duration>,
    /// `replenishSupplies`.
    pub replenish_supplies: Option<Duration>,
    /// `captureImage`.
    pub capture_image: Option<Duration>,
    /// `changeAltitude`.
    pub change_altitude: Option<Duration>,
    /// `deadEnd`.
    pub dead_end: Option<Duration>,
}

impl Durations {
    /// The table's entry for a command (`fail` has none in any problem).
    pub fn entry(&self, command: &Command) -> Option<Duration> {
        match command {
            Command::Fail => None,
            Command::DeadEnd { .. } => self.dead_end,
            Command::MoveEuclidean { .. } => self.move_euclidean,
            Command::MoveCurved { .. } => self.move_curved,
            Command::MoveManhattan { .. } => self.move_manhattan,
            Command::Fly { .. } => self.fly,
            Command::InspectPerson { .. } => self.inspect_person,
            Command::GiveSupportToPerson { .. } => self.give_support_to_person,
            Command::InspectLocation { .. } => self.inspect_location,
            Command::ClearLocation { .. } => self.clear_location,
            Command::ReplenishSupplies { .. } => self.replenish_supplies,
            Command::Transfer { .. } => self.transfer,
            Command::CaptureImage { .. } => self.capture_image,
            Command::ChangeAltitude { .. } => self.change_altitude,
        }
    }

    /// The figure for a command: its entry, the distance for a move's
    /// `"distance"`, 0 without an entry (the reference raises a KeyError
    /// there; only manual problems lack entries, see the README).
    pub fn of(&self, command: &Command) -> f64 {
        match self.entry(command) {
            Some(Duration::Fixed(x)) => x,
            Some(Duration::Distance(_)) => match command {
                Command::MoveEuclidean { dist, .. }
                | Command::MoveCurved { dist, .. }
                | Command::MoveManhattan { dist, .. } => *dist,
                // A `"distance"` for a command without one is refused when
                // the problem is read (`Problem::validate`).
                _ => 0.0,
            },
            None => 0.0,
        }
    }
}

/// What a problem fixes for a whole run.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Map {
    /// Every robot, by index ([`Robot`]).
    pub robots: Vec<RobotInfo>,
    /// Every person, by index ([`Person`]).
    pub persons: Vec<PersonInfo>,
    /// `rv.WHEELEDROBOTS`, in the order the reference iterates it.
    pub wheeled: Vec<Robot>,
    /// `rv.OBSTACLES`.
    pub obstacles: Vec<Point>,
    /// `state.realPerson`: who is really at a location, sorted by location.
    pub real_person: Vec<(Loc, Person)>,
    /// `state.weather`, sorted by location.
    pub weather: Vec<(Loc, Weather)>,
    /// `DURATION.COUNTER`: what the reference books as each command's cost
    /// and advances its clock by (its default `Counter` mode).
    pub counter: Durations,
    /// `DURATION.TIME`, if the file has one (read only in the reference's
    /// `Clock` mode; kept for completeness).
    pub time: Option<Durations>,
}

impl Map {
    /// Who really is at `at`, if anyone.
    pub fn real_person_at(&self, at: Loc) -> Option<Person> {
        self.real_person.binary_search_by_key(&at, |e| e.0).ok().map(|i| self.real_person[i].1)
    }

    /// The weather over `at`, if the problem gives one.
    pub fn weather_at(&self, at: Loc) -> Option<Weather> {
        self.weather.binary_search_by_key(&at, |e| e.0).ok().map(|i| self.weather[i].1)
    }

    /// The robot's kind.
    pub fn kind(&self, r: Robot) -> RobotKind {
        self.robots[r.0 as usize].kind
    }

    /// The robot's name.
    pub fn robot_name(&self, r: Robot) -> &str {
        &self.robots[r.0 as usize].name
    }

    /// Where the person is, if the problem says.
    pub fn person_at(&self, p: Person) -> Option<Loc> {
        self.persons[p.0 as usize].at
    }
}
