//! `suite::Suite` for the nav domain: check a problem file, run it.

use std::sync::Arc;

use crate::problem::Problem;
use crate::world::{Clock, NavWorld};
use crate::Nav;
use opmodel::{ActingCost, Seconds, Utility};
use rae::{Actor, ActorSettings, Mode, RetryPolicy, RunReport, SimPlatform};
use suite::{DomainName, ProblemSummary, Rules, RunResult, RunSpec, Suite, SuiteError};

/// The nav domain as the CLI and the evaluations use it.
pub struct DomainSuite;

/// A retry policy that never gives up and never pauses (the reference
/// retries as its methods say, without a budget).
pub fn never_give_up() -> RetryPolicy {
    RetryPolicy { per_kind: u32::MAX, per_root: u32::MAX, free: u32::MAX, ..RetryPolicy::default() }
}

/// The actor's settings for a run: the spec's mode and seed, the cost
/// table booked (`ActingCost::Model`), and the rules applied.
pub fn actor_settings(spec: &RunSpec) -> ActorSettings {
    let mut mode = spec.mode.clone();
    if let Mode::Plan(s) = &mut mode {
        s.outcome_keys = spec.rules.outcome_keys;
        s.depth_cut = spec.rules.depth_cut;
    }
    ActorSettings {
        seed: spec.seed,
        acting_cost: ActingCost::Model,
        failure_cost: spec.rules.failure_cost.map(Seconds),
        retry: if spec.rules.retry_budget { RetryPolicy::default() } else { never_give_up() },
        ..ActorSettings::new(mode)
    }
}

/// The world's clock under `rules` (the reference's rounds, or ours).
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
    let domain = Nav::new(problem.map.clone());
    let world = NavWorld::new(
        Arc::new(problem.map.clone()),
        problem.state.clone(),
        clock(&spec.rules),
        spec.seed,
    );
    let platform = SimPlatform::new(world);
    let mut actor = Actor::new(
        &domain,
        Utility::efficiency(),
        actor_settings(spec),
        platform,
        problem.state.clone(),
    )
    .map_err(|e| SuiteError::Run(e.to_string()))?;
    for a in &problem.tasks {
        actor
            .submit_at(a.task.clone(), Seconds(a.at as f64))
            .map_err(|e| SuiteError::Run(format!("{}: task {:?}: {e}", problem.name, a.task)))?;
    }
    actor.run_until_idle().map_err(|e| SuiteError::Run(e.to_string()))?;
    let (report, platform) = actor.into_parts();
    Ok((report, platform.world))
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
}
