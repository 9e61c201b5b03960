//! # rae: the refinement acting engine
//!
//! This room is for acting: an [`Actor`] takes root tasks from its
//! [`TaskQueue`], gives each its own refinement stack, and runs the domain's
//! method bodies for real. Commands go to a [`Platform`] over the command
//! execution queue and come back on the command status queue; the actor
//! adopts what the robot observed. At each task with several applicable
//! instances it consults UPOM (or, as baselines, takes the first or a random
//! one); on failure it retries (Retry with per-method retry counts, as in the
//! reference), propagating failure when no instance is left, rolling nothing
//! back. Every command has a timeout (infinite: the actor waits as long
//! as it takes); a command the robot refuses fails like any other, and a
//! lost robot link ends the run with every open root task failed and the
//! reason in the report.
//!
//! How it runs bodies: a stack's root task is re-run from its record after
//! every command completion and decision (the same replay the planner uses),
//! up to its next command or decision. That keeps bodies plain synchronous
//! functions, needs no threads, and makes interleaving deterministic.
//!
//! It must not know about any concrete robot, middleware or domain:
//! [`SimPlatform`] runs a [`World`] a domain crate provides, and
//! [`ChannelPlatform`] hands the two queues to a middleware bridge.

mod actor;
mod check_world;
mod platform;
mod report;
mod sim;

pub use actor::{ActingCost, Actor, ActorError, ActorSettings, Mode, RolloutSink, TaskQueue};
pub use check_world::{check_world, Gap, WorldCheck, WorldCheckError, WorldReport};
pub use platform::{ChannelPlatform, CommandId, Platform, PlatformError, RobotLink, Status};
pub use report::{CandidateLog, ChoiceBy, CommandLog, DecisionLog, Problem, RootReport, RunReport};
pub use sim::{Report, SimPlatform, World};
