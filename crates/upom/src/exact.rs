//! The exact optimum of a small decision: the value of every candidate by
//! exhaustive expectation over the refinement tree, never by sampling, to
//! measure the planner against (its regret: [`regret`]).
//!
//! The same bodies, utility and depth limit as the rollouts: the root task
//! is replayed by the [`Runner`] from the decision's record, and past it a
//! scripted driver answers every choice and command. Each configuration (a
//! script of answers) is run once to see what it asks next: a choice is
//! worth the best of its candidates, a command the probability-weighted sum
//! over its enumerated outcomes ([`Domain::outcomes`]), and a run that ends
//! is worth what [`Runner::value`] scores a rollout (a finished run by its
//! outcome, a depth cut with the heuristic, a time-limit stop as a
//! success). So a candidate's value is the Q* UPOM estimates: the expected
//! utility of the rest of the root task when that instance is chosen and
//! every later choice is optimal. UPOM converges to it when its tree tells
//! apart every outcome whose continuation differs (distinct outcome labels,
//! or [`crate::OutcomeKeys::State`]).
//!
//! Configurations that must continue alike share one value (memoised, see
//! [`ExactSettings::memo`]). The search is bounded: past
//! [`ExactSettings::max_nodes`] runs it stops with [`ExactError::TooLarge`],
//! never with a silent cut.

mod key;
pub mod random;
mod regret;

pub use regret::{regret, regret_samples, RegretRow};

use crate::{Decision, DepthCut, PlanError, Settings};
use opmodel::fxhash::FxBuild;
use opmodel::outcomes::{self, Branch, OutcomesError};
use opmodel::{
    AbortKind, Cost, CostRule, Divergence, Domain, Ended, Executed, Instance, Live, Runner,
    Sampled, Seconds, Utility,
};
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::sync::Arc;
use thiserror::Error;

/// Relative difference of two values below which they tie (as the planner's).
const TIE: f64 = 1e-9;

/// How an exact search runs and how far it may go.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ExactSettings {
    /// Most configurations evaluated (each one run of the bodies); past it
    /// the search stops with [`ExactError::TooLarge`].
    pub max_nodes: usize,
    /// Depth limit over choices and commands from the decision point, as
    /// [`Settings::depth`].
    pub depth: u32,
    /// Where the depth limit cuts, as [`Settings::depth_cut`].
    pub depth_cut: DepthCut,
    /// Whether failed instances are retried, as [`Settings::simulate_retries`].
    pub simulate_retries: bool,
    /// Context calls one run may make, as [`Settings::step_budget`]; a run
    /// that uses it up stops the search ([`ExactError::StepBudget`]) (a
    /// shared value is not run again, so this guards against runaway
    /// bodies, not a budget the answer depends on).
    pub step_budget: u64,
    /// Share the value of configurations that continue alike. Two share
    /// when they agree on the state, time and earnings at the next step,
    /// on the step itself, and on the open-task stack: each open task's
    /// method instances tried so far and what its current attempt's body
    /// was answered, where a sub-task that succeeded counts by its task and
    /// the state and time it ended in, not by how it got there. A body's
    /// next moves follow from exactly that (the replay contract). The
    /// summary holds only while no body writes the state between steps: a
    /// configuration where one did (its state at a step differs from the
    /// one the previous step left) keeps every sub-task's history in full.
    /// A write a body undoes before the next step is not seen: a domain
    /// whose body does that and reads the difference should turn this off.
    /// Depth-cut values are shared only at equal depth.
    pub memo: bool,
    /// How a command's cost is booked, as [`Settings::cost`].
    pub cost: CostRule,
}

impl Default for ExactSettings {
    fn default() -> Self {
        let planner = Settings::default();
        ExactSettings {
            max_nodes: 1_000_000,
            depth: planner.depth,
            depth_cut: planner.depth_cut,
            simulate_retries: planner.simulate_retries,
            step_budget: planner.step_budget,
            memo: true,
            cost: planner.cost,
        }
    }
}

impl ExactSettings {
    /// The settings that score runs as `planner`'s rollouts do (depth,
    /// retries, step budget), with the default bounds.
    pub fn matching(planner: &Settings) -> Self {
        ExactSettings {
            depth: planner.depth,
            depth_cut: planner.depth_cut,
            simulate_retries: planner.simulate_retries,
            step_budget: planner.step_budget,
            cost: planner.cost,
            ..ExactSettings::default()
        }
    }

    /// These settings with at most `n` configurations.
    pub fn with_max_nodes(mut self, n: usize) -> Self {
        self.max_nodes = n;
        self
    }

    /// A description of what is wrong with these settings, if anything.
    pub fn problem(&self) -> Option<String> {
        if self.max_nodes == 0 {
            return Some("`max_nodes` must be at least 1".into());
        }
        if self.depth == 0 {
            return Some("`depth` must be at least 1".into());
        }
        if self.step_budget == 0 {
            return Some("`step_budget` must be at least 1".into());
        }
        if let Some(problem) = self.cost.problem() {
            return Some(format!("`cost`: {problem}"));
        }
        None
    }
}

/// Why an exact search could not answer.
#[derive(Debug, Error)]
pub enum ExactError {
    /// The refinement tree has more configurations than allowed.
    #[error("the refinement tree has more than {max_nodes} configurations (`max_nodes`): too large to enumerate")]
    TooLarge {
        /// The bound.
        max_nodes: usize,
    },
    /// A command reached cannot enumerate its outcomes.
    #[error("command {command} cannot enumerate its outcomes (`Domain::outcomes` gives none)")]
    NotEnumerable {
        /// The command (`Debug` form).
        command: String,
    },
    /// A command's enumeration is no distribution, or it panicked.
    #[error("outcomes of command {command}: {source}")]
    Outcomes {
        /// The command (`Debug` form).
        command: String,
        /// What is wrong.
        source: OutcomesError,
    },
    /// A body did not follow its record (a domain bug).
    #[error("replay failed: {0}")]
    Diverged(Divergence),
    /// A body asked for something else when given the same answers again.
    #[error("a body is not deterministic: at step {step} it asked for {got}, where it asked for {expected} before")]
    Nondeterministic {
        /// The step (from the decision point).
        step: usize,
        /// What it asked before.
        expected: String,
        /// What it asked now.
        got: String,
    },
    /// The first step past the record is a command, not a choice.
    #[error("not a decision: the first step past the record is a command, not a choice between method instances")]
    NotADecision,
    /// No method instance is applicable at the decision point.
    #[error("no applicable method instance at the decision point")]
    NoCandidates,
    /// A run used up its step budget (a body that loops): its value would
    /// depend on how it got there.
    #[error("a run used up the step budget of {budget} context calls")]
    StepBudget {
        /// The budget.
        budget: u64,
    },
    /// The settings make no sense.
    #[error("bad exact settings: {0}")]
    Settings(String),
    /// A planner answer is not about the decision of an exact answer.
    #[error("the planner's candidates are not the exact answer's: {0}")]
    Mismatch(String),
    /// The search broke an invariant of its own (a bug of this module).
    #[error("exact search: {0}")]
    Internal(String),
    /// A planner call failed.
    #[error(transparent)]
    Plan(#[from] PlanError),
}

/// A candidate's exact value.
#[derive(Serialize, Deserialize)]
#[serde(bound = "")]
pub struct ExactCandidate<D: Domain> {
    /// The method instance.
    pub instance: Instance<D>,
    /// Its value: expected utility when it is chosen and optimal choices follow.
    pub value: f64,
}

/// The exact optimum of a decision.
#[derive(Serialize, Deserialize)]
#[serde(bound = "")]
pub struct ExactAnswer<D: Domain> {
    /// Every candidate, in enumeration order (the planner's order).
    pub candidates: Vec<ExactCandidate<D>>,
    /// Index of the best candidate (the first of values that tie, as the planner's).
    pub best: usize,
    /// Its value: the decision's optimal expected utility.
    pub value: f64,
    /// Configurations evaluated (runs of the bodies).
    pub nodes: usize,
    /// Configurations whose value was shared with an earlier one.
    pub memo_hits: usize,
}

impl<D: Domain> std::fmt::Debug for ExactCandidate<D> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ExactCandidate")
            .field("instance", &self.instance)
            .field("value", &self.value)
            .finish()
    }
}

impl<D: Domain> std::fmt::Debug for ExactAnswer<D> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ExactAnswer")
            .field("candidates", &self.candidates)
            .field("best", &self.best)
            .field("value", &self.value)
            .field("nodes", &self.nodes)
            .field("memo_hits", &self.memo_hits)
            .finish()
    }
}

impl<D: Domain> ExactAnswer<D> {
    /// The values, in candidate order.
    pub fn values(&self) -> Vec<f64> {
        self.candidates.iter().map(|c| c.value).collect()
    }
}

/// The exact value of every candidate of `decision` under `utility`: see
/// the module documentation.
pub fn best<D: Domain>(
    domain: &D,
    utility: &Utility,
    decision: &Decision<D>,
    settings: &ExactSettings,
) -> Result<ExactAnswer<D>, ExactError> {
    if let Some(problem) = settings.problem() {
        return Err(ExactError::Settings(problem));
    }
    let driver = Driver::new(settings, utility.time_limit());
    let runner =
        Runner::new(domain, utility, &decision.record, &decision.state, decision.time, driver)
            .step_budget(settings.step_budget)
            .recording(settings.memo);
    let mut search =
        Search { runner, settings, memo: HashMap::default(), nodes: 0, hits: 0, root: Vec::new() };
    search.eval(false)?;
    if search.root.is_empty() {
        return Err(ExactError::NoCandidates);
    }
    let values: Vec<f64> = search.root.iter().map(|c| c.value).collect();
    let best = first_best(&values);
    Ok(ExactAnswer {
        value: values[best],
        best,
        candidates: search.root,
        nodes: search.nodes,
        memo_hits: search.hits,
    })
}

/// The index of the first best value (values within a relative [`TIE`] of
/// it tie), the rule the planner picks its answer by.
fn first_best(values: &[f64]) -> usize {
    let mut best = 0;
    for (i, &v) in values.iter().enumerate() {
        let b = values[best];
        if v > b + TIE * b.abs().max(1.0) {
            best = i;
        }
    }
    best
}

/// One answer of the script: a candidate's index, or a command's outcome.
enum Step<D: Domain> {
    Pick(usize),
    Outcome { command: D::Command, outcome: Sampled, after: Arc<D::State> },
}

/// What the run asked for past its script.
enum Pending<D: Domain> {
    Choice { task: D::Task, candidates: Vec<Instance<D>> },
    Command { command: D::Command, branches: Vec<Branch<D::State>> },
}

/// The live driver of the exact search: it answers from its script, and at
/// the first step past it notes what is asked and stops the run.
struct Driver<D: Domain> {
    script: Vec<Step<D>>,
    /// The next step of this run.
    at: usize,
    /// Steps counted for the depth limit, as the planner's `Sim` counts them.
    depth: u32,
    max_depth: u32,
    depth_cut: DepthCut,
    retries: bool,
    limit: Option<Seconds>,
    /// Whether the first step of this run was a choice (`None`: no step yet).
    first_choice: Option<bool>,
    pending: Option<Pending<D>>,
    /// An error met inside a callback (the run is stopped by it).
    error: Option<ExactError>,
    /// Watch whether a body wrote the state since the last scripted step.
    watch: bool,
    /// The state the last scripted step left (serialised), when watching.
    left: Option<Vec<u8>>,
    /// Whether the state at the pending step differs from `left`.
    wrote: bool,
    cost: CostRule,
}

impl<D: Domain> Driver<D> {
    fn new(settings: &ExactSettings, limit: Option<Seconds>) -> Self {
        Driver {
            script: Vec::new(),
            at: 0,
            depth: 0,
            max_depth: settings.depth,
            depth_cut: settings.depth_cut,
            retries: settings.simulate_retries,
            limit,
            first_choice: None,
            pending: None,
            error: None,
            watch: settings.memo,
            left: None,
            wrote: false,
            cost: settings.cost,
        }
    }

    fn reset(&mut self) {
        self.at = 0;
        self.depth = 0;
        self.first_choice = None;
        self.pending = None;
        self.error = None;
        self.left = None;
        self.wrote = false;
    }

    /// Count a step for the depth limit, as `Sim::deeper` does.
    fn deeper(&mut self, choice: bool) -> Result<(), AbortKind> {
        self.first_choice.get_or_insert(choice);
        self.depth += 1;
        crate::sim::depth_check(self.depth, self.max_depth, self.depth_cut, choice)
    }

    /// Stop the run on `error`.
    fn fail(&mut self, error: ExactError) -> AbortKind {
        self.error.get_or_insert(error);
        AbortKind::Stop
    }

    /// At the step past the script: whether the state differs from the one
    /// the last scripted step left.
    fn note_pending_state(&mut self, state: &D::State) {
        if let (true, Some(left)) = (self.watch, &self.left) {
            self.wrote = serde_json::to_vec(state).ok().as_ref() != Some(left);
        }
    }

    /// After answering the last scripted step: remember the state it left.
    fn note_last_answer(&mut self, state: &D::State) {
        if self.watch && self.at == self.script.len() {
            self.left = serde_json::to_vec(state).ok();
        }
    }

    fn nondeterministic(&mut self, expected: String, got: String) -> AbortKind {
        let step = self.at;
        self.fail(ExactError::Nondeterministic { step, expected, got })
    }
}

impl<D: Domain> Live<D> for Driver<D> {
    fn retries_failures(&self) -> bool {
        self.retries
    }

    fn time_limit(&self) -> Option<Seconds> {
        self.limit
    }

    fn booked_cost(&self, domain: &D, command: &D::Command, ok: bool, took: Cost) -> Cost {
        self.cost.book(domain, command, ok, took)
    }

    fn choose(
        &mut self,
        task: &D::Task,
        candidates: &[Instance<D>],
        state: &D::State,
    ) -> Result<usize, AbortKind> {
        self.deeper(true)?;
        match self.script.get(self.at) {
            Some(Step::Pick(i)) if *i < candidates.len() => {
                let i = *i;
                self.at += 1;
                self.note_last_answer(state);
                Ok(i)
            }
            Some(Step::Pick(i)) => {
                let (expected, got) = (format!("candidate {i}"), format!("{candidates:?}"));
                Err(self.nondeterministic(expected, got))
            }
            Some(Step::Outcome { command, .. }) => {
                let (expected, got) = (format!("command {command:?}"), format!("task {task:?}"));
                Err(self.nondeterministic(expected, got))
            }
            None => {
                self.note_pending_state(state);
                self.pending =
                    Some(Pending::Choice { task: task.clone(), candidates: candidates.to_vec() });
                Err(AbortKind::Stop)
            }
        }
    }

    fn command(
        &mut self,
        domain: &D,
        command: &D::Command,
        state: &mut D::State,
    ) -> Result<Executed, AbortKind> {
        self.deeper(false)?;
        if self.first_choice == Some(false) && self.at == 0 {
            return Err(self.fail(ExactError::NotADecision));
        }
        match self.script.get(self.at) {
            Some(Step::Outcome { command: c, outcome, after }) if c == command => {
                let out = *outcome;
                state.clone_from(after);
                self.at += 1;
                self.note_last_answer(state);
                Ok(Executed { ok: out.ok, cost: out.cost, label: out.label })
            }
            Some(Step::Outcome { command: c, .. }) => {
                let (expected, got) = (format!("command {c:?}"), format!("command {command:?}"));
                Err(self.nondeterministic(expected, got))
            }
            Some(Step::Pick(i)) => {
                let (expected, got) = (format!("candidate {i}"), format!("command {command:?}"));
                Err(self.nondeterministic(expected, got))
            }
            None => {
                self.note_pending_state(state);
                let name = || format!("{command:?}");
                match outcomes::checked(domain, command, state) {
                    Ok(Some(branches)) => {
                        self.pending =
                            Some(Pending::Command { command: command.clone(), branches });
                        Err(AbortKind::Stop)
                    }
                    Ok(None) => Err(self.fail(ExactError::NotEnumerable { command: name() })),
                    Err(source) => Err(self.fail(ExactError::Outcomes { command: name(), source })),
                }
            }
        }
    }
}

/// What one configuration is worth, and what its value depends on.
#[derive(Clone, Copy, Debug)]
struct Eval {
    value: f64,
    /// Whether some run below it was cut at the depth limit.
    cut: bool,
    /// Most steps a run below it took from its pending step on (0: a run
    /// that ended).
    span: u32,
}

/// A shared value and the depth (steps before its pending step) it was found at.
#[derive(Clone, Copy, Debug)]
struct Memo {
    eval: Eval,
    steps: u32,
}

struct Search<'a, D: Domain> {
    runner: Runner<'a, D, Driver<D>>,
    settings: &'a ExactSettings,
    memo: HashMap<Vec<u8>, Memo, FxBuild>,
    nodes: usize,
    hits: usize,
    root: Vec<ExactCandidate<D>>,
}

impl<D: Domain> Search<'_, D> {
    /// The value of the configuration the driver's script leads to;
    /// `wrote`: whether a body wrote the state between two earlier steps.
    fn eval(&mut self, wrote: bool) -> Result<Eval, ExactError> {
        self.nodes += 1;
        if self.nodes > self.settings.max_nodes {
            return Err(ExactError::TooLarge { max_nodes: self.settings.max_nodes });
        }
        self.runner.live.reset();
        let ended = self.runner.run();
        let tail = self.runner.take_tail();
        if let Some(e) = self.runner.live.error.take() {
            return Err(e);
        }
        if let Some(d) = self.runner.divergence() {
            return Err(ExactError::Diverged(d.clone()));
        }
        let steps = self.runner.live.script.len();
        let Some(pending) = self.runner.live.pending.take() else {
            return self.ended(&ended, steps);
        };
        if steps == 0 && !matches!(pending, Pending::Choice { .. }) {
            return Err(ExactError::NotADecision);
        }
        let wrote = wrote || self.runner.live.wrote;
        let now = (self.runner.state(), self.runner.time(), self.runner.earned());
        let key = if self.settings.memo { key::of(&tail, wrote, now, &pending) } else { None };
        if let Some(m) = key.as_ref().and_then(|k| self.memo.get(k)) {
            let fits =
                !m.eval.cut && steps as u64 + m.eval.span as u64 <= self.settings.depth as u64;
            if m.steps as usize == steps || fits {
                self.hits += 1;
                return Ok(m.eval);
            }
        }
        let eval = self.expand(pending, steps, wrote)?;
        if let Some(k) = key {
            self.memo.insert(k, Memo { eval, steps: steps as u32 });
        }
        Ok(eval)
    }

    /// The value of a run that ended (a leaf).
    fn ended(&self, ended: &Ended, steps: usize) -> Result<Eval, ExactError> {
        if steps == 0 {
            // Not one step past the record: the decision has no choice.
            return Err(match self.runner.live.first_choice {
                Some(false) => ExactError::NotADecision,
                _ => ExactError::NoCandidates,
            });
        }
        match ended {
            Ended::Aborted(AbortKind::Steps) => {
                Err(ExactError::StepBudget { budget: self.settings.step_budget })
            }
            // Only the driver stops runs, always with a pending step or an error.
            Ended::Aborted(AbortKind::Stop) => {
                Err(ExactError::Internal("a run stopped with nothing pending".into()))
            }
            _ => Ok(Eval {
                value: self.runner.value(ended),
                cut: *ended == Ended::Aborted(AbortKind::Depth),
                span: 0,
            }),
        }
    }

    /// The value of a configuration with a pending step: the best candidate
    /// of a choice, the expectation over a command's outcomes.
    fn expand(
        &mut self,
        pending: Pending<D>,
        steps: usize,
        wrote: bool,
    ) -> Result<Eval, ExactError> {
        let mut out = Eval { value: 0.0, cut: false, span: 0 };
        match pending {
            Pending::Choice { task: _, candidates } => {
                let mut best = f64::NEG_INFINITY;
                for (i, instance) in candidates.into_iter().enumerate() {
                    self.runner.live.script.push(Step::Pick(i));
                    let child = self.eval(wrote);
                    self.runner.live.script.pop();
                    let child = child?;
                    best = best.max(child.value);
                    out.cut |= child.cut;
                    out.span = out.span.max(child.span);
                    if steps == 0 {
                        self.root.push(ExactCandidate { instance, value: child.value });
                    }
                }
                out.value = best;
            }
            Pending::Command { command, branches } => {
                for b in branches {
                    if b.probability == 0.0 {
                        continue;
                    }
                    let after = Arc::new(b.after);
                    let command = command.clone();
                    self.runner.live.script.push(Step::Outcome {
                        command,
                        outcome: b.outcome,
                        after,
                    });
                    let child = self.eval(wrote);
                    self.runner.live.script.pop();
                    let child = child?;
                    out.value += b.probability * child.value;
                    out.cut |= child.cut;
                    out.span = out.span.max(child.span);
                }
            }
        }
        out.span += 1;
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::random::RandomTree;
    use super::{best, first_best, ExactError, ExactSettings};

    #[test]
    fn random_domains_are_small_and_sharing_changes_no_value() {
        let u = RandomTree::utility();
        for seed in 0..6 {
            for d in [RandomTree::generate(seed), RandomTree::shallow(seed)] {
                let decision = d.decision();
                let on = best(&d, &u, &decision, &ExactSettings::default()).expect("small");
                let off = ExactSettings { memo: false, ..ExactSettings::default() };
                let off = best(&d, &u, &decision, &off).expect("small");
                assert_eq!(on.values(), off.values(), "seed {seed}");
                assert!(on.nodes <= off.nodes && off.nodes < 20_000, "seed {seed}: {}", off.nodes);
                assert_eq!(on.candidates.len(), 3);
                let tight = ExactSettings::default().with_max_nodes(10);
                let err = best(&d, &u, &decision, &tight);
                assert!(matches!(err, Err(ExactError::TooLarge { max_nodes: 10 })));
            }
        }
        let zero = ExactSettings { depth: 0, ..ExactSettings::default() };
        let d = RandomTree::shallow(0);
        assert!(matches!(best(&d, &u, &d.decision(), &zero), Err(ExactError::Settings(_))));
    }

    #[test]
    fn the_best_is_the_first_of_values_that_tie() {
        assert_eq!(first_best(&[1.0, 2.0, 2.0 + 1e-12]), 1);
        assert_eq!(first_best(&[3.0, 2.0]), 0);
        assert_eq!(first_best(&[-2.0, -1.0]), 1);
    }
}
