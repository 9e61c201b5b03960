//! # calibrate: estimates declared by a domain, fitted from what the robot did
//!
//! This room is for the generic part of calibrating a domain's command
//! models from run logs: a domain declares the estimates its models use
//! ([`Estimate`]: a name as its settings file spells it, a kind, the prior
//! value, where it lives in the file), turns each ended command of a log
//! ([`Ended`]: the command, how it ended, how long it ran, the actor's
//! state before and after) into [`Evidence`] through the [`Calibrate`]
//! trait, and gets back settings with the fitted values applied. Fitting is
//! Bayesian with the declared values as the prior ([`Priors`]):
//! probabilities under a Beta prior, durations and speeds log-normal, so a
//! few runs move an estimate a little and many move it to the data
//! ([`fit`]). `read_log` (feature `logs`) walks a checked `runlog` file; [`rewrite`]
//! changes only the fitted values of a TOML settings file. [`Online`]
//! keeps the fits current while acting, older evidence forgotten at a rate.
//!
//! It must not know any concrete domain (Mobipick, the benchmark domains),
//! the command line, the actor or the planner: commands and states come in
//! as the domain's serde types, and what they mean is the domain's to say.

mod beta;
mod declare;
mod error;
mod fit;
mod lognormal;
mod online;
#[cfg(feature = "logs")]
mod read;
mod special;
mod travel;
mod write;

pub use beta::BetaFit;
pub use declare::{
    Calibrate, Ended, Estimate, EstimateId, EstimateKind, Evidence, Fitted, Key, LogField,
    Observation, Outcome,
};
pub use error::CalibrateError;
pub use fit::{fit, fit_weighed, rounded, Fit, Priors};
pub use lognormal::LogNormalFit;
pub use online::{Online, DEFAULT_FORGETTING};
#[cfg(feature = "logs")]
pub use read::{read_log, Expect, LogSummary};
pub use write::rewrite;
