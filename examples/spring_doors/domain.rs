//! # Spring doors: a third example domain, after the RAE/UPOM benchmarks
//!
//! Robots carry objects between rooms. Rooms are joined by open passages or
//! by doors. A door must be unlatched before anyone can pass it. An
//! *ordinary* door then stays open; a *spring* door swings shut unless a
//! robot holds it. Each robot has one arm: it can carry an object or hold a
//! door, not both. So a robot with a load at a spring door needs a second
//! robot to hold it, and an empty-handed robot must unlatch and hold it
//! itself. Which doors are spring doors is not known at the start: the
//! planner weighs the cheap "it is probably ordinary" methods against the
//! safe "hold it" ones. Unlatching can fail.
//!
//! This follows the spring-door domain (SD) of Patra et al.'s RAE and UPOM
//! benchmarks (the `domain_springDoor.py` of `patras91/rae_release` and of
//! `sunandita/ICAPS_Summer_School_RAE_2020`), written anew in this
//! workspace's terms: the tasks `fetch`, `moveTo`, `moveThroughDoorway` and
//! `unlatch` and the four doorway methods (ordinary/spring, with/without a
//! load) are theirs; the routes as method parameters, the reward and the
//! heuristic are ours.
//!
//! Files: this one holds the vocabulary, state, tasks, commands, the
//! expert's estimates and the `Domain` impl; `methods.rs` the refinement
//! methods; `problems.rs` the layouts, problem files and their checks;
//! `world.rs` the simulated truth; `generate.rs` the problem generator.

// The problem generator: tests/generated_domains.rs uses it, the example
// program and tests/spring_doors.rs do not.
#[allow(dead_code)]
#[path = "generate.rs"]
pub mod generate;
// The estimates declared for calibration from run logs
// (tests/calibrate_spring_doors.rs); the other includers do not use it.
#[allow(dead_code)]
#[path = "calibration.rs"]
pub mod calibration;
#[path = "methods.rs"]
mod methods;
#[path = "physics.rs"]
mod physics;
#[path = "problems.rs"]
mod problems;
#[path = "world.rs"]
mod world;

pub use physics::step;
pub use problems::*;
pub use world::*;

use std::sync::Arc;

use opmodel::{Decay, Domain, Label, Method, Rng, Sampled, Seconds, Utility};
use serde::{Deserialize, Serialize};

// ---------------------------------------------------------------------------
// 1. Vocabulary
// ---------------------------------------------------------------------------

/// A room (the published problems number them from 1; so do we).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Loc(pub u8);
/// A robot, by index.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Robot(pub u8);
/// A door, by index.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct DoorId(pub u8);
/// An object, by index.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Obj(pub u8);

// ---------------------------------------------------------------------------
// 2. State
// ---------------------------------------------------------------------------

/// What a robot's one arm is doing.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Load {
    /// Nothing.
    Free,
    /// Carrying an object.
    Carrying(Obj),
    /// Holding a door open.
    Holding(DoorId),
}

/// A robot: where it is and what its arm does.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Bot {
    /// Its room.
    pub at: Loc,
    /// Its arm.
    pub load: Load,
}

/// How a door stands.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Status {
    /// Latched shut: unlatch it first.
    Closed,
    /// Unlatched and not held: an ordinary door stays so, a spring door
    /// swings shut on whoever tries to pass.
    Ajar,
    /// Held open by a robot: anyone may pass.
    Held(Robot),
}

/// What kind of door it is (the belief starts `Unknown`, as in the
/// published problems' `doorType = UNK`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Kind {
    /// Not found out yet: the model samples it from [`Model::p_spring`].
    Unknown,
    /// Closes unless held.
    Spring,
    /// Stays open once unlatched.
    Ordinary,
}

/// A door: how it stands and what the robots know of its kind.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Door {
    /// How it stands.
    pub status: Status,
    /// Its kind, as far as known.
    pub kind: Kind,
}

/// Where an object is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Place {
    /// Lying in a room.
    In(Loc),
    /// In a robot's arm.
    With(Robot),
}

/// An object and where it should go.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Item {
    /// Where it is.
    pub at: Place,
    /// Where it must go.
    pub goal: Loc,
    /// What putting it down there earns.
    pub reward: f64,
}

/// The state variables.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct State {
    /// Indexed by [`Robot`].
    pub robots: Vec<Bot>,
    /// Indexed by [`DoorId`].
    pub doors: Vec<Door>,
    /// Indexed by [`Obj`].
    pub items: Vec<Item>,
}

impl State {
    /// Robot `r` (panics on a bad index: `check_*` hooks are not written
    /// for this example; problems come from this program or from files
    /// that [`Problem::check`] accepted).
    pub fn bot(&self, r: Robot) -> Bot {
        self.robots[r.0 as usize]
    }
    /// Door `d`.
    pub fn door(&self, d: DoorId) -> Door {
        self.doors[d.0 as usize]
    }
    /// Object `o`.
    pub fn item(&self, o: Obj) -> &Item {
        &self.items[o.0 as usize]
    }
}

// ---------------------------------------------------------------------------
// 3. Tasks, commands, params, observations
// ---------------------------------------------------------------------------

/// Tasks (the published domain's `fetch`, `moveTo`, `moveThroughDoorway`,
/// `unlatch`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Task {
    /// Bring object `item` to its goal room with robot `robot` (the root).
    Fetch { robot: Robot, item: Obj },
    /// Get `robot` to room `to`.
    MoveTo { robot: Robot, to: Loc },
    /// Get `robot` through `door` into room `to`.
    Doorway { robot: Robot, door: DoorId, to: Loc },
    /// Unlatch `door` (the robot's arm must be free).
    Unlatch { robot: Robot, door: DoorId },
}

/// How to work a latch (the published domain has two unlatch commands,
/// `unlatch1` and `unlatch2`, with success rates 0.8 and 0.5).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Technique {
    /// Turn the handle: slower, reliable.
    Handle,
    /// Shove the push bar: quicker, often bounces back.
    Shove,
}

/// Commands.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Command {
    /// Drive along a passage without a door.
    Move { robot: Robot, to: Loc },
    /// Unlatch a closed door.
    Unlatch { robot: Robot, door: DoorId, how: Technique },
    /// Hold an unlatched door open (the arm must be free).
    Hold { robot: Robot, door: DoorId },
    /// Go through a door (with or without a load).
    Pass { robot: Robot, door: DoorId, to: Loc },
    /// Let go of a held door.
    Release { robot: Robot, door: DoorId },
    /// Pick an object up.
    Take { robot: Robot, item: Obj },
    /// Put the carried object down.
    Put { robot: Robot, item: Obj },
}

/// Method arguments a task does not bind.
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Params {
    /// No arguments.
    #[default]
    None,
    /// `via`: the rooms to drive through.
    Route(Vec<Loc>),
    /// `helper_holds`: which robot holds the door.
    Helper(Robot),
    /// `unlatch`: how.
    Technique(Technique),
}

/// What the robots report.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Observation {
    /// A robot's room and arm.
    Robot(Robot, Bot),
    /// How a door stands.
    Door(DoorId, Status),
    /// A door was found to be of this kind (reported by a pass).
    Kind(DoorId, Kind),
    /// Where an object is.
    Item(Obj, Place),
}

/// A pass failed because the spring door swung shut.
pub const SPRUNG: Label = Label(2);

// ---------------------------------------------------------------------------
// 4. The expert's estimates
// ---------------------------------------------------------------------------

/// Durations (seconds) and probabilities the planner samples from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Model {
    /// Driving along a passage (published: `move` 7 s in the auto problems).
    pub move_s: f64,
    /// Unlatching, by technique (published: 5 s for both; the shove's 3 s is ours).
    pub unlatch_s: [f64; 2],
    /// Holding (published 2 s), passing (3 s), releasing (2 s).
    pub hold_s: f64,
    pub pass_s: f64,
    pub release_s: f64,
    /// Taking and putting (published 2 s each).
    pub take_s: f64,
    pub put_s: f64,
    /// A move succeeds (published 0.95).
    pub p_move: f64,
    /// Unlatching succeeds, by technique (published 0.8 and 0.5).
    pub p_unlatch: [f64; 2],
    /// An unseen door is a spring door (published planning mode: a fair coin).
    pub p_spring: f64,
    /// Nominal time of crossing a door, to order routes (ours).
    pub door_s: f64,
}

impl Default for Model {
    fn default() -> Self {
        Model {
            move_s: 7.0,
            unlatch_s: [5.0, 3.0],
            hold_s: 2.0,
            pass_s: 3.0,
            release_s: 2.0,
            take_s: 2.0,
            put_s: 2.0,
            p_move: 0.95,
            p_unlatch: [0.8, 0.5],
            p_spring: 0.5,
            door_s: 12.0,
        }
    }
}

/// The utility: the decayed reward, 10 per object delivered, 80 % of it
/// halving every ~70 s, nothing after 15 minutes (ours: the published runs
/// scored efficiency, which cannot tell a half-done fetch from none).
pub const DECAY: Decay = Decay { c1: 0.2, c2: 0.8, k: 0.01, eta: Seconds(900.0) };

/// The utility the planner maximises and the runs report.
pub fn utility() -> Utility {
    Utility::decayed(DECAY).expect("valid decay")
}

// ---------------------------------------------------------------------------
// 5. The domain
// ---------------------------------------------------------------------------

/// The domain: one layout, the estimates and the methods built from them.
pub struct SpringDoors {
    layout: Arc<Layout>,
    model: Arc<Model>,
    methods: Vec<Method<SpringDoors>>,
}

impl SpringDoors {
    /// The map.
    pub fn layout(&self) -> &Layout {
        &self.layout
    }
    /// The estimates.
    #[allow(dead_code)] // read by tests/spring_doors.rs, not by the example program
    pub fn estimates(&self) -> &Model {
        &self.model
    }
}

impl Domain for SpringDoors {
    type State = State;
    type Task = Task;
    type Command = Command;
    type Params = Params;
    type Observation = Observation;

    fn methods(&self) -> &[Method<SpringDoors>] {
        &self.methods
    }

    fn model(&self, c: &Command, s: &mut State, rng: &mut Rng) -> Sampled {
        step(&self.layout, &self.model, c, s, rng)
    }

    /// Putting an object down in its goal room earns its reward.
    fn reward(&self, c: &Command, ok: bool, after: &State) -> f64 {
        match c {
            Command::Put { item, .. } if ok => {
                let it = after.item(*item);
                if matches!(it.at, Place::In(r) if r == it.goal) {
                    it.reward
                } else {
                    0.0
                }
            }
            _ => 0.0,
        }
    }

    fn observe(&self, s: &mut State, seen: &Observation) {
        match *seen {
            Observation::Robot(r, b) => s.robots[r.0 as usize] = b,
            Observation::Door(d, st) => s.doors[d.0 as usize].status = st,
            Observation::Kind(d, k) => s.doors[d.0 as usize].kind = k,
            Observation::Item(o, p) => s.items[o.0 as usize].at = p,
        }
    }

    fn task_class(&self, t: &Task) -> Option<u16> {
        Some(match t {
            Task::Fetch { .. } => 0,
            Task::MoveTo { .. } => 1,
            Task::Doorway { .. } => 2,
            Task::Unlatch { .. } => 3,
        })
    }

    /// A rollout cut at the depth limit is credited with the non-decaying
    /// share of each object not delivered yet, half of it if nobody carries it.
    fn heuristic(&self, _root: &Task, _task: &Task, s: &State) -> f64 {
        s.items
            .iter()
            .filter(|it| it.at != Place::In(it.goal))
            .map(|it| {
                let progress = if matches!(it.at, Place::With(_)) { 1.0 } else { 0.5 };
                it.reward * DECAY.c1 * progress
            })
            .sum()
    }
}
