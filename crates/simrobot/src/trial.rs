//! Running one scenario end to end: the actor with the planner (or a
//! baseline) on the simulated robot, and the figures of the paper's Table II.

use crate::online::OnlineCalibration;
use crate::world::SimWorld;
use mobipick::{Command, Mobipick, ObjectClass, Scenario, Task};
use rae::{
    Actor, ActorError, ActorSettings, ChoiceBy, Mode, Platform, RolloutSink, RunReport, SimPlatform,
};
use serde::{Deserialize, Serialize};

/// How the actor chooses in a run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Chooser {
    /// UPOM (the system under test).
    Planner,
    /// The first applicable instance (no planning).
    First,
    /// A random applicable instance (no planning).
    Random,
    /// The candidate the run options' policy scores highest (no planning).
    Learned,
}

/// Overrides of a scenario's settings for one run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunOptions {
    /// How to choose.
    pub chooser: Chooser,
    /// Seed (else the scenario's).
    pub seed: Option<u64>,
    /// Rollouts per decision (else the scenario's).
    pub rollouts: Option<u32>,
    /// Planner workers (else the scenario's).
    pub workers: Option<usize>,
    /// Per-decision planning deadline in seconds (else the scenario's).
    #[serde(default)]
    pub deadline_s: Option<f64>,
    /// Keep every rollout in the report.
    pub record_rollouts: bool,
    /// Keep every planner input in the report.
    pub keep_decisions: bool,
    /// Encode every planner decision with the domain's features into the
    /// report's examples (for a dataset, see `rae::examples`).
    #[serde(default)]
    pub record_examples: bool,
    /// The policy of [`Chooser::Learned`] (not serialised: it is loaded
    /// from its model file).
    #[serde(skip)]
    pub policy: Option<rae::PolicyRef>,
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            chooser: Chooser::Planner,
            seed: None,
            rollouts: None,
            workers: None,
            deadline_s: None,
            record_rollouts: false,
            keep_decisions: false,
            record_examples: false,
            policy: None,
        }
    }
}

/// One row of Table II, and what the tests look at.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrialResult {
    /// Trial id ("1.1").
    pub trial: String,
    /// Description.
    pub name: String,
    /// Seed used.
    pub seed: u64,
    /// THE utility: Eq. 1 over the tools truly on the target table at the
    /// end, each at the time it last arrived there (in simulation; on a
    /// robot the simulator cannot see into, the actor's record).
    pub utility: f64,
    /// The actor's own view: Eq. 1 over what its record booked (a tool it
    /// delivered that a person then took away still counts here).
    #[serde(default)]
    pub actor_utility: f64,
    /// Tools truly on the target table at the end.
    pub collected: usize,
    /// Tools to collect (those not on the target table at the start).
    pub total: usize,
    /// Planner wall time over the run, s.
    pub planning_s: f64,
    /// Acting time (simulated), s.
    pub acting_s: f64,
    /// Whether an object went into the box.
    pub box_used: bool,
    /// The table the first tool was collected from.
    pub first_table: Option<String>,
    /// Names of the collected tools.
    pub collected_names: Vec<String>,
    /// Decisions made between several instances.
    pub decisions: usize,
    /// (pan, lift) of every successful fine perception.
    pub views: Vec<(i16, i16)>,
    /// Arm commands that failed while the e-stop was engaged.
    pub estop_failures: usize,
    /// Retries over the run's root tasks (events excluded): attempts of a
    /// task with another instance after one failed.
    #[serde(default)]
    pub retries: usize,
}

/// A finished run: its row, the actor's report and the world at the end.
pub struct TrialRun {
    /// The row.
    pub result: TrialResult,
    /// What the actor recorded.
    pub report: RunReport<Mobipick>,
    /// The world at the end.
    pub world: SimWorld,
}

/// The actor of a simulated run, as an observer sees it between steps.
pub type SimActor<'d> = Actor<'d, Mobipick, SimPlatform<Mobipick, SimWorld>>;

/// The planner settings of a run: the scenario's, with the options' overrides.
pub fn planner_settings(sc: &Scenario, opts: &RunOptions) -> upom::Settings {
    upom::Settings {
        rollouts: Some(opts.rollouts.unwrap_or(sc.planner.rollouts)),
        depth: sc.planner.depth,
        exploration: sc.planner.exploration,
        ucb: sc.planner.ucb,
        workers: opts.workers.unwrap_or(sc.planner.workers),
        deadline_s: opts.deadline_s.or(sc.planner.deadline_s),
        record_rollouts: opts.record_rollouts,
        simulate_retries: sc.planner.simulate_retries,
        expansion: sc.planner.expansion,
        outcome_keys: sc.planner.outcome_keys,
        depth_cut: sc.planner.depth_cut,
        ..upom::Settings::default()
    }
}

/// The actor's mode for a run's chooser (the learned one needs the
/// options' policy).
pub fn actor_mode(sc: &Scenario, opts: &RunOptions) -> Result<Mode, ActorError> {
    Ok(match opts.chooser {
        Chooser::Planner => Mode::Plan(planner_settings(sc, opts)),
        Chooser::First => Mode::First,
        Chooser::Random => Mode::Random,
        Chooser::Learned => Mode::Learned(opts.policy.clone().ok_or_else(|| {
            ActorError::Policy("the learned chooser needs a policy (--policy MODEL)".into())
        })?),
    })
}

/// Run a scenario once.
pub fn run(sc: &Scenario, opts: &RunOptions) -> Result<TrialRun, ActorError> {
    run_observed(sc, opts, &mut |_| {})
}

/// Run a scenario once, calling `observe` before the first step and after
/// every step of the actor, the last one included (for a live view: the
/// report, the stacks and the world can be read).
pub fn run_observed(
    sc: &Scenario,
    opts: &RunOptions,
    observe: &mut dyn FnMut(&SimActor<'_>),
) -> Result<TrialRun, ActorError> {
    run_with(sc, opts, observe, None)
}

impl TrialRun {
    /// Run a scenario once like [`run_observed`], handing each decision's
    /// recorded rollouts to `sink` (decision index, rollouts) as it is made
    /// instead of keeping them in the report: a log can then be streamed
    /// (the report's decisions count them in `recorded`).
    pub fn streamed(
        sc: &Scenario,
        opts: &RunOptions,
        observe: &mut dyn FnMut(&SimActor<'_>),
        sink: &mut dyn FnMut(usize, Vec<upom::RolloutRecord>),
    ) -> Result<TrialRun, ActorError> {
        run_with(sc, opts, observe, Some(Box::new(sink)))
    }
}

fn run_with(
    sc: &Scenario,
    opts: &RunOptions,
    observe: &mut dyn FnMut(&SimActor<'_>),
    sink: Option<RolloutSink<'_>>,
) -> Result<TrialRun, ActorError> {
    let domain = sc.domain();
    let seed = opts.seed.unwrap_or(sc.seed);
    let mode = actor_mode(sc, opts)?;
    let settings = ActorSettings {
        seed,
        keep_decision_inputs: opts.keep_decisions,
        record_examples: opts.record_examples,
        ..ActorSettings::new(mode)
    };
    let world = SimWorld::new(sc, seed);
    let state = domain.initial_state();
    let mut actor = Actor::new(&domain, sc.utility(), settings, SimPlatform::new(world), state)?;
    if sc.planner.calibrate_online && matches!(opts.chooser, Chooser::Planner) {
        let learner =
            OnlineCalibration::new(sc).map_err(|e| ActorError::Settings(e.to_string()))?;
        actor = actor.with_learner(Box::new(learner));
    }
    if let Some(sink) = sink {
        actor = actor.with_rollout_sink(sink);
    }
    actor.submit(Task::CollectAllObjs(domain.robot));
    observe(&actor);
    // Observed after every step, the last too: it ends the root task.
    loop {
        let more = actor.step()?;
        observe(&actor);
        if !more {
            break;
        }
    }
    let acting_s = actor.platform().now().0;
    let (report, platform) = actor.into_parts();
    let world = platform.world;
    let result = summarise(sc, seed, &report, &world, acting_s);
    Ok(TrialRun { result, report, world })
}

fn summarise(
    sc: &Scenario,
    seed: u64,
    report: &RunReport<Mobipick>,
    world: &SimWorld,
    acting_s: f64,
) -> TrialResult {
    let estop_failures =
        world.log.iter().filter(|h| h.what.ends_with("stopped by the e-stop")).count();
    let first_table = world.grasps.first().map(|&(_, tb)| sc.layout.table(tb).name.clone());
    let seen = Seen {
        collected: world.collected(),
        first_table,
        estop_failures,
        utility: Some(world.utility(&sc.utility())),
    };
    row(sc, seed, report, seen, acting_s)
}

/// What a run's row takes from the robot's side (the simulator's truth, or
/// on a robot the actor cannot see into, its belief).
pub struct Seen {
    /// Tools on the target table at the end.
    pub collected: Vec<mobipick::ObjId>,
    /// The table the first tool was collected from.
    pub first_table: Option<String>,
    /// Arm commands that failed while the e-stop was engaged.
    pub estop_failures: usize,
    /// The world's utility ([`SimWorld::utility`]), where a world is known;
    /// none on a robot, whose row then reports the actor's record.
    pub utility: Option<f64>,
}

/// A run's row of Table II from the actor's report and what the robot saw.
pub fn row(
    sc: &Scenario,
    seed: u64,
    report: &RunReport<Mobipick>,
    seen: Seen,
    acting_s: f64,
) -> TrialResult {
    let names = |o: mobipick::ObjId| sc.layout.objects[o.0 as usize].name.clone();
    // The tools there are to collect: not those on the target table already.
    let total = sc
        .layout
        .objects
        .iter()
        .zip(&sc.objects)
        .filter(|(o, truth)| o.class == ObjectClass::Tool && truth.table != sc.layout.target)
        .count();
    let box_used = report
        .commands
        .iter()
        .any(|c| matches!(c.command, Command::StoreObject(..)) && c.ok == Some(true));
    let views = report
        .commands
        .iter()
        .filter(|c| c.ok == Some(true))
        .filter_map(|c| match c.command {
            Command::ReadCurrentPose(_, _, pan, lift) => Some((pan, lift)),
            _ => None,
        })
        .collect();
    let root_utility: f64 = report.roots.iter().filter(|r| !r.event).map(|r| r.utility).sum();
    // A choice right after a failed attempt is a retry of that attempt's
    // task: a first attempt follows its task's entry, and anything else
    // after a failure means the task gave up (see `opmodel::check`).
    let retries = report
        .roots
        .iter()
        .filter(|r| !r.event)
        .flat_map(|r| r.record.entries.windows(2))
        .filter(|w| {
            matches!(w, [opmodel::Entry::AttemptEnd { ok: false }, opmodel::Entry::Choose(_)])
        })
        .count();
    TrialResult {
        trial: sc.trial.clone(),
        name: sc.name.clone(),
        seed,
        utility: seen.utility.unwrap_or(root_utility),
        actor_utility: root_utility,
        collected: seen.collected.len(),
        total,
        planning_s: report.planning_s(),
        acting_s,
        box_used,
        first_table: seen.first_table,
        collected_names: seen.collected.into_iter().map(names).collect(),
        decisions: report
            .decisions
            .iter()
            .filter(|d| d.by != ChoiceBy::First || d.candidates.len() > 1)
            .count(),
        views,
        estop_failures: seen.estop_failures,
        retries,
    }
}

/// The first table chosen for collection in a report (the first
/// `collect_objs_from_table` decision's choice), if any.
pub fn first_table_choice(report: &RunReport<Mobipick>) -> Option<String> {
    report
        .decisions
        .iter()
        .find(|d| matches!(d.task, Task::CollectObjsFromTable(_)))
        .map(|d| d.candidates[d.chosen].instance.clone())
}
