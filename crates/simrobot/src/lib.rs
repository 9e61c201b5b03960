//! # simrobot: the simulated Mobipick and its lab
//!
//! This room is for the truth the robot acts in: true object poses on
//! tables, the box and its contents, the robot's true pose, and how the
//! hardware really behaves (travel times, navigation failures, localisation
//! noise, a detector whose confidence depends on distance, viewing angle and
//! object type with the 0.5 threshold, grasps that depend on pose error, an
//! e-stop). It sits behind the actor's `Platform` as a discrete-event
//! platform, so a trial takes milliseconds of wall time.
//!
//! It must not be read by the planner: the domain's command models use the
//! expert's estimates, and the gap between the two is the point (a run
//! that calibrates online learns them from the commands' ends, as a robot
//! would: [`OnlineCalibration`]). It knows nothing of how the actor or
//! planner work inside.

pub mod bench;
mod detect;
mod online;
mod trial;
mod world;

pub use detect::{confidence, THRESHOLD};
pub use online::OnlineCalibration;
pub use trial::{
    actor_mode, first_table_choice, planner_settings, row, run, run_observed, Chooser, RunOptions,
    Seen, SimActor, TrialResult, TrialRun,
};
pub use world::{Happening, SimWorld, Whereabouts};
