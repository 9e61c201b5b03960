//! # opmodel: the operational-model API
//!
//! This room is for what a robot's skills *are*: a [`Domain`] with typed
//! tasks, commands, state and method parameters; its refinement
//! [`Method`]s in the paper's four parts (task, pre, body, params); command
//! models for the planner ([`Domain::model`], and where they are discrete
//! their enumeration with probabilities, [`Domain::outcomes`], checked by
//! [`outcomes`]); the [`Context`] a body calls;
//! [`Utility`] functions; the [`Features`] a domain may declare for
//! learning (fixed-length encodings of its decisions, [`features`]); the
//! [`Record`] of what a root task did; and the
//! [`Runner`] that executes bodies, replaying a record up to its frontier and
//! handing everything after it to a [`Live`] driver.
//!
//! It must not know about any planner, actor, robot, middleware or concrete
//! domain: those live in crates that depend on this one, never the reverse.
//!
//! How to write a domain, and the contracts its code must keep, is the
//! subject of `docs/writing-a-domain.md` at the root of the repository;
//! `examples/delivery/` is the worked example.
//!
//! A small domain, whole: a robot fetches a cup from a shelf. The root
//! task `Fetch(shelf)` drives there (the sub-task `GoTo(shelf)`) and
//! grabs. `GoTo` has two methods: `already_there`, and `drive` with one
//! instance per lane (its params), the short lane left out once it is
//! known to be blocked (its pre). The planner would weigh the short lane
//! (probably open) against the safe one; here a driver that takes the
//! first instance stands in for the actor.
//!
//! ```
//! use opmodel::{
//!     describe, instances, AbortKind, Context, Decay, Domain, Ended, Executed, Fail, Instance,
//!     Label, Live, Method, Outcome, Record, Rng, Runner, Sampled, Seconds, Utility,
//! };
//! use serde::{Deserialize, Serialize};
//!
//! // The types: every one is `opmodel::Data` (clone, debug, serde, thread-safe).
//! #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
//! struct State {
//!     at: u8,              // the shelf the robot stands at
//!     holding: bool,       // the cup is in the gripper
//!     short_blocked: bool, // the short lane was found blocked
//! }
//! #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
//! enum Task {
//!     Fetch(u8),
//!     GoTo(u8),
//! }
//! #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
//! enum Cmd {
//!     Drive(u8, Lane),
//!     Grab,
//! }
//! /// The method argument a task does not bind: which lane `drive` takes.
//! #[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
//! enum Lane {
//!     #[default]
//!     None, // the methods without arguments
//!     Short,
//!     Safe,
//! }
//! /// What the robot reports when a command ends.
//! #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
//! enum Obs {
//!     At(u8),
//!     Holding(bool),
//!     ShortBlocked,
//! }
//! const BLOCKED: Label = Label(2);
//!
//! struct Shop {
//!     methods: Vec<Method<Shop>>,
//! }
//!
//! impl Domain for Shop {
//!     type State = State;
//!     type Task = Task;
//!     type Command = Cmd;
//!     type Params = Lane;
//!     type Observation = Obs;
//!
//!     fn methods(&self) -> &[Method<Shop>] {
//!         &self.methods
//!     }
//!
//!     // The planner's model: check, sample an outcome, apply it, say what it cost.
//!     fn model(&self, c: &Cmd, s: &mut State, rng: &mut Rng) -> Sampled {
//!         match *c {
//!             Cmd::Drive(_, Lane::Short) if s.short_blocked => Sampled::failure(0.0),
//!             Cmd::Drive(to, Lane::Short) => {
//!                 if rng.chance(0.7) {
//!                     s.at = to;
//!                     Sampled::success(10.0)
//!                 } else {
//!                     s.short_blocked = true;
//!                     Sampled::failure(15.0).labelled(BLOCKED)
//!                 }
//!             }
//!             Cmd::Drive(to, _) => {
//!                 if rng.chance(0.95) {
//!                     s.at = to;
//!                     Sampled::success(25.0)
//!                 } else {
//!                     Sampled::failure(25.0)
//!                 }
//!             }
//!             Cmd::Grab if s.holding => Sampled::failure(0.0),
//!             Cmd::Grab => {
//!                 s.holding = rng.chance(0.9);
//!                 if s.holding {
//!                     Sampled::success(4.0)
//!                 } else {
//!                     Sampled::failure(4.0)
//!                 }
//!             }
//!         }
//!     }
//!
//!     fn reward(&self, c: &Cmd, ok: bool, after: &State) -> f64 {
//!         if *c == Cmd::Grab && ok && after.holding {
//!             10.0
//!         } else {
//!             0.0
//!         }
//!     }
//!
//!     // What the actor does with a report: the belief follows the robot.
//!     fn observe(&self, s: &mut State, seen: &Obs) {
//!         match *seen {
//!             Obs::At(shelf) => s.at = shelf,
//!             Obs::Holding(h) => s.holding = h,
//!             Obs::ShortBlocked => s.short_blocked = true,
//!         }
//!     }
//!
//!     // Each method refines a whole variant: the variant is the class.
//!     fn task_class(&self, t: &Task) -> Option<u16> {
//!         Some(match t {
//!             Task::Fetch(_) => 0,
//!             Task::GoTo(_) => 1,
//!         })
//!     }
//! }
//!
//! // Bodies: plain functions over the context, the same for acting and planning.
//! fn fetch(cx: &mut dyn Context<Shop>, task: &Task, _: &Lane) -> Outcome {
//!     let Task::Fetch(shelf) = *task else { return Err(Fail::because("not a Fetch")) };
//!     cx.task(Task::GoTo(shelf))?;
//!     cx.command(Cmd::Grab)
//! }
//! fn drive(cx: &mut dyn Context<Shop>, task: &Task, lane: &Lane) -> Outcome {
//!     let Task::GoTo(shelf) = *task else { return Err(Fail::because("not a GoTo")) };
//!     cx.command(Cmd::Drive(shelf, *lane))
//! }
//! fn is_goto(t: &Task) -> bool {
//!     matches!(t, Task::GoTo(_))
//! }
//!
//! // Method order is enumeration order: the first instance is what an actor
//! // without a planner takes, and what the planner takes on a tie.
//! let shop = Shop {
//!     methods: vec![
//!         Method::new("fetch", |t| matches!(t, Task::Fetch(_)), fetch).retries(1),
//!         // A closure body does not name the domain: the turbofish does.
//!         Method::<Shop>::new("already_there", is_goto, |_, _, _| Ok(()))
//!             .pre(|t, _, s| *t == Task::GoTo(s.at)),
//!         Method::new("drive", is_goto, drive)
//!             .params(|_, _, out| out.extend([Lane::Short, Lane::Safe]))
//!             .pre(|t, lane, s| {
//!                 *t != Task::GoTo(s.at) && !(*lane == Lane::Short && s.short_blocked)
//!             }),
//!     ],
//! };
//! let start = State { at: 0, holding: false, short_blocked: false };
//!
//! // 1. Enumerate instances: method order, then parameter order.
//! let names = |task: Task, s: &State| -> Vec<String> {
//!     instances(&shop, &task, s).iter().map(|i| describe(&shop, i)).collect()
//! };
//! assert_eq!(names(Task::Fetch(2), &start), ["fetch"]);
//! assert_eq!(names(Task::GoTo(2), &start), ["drive(Short)", "drive(Safe)"]);
//! assert_eq!(names(Task::GoTo(0), &start), ["already_there"]);
//! let blocked = State { short_blocked: true, ..start.clone() };
//! assert_eq!(names(Task::GoTo(2), &blocked), ["drive(Safe)"]);
//!
//! // 2. The contracts: random runs, each recorded and replayed; task classes.
//! let decay = Decay { c1: 0.2, c2: 0.8, k: 0.01, eta: Seconds(300.0) };
//! let utility = Utility::decayed(decay).expect("valid constants");
//! let roots = [(Task::Fetch(2), start.clone())];
//! let checked = opmodel::testkit::check_domain(&shop, &utility, &roots, 100, 7)
//!     .unwrap_or_else(|broken| panic!("{broken}"));
//! assert_eq!((checked.runs, checked.tasks), (100, 2));
//!
//! // 3. Run the root task once with a live driver of our own: the first
//! // instance at every choice, commands sampled from the model, failed
//! // instances retried (as the actor does).
//! struct FirstInstance {
//!     rng: Rng,
//! }
//! impl Live<Shop> for FirstInstance {
//!     fn retries_failures(&self) -> bool {
//!         true
//!     }
//!     fn choose(
//!         &mut self,
//!         _task: &Task,
//!         _candidates: &[Instance<Shop>],
//!         _state: &State,
//!     ) -> Result<usize, AbortKind> {
//!         Ok(0) // the first candidate (the list is never empty)
//!     }
//!     fn command(&mut self, d: &Shop, c: &Cmd, s: &mut State) -> Result<Executed, AbortKind> {
//!         let out = d.model(c, s, &mut self.rng);
//!         Ok(Executed { ok: out.ok, cost: out.cost, label: out.label })
//!     }
//! }
//! let fresh = Record::new(Task::Fetch(2), start.clone());
//! let live = FirstInstance { rng: Rng::seed(1) };
//! let mut runner =
//!     Runner::new(&shop, &utility, &fresh, &start, Seconds::ZERO, live).recording(true);
//! let ended = runner.run();
//! assert_eq!(ended, Ended::Done(Ok(())));
//! assert!(runner.state().holding && runner.state().at == 2);
//! let value = runner.value(&ended);
//! assert!(value > 2.0 && value < 10.0, "10 for the cup, decayed by the time it took");
//! let (end, entries) = (runner.state().clone(), runner.take_tail());
//!
//! // The same run, replayed from its record: the bodies ask for exactly what
//! // the record holds, so the driver (another seed here) is never asked.
//! let record = Record { root: Task::Fetch(2), start: fresh.start.clone(), entries };
//! let json = serde_json::to_string(&record).expect("domain data is serialisable");
//! let record: Record<Shop> = serde_json::from_str(&json).expect("and reads back");
//! let live = FirstInstance { rng: Rng::seed(99) };
//! let mut replay = Runner::new(&shop, &utility, &record, &end, Seconds::ZERO, live);
//! assert_eq!(replay.run(), ended);
//! assert!(replay.divergence().is_none());
//! assert_eq!(replay.value(&ended), value);
//! ```

mod attempts;
pub mod check;
pub mod context;
pub mod cost;
pub mod domain;
mod enumerate;
pub mod features;
pub mod fxhash;
pub mod input;
pub mod live;
pub mod outcomes;
pub mod record;
pub mod refinement;
mod reuse;
pub mod rng;
pub mod runner;
pub mod testkit;
pub mod time;
pub mod utility;

pub use check::{check_instance, check_record, Invalid, MAX_SECONDS};
pub use context::{Context, Fail, Outcome};
pub use cost::{ActingCost, CostRule};
pub use domain::{
    describe, instances, Data, Domain, Instance, Label, Method, MethodId, MethodInstance, Sampled,
};
pub use features::{FeatureError, FeaturePart, FeatureSchema, Features};
pub use input::{read_capped, ReadError};
pub use live::{AbortKind, Divergence, DomainPanic, Ended, Executed, Frontier, Live};
pub use outcomes::{Branch, OutcomesError};
pub use record::{CommandRecord, Entry, Record};
pub use refinement::{
    labelled, open_tasks, refinement_tree, render_text, AttemptNode, LabelAttempt, LabelStep,
    LabelTree, Step, TaskNode,
};
pub use rng::Rng;
pub use runner::Runner;
pub use time::{Cost, Seconds};
pub use utility::{Decay, Earned, OnFailure, Utility, UtilityError, UtilityKind};
