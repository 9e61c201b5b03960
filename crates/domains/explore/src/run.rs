//! The explore domain as a benchmark suite: check a problem file, run it on
//! its simulated world in a mode with a seed, under ours or the reference's
//! rules.

use crate::domain::Explore;
use crate::problem::Problem;
use crate::world::{Field, Pace};
use opmodel::{ActingCost, Rng, Seconds, Utility};
use rae::{Actor, ActorSettings, RunReport, SimPlatform};
use suite::{
    summarise, DomainName, ProblemSummary, RunResult, RunSpec, RunTrace, Suite, SuiteError,
};

/// The world's generator is this stream of the run's seed (the actor draws
/// its choices and planner seeds from the seed itself).
const WORLD_STREAM: u64 = 0x0045_4557_4f52_4c44; // "EEWORLD"

/// The explore domain's suite (see the crate's README for the rules it honours).
pub struct DomainSuite;

/// The actor's settings for a spec: its mode and seed; the reference's cost
/// table (`ActingCost::Model`); the rules' failure cost; with planning, the
/// rules' outcome keys and depth cut; without a retry budget, a policy that
/// never gives up and never pauses.
pub fn actor_settings(spec: &RunSpec) -> ActorSettings {
    spec.actor_settings(ActingCost::Model)
}

/// Run a checked problem: its tasks submitted at their times, its events
/// from the world, until nothing is left to do. The report keeps every
/// root, events included.
pub fn run_problem(p: &Problem, spec: &RunSpec) -> Result<RunReport<Explore>, SuiteError> {
    run_with(p, spec, actor_settings(spec))
}

/// Run a parsed problem as [`run_problem`] does, under `settings`.
fn run_with(
    p: &Problem,
    spec: &RunSpec,
    settings: ActorSettings,
) -> Result<RunReport<Explore>, SuiteError> {
    let domain = Explore::new(p.terrain.clone());
    let pace = if spec.rules.reference_world { Pace::Rounds } else { Pace::Durations };
    let world = Field::new(
        p.terrain.clone(),
        p.state.clone(),
        p.storm,
        p.events.clone(),
        pace,
        Rng::stream(spec.seed, suite::problem_stream(WORLD_STREAM, &p.source)),
    );
    let mut actor = Actor::new(
        &domain,
        Utility::efficiency(),
        settings,
        SimPlatform::new(world),
        p.state.clone(),
    )
    .map_err(|e| SuiteError::Run(e.to_string()))?;
    for (at, task) in &p.tasks {
        actor.submit_at(task.clone(), Seconds(*at)).map_err(|e| SuiteError::Run(e.to_string()))?;
    }
    actor.run_until_idle().map_err(|e| SuiteError::Run(e.to_string()))?;
    Ok(actor.into_report())
}

/// The reference's measures of a run: over its root tasks, without the
/// alien sightings (events the reference's environment only prints; its
/// results list tasks alone).
pub fn measures(report: RunReport<Explore>) -> RunResult {
    summarise(&tasks_only(report))
}

/// The report without its event roots (what the reference's measures count).
fn tasks_only(mut report: RunReport<Explore>) -> RunReport<Explore> {
    report.roots.retain(|r| !r.event);
    report
}

impl Suite for DomainSuite {
    fn name(&self) -> DomainName {
        DomainName::Explore
    }

    fn check(&self, text: &str, origin: &str) -> Result<ProblemSummary, SuiteError> {
        let p = Problem::parse(text, origin).map_err(|e| SuiteError::Problem(e.to_string()))?;
        Ok(ProblemSummary { name: p.name, roots: p.tasks.len() + p.events.len() })
    }

    fn run(&self, text: &str, origin: &str, spec: &RunSpec) -> Result<RunResult, SuiteError> {
        let p = Problem::parse(text, origin).map_err(|e| SuiteError::Problem(e.to_string()))?;
        Ok(measures(run_problem(&p, spec)?))
    }

    fn trace(&self, text: &str, origin: &str, spec: &RunSpec) -> Result<RunTrace, SuiteError> {
        let p = Problem::parse(text, origin).map_err(|e| SuiteError::Problem(e.to_string()))?;
        let report = tasks_only(run_problem(&p, spec)?);
        Ok(RunTrace::new(&Explore::new(p.terrain.clone()), &report, summarise(&report)))
    }

    fn examples(
        &self,
        text: &str,
        origin: &str,
        spec: &RunSpec,
    ) -> Result<suite::Recorded, SuiteError> {
        let p = Problem::parse(text, origin).map_err(|e| SuiteError::Problem(e.to_string()))?;
        let settings = ActorSettings { record_examples: true, ..actor_settings(spec) };
        let report = run_with(&p, spec, settings)?;
        // The rows of every root (their indices are the report's); the
        // measures without the sightings, as `run` gives them.
        let r = suite::recorded(&Explore::new(p.terrain.clone()), DomainName::Explore, &report)?;
        Ok(suite::Recorded { result: measures(report), ..r })
    }
}
