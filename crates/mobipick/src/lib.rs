//! # mobipick: the object-collection domain
//!
//! This room is for the paper's flagship domain: the hierarchical
//! operational model of object collection by the Mobipick mobile
//! manipulator (section III, Table I and the two listings). It holds the
//! state variables, the ten tasks and eight commands (plus the e-stop events
//! and a wait), the refinement methods, the planner's command models built
//! from the expert's estimates, and scenario files with their validation.
//!
//! It must not know about the actor, the planner's internals or the
//! simulated world's truth beyond reading it from scenario files: the
//! simulator and the command line live in crates that depend on this one.

mod config;
mod domain;
mod memo;
mod methods;
mod scenario;
mod state;
mod types;
mod view;

pub use config::{Estimates, Layout, ObjectSpec, Perception, TableSpec};
pub use domain::{Command, Mobipick, Observation, Params, Task};
pub use scenario::{Fault, ObjectTruth, PlannerSpec, Scenario, ScenarioError, Truth};
pub use state::{Belief, Pose, State};
pub use types::{
    ArmPose, ObjId, ObjSet, ObjectClass, Place, Robot, Surface, TableId, MAX_OBJECTS, MAX_TABLES,
};
pub use view::Viewer;
