//! The benchmark interface: [`DomainSuite`] checks and runs problem files
//! for the CLI and the evaluations.

use opmodel::{ActingCost, Seconds, Utility};
use rae::{Actor, ActorSettings, RunReport, SimPlatform};
use suite::{
    DomainName, ProblemSummary, Recorded, RunResult, RunSpec, RunTrace, Suite, SuiteError,
};

use crate::problem::Problem;
use crate::world::Factory;
use crate::Deliver;

/// Platform seconds per round of the reference's round-robin loop: a task
/// of the reference's round `k` is submitted at `(k - 1) * ROUND_SECONDS`.
/// The reference starts its tasks by rounds (each round advances every
/// stack by one command), not by time; its acting clock adds one tick per
/// round, so one second per round keeps the tasks arriving in the same
/// order, a few commands apart.
pub const ROUND_SECONDS: f64 = 1.0;

/// The deliver domain as a benchmark.
pub struct DomainSuite;

/// How a run is set up, from a [`RunSpec`].
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// The actor's settings.
    pub settings: ActorSettings,
    /// Whether the world keeps the reference's reseeding quirk.
    pub reference_world: bool,
}

impl RunOptions {
    /// The options a spec gives: its mode and seed, and its rules.
    pub fn from_spec(spec: &RunSpec) -> RunOptions {
        RunOptions {
            settings: spec.actor_settings(ActingCost::Model),
            reference_world: spec.rules.reference_world,
        }
    }
}

/// Run every root task of `domain`'s problem, each submitted at its round,
/// on its simulated factory.
pub fn run(domain: &Deliver, options: &RunOptions) -> Result<RunReport<Deliver>, SuiteError> {
    let world = Factory::new(domain, options.settings.seed, options.reference_world);
    let start = domain.problem().start.clone();
    let mut actor = Actor::new(
        domain,
        Utility::efficiency(),
        options.settings.clone(),
        SimPlatform::new(world),
        start,
    )
    .map_err(|e| SuiteError::Run(e.to_string()))?;
    for (round, task) in domain.roots() {
        let at = Seconds((round.saturating_sub(1)) as f64 * ROUND_SECONDS);
        actor.submit_at(task, at).map_err(|e| SuiteError::Run(e.to_string()))?;
    }
    actor.run_until_idle().map_err(|e| SuiteError::Run(e.to_string()))?;
    Ok(actor.into_report())
}

impl Suite for DomainSuite {
    fn name(&self) -> DomainName {
        DomainName::Deliver
    }

    fn check(&self, text: &str, origin: &str) -> Result<ProblemSummary, SuiteError> {
        let p = Problem::parse(text, origin).map_err(|e| SuiteError::Problem(e.to_string()))?;
        Ok(ProblemSummary { name: p.name.clone(), roots: p.tasks.len() })
    }

    fn run(&self, text: &str, origin: &str, spec: &RunSpec) -> Result<RunResult, SuiteError> {
        let (_, report) = parse_and_run(text, origin, spec)?;
        Ok(suite::summarise(&report))
    }

    fn trace(&self, text: &str, origin: &str, spec: &RunSpec) -> Result<RunTrace, SuiteError> {
        let (domain, report) = parse_and_run(text, origin, spec)?;
        Ok(RunTrace::new(&domain, &report, suite::summarise(&report)))
    }

    fn examples(&self, text: &str, origin: &str, spec: &RunSpec) -> Result<Recorded, SuiteError> {
        let options = RunOptions {
            settings: ActorSettings {
                record_examples: true,
                ..spec.actor_settings(ActingCost::Model)
            },
            ..RunOptions::from_spec(spec)
        };
        let (domain, report) = parse_and_run_with(text, origin, spec, &options)?;
        suite::recorded(&domain, DomainName::Deliver, &report)
    }
}

/// The problem in `text`, run as `spec` says, with the domain it ran in.
fn parse_and_run(
    text: &str,
    origin: &str,
    spec: &RunSpec,
) -> Result<(Deliver, RunReport<Deliver>), SuiteError> {
    parse_and_run_with(text, origin, spec, &RunOptions::from_spec(spec))
}

/// The problem in `text`, run with `options`, with the domain it ran in.
fn parse_and_run_with(
    text: &str,
    origin: &str,
    spec: &RunSpec,
    options: &RunOptions,
) -> Result<(Deliver, RunReport<Deliver>), SuiteError> {
    let p = Problem::parse(text, origin).map_err(|e| SuiteError::Problem(e.to_string()))?;
    let domain = if spec.rules.reference_world {
        Deliver::new(p).reference_planner()
    } else {
        Deliver::new(p)
    };
    let report = run(&domain, options)?;
    Ok((domain, report))
}
