//! Seeded generator of delivery scenarios: a building of 3 to 8 rooms (a
//! random spanning tree of doors plus a few more, so that routes differ),
//! doors that may be locked or have a card reader with their estimated
//! odds, driving times, docks, a battery drain set against the routes' length
//! (a full battery always covers the way between two rooms; a start charge
//! often does not cover the first delivery), 1 to 4 parcels, and the
//! world's truth drawn from the estimates.
//!
//! Every draw comes from [`opmodel::Rng`] streams of the one seed, so a
//! seed gives the same scenario text byte for byte. The generator only
//! constructs scenarios that [`Scenario::check`] accepts; it still parses
//! its own text, and a refusal is a typed error (a generator bug), never a
//! reason to draw again.

use std::fmt;

use opmodel::Rng;
use serde::{Deserialize, Serialize};

use super::check::{self, MAX_PARCEL_REWARD};
use super::sim::{DoorTruth, Scenario, ScenarioError, Truth, MAX_PARCELS};
use super::{
    Charger, Dock, Door, DoorSpec, DoorState, Map, Model, Package, Parcel, Place, Room, State,
    MAX_ROUTES,
};

/// A closed interval `[min, max]` to draw uniformly from.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Interval<T> {
    /// Lowest value.
    pub min: T,
    /// Highest value.
    pub max: T,
}

/// `Interval { min, max }`, shorter.
const fn between<T>(min: T, max: T) -> Interval<T> {
    Interval { min, max }
}

/// What the generator draws from (every field has a default).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GeneratorSettings {
    /// Number of rooms (2 to the 10 room names).
    pub rooms: Interval<usize>,
    /// Doors beyond the spanning tree that joins the rooms (each makes a
    /// loop; one that would give two rooms more than [`MAX_ROUTES`]
    /// routes is not added).
    pub extra_doors: Interval<usize>,
    /// Nominal driving time through a door, s.
    pub door_seconds: Interval<f64>,
    /// Chance that a door can be locked at all.
    pub lockable: f64,
    /// Estimated chance that a lockable door is locked.
    pub p_locked: Interval<f64>,
    /// Chance that a lockable door has a card reader.
    pub card_reader: f64,
    /// Estimated chance that a card reader accepts the card.
    pub p_unlock: Interval<f64>,
    /// Number of docks (at most one per room).
    pub docks: Interval<usize>,
    /// Estimated battery use per second of driving, %; lowered where a full
    /// battery would not cover the longest way between two rooms.
    pub drain_per_s: Interval<f64>,
    /// Start charge, %; raised where it would not reach a dock.
    pub battery: Interval<f64>,
    /// Number of parcels.
    pub parcels: Interval<usize>,
    /// Reward of a parcel.
    pub reward: Interval<f64>,
    /// How far the truth's card readers are from the estimates (a
    /// probability off by up to this).
    pub estimate_gap: f64,
}

impl Default for GeneratorSettings {
    fn default() -> Self {
        GeneratorSettings {
            rooms: between(3, 8),
            extra_doors: between(0, 3),
            door_seconds: between(8.0, 30.0),
            lockable: 0.5,
            p_locked: between(0.05, 0.9),
            card_reader: 0.4,
            p_unlock: between(0.5, 0.95),
            docks: between(1, 2),
            drain_per_s: between(0.3, 1.0),
            battery: between(25.0, 100.0),
            parcels: between(1, 4),
            reward: between(5.0, 20.0),
            estimate_gap: 0.2,
        }
    }
}

/// Parcel names, in the order scenarios use them.
const PACKAGES: [&str; MAX_PARCELS] =
    ["Letter", "Toner", "Laptop", "Keys", "Flowers", "Badge", "Cables", "Samples"];

/// Longest door a setting may ask for, s (the drain stays well above 0).
pub const MAX_DOOR_SECONDS: f64 = 600.0;

/// Why no scenario was generated.
#[derive(Clone, Debug, PartialEq)]
pub enum GenerateError {
    /// A setting could draw an invalid scenario.
    Settings {
        /// The setting.
        field: &'static str,
        /// What is wrong with it.
        message: String,
    },
    /// The scenario could not be written.
    Write(ScenarioError),
    /// The parser refused a generated scenario: a bug of the generator.
    Refused {
        /// The seed.
        seed: u64,
        /// Why.
        error: ScenarioError,
    },
}

impl fmt::Display for GenerateError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GenerateError::Settings { field, message } => {
                write!(f, "generator setting `{field}`: {message}")
            }
            GenerateError::Write(e) => e.fmt(f),
            GenerateError::Refused { seed, error } => write!(
                f,
                "the scenario generated from seed {seed} is refused (a generator bug): {error}"
            ),
        }
    }
}

impl std::error::Error for GenerateError {}

impl GeneratorSettings {
    /// Refuse settings that could draw an invalid scenario.
    pub fn check(&self) -> Result<(), GenerateError> {
        whole("rooms", self.rooms, 2, Room::ALL.len())?;
        whole("extra_doors", self.extra_doors, 0, 45)?;
        whole("docks", self.docks, 1, Room::ALL.len())?;
        whole("parcels", self.parcels, 1, MAX_PARCELS)?;
        if self.docks.min > self.rooms.min {
            return Err(bad("docks", "at most one dock per room: `docks.min` > `rooms.min`"));
        }
        real("door_seconds", self.door_seconds, 1.0, MAX_DOOR_SECONDS)?;
        real("p_locked", self.p_locked, 0.0, 1.0)?;
        real("p_unlock", self.p_unlock, 0.0, 1.0)?;
        real("drain_per_s", self.drain_per_s, 0.01, 10.0)?;
        real("battery", self.battery, 0.0, 100.0)?;
        real("reward", self.reward, 0.0, MAX_PARCEL_REWARD)?;
        for (field, p) in [
            ("lockable", self.lockable),
            ("card_reader", self.card_reader),
            ("estimate_gap", self.estimate_gap),
        ] {
            if !(0.0..=1.0).contains(&p) {
                return Err(bad(field, format!("must be in [0, 1], got {p}")));
            }
        }
        Ok(())
    }
}

fn bad(field: &'static str, message: impl Into<String>) -> GenerateError {
    GenerateError::Settings { field, message: message.into() }
}

/// A whole-number interval within `[lo, hi]`, `min <= max`.
fn whole(
    field: &'static str,
    i: Interval<usize>,
    lo: usize,
    hi: usize,
) -> Result<(), GenerateError> {
    if i.min > i.max || i.min < lo || i.max > hi {
        return Err(bad(field, format!("must satisfy {lo} <= min <= max <= {hi}, got {i:?}")));
    }
    Ok(())
}

/// A real interval within `[lo, hi]`, `min <= max`, finite.
fn real(field: &'static str, i: Interval<f64>, lo: f64, hi: f64) -> Result<(), GenerateError> {
    if !(i.min.is_finite() && i.max.is_finite() && lo <= i.min && i.min <= i.max && i.max <= hi) {
        return Err(bad(field, format!("must satisfy {lo} <= min <= max <= {hi}, got {i:?}")));
    }
    Ok(())
}

/// A generated scenario: the checked scenario and its file's text.
#[derive(Clone, Debug, PartialEq)]
pub struct Generated {
    /// The scenario, as parsed back from `text`.
    pub scenario: Scenario,
    /// The file's text (TOML).
    pub text: String,
}

/// Independent streams of a seed, so that changing one setting leaves the
/// draws of the other parts as they were.
mod stream {
    pub const LAYOUT: u64 = 1;
    pub const DOORS: u64 = 2;
    pub const BATTERY: u64 = 3;
    pub const PARCELS: u64 = 4;
    pub const TRUTH: u64 = 5;
}

/// Rounded to a tenth (seconds, rewards, charges).
fn r1(v: f64) -> f64 {
    (v * 10.0).round() / 10.0
}

/// Rounded to a hundredth (probabilities).
fn r2(v: f64) -> f64 {
    (v * 100.0).round() / 100.0
}

/// A whole number drawn uniformly from `[min, max]`.
fn count(i: Interval<usize>, rng: &mut Rng) -> usize {
    i.min + rng.below(i.max - i.min + 1)
}

/// A real number drawn uniformly from `[min, max]`.
fn draw(i: Interval<f64>, rng: &mut Rng) -> f64 {
    rng.uniform(i.min, i.max)
}

/// Fisher-Yates, from the back.
fn shuffle<T>(v: &mut [T], rng: &mut Rng) {
    for i in (1..v.len()).rev() {
        v.swap(i, rng.below(i + 1));
    }
}

/// The scenario of `seed` under `settings`.
pub fn generate(settings: &GeneratorSettings, seed: u64) -> Result<Generated, GenerateError> {
    settings.check()?;
    let drawn = scenario(settings, seed);
    let text = drawn.to_toml().map_err(GenerateError::Write)?;
    let scenario =
        Scenario::parse(&text).map_err(|error| GenerateError::Refused { seed, error })?;
    Ok(Generated { scenario, text })
}

/// Whether the start charge falls short of the first delivery: driving to
/// the first parcel and on to its destination, the shortest ways, at the
/// nominal drain, plus the reserve (so the robot has to recharge first, or
/// on the way).
pub fn needs_recharge(s: &Scenario) -> bool {
    let Some(p) = s.start.parcels.first() else { return false };
    let Place::In(at) = p.at else { return false };
    let seconds =
        s.map.shortest_seconds(s.start.robot, at) + s.map.shortest_seconds(at, p.destination);
    s.start.battery < seconds * s.model.drain_per_s + s.model.reserve
}

fn scenario(s: &GeneratorSettings, seed: u64) -> Scenario {
    let mut rng = Rng::stream(seed, stream::LAYOUT);
    let mut map = layout(s, &mut rng);

    let mut rng = Rng::stream(seed, stream::DOORS);
    for d in &mut map.doors {
        d.seconds = r1(draw(s.door_seconds, &mut rng));
        if rng.chance(s.lockable) {
            d.p_locked = r2(draw(s.p_locked, &mut rng));
            if rng.chance(s.card_reader) {
                d.card_reader = true;
                d.p_unlock = r2(draw(s.p_unlock, &mut rng));
            }
        }
    }
    // Extra doors were kept only where routes stay few, which does not
    // depend on the times: the map is valid as it stands.
    debug_assert!(check::map(&map).is_ok(), "{:?}", check::map(&map));

    let mut rng = Rng::stream(seed, stream::BATTERY);
    let (model, battery) = battery(s, &map, &mut rng);

    let mut rng = Rng::stream(seed, stream::PARCELS);
    let robot = map.rooms[rng.below(map.rooms.len())];
    let start = State {
        robot,
        battery: battery.max(start_charge(&map, &model, robot)),
        docked: None,
        doors: vec![DoorState::Unknown; map.doors.len()],
        parcels: parcels(s, &map, &mut rng),
    };

    let mut rng = Rng::stream(seed, stream::TRUTH);
    let truth = truth(s, &map, &model, &mut rng);
    Scenario { name: format!("generated-{seed}"), map, model, start, truth }
}

/// The rooms, a random spanning tree of doors plus extra ones, the docks
/// and the reception; every door open, without a reader, 10 s (the doors'
/// numbers are drawn afterwards).
fn layout(s: &GeneratorSettings, rng: &mut Rng) -> Map {
    let n = count(s.rooms, rng);
    let mut names = Room::ALL;
    shuffle(&mut names, rng);
    let rooms = names[..n].to_vec();
    let door = |a: Room, b: Room| DoorSpec {
        // Two room names (at most 9 letters each) fit a name.
        name: Door::named(&format!("{a:?}{b:?}")),
        rooms: (a, b),
        seconds: 10.0,
        card_reader: false,
        p_locked: 0.0,
        p_unlock: 0.0,
    };
    // Room i joins one of the rooms before it: a tree, so every room is reachable.
    let doors: Vec<DoorSpec> = (1..n).map(|i| door(rooms[rng.below(i)], rooms[i])).collect();
    let mut free: Vec<(Room, Room)> = Vec::new();
    for i in 0..n {
        for j in i + 1..n {
            let (a, b) = (rooms[i], rooms[j]);
            if !doors.iter().any(|d| d.rooms == (a, b) || d.rooms == (b, a)) {
                free.push((a, b));
            }
        }
    }
    let k = free.len().min(count(s.extra_doors, rng));
    let mut map = Map { rooms, reception: names[0], doors, docks: Vec::new() };
    for _ in 0..k {
        let (a, b) = free.swap_remove(rng.below(free.len()));
        map.doors.push(door(a, b));
        if !few_routes(&map) {
            // This loop would offer too many routes: it is left out.
            map.doors.pop();
        }
    }
    let mut at: Vec<usize> = (0..n).collect();
    shuffle(&mut at, rng);
    let docks = count(s.docks, rng).min(n);
    map.docks = at[..docks]
        .iter()
        .map(|&i| {
            let room = map.rooms[i];
            // A room name (at most 9 letters) and `Dock` fit a name.
            Dock { name: Charger::named(&format!("{room:?}Dock")), room }
        })
        .collect();
    map.reception = map.rooms[rng.below(n)];
    map
}

/// Whether no two rooms of `map` have more than [`MAX_ROUTES`] routes.
fn few_routes(map: &Map) -> bool {
    map.rooms.iter().all(|&a| {
        map.rooms
            .iter()
            .all(|&b| a >= b || check::count_routes(map, a, b, MAX_ROUTES + 1) <= MAX_ROUTES)
    })
}

/// The estimates with a drain that lets a full battery cover the longest
/// shortest way between two rooms (at the worst drain, plus the reserve),
/// `low_battery` at least that way's nominal need; and a start charge drawn
/// from the settings.
fn battery(s: &GeneratorSettings, map: &Map, rng: &mut Rng) -> (Model, f64) {
    let mut model = Model::default();
    let longest = map
        .rooms
        .iter()
        .flat_map(|&a| map.rooms.iter().map(move |&b| map.shortest_seconds(a, b)))
        .fold(0.0, f64::max);
    let most = (100.0 - model.reserve) / (longest * model.drain_spread.1);
    // Rounded down to a thousandth (and a hair below the cap), so the cap
    // still holds.
    model.drain_per_s = (draw(s.drain_per_s, rng).min(most) * 1000.0 - 1e-6).floor() / 1000.0;
    let need = longest * model.drain_per_s + model.reserve;
    model.low_battery = model.low_battery.max(need.ceil() + 1.0).min(100.0);
    (model, r1(draw(s.battery, rng)))
}

/// The least start charge in `robot`'s room that reaches a dock at the
/// worst drain, rounded up to a whole percent.
fn start_charge(map: &Map, m: &Model, robot: Room) -> f64 {
    let to_dock =
        map.docks.iter().map(|d| map.shortest_seconds(robot, d.room)).fold(f64::INFINITY, f64::min);
    // A full battery covers any shortest way: this is at most 100.
    (to_dock * m.drain_per_s * m.drain_spread.1).ceil().min(100.0)
}

/// The parcels: each in a room other than the reception (a parcel there
/// counts as delivered), bound for another room.
fn parcels(s: &GeneratorSettings, map: &Map, rng: &mut Rng) -> Vec<Parcel> {
    let n = count(s.parcels, rng);
    let sources: Vec<Room> = map.rooms.iter().copied().filter(|&r| r != map.reception).collect();
    PACKAGES[..n]
        .iter()
        .map(|name| {
            let at = sources[rng.below(sources.len())];
            let others: Vec<Room> = map.rooms.iter().copied().filter(|&r| r != at).collect();
            Parcel {
                package: Package::named(name),
                at: Place::In(at),
                destination: others[rng.below(others.len())],
                reward: r1(draw(s.reward, rng)),
            }
        })
        .collect()
}

/// The truth: lockable doors locked with their estimated odds (unless that
/// would cut a room off, for a door without a reader), readers that accept
/// the card with their estimated odds moved by up to `estimate_gap` (never
/// below 0.05), and a drain inside the estimates' spread.
fn truth(s: &GeneratorSettings, map: &Map, m: &Model, rng: &mut Rng) -> Truth {
    let mut doors: Vec<DoorTruth> = Vec::new();
    for (i, spec) in map.doors.iter().enumerate() {
        let mut locked = rng.chance(spec.p_locked);
        let accepts = if spec.card_reader {
            r2((spec.p_unlock + rng.uniform(-s.estimate_gap, s.estimate_gap)).clamp(0.05, 1.0))
        } else {
            0.0
        };
        if locked && !spec.card_reader {
            // Locked so far: the doors before this one as drawn, this one
            // locked, the rest open.
            let blocked = |j: usize| {
                let d = &map.doors[j];
                j == i || (j < i && doors[j].locked && !d.card_reader)
            };
            locked = connected(map, blocked);
        }
        doors.push(DoorTruth { door: spec.name, locked, accepts });
    }
    let slowness = r2(rng.uniform(1.0, 1.2));
    // Inside the model's spread with room for the rounding.
    let (lo, hi) = m.drain_spread;
    let factor = rng.uniform(lo + 0.05 * (hi - lo), hi - 0.05 * (hi - lo));
    let drain_per_s = (m.drain_per_s * factor / slowness * 1e5).round() / 1e5;
    Truth { doors, drain_per_s, slowness }
}

/// Whether every room is reachable from the first through the doors that
/// are not `blocked` (by index).
fn connected(map: &Map, blocked: impl Fn(usize) -> bool) -> bool {
    let Some(&first) = map.rooms.first() else { return true };
    let mut reached = vec![first];
    let mut k = 0;
    while k < reached.len() {
        let at = reached[k];
        for (i, d) in map.doors.iter().enumerate() {
            if let Some(next) = d.other_side(at).filter(|n| !blocked(i) && !reached.contains(n)) {
                reached.push(next);
            }
        }
        k += 1;
    }
    reached.len() == map.rooms.len()
}
