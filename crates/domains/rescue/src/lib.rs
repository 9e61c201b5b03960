//! # domain_rescue: the reference's search-and-rescue domain ("SR")
//!
//! Drones survey locations; when one sees a person it calls a wheeled robot,
//! which fetches medicine and helps (clears debris, or supports the injured).
//! Written in our own words from the authors' `domains/rescue/domain_rescue.py`
//! (patras91/rae_release, BSD-3): the same tasks, methods in the same order,
//! the same command functions and outcome chances, the reference's cost
//! table (`DURATION.COUNTER`) as the cost of a command. Its problem files are
//! converted by `tools/reference/convert_rescue.py` into
//! `problems/reference/rescue/<set>/<problem>.toml` (format: README.md).
//!
//! This room holds the domain ([`Rescue`]), its simulated world
//! ([`RescueWorld`], the reference's execution), the problem format
//! ([`Problem`]) and the benchmark interface ([`DomainSuite`]). It must not
//! know about the CLI, other domains or the engine's internals: it uses
//! opmodel, rae and upom through their public API and the suite's trait.

mod bench;
mod check;
mod commands;
mod domain;
mod features;
mod map;
mod methods;
mod numpy;
mod problem;
mod types;
mod world;

pub use bench::{actor_settings, run_problem, world_stream, DomainSuite, WORLD_STREAM};
pub use commands::{apply, success_probability, visible};
pub use domain::{Rescue, NO_ESTIMATE};
pub use features::FEATURE_VERSION;
pub use map::{DistanceWord, Duration, Durations, Map, PersonInfo, RobotInfo};
pub use numpy::Mt19937;
pub use problem::{Problem, ProblemError};
pub use types::{
    Altitude, Camera, Command, Image, Loc, LocStatus, Observation, Params, Person, PersonStatus,
    Point, Robot, RobotKind, RobotStatus, State, Task, Weather,
};
pub use world::{changes, RescueWorld};
