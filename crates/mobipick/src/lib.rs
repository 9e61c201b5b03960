//! # mobipick: the object-collection domain
//!
//! This room is for the paper's flagship domain: the hierarchical
//! operational model of object collection by the Mobipick mobile
//! manipulator (section III, Table I and the two listings). It holds the
//! state variables, the ten tasks and eight commands (plus the e-stop events
//! and a wait), the refinement methods (the paper's listings, and by
//! default the learning ones: a belief over where each object may be,
//! updated by every perception, and choices to look again or move on, from
//! the other sides of a table a layout declares), the
//! planner's command models built from the expert's estimates, scenario
//! files with their validation, and
//! the checks of decisions, logs and robot reports against the layout (the
//! `check_*` hooks of `opmodel::Domain`: ids in range, poses within
//! [`LAB_BOUND_M`], views in the perception sets, consistent facts), and
//! the declaration of its estimates for calibration from run logs
//! ([`Calibration`]: which commands inform which estimate).
//!
//! It must not know about the actor, the planner's internals or the
//! simulated world's truth beyond reading it from scenario files: the
//! simulator and the command line live in crates that depend on this one.

mod belief;
mod calibration;
mod check;
mod config;
mod domain;
mod features;
pub mod generate;
mod memo;
mod methods;
mod scenario;
mod sight;
mod state;
mod types;
mod view;

pub use calibration::Calibration;
pub use check::{check_pose, HEADING_BOUND_RAD, JOINT_LIMIT_DEG, LAB_BOUND_M};
pub use config::{Estimates, Exploration, Layout, Methods, ObjectSpec, Perception, TableSpec};
pub use domain::{Command, Mobipick, Observation, Params, Task};
pub use features::FEATURE_VERSION;
pub use generate::{generate, GenerateError, Generated, GeneratorSettings, ScenarioFile};
pub use scenario::{
    Change, Fault, ObjectTruth, PlannerSpec, Scenario, ScenarioError, Trigger, Truth, WorldEvent,
    MAX_EVENTS, MAX_SCENARIO_BYTES, MAX_VIEWS, NAME_CAP,
};

/// The accepted range of every numeric field of a scenario file (the table
/// `RELIABILITY.md` prints) and the rules between fields.
pub mod ranges {
    pub use crate::scenario::{pattern_of, range_of, Bound, FieldRange, Kind, FIELD_RANGES};
}
pub use state::{Belief, Pose, State};
pub use types::{
    ArmPose, ObjId, ObjSet, ObjectClass, Place, Robot, Side, Surface, TableId, TableSet,
    MAX_OBJECTS, MAX_TABLES,
};
pub use view::Viewer;
