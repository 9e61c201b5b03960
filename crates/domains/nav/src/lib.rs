//! # domain_nav: the reference's nav domain ("SD"): robots fetching objects past spring doors.
//!
//! Written in our own words from the authors' `domains/nav/domain_nav.py`
//! and `env_nav.py` (patras91/rae_release, BSD-3). A spring door closes
//! unless held; each robot has one arm, to carry an object or hold a door;
//! the kind of a door is unknown until someone passes it. Tasks `fetch`,
//! `moveTo`, `moveThroughDoorway`, `unlatch` and the `collision` event,
//! their methods in the reference's order, and its commands with their
//! checks, outcome probabilities and durations.
//!
//! This room holds the domain, its problem format and simulated world and
//! its `suite::Suite`; it must not know about the CLI, about other domains
//! or about how the engine plans and acts inside.
//!
//! ## Durations: which table for what
//!
//! A problem has two tables, `DURATION.TIME` and `DURATION.COUNTER`. The
//! reference's efficiency books a succeeded command at its COUNTER entry
//! (`RAE1Stack.GetEfficiency`, `UPOM.GetUtility`; `helpRobot` at a fixed 7)
//! and a failed one (the `fail` command included) at 20. Its simulated
//! time is COUNTER too: batch runs use the `Counter` clock, which adds a
//! command's COUNTER entry when it runs its course; TIME is read only by
//! the wall-clock mode (`timer.py`, which cannot run: it tests
//! `self.code`). So ours books [`Domain::cost`](opmodel::Domain::cost) from
//! COUNTER (`ActingCost::Model`) and keeps TIME only as data. Yet the
//! reference's simulated time decides nothing: tasks arrive by *round* of
//! its actor's loop (`tasks = {5: ...}` is the fifth round), and its stacks
//! advance one step per round whatever a command's duration (a step is a
//! command or a method attempt). Under `Rules::reference_world` our clock
//! therefore counts rounds ([`RoundPlatform`]): a task arrives in round
//! `at`, and a command takes effect after the method attempts its root
//! made since its previous command, one round each, and is answered a
//! round later. Under our rules a command lasts its COUNTER entry
//! ([`Clock::Durations`]).
//!
//! Files: `types.rs` the vocabulary, `map.rs` the rigid variables and the
//! path search, `commands.rs` what each command does (model and world),
//! `methods.rs` the methods, `domain.rs` the `Domain` impl, `problem.rs`
//! the problem format, `world.rs` the simulated world, `rounds.rs`
//! the reference's round clock, `suite.rs` the `Suite`.

mod commands;
mod domain;
mod features;
mod map;
mod methods;
mod problem;
mod rounds;
mod suite;
mod types;
mod world;

pub use commands::{
    run as run_command, Ended, Side, P_MOVE, P_PASS_UNKNOWN, P_UNLATCH1, P_UNLATCH2,
};
pub use domain::{Nav, AT_GOAL, NO_FREE_ROBOT};
pub use features::FEATURE_VERSION;
pub use map::{Durations, Map, HELP_ROBOT_COST};
pub use problem::{Arrival, DurationTable, Problem, ProblemError};
pub use rounds::{run_in_rounds, RoundPlatform};
pub use suite::{actor_settings, clock, never_give_up, run_problem, Clock, DomainSuite};
pub use types::{
    Command, Door, DoorKind, DoorStatus, Load, Loc, Obj, Observation, Params, Place, Robot, State,
    Status, Target, Task,
};
pub use world::NavWorld;
