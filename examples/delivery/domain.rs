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
//! How to read this file (the order a newcomer would write it in):
//!
//! 1. the world's vocabulary: [`Room`], [`Door`], [`Charger`], [`Package`];
//! 2. the state variables ([`State`]): where the robot is, its battery,
//!    what it believes about each door, where each parcel is;
//! 3. tasks ([`Task`]), commands ([`Command`]), method arguments ([`Params`])
//!    and what the robot reports ([`Observation`]);
//! 4. the expert's estimates ([`Model`]): costs and probabilities that the
//!    planner's command models sample from;
//! 5. the refinement methods ([`Delivery::new`]) and their bodies: plain Rust
//!    functions over a [`Context`], the same code for acting and planning;
//! 6. the [`Domain`] implementation: command models, reward, observations,
//!    and the depth cut-off heuristic;
//! 7. the utility ([`utility`]) and the default scenario ([`scenario`]).

use opmodel::{
    Context, Decay, Domain, Fail, Label, Method, Outcome, Rng, Sampled, Seconds, Utility,
};
use serde::{Deserialize, Serialize};

// ---------------------------------------------------------------------------
// 1. The building
// ---------------------------------------------------------------------------

/// A room of the building.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Room {
    /// Where parcels arrive; has a charging dock.
    Mailroom,
    /// The entrance hall, with the reception desk.
    Lobby,
    /// A long corridor along the back; has a charging dock.
    Corridor,
    /// A laboratory between the lobby and the office.
    Lab,
    /// Where most parcels go.
    Office,
}

impl Room {
    /// The charging dock in this room, if there is one.
    pub fn charger(self) -> Option<Charger> {
        Charger::ALL.into_iter().find(|c| c.room() == self)
    }
}

/// Where a parcel may be left when its recipient cannot be reached: a human
/// at the desk takes it from there (for a share of the reward).
pub const RECEPTION: Room = Room::Lobby;

/// A door between two rooms. The robot can drive through it both ways.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Door {
    /// Mailroom - Office: the short way, but usually locked after hours.
    Shortcut,
    /// Mailroom - Lobby.
    MailroomLobby,
    /// Lobby - Corridor.
    LobbyCorridor,
    /// Corridor - Office.
    CorridorOffice,
    /// Lobby - Lab, with a key-card reader.
    LobbyLab,
    /// Lab - Office.
    LabOffice,
}

/// The fixed geometry of a door.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DoorSpec {
    /// The two rooms it joins.
    pub rooms: (Room, Room),
    /// Nominal driving time from one room to the other, through the door.
    pub seconds: f64,
    /// Whether a key-card reader can unlock it.
    pub card_reader: bool,
}

impl Door {
    /// Number of doors (the length of per-door tables).
    pub const COUNT: usize = 6;

    /// Every door, in index order.
    pub const ALL: [Door; Door::COUNT] = [
        Door::Shortcut,
        Door::MailroomLobby,
        Door::LobbyCorridor,
        Door::CorridorOffice,
        Door::LobbyLab,
        Door::LabOffice,
    ];

    /// The door's index in per-door tables.
    pub fn index(self) -> usize {
        self as usize
    }

    /// Its geometry.
    pub fn spec(self) -> DoorSpec {
        use Room::*;
        let (rooms, seconds, card_reader) = match self {
            Door::Shortcut => ((Mailroom, Office), 20.0, false),
            Door::MailroomLobby => ((Mailroom, Lobby), 10.0, false),
            Door::LobbyCorridor => ((Lobby, Corridor), 10.0, false),
            Door::CorridorOffice => ((Corridor, Office), 15.0, false),
            Door::LobbyLab => ((Lobby, Lab), 10.0, true),
            Door::LabOffice => ((Lab, Office), 20.0, false),
        };
        DoorSpec { rooms, seconds, card_reader }
    }

    /// The room on the other side of the door, seen from `room` (`None`
    /// when the door is not in `room`).
    pub fn other_side(self, room: Room) -> Option<Room> {
        match self.spec().rooms {
            (a, b) if a == room => Some(b),
            (a, b) if b == room => Some(a),
            _ => None,
        }
    }
}

/// A charging dock.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Charger {
    /// The dock in the mailroom.
    MailroomDock,
    /// The dock in the corridor.
    CorridorDock,
}

impl Charger {
    /// Every dock.
    pub const ALL: [Charger; 2] = [Charger::MailroomDock, Charger::CorridorDock];

    /// The room it stands in.
    pub fn room(self) -> Room {
        match self {
            Charger::MailroomDock => Room::Mailroom,
            Charger::CorridorDock => Room::Corridor,
        }
    }
}

/// A parcel's identity.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Package {
    /// A signed contract.
    Letter,
    /// A toner cartridge.
    Toner,
}

/// A route: the doors to drive through, in order.
pub type Route = Vec<Door>;

/// Every simple route (no room visited twice) from `from` to `to`, shortest
/// nominal driving time first; ties keep the order of [`Door::ALL`]. This is
/// the order in which the `via` instances are enumerated, so the "first
/// instance" a naive actor would take is the shortest route.
pub fn routes(from: Room, to: Room) -> Vec<Route> {
    fn walk(at: Room, to: Room, seen: &mut Vec<Room>, path: &mut Route, out: &mut Vec<Route>) {
        if at == to {
            out.push(path.clone());
            return;
        }
        for door in Door::ALL {
            let Some(next) = door.other_side(at) else { continue };
            if seen.contains(&next) {
                continue;
            }
            seen.push(next);
            path.push(door);
            walk(next, to, seen, path, out);
            path.pop();
            seen.pop();
        }
    }
    let mut out = Vec::new();
    if from != to {
        walk(from, to, &mut vec![from], &mut Vec::new(), &mut out);
    }
    // A stable sort keeps the DFS order between routes of equal length.
    out.sort_by(|a, b| route_seconds(a).total_cmp(&route_seconds(b)));
    out
}

/// Nominal driving time along a route.
pub fn route_seconds(route: &[Door]) -> f64 {
    route.iter().map(|d| d.spec().seconds).sum()
}

// ---------------------------------------------------------------------------
// 2. State variables
// ---------------------------------------------------------------------------

/// What the robot knows about a door.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum DoorState {
    /// Not seen yet: the planner samples it from [`Model::p_locked`].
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
    /// Whether it lies at its destination (or was left at the reception
    /// desk, where a human takes over).
    pub fn done(&self) -> bool {
        matches!(self.at, Place::In(room) if room == self.destination || room == RECEPTION)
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
    /// What the robot knows about each door (indexed by [`Door::index`]).
    pub doors: [DoorState; Door::COUNT],
    /// The parcels.
    pub parcels: Vec<Parcel>,
}

impl State {
    /// What the robot knows about `door`.
    pub fn door(&self, door: Door) -> DoorState {
        self.doors[door.index()]
    }

    /// Record what the robot learnt about `door`.
    pub fn set_door(&mut self, door: Door, state: DoorState) {
        self.doors[door.index()] = state;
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

/// The planner's model of the robot and the building: costs in seconds,
/// success probabilities, battery use. These are estimates; the real (or
/// simulated) world may differ, which is the point of acting with a planner.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Model {
    /// Chance that a door the robot has not seen yet is locked.
    pub p_locked: [f64; Door::COUNT],
    /// Chance that the card reader of a (locked) door accepts the card.
    pub p_unlock: [f64; Door::COUNT],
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
        let mut p_locked = [0.0; Door::COUNT];
        p_locked[Door::Shortcut.index()] = 0.8; // locked after hours, mostly
        p_locked[Door::LobbyLab.index()] = 0.6; // the lab is kept locked
        p_locked[Door::CorridorOffice.index()] = 0.05; // hardly ever
        let mut p_unlock = [0.0; Door::COUNT];
        p_unlock[Door::LobbyLab.index()] = 0.7; // an old, fussy reader
        Model {
            p_locked,
            p_unlock,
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
    /// Nominal battery use of a route (what preconditions reason with).
    pub fn drain(&self, route: &[Door]) -> f64 {
        route_seconds(route) * self.drain_per_s
    }

    /// Charge needed to set out on `route` towards `target`: its drain plus
    /// the reserve, unless the route ends at a dock (then no reserve).
    pub fn needed(&self, route: &[Door], target: Room) -> f64 {
        let reserve = if target.charger().is_some() { 0.0 } else { self.reserve };
        self.drain(route) + reserve
    }
}

/// Whether `route` avoids every door known to be locked.
pub fn usable(route: &[Door], state: &State) -> bool {
    route.iter().all(|&d| state.door(d) != DoorState::Locked)
}

// ---------------------------------------------------------------------------
// 5. Refinement methods
// ---------------------------------------------------------------------------

/// The domain: the expert's model and the methods built from it.
pub struct Delivery {
    model: Model,
    methods: Vec<Method<Delivery>>,
}

/// How often a body tries a grasp (or a docking) before it gives up.
pub const TRIES: usize = 2;

impl Delivery {
    /// The domain with the expert's estimates `model`.
    ///
    /// The methods, in the order their instances are enumerated (the order
    /// matters: it is what an actor without a planner would try first):
    ///
    /// | task          | method               | params        | pre                                              |
    /// |---------------|----------------------|---------------|--------------------------------------------------|
    /// | `Deliver(p)`  | `deliver`            |               | `p` not delivered yet                            |
    /// | `Deliver(p)`  | `leave_at_reception` |               | same, and `p` is not for the reception           |
    /// | `GoTo(r)`     | `already_there`      |               | the robot is in `r`                              |
    /// | `GoTo(r)`     | `via`                | every route   | no door known locked, battery for it + reserve   |
    /// | `GoTo(r)`     | `recharge_first`     |               | battery low, `r` has no dock (no recursion)      |
    /// | `Recharge`    | `charge_at`          | every dock    | the dock is reachable on the current battery     |
    /// | `Pass(d)`     | `push_through`       |               | `d` is here and not known locked                 |
    /// | `Pass(d)`     | `badge_through`      |               | `d` is here, has a reader, not known open; retried twice |
    pub fn new(model: Model) -> Delivery {
        // `params` and `pre` closures see the task, the parameters and the
        // state, not the domain: those that need the estimates capture a copy.
        let (for_via, for_recharge, for_docks) = (model.clone(), model.clone(), model.clone());
        let methods: Vec<Method<Delivery>> = vec![
            Method::new("deliver", is_deliver, deliver).pre(|t, _, s| pending(t, s).is_some()),
            Method::new("leave_at_reception", is_deliver, leave_at_reception)
                .pre(|t, _, s| pending(t, s).is_some_and(|parcel| parcel.destination != RECEPTION)),
            Method::new("already_there", is_goto, already_there)
                .pre(|t, _, s| target(t) == Some(s.robot)),
            Method::new("via", is_goto, via)
                .params(route_params)
                .pre(move |t, p, s| via_pre(&for_via, t, p, s)),
            Method::new("recharge_first", is_goto, recharge_first)
                .pre(move |t, _, s| recharge_first_pre(&for_recharge, t, s)),
            Method::new("charge_at", |t| *t == Task::Recharge, charge_at)
                .params(|_, _, out| out.extend(Charger::ALL.map(Params::Charger)))
                .pre(move |_, p, s| charge_at_pre(&for_docks, p, s)),
            Method::new("push_through", is_pass, push_through)
                .pre(|t, _, s| door_here(t, s).is_some_and(|d| s.door(d) != DoorState::Locked)),
            Method::new("badge_through", is_pass, badge_through)
                .pre(|t, _, s| {
                    door_here(t, s)
                        .is_some_and(|d| d.spec().card_reader && s.door(d) != DoorState::Open)
                })
                // A rejected card is often accepted on the next swipe: the
                // actor tries the same instance up to twice more.
                .retries(2),
        ];
        Delivery { model, methods }
    }

    /// The expert's estimates this domain was built with.
    pub fn estimates(&self) -> &Model {
        &self.model
    }
}

impl Default for Delivery {
    fn default() -> Self {
        Delivery::new(Model::default())
    }
}

// Which tasks a method refines.
fn is_deliver(t: &Task) -> bool {
    matches!(t, Task::Deliver(_))
}
fn is_goto(t: &Task) -> bool {
    matches!(t, Task::GoTo(_))
}
fn is_pass(t: &Task) -> bool {
    matches!(t, Task::Pass(_))
}

/// The room of a `GoTo` task.
fn target(task: &Task) -> Option<Room> {
    match task {
        Task::GoTo(room) => Some(*room),
        _ => None,
    }
}

/// The door of a `Pass` task, if it is in the robot's room.
fn door_here(task: &Task, s: &State) -> Option<Door> {
    match task {
        Task::Pass(d) if d.other_side(s.robot).is_some() => Some(*d),
        _ => None,
    }
}

/// `via`'s params: every simple route from the robot's room, shortest first.
fn route_params(task: &Task, s: &State, out: &mut Vec<Params>) {
    if let Some(to) = target(task) {
        out.extend(routes(s.robot, to).into_iter().map(Params::Route));
    }
}

/// `via`'s pre: the route avoids the doors known to be locked, and the
/// battery covers it (plus the reserve, unless it ends at a dock).
fn via_pre(m: &Model, task: &Task, p: &Params, s: &State) -> bool {
    match (target(task), p) {
        (Some(to), Params::Route(r)) => usable(r, s) && s.battery >= m.needed(r, to),
        _ => false,
    }
}

/// `recharge_first`'s pre: the battery is low and the trip does not go to a
/// dock anyway (which also keeps `Recharge`'s own `GoTo` from recursing).
fn recharge_first_pre(m: &Model, task: &Task, s: &State) -> bool {
    target(task).is_some_and(|to| to != s.robot && to.charger().is_none())
        && s.battery < m.low_battery
}

/// `charge_at`'s pre: the robot is at the dock, or can reach it on the
/// charge it has.
fn charge_at_pre(m: &Model, p: &Params, s: &State) -> bool {
    let Params::Charger(dock) = p else { return false };
    let room = dock.room();
    s.robot == room
        || routes(s.robot, room).iter().any(|r| usable(r, s) && s.battery >= m.needed(r, room))
}

/// The parcel of a `Deliver` task, if it still has to be delivered.
fn pending<'s>(task: &Task, state: &'s State) -> Option<&'s Parcel> {
    match task {
        Task::Deliver(p) => state.parcel(*p).filter(|parcel| !parcel.done()),
        _ => None,
    }
}

/// The package of a `Deliver` task.
fn package(task: &Task) -> Result<Package, Fail> {
    match task {
        Task::Deliver(p) => Ok(*p),
        other => Err(Fail::because(format!("a delivery method got {other:?}"))),
    }
}

/// Get `package` onto the robot: drive to it if needed, then grasp it,
/// trying again once if the grasp slips. (A helper, not a task: bodies may
/// share code like any Rust functions.)
fn fetch(cx: &mut dyn Context<Delivery>, package: Package) -> Outcome {
    let Some(parcel) = cx.state().parcel(package) else {
        return Err(Fail::because("no such parcel"));
    };
    match parcel.at {
        Place::Carried => return Ok(()),
        Place::In(room) => {
            if cx.state().robot != room {
                cx.task(Task::GoTo(room))?;
            }
        }
    }
    for _ in 0..TRIES {
        if cx.command(Command::Pick(package)).is_ok() {
            return Ok(());
        }
    }
    Err(Fail::because("the parcel kept slipping"))
}

/// `deliver`: fetch the parcel, drive it to its destination, put it down.
fn deliver(cx: &mut dyn Context<Delivery>, task: &Task, _: &Params) -> Outcome {
    let package = package(task)?;
    fetch(cx, package)?;
    let Some(destination) = cx.state().parcel(package).map(|p| p.destination) else {
        return Err(Fail::because("no such parcel"));
    };
    cx.task(Task::GoTo(destination))?;
    cx.command(Command::Drop(package))
}

/// `leave_at_reception`: the fallback when the recipient is hard to reach:
/// leave the parcel at the reception desk for a share of the reward.
fn leave_at_reception(cx: &mut dyn Context<Delivery>, task: &Task, _: &Params) -> Outcome {
    let package = package(task)?;
    fetch(cx, package)?;
    cx.task(Task::GoTo(RECEPTION))?;
    cx.command(Command::Drop(package))
}

/// `already_there`: nothing to do.
fn already_there(_: &mut dyn Context<Delivery>, _: &Task, _: &Params) -> Outcome {
    Ok(())
}

/// `via(route)`: pass the route's doors one by one. Before each door, check
/// that the charge left still covers the rest of the route (drain varies):
/// better to give up here, where the actor can choose to recharge, than to
/// run flat in a doorway.
fn via(cx: &mut dyn Context<Delivery>, task: &Task, params: &Params) -> Outcome {
    let (Task::GoTo(target), Params::Route(route)) = (task, params) else {
        return Err(Fail::because("via needs a GoTo task and a route"));
    };
    for (i, &door) in route.iter().enumerate() {
        let rest = cx.domain().estimates().drain(&route[i..]);
        if cx.state().battery < rest {
            return Err(Fail::because("not enough charge left for the rest of the route"));
        }
        cx.task(Task::Pass(door))?;
    }
    if cx.state().robot != *target {
        return Err(Fail::because("the route did not end at the target"));
    }
    Ok(())
}

/// `recharge_first`: charge somewhere, then go (any way).
fn recharge_first(cx: &mut dyn Context<Delivery>, task: &Task, _: &Params) -> Outcome {
    let Task::GoTo(target) = task else {
        return Err(Fail::because("recharge_first needs a GoTo task"));
    };
    cx.task(Task::Recharge)?;
    cx.task(Task::GoTo(*target))
}

/// `charge_at(dock)`: drive to the dock, plug in (twice if the first try
/// misses the contacts), charge to full.
fn charge_at(cx: &mut dyn Context<Delivery>, _: &Task, params: &Params) -> Outcome {
    let Params::Charger(dock) = *params else {
        return Err(Fail::because("charge_at needs a dock"));
    };
    cx.task(Task::GoTo(dock.room()))?;
    let mut docked = cx.state().docked == Some(dock);
    for _ in 0..TRIES {
        if docked {
            break;
        }
        docked = cx.command(Command::Dock(dock)).is_ok();
    }
    if !docked {
        return Err(Fail::because("could not dock"));
    }
    cx.command(Command::Charge(dock))
}

/// `push_through`: just drive through (finds out if it is locked).
fn push_through(cx: &mut dyn Context<Delivery>, task: &Task, _: &Params) -> Outcome {
    let Task::Pass(door) = *task else {
        return Err(Fail::because("push_through needs a Pass task"));
    };
    cx.command(Command::Move(door))
}

/// `badge_through`: swipe the card, then drive through.
fn badge_through(cx: &mut dyn Context<Delivery>, task: &Task, _: &Params) -> Outcome {
    let Task::Pass(door) = *task else {
        return Err(Fail::because("badge_through needs a Pass task"));
    };
    cx.command(Command::Unlock(door))?;
    cx.command(Command::Move(door))
}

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
        let m = &self.model;
        match *command {
            Command::Move(door) => {
                let Some(to) = door.other_side(s.robot) else { return Sampled::failure(0.0) };
                if s.battery <= 0.0 {
                    return Sampled::failure(0.0).labelled(FLAT);
                }
                // An unseen door is sampled now: this is where the planner
                // weighs a short route against a probably locked door.
                if s.door(door) == DoorState::Unknown {
                    let locked = rng.chance(m.p_locked[door.index()]);
                    s.set_door(door, if locked { DoorState::Locked } else { DoorState::Open });
                }
                if s.door(door) == DoorState::Locked {
                    return Sampled::failure(m.locked_s).labelled(LOCKED);
                }
                let seconds = door.spec().seconds;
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
                if door.other_side(s.robot).is_none() || !door.spec().card_reader {
                    return Sampled::failure(0.0);
                }
                if s.door(door) == DoorState::Unknown {
                    let locked = rng.chance(m.p_locked[door.index()]);
                    s.set_door(door, if locked { DoorState::Locked } else { DoorState::Open });
                }
                if s.door(door) == DoorState::Open || rng.chance(m.p_unlock[door.index()]) {
                    s.set_door(door, DoorState::Open);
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
                if s.robot != dock.room() {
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
            Place::In(room) if room == RECEPTION => p.reward * self.model.reception_share,
            _ => 0.0,
        }
    }

    fn observe(&self, s: &mut State, seen: &Observation) {
        match *seen {
            Observation::RobotIn(room) => s.robot = room,
            Observation::Battery(b) => s.battery = b.clamp(0.0, 100.0),
            Observation::Docked(d) => s.docked = d,
            Observation::Door(door, state) => s.set_door(door, state),
            Observation::Parcel(package, at) => {
                if let Some(p) = s.parcel_mut(package) {
                    p.at = at;
                }
            }
        }
    }

    /// A rollout cut off at the depth limit is credited with the
    /// non-decaying share of every parcel still to deliver (half of it if the
    /// robot has not even picked it up); nothing if the battery is flat.
    fn heuristic(&self, _task: &Task, s: &State) -> f64 {
        if s.battery <= 0.0 {
            return 0.0;
        }
        s.parcels
            .iter()
            .filter(|p| !p.done())
            .map(|p| {
                let progress = if p.at == Place::Carried { 1.0 } else { 0.5 };
                p.reward * self.model.heuristic_share * progress
            })
            .sum()
    }
}

// ---------------------------------------------------------------------------
// 7. Utility and scenario
// ---------------------------------------------------------------------------

/// The decay constants of the utility (see [`utility`]).
pub const DECAY: Decay = Decay { c1: 0.2, c2: 0.8, k: 0.02, eta: Seconds(600.0) };

/// The utility the planner maximises: the paper's time-decayed reward (Eq. 1),
/// `sum R(p) * (0.2 + 0.8 * exp(-0.02 * t))` over the parcels put down by
/// time `t`, nothing after a 10-minute limit, and a failed run keeps what it
/// delivered before failing.
///
/// Why not efficiency (1 / total time)? Efficiency scores a run that
/// succeeds, and only by its speed: it cannot tell a parcel at the recipient
/// from one left at reception, and a failure scores 0 however much was
/// delivered. Here what matters is that the parcel gets there, soon: 80% of
/// its value halves every ~35 s, 20% is kept however late (a late contract
/// is still a contract).
pub fn utility() -> Utility {
    Utility::decayed(DECAY).expect("the decay constants are valid")
}

/// The default scenario: the robot stands in the mailroom (undocked) with
/// 45% charge; the signed contract (reward 10) waits there and must go to
/// the office; no door has been seen yet.
pub fn scenario() -> State {
    State {
        robot: Room::Mailroom,
        battery: 45.0,
        docked: None,
        doors: [DoorState::Unknown; Door::COUNT],
        parcels: vec![Parcel {
            package: Package::Letter,
            at: Place::In(Room::Mailroom),
            destination: Room::Office,
            reward: 10.0,
        }],
    }
}
