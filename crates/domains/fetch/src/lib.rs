//! # domain_fetch: the reference's fetch domain ("CR")
//!
//! A chargeable robot searches a map of locations for an object and fetches
//! it; each move uses charge (one unit per edge, full is 4), and a charger
//! may be visited, carried along, or be carried by another robot.
//! Emergencies arrive as root tasks for the same robot: it drops what it
//! carries, goes to the emergency and addresses it, while its other root
//! tasks wait for it to be over. Written in our own words from the authors'
//! `domains/fetch/domain_fetch.py` (patras91/rae_release, BSD-3): the same
//! tasks, methods in the same order, commands with the same preconditions,
//! outcome probabilities and costs; their problem files are converted by
//! `tools/reference/convert_fetch.py` into `problems/reference/fetch/`.
//!
//! This room is for the domain, its problem format, its simulated world and
//! its [`suite::Suite`]. It must not know about the CLI, about other domains,
//! or about how the engine plans and acts inside (only the opmodel, rae and
//! suite interfaces).
//!
//! Files: `types.rs` the vocabulary and belief; `problem.rs` the format and
//! its checks; `commands.rs` the command functions, shared by the model and
//! the world as the reference shares them; `methods.rs` the methods;
//! `domain.rs` the `Domain` impl; `world.rs` the simulated world; `running.rs`
//! the suite interface; `bare.rs` the bare loop (rollouts without the
//! engine, the floor its cost per rollout is measured against); `bench.rs`
//! the benchmark decision.

mod bare;
pub mod bench;
mod commands;
mod domain;
mod features;
mod methods;
mod problem;
mod running;
mod types;
mod world;

pub use bare::{BareError, BareLoop};
pub use commands::{chance, counter_cost, Ran};
pub use domain::{Clock, Fetch};
pub use features::FEATURE_VERSION;
pub use problem::{parse, Arrival, Durations, Map, NoEvent, Problem, ProblemError};
pub use running::{actor_settings, never_give_up, run_problem, DomainSuite};
pub use types::{Command, FailWhy, Loc, Observation, Pos, Robot, RobotState, State, Task, Thing};
pub use world::{FetchWorld, STEP_ORDER, WORLD_STREAM};
