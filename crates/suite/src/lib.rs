//! # suite: what every benchmark domain gives the CLI and the evaluations
//!
//! The authors' system ships five test domains (fetch, nav, explore,
//! rescue, deliver) with problem files. Each lives in a crate of its own;
//! this room holds what they share, so that `rae run`, `rae check` and
//! `rae eval --domain NAME` treat them alike:
//!
//! - [`DomainName`]: the names a problem file may give (`domain = "fetch"`
//!   at its top; a file without one is Mobipick's), refused when unknown;
//! - [`Suite`]: what a benchmark domain does with one problem file (check
//!   it, run it in a mode with a seed);
//! - [`RunSpec`] and [`Rules`]: how a run chooses, and the reference's rules
//!   where ours differ, each a named setting;
//! - [`RunResult`] and [`summarise`]: the reference's measures of one run
//!   (success ratio, efficiency, retries), computed from a
//!   [`rae::RunReport`] the same way for every domain;
//! - [`Recorded`]: a run's planner decisions as training examples, for a
//!   domain that declares features;
//! - [`RunTrace`]: a run's rollouts and refinement tree as text, what the
//!   heatmap and the tree figure of any domain are drawn from.
//!
//! It must not know about any particular domain: no domain crate is a
//! dependency of this one (they depend on it).

mod examples;
mod name;
mod result;
mod rules;
mod stream;
mod trace;

pub use examples::{recorded, Recorded};
pub use name::{domain_of, DomainName, NameError};
pub use result::{retries_of, summarise, RunResult};
pub use rules::{Rules, RunSpec, Ties};
pub use stream::problem_stream;
pub use trace::RunTrace;

use thiserror::Error;

/// What went wrong with a problem file or a run.
#[derive(Debug, Error)]
pub enum SuiteError {
    /// The file is not a problem of this domain (the message says what is wrong, and where).
    #[error("{0}")]
    Problem(String),
    /// The run could not be set up or ended in an error of the engine.
    #[error("run failed: {0}")]
    Run(String),
    /// The domain declares no features, so its decisions cannot be examples.
    #[error("the {0} domain declares no features for learning (see docs/learning-data.md)")]
    NoFeatures(DomainName),
}

/// What a check of a problem file found: enough to list a problem set.
#[derive(Clone, Debug, PartialEq)]
pub struct ProblemSummary {
    /// The problem's name (the reference's file stem, e.g. `problem12`).
    pub name: String,
    /// Root tasks and events the problem submits.
    pub roots: usize,
}

/// A benchmark domain, as the CLI and the evaluations use it.
pub trait Suite: Sync {
    /// The domain's name.
    fn name(&self) -> DomainName;
    /// Parse and validate a problem file's text; `origin` names it in errors.
    fn check(&self, text: &str, origin: &str) -> Result<ProblemSummary, SuiteError>;
    /// Run the problem on its simulated world in the spec's mode and seed.
    fn run(&self, text: &str, origin: &str, spec: &RunSpec) -> Result<RunResult, SuiteError>;
    /// Run it as [`Suite::run`] does and keep what its figures are drawn
    /// from (the same run: the same measures).
    fn trace(&self, text: &str, origin: &str, spec: &RunSpec) -> Result<RunTrace, SuiteError>;
    /// Run it as [`Suite::run`] does with every planner decision recorded
    /// as a training example (the same run: the same measures). The
    /// default: the domain declares no features.
    fn examples(
        &self,
        _text: &str,
        _origin: &str,
        _spec: &RunSpec,
    ) -> Result<Recorded, SuiteError> {
        Err(SuiteError::NoFeatures(self.name()))
    }
}
