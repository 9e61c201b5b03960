//! The suite's interface: check a problem file, run it on its world.

use crate::domain::{Clock, Fetch};
use crate::problem::{parse, Problem};
use crate::world::FetchWorld;
use opmodel::{ActingCost, Seconds, Utility};
use rae::{Actor, ActorSettings, RetryPolicy, SimPlatform};
use std::sync::Arc;
use suite::{
    summarise, DomainName, ProblemSummary, Recorded, RunResult, RunSpec, RunTrace, Suite,
    SuiteError,
};

/// The fetch domain as the CLI and the evaluations use it.
pub struct DomainSuite;

/// A retry policy that never gives up and never pauses (the reference has
/// no budget: it retries as its methods say).
pub fn never_give_up() -> RetryPolicy {
    RetryPolicy::unlimited()
}

/// The actor's settings for a run: the spec's mode and seed, the reference's
/// COUNTER costs (`ActingCost::Model`), and the spec's rules.
pub fn actor_settings(spec: &RunSpec) -> ActorSettings {
    spec.actor_settings(ActingCost::Model)
}

/// Run a parsed problem: every task submitted at its arrival time, the
/// world seeded from the spec's seed; the actor's report.
pub fn run_problem(
    problem: &Arc<Problem>,
    spec: &RunSpec,
) -> Result<rae::RunReport<Fetch>, SuiteError> {
    run_with(problem, spec, actor_settings(spec))
}

/// Run a parsed problem as [`run_problem`] does, under `settings`.
fn run_with(
    problem: &Arc<Problem>,
    spec: &RunSpec,
    settings: ActorSettings,
) -> Result<rae::RunReport<Fetch>, SuiteError> {
    let clock = if spec.rules.reference_world { Clock::Steps } else { Clock::Seconds };
    let domain = Fetch::with_clock(problem.clone(), clock);
    let world = FetchWorld::new(problem.clone(), clock, spec.seed);
    let mut actor = Actor::new(
        &domain,
        Utility::efficiency(),
        settings,
        SimPlatform::new(world),
        problem.initial.clone(),
    )
    .map_err(|e| SuiteError::Run(e.to_string()))?;
    // On the step clock a task arrives half a tick after its counter value:
    // after the old stacks' step of that round, as in the reference.
    let offset = if clock == Clock::Steps { 0.5 } else { 0.0 };
    for a in &problem.tasks {
        actor
            .submit_at(a.task.clone(), Seconds(a.at + offset))
            .map_err(|e| SuiteError::Run(e.to_string()))?;
    }
    actor.run_until_idle().map_err(|e| SuiteError::Run(e.to_string()))?;
    Ok(actor.into_report())
}

impl Suite for DomainSuite {
    fn name(&self) -> DomainName {
        DomainName::Fetch
    }

    fn check(&self, text: &str, origin: &str) -> Result<ProblemSummary, SuiteError> {
        let p = parse(text, origin).map_err(|e| SuiteError::Problem(e.to_string()))?;
        Ok(ProblemSummary { name: p.name, roots: p.tasks.len() })
    }

    fn run(&self, text: &str, origin: &str, spec: &RunSpec) -> Result<RunResult, SuiteError> {
        let p = Arc::new(parse(text, origin).map_err(|e| SuiteError::Problem(e.to_string()))?);
        Ok(summarise(&run_problem(&p, spec)?))
    }

    fn trace(&self, text: &str, origin: &str, spec: &RunSpec) -> Result<RunTrace, SuiteError> {
        let p = Arc::new(parse(text, origin).map_err(|e| SuiteError::Problem(e.to_string()))?);
        let report = run_problem(&p, spec)?;
        // Only the names are read: the clock does not change them.
        let domain = Fetch::with_clock(p, Clock::Seconds);
        Ok(RunTrace::new(&domain, &report, summarise(&report)))
    }

    fn examples(&self, text: &str, origin: &str, spec: &RunSpec) -> Result<Recorded, SuiteError> {
        let p = Arc::new(parse(text, origin).map_err(|e| SuiteError::Problem(e.to_string()))?);
        let settings = ActorSettings { record_examples: true, ..actor_settings(spec) };
        let report = run_with(&p, spec, settings)?;
        // The features read the map and the methods: the clock changes neither.
        suite::recorded(&Fetch::with_clock(p, Clock::Seconds), DomainName::Fetch, &report)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rae::Mode;
    use suite::Rules;

    #[test]
    fn the_rules_reach_the_actor_and_the_planner() {
        let plan = Mode::Plan(upom::Settings::default().with_rollouts(10));
        let ours = actor_settings(&RunSpec::new(plan.clone(), 4));
        assert_eq!((ours.seed, ours.failure_cost, ours.acting_cost), (4, None, ActingCost::Model));
        assert_eq!(ours.retry, RetryPolicy::default());
        let spec = RunSpec { mode: plan, seed: 5, rules: Rules::reference() };
        let theirs = actor_settings(&spec);
        assert_eq!(theirs.failure_cost, Some(Seconds(20.0)));
        assert_eq!(theirs.retry.per_kind, u32::MAX);
        let Mode::Plan(s) = &theirs.mode else { panic!("still planning") };
        assert_eq!(
            (s.outcome_keys, s.depth_cut),
            (upom::OutcomeKeys::State, upom::DepthCut::TaskEntry)
        );
        assert_eq!(s.ties, upom::Ties::Last);
    }
}
