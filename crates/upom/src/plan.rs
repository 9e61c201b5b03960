//! A planner call: rollouts over the decision's candidates, in parallel
//! workers if asked, and the answer with its statistics.

use crate::sim::{First, Sim};
use crate::{Decision, PlanError, Settings};
use opmodel::{AbortKind, Domain, DomainPanic, Ended, Instance, Live, Rng, Runner, Utility};
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// Relative difference of two Q values below which they tie.
const TIE: f64 = 1e-9;

/// The time source of a planner call's deadline and wall time (injected
/// in tests, so the stop rule can be checked without timing anything).
pub trait Clock: Sync {
    /// Seconds since a fixed origin of this clock.
    fn now_s(&self) -> f64;
}

/// The wall clock (a monotonic one).
pub struct WallClock(Instant);

impl WallClock {
    /// A wall clock whose origin is now.
    pub fn new() -> Self {
        WallClock(Instant::now())
    }
}

impl Default for WallClock {
    fn default() -> Self {
        WallClock::new()
    }
}

impl Clock for WallClock {
    fn now_s(&self) -> f64 {
        self.0.elapsed().as_secs_f64()
    }
}

/// How one rollout ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RolloutEnd {
    /// The root task succeeded.
    Success,
    /// A failure propagated to the root task.
    Failure,
    /// The depth limit cut it off (heuristic added).
    DepthCut,
    /// Simulated time passed the utility's time limit.
    TimeLimit,
    /// Its bodies used up the step budget.
    StepBudget,
}

/// One rollout, for logs and figures.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RolloutRecord {
    /// Which worker ran it.
    pub worker: u32,
    /// Index of the candidate it chose at the decision point.
    pub choice: u32,
    /// Identical paths (choices and outcome labels) share a signature.
    pub signature: u64,
    /// Its utility.
    pub utility: f64,
    /// How it ended.
    pub end: RolloutEnd,
}

/// A candidate's statistics at the decision point.
#[derive(Serialize, Deserialize)]
#[serde(bound = "")]
pub struct Candidate<D: Domain> {
    /// The method instance.
    pub instance: Instance<D>,
    /// Its Q: the mean utility of the rollouts that chose it.
    pub q: f64,
    /// How many rollouts chose it.
    pub visits: u32,
}

/// What the planner recommends, and why.
#[derive(Serialize, Deserialize)]
#[serde(bound = "")]
pub struct Answer<D: Domain> {
    /// The recommended instance (the first candidate when nothing earned utility).
    pub chosen: Instance<D>,
    /// Its index among the candidates.
    pub chosen_index: usize,
    /// Its Q.
    pub q: f64,
    /// Whether any candidate earned utility; when not, the choice is the
    /// fallback (first untried instance), not a recommendation.
    pub found_utility: bool,
    /// Whether every candidate was tried and their Q agree up to rounding:
    /// none earns more than another, and the first is taken. (Once a prefix
    /// earned something, every Q holds that much: such a choice found
    /// utility but recommends nothing.)
    #[serde(default)]
    pub tied: bool,
    /// Every candidate, in enumeration order.
    pub candidates: Vec<Candidate<D>>,
    /// Rollouts run (over all workers).
    pub rollouts: u32,
    /// Wall time of the call.
    pub wall_s: f64,
    /// Nodes in the search trees, summed over workers.
    pub tree_nodes: usize,
    /// Bytes held by the search trees, summed over workers.
    pub tree_bytes: usize,
    /// Every rollout, when `record_rollouts` is set.
    pub records: Vec<RolloutRecord>,
    /// Panics caught in domain code (first few).
    pub panics: Vec<DomainPanic>,
}

struct WorkerOut<P> {
    root: Vec<opmodel::MethodInstance<P>>,
    stats: Vec<(f64, u32)>,
    rollouts: u32,
    nodes: usize,
    bytes: usize,
    records: Vec<RolloutRecord>,
    panics: Vec<DomainPanic>,
}

/// Keep at most this many caught panics in an answer.
pub(crate) const MAX_PANICS: usize = 8;

/// Plan one decision: which instance for the task at the record's frontier?
///
/// The call stops at its rollout budget or its deadline, whichever comes
/// first; past the deadline it answers with the best candidate so far, once
/// each worker has run at least one rollout.
pub fn plan<D: Domain>(
    domain: &D,
    utility: &Utility,
    decision: &Decision<D>,
    settings: &Settings,
) -> Result<Answer<D>, PlanError> {
    plan_with_clock(domain, utility, decision, settings, &WallClock::new())
}

/// [`plan`], with the deadline and the wall time read from `clock`.
pub fn plan_with_clock<D: Domain>(
    domain: &D,
    utility: &Utility,
    decision: &Decision<D>,
    settings: &Settings,
    clock: &dyn Clock,
) -> Result<Answer<D>, PlanError> {
    if let Some(problem) = settings.problem() {
        return Err(PlanError::Settings(problem));
    }
    let started = clock.now_s();
    let deadline = settings.deadline_s.map(|s| Deadline { clock, at: started + s });
    let workers = crate::pool::effective_workers(settings.workers, settings.rollouts);
    let quota = |w: usize| {
        settings.rollouts.map(|n| {
            let (base, rem) = (n / workers as u32, n % workers as u32);
            base + u32::from((w as u32) < rem)
        })
    };
    let deadline = deadline.as_ref();
    let worker = |w: usize| {
        // Domain panics are caught inside `rollouts`; this is for the planner's own.
        let run = std::panic::AssertUnwindSafe(|| {
            rollouts(domain, utility, decision, settings, w, quota(w), deadline, &mut |_| {})
                .and_then(worker_out)
        });
        std::panic::catch_unwind(run)
            .unwrap_or_else(|_| Err(PlanError::Worker("worker panicked".into())))
    };
    let outs: Vec<Result<WorkerOut<D::Params>, PlanError>> = if workers == 1 {
        vec![worker(0)]
    } else {
        // The calling thread works as worker 0; the pool's threads are the others.
        let pool = crate::pool::pool(workers - 1).map_err(PlanError::Worker)?;
        let mut outs: Vec<Result<WorkerOut<D::Params>, PlanError>> =
            (0..workers).map(|_| Err(PlanError::Worker("worker did not run".into()))).collect();
        let (first, others) = outs.split_at_mut(1);
        pool.in_place_scope(|scope| {
            for (k, slot) in others.iter_mut().enumerate() {
                let worker = &worker;
                scope.spawn(move |_| *slot = worker(k + 1));
            }
            first[0] = worker(0);
        });
        outs
    };
    let mut merged: Option<WorkerOut<D::Params>> = None;
    for out in outs {
        let out = out?;
        match &mut merged {
            None => merged = Some(out),
            Some(m) => {
                if m.root != out.root {
                    return Err(PlanError::Worker("workers saw different candidates".into()));
                }
                for (acc, (q, n)) in m.stats.iter_mut().zip(out.stats) {
                    let total = acc.1 + n;
                    if total > 0 {
                        acc.0 = (acc.0 * acc.1 as f64 + q * n as f64) / total as f64;
                    }
                    acc.1 = total;
                }
                m.rollouts += out.rollouts;
                m.nodes += out.nodes;
                m.bytes += out.bytes;
                m.records.extend(out.records);
                m.panics.extend(out.panics);
            }
        }
    }
    let m = merged.expect("at least one worker runs");
    let best = first_best(&m.stats);
    let found_utility = m.stats[best].0 > 0.0;
    let chosen_index = if found_utility { best } else { 0 };
    let tied = found_utility && m.stats.len() > 1 && all_tie(&m.stats);
    let candidates: Vec<Candidate<D>> = m
        .root
        .into_iter()
        .zip(&m.stats)
        .map(|(instance, &(q, visits))| Candidate { instance, q, visits })
        .collect();
    let mut panics = m.panics;
    panics.truncate(MAX_PANICS);
    Ok(Answer {
        chosen: candidates[chosen_index].instance.clone(),
        chosen_index,
        q: candidates[chosen_index].q,
        found_utility,
        tied,
        candidates,
        rollouts: m.rollouts,
        wall_s: clock.now_s() - started,
        tree_nodes: m.nodes,
        tree_bytes: m.bytes,
        records: m.records,
        panics,
    })
}

/// A worker's answer from its search.
fn worker_out<P: Clone + Eq + std::hash::Hash>(
    run: Searched<P>,
) -> Result<WorkerOut<P>, PlanError> {
    let sim = &run.sim;
    let root = sim.root.clone().unwrap_or_default();
    if root.is_empty() {
        return Err(PlanError::NoCandidates);
    }
    let stats = sim.root_stats(&root);
    Ok(WorkerOut {
        root,
        stats,
        rollouts: run.done,
        nodes: sim.tree.node_count(),
        bytes: sim.tree.bytes(),
        records: run.records,
        panics: run.panics,
    })
}

/// What one worker's rollouts left.
pub(crate) struct Searched<P> {
    pub sim: Sim<P>,
    pub done: u32,
    records: Vec<RolloutRecord>,
    panics: Vec<DomainPanic>,
}

/// One worker's search, with the settings' rollouts on one worker, for
/// [`crate::profile`]; `after` sees the search after each rollout.
pub(crate) fn search<D: Domain>(
    domain: &D,
    utility: &Utility,
    decision: &Decision<D>,
    settings: &Settings,
    after: &mut dyn FnMut(&Sim<D::Params>),
) -> Result<Searched<D::Params>, PlanError> {
    if let Some(problem) = settings.problem() {
        return Err(PlanError::Settings(problem));
    }
    rollouts(domain, utility, decision, settings, 0, settings.rollouts, None, after)
}

#[allow(clippy::too_many_arguments)] // one worker's share of a call, as `plan` splits it
fn rollouts<D: Domain>(
    domain: &D,
    utility: &Utility,
    decision: &Decision<D>,
    settings: &Settings,
    worker: usize,
    quota: Option<u32>,
    deadline: Option<&Deadline<'_>>,
    after: &mut dyn FnMut(&Sim<D::Params>),
) -> Result<Searched<D::Params>, PlanError> {
    let sim = Sim::new(
        Rng::stream(settings.seed, worker as u64),
        settings.depth,
        settings.exploration,
        settings.simulate_retries,
        utility.time_limit(),
        settings.max_tree_nodes,
        settings.expansion,
    )
    .with_outcome_keys(settings.outcome_keys)
    .with_depth_cut(settings.depth_cut)
    .with_ucb(settings.ucb)
    .with_ties(settings.ties)
    .with_cost_rule(settings.cost);
    let loop_ = Loop { domain, settings, worker, quota, deadline, after };
    let (record, state, time) = (&decision.record, &decision.state, decision.time);
    if !settings.shared_roots.is_off() && !decision.others.is_empty() {
        let joint = crate::shared::Joint::new(sim, utility, &decision.others, settings);
        loop_.run(Runner::new(domain, utility, record, state, time, joint))
    } else {
        loop_.run(Runner::new(domain, utility, record, state, time, sim))
    }
}

/// A rollout's live driver as the rollout loop sees it: the search it
/// feeds, and what it adds to a rollout's value.
pub(crate) trait Driver<D: Domain>: Live<D> + Sized {
    /// The search.
    fn search(&self) -> &Sim<D::Params>;
    /// The search, once the rollouts are done.
    fn into_search(self) -> Sim<D::Params>;
    /// The value of the rollout that just ended, `own` being what the
    /// decision's root earned in it.
    fn rollout_value(runner: &mut Runner<'_, D, Self>, domain: &D, own: f64) -> f64;
    /// Move the panics caught in its own domain calls to `out`, up to
    /// `room` of them (the rest are dropped).
    fn drain_panics(&mut self, _out: &mut Vec<DomainPanic>, _room: usize) {}
    /// Back `value` up the tree and get ready for the next rollout.
    fn back_up(&mut self, value: f64);
}

impl<D: Domain> Driver<D> for Sim<D::Params> {
    fn search(&self) -> &Sim<D::Params> {
        self
    }
    fn into_search(self) -> Sim<D::Params> {
        self
    }
    fn rollout_value(_: &mut Runner<'_, D, Self>, _: &D, own: f64) -> f64 {
        own
    }
    fn back_up(&mut self, value: f64) {
        self.finish(value);
    }
}

/// One worker's rollout loop, whatever its driver.
struct Loop<'a, 'd, D: Domain> {
    domain: &'a D,
    settings: &'a Settings,
    worker: usize,
    quota: Option<u32>,
    deadline: Option<&'a Deadline<'d>>,
    after: &'a mut dyn FnMut(&Sim<D::Params>),
}

impl<D: Domain> Loop<'_, '_, D> {
    fn run<L: Driver<D>>(
        self,
        mut runner: Runner<'_, D, L>,
    ) -> Result<Searched<D::Params>, PlanError> {
        runner = runner.step_budget(self.settings.step_budget);
        let mut done = 0u32;
        // Room for this worker's quota at once: a doubling vector would hold
        // up to twice the records, and three times while it moves them.
        let room = if self.settings.record_rollouts { self.quota.unwrap_or(0) } else { 0 };
        let mut records = Vec::with_capacity(room.min(1 << 22) as usize);
        let mut panics = Vec::new();
        loop {
            if self.quota.is_some_and(|q| done >= q) {
                break;
            }
            if done > 0 && self.deadline.is_some_and(Deadline::passed) {
                break;
            }
            let ended = runner.run();
            if let Some(d) = runner.divergence() {
                return Err(PlanError::Diverged(d.clone()));
            }
            match runner.live.search().first {
                Some(First::Choice) => {}
                Some(First::Command) => return Err(PlanError::NotADecision),
                None => return Err(PlanError::NoCandidates),
            }
            let own = runner.value(&ended);
            let value = L::rollout_value(&mut runner, self.domain, own);
            let room = MAX_PANICS.saturating_sub(panics.len());
            panics.extend(runner.panics().iter().take(room).cloned());
            runner.clear_panics();
            let room = MAX_PANICS.saturating_sub(panics.len());
            runner.live.drain_panics(&mut panics, room);
            if self.settings.record_rollouts {
                let sim = runner.live.search();
                records.push(RolloutRecord {
                    worker: self.worker as u32,
                    choice: sim.root_pick.unwrap_or(0) as u32,
                    signature: sim.signature,
                    utility: value,
                    end: classify(&ended),
                });
            }
            runner.live.back_up(value);
            (self.after)(runner.live.search());
            done += 1;
        }
        Ok(Searched { sim: runner.live.into_search(), done, records, panics })
    }
}

/// When a call must stop, on its clock.
pub(crate) struct Deadline<'c> {
    clock: &'c dyn Clock,
    at: f64,
}

impl Deadline<'_> {
    pub(crate) fn passed(&self) -> bool {
        self.clock.now_s() >= self.at
    }
}

/// The index of the first candidate with the best Q: a Q within a relative
/// [`TIE`] of it ties, since running means of equal returns differ in their
/// last bits (and taking the last of equals would let rounding choose).
fn first_best(stats: &[(f64, u32)]) -> usize {
    let mut best = 0;
    for (i, s) in stats.iter().enumerate() {
        let q = stats[best].0;
        if s.0 > q + TIE * q.abs().max(1.0) {
            best = i;
        }
    }
    best
}

/// Whether every candidate was visited and all Q tie with the first.
fn all_tie(stats: &[(f64, u32)]) -> bool {
    let q = stats[0].0;
    stats.iter().all(|&(x, visits)| visits > 0 && (x - q).abs() <= TIE * q.abs().max(1.0))
}

pub(crate) fn classify(ended: &Ended) -> RolloutEnd {
    match ended {
        Ended::Done(Ok(())) => RolloutEnd::Success,
        Ended::Done(Err(_)) => RolloutEnd::Failure,
        Ended::Aborted(AbortKind::Depth) => RolloutEnd::DepthCut,
        Ended::Aborted(AbortKind::TimeLimit) => RolloutEnd::TimeLimit,
        Ended::Aborted(AbortKind::Steps) => RolloutEnd::StepBudget,
        Ended::Aborted(AbortKind::Stop | AbortKind::Diverged) => RolloutEnd::Failure,
    }
}

#[cfg(test)]
mod tests {
    use super::{all_tie, first_best};

    #[test]
    fn a_tie_needs_every_candidate_tried_and_equal() {
        let q = 33.754_397_005_574_7;
        assert!(all_tie(&[(q, 67), (q + 1e-13, 66), (q, 67)]), "rounding is a tie");
        assert!(!all_tie(&[(q, 67), (q + 0.01, 66)]), "a real difference is none");
        assert!(!all_tie(&[(q, 67), (q, 0)]), "an untried candidate is unknown, not tied");
    }

    #[test]
    fn equal_q_values_up_to_rounding_choose_the_first() {
        let q = 45.364_124_028_872_75;
        assert_eq!(first_best(&[(q, 143), (q, 143), (q + 1e-14, 142)]), 0, "rounding is a tie");
        assert_eq!(first_best(&[(q, 143), (q + 0.01, 100), (q + 1e-14, 142)]), 1);
        assert_eq!(first_best(&[(-3.0, 1), (-1.0, 1)]), 1, "negative values compare too");
        assert_eq!(first_best(&[(0.0, 1), (1e-12, 1)]), 0, "near zero the tie is absolute");
    }
}
