//! The benchmark interface: check a problem file, run it in a mode with a
//! seed under ours or the reference's rules.

use crate::domain::Rescue;
use crate::problem::Problem;
use crate::world::RescueWorld;
use opmodel::{ActingCost, Rng, Seconds, Utility};
use rae::{Actor, ActorSettings, SimPlatform};
use suite::{
    summarise, DomainName, ProblemSummary, Recorded, RunResult, RunSpec, RunTrace, Suite,
    SuiteError,
};

/// The stream of a run's seed the simulated world draws from (the actor and
/// its planner calls draw from others), before [`world_stream`] mixes the
/// problem into it.
pub const WORLD_STREAM: u64 = 0x5245_5343;

/// The stream of a run's seed the world of the problem read from `source`
/// (`Problem::source`) draws from: [`suite::problem_stream`] of
/// [`WORLD_STREAM`] (see there why the problem enters).
pub fn world_stream(source: &str) -> u64 {
    suite::problem_stream(WORLD_STREAM, source)
}

/// The rescue domain as the CLI and the evaluations use it.
pub struct DomainSuite;

/// The actor's settings for a run: the spec's mode and seed, the domain's
/// cost table, and the rules (failure cost; outcome keys and depth cut for
/// the planner; no retry budget if the rules say so).
pub fn actor_settings(spec: &RunSpec) -> ActorSettings {
    spec.actor_settings(ActingCost::Model)
}

/// Run a problem as `spec` says and return the actor's report.
pub fn run_problem(
    problem: &Problem,
    spec: &RunSpec,
) -> Result<rae::RunReport<Rescue>, SuiteError> {
    run_with(problem, spec, actor_settings(spec))
}

/// Run a problem as `spec` says with these actor settings.
fn run_with(
    problem: &Problem,
    spec: &RunSpec,
    settings: ActorSettings,
) -> Result<rae::RunReport<Rescue>, SuiteError> {
    let domain = Rescue::new(problem.map.clone());
    let world = RescueWorld::new(
        problem.map.clone(),
        problem.initial.clone(),
        Rng::stream(spec.seed, world_stream(&problem.source)),
        spec.rules.reference_world,
    );
    let mut actor = Actor::new(
        &domain,
        Utility::efficiency(),
        settings,
        SimPlatform::new(world),
        problem.initial.clone(),
    )
    .map_err(|e| SuiteError::Run(e.to_string()))?;
    for (at, task) in &problem.tasks {
        actor.submit_at(task.clone(), Seconds(*at)).map_err(|e| SuiteError::Run(e.to_string()))?;
    }
    actor.run_until_idle().map_err(|e| SuiteError::Run(e.to_string()))?;
    Ok(actor.into_report())
}

impl Suite for DomainSuite {
    fn name(&self) -> DomainName {
        DomainName::Rescue
    }

    fn check(&self, text: &str, origin: &str) -> Result<ProblemSummary, SuiteError> {
        let p = Problem::parse(text, origin).map_err(|e| SuiteError::Problem(e.to_string()))?;
        Ok(ProblemSummary { name: p.name, roots: p.tasks.len() })
    }

    fn run(&self, text: &str, origin: &str, spec: &RunSpec) -> Result<RunResult, SuiteError> {
        let p = Problem::parse(text, origin).map_err(|e| SuiteError::Problem(e.to_string()))?;
        Ok(summarise(&run_problem(&p, spec)?))
    }

    fn trace(&self, text: &str, origin: &str, spec: &RunSpec) -> Result<RunTrace, SuiteError> {
        let p = Problem::parse(text, origin).map_err(|e| SuiteError::Problem(e.to_string()))?;
        let report = run_problem(&p, spec)?;
        Ok(RunTrace::new(&Rescue::new(p.map.clone()), &report, summarise(&report)))
    }

    fn examples(&self, text: &str, origin: &str, spec: &RunSpec) -> Result<Recorded, SuiteError> {
        let p = Problem::parse(text, origin).map_err(|e| SuiteError::Problem(e.to_string()))?;
        let settings = ActorSettings { record_examples: true, ..actor_settings(spec) };
        let report = run_with(&p, spec, settings)?;
        suite::recorded(&Rescue::new(p.map.clone()), DomainName::Rescue, &report)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn problems_draw_different_worlds_from_one_seed() {
        let (a, b) = (
            world_stream("domains/rescue/problems/auto/problem43_SR.py"),
            world_stream("domains/rescue/problems/auto/problem47_SR.py"),
        );
        assert_ne!(a, b);
        assert_ne!(Rng::stream(1, a).next_u64(), Rng::stream(1, b).next_u64());
    }
}
