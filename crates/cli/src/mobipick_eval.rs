//! Mobipick's side of `rae eval`: the generated scenarios a plan names,
//! each run of the plan on the simulated robot, and its row.

use mobipick::generate::{generate, GeneratorSettings};
use mobipick::{PlannerSpec, Scenario};
use rae_eval::{Arm, EvalError, Mode, Plan, Row, RunSpec, Runner, Shard};
use simrobot::{Chooser, RunOptions};
use std::borrow::Cow;
use std::collections::BTreeMap;
use std::time::Instant;

/// The plan's generator settings (what `plan` wrote into it).
pub fn generator_of(plan: &Plan) -> Result<GeneratorSettings, EvalError> {
    serde_json::from_value(plan.generator.clone())
        .map_err(|e| EvalError::Plan(format!("the plan's generator settings: {e}")))
}

/// A plan's generator settings as the plan keeps them, checked.
pub fn generator_value(g: &GeneratorSettings) -> Result<serde_json::Value, EvalError> {
    g.check().map_err(|e| EvalError::Plan(format!("generator settings: {e}")))?;
    serde_json::to_value(g).map_err(|e| EvalError::Plan(format!("generator settings: {e}")))
}

/// The run options of `arm` with `seed` (the rule is the scenario's to
/// carry: see [`planner`]).
pub fn options(arm: &Arm, seed: u64) -> RunOptions {
    let (chooser, rollouts) = match arm.mode {
        Mode::First => (Chooser::First, None),
        Mode::Random => (Chooser::Random, None),
        Mode::Learned => (Chooser::Learned, None),
        // By deadline the rollouts only cap the search: the deadline ends it.
        Mode::Upom => (Chooser::Planner, Some(arm.rollouts.unwrap_or(upom::MAX_ROLLOUTS))),
    };
    RunOptions {
        chooser,
        seed: Some(seed),
        rollouts,
        deadline_s: arm.deadline_s,
        // One planner thread: the evaluation runs in parallel over runs.
        workers: Some(1),
        ..RunOptions::default()
    }
}

/// A scenario's planner settings under `arm`'s rule (as they are for arms
/// that do not plan).
pub fn planner(arm: &Arm, spec: &PlannerSpec) -> PlannerSpec {
    let mut out = spec.clone();
    if let Some(rule) = arm.rule() {
        out.ucb = rule.ucb;
        out.exploration = rule.exploration;
    }
    out
}

/// The scenario as `arm` runs it: the UCB rule is a scenario setting (run
/// options do not carry it), so an arm's rule goes into a copy.
pub fn under_arm<'a>(sc: &'a Scenario, arm: &Arm) -> Cow<'a, Scenario> {
    if arm.rule().is_some() {
        let mut copy = sc.clone();
        copy.planner = planner(arm, &sc.planner);
        Cow::Owned(copy)
    } else {
        Cow::Borrowed(sc)
    }
}

/// The row of a finished run.
pub fn row_of(spec: &RunSpec, run: &simrobot::TrialRun, wall_s: f64) -> Row {
    let roots: Vec<_> = run.report.roots.iter().filter(|r| !r.event).collect();
    let r = &run.result;
    Row {
        utility: r.utility,
        actor_utility: r.actor_utility,
        collected: r.collected,
        total: r.total,
        success: !roots.is_empty() && roots.iter().all(|r| matches!(r.outcome, Some(Ok(())))),
        roots: roots.len(),
        retries: r.retries,
        decisions: r.decisions,
        acting_s: r.acting_s,
        planning_s: r.planning_s,
        wall_s,
        ..Row::of_spec(spec)
    }
}

/// The scenarios one share of a plan needs, generated once, and its runs.
pub struct GeneratedRuns {
    scenarios: BTreeMap<usize, Scenario>,
    /// The policy of the `learned` arms.
    policy: Option<rae::PolicyRef>,
}

impl GeneratedRuns {
    /// Generate the scenarios of `shard` of `plan`.
    pub fn new(plan: &Plan, shard: Shard) -> Result<GeneratedRuns, EvalError> {
        let settings = generator_of(plan)?;
        let mut scenarios = BTreeMap::new();
        for spec in plan.share(shard) {
            if scenarios.contains_key(&spec.scenario) {
                continue;
            }
            let g = generate(&settings, spec.scenario_seed).map_err(|e| EvalError::Generate {
                index: spec.scenario,
                seed: spec.scenario_seed,
                message: e.to_string(),
            })?;
            scenarios.insert(spec.scenario, g.scenario);
        }
        Ok(GeneratedRuns { scenarios, policy: None })
    }

    /// The `learned` arms choose with `policy`.
    pub fn with_policy(self, policy: Option<rae::PolicyRef>) -> GeneratedRuns {
        GeneratedRuns { policy, ..self }
    }

    /// Mobipick's feature schema, as this share's first scenario declares
    /// it (`None` without scenarios).
    pub fn schema(&self) -> Option<opmodel::FeatureSchema> {
        let sc = self.scenarios.values().next()?;
        let domain = sc.domain();
        opmodel::Domain::features(&domain).map(|f| f.schema())
    }

    /// The generated scenario of index `index`, if it is of this share.
    pub fn scenario(&self, index: usize) -> Option<&Scenario> {
        self.scenarios.get(&index)
    }
}

impl Runner for GeneratedRuns {
    fn run(&self, spec: &RunSpec) -> Result<Row, EvalError> {
        let sc = self.scenarios.get(&spec.scenario).ok_or_else(|| EvalError::Run {
            what: spec.what(),
            message: "its scenario is not of this share".into(),
        })?;
        let opts = RunOptions { policy: self.policy.clone(), ..options(&spec.arm, spec.seed) };
        let sc = under_arm(sc, &spec.arm);
        let started = Instant::now();
        let run = simrobot::run(&sc, &opts)
            .map_err(|e| EvalError::Run { what: spec.what(), message: e.to_string() })?;
        Ok(row_of(spec, &run, started.elapsed().as_secs_f64()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rae_eval::Rule;

    #[test]
    fn an_arms_rule_goes_into_the_scenarios_planner_settings() {
        let n = Arm::upom(100).with_rule(Rule::NORMALISED);
        let spec = planner(&n, &PlannerSpec::default());
        assert_eq!(
            (spec.ucb, spec.exploration),
            (upom::Ucb::Normalised, upom::NORMALISED_EXPLORATION)
        );
        assert_eq!(planner(&Arm::FIRST, &PlannerSpec::default()), PlannerSpec::default());
    }

    #[test]
    fn the_generator_round_trips_through_the_plan() {
        let g = GeneratorSettings::default();
        let plan =
            Plan::new(1, 2, 1, &[Arm::FIRST], generator_value(&g).expect("valid")).expect("a plan");
        assert_eq!(generator_of(&plan).expect("read back"), g);
        let null = Plan::new(1, 2, 1, &[Arm::FIRST], serde_json::Value::Null).expect("a plan");
        assert!(generator_of(&null).is_err(), "a plan without generator settings is refused");
    }
}
