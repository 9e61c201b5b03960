//! Seeded generator of spring-door problems: 3 to 8 rooms joined by a
//! random spanning tree of passages plus a few more (loops, so that routes
//! differ), doors on some passages, spring or ordinary in the world's
//! truth (the belief starts with every kind unknown and the estimates guess
//! a fair coin), 2 to 4 robots, 1 or 2 objects to fetch (one root task and
//! one robot each), and the world's physics drawn around the expert's
//! estimates: the unlatch, drive and timing figures the model only
//! estimates.
//!
//! Every draw comes from [`opmodel::Rng`] streams of the one seed, so a
//! seed gives the same problem text byte for byte. The generator only
//! constructs problems that [`Problem::check`] accepts; it still parses its
//! own text, and a refusal is a typed error (a generator bug), never a
//! reason to draw again.

use std::fmt;

use opmodel::Rng;
use serde::{Deserialize, Serialize};

use super::{
    Bot, Door, DoorId, Item, Kind, Layout, Load, Loc, Model, Obj, Place, Problem, ProblemError,
    Robot, State, Status, Task, MAX_OBJECTS, MAX_REWARD, MAX_ROBOTS, MAX_ROOMS,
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
    /// Number of rooms.
    pub rooms: Interval<u8>,
    /// Passages beyond the spanning tree that joins the rooms (each makes a loop).
    pub extra_passages: Interval<usize>,
    /// Chance that a passage has a door.
    pub door: f64,
    /// Chance that a door is really a spring door.
    pub spring: f64,
    /// Number of robots (at least 2 when `spring` is above 0).
    pub robots: Interval<usize>,
    /// Number of objects, each fetched by its own robot in its own root
    /// task (at most one per robot).
    pub objects: Interval<usize>,
    /// Reward of an object.
    pub reward: Interval<f64>,
    /// How far the world's physics is from the estimates: a probability
    /// off by up to this, a time by a factor up to `1 + gap` either way.
    pub estimate_gap: f64,
}

impl Default for GeneratorSettings {
    fn default() -> Self {
        GeneratorSettings {
            rooms: between(3, 8),
            extra_passages: between(0, 2),
            door: 0.6,
            spring: 0.5,
            robots: between(2, 4),
            objects: between(1, 2),
            reward: between(5.0, 15.0),
            estimate_gap: 0.2,
        }
    }
}

/// Most passages beyond the tree (route enumeration stays small).
pub const MAX_EXTRA_PASSAGES: usize = 4;

/// Why no problem was generated.
#[derive(Clone, Debug, PartialEq)]
pub enum GenerateError {
    /// A setting could draw an invalid problem.
    Settings {
        /// The setting.
        field: &'static str,
        /// What is wrong with it.
        message: String,
    },
    /// The problem could not be written.
    Write(ProblemError),
    /// The parser refused a generated problem: a bug of the generator.
    Refused {
        /// The seed.
        seed: u64,
        /// Why.
        error: ProblemError,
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
                "the problem generated from seed {seed} is refused (a generator bug): {error}"
            ),
        }
    }
}

impl std::error::Error for GenerateError {}

fn bad(field: &'static str, message: impl Into<String>) -> GenerateError {
    GenerateError::Settings { field, message: message.into() }
}

impl GeneratorSettings {
    /// Refuse settings that could draw an invalid problem.
    pub fn check(&self) -> Result<(), GenerateError> {
        let whole = |field, (min, max): (usize, usize), lo: usize, hi: usize| {
            if min > max || min < lo || max > hi {
                return Err(bad(field, format!("must satisfy {lo} <= min <= max <= {hi}")));
            }
            Ok(())
        };
        let rooms = (usize::from(self.rooms.min), usize::from(self.rooms.max));
        whole("rooms", rooms, 2, usize::from(MAX_ROOMS))?;
        let extra = (self.extra_passages.min, self.extra_passages.max);
        whole("extra_passages", extra, 0, MAX_EXTRA_PASSAGES)?;
        whole("robots", (self.robots.min, self.robots.max), 1, MAX_ROBOTS)?;
        whole("objects", (self.objects.min, self.objects.max), 1, MAX_OBJECTS)?;
        for (field, p) in
            [("door", self.door), ("spring", self.spring), ("estimate_gap", self.estimate_gap)]
        {
            if !(0.0..=1.0).contains(&p) {
                return Err(bad(field, format!("must be in [0, 1], got {p}")));
            }
        }
        if self.spring > 0.0 && self.robots.min < 2 {
            return Err(bad("robots", "a spring door needs a second robot: `robots.min` >= 2"));
        }
        let r = self.reward;
        if !(r.min.is_finite() && 0.0 <= r.min && r.min <= r.max && r.max <= MAX_REWARD) {
            return Err(bad("reward", format!("must satisfy 0 <= min <= max <= {MAX_REWARD}")));
        }
        Ok(())
    }
}

/// A generated problem: the checked problem and its file's text.
#[derive(Clone, Debug, PartialEq)]
pub struct Generated {
    /// The problem, as parsed back from `text`.
    pub problem: Problem,
    /// The file's text (TOML).
    pub text: String,
}

/// Independent streams of a seed, so that changing one setting leaves the
/// draws of the other parts as they were.
mod stream {
    pub const LAYOUT: u64 = 1;
    pub const KINDS: u64 = 2;
    pub const ROBOTS: u64 = 3;
    pub const PHYSICS: u64 = 4;
}

/// Rounded to a tenth.
fn r1(v: f64) -> f64 {
    (v * 10.0).round() / 10.0
}

/// Rounded to a thousandth.
fn r3(v: f64) -> f64 {
    (v * 1000.0).round() / 1000.0
}

/// A whole number drawn uniformly from `[min, max]`.
fn count(min: usize, max: usize, rng: &mut Rng) -> usize {
    min + rng.below(max - min + 1)
}

/// The problem of `seed` under `settings`.
pub fn generate(settings: &GeneratorSettings, seed: u64) -> Result<Generated, GenerateError> {
    settings.check()?;
    let drawn = problem(settings, seed);
    let text = drawn.to_toml().map_err(GenerateError::Write)?;
    let problem = Problem::parse(&text).map_err(|error| GenerateError::Refused { seed, error })?;
    Ok(Generated { problem, text })
}

fn problem(s: &GeneratorSettings, seed: u64) -> Problem {
    let mut rng = Rng::stream(seed, stream::LAYOUT);
    let layout = layout(s, &mut rng);
    let doors = layout.edges.iter().filter(|e| e.2.is_some()).count();

    let mut rng = Rng::stream(seed, stream::KINDS);
    let truth: Vec<Kind> = (0..doors)
        .map(|_| if rng.chance(s.spring) { Kind::Spring } else { Kind::Ordinary })
        .collect();

    let mut rng = Rng::stream(seed, stream::ROBOTS);
    let room = |rng: &mut Rng| Loc(1 + rng.below(usize::from(layout.rooms)) as u8);
    let n_robots = count(s.robots.min, s.robots.max, &mut rng);
    let robots: Vec<Bot> =
        (0..n_robots).map(|_| Bot { at: room(&mut rng), load: Load::Free }).collect();
    // One robot per root task: no more objects than robots.
    let n_objects = count(s.objects.min, s.objects.max, &mut rng).min(n_robots);
    let items: Vec<Item> = (0..n_objects)
        .map(|_| {
            let at = room(&mut rng);
            // Another room: the goal is drawn among the rooms but `at`.
            let mut goal = Loc(1 + rng.below(usize::from(layout.rooms) - 1) as u8);
            if goal.0 >= at.0 {
                goal.0 += 1;
            }
            let reward = r1(rng.uniform(s.reward.min, s.reward.max));
            Item { at: Place::In(at), goal, reward }
        })
        .collect();
    let roots =
        (0..n_objects).map(|k| Task::Fetch { robot: Robot(k as u8), item: Obj(k as u8) }).collect();
    let start = State {
        robots,
        doors: vec![Door { status: Status::Closed, kind: Kind::Unknown }; doors],
        items,
    };

    let mut rng = Rng::stream(seed, stream::PHYSICS);
    let estimates = Model::default();
    let physics = physics(s, &estimates, &mut rng);
    Problem {
        name: format!("generated-{seed}"),
        source: format!("generate.rs, seed {seed}"),
        layout,
        truth,
        start,
        roots,
        estimates,
        physics,
    }
}

/// Rooms `1..=n`, a random spanning tree of passages (room `i` joins one of
/// the rooms before it, so every room is reachable), extra passages between
/// rooms not yet joined, and a door on each passage with chance `door`.
fn layout(s: &GeneratorSettings, rng: &mut Rng) -> Layout {
    let n = count(usize::from(s.rooms.min), usize::from(s.rooms.max), rng);
    let mut pairs: Vec<(u8, u8)> = (2..=n).map(|i| (1 + rng.below(i - 1) as u8, i as u8)).collect();
    let mut free: Vec<(u8, u8)> = Vec::new();
    for a in 1..=n as u8 {
        for b in a + 1..=n as u8 {
            if !pairs.iter().any(|&(x, y)| (x, y) == (a, b) || (x, y) == (b, a)) {
                free.push((a, b));
            }
        }
    }
    let extra = count(s.extra_passages.min, s.extra_passages.max, rng).min(free.len());
    for _ in 0..extra {
        pairs.push(free.swap_remove(rng.below(free.len())));
    }
    let mut doors = 0u8;
    let edges = pairs
        .into_iter()
        .map(|(a, b)| {
            let door = rng.chance(s.door).then(|| {
                doors += 1;
                DoorId(doors - 1)
            });
            (Loc(a), Loc(b), door)
        })
        .collect();
    Layout { rooms: n as u8, edges }
}

/// The world's physics: every time the estimate's scaled by up to `1 + gap`
/// either way, probabilities moved by up to `gap` (a drive keeps working at
/// least half the time, a latch a tenth), rounded to a thousandth.
fn physics(s: &GeneratorSettings, est: &Model, rng: &mut Rng) -> Model {
    let l = s.estimate_gap.ln_1p();
    let mut time = |v: f64| r3(v * rng.uniform(-l, l).exp());
    let (move_s, unlatch_s) = (time(est.move_s), est.unlatch_s.map(&mut time));
    let (hold_s, pass_s, release_s) = (time(est.hold_s), time(est.pass_s), time(est.release_s));
    let (take_s, put_s) = (time(est.take_s), time(est.put_s));
    let gap = s.estimate_gap;
    let mut p = |v: f64, lo: f64| r3((v + rng.uniform(-gap, gap)).clamp(lo, 1.0));
    Model {
        move_s,
        unlatch_s,
        hold_s,
        pass_s,
        release_s,
        take_s,
        put_s,
        p_move: p(est.p_move, 0.5),
        p_unlatch: [p(est.p_unlatch[0], 0.1), p(est.p_unlatch[1], 0.1)],
        p_spring: 0.0, // unused: every kind is known in the truth
        door_s: est.door_s,
    }
}
