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
//! back. A command kind that keeps failing is retried after growing pauses
//! and then given up on ([`RetryPolicy`]: a budget per kind and per root).
//! Every command has a timeout (infinite: the actor waits as long as it
//! takes); a command the robot refuses fails like any other, and a
//! lost robot link ends the run with every open root task failed and the
//! reason in the report.
//!
//! How it runs bodies: a stack's root task is re-run from its record after
//! every command completion and decision (the same replay the planner uses),
//! up to its next command or decision. That keeps bodies plain synchronous
//! functions, needs no threads, and makes interleaving deterministic.
//!
//! Asked to ([`ActorSettings::record_examples`]), it encodes every planner
//! decision with the domain's features ([`examples`]): the training data
//! of learned method choice. Given a [`Learner`] ([`learn`]), it shows it
//! every command as it ends and plans with the model it gives.
//!
//! It must not know about any concrete robot, middleware or domain:
//! [`SimPlatform`] runs a [`World`] a domain crate provides, and
//! [`ChannelPlatform`] hands the two queues to a middleware bridge.
//!
//! Setting an actor up, whole: a robot brings a parcel upstairs by the lift
//! (fast, but out of order one time in five in the model) or by the stairs
//! (slow and sure). The simulated world's lift is out of order: the
//! actor asks UPOM, rides the lift, sees it fail, and Retry takes the
//! stairs.
//!
//! ```
//! use opmodel::{Context, Domain, Method, Outcome, Rng, Sampled, Seconds, Utility};
//! use rae::{Actor, ActorSettings, CommandId, Mode, Report, SimPlatform, World};
//! use serde::{Deserialize, Serialize};
//!
//! #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
//! enum Task {
//!     Deliver,
//! }
//! #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
//! enum Cmd {
//!     Lift,
//!     Stairs,
//! }
//! #[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
//! struct State {
//!     upstairs: bool,
//! }
//! /// What the robot reports: it is upstairs now.
//! #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
//! struct Arrived;
//!
//! struct Parcel {
//!     methods: Vec<Method<Parcel>>,
//! }
//! impl Domain for Parcel {
//!     type State = State;
//!     type Task = Task;
//!     type Command = Cmd;
//!     type Params = ();
//!     type Observation = Arrived;
//!     fn methods(&self) -> &[Method<Parcel>] {
//!         &self.methods
//!     }
//!     // The planner's model of each command.
//!     fn model(&self, c: &Cmd, s: &mut State, rng: &mut Rng) -> Sampled {
//!         match c {
//!             Cmd::Lift if rng.chance(0.2) => Sampled::failure(5.0),
//!             Cmd::Lift => {
//!                 s.upstairs = true;
//!                 Sampled::success(10.0)
//!             }
//!             Cmd::Stairs => {
//!                 s.upstairs = true;
//!                 Sampled::success(60.0)
//!             }
//!         }
//!     }
//!     fn reward(&self, _: &Cmd, ok: bool, after: &State) -> f64 {
//!         if ok && after.upstairs { 10.0 } else { 0.0 }
//!     }
//!     fn observe(&self, s: &mut State, _: &Arrived) {
//!         s.upstairs = true;
//!     }
//! }
//! fn by(cmd: Cmd) -> impl Fn(&mut dyn Context<Parcel>, &Task, &()) -> Outcome + Send + Sync {
//!     move |cx, _, _| cx.command(cmd.clone())
//! }
//! let parcel = Parcel {
//!     methods: vec![
//!         Method::new("by_lift", |_| true, by(Cmd::Lift)),
//!         Method::new("by_stairs", |_| true, by(Cmd::Stairs)),
//!     ],
//! };
//!
//! // The truth behind the simulated platform: the lift is out of order.
//! struct House;
//! impl World<Parcel> for House {
//!     fn start(&mut self, _: CommandId, c: &Cmd, _: Seconds) -> Option<Seconds> {
//!         Some(Seconds(if *c == Cmd::Lift { 5.0 } else { 60.0 }))
//!     }
//!     fn finish(&mut self, _: CommandId, c: &Cmd, _: Seconds, _: Seconds) -> Report<Parcel> {
//!         match c {
//!             Cmd::Lift => Report { ok: false, observations: vec![] },
//!             Cmd::Stairs => Report { ok: true, observations: vec![Arrived] },
//!         }
//!     }
//! }
//!
//! let planner = upom::Settings::default().with_rollouts(200);
//! let settings = ActorSettings { seed: 1, ..ActorSettings::new(Mode::Plan(planner)) };
//! let utility = Utility::efficiency();
//! let platform = SimPlatform::new(House);
//! let mut actor = Actor::new(&parcel, utility, settings, platform, State::default())
//!     .expect("valid settings");
//! let root = actor.submit(Task::Deliver);
//! let report = actor.run_until_idle().expect("a simulated platform does not fail");
//!
//! // UPOM chose the lift (worth more on average); it failed; the stairs worked.
//! let chosen = &report.decisions[0];
//! assert_eq!(chosen.candidates[chosen.chosen].instance, "by_lift");
//! let commands: Vec<_> = report.commands.iter().map(|c| (c.command.clone(), c.ok)).collect();
//! assert_eq!(commands, [(Cmd::Lift, Some(false)), (Cmd::Stairs, Some(true))]);
//! let done = &report.roots[root];
//! assert_eq!(done.outcome, Some(Ok(())));
//! assert_eq!(done.ended, Some(Seconds(65.0)));
//! assert!((done.utility - 1.0 / 65.0).abs() < 1e-12, "efficiency: 1 / total cost");
//! assert!(actor.state().upstairs);
//! ```

mod actor;
mod check_world;
pub mod examples;
pub mod learn;
mod platform;
pub mod policy;
mod report;
mod sim;

pub use actor::{
    ActingCost, Actor, ActorError, ActorSettings, Budget, Mode, RetryPolicy, RolloutSink,
    SubmitError, TaskQueue,
};
pub use check_world::{check_world, Gap, WorldCheck, WorldCheckError, WorldReport};
pub use learn::{CommandEnd, Ending, Learner, ModelUpdate, ModelValue};
pub use platform::{ChannelPlatform, CommandId, Platform, PlatformError, RobotLink, Status};
pub use policy::{Policy, PolicyRef};
pub use report::{CandidateLog, ChoiceBy, CommandLog, DecisionLog, Problem, RootReport, RunReport};
pub use sim::{Report, SimPlatform, World};
