//! # domain_explore: the reference's explore domain (EE)
//!
//! A UAV and rovers survey a terrain: each activity (survey, monitor,
//! screen, sample, process) needs its equipment, carried to the location;
//! data is brought back to the base, by ground or by the UAV; batteries are
//! recharged at the charger `c1`; an alien sighting sends a rover to deal
//! with it. Written in our own words from the authors'
//! `domains/explore/domain_explore.py` and `env_explore.py`
//! (patras91/rae_release, BSD-3): the same tasks, the same methods in the
//! same order, the same command preconditions, outcome probabilities and
//! durations, the reference's heuristic `h2`, its problems converted by
//! `tools/reference/convert_explore.py` into `problems/reference/explore`.
//!
//! Costs and time: the reference's actor runs in its `Counter` clock mode,
//! where a command advances the clock by its `DURATION.COUNTER` entry and the
//! efficiency books 1 / that entry for a success and 1/20 for a failure; its
//! `DURATION.TIME` table is read only in the wall-clock mode. Here the
//! COUNTER table is both the command's duration in the simulated world and
//! its booked cost ([`opmodel::ActingCost::Model`]); the failure cost of 20
//! is the rules' `failure_cost`.
//!
//! Files: `ids.rs` the vocabulary; `terrain.rs` the rigid data and shortest
//! paths; `state.rs` the state, the commands and what they do; `methods.rs`
//! the tasks and methods; `domain.rs` the `Domain` impl; `world.rs` the
//! simulated world; `problem.rs` the problem format; `run.rs` the suite.
//!
//! This room must not know about the CLI, other domains or the evaluation
//! scripts: it gives [`DomainSuite`] and its parts.

mod domain;
mod features;
mod ids;
mod methods;
mod problem;
mod run;
mod state;
mod terrain;
mod world;

pub use domain::{Explore, Observation, NO_PENALTY};
pub use features::FEATURE_VERSION;
pub use ids::{Activity, Loc, Robot, Thing, Where};
pub use methods::{Params, Task};
pub use problem::{Problem, ProblemError};
pub use run::{actor_settings, measures, run_problem, DomainSuite};
pub use state::{duration, p, run, touched, Bot, Command, Ran, State, DATA_CAPACITY, FULL_CHARGE};
pub use terrain::{Durations, Terrain};
pub use world::{Field, Pace};
