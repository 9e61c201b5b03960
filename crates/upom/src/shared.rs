//! Rollouts that see the other open root tasks ([`Settings::shared_roots`]).
//!
//! The actor interleaves its root tasks: each stack runs to its next
//! command, sends it, and goes on when it ends; the one state is what every
//! body reads and writes. A rollout of the decision's root alone ignores
//! that the others move the same robot meanwhile. Here the decision's root
//! runs as in any rollout (its choices on the tree, its commands sampled),
//! and around each of its commands the other roots' stacks advance as the
//! actor would advance them over the time the command takes: in time order
//! of their commands' ends (ties in the order they were sent), each stack
//! re-run from its record to its next command (as the actor re-runs it),
//! that command sampled from its model at once on the one state (as the
//! simulated world runs a command when it is sent) and its end booked
//! after the time it took. A command that waits on the belief
//! ([`opmodel::Domain::wait_condition`]) ends when another stack makes its
//! condition hold; if none can, it takes its model as in a rollout alone.
//! Once the decision's root ends, the others run on to their own end.
//!
//! The other roots choose uniformly among their candidates (as the tree
//! chooses at a fresh node) and are cut by the same depth limit, counted
//! from the decision for each; their events stay off the tree, so a
//! candidate's Q averages over what they do. A rollout is scored by the
//! utility summed over every root task: the decision's as in a rollout
//! alone, each other's over its whole record.

use crate::plan::{Driver, MAX_PANICS};
use crate::sim::{depth_check, Sim};
use crate::{DepthCut, Settings};
use opmodel::{
    AbortKind, CommandRecord, CostRule, Domain, DomainPanic, Earned, Ended, Entry, Executed,
    Instance, Label, Live, Record, Rng, Runner, Seconds, Utility,
};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::Arc;

mod other;
pub use other::{Doing, OtherRoot};

/// What happens when a stack's busy time ends.
enum Then<D: Domain> {
    /// Its command ends: its effect lands on the state (drawn with this
    /// seed, as when it was sent), it is booked, the stack goes on.
    Resume(CommandRecord<D>, u64),
    /// Its pause ends: send the command (or, without one, go on).
    Send(Option<D::Command>),
}

/// Where one other root's stack is in a rollout.
enum At<D: Domain> {
    /// To be re-run to its next command now.
    Ready,
    /// Busy until `until` (seconds since the decision); `seq` orders ends at one time.
    Busy { until: f64, seq: u64, then: Then<D> },
    /// Its command waits on the belief, since `since`.
    Waiting { command: D::Command, since: f64 },
    /// Ended, worth this much.
    Ended(f64),
}

/// One other root's stack in a rollout.
struct Stack<D: Domain> {
    record: Record<D>,
    /// Its time since it started, at the decision.
    offset: f64,
    /// Choices and commands since the decision (for the depth limit).
    steps: u32,
    at: At<D>,
}

/// How the other stacks run: the planner's settings they follow.
struct Rules {
    depth: u32,
    depth_cut: DepthCut,
    retries: bool,
    cost: CostRule,
    limit: Option<Seconds>,
    step_budget: u64,
}

/// The live driver of a rollout with the other roots: the tree's sampler
/// for the decision's root, and the other stacks around its commands.
pub(crate) struct Joint<'d, D: Domain> {
    pub sim: Sim<D::Params>,
    utility: &'d Utility,
    start: &'d [OtherRoot<D>],
    rules: Rules,
    stacks: Vec<Stack<D>>,
    begun: bool,
    /// The decision root's time, seconds since the decision.
    clock: f64,
    seq: u64,
    /// The latest end of a busy time so far, seconds since the decision.
    latest: f64,
    panics: Vec<DomainPanic>,
}

/// The live driver of another root's re-run: it chooses uniformly and
/// stops at the first command past the record, which the caller sends.
struct Other<'r, C> {
    rng: &'r mut Rng,
    steps: u32,
    depth: u32,
    cut: DepthCut,
    retries: bool,
    sent: Option<C>,
}

impl<D: Domain> Live<D> for Other<'_, D::Command> {
    fn retries_failures(&self) -> bool {
        self.retries
    }

    fn choose(
        &mut self,
        _task: &D::Task,
        candidates: &[Instance<D>],
        _state: &D::State,
    ) -> Result<usize, AbortKind> {
        self.steps += 1;
        depth_check(self.steps, self.depth, self.cut, true)?;
        Ok(self.rng.below(candidates.len()))
    }

    fn command(
        &mut self,
        _domain: &D,
        command: &D::Command,
        _state: &mut D::State,
    ) -> Result<Executed, AbortKind> {
        self.steps += 1;
        depth_check(self.steps, self.depth, self.cut, false)?;
        self.sent = Some(command.clone());
        Err(AbortKind::Stop)
    }
}

impl<'d, D: Domain> Joint<'d, D> {
    pub(crate) fn new(
        sim: Sim<D::Params>,
        utility: &'d Utility,
        start: &'d [OtherRoot<D>],
        s: &Settings,
    ) -> Self {
        Joint {
            sim,
            utility,
            start,
            rules: Rules {
                depth: s.depth,
                depth_cut: s.depth_cut,
                retries: s.simulate_retries,
                cost: s.cost,
                limit: utility.time_limit(),
                step_budget: s.step_budget,
            },
            stacks: Vec::new(),
            begun: false,
            clock: 0.0,
            seq: 0,
            latest: 0.0,
            panics: Vec::new(),
        }
    }

    /// Set the other stacks up as the decision found them (at the decision
    /// root's first command, or its end): a running command is sampled now
    /// and ends after what is left of its sampled time.
    fn begin(&mut self, domain: &D, state: &mut D::State) {
        if std::mem::replace(&mut self.begun, true) {
            return;
        }
        self.stacks.clear();
        for o in self.start {
            let mut offset = o.time.0;
            let at = match &o.doing {
                Doing::Arriving { left } => {
                    // It starts at `left`: its time is 0 then.
                    offset = -left.0.max(0.0);
                    self.seq += 1;
                    At::Busy { until: left.0.max(0.0), seq: self.seq, then: Then::Send(None) }
                }
                Doing::Runnable => At::Ready,
                Doing::Waiting { command, elapsed } => {
                    At::Waiting { command: command.clone(), since: -elapsed.0 }
                }
                Doing::Resting { command, left } => {
                    self.seq += 1;
                    At::Busy {
                        until: left.0.max(0.0),
                        seq: self.seq,
                        then: Then::Send(command.clone()),
                    }
                }
                Doing::Running { command, elapsed } => {
                    // Sent `elapsed` ago: it ends after what is left of its
                    // sampled time (at once if that has passed).
                    let (took, mut rec, seed) = self.sample(domain, command, state, o.time.0);
                    let until = (took - elapsed.0).max(0.0);
                    rec.time_after = Seconds(o.time.0 + until);
                    self.seq += 1;
                    At::Busy { until, seq: self.seq, then: Then::Resume(rec, seed) }
                }
            };
            self.stacks.push(Stack { record: o.record.clone(), offset, steps: 0, at });
        }
        self.end_waits(domain, state, 0.0);
    }

    /// Forget the last rollout's stacks.
    fn reset(&mut self) {
        self.begun = false;
        self.stacks.clear();
        self.clock = 0.0;
        self.seq = 0;
        self.latest = 0.0;
    }

    /// Sample `command` sent at root time `sent` in `state`, on a copy:
    /// the time it took, its record (ending at `sent` plus that time) and
    /// the seed its effect is drawn with when it ends (see [`Joint::land`]).
    fn sample(
        &mut self,
        domain: &D,
        command: &D::Command,
        state: &D::State,
        sent: f64,
    ) -> (f64, CommandRecord<D>, u64) {
        let seed = self.sim.rng.next_u64();
        let mut after = state.clone();
        let s = domain.model(command, &mut after, &mut Rng::seed(seed));
        let took = s.cost.0.max(0.0);
        let cost = self.rules.cost.book(domain, command, s.ok, s.cost);
        let reward = domain.reward(command, s.ok, &after);
        let rec = CommandRecord {
            command: command.clone(),
            ok: s.ok,
            cost,
            reward,
            time_after: Seconds(sent + took),
            ended_at: None,
            state_after: Arc::new(after),
        };
        (took, rec, seed)
    }

    /// Book stack `k`'s wait on the belief as ended at `now`, after `waited`.
    fn end_wait(
        &mut self,
        domain: &D,
        state: &D::State,
        k: usize,
        command: D::Command,
        now: f64,
        waited: f64,
    ) {
        let cost = self.rules.cost.book(domain, &command, true, Seconds(waited.max(0.0)));
        let reward = domain.reward(&command, true, state);
        let stack = &mut self.stacks[k];
        let time_after = Seconds(stack.offset + now.max(0.0));
        stack.record.entries.push(Entry::Command(CommandRecord {
            command,
            ok: true,
            cost,
            reward,
            time_after,
            ended_at: None,
            state_after: Arc::new(state.clone()),
        }));
        stack.at = At::Ready;
    }

    /// End every wait on the belief whose condition holds at `now`.
    fn end_waits(&mut self, domain: &D, state: &D::State, now: f64) {
        for k in 0..self.stacks.len() {
            let At::Waiting { command, since } = &self.stacks[k].at else { continue };
            if domain.wait_condition(command, state) == Some(true) {
                let (command, waited) = (command.clone(), now - since);
                self.end_wait(domain, state, k, command, now, waited);
            }
        }
    }

    /// Stack `k` sends `command` at `now`: it waits on the belief, or its
    /// command runs on the state at once and ends after the time it took.
    fn send(&mut self, domain: &D, state: &mut D::State, k: usize, command: D::Command, now: f64) {
        let offset = self.stacks[k].offset;
        match domain.wait_condition(&command, state) {
            Some(true) => self.end_wait(domain, state, k, command, now, 0.0),
            Some(false) => self.stacks[k].at = At::Waiting { command, since: now },
            None => {
                let (took, rec, seed) = self.sample(domain, &command, state, offset + now);
                if self.rules.limit.is_some_and(|l| rec.time_after.0 > l.0) {
                    // Past the utility's time limit: it ends with what it earned.
                    let v = value_of(self.utility, &self.stacks[k].record, true);
                    self.stacks[k].at = At::Ended(v);
                    return;
                }
                self.seq += 1;
                self.stacks[k].at =
                    At::Busy { until: now + took, seq: self.seq, then: Then::Resume(rec, seed) };
            }
        }
    }

    /// Re-run stack `k` at `now` to its next command and send it, or to its end.
    fn advance(&mut self, domain: &D, state: &mut D::State, k: usize, now: f64) {
        let stack = &self.stacks[k];
        let live = Other {
            rng: &mut self.sim.rng,
            steps: stack.steps,
            depth: self.rules.depth,
            cut: self.rules.depth_cut,
            retries: self.rules.retries,
            sent: None,
        };
        let at = Seconds(stack.offset + now);
        let mut runner = Runner::new(domain, self.utility, &stack.record, &*state, at, live)
            .recording(true)
            .step_budget(self.rules.step_budget);
        let ended = runner.run();
        let value = runner.value(&ended);
        let tail = runner.take_tail();
        let after = runner.state().clone();
        if self.panics.len() < MAX_PANICS {
            self.panics
                .extend(runner.panics().iter().take(MAX_PANICS - self.panics.len()).cloned());
        }
        let (steps, sent) = (runner.live.steps, runner.live.sent.take());
        drop(runner);
        *state = after;
        let stack = &mut self.stacks[k];
        stack.record.entries.extend(tail);
        stack.steps = steps;
        match (ended, sent) {
            (Ended::Aborted(AbortKind::Stop), Some(command)) => {
                self.send(domain, state, k, command, now)
            }
            // Done, cut at the depth limit, out of steps, or diverged (a
            // domain bug, worth nothing as in a rollout alone).
            _ => stack.at = At::Ended(value),
        }
    }

    /// Re-run every ready stack at `now`, in the actor's order, until none is.
    fn settle(&mut self, domain: &D, state: &mut D::State, now: f64) {
        while let Some(k) = self.stacks.iter().position(|s| matches!(s.at, At::Ready)) {
            self.advance(domain, state, k, now);
            self.end_waits(domain, state, now);
        }
    }

    /// The stack whose busy time ends first, if before `limit` (or at it
    /// and sent before `seq`).
    fn next_end(&self, limit: f64, seq: u64) -> Option<usize> {
        let mut best: Option<(usize, f64, u64)> = None;
        for (k, s) in self.stacks.iter().enumerate() {
            let At::Busy { until, seq: q, .. } = s.at else { continue };
            let due = until < limit || (until == limit && q < seq);
            let earlier = best.is_none_or(|(_, u, bq)| until < u || (until == u && q < bq));
            if due && earlier {
                best = Some((k, until, q));
            }
        }
        best.map(|(k, _, _)| k)
    }

    /// End stack `k`'s busy time; the time it ended.
    fn end(&mut self, domain: &D, state: &mut D::State, k: usize) -> f64 {
        let At::Busy { until, then, .. } = std::mem::replace(&mut self.stacks[k].at, At::Ready)
        else {
            return self.clock;
        };
        match then {
            Then::Resume(mut rec, seed) => {
                land(domain, &rec.command, state, seed);
                // The body goes on with the state of now, as the actor's does.
                rec.state_after = Arc::new(state.clone());
                self.stacks[k].record.entries.push(Entry::Command(rec));
            }
            Then::Send(Some(command)) => self.send(domain, state, k, command, until),
            Then::Send(None) => {}
        }
        self.end_waits(domain, state, until);
        self.latest = self.latest.max(until);
        until
    }

    /// Run the other stacks from `now` through every end before `limit`
    /// (or at it and sent before `seq`).
    fn run_until(&mut self, domain: &D, state: &mut D::State, now: f64, limit: f64, seq: u64) {
        let mut now = now;
        loop {
            self.settle(domain, state, now);
            let Some(k) = self.next_end(limit, seq) else { break };
            now = self.end(domain, state, k);
        }
    }

    /// Run the other stacks until `command`'s wait condition holds; the
    /// time it does, or `None` if nothing left to run makes it hold.
    fn run_until_holds(
        &mut self,
        domain: &D,
        command: &D::Command,
        state: &mut D::State,
    ) -> Option<f64> {
        let mut now = self.clock;
        loop {
            self.settle(domain, state, now);
            if domain.wait_condition(command, state) == Some(true) {
                return Some(now);
            }
            let k = self.next_end(f64::INFINITY, u64::MAX)?;
            now = self.end(domain, state, k);
            if domain.wait_condition(command, state) == Some(true) {
                return Some(now);
            }
        }
    }

    /// After the decision's root ended in `state`: run the others to their
    /// end; what they are worth, summed. A wait nothing can end any more
    /// takes its model, as in a rollout alone.
    fn finish(&mut self, domain: &D, state: &mut D::State) -> f64 {
        self.begin(domain, state);
        loop {
            let now = self.clock.max(self.latest);
            self.run_until(domain, state, now, f64::INFINITY, u64::MAX);
            let Some(k) = self.stacks.iter().position(|s| matches!(s.at, At::Waiting { .. }))
            else {
                break;
            };
            let At::Waiting { command, since } =
                std::mem::replace(&mut self.stacks[k].at, At::Ready)
            else {
                break;
            };
            let offset = self.stacks[k].offset;
            let now = since.max(self.clock).max(self.latest);
            let (took, rec, seed) = self.sample(domain, &command, state, offset + now);
            self.seq += 1;
            self.stacks[k].at =
                At::Busy { until: now + took, seq: self.seq, then: Then::Resume(rec, seed) };
        }
        self.stacks.iter().map(|s| if let At::Ended(v) = s.at { v } else { 0.0 }).sum()
    }
}

/// A command's effect lands on `state` when it ends: its model drawn with
/// the seed it was sampled with when it was sent. (The actor's belief
/// changes when the robot reports a command's end; so do the states the
/// other bodies read in a rollout. Drawn again on the state of now, it may
/// end otherwise than sampled if the state changed meanwhile.)
fn land<D: Domain>(domain: &D, command: &D::Command, state: &mut D::State, seed: u64) {
    let _ = domain.model(command, state, &mut Rng::seed(seed));
}

/// What `record`'s commands earned, valued as a run that ended with `ok`.
fn value_of<D: Domain>(utility: &Utility, record: &Record<D>, ok: bool) -> f64 {
    let mut earned = Earned::default();
    for c in record.commands() {
        utility.book(&mut earned, c.cost, c.reward, c.ended());
    }
    utility.value(&earned, ok)
}

impl<D: Domain> Live<D> for Joint<'_, D> {
    fn retries_failures(&self) -> bool {
        Live::<D>::retries_failures(&self.sim)
    }

    fn time_limit(&self) -> Option<Seconds> {
        Live::<D>::time_limit(&self.sim)
    }

    fn booked_cost(
        &self,
        domain: &D,
        command: &D::Command,
        ok: bool,
        took: opmodel::Cost,
    ) -> opmodel::Cost {
        self.sim.booked_cost(domain, command, ok, took)
    }

    fn choose(
        &mut self,
        task: &D::Task,
        candidates: &[Instance<D>],
        state: &D::State,
    ) -> Result<usize, AbortKind> {
        Live::<D>::choose(&mut self.sim, task, candidates, state)
    }

    fn command(
        &mut self,
        domain: &D,
        command: &D::Command,
        state: &mut D::State,
    ) -> Result<Executed, AbortKind> {
        self.begin(domain, state);
        let t = self.clock;
        match domain.wait_condition(command, state) {
            // A wait on the belief ends when it holds, as the actor ends it.
            Some(true) => {
                self.sim.note_outcome(Label::OK, state)?;
                return Ok(Executed { ok: true, cost: Seconds::ZERO, label: Label::OK });
            }
            Some(false) => {
                if let Some(at) = self.run_until_holds(domain, command, state) {
                    self.sim.note_outcome(Label::OK, state)?;
                    self.clock = at;
                    return Ok(Executed { ok: true, cost: Seconds(at - t), label: Label::OK });
                }
                // Nothing left can end it: its model, as in a rollout alone.
            }
            None => {}
        }
        // Sampled now on a copy (its outcome keys the tree); the others run
        // meanwhile on the state without its effect, which lands at its end.
        let seed = self.sim.rng.next_u64();
        let mut after = state.clone();
        let s = domain.model(command, &mut after, &mut Rng::seed(seed));
        self.sim.note_outcome(s.label, &after)?;
        self.seq += 1;
        let end = t + s.cost.0.max(0.0);
        self.run_until(domain, state, t, end, self.seq);
        land(domain, command, state, seed);
        self.clock = end;
        Ok(Executed { ok: s.ok, cost: s.cost, label: s.label })
    }
}

impl<D: Domain> Driver<D> for Joint<'_, D> {
    fn search(&self) -> &Sim<D::Params> {
        &self.sim
    }

    fn into_search(self) -> Sim<D::Params> {
        self.sim
    }

    /// The decision root's value plus what the others earn, run on to their
    /// end. A panic in the others' domain code here is caught like one in
    /// a body: what they would have earned counts as nothing.
    fn rollout_value(runner: &mut Runner<'_, D, Self>, domain: &D, own: f64) -> f64 {
        let mut state = runner.state().clone();
        let live = &mut runner.live;
        let others = catch_unwind(AssertUnwindSafe(|| live.finish(domain, &mut state)));
        own + others.unwrap_or(0.0)
    }

    fn drain_panics(&mut self, out: &mut Vec<DomainPanic>, room: usize) {
        out.extend(self.panics.drain(..).take(room));
    }

    fn back_up(&mut self, value: f64) {
        self.reset();
        self.sim.finish(value);
    }
}
