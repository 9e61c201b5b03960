//! # rae-ros2: the RAE actor as a ROS 2 citizen
//!
//! This room binds the actor's two robot queues and its task queue to ROS 2
//! over the pure-Rust `ros2-client` (the DDS wire protocol; no ROS
//! installation is needed to build). [`Ros2Platform`] is a
//! [`rae::Platform`]: each command becomes an action goal (the generic
//! `rae_interfaces/action/Command`, or a standard interface such as Nav2's
//! `NavigateToPose`), each result a status, and e-stops, sightings and
//! generic events on the actor's topics become events and observations.
//! [`serve`] makes the actor a node: root tasks arrive as
//! `rae_interfaces/action/RunTask` goals, several at once interleaved, each
//! cancellable; an operator pauses and resumes it; it publishes progress and
//! logs to `/rosout`.
//!
//! It must not know any concrete domain: what a domain's commands mean on a
//! robot (which server, which goal, which observations) comes through the
//! [`Bindings`] trait ([`JsonBindings`] is the generic one); Mobipick's live
//! in the `mobipick-ros2` crate.

pub mod bindings;
pub mod clock;
mod driver;
pub mod error;
mod graph;
pub mod idl;
pub mod layout;
pub mod msgs;
pub mod names;
pub mod node;
mod platform;
pub mod reply;
mod serve;

pub use bindings::{
    BindError, Bindings, EndStatus, Ended, EventOf, Goal, JsonBindings, Server, ServerKind,
};
pub use clock::Clock;
pub use error::Ros2Error;
pub use node::{domain_id, Logger, RosNode};
pub use platform::{PlatformSettings, Ros2Platform, Waker};
pub use serve::{serve, serve_with, ServeOptions, Served, Summary, RESULT_KEYS};
