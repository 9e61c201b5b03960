//! # opmodel: the operational-model API
//!
//! This room is for what a robot's skills *are*: a [`Domain`] with typed
//! tasks, commands, state and method parameters; its refinement
//! [`Method`]s in the paper's four parts (task, pre, body, params); command
//! models for the planner ([`Domain::model`]); the [`Context`] a body calls;
//! [`Utility`] functions; the [`Record`] of what a root task did; and the
//! [`Runner`] that executes bodies, replaying a record up to its frontier and
//! handing everything after it to a [`Live`] driver.
//!
//! It must not know about any planner, actor, robot, middleware or concrete
//! domain: those live in crates that depend on this one, never the reverse.
//!
//! ```
//! use opmodel::{Context, Domain, Fail, Method, Outcome, Rng, Sampled};
//! use serde::{Deserialize, Serialize};
//!
//! #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
//! enum Task { Fetch }
//! #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
//! enum Cmd { Grab }
//!
//! struct Toy { methods: Vec<Method<Toy>> }
//! impl Domain for Toy {
//!     type State = u32; // objects held
//!     type Task = Task;
//!     type Command = Cmd;
//!     type Params = ();
//!     type Observation = u32;
//!     fn methods(&self) -> &[Method<Toy>] { &self.methods }
//!     fn model(&self, _c: &Cmd, held: &mut u32, rng: &mut Rng) -> Sampled {
//!         if rng.chance(0.9) { *held += 1; Sampled::success(2.0) } else { Sampled::failure(2.0) }
//!     }
//!     fn observe(&self, held: &mut u32, seen: &u32) { *held = *seen; }
//! }
//! fn fetch(cx: &mut dyn Context<Toy>, _t: &Task, _p: &()) -> Outcome {
//!     cx.command(Cmd::Grab)?;
//!     if *cx.state() == 0 { return Err(Fail::because("nothing held")); }
//!     Ok(())
//! }
//! let toy = Toy { methods: vec![Method::new("fetch", |t| matches!(t, Task::Fetch), fetch)] };
//! assert_eq!(opmodel::instances(&toy, &Task::Fetch, &0).len(), 1);
//! ```

mod attempts;
pub mod check;
pub mod context;
pub mod domain;
mod enumerate;
pub mod fxhash;
pub mod live;
pub mod record;
pub mod refinement;
pub mod rng;
pub mod runner;
pub mod testkit;
pub mod time;
pub mod utility;

pub use check::{check_instance, check_record, Invalid, MAX_SECONDS};
pub use context::{Context, Fail, Outcome};
pub use domain::{
    describe, instances, Data, Domain, Instance, Label, Method, MethodId, MethodInstance, Sampled,
};
pub use live::{AbortKind, Divergence, DomainPanic, Ended, Executed, Live};
pub use record::{CommandRecord, Entry, Record};
pub use refinement::{open_tasks, refinement_tree, render_text, AttemptNode, Step, TaskNode};
pub use rng::Rng;
pub use runner::Runner;
pub use time::{Cost, Seconds};
pub use utility::{Decay, Earned, OnFailure, Utility, UtilityError, UtilityKind};
