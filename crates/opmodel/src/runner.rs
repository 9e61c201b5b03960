//! The interpreter of bodies: it runs a root task, replaying its [`Record`]
//! up to the record's end (the frontier), then hands every new event to a
//! [`Live`] driver: the planner's sampler or the actor's dispatcher. The same
//! code thus scores a candidate on the rest of the whole root task and
//! executes it for real.

use crate::attempts::{Attempts, FrameMark, NO_INDEX};
use crate::context::{Context, Fail, Outcome};
use crate::domain::{Domain, Instance, MethodId};
use crate::enumerate::Enumerator;
pub use crate::live::{AbortKind, Divergence, DomainPanic, Ended, Executed, Live};
use crate::record::{CommandRecord, Entry, Record};
use crate::time::Seconds;
use crate::utility::{Earned, Utility};
use std::any::Any;
use std::cell::Cell;
use std::panic::{catch_unwind, resume_unwind, AssertUnwindSafe};
use std::sync::Arc;

/// The unwinding payload that stops a body which keeps calling its context
/// after its step budget is gone.
struct BudgetSpent;

/// How many more context calls a body may make after it was told to abort.
const CALLS_AFTER_ABORT: u64 = 1_000;

struct Frame<D: Domain> {
    task: D::Task,
    method: Option<MethodId>,
    attempts: FrameMark,
    last: Option<usize>,
}

/// Runs one root task against its record and a live driver.
pub struct Runner<'a, D: Domain, L: Live<D>> {
    domain: &'a D,
    utility: &'a Utility,
    record: &'a Record<D>,
    current: &'a D::State,
    now: Seconds,
    /// The live driver.
    pub live: L,
    record_tail: bool,
    step_budget: u64,

    pos: usize,
    live_mode: bool,
    state: D::State,
    snapshot: Option<&'a D::State>,
    time: Seconds,
    earned: Earned,
    abort: Option<AbortKind>,
    divergence: Option<Divergence>,
    /// The method of the last attempt that ended in this run (named by a
    /// divergence as the body that ran before it).
    last_ended: Option<MethodId>,
    cut: f64,
    steps: Cell<u64>,
    budget: Cell<u64>,
    frames: Vec<Frame<D>>,
    attempts: Attempts<D>,
    cands: Vec<Instance<D>>,
    enumerator: Enumerator<D>,
    tail: Vec<Entry<D>>,
    panics: Vec<DomainPanic>,
    /// By record position: its completed sub-tasks (see `runner_skip.rs`).
    spans: Vec<skip::Span>,
    /// Direct writes of the state so far (`state_mut`), to tell spans that
    /// made one.
    mutations: u64,
}

impl<'a, D: Domain, L: Live<D>> Runner<'a, D, L> {
    /// A runner for `record`'s root task. Past the record, the state is
    /// `current` and the time (since the root started) is `now`.
    pub fn new(
        domain: &'a D,
        utility: &'a Utility,
        record: &'a Record<D>,
        current: &'a D::State,
        now: Seconds,
        live: L,
    ) -> Self {
        Runner {
            domain,
            utility,
            record,
            current,
            now,
            live,
            record_tail: false,
            step_budget: 100_000,
            pos: 0,
            live_mode: false,
            state: current.clone(),
            snapshot: None,
            time: Seconds::ZERO,
            earned: Earned::default(),
            abort: None,
            divergence: None,
            last_ended: None,
            cut: 0.0,
            steps: Cell::new(0),
            budget: Cell::new(0),
            frames: Vec::new(),
            attempts: Attempts::new(),
            cands: Vec::new(),
            enumerator: Enumerator::new(),
            tail: Vec::new(),
            panics: Vec::new(),
            spans: Vec::new(),
            mutations: 0,
        }
    }

    /// Write the events past the frontier as record entries (see [`Runner::take_tail`]).
    pub fn recording(mut self, on: bool) -> Self {
        self.record_tail = on;
        self
    }

    /// How many context calls one run may make before it is stopped.
    pub fn step_budget(mut self, steps: u64) -> Self {
        self.step_budget = steps.max(1);
        self
    }

    /// Run the root task once, from the start of its record.
    pub fn run(&mut self) -> Ended {
        self.reset();
        let root = self.record.root.clone();
        let result = match catch_unwind(AssertUnwindSafe(|| self.task_impl(root))) {
            Ok(r) => r,
            Err(payload) => self.caught(payload, "<root>".to_string()),
        };
        if self.abort.is_none() && !self.live_mode {
            // The body finished while record entries were left over.
            let _ = self.diverge("finish the root task".to_string());
        }
        match self.abort {
            Some(kind) => Ended::Aborted(kind),
            None => Ended::Done(result),
        }
    }

    /// The utility of the last run, as the planner scores a rollout.
    pub fn value(&self, ended: &Ended) -> f64 {
        let u = self.utility;
        match ended {
            Ended::Done(r) => u.value(&self.earned, r.is_ok()),
            Ended::Aborted(AbortKind::Depth) => u.value_with_heuristic(&self.earned, self.cut),
            Ended::Aborted(AbortKind::TimeLimit) => u.value(&self.earned, true),
            Ended::Aborted(AbortKind::Steps) => u.value(&self.earned, false),
            Ended::Aborted(AbortKind::Stop | AbortKind::Diverged) => 0.0,
        }
    }

    /// What the last run earned.
    pub fn earned(&self) -> Earned {
        self.earned
    }

    /// The state where the last run stopped.
    pub fn state(&self) -> &D::State {
        self.snapshot.unwrap_or(&self.state)
    }

    /// Time since the root started, where the last run stopped.
    pub fn time(&self) -> Seconds {
        self.time
    }

    /// Whether the last run got past the record.
    pub fn reached_frontier(&self) -> bool {
        self.live_mode
    }

    /// The divergence that aborted the last run, if any.
    pub fn divergence(&self) -> Option<&Divergence> {
        self.divergence.as_ref()
    }

    /// Panics caught in domain code, over all runs so far.
    pub fn panics(&self) -> &[DomainPanic] {
        &self.panics
    }

    /// Forget the panics caught so far.
    pub fn clear_panics(&mut self) {
        self.panics.clear();
    }

    /// The entries written past the frontier (when recording).
    pub fn take_tail(&mut self) -> Vec<Entry<D>> {
        std::mem::take(&mut self.tail)
    }

    /// The task whose method is running innermost, if any.
    pub fn innermost_task(&self) -> Option<&D::Task> {
        self.frames.last().map(|f| &f.task)
    }

    /// The name of the method running innermost, if one is.
    pub fn innermost_method(&self) -> Option<String> {
        let id = self.frames.last().and_then(|f| f.method)?;
        Some(self.method_name(Some(id)))
    }

    fn reset(&mut self) {
        self.pos = 0;
        self.live_mode = false;
        self.snapshot = Some(&self.record.start);
        self.time = Seconds::ZERO;
        self.earned = Earned::default();
        self.abort = None;
        self.divergence = None;
        self.last_ended = None;
        self.cut = 0.0;
        self.steps.set(0);
        self.budget.set(self.step_budget);
        self.frames.clear();
        self.attempts.clear();
        self.cands.clear();
        self.tail.clear();
        if self.record.entries.is_empty() {
            self.go_live();
        }
    }

    fn go_live(&mut self) {
        self.live_mode = true;
        self.snapshot = Some(self.current);
        self.time = self.now;
    }

    fn consume(&mut self) {
        self.pos += 1;
        if self.pos == self.record.entries.len() {
            self.go_live();
        }
    }

    fn peek(&self) -> Option<&'a Entry<D>> {
        if self.live_mode {
            None
        } else {
            self.record.entries.get(self.pos)
        }
    }

    fn materialize(&mut self) {
        if let Some(s) = self.snapshot.take() {
            self.state.clone_from(s);
        }
    }

    fn tick(&self) {
        let s = self.steps.get() + 1;
        self.steps.set(s);
        if s > self.budget.get() {
            resume_unwind(Box::new(BudgetSpent));
        }
    }

    fn method_name(&self, id: Option<MethodId>) -> String {
        match id.and_then(|id| self.domain.method(id)) {
            Some(m) => m.name().to_string(),
            None => "<root>".to_string(),
        }
    }

    fn set_abort(&mut self, kind: AbortKind) -> Fail {
        if self.abort.is_none() {
            self.abort = Some(kind);
            self.budget.set(self.steps.get() + CALLS_AFTER_ABORT);
            if kind == AbortKind::Depth {
                self.cut = self.heuristic_here();
            }
        }
        Fail::Aborted
    }

    fn heuristic_here(&mut self) -> f64 {
        let Some(task) = self.frames.last().map(|f| &f.task) else { return 0.0 };
        let state = self.snapshot.unwrap_or(&self.state);
        let domain = self.domain;
        let root = &self.record.root;
        match catch_unwind(AssertUnwindSafe(|| domain.heuristic(root, task, state))) {
            Ok(h) => h,
            Err(p) => {
                let name = format!("heuristic({task:?})");
                let _ = self.caught(p, name);
                0.0
            }
        }
    }

    fn diverge(&mut self, got: String) -> Fail {
        let expected = match self.record.entries.get(self.pos) {
            Some(e) => format!("{e:?}"),
            None => "the end of the record".to_string(),
        };
        let method = self.method_name(self.frames.last().and_then(|f| f.method));
        // Before the diverging body: the last attempt that ended, or else
        // the body that called it (the innermost frame below it with a method).
        let caller = self.frames.iter().rev().skip(1).find_map(|f| f.method);
        let previous = self.last_ended.or(caller).map(|id| self.method_name(Some(id)));
        self.divergence = Some(Divergence { method, entry: self.pos, expected, got, previous });
        self.set_abort(AbortKind::Diverged)
    }

    /// Handle an unwinding payload caught from domain code.
    fn caught(&mut self, payload: Box<dyn Any + Send>, method: String) -> Outcome {
        if payload.downcast_ref::<BudgetSpent>().is_some() {
            return Err(self.set_abort(AbortKind::Steps));
        }
        let message = if let Some(s) = payload.downcast_ref::<&str>() {
            (*s).to_string()
        } else if let Some(s) = payload.downcast_ref::<String>() {
            s.clone()
        } else {
            "panic with a non-text payload".to_string()
        };
        // A panic inside the replayed prefix was reported when it first happened.
        if self.live_mode {
            self.panics.push(DomainPanic { method, message });
        }
        Err(Fail::Panicked)
    }

    fn task_impl(&mut self, task: D::Task) -> Outcome {
        self.tick();
        if self.abort.is_some() {
            return Err(Fail::Aborted);
        }
        let mut measure = None;
        match self.peek() {
            Some(Entry::Task(t)) if *t == task => {
                let at = self.pos;
                self.consume();
                match self.skip_or_measure(at) {
                    Ok(()) => return Ok(()),
                    Err(m) => measure = Some(m),
                }
            }
            Some(_) => return Err(self.diverge(format!("task {task:?}"))),
            None => {
                if self.record_tail {
                    self.tail.push(Entry::Task(task.clone()));
                }
            }
        }
        let attempts = self.attempts.open();
        self.frames.push(Frame { task, method: None, attempts, last: None });
        let result = self.refine();
        if let Some(f) = self.frames.pop() {
            self.attempts.close(&f.attempts);
        }
        if let Some(m) = measure {
            self.measured(m, result.is_ok());
        }
        result
    }

    /// The attempts loop of the innermost frame: Retry, as in the reference.
    fn refine(&mut self) -> Outcome {
        let mut last_fail: Option<Fail> = None;
        loop {
            let (instance, at) = match self.next_instance(last_fail.is_some()) {
                Ok(Some(chosen)) => chosen,
                Ok(None) => return Err(last_fail.unwrap_or(Fail::NoMethod)),
                Err(f) => return Err(f),
            };
            let Some(method) = self.domain.method(instance.method) else {
                return Err(self.diverge(format!("choose unknown method #{}", instance.method.0)));
            };
            self.note_attempt(&instance, at);
            let task =
                self.frames.last().map(|f| f.task.clone()).expect("refine runs inside a frame");
            let frames = self.frames.len();
            let attempts = self.attempts.len();
            let result = match catch_unwind(AssertUnwindSafe(|| {
                method.run(self as &mut dyn Context<D>, &task, &instance.params)
            })) {
                Ok(r) => r,
                Err(payload) => {
                    self.frames.truncate(frames);
                    self.attempts.truncate(attempts);
                    self.caught(payload, method.name().to_string())
                }
            };
            self.last_ended = Some(instance.method);
            if self.abort.is_some() {
                return Err(Fail::Aborted);
            }
            let ok = result.is_ok();
            // Whether this attempt ended past the record (a simulated failure
            // does not retry in rollouts; a recorded one was retried for real).
            let ended_live = self.live_mode;
            match self.peek() {
                Some(Entry::AttemptEnd { ok: rec }) if *rec == ok => self.consume(),
                Some(_) => {
                    let what = if ok { "succeeded" } else { "failed" };
                    return Err(self.diverge(format!("return ({what})")));
                }
                None => {
                    if self.record_tail {
                        self.tail.push(Entry::AttemptEnd { ok });
                    }
                }
            }
            match result {
                Ok(()) => return Ok(()),
                Err(f) => {
                    if f.is_abort() {
                        // A body that returns Aborted without being aborted is
                        // lying; treat it as its own failure.
                        last_fail = Some(Fail::because("body returned Aborted on its own"));
                    } else {
                        last_fail = Some(f);
                    }
                    if ended_live && !self.live.retries_failures() {
                        return Err(last_fail.take().expect("set just above"));
                    }
                }
            }
        }
    }

    fn note_attempt(&mut self, instance: &Instance<D>, at: usize) {
        // Past the frontier a driver that does not retry never asks for this
        // frame's attempts again (the attempt's end, live, ends the frame):
        // no need to count it.
        let counted = !self.live_mode || self.live.retries_failures();
        let frame = self.frames.last_mut().expect("attempts happen inside a frame");
        frame.method = Some(instance.method);
        frame.last = counted.then(|| self.attempts.note(&frame.attempts, instance, at));
    }

    /// The next instance to attempt and its index among the candidates
    /// ([`NO_INDEX`] when replayed), or `None` when the task fails.
    fn next_instance(&mut self, after_failure: bool) -> Result<Option<(Instance<D>, usize)>, Fail> {
        match self.peek() {
            Some(Entry::Choose(i)) => {
                let task = &self.frames.last().expect("choices happen inside a frame").task;
                if !self.domain.method(i.method).is_some_and(|m| m.refines(task)) {
                    return Err(self.diverge(format!("refine {task:?}")));
                }
                self.consume();
                return Ok(Some((i.clone(), NO_INDEX)));
            }
            // The record goes on with something else: the task failed here.
            Some(_) => return Ok(None),
            None => {}
        }
        let frame = self.frames.last().expect("choices happen inside a frame");
        let last = frame.last.filter(|_| after_failure);
        self.enumerate();
        // Retry the same instance while its retry count allows and it is
        // still applicable in the current state.
        let again = last.and_then(|l| {
            (!self.attempts.used_up(self.domain, l)).then(|| self.attempts.find(l, &self.cands))?
        });
        let (chosen, at) = match again {
            Some(k) => (self.cands.swap_remove(k), k),
            None => {
                let frame = self.frames.last().expect("inside a frame");
                self.attempts.drop_spent(self.domain, &frame.attempts, &mut self.cands);
                if self.cands.is_empty() {
                    return Ok(None);
                }
                let state = self.snapshot.unwrap_or(&self.state);
                let task = &self.frames.last().expect("inside a frame").task;
                match self.live.choose(task, &self.cands, state) {
                    Ok(i) if i < self.cands.len() => {
                        (self.cands.swap_remove(i), self.attempts.unfiltered_index(i))
                    }
                    Ok(i) => {
                        return Err(self.diverge(format!(
                            "live driver chose candidate {i} of {}",
                            self.cands.len()
                        )))
                    }
                    Err(kind) => return Err(self.set_abort(kind)),
                }
            }
        };
        if self.record_tail {
            self.tail.push(Entry::Choose(chosen.clone()));
        }
        Ok(Some((chosen, at)))
    }

    /// Fill `cands` with the applicable instances of the innermost task.
    fn enumerate(&mut self) {
        let task = &self.frames.last().expect("inside a frame").task;
        let state = self.snapshot.unwrap_or(&self.state);
        let (panics, live) = (&mut self.panics, self.live_mode);
        self.enumerator.fill(self.domain, task, state, &mut self.cands, |c| {
            // A panic inside the replayed prefix was reported when it first happened.
            if live {
                panics.push(DomainPanic { method: c.what, message: c.message });
            }
        });
    }

    fn command_impl(&mut self, command: D::Command) -> Outcome {
        self.tick();
        if self.abort.is_some() {
            return Err(Fail::Aborted);
        }
        if let Some(e) = self.peek() {
            return match e {
                Entry::Command(rec) if rec.command == command => {
                    self.snapshot = Some(&rec.state_after);
                    self.time = rec.time_after;
                    self.utility.book(&mut self.earned, rec.cost, rec.reward, rec.ended());
                    self.consume();
                    if rec.ok {
                        Ok(())
                    } else {
                        Err(Fail::Command)
                    }
                }
                _ => Err(self.diverge(format!("command {command:?}"))),
            };
        }
        self.materialize();
        let domain = self.domain;
        let executed =
            catch_unwind(AssertUnwindSafe(|| self.live.command(domain, &command, &mut self.state)));
        let executed = match executed {
            Ok(Ok(e)) => e,
            Ok(Err(kind)) => return Err(self.set_abort(kind)),
            // A panicking model is a failed command, reported.
            Err(p) => return self.caught(p, format!("model of {command:?}")),
        };
        self.time += executed.cost;
        if self.live.time_limit().is_some_and(|limit| self.time.0 > limit.0) {
            return Err(self.set_abort(AbortKind::TimeLimit));
        }
        let state = &self.state;
        let reward =
            match catch_unwind(AssertUnwindSafe(|| domain.reward(&command, executed.ok, state))) {
                Ok(r) => r,
                Err(p) => {
                    let _ = self.caught(p, format!("reward of {command:?}"));
                    0.0
                }
            };
        // The clock moves by the time the command took; the utility counts
        // what the driver's cost rule books for it.
        let cost = self.live.booked_cost(domain, &command, executed.ok, executed.cost);
        self.utility.book(&mut self.earned, cost, reward, self.time);
        if self.record_tail {
            self.tail.push(Entry::Command(CommandRecord {
                command,
                ok: executed.ok,
                cost,
                reward,
                time_after: self.time,
                ended_at: None,
                state_after: Arc::new(self.state.clone()),
            }));
        }
        if executed.ok {
            Ok(())
        } else {
            Err(Fail::Command)
        }
    }
}

impl<D: Domain, L: Live<D>> Context<D> for Runner<'_, D, L> {
    fn task(&mut self, task: D::Task) -> Outcome {
        self.task_impl(task)
    }

    fn command(&mut self, command: D::Command) -> Outcome {
        self.command_impl(command)
    }

    fn state(&self) -> &D::State {
        self.tick();
        self.snapshot.unwrap_or(&self.state)
    }

    fn state_mut(&mut self) -> &mut D::State {
        self.tick();
        self.mutations += 1;
        self.materialize();
        &mut self.state
    }

    fn time(&self) -> Seconds {
        self.tick();
        self.time
    }

    fn domain(&self) -> &D {
        self.domain
    }
}

#[path = "runner_skip.rs"]
mod skip;

#[cfg(test)]
#[path = "runner_tests.rs"]
mod tests;
