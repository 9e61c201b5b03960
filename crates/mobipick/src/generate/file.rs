//! A scenario as its file writes it: the same keys and the same
//! table-local numbers the parser reads (table and object names, degrees,
//! positions on a table's top), so that writing it out and reading it back
//! loses nothing. [`Scenario`] itself holds world poses in radians, which
//! do not convert back to the file's numbers bit for bit.
//!
//! [`Scenario`]: crate::Scenario

use crate::config::{Estimates, Exploration, Methods, Perception};
use crate::scenario::{PlannerSpec, Truth};
use crate::types::{ObjectClass, Side};
use serde::{Deserialize, Serialize};

/// A scenario file's contents, field for field.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// Trial id.
    pub trial: String,
    /// Description.
    pub name: String,
    /// Seed of the run.
    pub seed: u64,
    /// The paper's methods or the learning ones.
    pub methods: Methods,
    /// How the learning methods explore (`None`: the methods' default).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub explore: Option<Exploration>,
    /// LIMIT of the collection loop, s.
    pub limit: f64,
    /// Where the robot starts.
    pub start: FilePose,
    /// Utility constants (Eq. 1).
    pub utility: FileUtility,
    /// Planner settings.
    pub planner: PlannerSpec,
    /// The expert's estimates.
    pub estimates: Estimates,
    /// Camera and views.
    pub perception: Perception,
    /// The world's truth.
    pub truth: Truth,
    /// Tables, by id.
    pub tables: Vec<FileTable>,
    /// Objects, by id.
    pub objects: Vec<FileObject>,
    /// Injected faults.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub faults: Vec<FileFault>,
    /// World events.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub events: Vec<FileEvent>,
}

/// `start = { x, y, theta }`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FilePose {
    /// m.
    pub x: f64,
    /// m.
    pub y: f64,
    /// rad.
    pub theta: f64,
}

/// `[utility]`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileUtility {
    /// Share of a reward earned whenever it is delivered.
    pub c1: f64,
    /// Share that decays with time.
    pub c2: f64,
    /// Decay rate, 1/s.
    pub k: f64,
    /// Time limit, s: later deliveries earn nothing.
    pub eta: f64,
}

/// One `[[tables]]` entry.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileTable {
    /// Name.
    pub name: String,
    /// Centre, m.
    pub x: f64,
    /// Centre, m.
    pub y: f64,
    /// Yaw, degrees.
    pub yaw_deg: f64,
    /// Extent along the table's x, m.
    pub depth: f64,
    /// Extent along the table's y, m.
    pub width: f64,
    /// Height of the top, m.
    pub height: f64,
    /// Whether objects are collected on it.
    #[serde(default, skip_serializing_if = "is_false")]
    pub target: bool,
    /// Other sides the base can stand at.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub sides: Vec<Side>,
}

/// One `[[objects]]` entry.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileObject {
    /// Name (its type).
    pub name: String,
    /// Tool or box.
    pub class: ObjectClass,
    /// Reward (none for a box).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reward: Option<f64>,
    /// The expert's probability that collecting it works.
    pub success: f64,
    /// Size, m (only for a name without a known size).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub size: Option<[f64; 3]>,
    /// The table it stands on.
    pub table: String,
    /// Table-local x, m.
    pub x: f64,
    /// Table-local y, m.
    pub y: f64,
    /// Degrees from facing the robot's side of the table.
    pub yaw_deg: f64,
    /// True grasp success.
    pub grasp: f64,
    /// Detection confidence at the best distance and angle.
    pub visibility: f64,
    /// How fast confidence falls with the viewing angle.
    pub angle_sensitivity: f64,
    /// Distance of the best detections, m.
    pub best_distance: f64,
}

/// Kinds of `[[faults]]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FaultKind {
    /// Drives to a table fail.
    Navigation,
    /// The e-stop engages.
    EStop,
}

/// One `[[faults]]` entry: one flat table, as the parser reads it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileFault {
    /// Which fault.
    pub kind: FaultKind,
    /// Navigation: the table.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub table: Option<String>,
    /// Navigation: how many drives fail.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub count: Option<u32>,
    /// Navigation: only drives after exploration fail.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub after_explore: Option<bool>,
    /// E-stop: when, s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub at: Option<f64>,
    /// E-stop: for how long, s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duration: Option<f64>,
}

/// Kinds of `[[events]]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EventKind {
    /// A person moves an object to a table.
    Move,
    /// An object appears where the file puts it.
    Appear,
    /// An object is taken away.
    Disappear,
    /// A table cannot be reached for a while.
    Block,
}

/// One `[[events]]` entry: one flat table, as the parser reads it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileEvent {
    /// What happens.
    pub kind: EventKind,
    /// The object (move, appear, disappear).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub object: Option<String>,
    /// The table (move, block).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub table: Option<String>,
    /// Move: table-local x, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub x: Option<f64>,
    /// Move: table-local y, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub y: Option<f64>,
    /// Block: how long, s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duration: Option<f64>,
    /// Trigger: at this time, s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub at: Option<f64>,
    /// Trigger: after the first perception of this table.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub after_perceived: Option<String>,
    /// Trigger: after the first perception of this table from its base pose.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub after_base_perceived: Option<String>,
}

fn is_false(b: &bool) -> bool {
    !*b
}

/// Why a scenario file's text could not be written or read.
#[derive(Debug, thiserror::Error)]
pub enum FileError {
    /// The value has no TOML form.
    #[error("cannot write the scenario as TOML: {0}")]
    Write(#[from] toml::ser::Error),
    /// The text is not a scenario file of this shape.
    #[error("cannot read the scenario's TOML: {0}")]
    Read(#[from] toml::de::Error),
}

impl ScenarioFile {
    /// The file's text (what [`crate::Scenario::parse`] reads).
    pub fn to_toml(&self) -> Result<String, FileError> {
        Ok(toml::to_string(self)?)
    }

    /// Read a file's text back (the shape only: [`crate::Scenario::parse`] checks it).
    pub fn from_toml(text: &str) -> Result<ScenarioFile, FileError> {
        Ok(toml::from_str(text)?)
    }
}
