//! # A delivery robot: a second domain, written as a walk-through
//!
//! A robot in a small office building carries parcels from the mailroom to
//! their recipients. Some doors may be locked (the robot only finds out when
//! it gets there), the lab door has a key-card reader that sometimes rejects
//! the card, and driving drains a battery that has to be recharged at one of
//! two docks. The planner must weigh a short route through a door that is
//! probably locked against longer ones that are probably open, and keep an
//! eye on the battery.
//!
//! ```text
//!   +----------+      Shortcut: 20 s, locked after hours (80%)     +----------+
//!   | Mailroom |---------------------------------------------------|  Office  |
//!   |  (dock)  |                                                   |          |
//!   +----------+                                                   +----------+
//!        |                                                           |      |
//!        | MailroomLobby: 10 s                          LabOffice: 20 s     |
//!        |                                                           |      |
//!   +-----------+   LobbyLab: 10 s, card reader, locked (60%)  +---------+  |
//!   |   Lobby   |----------------------------------------------|   Lab   |  |
//!   |(reception)|                                              +---------+  |
//!   +-----------+                                                           |
//!        |                                                                  |
//!        | LobbyCorridor: 10 s                    CorridorOffice: 15 s (5%) |
//!        |                                                                  |
//!   +----------+                                                            |
//!   | Corridor |------------------------------------------------------------+
//!   |  (dock)  |
//!   +----------+
//! ```
//!
//! From the mailroom, the routes to the office are enumerated shortest
//! first: the shortcut (20 s), the corridor (35 s), the lab (40 s). The
//! shortcut is probably locked, and a locked door costs 30 s of waiting
//! before the robot gives up on it; the corridor is the best bet, which is
//! what the planner finds and an actor taking the first instance misses.
//!
//! The building is data, a [`Map`]; the drawing is [`Map::shipped`]. The
//! scenario generator (`generate.rs`) draws others, with 3 to 8 rooms.
//!
//! How to read this domain (the order a newcomer would write it in; this
//! file holds 2-4 and 6, `world.rs` holds 1 and 7, `methods.rs` holds 5,
//! `check.rs` what data from files and the robot may say; `sim.rs` holds
//! scenario files and the simulated building, `generate.rs` the
//! generator):
//!
//! 1. the world's vocabulary and the building: [`Room`], [`Door`],
//!    [`Charger`], [`Package`], [`Map`];
//! 2. the state variables ([`State`]): where the robot is, its battery,
//!    what it believes about each door, where each parcel is;
//! 3. tasks ([`Task`]), commands ([`Command`]), method arguments ([`Params`])
//!    and what the robot reports ([`Observation`]);
//! 4. the expert's estimates ([`Model`], and each door's odds in its
//!    [`DoorSpec`]): costs and probabilities that the planner's command
//!    models sample from;
//! 5. the refinement methods ([`Delivery::new`]) and their bodies: plain Rust
//!    functions over a [`Context`](opmodel::Context), the same code for acting
//!    and planning;
//! 6. the [`Domain`] implementation: command models, reward, observations,
//!    and the depth cut-off heuristic;
//! 7. the utility ([`utility`]) and the default scenario ([`scenario`]).

#[path = "check.rs"]
pub mod check;
#[path = "methods.rs"]
mod methods;
#[path = "world.rs"]
mod world;
// Scenario files, the simulated building and the generator: the example
// program and tests/generated_domains.rs use them, the other files that
// include this one (tests, the bench) do not.
#[allow(dead_code)]
#[path = "generate.rs"]
pub mod generate;
#[allow(dead_code)]
#[path = "sim.rs"]
pub mod sim;
// The estimates declared for calibration from run logs (tests/calibrate_delivery.rs).
#[allow(dead_code)]
#[path = "calibration.rs"]
pub mod calibration;

// The building, the utility and the scenario (parts 1 and 7) are part of this API.
pub use world::*;

use std::sync::Arc;

use opmodel::{Domain, Invalid, Label, Method, MethodId, Rng, Sampled};
use serde::{Deserialize, Serialize};

// ---------------------------------------------------------------------------
// 2. State variables
// ---------------------------------------------------------------------------

/// What the robot knows about a door.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum DoorState {
    /// Not seen yet: the planner samples it from [`DoorSpec::p_locked`].
    Unknown,
    /// Seen open (or unlocked by the robot).
    Open,
    /// Found locked.
    Locked,
}

/// Where a parcel is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Place {
    /// Lying in a room.
    In(Room),
    /// On the robot.
    Carried,
}

/// A parcel to deliver.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Parcel {
    /// Which one.
    pub package: Package,
    /// Where it is now.
    pub at: Place,
    /// Where it must go.
    pub destination: Room,
    /// What delivering it is worth (before the utility's time decay).
    pub reward: f64,
}

impl Parcel {
    /// Whether it lies at its destination (or was left at the `reception`
    /// desk, where a human takes over).
    pub fn done(&self, reception: Room) -> bool {
        matches!(self.at, Place::In(room) if room == self.destination || room == reception)
    }
}

/// The state variables. The planner works on copies of it; the actor keeps
/// it up to date from the robot's [`Observation`]s.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct State {
    /// The room the robot is in.
    pub robot: Room,
    /// Battery charge, in percent (0 to 100).
    pub battery: f64,
    /// The dock the robot is plugged into, if any.
    pub docked: Option<Charger>,
    /// What the robot knows about each door, in the order of [`Map::doors`].
    pub doors: Vec<DoorState>,
    /// The parcels.
    pub parcels: Vec<Parcel>,
}

impl State {
    /// What the robot knows about `door` of `map` (`Unknown` for a door
    /// that is not on it).
    pub fn door(&self, map: &Map, door: Door) -> DoorState {
        map.index(door).and_then(|i| self.doors.get(i)).copied().unwrap_or(DoorState::Unknown)
    }

    /// Record what the robot learnt about `door` of `map` (nothing for a
    /// door that is not on it).
    pub fn set_door(&mut self, map: &Map, door: Door, state: DoorState) {
        if let Some(d) = map.index(door).and_then(|i| self.doors.get_mut(i)) {
            *d = state;
        }
    }

    /// The parcel `package`, if it is part of this scenario.
    pub fn parcel(&self, package: Package) -> Option<&Parcel> {
        self.parcels.iter().find(|p| p.package == package)
    }

    /// The parcel `package`, to change it.
    pub fn parcel_mut(&mut self, package: Package) -> Option<&mut Parcel> {
        self.parcels.iter_mut().find(|p| p.package == package)
    }

    /// The parcel on the robot, if any (it carries one at a time).
    pub fn carrying(&self) -> Option<Package> {
        self.parcels.iter().find(|p| p.at == Place::Carried).map(|p| p.package)
    }
}

// ---------------------------------------------------------------------------
// 3. Tasks, commands, method arguments, observations
// ---------------------------------------------------------------------------

/// What the robot can be asked to do (the root task is a `Deliver`; the rest
/// are sub-tasks that bodies ask for).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Task {
    /// Get a parcel to where it belongs.
    Deliver(Package),
    /// Drive to a room.
    GoTo(Room),
    /// Get through a door, from the side the robot is on.
    Pass(Door),
    /// Top the battery up at some dock.
    Recharge,
}

/// The robot's low-level routines.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Command {
    /// Drive through a door to its other side (fails if it is locked).
    Move(Door),
    /// Swipe the key card at a door's reader (the reader may reject it).
    Unlock(Door),
    /// Pick a parcel up in the robot's room.
    Pick(Package),
    /// Put the carried parcel down in the robot's room.
    Drop(Package),
    /// Plug into a dock in the robot's room (may miss the contacts).
    Dock(Charger),
    /// Charge to full while docked.
    Charge(Charger),
}

/// The values of method arguments that a task does not bind (the paper's
/// `params:`). One enum for the whole domain: each method uses one variant.
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Params {
    /// The method has no arguments of its own.
    #[default]
    None,
    /// Which route to take (`via`).
    Route(Route),
    /// Which dock to use (`charge_at`).
    Charger(Charger),
}

/// A fact the robot reports when a command ends; the actor adopts it with
/// [`Domain::observe`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Observation {
    /// The robot is in this room.
    RobotIn(Room),
    /// Battery charge, in percent.
    Battery(f64),
    /// The dock the robot is plugged into, if any.
    Docked(Option<Charger>),
    /// A door was seen open or found locked.
    Door(Door, DoorState),
    /// A parcel is here.
    Parcel(Package, Place),
}

/// Outcome label of a command that failed because a door is locked.
pub const LOCKED: Label = Label(2);
/// Outcome label of a move that failed because the battery ran flat.
pub const FLAT: Label = Label(3);

// ---------------------------------------------------------------------------
// 4. The expert's estimates
// ---------------------------------------------------------------------------

/// The planner's model of the robot: costs in seconds, success
/// probabilities, battery use (the doors' odds are the [`Map`]'s). These are
/// estimates; the real (or simulated) world may differ, which is the point
/// of acting with a planner.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Model {
    /// Chance that a grasp works.
    pub p_pick: f64,
    /// Chance that docking finds the contacts.
    pub p_dock: f64,
    /// Time lost finding a door locked (drive up, wait for the opener).
    pub locked_s: f64,
    /// Time of a card swipe.
    pub unlock_s: f64,
    /// Time of a pick.
    pub pick_s: f64,
    /// Time of a drop.
    pub drop_s: f64,
    /// Time of a docking manoeuvre.
    pub dock_s: f64,
    /// Battery used per second of driving, in percent (nominal).
    pub drain_per_s: f64,
    /// The actual drain is the nominal one times a factor drawn uniformly
    /// from this range (load, floor, ramps).
    pub drain_spread: (f64, f64),
    /// Charging speed, percent per second.
    pub charge_per_s: f64,
    /// Charge a route must leave to reach a dock afterwards (percent).
    pub reserve: f64,
    /// Below this charge, `recharge_first` is worth considering.
    pub low_battery: f64,
    /// Share of a parcel's reward earned by leaving it at the reception desk.
    pub reception_share: f64,
    /// Share of an undelivered parcel's reward that a rollout cut off at the
    /// depth limit is credited with (the utility's non-decaying share `c1`:
    /// the least a late delivery is worth).
    pub heuristic_share: f64,
}

impl Default for Model {
    fn default() -> Self {
        Model {
            p_pick: 0.95,
            p_dock: 0.9,
            locked_s: 30.0,
            unlock_s: 4.0,
            pick_s: 8.0,
            drop_s: 5.0,
            dock_s: 10.0,
            drain_per_s: 0.5,
            drain_spread: (0.9, 1.3),
            charge_per_s: 2.0,
            reserve: 10.0,
            low_battery: 40.0,
            reception_share: 0.3,
            heuristic_share: DECAY.c1,
        }
    }
}

impl Model {
    /// Nominal battery use of a route on `map` (what preconditions reason with).
    pub fn drain(&self, map: &Map, route: &[Door]) -> f64 {
        map.route_seconds(route) * self.drain_per_s
    }

    /// Charge needed to set out on `route` towards `target`: its drain plus
    /// the reserve, unless the route ends at a dock (then no reserve).
    pub fn needed(&self, map: &Map, route: &[Door], target: Room) -> f64 {
        let reserve = if map.charger_in(target).is_some() { 0.0 } else { self.reserve };
        self.drain(map, route) + reserve
    }
}

/// Whether `route` avoids every door known to be locked.
pub fn usable(map: &Map, route: &[Door], state: &State) -> bool {
    route.iter().all(|&d| state.door(map, d) != DoorState::Locked)
}

// ---------------------------------------------------------------------------
// 5. Refinement methods (the type here; the methods and bodies in `methods.rs`)
// ---------------------------------------------------------------------------

/// The domain: the building, the expert's model and the methods built from them.
pub struct Delivery {
    map: Arc<Map>,
    model: Model,
    methods: Vec<Method<Delivery>>,
}

/// How often a body tries a grasp (or a docking) before it gives up.
pub const TRIES: usize = 2;

// ---------------------------------------------------------------------------
// 6. The domain: command models, reward, observations, heuristic
// ---------------------------------------------------------------------------

impl Domain for Delivery {
    type State = State;
    type Task = Task;
    type Command = Command;
    type Params = Params;
    type Observation = Observation;

    fn methods(&self) -> &[Method<Delivery>] {
        &self.methods
    }

    fn task_class(&self, task: &Task) -> Option<u16> {
        // Every method refines a whole variant.
        Some(match task {
            Task::Deliver(_) => 0,
            Task::GoTo(_) => 1,
            Task::Pass(_) => 2,
            Task::Recharge => 3,
        })
    }

    /// The planner's model of each command: check its preconditions on the
    /// state (a command that cannot run fails at once, costing nothing),
    /// sample an outcome, apply its effects, say what it cost.
    fn model(&self, command: &Command, s: &mut State, rng: &mut Rng) -> Sampled {
        let (m, map) = (&self.model, &*self.map);
        match *command {
            Command::Move(door) => {
                let Some(spec) = map.door(door) else { return Sampled::failure(0.0) };
                let Some(to) = spec.other_side(s.robot) else { return Sampled::failure(0.0) };
                if s.battery <= 0.0 {
                    return Sampled::failure(0.0).labelled(FLAT);
                }
                // An unseen door is sampled now: this is where the planner
                // weighs a short route against a probably locked door.
                if s.door(map, door) == DoorState::Unknown {
                    let locked = rng.chance(spec.p_locked);
                    s.set_door(map, door, if locked { DoorState::Locked } else { DoorState::Open });
                }
                if s.door(map, door) == DoorState::Locked {
                    return Sampled::failure(m.locked_s).labelled(LOCKED);
                }
                let seconds = spec.seconds;
                let drain =
                    seconds * m.drain_per_s * rng.uniform(m.drain_spread.0, m.drain_spread.1);
                s.docked = None;
                if drain > s.battery {
                    // Ran flat half way: stuck on this side.
                    s.battery = 0.0;
                    return Sampled::failure(seconds / 2.0).labelled(FLAT);
                }
                s.battery -= drain;
                s.robot = to;
                Sampled::success(seconds)
            }
            Command::Unlock(door) => {
                let Some(spec) = map.door(door) else { return Sampled::failure(0.0) };
                if spec.other_side(s.robot).is_none() || !spec.card_reader {
                    return Sampled::failure(0.0);
                }
                if s.door(map, door) == DoorState::Unknown {
                    let locked = rng.chance(spec.p_locked);
                    s.set_door(map, door, if locked { DoorState::Locked } else { DoorState::Open });
                }
                if s.door(map, door) == DoorState::Open || rng.chance(spec.p_unlock) {
                    s.set_door(map, door, DoorState::Open);
                    Sampled::success(m.unlock_s)
                } else {
                    Sampled::failure(m.unlock_s).labelled(LOCKED)
                }
            }
            Command::Pick(package) => {
                let here = s.parcel(package).is_some_and(|p| p.at == Place::In(s.robot));
                if !here || s.carrying().is_some() {
                    return Sampled::failure(0.0);
                }
                if !rng.chance(m.p_pick) {
                    return Sampled::failure(m.pick_s);
                }
                if let Some(p) = s.parcel_mut(package) {
                    p.at = Place::Carried;
                }
                Sampled::success(m.pick_s)
            }
            Command::Drop(package) => {
                if s.carrying() != Some(package) {
                    return Sampled::failure(0.0);
                }
                let room = s.robot;
                if let Some(p) = s.parcel_mut(package) {
                    p.at = Place::In(room);
                }
                Sampled::success(m.drop_s)
            }
            Command::Dock(dock) => {
                if map.dock_room(dock) != Some(s.robot) {
                    return Sampled::failure(0.0);
                }
                if s.docked == Some(dock) {
                    return Sampled::success(0.0);
                }
                if rng.chance(m.p_dock) {
                    s.docked = Some(dock);
                    Sampled::success(m.dock_s)
                } else {
                    Sampled::failure(m.dock_s)
                }
            }
            Command::Charge(dock) => {
                if s.docked != Some(dock) {
                    return Sampled::failure(0.0);
                }
                let seconds = ((100.0 - s.battery) / m.charge_per_s).max(1.0);
                s.battery = 100.0;
                Sampled::success(seconds)
            }
        }
    }

    /// A parcel put down at its destination earns its reward; left at the
    /// reception desk, a share of it. Nothing else earns anything.
    fn reward(&self, command: &Command, ok: bool, after: &State) -> f64 {
        let Command::Drop(package) = command else { return 0.0 };
        let Some(p) = after.parcel(*package).filter(|_| ok) else { return 0.0 };
        match p.at {
            Place::In(room) if room == p.destination => p.reward,
            Place::In(room) if room == self.map.reception => p.reward * self.model.reception_share,
            _ => 0.0,
        }
    }

    fn observe(&self, s: &mut State, seen: &Observation) {
        match *seen {
            Observation::RobotIn(room) => s.robot = room,
            Observation::Battery(b) => s.battery = b.clamp(0.0, 100.0),
            Observation::Docked(d) => s.docked = d,
            Observation::Door(door, state) => s.set_door(&self.map, door, state),
            Observation::Parcel(package, at) => {
                if let Some(p) = s.parcel_mut(package) {
                    p.at = at;
                }
            }
        }
    }

    /// Rooms, doors and docks of the map, battery in [0, 100] %, a dock in
    /// the robot's room, each parcel once (one carried at most), rewards in
    /// [0, [`check::MAX_PARCEL_REWARD`]].
    fn check_state(&self, state: &State) -> Result<(), Invalid> {
        check::state(&self.map, state)
    }

    /// A room or door of the map.
    fn check_task(&self, task: &Task) -> Result<(), Invalid> {
        check::task(&self.map, task)
    }

    /// A door or dock of the map.
    fn check_command(&self, command: &Command) -> Result<(), Invalid> {
        check::command(&self.map, command)
    }

    /// A `via` route leads to its task's room; `charge_at` takes a dock.
    fn check_params(&self, task: &Task, method: MethodId, params: &Params) -> Result<(), Invalid> {
        check::params(self, task, method, params)
    }

    /// A battery report in [0, 100] %; rooms, doors and docks of the map.
    fn check_observation(&self, observation: &Observation) -> Result<(), Invalid> {
        check::observation(&self.map, observation)
    }

    /// A rollout cut off at the depth limit is credited with the
    /// non-decaying share of every parcel still to deliver (half of it if the
    /// robot has not even picked it up); nothing if the battery is flat.
    fn heuristic(&self, _root: &Task, _task: &Task, s: &State) -> f64 {
        if s.battery <= 0.0 {
            return 0.0;
        }
        s.parcels
            .iter()
            .filter(|p| !p.done(self.map.reception))
            .map(|p| {
                let progress = if p.at == Place::Carried { 1.0 } else { 0.5 };
                p.reward * self.model.heuristic_share * progress
            })
            .sum()
    }
}
