//! The actor: a task queue, one refinement stack per root task, Retry, and
//! the loop that dispatches commands and adopts what the robot reports.

use crate::learn::{CommandEnd, Ending, Learner, ModelUpdate};
use crate::platform::{CommandId, Platform, PlatformError, Status};
use crate::policy::PolicyRef;
use crate::report::{
    CandidateLog, ChoiceBy, CommandLog, DecisionLog, Problem, RootReport, RunReport,
};
pub use opmodel::ActingCost;
use opmodel::{
    describe, AbortKind, CommandRecord, CostRule, Domain, Ended, Entry, Executed, Fail, Instance,
    Live, Outcome, Record, Rng, Runner, Seconds, Utility,
};
use serde::{Deserialize, Serialize};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::mpsc::{self, Receiver, Sender};
use std::sync::Arc;
use thiserror::Error;

mod control;
mod faults;
mod others;
mod queue;
mod retry;

use queue::Inbox;
pub use queue::{SubmitError, TaskQueue};
use retry::{command_kind, Tries};
pub use retry::{Budget, RetryPolicy};

/// How the actor chooses between several applicable instances.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Mode {
    /// Ask UPOM, with these settings (the seed is varied per decision).
    Plan(upom::Settings),
    /// No planning: the first applicable instance (the baseline).
    First,
    /// No planning: a uniformly random applicable instance.
    Random,
    /// No planning: the candidate a learned policy scores highest, from
    /// the domain's features (the policy must be made for its schema).
    Learned(PolicyRef),
}

/// The actor's settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ActorSettings {
    /// How to choose.
    pub mode: Mode,
    /// Seed of the actor's own random choices and of its planner calls.
    pub seed: u64,
    /// Context calls one re-run of a root task may make.
    pub step_budget: u64,
    /// Keep each planner call's input in its decision log (for replaying
    /// real decisions in tests and benchmarks).
    #[serde(default)]
    pub keep_decision_inputs: bool,
    /// Run the planner beside the actor's loop: while it thinks, statuses
    /// and events of the other root tasks are adopted as they come (on a
    /// real robot, where time runs on during planning). Off in simulation,
    /// where planning takes no simulated time and runs stay deterministic.
    #[serde(default)]
    pub plan_beside: bool,
    /// How a command's cost is booked (what the utility's efficiency counts).
    #[serde(default)]
    pub acting_cost: ActingCost,
    /// The cost booked for a failed command instead (the reference books
    /// 20), if set. A command the robot refused did not run and costs
    /// nothing even so (see [`CostRule`] and the actor's `fail_at_once`).
    #[serde(default)]
    pub failure_cost: Option<Seconds>,
    /// How long a command that keeps failing is retried, and the pauses
    /// between tries (see [`RetryPolicy`] for the defaults and why).
    #[serde(default)]
    pub retry: RetryPolicy,
    /// Encode every planner decision with the domain's features into the
    /// report's examples (see [`crate::examples`]); off, nothing is encoded.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub record_examples: bool,
}

impl ActorSettings {
    /// Settings for a mode, seed 0.
    pub fn new(mode: Mode) -> Self {
        ActorSettings {
            mode,
            seed: 0,
            step_budget: 1_000_000,
            keep_decision_inputs: false,
            plan_beside: false,
            acting_cost: ActingCost::Measured,
            failure_cost: None,
            retry: RetryPolicy::default(),
            record_examples: false,
        }
    }

    /// The rule the actor books command costs by; every planner call books
    /// its rollouts by it too.
    pub fn cost_rule(&self) -> CostRule {
        CostRule { acting: self.acting_cost, failure: self.failure_cost }
    }
}

/// Why the actor could not go on.
#[derive(Debug, Error)]
pub enum ActorError {
    /// The platform failed.
    #[error(transparent)]
    Platform(#[from] PlatformError),
    /// The planner settings make no sense.
    #[error("bad planner settings: {0}")]
    Settings(String),
    /// The policy was not made for this domain's features.
    #[error("{0}")]
    Policy(String),
}

enum StackState {
    Runnable,
    /// `on_belief`: a wait the actor ends itself (`Domain::wait_condition`),
    /// never sent to the robot.
    Waiting {
        id: CommandId,
        dispatched: Seconds,
        deadline: Seconds,
        log: usize,
        on_belief: bool,
    },
    /// Sitting out the pause before the next try of a command that keeps
    /// failing (the command is the stack's `held` one).
    Resting {
        until: Seconds,
    },
    Finished,
}

struct Stack<D: Domain> {
    record: Record<D>,
    started: Seconds,
    state: StackState,
    /// Failures so far, for the retry budget.
    tries: Tries,
    /// The command to send once the pause ends.
    held: Option<D::Command>,
    /// The belief's version when the body last stopped: a record that ends
    /// in a decision is valid only on the belief it was made on.
    seen: u64,
}

enum Request<D: Domain> {
    Dispatch(D::Command),
    Decide { task: D::Task, candidates: Vec<Instance<D>> },
}

/// The actor's live driver: past the record, it stops for the outside world.
struct Acting<'x, D: Domain> {
    mode: &'x Mode,
    rng: &'x mut Rng,
    /// The domain's features (for [`Mode::Learned`]) and the stack's root task.
    features: Option<&'x dyn opmodel::features::Features<D>>,
    root: &'x D::Task,
    request: Option<Request<D>>,
    stop_state: Option<D::State>,
    baseline: Vec<Baseline<D>>,
}

/// A choice made without the planner, to be logged.
struct Baseline<D: Domain> {
    task: D::Task,
    candidates: Vec<Instance<D>>,
    pick: usize,
    by: ChoiceBy,
    /// Wall time the choice took (a policy's inference), s.
    secs: f64,
}

impl<D: Domain> Acting<'_, D> {
    /// The policy's pick, or the first when the decision cannot be encoded
    /// or scored (a domain's or model's bug: logged as a fallback).
    fn learned(
        &self,
        policy: &PolicyRef,
        task: &D::Task,
        candidates: &[Instance<D>],
        state: &D::State,
    ) -> (usize, ChoiceBy) {
        let Some(f) = self.features else { return (0, ChoiceBy::Fallback) };
        let schema = policy.0.schema();
        let Ok(e) = opmodel::features::encode(f, schema, self.root, task, candidates, state) else {
            return (0, ChoiceBy::Fallback);
        };
        let mut scratch = Vec::with_capacity(candidates.len());
        match policy.best(&e.context, &e.candidates, &mut scratch) {
            Some(k) => (k, ChoiceBy::Policy),
            None => (0, ChoiceBy::Fallback),
        }
    }
}

impl<D: Domain> Live<D> for Acting<'_, D> {
    fn retries_failures(&self) -> bool {
        true
    }

    fn choose(
        &mut self,
        task: &D::Task,
        candidates: &[Instance<D>],
        state: &D::State,
    ) -> Result<usize, AbortKind> {
        if candidates.len() == 1 {
            return Ok(0);
        }
        let started = std::time::Instant::now();
        let (pick, by) = match self.mode {
            Mode::First => (0, ChoiceBy::First),
            Mode::Random => (self.rng.below(candidates.len()), ChoiceBy::Random),
            Mode::Learned(p) => self.learned(p, task, candidates, state),
            Mode::Plan(_) => {
                self.request =
                    Some(Request::Decide { task: task.clone(), candidates: candidates.to_vec() });
                self.stop_state = Some(state.clone());
                return Err(AbortKind::Stop);
            }
        };
        self.baseline.push(Baseline {
            task: task.clone(),
            candidates: candidates.to_vec(),
            pick,
            by,
            // Only a policy's choice takes time worth booking; the
            // baselines' stays 0 as it always was.
            secs: if by == ChoiceBy::Policy { started.elapsed().as_secs_f64() } else { 0.0 },
        });
        Ok(pick)
    }

    fn command(
        &mut self,
        _domain: &D,
        command: &D::Command,
        state: &mut D::State,
    ) -> Result<Executed, AbortKind> {
        self.request = Some(Request::Dispatch(command.clone()));
        self.stop_state = Some(state.clone());
        Err(AbortKind::Stop)
    }
}

/// Whether `policy` was made for `domain`'s feature schema (domain,
/// version and every column's name), else why not.
fn policy_fits<D: Domain>(domain: &D, policy: &PolicyRef) -> Result<(), ActorError> {
    let want = policy.0.schema();
    let Some(f) = domain.features() else {
        return Err(ActorError::Policy(format!(
            "policy {} is for domain {}, and this domain has no features",
            policy.0.name(),
            want.domain
        )));
    };
    match opmodel::features::mismatch(want, &f.schema()) {
        None => Ok(()),
        Some(why) => Err(ActorError::Policy(format!("policy {}: {why}", policy.0.name()))),
    }
}

/// Where recorded rollouts go as each decision is made (decision index,
/// its rollouts), so that a run's log can be streamed instead of held.
pub type RolloutSink<'d> = Box<dyn FnMut(usize, Vec<upom::RolloutRecord>) + 'd>;

/// The refinement acting engine.
pub struct Actor<'d, D: Domain, P: Platform<D>> {
    domain: &'d D,
    utility: Utility,
    settings: ActorSettings,
    platform: P,
    state: D::State,
    stacks: Vec<Stack<D>>,
    tasks: Receiver<Inbox<D>>,
    queue: Sender<Inbox<D>>,
    /// Root tasks to start at a platform time, in time order (ties in the
    /// order they were submitted).
    arrivals: Vec<(Seconds, D::Task)>,
    rng: Rng,
    next_id: u64,
    report: RunReport<D>,
    sink: Option<RolloutSink<'d>>,
    /// The domain's feature schema, asked once, when examples are recorded.
    schema: Option<opmodel::FeatureSchema>,
    paused: bool,
    /// The robot link was lost while the planner thought beside the loop:
    /// the run ends once the decision is booked.
    lost: Option<PlatformError>,
    /// The tasks met so far, by class (checked in debug builds).
    classes: opmodel::testkit::TaskClasses<D>,
    /// The belief's version: counts every change from outside a body (an
    /// observation adopted) and every stop of a body that may have written.
    belief: u64,
    /// What learns the planner's model from ended commands, if anything.
    learner: Option<Box<dyn Learner<D> + 'd>>,
}

impl<'d, D: Domain, P: Platform<D>> Actor<'d, D, P> {
    /// An actor for `domain` on `platform`, believing `state`.
    pub fn new(
        domain: &'d D,
        utility: Utility,
        settings: ActorSettings,
        platform: P,
        state: D::State,
    ) -> Result<Self, ActorError> {
        if let Mode::Plan(s) = &settings.mode {
            if let Some(problem) = s.problem() {
                return Err(ActorError::Settings(problem));
            }
        }
        if let Mode::Learned(p) = &settings.mode {
            policy_fits(domain, p)?;
        }
        if let Some(problem) = settings.cost_rule().problem() {
            return Err(ActorError::Settings(problem));
        }
        if let Some(problem) = settings.retry.problem() {
            return Err(ActorError::Settings(problem));
        }
        let (queue, tasks) = mpsc::channel();
        let rng = Rng::stream(settings.seed, 0xAC70);
        let schema =
            if settings.record_examples { domain.features().map(|f| f.schema()) } else { None };
        Ok(Actor {
            domain,
            utility,
            settings,
            platform,
            state,
            stacks: Vec::new(),
            tasks,
            queue,
            arrivals: Vec::new(),
            rng,
            next_id: 0,
            report: RunReport::default(),
            sink: None,
            schema,
            paused: false,
            lost: None,
            classes: opmodel::testkit::TaskClasses::new(),
            belief: 0,
            learner: None,
        })
    }

    /// Show every ended command to `learner`, and plan with the model it
    /// gives (see [`crate::learn`]); what it changes is logged in the
    /// report's `updates`.
    pub fn with_learner(mut self, learner: Box<dyn Learner<D> + 'd>) -> Self {
        self.learner = Some(learner);
        self
    }

    /// Hand each decision's recorded rollouts to `sink` instead of keeping
    /// them in the report (whose decisions then count them in `recorded`).
    pub fn with_rollout_sink(mut self, sink: RolloutSink<'d>) -> Self {
        self.sink = Some(sink);
        self
    }

    /// What the actor believes now.
    pub fn state(&self) -> &D::State {
        &self.state
    }

    /// The platform.
    pub fn platform(&self) -> &P {
        &self.platform
    }

    /// The platform, mutably.
    pub fn platform_mut(&mut self) -> &mut P {
        &mut self.platform
    }

    /// The record of root task `root` so far (its commands with the states
    /// after them), while it runs and after; `None` if there is no such root.
    pub fn record(&self, root: usize) -> Option<&opmodel::Record<D>> {
        self.stacks.get(root).map(|s| &s.record)
    }

    /// The refinement stack of root task `root` now (outermost first; empty
    /// once it has ended or if there is no such root).
    pub fn stack(&self, root: usize) -> Vec<D::Task> {
        match self.stacks.get(root) {
            Some(s) if !matches!(s.state, StackState::Finished) => opmodel::open_tasks(&s.record),
            _ => Vec::new(),
        }
    }

    /// What root task `root` has earned so far under the actor's utility.
    pub fn utility_so_far(&self, root: usize) -> f64 {
        let Some(s) = self.stacks.get(root) else { return 0.0 };
        let mut earned = opmodel::Earned::default();
        for c in s.record.commands() {
            self.utility.book(&mut earned, c.cost, c.reward, c.ended());
        }
        self.utility.value(&earned, true)
    }

    /// What has been recorded so far.
    pub fn report(&self) -> &RunReport<D> {
        &self.report
    }

    /// Stop and hand over the record of the run.
    pub fn into_report(self) -> RunReport<D> {
        self.report
    }

    /// Stop and hand over the record of the run and the platform.
    pub fn into_parts(self) -> (RunReport<D>, P) {
        (self.report, self.platform)
    }

    /// Run until every root task has ended and the queue is empty.
    pub fn run_until_idle(&mut self) -> Result<&RunReport<D>, ActorError> {
        while self.step()? {}
        Ok(&self.report)
    }

    /// One round: take queued tasks, advance every runnable stack, then wait
    /// for one status (or timeout; without any finite deadline, for as long
    /// as it takes). Returns false when nothing is runnable or waiting.
    ///
    /// A lost robot link ends every open root task (failed, with a
    /// [`Problem::Disconnected`]) and is returned as the error.
    pub fn step(&mut self) -> Result<bool, ActorError> {
        self.step_until(Seconds::NEVER)
    }

    /// One round like [`Actor::step`], waiting for a status no later than
    /// `until` (platform time), so that a caller can interleave its own work
    /// (new goals, cancellations) with acting.
    pub fn step_until(&mut self, until: Seconds) -> Result<bool, ActorError> {
        match self.round(until) {
            Err(e) => {
                self.abandon(&e);
                Err(ActorError::Platform(e))
            }
            Ok(more) => Ok(more),
        }
    }

    fn round(&mut self, until: Seconds) -> Result<bool, PlatformError> {
        self.serve_queue();
        self.start_arrivals();
        self.end_waits();
        self.end_rests()?;
        let finished = |stacks: &[Stack<D>]| {
            stacks.iter().filter(|s| matches!(s.state, StackState::Finished)).count()
        };
        let before = finished(&self.stacks);
        // A body may make another root's wait hold: that wait ends when the
        // body wrote, and its root goes on in this round, at this time.
        let mut advanced = true;
        while advanced && !self.paused {
            advanced = false;
            for i in 0..self.stacks.len() {
                let runnable = matches!(self.stacks[i].state, StackState::Runnable);
                if !self.paused && runnable && !self.held(i) {
                    self.advance(i)?;
                    self.end_waits();
                    advanced = true;
                }
            }
        }
        // A root task ended: let a caller with a finite `until` see it now
        // rather than after the wait.
        if until != Seconds::NEVER && finished(&self.stacks) > before {
            return Ok(true);
        }
        let mut waiting = false;
        let mut deadline = Seconds::NEVER;
        for s in &self.stacks {
            match s.state {
                StackState::Waiting { deadline: d, .. } => {
                    waiting = true;
                    deadline = deadline.min(d);
                }
                // A pause between tries ends like a command's deadline
                // (while the actor is paused, it does not end).
                StackState::Resting { until } if !self.paused => {
                    waiting = true;
                    deadline = deadline.min(until);
                }
                _ => {}
            }
        }
        // An arrival to come is waited for like a command's answer.
        if let Some(&(at, _)) = self.arrivals.first() {
            waiting = true;
            deadline = deadline.min(at);
        }
        let runnable = self.stacks.iter().any(|s| matches!(s.state, StackState::Runnable));
        let can_advance = runnable && !self.paused;
        // Nothing to wait for: go on at once, or report idle (a caller with
        // a finite `until` waits for outside work on the platform instead).
        if !waiting && (can_advance || until == Seconds::NEVER) {
            return Ok(can_advance);
        }
        let limit = deadline.min(until);
        match self.platform.wait(limit) {
            Err(e @ PlatformError::Disconnected(_)) => return Err(e),
            status => self.take(status, limit),
        }
        let open = self.stacks.iter().any(|s| !matches!(s.state, StackState::Finished));
        Ok(open || !self.arrivals.is_empty())
    }

    /// Adopt what one wait for `limit` brought.
    fn take(&mut self, status: Result<Option<Status<D>>, PlatformError>, limit: Seconds) {
        match status {
            Ok(Some(Status::Done { id, ok, observations })) => {
                self.completed(id, ok, &observations)
            }
            Ok(Some(Status::Failed { id, why, observations })) => {
                self.failed_because(id, why);
                self.completed(id, false, &observations)
            }
            Ok(Some(Status::Observed { observations })) => self.adopt(&observations),
            Ok(Some(Status::Event { event, observations })) => {
                self.adopt(&observations);
                self.start_root(event, true);
            }
            // Only the commands past their deadline time out: a wait may end
            // early (woken, or bounded by the caller's `until`).
            Ok(None) if limit.0.is_finite() => self.time_out(),
            // Waited without a deadline and the platform says nothing can come.
            Ok(None) => self.stalled(),
            Err(PlatformError::Refused { id, why }) => self.refused_late(CommandId(id), why),
            Err(PlatformError::Disconnected(why)) => {
                self.report.problems.push(Problem::Disconnected { message: why })
            }
        }
    }

    fn start_root(&mut self, task: D::Task, event: bool) {
        let now = self.platform.now();
        let record = Record::new(task, self.state.clone());
        self.report.roots.push(RootReport {
            record: record.clone(),
            started: now,
            ended: None,
            outcome: None,
            event,
            utility: 0.0,
            reward: 0.0,
        });
        self.stacks.push(Stack {
            record,
            started: now,
            state: StackState::Runnable,
            tries: Tries::default(),
            held: None,
            seen: self.belief,
        });
    }

    fn adopt(&mut self, observations: &[D::Observation]) {
        for o in observations {
            let (domain, state) = (self.domain, &mut self.state);
            // What a robot reports is input too: checked before it can
            // reach the belief (and through it every body).
            match catch_unwind(AssertUnwindSafe(|| domain.check_observation(o))) {
                Ok(Ok(())) => {}
                Ok(Err(invalid)) => {
                    self.report.problems.push(Problem::InvalidObservation {
                        observation: format!("{o:?}"),
                        why: invalid.to_string(),
                    });
                    continue;
                }
                Err(_) => {
                    self.report
                        .problems
                        .push(Problem::ObservePanic { observation: format!("{o:?}") });
                    continue;
                }
            }
            self.belief += 1;
            if catch_unwind(AssertUnwindSafe(|| domain.observe(state, o))).is_err() {
                self.report.problems.push(Problem::ObservePanic { observation: format!("{o:?}") });
            }
        }
    }

    fn completed(&mut self, id: CommandId, ok: bool, observations: &[D::Observation]) {
        let Some(i) = self
            .stacks
            .iter()
            .position(|s| matches!(s.state, StackState::Waiting { id: w, .. } if w == id))
        else {
            self.report.problems.push(Problem::UnknownStatus { id: id.0 });
            self.adopt(observations);
            return;
        };
        self.adopt(observations);
        self.resume(i, ok, false, true);
    }

    fn time_out(&mut self) {
        let now = self.platform.now();
        for i in 0..self.stacks.len() {
            if let StackState::Waiting { id, deadline, on_belief, .. } = self.stacks[i].state {
                if deadline.0 <= now.0 {
                    if !on_belief {
                        self.platform.cancel(id);
                    }
                    self.timed_out(i);
                    self.resume(i, false, true, true);
                }
            }
        }
    }

    /// Whether `command` waits on the belief, and if so whether its
    /// condition holds now (a panic in the domain's check: no wait).
    fn holds(&self, command: &D::Command) -> Option<bool> {
        let (domain, state) = (self.domain, &self.state);
        catch_unwind(AssertUnwindSafe(|| domain.wait_condition(command, state))).ok().flatten()
    }

    /// Whether stack `i` waits on the belief and its condition holds now.
    fn holds_for(&self, i: usize) -> bool {
        let StackState::Waiting { log, on_belief: true, .. } = self.stacks[i].state else {
            return false;
        };
        self.holds(&self.report.commands[log].command) == Some(true)
    }

    /// End every wait on the belief whose condition holds now.
    fn end_waits(&mut self) {
        for i in 0..self.stacks.len() {
            if self.holds_for(i) {
                self.resume(i, true, false, true);
            }
        }
    }

    /// Book the end of stack `i`'s command and make it runnable again; a
    /// command that did not `run` (refused, or without a valid timeout)
    /// costs nothing.
    fn resume(&mut self, i: usize, ok: bool, timed_out: bool, ran: bool) {
        let now = self.platform.now();
        let StackState::Waiting { dispatched, log, .. } = self.stacks[i].state else { return };
        self.learn(i, log, ok, timed_out, ran, now - dispatched);
        let stack = &mut self.stacks[i];
        let command = self.report.commands[log].command.clone();
        let domain = self.domain;
        let state = &self.state;
        let reward =
            catch_unwind(AssertUnwindSafe(|| domain.reward(&command, ok, state))).unwrap_or(0.0);
        let cost = if ran {
            self.settings.cost_rule().book(domain, &command, ok, now - dispatched)
        } else {
            Seconds::ZERO
        };
        stack.record.entries.push(Entry::Command(CommandRecord {
            command,
            ok,
            cost,
            reward,
            time_after: now - stack.started,
            ended_at: None,
            state_after: Arc::new(self.state.clone()),
        }));
        stack.state = StackState::Runnable;
        let done = &self.report.commands[log].command;
        stack.tries.book(&command_kind(done), format!("{done:?}"), ok);
        let c = &mut self.report.commands[log];
        c.ended = Some(now);
        c.ok = Some(ok);
        c.timed_out = timed_out;
    }

    /// Show the learner, if any, stack `i`'s command that just ended
    /// (report command `log`), before it is booked: the root's last state
    /// is still the one the command went out from.
    fn learn(&mut self, i: usize, log: usize, ok: bool, timed_out: bool, ran: bool, took: Seconds) {
        let Some(learner) = self.learner.as_mut() else { return };
        let record = &self.stacks[i].record;
        let before = record
            .entries
            .iter()
            .rev()
            .find_map(|e| match e {
                Entry::Command(c) => Some(&*c.state_after),
                _ => None,
            })
            .unwrap_or(&*record.start);
        let ending = match (ok, timed_out, ran) {
            (true, ..) => Ending::Ok,
            (false, true, _) => Ending::TimedOut,
            (false, false, false) => Ending::Refused,
            (false, false, true) => Ending::Failed,
        };
        let at = self.platform.now();
        let end = CommandEnd {
            root: i,
            index: log,
            command: &self.report.commands[log].command,
            ending,
            seconds: took.0,
            at,
            before,
            after: &self.state,
        };
        // A learner is domain code: its errors and panics are reported, not
        // fatal (the planner keeps the model it had).
        match catch_unwind(AssertUnwindSafe(|| learner.ended(&end))) {
            Ok(Ok(values)) if values.is_empty() => {}
            Ok(Ok(values)) => {
                self.report.updates.push(ModelUpdate { root: i, command: log, at, values })
            }
            Ok(Err(why)) => self
                .report
                .problems
                .push(Problem::Planner { root: i, message: format!("the model's learner: {why}") }),
            Err(p) => self.report.problems.push(Problem::Panic {
                root: i,
                method: "the model's learner".into(),
                message: faults::panic_message(&*p),
            }),
        }
    }

    /// Re-run stack `i`'s root task up to its next command or decision.
    fn advance(&mut self, i: usize) -> Result<(), PlatformError> {
        loop {
            self.drop_stale_decision(i);
            self.resumes_now(i);
            let now = self.platform.now();
            let (ended, tail, stop_state, request, baseline, panics, divergence, end_state) = {
                let stack = &self.stacks[i];
                let acting = Acting {
                    mode: &self.settings.mode,
                    rng: &mut self.rng,
                    features: self.domain.features(),
                    root: &stack.record.root,
                    request: None,
                    stop_state: None,
                    baseline: Vec::new(),
                };
                let mut runner = Runner::new(
                    self.domain,
                    &self.utility,
                    &stack.record,
                    &self.state,
                    now - stack.started,
                    acting,
                )
                .recording(true)
                .step_budget(self.settings.step_budget);
                let ended = runner.run();
                let end_state = matches!(ended, Ended::Done(_)).then(|| runner.state().clone());
                (
                    ended,
                    runner.take_tail(),
                    runner.live.stop_state.take(),
                    runner.live.request.take(),
                    std::mem::take(&mut runner.live.baseline),
                    runner.panics().to_vec(),
                    runner.divergence().cloned(),
                    end_state,
                )
            };
            for p in panics {
                self.report.problems.push(Problem::Panic {
                    root: i,
                    method: p.method,
                    message: p.message,
                });
            }
            for b in baseline {
                self.log_decision(i, b.task, &b.candidates, None, b.pick, b.by, now);
                if let Some(d) = self.report.decisions.last_mut() {
                    d.planning_s = b.secs;
                }
            }
            if cfg!(debug_assertions) {
                self.check_task_classes(i, &tail);
            }
            self.stacks[i].record.entries.extend(tail);
            if let Some(s) = stop_state.or(end_state) {
                self.state = s;
                self.belief += 1;
            }
            self.stacks[i].seen = self.belief;
            match (ended, request) {
                (Ended::Aborted(AbortKind::Stop), Some(Request::Dispatch(command))) => {
                    if !self.may_send(i, &command, now) {
                        return Ok(());
                    }
                    if self.dispatch(i, command, now)? {
                        return Ok(());
                    }
                    // It failed at once: the body goes on from that failure.
                }
                (Ended::Aborted(AbortKind::Stop), Some(Request::Decide { task, candidates })) => {
                    self.decide(i, task, candidates, now);
                    if let Some(e) = self.lost.take() {
                        return Err(e);
                    }
                    // Cancelled (or paused) while the planner thought beside the loop.
                    if !matches!(self.stacks[i].state, StackState::Runnable) || self.paused {
                        return Ok(());
                    }
                }
                (Ended::Done(outcome), _) => {
                    self.finish(i, outcome, now);
                    return Ok(());
                }
                (Ended::Aborted(kind), _) => {
                    match (kind, divergence) {
                        (AbortKind::Diverged, Some(d)) => self
                            .report
                            .problems
                            .push(Problem::Divergence { root: i, message: d.to_string() }),
                        (AbortKind::Steps, _) => {
                            self.report.problems.push(Problem::StepBudget { root: i })
                        }
                        _ => {}
                    }
                    self.finish(i, Err(Fail::because("the actor stopped this root task")), now);
                    return Ok(());
                }
            }
        }
    }

    /// The body of stack `i` resumes now: what it reads at this point of its
    /// record is the state and time of now, not of when its last event was
    /// booked (other stacks may have run in between, or the actor was
    /// paused). The command's end stays where its reward is booked.
    fn resumes_now(&mut self, i: usize) {
        let now = self.platform.now();
        let stack = &mut self.stacks[i];
        match stack.record.entries.last_mut() {
            None => stack.record.start = Arc::new(self.state.clone()),
            Some(Entry::Command(c)) => {
                c.state_after = Arc::new(self.state.clone());
                let resumed = now - stack.started;
                if resumed != c.time_after {
                    c.ended_at.get_or_insert(c.time_after);
                    c.time_after = resumed;
                }
            }
            Some(_) => {}
        }
    }

    /// Send stack `i`'s command to the robot; whether the stack now waits
    /// for it (false: it failed at once, refused or without a valid timeout).
    pub(super) fn dispatch(
        &mut self,
        i: usize,
        command: D::Command,
        now: Seconds,
    ) -> Result<bool, PlatformError> {
        self.next_id += 1;
        let id = CommandId(self.next_id);
        let on_belief = self.holds(&command).is_some();
        let (deadline, refused) = match self.timeout_of(i, &command) {
            Err(why) => (now, Some(why)),
            Ok(timeout) if on_belief => (now + timeout, None),
            Ok(timeout) => match self.platform.dispatch(id, &command) {
                Ok(()) => (now + timeout, None),
                Err(PlatformError::Refused { why, .. }) => {
                    self.report.problems.push(Problem::Refused {
                        root: i,
                        command: format!("{command:?}"),
                        why: why.clone(),
                    });
                    (now, Some(why))
                }
                Err(e) => return Err(e),
            },
        };
        self.report.commands.push(CommandLog {
            id,
            root: i,
            command,
            dispatched: now,
            ended: None,
            ok: None,
            timed_out: false,
            refused: None,
        });
        let log = self.report.commands.len() - 1;
        self.stacks[i].state =
            StackState::Waiting { id, dispatched: now, deadline, log, on_belief };
        match refused {
            // A wait whose condition holds already ends at once.
            None if on_belief && self.holds_for(i) => {
                self.resume(i, true, false, true);
                Ok(false)
            }
            None => Ok(true),
            Some(why) => {
                self.fail_at_once(i, why);
                Ok(false)
            }
        }
    }

    /// Ask the planner for the choice at stack `i`'s frontier and record it.
    fn decide(&mut self, i: usize, task: D::Task, candidates: Vec<Instance<D>>, now: Seconds) {
        let Mode::Plan(settings) = &self.settings.mode else { return };
        let others = match settings.shared_roots {
            upom::SharedRoots::Off => Vec::new(),
            upom::SharedRoots::Open => self.others_of(i, now, false),
            upom::SharedRoots::Scheduled => self.others_of(i, now, true),
        };
        let stack = &self.stacks[i];
        let decision = upom::Decision {
            record: stack.record.clone(),
            state: self.state.clone(),
            time: now - stack.started,
            others,
        };
        let mut settings = settings.clone();
        // The rollouts book what the actor will book.
        settings.cost = self.settings.cost_rule();
        settings.seed =
            Rng::stream(self.settings.seed, self.report.decisions.len() as u64 + 1).next_u64();
        // The learner's model, if it has one (see `crate::learn`).
        let model = self.learner.as_mut().and_then(|l| l.model());
        let planned = if self.settings.plan_beside {
            self.plan_beside(model.as_deref(), &decision, &settings)
        } else {
            let domain = model.as_deref().unwrap_or(self.domain);
            upom::plan(domain, &self.utility, &decision, &settings)
        };
        // Cancelled while the planner thought beside the loop: its answer
        // has no root left to act on.
        if matches!(self.stacks[i].state, StackState::Finished) {
            return;
        }
        match planned {
            Ok(answer) => {
                let stats: Vec<_> = answer.candidates.iter().map(|c| (c.q, c.visits)).collect();
                let by = match (answer.found_utility, answer.tied) {
                    (false, _) => ChoiceBy::Fallback,
                    (true, true) => ChoiceBy::Tie,
                    (true, false) => ChoiceBy::Planner,
                };
                for p in &answer.panics {
                    self.report.problems.push(Problem::Panic {
                        root: i,
                        method: p.method.clone(),
                        message: p.message.clone(),
                    });
                }
                self.stacks[i].record.entries.push(Entry::Choose(answer.chosen.clone()));
                self.record_example(i, &task, &candidates, &decision.state);
                self.log_decision(i, task, &candidates, Some(&stats), answer.chosen_index, by, now);
                let index = self.report.decisions.len() - 1;
                let d = self.report.decisions.last_mut().expect("log_decision just pushed one");
                d.rollouts = answer.rollouts;
                d.planning_s = answer.wall_s;
                d.recorded = answer.records.len() as u32;
                match &mut self.sink {
                    Some(sink) => sink(index, answer.records),
                    None => d.rollout_records = answer.records,
                }
                if self.settings.keep_decision_inputs {
                    d.input = Some(decision);
                }
            }
            Err(e) => {
                // The planner cannot answer (e.g. replay diverged): say so,
                // and act on the first untried instance as the reference does.
                self.report.problems.push(Problem::Planner { root: i, message: e.to_string() });
                self.stacks[i].record.entries.push(Entry::Choose(candidates[0].clone()));
                self.record_example(i, &task, &candidates, &decision.state);
                self.log_decision(i, task, &candidates, None, 0, ChoiceBy::Fallback, now);
            }
        }
    }

    /// Encode the planner decision about to be logged, if examples are
    /// recorded (the schema is there only then).
    fn record_example(
        &mut self,
        i: usize,
        task: &D::Task,
        candidates: &[Instance<D>],
        state: &D::State,
    ) {
        let Some(schema) = &self.schema else { return };
        let at = (self.report.decisions.len(), i);
        let root = &self.stacks[i].record.root;
        if let Some(e) = crate::examples::Example::encoded(
            self.domain,
            schema,
            at,
            root,
            task,
            candidates,
            state,
        ) {
            self.report.examples.push(e);
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn log_decision(
        &mut self,
        root: usize,
        task: D::Task,
        cands: &[Instance<D>],
        stats: Option<&[(f64, u32)]>,
        chosen: usize,
        by: ChoiceBy,
        at: Seconds,
    ) {
        let candidates = cands
            .iter()
            .enumerate()
            .map(|(k, c)| {
                let (q, visits) = stats.map_or((0.0, 0), |s| s[k]);
                CandidateLog { instance: describe(self.domain, c), q, visits }
            })
            .collect();
        self.report.decisions.push(DecisionLog {
            root,
            task,
            at,
            candidates,
            chosen,
            by,
            rollouts: 0,
            planning_s: 0.0,
            rollout_records: Vec::new(),
            recorded: 0,
            input: None,
        });
    }

    /// Check the tasks stack `i` just met (its root on its first run, then
    /// the sub-tasks its bodies asked for) against the others of their
    /// class: a wrong [`Domain::task_class`] makes the planner and the
    /// actor enumerate the wrong methods, silently. Reported once per class.
    fn check_task_classes(&mut self, i: usize, tail: &[Entry<D>]) {
        let (domain, classes) = (self.domain, &mut self.classes);
        for e in tail {
            let Entry::Task(task) = e else { continue };
            // A panicking task_class was reported by the runner's enumeration.
            let checked = catch_unwind(AssertUnwindSafe(|| classes.check(domain, task)));
            if let Ok(Err(opmodel::testkit::ContractBreak::TaskClass {
                method,
                class,
                refines,
                not,
            })) = checked
            {
                self.report.problems.push(Problem::TaskClass {
                    root: i,
                    task: format!("{task:?}"),
                    class,
                    method,
                    refines,
                    not,
                });
            }
        }
    }

    fn finish(&mut self, i: usize, outcome: Outcome, now: Seconds) {
        let stack = &mut self.stacks[i];
        stack.state = StackState::Finished;
        let mut earned = opmodel::Earned::default();
        for c in stack.record.commands() {
            self.utility.book(&mut earned, c.cost, c.reward, c.ended());
        }
        let root = &mut self.report.roots[i];
        root.utility = self.utility.value(&earned, outcome.is_ok());
        root.reward = earned.raw;
        root.outcome = Some(outcome);
        root.ended = Some(now);
        root.record = stack.record.clone();
    }
}
