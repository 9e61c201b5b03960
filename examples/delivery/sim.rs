//! A delivery scenario as a file (the building, the expert's estimates, the
//! start and the world's truth), its checks, and the simulated building
//! that runs one behind `rae::SimPlatform`: the truth the planner never
//! sees.

use std::fmt;

use opmodel::check::{probability, within_range};
use opmodel::{Domain, Invalid, Rng, Seconds};
use rae::{Actor, ActorError, ActorSettings, CommandId, Mode, RunReport, SimPlatform};
use serde::{Deserialize, Serialize};

use super::{
    check, Charger, Command, Delivery, Door, DoorState, Map, Model, Observation, Package, Place,
    Room, State, Task,
};

// ---------------------------------------------------------------------------
// The scenario file
// ---------------------------------------------------------------------------

/// How one door of the building really is today.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DoorTruth {
    /// Which door (the map's doors, in the map's order).
    pub door: Door,
    /// Whether it is locked today.
    pub locked: bool,
    /// How often its card reader (if any) really accepts the card.
    pub accepts: f64,
}

/// The ground truth of the simulated building. The planner reasons with the
/// map's and the model's estimates; this is what the robot actually meets.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Truth {
    /// Every door of the map, in its order.
    pub doors: Vec<DoorTruth>,
    /// Real battery use per second of driving (percent).
    pub drain_per_s: f64,
    /// Real driving takes this many times as long as the map says.
    pub slowness: f64,
}

impl Truth {
    /// Today in the shipped building: the shortcut is locked (as feared), so
    /// is the lab, and, unexpectedly, so is the corridor's office door (the
    /// estimates give that 5%). The battery drains 10% faster than
    /// estimated, and the lab's reader works a bit better than feared.
    pub fn today() -> Truth {
        let door = |door, locked, accepts| DoorTruth { door, locked, accepts };
        Truth {
            doors: vec![
                door(Door::Shortcut, true, 0.0),
                door(Door::MailroomLobby, false, 0.0),
                door(Door::LobbyCorridor, false, 0.0),
                door(Door::CorridorOffice, true, 0.0),
                door(Door::LobbyLab, true, 0.8),
                door(Door::LabOffice, false, 0.0),
            ],
            drain_per_s: 0.55,
            slowness: 1.1,
        }
    }

    /// The doors locked today, in the map's order.
    pub fn locked(&self) -> Vec<Door> {
        self.doors.iter().filter(|d| d.locked).map(|d| d.door).collect()
    }
}

/// Most parcels a scenario may hold.
pub const MAX_PARCELS: usize = 8;

/// Longest time one door or one of the model's actions may take, in seconds.
pub const MAX_ACTION_S: f64 = 3600.0;

/// A delivery scenario: the building, the expert's estimates, the robot's
/// start (its belief) and the world's truth. Its root tasks deliver each
/// parcel in turn ([`Scenario::roots`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// A short name.
    pub name: String,
    /// The building.
    pub map: Map,
    /// The expert's estimates of the robot.
    pub model: Model,
    /// The start: where the robot is, its charge, the parcels; every door unseen.
    pub start: State,
    /// What the simulated building is really like.
    pub truth: Truth,
}

/// Why a scenario file was refused.
#[derive(Clone, Debug, PartialEq)]
pub enum ScenarioError {
    /// The text is not a scenario (TOML syntax, a missing or unknown field).
    Parse(String),
    /// The scenario could not be written as TOML.
    Write(String),
    /// The scenario is not valid (see [`Scenario::check`]).
    Invalid(Invalid),
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ScenarioError::Parse(e) => write!(f, "not a delivery scenario: {e}"),
            ScenarioError::Write(e) => write!(f, "the scenario cannot be written as TOML: {e}"),
            ScenarioError::Invalid(e) => write!(f, "invalid delivery scenario: {e}"),
        }
    }
}

impl std::error::Error for ScenarioError {}

impl Scenario {
    /// The example's scenario: the shipped building, the default estimates,
    /// the default start ([`super::scenario`]) and today's truth.
    pub fn shipped() -> Scenario {
        Scenario {
            name: "shipped".into(),
            map: Map::shipped(),
            model: Model::default(),
            start: super::scenario(),
            truth: Truth::today(),
        }
    }

    /// The domain for this scenario's building and estimates.
    pub fn domain(&self) -> Delivery {
        Delivery::new(self.map.clone(), self.model.clone())
    }

    /// The root tasks: deliver each parcel, in the order of the start state.
    pub fn roots(&self) -> Vec<Task> {
        self.start.parcels.iter().map(|p| Task::Deliver(p.package)).collect()
    }

    /// The scenario as TOML.
    pub fn to_toml(&self) -> Result<String, ScenarioError> {
        toml::to_string(self).map_err(|e| ScenarioError::Write(e.to_string()))
    }

    /// A scenario from TOML text, checked.
    pub fn parse(text: &str) -> Result<Scenario, ScenarioError> {
        let s: Scenario = toml::from_str(text).map_err(|e| ScenarioError::Parse(e.to_string()))?;
        s.check().map_err(ScenarioError::Invalid)?;
        Ok(s)
    }

    /// Whether the scenario can be run as meant: a valid map
    /// ([`check::map`]), model and truth; a start state the domain accepts,
    /// with 1 to [`MAX_PARCELS`] parcels, none delivered yet; and these:
    ///
    /// - every room reachable from every other in the truth, through doors
    ///   not locked today or with a reader that works;
    /// - the world's drain per nominal second within the model's spread;
    /// - a full battery covers the shortest route between any two rooms at
    ///   the worst estimated drain, plus the reserve;
    /// - `low_battery` is at least the nominal need (drain plus reserve) of
    ///   any such route, so `recharge_first` is offered whenever a trip
    ///   cannot be afforded;
    /// - the start charge reaches the nearest dock at the worst drain.
    pub fn check(&self) -> Result<(), Invalid> {
        check::map(&self.map).map_err(|e| e.within("map"))?;
        model(&self.model).map_err(|e| e.within("model"))?;
        let (map, m) = (&self.map, &self.model);
        self.domain().check_state(&self.start).map_err(|e| e.within("start"))?;
        let n = self.start.parcels.len();
        if !(1..=MAX_PARCELS).contains(&n) {
            return Err(Invalid::new(
                "start.parcels",
                format!("{n} parcels: a scenario has 1 to {MAX_PARCELS}"),
            ));
        }
        for (i, p) in self.start.parcels.iter().enumerate() {
            if p.done(map.reception) {
                return Err(Invalid::new(format!("start.parcels[{i}].at"), "already delivered"));
            }
        }
        truth(map, m, &self.truth).map_err(|e| e.within("truth"))?;

        let worst = m.drain_per_s * m.drain_spread.1;
        for &a in &map.rooms {
            for &b in &map.rooms {
                let seconds = map.shortest_seconds(a, b);
                if seconds * worst + m.reserve > 100.0 {
                    return Err(Invalid::new(
                        "model.drain_per_s",
                        format!("a full battery does not cover the {seconds} s from the {a:?} to the {b:?} at the worst drain plus the reserve"),
                    ));
                }
                if seconds * m.drain_per_s + m.reserve > m.low_battery {
                    return Err(Invalid::new(
                        "model.low_battery",
                        format!(
                            "below the {:.1} % the {seconds} s from the {a:?} to the {b:?} need",
                            seconds * m.drain_per_s + m.reserve
                        ),
                    ));
                }
            }
        }
        let s = &self.start;
        let to_dock = map
            .docks
            .iter()
            .map(|d| map.shortest_seconds(s.robot, d.room))
            .fold(f64::INFINITY, f64::min);
        if to_dock * worst > s.battery {
            return Err(Invalid::new(
                "start.battery",
                format!(
                    "{} % does not reach a dock ({to_dock} s away) at the worst drain",
                    s.battery
                ),
            ));
        }
        Ok(())
    }
}

/// The model's numbers: probabilities, finite times, a positive drain and
/// charging speed, charges in [0, 100].
fn model(m: &Model) -> Result<(), Invalid> {
    for (field, p) in [
        ("p_pick", m.p_pick),
        ("p_dock", m.p_dock),
        ("reception_share", m.reception_share),
        ("heuristic_share", m.heuristic_share),
    ] {
        probability(field, p)?;
    }
    for (field, t) in [
        ("locked_s", m.locked_s),
        ("unlock_s", m.unlock_s),
        ("pick_s", m.pick_s),
        ("drop_s", m.drop_s),
        ("dock_s", m.dock_s),
    ] {
        within_range(field, t, 0.0, MAX_ACTION_S)?;
    }
    within_range("drain_per_s", m.drain_per_s, 1e-3, 100.0)?;
    within_range("drain_spread[0]", m.drain_spread.0, 0.1, 10.0)?;
    within_range("drain_spread[1]", m.drain_spread.1, m.drain_spread.0, 10.0)?;
    within_range("charge_per_s", m.charge_per_s, 1e-3, 100.0)?;
    within_range("reserve", m.reserve, 0.0, 99.0)?;
    within_range("low_battery", m.low_battery, 0.0, 100.0)?;
    Ok(())
}

/// The truth: one entry per door of the map, in its order; the reader odds
/// and the drain; every room reachable through passable doors.
fn truth(map: &Map, m: &Model, t: &Truth) -> Result<(), Invalid> {
    if t.doors.len() != map.doors.len() {
        return Err(Invalid::new(
            "doors",
            format!("{} doors for the map's {}", t.doors.len(), map.doors.len()),
        ));
    }
    for (i, (d, spec)) in t.doors.iter().zip(&map.doors).enumerate() {
        if d.door != spec.name {
            return Err(Invalid::new(
                format!("doors[{i}].door"),
                format!("`{:?}` where the map has `{:?}`", d.door, spec.name),
            ));
        }
        probability(format!("doors[{i}].accepts"), d.accepts)?;
    }
    within_range("drain_per_s", t.drain_per_s, 1e-3, 100.0)?;
    within_range("slowness", t.slowness, 0.1, 10.0)?;
    let per_nominal_s = t.drain_per_s * t.slowness;
    let (lo, hi) = (m.drain_per_s * m.drain_spread.0, m.drain_per_s * m.drain_spread.1);
    // A little slack for the rounding of the file's numbers.
    if per_nominal_s < lo - 1e-9 || per_nominal_s > hi + 1e-9 {
        return Err(Invalid::new(
            "drain_per_s",
            format!(
                "{per_nominal_s:.4} % per nominal second is outside the model's {lo:.4} to {hi:.4}"
            ),
        ));
    }
    let passable = |i: usize| {
        let (d, spec) = (&t.doors[i], &map.doors[i]);
        !d.locked || (spec.card_reader && d.accepts > 0.0)
    };
    let Some(&first) = map.rooms.first() else { return Ok(()) };
    let mut reached = vec![first];
    let mut k = 0;
    while k < reached.len() {
        let at = reached[k];
        for (i, spec) in map.doors.iter().enumerate() {
            if let Some(next) = spec.other_side(at).filter(|n| passable(i) && !reached.contains(n))
            {
                reached.push(next);
            }
        }
        k += 1;
    }
    if let Some(cut) = map.rooms.iter().find(|r| !reached.contains(r)) {
        return Err(Invalid::new(
            "doors",
            format!("the locked doors cut the {cut:?} off from the {first:?}"),
        ));
    }
    Ok(())
}

// ---------------------------------------------------------------------------
// The simulated building
// ---------------------------------------------------------------------------

/// The real robot's fixed times, in seconds.
mod real {
    /// Waiting in front of a locked door before giving up.
    pub const LOCKED_S: f64 = 30.0;
    /// A card swipe.
    pub const UNLOCK_S: f64 = 4.0;
    /// A grasp.
    pub const PICK_S: f64 = 8.0;
    /// Putting a parcel down.
    pub const DROP_S: f64 = 5.0;
    /// Plugging into a dock (it always finds the contacts).
    pub const DOCK_S: f64 = 12.0;
    /// Charging speed, percent per second.
    pub const CHARGE_PER_S: f64 = 2.0;
}

/// The simulated building: a scenario's truth, and the robot in it.
pub struct Building {
    map: Map,
    robot: Room,
    battery: f64,
    docked: Option<Charger>,
    /// Which doors are really locked now, in the map's order.
    locked: Vec<bool>,
    /// How often each card reader really accepts the card.
    accepts: Vec<f64>,
    /// Real battery use per second of driving (percent).
    drain_per_s: f64,
    /// Real driving takes this much longer than the map says.
    slowness: f64,
    parcels: Vec<(Package, Place)>,
    rng: Rng,
    /// Outcomes of the commands under way: decided when a command starts,
    /// reported when it ends.
    running: Vec<(CommandId, Outcome)>,
    /// One line per executed command, in execution order.
    pub notes: Vec<String>,
}

/// How a command turns out in the building.
struct Outcome {
    ok: bool,
    seconds: f64,
    seen: Vec<Observation>,
    note: String,
}

impl Outcome {
    fn done(seconds: f64, note: impl Into<String>) -> Outcome {
        Outcome { ok: true, seconds, seen: Vec::new(), note: note.into() }
    }

    fn failed(seconds: f64, note: impl Into<String>) -> Outcome {
        Outcome { ok: false, seconds, seen: Vec::new(), note: note.into() }
    }

    fn seeing(mut self, o: Observation) -> Outcome {
        self.seen.push(o);
        self
    }
}

impl Building {
    /// The building of `map` as `truth` has it, the robot as in `start`,
    /// the card readers' luck drawn from `seed`.
    pub fn new(map: &Map, truth: &Truth, start: &State, seed: u64) -> Building {
        // A door the truth does not list (a scenario that was not checked)
        // is open, without a working reader.
        let of = |spec: &super::DoorSpec| truth.doors.iter().find(|d| d.door == spec.name);
        Building {
            map: map.clone(),
            robot: start.robot,
            battery: start.battery,
            docked: start.docked,
            locked: map.doors.iter().map(|s| of(s).is_some_and(|d| d.locked)).collect(),
            accepts: map.doors.iter().map(|s| of(s).map_or(0.0, |d| d.accepts)).collect(),
            drain_per_s: truth.drain_per_s,
            slowness: truth.slowness,
            parcels: start.parcels.iter().map(|p| (p.package, p.at)).collect(),
            rng: Rng::stream(seed, 1),
            running: Vec::new(),
            notes: Vec::new(),
        }
    }

    fn parcel(&mut self, package: Package) -> Option<&mut Place> {
        self.parcels.iter_mut().find(|(p, _)| *p == package).map(|(_, at)| at)
    }

    /// Run a command in the building.
    fn execute(&mut self, command: &Command) -> Outcome {
        let mut out = match *command {
            Command::Move(door) => self.drive(door),
            Command::Unlock(door) => self.unlock(door),
            Command::Pick(package) => {
                let robot = self.robot;
                let free = !self.parcels.iter().any(|(_, at)| *at == Place::Carried);
                match self.parcel(package) {
                    Some(at) if *at == Place::In(robot) && free => {
                        *at = Place::Carried;
                        Outcome::done(real::PICK_S, "grasped")
                            .seeing(Observation::Parcel(package, Place::Carried))
                    }
                    _ => Outcome::failed(0.0, "nothing to pick here"),
                }
            }
            Command::Drop(package) => {
                let robot = self.robot;
                match self.parcel(package) {
                    Some(at) if *at == Place::Carried => {
                        *at = Place::In(robot);
                        Outcome::done(real::DROP_S, format!("put down in the {robot:?}"))
                            .seeing(Observation::Parcel(package, Place::In(robot)))
                    }
                    _ => Outcome::failed(0.0, "not carrying it"),
                }
            }
            Command::Dock(dock) => {
                if self.map.dock_room(dock) != Some(self.robot) {
                    Outcome::failed(0.0, "no dock here")
                } else {
                    self.docked = Some(dock);
                    Outcome::done(real::DOCK_S, "plugged in")
                }
            }
            Command::Charge(dock) => {
                if self.docked != Some(dock) {
                    Outcome::failed(0.0, "not docked")
                } else {
                    let seconds = (100.0 - self.battery) / real::CHARGE_PER_S;
                    self.battery = 100.0;
                    Outcome::done(seconds, "full")
                }
            }
        };
        // The robot always reports where it is, its charge and its dock.
        out.seen.extend([
            Observation::RobotIn(self.robot),
            Observation::Battery(self.battery),
            Observation::Docked(self.docked),
        ]);
        out.note = format!("{} (battery {:.0}%)", out.note, self.battery);
        out
    }

    fn unlock(&mut self, door: Door) -> Outcome {
        let Some(i) = self.map.index(door) else { return Outcome::failed(0.0, "no such door") };
        let spec = &self.map.doors[i];
        if spec.other_side(self.robot).is_none() || !spec.card_reader {
            Outcome::failed(0.0, "no reader here")
        } else if !self.locked[i] || self.rng.chance(self.accepts[i]) {
            self.locked[i] = false;
            Outcome::done(real::UNLOCK_S, "reader green")
                .seeing(Observation::Door(door, DoorState::Open))
        } else {
            Outcome::failed(real::UNLOCK_S, "reader red")
                .seeing(Observation::Door(door, DoorState::Locked))
        }
    }

    fn drive(&mut self, door: Door) -> Outcome {
        let Some(i) = self.map.index(door) else { return Outcome::failed(0.0, "no such door") };
        let spec = &self.map.doors[i];
        let Some(to) = spec.other_side(self.robot) else {
            return Outcome::failed(0.0, "that door is not here");
        };
        if self.locked[i] {
            return Outcome::failed(real::LOCKED_S, "the door is locked")
                .seeing(Observation::Door(door, DoorState::Locked));
        }
        let seconds = spec.seconds * self.slowness;
        let drain = seconds * self.drain_per_s;
        self.docked = None;
        if drain > self.battery {
            self.battery = 0.0;
            return Outcome::failed(seconds / 2.0, "battery flat");
        }
        self.battery -= drain;
        self.robot = to;
        Outcome::done(seconds, format!("now in the {to:?}"))
            .seeing(Observation::Door(door, DoorState::Open))
    }
}

/// The building behind `rae`'s discrete-event platform: a command's outcome
/// is decided when it starts (that says how long it takes) and reported when
/// the platform's clock reaches its end.
impl rae::World<Delivery> for Building {
    fn start(&mut self, id: CommandId, command: &Command, _now: Seconds) -> Option<Seconds> {
        let out = self.execute(command);
        let seconds = Seconds(out.seconds);
        self.notes.push(out.note.clone());
        self.running.push((id, out));
        Some(seconds)
    }

    fn finish(
        &mut self,
        id: CommandId,
        _command: &Command,
        _started: Seconds,
        _now: Seconds,
    ) -> rae::Report<Delivery> {
        match self.running.iter().position(|(i, _)| *i == id) {
            Some(i) => {
                let (_, out) = self.running.remove(i);
                rae::Report { ok: out.ok, observations: out.seen }
            }
            None => rae::Report { ok: false, observations: Vec::new() },
        }
    }
}

/// Run `scenario` with `mode` and `seed` in its simulated building: the
/// actor delivers the parcels one after another (one robot carries one
/// parcel at a time, so its root tasks do not overlap).
pub fn run(
    scenario: &Scenario,
    domain: &Delivery,
    mode: Mode,
    seed: u64,
) -> Result<RunReport<Delivery>, ActorError> {
    let building = Building::new(&scenario.map, &scenario.truth, &scenario.start, seed);
    let settings = ActorSettings { seed, ..ActorSettings::new(mode) };
    let u = super::utility();
    let mut actor =
        Actor::new(domain, u, settings, SimPlatform::new(building), scenario.start.clone())?;
    for root in scenario.roots() {
        actor.submit(root);
        actor.run_until_idle()?;
    }
    Ok(actor.into_report())
}
