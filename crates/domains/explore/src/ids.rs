//! The domain's vocabulary: robots, locations, things and activities, by
//! index into a problem's name tables (the [`crate::Terrain`]).

use serde::{Deserialize, Serialize};

/// A robot (a rover or the UAV), by index into the problem's robot list.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Robot(pub u8);

/// A location of the map, by index into its location list.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Loc(pub u8);

/// A thing robots carry (the charger, an equipment, another object), by
/// index into the problem's thing list.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Thing(pub u8);

/// What a robot can do at a location with the right equipment (the
/// reference's commands `survey`, `monitor`, `screen`, `sample`, `process`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Activity {
    /// The only activity the UAV can do.
    Survey,
    /// Rovers only.
    Monitor,
    /// Rovers only.
    Screen,
    /// Rovers only.
    Sample,
    /// Rovers only.
    Process,
}

impl Activity {
    /// Every activity, in the reference's order.
    pub const ALL: [Activity; 5] = [
        Activity::Survey,
        Activity::Monitor,
        Activity::Screen,
        Activity::Sample,
        Activity::Process,
    ];

    /// Its index in [`Activity::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }

    /// The reference's name for it (its command's name too).
    pub fn name(self) -> &'static str {
        match self {
            Activity::Survey => "survey",
            Activity::Monitor => "monitor",
            Activity::Screen => "screen",
            Activity::Sample => "sample",
            Activity::Process => "process",
        }
    }

    /// The chance its command succeeds when it runs (the reference's
    /// `commandProb` in `env_explore.py`).
    pub fn p_success(self) -> f64 {
        match self {
            Activity::Survey => 0.95,
            Activity::Monitor => 0.99,
            Activity::Screen => 0.98,
            Activity::Sample => 0.97,
            Activity::Process => 0.99,
        }
    }
}

/// Where a thing is: lying at a location, or with a robot (the reference's
/// `state.pos`, whose values are location or robot names).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Where {
    /// At a location.
    At(Loc),
    /// Carried by a robot.
    With(Robot),
}
