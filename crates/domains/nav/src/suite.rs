//! `suite::Suite` for the nav domain: check a problem file, run it.

use std::sync::Arc;

use crate::problem::Problem;
use crate::rounds::{arrival, run_in_rounds, RoundPlatform};
use crate::world::NavWorld;
use crate::Nav;
use opmodel::{ActingCost, Seconds, Utility};
use rae::{Actor, ActorError, ActorSettings, RetryPolicy, RunReport, SimPlatform};
use suite::{DomainName, ProblemSummary, Rules, RunResult, RunSpec, RunTrace, Suite, SuiteError};

/// The nav domain as the CLI and the evaluations use it.
pub struct DomainSuite;

/// A retry policy that never gives up and never pauses (the reference
/// retries as its methods say, without a budget).
pub fn never_give_up() -> RetryPolicy {
    RetryPolicy::unlimited()
}

/// The actor's settings for a run: the spec's mode and seed, the cost
/// table booked (`ActingCost::Model`), and the rules applied.
pub fn actor_settings(spec: &RunSpec) -> ActorSettings {
    spec.actor_settings(ActingCost::Model)
}

/// The clock a run keeps.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Clock {
    /// The reference's rounds ([`RoundPlatform`]).
    Rounds,
    /// Ours: seconds, a command lasting its `DURATION.COUNTER` entry.
    Durations,
}

/// The clock under `rules` (`reference_world`: the reference's rounds).
pub fn clock(rules: &Rules) -> Clock {
    if rules.reference_world {
        Clock::Rounds
    } else {
        Clock::Durations
    }
}

/// Run `problem` with `spec`: its tasks submitted at their arrival times,
/// the actor run until idle. Returns the report and the world.
pub fn run_problem(
    problem: &Problem,
    spec: &RunSpec,
) -> Result<(RunReport<Nav>, NavWorld), SuiteError> {
    run_with(problem, spec, actor_settings(spec))
}

/// Run a parsed problem as [`run_problem`] does, under `settings`.
fn run_with(
    problem: &Problem,
    spec: &RunSpec,
    settings: ActorSettings,
) -> Result<(RunReport<Nav>, NavWorld), SuiteError> {
    let domain = Nav::new(problem.map.clone());
    let world = NavWorld::new(
        Arc::new(problem.map.clone()),
        problem.state.clone(),
        spec.seed,
        &problem.source,
    );
    let run = |e: ActorError| SuiteError::Run(format!("{}: {e}", problem.name));
    let submit = |e: rae::SubmitError, t: &crate::Task| {
        SuiteError::Run(format!("{}: task {t:?}: {e}", problem.name))
    };
    let utility = Utility::efficiency();
    let start = problem.state.clone();
    match clock(&spec.rules) {
        Clock::Rounds => {
            let platform = RoundPlatform::new(world);
            let mut actor = Actor::new(&domain, utility, settings, platform, start).map_err(run)?;
            for a in &problem.tasks {
                actor.submit_at(a.task.clone(), arrival(a.at)).map_err(|e| submit(e, &a.task))?;
            }
            run_in_rounds(&mut actor).map_err(run)?;
            let (report, platform) = actor.into_parts();
            Ok((report, platform.world))
        }
        Clock::Durations => {
            let platform = SimPlatform::new(world);
            let mut actor = Actor::new(&domain, utility, settings, platform, start).map_err(run)?;
            for a in &problem.tasks {
                actor
                    .submit_at(a.task.clone(), Seconds(a.at as f64))
                    .map_err(|e| submit(e, &a.task))?;
            }
            actor.run_until_idle().map_err(run)?;
            let (report, platform) = actor.into_parts();
            Ok((report, platform.world))
        }
    }
}

impl Suite for DomainSuite {
    fn name(&self) -> DomainName {
        DomainName::Nav
    }

    fn check(&self, text: &str, origin: &str) -> Result<ProblemSummary, SuiteError> {
        let p = Problem::parse(text, origin).map_err(|e| SuiteError::Problem(e.to_string()))?;
        Ok(ProblemSummary { name: p.name, roots: p.tasks.len() })
    }

    fn run(&self, text: &str, origin: &str, spec: &RunSpec) -> Result<RunResult, SuiteError> {
        let p = Problem::parse(text, origin).map_err(|e| SuiteError::Problem(e.to_string()))?;
        let (report, _) = run_problem(&p, spec)?;
        Ok(suite::summarise(&report))
    }

    fn trace(&self, text: &str, origin: &str, spec: &RunSpec) -> Result<RunTrace, SuiteError> {
        let p = Problem::parse(text, origin).map_err(|e| SuiteError::Problem(e.to_string()))?;
        let (report, _) = run_problem(&p, spec)?;
        Ok(RunTrace::new(&Nav::new(p.map.clone()), &report, suite::summarise(&report)))
    }

    fn examples(
        &self,
        text: &str,
        origin: &str,
        spec: &RunSpec,
    ) -> Result<suite::Recorded, SuiteError> {
        let p = Problem::parse(text, origin).map_err(|e| SuiteError::Problem(e.to_string()))?;
        let settings = ActorSettings { record_examples: true, ..actor_settings(spec) };
        let (report, _) = run_with(&p, spec, settings)?;
        suite::recorded(&Nav::new(p.map.clone()), DomainName::Nav, &report)
    }
}
