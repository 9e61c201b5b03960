//! Seeded scenario generators for object collection: tables, tools and a
//! box laid out in a lab, rewards and success probabilities, faults
//! (navigation, perception, grasp, e-stop) and world events at set rates,
//! and the planner's estimates a set distance from the world's truth.
//!
//! Every draw comes from [`opmodel::Rng`] streams of the one seed, so a
//! seed gives the same scenario text byte for byte. The generator only
//! constructs values the parser accepts (see [`layout`] for the geometry);
//! it still parses its own text, and a refusal is a typed error (a bug
//! here), never a reason to draw again.

mod file;
mod hazards;
mod layout;
mod settings;

pub use file::{
    EventKind, FaultKind, FileError, FileEvent, FileFault, FileObject, FilePose, FileTable,
    FileUtility, ScenarioFile,
};
pub use settings::{
    FaultRates, GeneratorSettings, Interval, MAX_ESTIMATE_GAP, MAX_LAB_SIZE, MIN_LIMIT,
};

use crate::config::{Estimates, Perception};
use crate::scenario::{Scenario, ScenarioError, Truth};
use crate::types::ObjectClass;
use opmodel::Rng;

/// Why no scenario was generated.
#[derive(Debug, thiserror::Error)]
pub enum GenerateError {
    /// A setting could draw an invalid scenario.
    #[error("generator setting `{field}`: {message}")]
    Settings {
        /// The setting.
        field: &'static str,
        /// What is wrong with it.
        message: String,
    },
    /// The scenario could not be written as TOML.
    #[error(transparent)]
    File(#[from] FileError),
    /// The parser refused a generated scenario: a bug of the generator.
    #[error("the scenario generated from seed {seed} is refused (a generator bug): {error}")]
    Refused {
        /// The seed.
        seed: u64,
        /// The parser's error (boxed: it is large and rare).
        error: Box<ScenarioError>,
    },
}

/// A generated scenario: its file contents, their text and the checked scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct Generated {
    /// What the file says, field for field.
    pub file: ScenarioFile,
    /// The file's text.
    pub text: String,
    /// The text, parsed and checked.
    pub scenario: Scenario,
}

/// Known tool names (their sizes are known: no `size` is written).
const TOOLS: [&str; 8] = [
    "multimeter",
    "power_drill",
    "mustard",
    "relay",
    "screwdriver",
    "cracker_box",
    "sugar_box",
    "tomato_soup_can",
];

/// The box's name (a known size).
const BOX: &str = "klt_box";

/// Independent streams of a seed, so that changing one rate leaves the
/// draws of everything else as they were.
mod stream {
    pub const LAYOUT: u64 = 1;
    pub const OBJECTS: u64 = 2;
    pub const TRUTH: u64 = 3;
    pub const FAULTS: u64 = 4;
    pub const EVENTS: u64 = 5;
}

/// Rounded to a millimetre (or a thousandth): the files stay readable and
/// the numbers read back exactly.
fn r3(v: f64) -> f64 {
    (v * 1000.0).round() / 1000.0
}

/// Rounded to a tenth of a millimetre.
fn r4(v: f64) -> f64 {
    (v * 10_000.0).round() / 10_000.0
}

/// Rounded to a tenth (degrees, seconds, rewards).
fn r1(v: f64) -> f64 {
    (v * 10.0).round() / 10.0
}

/// A whole number drawn uniformly from `[min, max]`.
fn count(i: Interval<usize>, rng: &mut Rng) -> usize {
    i.min + rng.below(i.max - i.min + 1)
}

/// The scenario of `seed` under `settings`.
pub fn generate(settings: &GeneratorSettings, seed: u64) -> Result<Generated, GenerateError> {
    settings.check()?;
    let file = draw(settings, seed);
    let text = file.to_toml()?;
    let scenario = Scenario::parse(&format!("generated-{seed}.toml"), &text)
        .map_err(|e| GenerateError::Refused { seed, error: Box::new(e) })?;
    Ok(Generated { file, text, scenario })
}

fn draw(s: &GeneratorSettings, seed: u64) -> ScenarioFile {
    let perception = Perception::default();
    let mut rng = Rng::stream(seed, stream::LAYOUT);
    let n_tables = count(s.tables, &mut rng);
    let target = rng.below(n_tables);
    let mut k = 0;
    let names: Vec<String> = (0..n_tables)
        .map(|i| {
            if i == target {
                "target_table".to_string()
            } else {
                k += 1;
                format!("table_{k}")
            }
        })
        .collect();
    let mut lab = layout::draw(s, &perception, &names, target, &mut rng);
    let sources: Vec<usize> = (0..n_tables).filter(|&i| i != target).collect();

    let mut rng = Rng::stream(seed, stream::TRUTH);
    let truth = draw_truth(s, &mut rng);
    let estimates = draw_estimates(s, &truth, &mut rng);
    let limit = r1(rng.uniform(s.limit.min, s.limit.max));
    let c1 = r3(rng.uniform(0.1, 0.3));
    let utility = FileUtility {
        c1,
        c2: r3(1.0 - c1),
        k: (rng.uniform(0.001, 0.003) * 1e5).round() / 1e5,
        eta: r1(limit * rng.uniform(0.5, 1.0)),
    };

    let mut rng = Rng::stream(seed, stream::OBJECTS);
    let (objects, placed) = draw_objects(s, &mut lab, &sources, &mut rng);

    let mut rng = Rng::stream(seed, stream::FAULTS);
    let faults = hazards::faults(s, &lab.tables, limit, &mut rng);

    let mut rng = Rng::stream(seed, stream::EVENTS);
    let events = hazards::events(s, &mut lab, &sources, &objects, &placed, limit, &mut rng);

    ScenarioFile {
        trial: format!("gen-{seed}"),
        name: format!("Generated scenario (seed {seed})"),
        seed,
        methods: s.methods,
        explore: s.explore,
        limit,
        start: lab.start,
        utility,
        planner: s.planner.clone(),
        estimates,
        perception,
        truth,
        tables: lab.tables,
        objects,
        faults,
        events,
    }
}

/// The world's truth: the defaults' times and speed scaled by 0.8-1.25,
/// drives failing at the set rate, places and stores nearly always working.
fn draw_truth(s: &GeneratorSettings, rng: &mut Rng) -> Truth {
    let d = Truth::default();
    let mut scaled = |v: f64| r3(v * rng.uniform(0.8, 1.25));
    Truth {
        speed: scaled(d.speed),
        drive_overhead: scaled(d.drive_overhead),
        arm_time: scaled(d.arm_time),
        perceive_time: scaled(d.perceive_time),
        read_time: scaled(d.read_time),
        grasp_time: scaled(d.grasp_time),
        place_time: scaled(d.place_time),
        store_time: scaled(d.store_time),
        nav_failure: r3(rng.uniform(s.nav_failure.min, s.nav_failure.max)),
        place_success: r3(rng.uniform(0.9, 1.0)),
        loaded_box_grasp: r3(rng.uniform(0.7, 0.95)),
        ..d
    }
}

/// A time or speed as the expert estimates it: off by a factor of up to
/// `1 + gap` either way (exactly the truth when `gap` is 0).
fn off(v: f64, gap: f64, rng: &mut Rng) -> f64 {
    let l = gap.ln_1p();
    r3(v * rng.uniform(-l, l).exp())
}

/// A probability as the expert estimates it: off by up to `gap`.
fn off_p(p: f64, gap: f64, rng: &mut Rng) -> f64 {
    r3((p + rng.uniform(-gap, gap)).clamp(0.0, 1.0))
}

/// The expert's estimates of the truth's numbers; the belief's own
/// settings (detection, waits, priors) keep their defaults.
fn draw_estimates(s: &GeneratorSettings, t: &Truth, rng: &mut Rng) -> Estimates {
    let g = s.estimate_gap;
    Estimates {
        speed: off(t.speed, g, rng),
        drive_overhead: off(t.drive_overhead, g, rng),
        nav_success: off_p(1.0 - t.nav_failure, g, rng),
        arm_time: off(t.arm_time, g, rng),
        perceive_time: off(t.perceive_time, g, rng),
        read_time: off(t.read_time, g, rng),
        grasp_time: off(t.grasp_time, g, rng),
        place_time: off(t.place_time, g, rng),
        store_time: off(t.store_time, g, rng),
        place_success: off_p(t.place_success, g, rng),
        loaded_box_grasp: off_p(t.loaded_box_grasp, g, rng),
        ..Estimates::default()
    }
}

/// Tools (and the box) on free slots of random source tables, with their
/// rewards, probabilities and perception and grasp faults.
fn draw_objects(
    s: &GeneratorSettings,
    lab: &mut layout::Lab,
    sources: &[usize],
    rng: &mut Rng,
) -> (Vec<FileObject>, Vec<usize>) {
    let n_tools = count(s.tools, rng);
    let with_box = rng.chance(s.box_chance);
    let mut names = TOOLS;
    layout::shuffle(&mut names, rng);
    let mut objects = Vec::new();
    // The table index of each object, for the events that move them.
    let mut placed = Vec::new();
    for i in 0..n_tools + usize::from(with_box) {
        let is_box = i == n_tools;
        let (name, size) = if is_box {
            (BOX.to_string(), None)
        } else if i < TOOLS.len() {
            (names[i].to_string(), None)
        } else {
            // Each name appears once: a second of a kind is numbered and
            // written with its kind's size.
            let base = names[i % TOOLS.len()];
            // Sizes to a tenth of a millimetre (centimetres / 100 are not exact).
            let v = geometry::sizes::by_name(base).map(|v| [v.x, v.y, v.z].map(r4));
            (format!("{base}_{}", i / TOOLS.len() + 1), v)
        };
        // The settings' check gave the source tables a slot per object.
        let open: Vec<usize> =
            sources.iter().copied().filter(|&t| !lab.free[t].is_empty()).collect();
        let t = open[rng.below(open.len())];
        let free = &mut lab.free[t];
        let (x, y) = free.swap_remove(rng.below(free.len()));
        let nominal = r3(rng.uniform(s.grasp.min, s.grasp.max));
        let success = off_p(nominal, s.estimate_gap, rng);
        let grasp =
            if rng.chance(s.faults.grasp) { r3(nominal * rng.uniform(0.05, 0.3)) } else { nominal };
        let (yaw_deg, angle_sensitivity) = if rng.chance(s.faults.perception) {
            (r1(180.0 + rng.uniform(-15.0, 15.0)), r3(rng.uniform(5.0, 8.0)))
        } else {
            (r1(rng.uniform(-30.0, 30.0)), r3(rng.uniform(0.0, 1.5)))
        };
        objects.push(FileObject {
            name,
            class: if is_box { ObjectClass::Box } else { ObjectClass::Tool },
            reward: (!is_box).then(|| r1(rng.uniform(s.reward.min, s.reward.max))),
            success,
            size,
            table: lab.tables[t].name.clone(),
            x,
            y,
            yaw_deg,
            grasp,
            visibility: r3(rng.uniform(0.85, 1.0)),
            angle_sensitivity,
            best_distance: r3(rng.uniform(0.8, 1.3)),
        });
        placed.push(t);
    }
    (objects, placed)
}
