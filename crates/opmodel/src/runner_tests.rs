//! Unit tests of the interpreter: replay, retry, aborts, panics, budgets.

use super::*;
use crate::{Method, MethodInstance, Rng, Sampled};
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
enum T {
    Root,
    Sub(u8),
    Spin,
    Boom,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
enum C {
    Step(u8),
}

#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
struct S {
    log: Vec<u8>,
    fails_left: u8,
}

struct Toy {
    methods: Vec<Method<Toy>>,
}

impl Domain for Toy {
    type State = S;
    type Task = T;
    type Command = C;
    type Params = u8;
    type Observation = ();
    fn methods(&self) -> &[Method<Toy>] {
        &self.methods
    }
    fn model(&self, c: &C, s: &mut S, _rng: &mut Rng) -> Sampled {
        let C::Step(n) = c;
        if s.fails_left > 0 {
            s.fails_left -= 1;
            return Sampled::failure(1.0);
        }
        s.log.push(*n);
        Sampled::success(f64::from(*n))
    }
    fn reward(&self, c: &C, ok: bool, _s: &S) -> f64 {
        let C::Step(n) = c;
        if ok {
            f64::from(*n)
        } else {
            0.0
        }
    }
    fn observe(&self, _s: &mut S, _o: &()) {}
    fn heuristic(&self, root: &T, t: &T, _s: &S) -> f64 {
        // Told the rollout's root and the innermost task at the cut.
        match (root, t) {
            (T::Root, T::Sub(2)) => 100.0,
            (T::Sub(k), T::Sub(j)) if k == j => 50.0,
            _ => 1.0,
        }
    }
}

thread_local! {
    /// Runs of `sub`'s body on this test's thread.
    static SUB_BODIES: std::cell::Cell<u32> = const { std::cell::Cell::new(0) };
}

fn toy() -> Toy {
    let root = Method::new(
        "root",
        |t| *t == T::Root,
        |cx: &mut dyn Context<Toy>, _t, _p| {
            cx.task(T::Sub(1))?;
            cx.state_mut().log.push(99);
            cx.task(T::Sub(2))
        },
    );
    let sub = Method::new(
        "sub",
        |t| matches!(t, T::Sub(_)),
        |cx: &mut dyn Context<Toy>, t, p| {
            SUB_BODIES.with(|n| n.set(n.get() + 1));
            let T::Sub(k) = t else { return Err(Fail::because("sub got another task")) };
            cx.command(C::Step(k * 10 + p))
        },
    )
    .params(|_t, _s, out| out.extend([1, 2]))
    .retries(1);
    let spin = Method::new(
        "spin",
        |t| *t == T::Spin,
        |cx: &mut dyn Context<Toy>, _t, _p| loop {
            if cx.command(C::Step(1)).is_err() {
                let _ = cx.state();
            }
        },
    );
    let boom = Method::new(
        "boom",
        |t| *t == T::Boom,
        |_cx: &mut dyn Context<Toy>, _t, _p| panic!("kaboom"),
    );
    Toy { methods: vec![root, sub, spin, boom] }
}

/// Picks the first candidate and samples commands from the model.
struct Sim {
    rng: Rng,
    depth: u32,
    max: u32,
    retries: bool,
}

impl Live<Toy> for Sim {
    fn retries_failures(&self) -> bool {
        self.retries
    }
    fn choose(&mut self, _t: &T, _c: &[Instance<Toy>], _s: &S) -> Result<usize, AbortKind> {
        self.depth += 1;
        if self.depth > self.max {
            return Err(AbortKind::Depth);
        }
        Ok(0)
    }
    fn command(&mut self, d: &Toy, c: &C, s: &mut S) -> Result<Executed, AbortKind> {
        self.depth += 1;
        if self.depth > self.max {
            return Err(AbortKind::Depth);
        }
        let x = d.model(c, s, &mut self.rng);
        Ok(Executed { ok: x.ok, cost: x.cost, label: x.label })
    }
}

/// Refuses every live event: replay must not reach past the record.
struct Refuse;

impl Live<Toy> for Refuse {
    fn retries_failures(&self) -> bool {
        true
    }
    fn choose(&mut self, _t: &T, _c: &[Instance<Toy>], _s: &S) -> Result<usize, AbortKind> {
        Err(AbortKind::Stop)
    }
    fn command(&mut self, _d: &Toy, _c: &C, _s: &mut S) -> Result<Executed, AbortKind> {
        Err(AbortKind::Stop)
    }
}

fn sim(max: u32, retries: bool) -> Sim {
    Sim { rng: Rng::seed(1), depth: 0, max, retries }
}

#[test]
fn a_recorded_run_replays_to_the_same_end_without_live_events() {
    let d = toy();
    let u = Utility::efficiency();
    let start = S { log: vec![], fails_left: 1 };
    let fresh = Record::new(T::Root, start.clone());
    let mut r = Runner::new(&d, &u, &fresh, &start, Seconds::ZERO, sim(100, true)).recording(true);
    assert_eq!(r.run(), Ended::Done(Ok(())));
    let final_state = r.state().clone();
    // One failure, retried with the same instance (retries 1), then sub(2).
    assert_eq!(final_state.log, vec![11, 99, 21]);
    let tail = r.take_tail();
    let record = Record { root: T::Root, start: Arc::new(start.clone()), entries: tail };
    let chooses = record.entries.iter().filter(|e| matches!(e, Entry::Choose(_))).count();
    assert_eq!(chooses, 4, "root, sub(1) twice (retry), sub(2): {:?}", record.entries);
    let mut replay = Runner::new(&d, &u, &record, &final_state, Seconds(34.0), Refuse);
    assert_eq!(replay.run(), Ended::Done(Ok(())));
    assert!(replay.reached_frontier());
    assert_eq!(replay.state(), &final_state);
    // Efficiency over the replayed commands: 1 + 11 + 21.
    assert!((replay.value(&Ended::Done(Ok(()))) - 1.0 / 33.0).abs() < 1e-12);
}

#[test]
fn without_retries_a_live_failure_propagates_and_with_them_the_next_instance_runs() {
    let d = toy();
    let u = Utility::success_ratio();
    let start = S { log: vec![], fails_left: 2 };
    let fresh = Record::new(T::Sub(3), start.clone());
    let mut r = Runner::new(&d, &u, &fresh, &start, Seconds::ZERO, sim(100, false));
    assert_eq!(r.run(), Ended::Done(Err(Fail::Command)));
    let mut r = Runner::new(&d, &u, &fresh, &start, Seconds::ZERO, sim(100, true));
    assert_eq!(r.run(), Ended::Done(Ok(())));
    // Instance 1 failed twice (its retry count is 1), then instance 2.
    assert_eq!(r.state().log, vec![32]);
}

#[test]
fn a_body_that_diverges_from_its_record_is_named() {
    let d = toy();
    let u = Utility::efficiency();
    let start = S::default();
    let mut record = Record::new(T::Root, start.clone());
    record.entries = vec![
        Entry::Task(T::Root),
        Entry::Choose(MethodInstance { method: MethodId(0), params: 0 }),
        Entry::Task(T::Sub(7)),
    ];
    let mut r = Runner::new(&d, &u, &record, &start, Seconds::ZERO, Refuse);
    assert_eq!(r.run(), Ended::Aborted(AbortKind::Diverged));
    let div = r.divergence().expect("divergence recorded");
    assert_eq!(div.method, "root");
    assert_eq!(div.entry, 2);
    assert!(div.to_string().contains("Sub(1)"), "{div}");
    // Nothing ran before the root's own body.
    assert_eq!(div.previous, None);
}

#[test]
fn depth_cut_off_adds_the_heuristic_and_is_not_a_failure() {
    let d = toy();
    let u = Utility::efficiency();
    let start = S::default();
    let fresh = Record::new(T::Root, start.clone());
    let mut r = Runner::new(&d, &u, &fresh, &start, Seconds::ZERO, sim(3, false));
    let ended = r.run();
    assert_eq!(ended, Ended::Aborted(AbortKind::Depth));
    // root choice, sub(1) choice, step 11: cut at the 4th event inside
    // sub(2)'s choice; efficiency combines with the heuristic as e (+) h.
    let (e, h) = (1.0 / 11.0, 100.0);
    assert!((r.value(&ended) - e * h / (e + h)).abs() < 1e-9);
}

#[test]
fn the_heuristic_is_told_the_root_task_and_the_task_at_the_cut() {
    let d = toy();
    let start = S::default();
    assert_eq!(d.heuristic(&T::Root, &T::Sub(2), &start), 100.0);
    // The same innermost task under another root: another value.
    let u = Utility::success_ratio();
    let fresh = Record::new(T::Sub(2), start.clone());
    let mut r = Runner::new(&d, &u, &fresh, &start, Seconds::ZERO, sim(1, false));
    let ended = r.run();
    assert_eq!(ended, Ended::Aborted(AbortKind::Depth));
    let whole = Record::new(T::Root, start.clone());
    let mut root = Runner::new(&d, &u, &whole, &start, Seconds::ZERO, sim(3, false));
    let cut_in_root = root.run();
    assert!(r.value(&ended) != root.value(&cut_in_root), "the root changes the heuristic's value");
}

#[test]
fn a_body_that_swallows_aborts_and_loops_is_stopped_by_the_step_budget() {
    let d = toy();
    let u = Utility::success_ratio();
    let start = S::default();
    let fresh = Record::new(T::Spin, start.clone());
    let mut r =
        Runner::new(&d, &u, &fresh, &start, Seconds::ZERO, sim(5, false)).step_budget(10_000);
    // The depth cut comes first; the body keeps looping; the budget stops it
    // but the run still counts as the cut-off it was.
    assert_eq!(r.run(), Ended::Aborted(AbortKind::Depth));
    let mut r =
        Runner::new(&d, &u, &fresh, &start, Seconds::ZERO, sim(1_000_000, false)).step_budget(500);
    assert_eq!(r.run(), Ended::Aborted(AbortKind::Steps));
}

#[test]
fn a_panicking_body_fails_its_method_and_is_reported() {
    let d = toy();
    let u = Utility::success_ratio();
    let start = S::default();
    let fresh = Record::new(T::Boom, start.clone());
    let mut r = Runner::new(&d, &u, &fresh, &start, Seconds::ZERO, sim(10, true));
    assert_eq!(r.run(), Ended::Done(Err(Fail::Panicked)));
    assert_eq!(r.panics().len(), 1);
    assert_eq!(r.panics()[0].method, "boom");
    assert_eq!(r.panics()[0].message, "kaboom");
}

#[test]
fn the_refinement_tree_shows_retries_and_failures() {
    let d = toy();
    let u = Utility::efficiency();
    let start = S { log: vec![], fails_left: 1 };
    let fresh = Record::new(T::Root, start.clone());
    let mut r = Runner::new(&d, &u, &fresh, &start, Seconds::ZERO, sim(100, true)).recording(true);
    r.run();
    let record = Record { root: T::Root, start: Arc::new(start.clone()), entries: r.take_tail() };
    let tree = crate::refinement_tree(&record);
    assert_eq!(tree.ok, Some(true));
    assert_eq!(tree.attempts.len(), 1);
    let steps = &tree.attempts[0].steps;
    assert_eq!(steps.len(), 2, "sub(1) and sub(2)");
    let crate::Step::Task(sub1) = &steps[0] else { panic!("expected a task") };
    assert_eq!(sub1.attempts.len(), 2, "one failure, one retry");
    assert_eq!(sub1.attempts[0].ok, Some(false));
    assert_eq!(sub1.attempts[1].ok, Some(true));
    // root, its attempt, sub(1) + 2 attempts + 2 commands, sub(2) + attempt + command
    assert_eq!(tree.size(), 10);
    let text = crate::render_text(&d, &tree);
    assert!(text.contains("(attempt 2) [ok]"), "{text}");
    assert!(text.contains("Step(11) [FAILED]"), "{text}");
}

/// The root's record cut where sub(2) is asked for: sub(1) (a failed
/// attempt, then its retry) is complete behind the frontier.
fn cut_at_sub2(d: &Toy, u: &Utility) -> (Record<Toy>, S) {
    let start = S { log: vec![], fails_left: 1 };
    let fresh = Record::new(T::Root, start.clone());
    let mut r = Runner::new(d, u, &fresh, &start, Seconds::ZERO, sim(100, true)).recording(true);
    assert_eq!(r.run(), Ended::Done(Ok(())));
    let mut entries = r.take_tail();
    let at = entries.iter().position(|e| matches!(e, Entry::Task(T::Sub(2)))).expect("sub(2)");
    entries.truncate(at + 1);
    let record = Record { root: T::Root, start: Arc::new(start), entries };
    (record, S { log: vec![11, 99], fails_left: 0 })
}

#[test]
fn a_completed_sub_task_is_replayed_once_then_skipped_with_the_same_results() {
    let (d, u) = (toy(), Utility::efficiency());
    let (record, now) = cut_at_sub2(&d, &u);
    let mut r = Runner::new(&d, &u, &record, &now, Seconds(13.0), sim(100, true));
    let before = SUB_BODIES.with(|n| n.get());
    let first = r.run();
    let once = (r.value(&first), r.state().clone(), r.steps.get(), r.earned(), r.time());
    // sub(1)'s two attempts replayed, sub(2) live.
    assert_eq!(SUB_BODIES.with(|n| n.get()) - before, 3);
    assert!(matches!(r.spans[2], skip::Span::Skip { .. }), "{:?}", r.spans);
    assert!(matches!(r.spans[0], skip::Span::Replay), "the root reaches the frontier");
    for _ in 0..3 {
        let before = SUB_BODIES.with(|n| n.get());
        r.live.depth = 0;
        let again = r.run();
        assert_eq!(again, first);
        let twice = (r.value(&again), r.state().clone(), r.steps.get(), r.earned(), r.time());
        assert_eq!(twice.0.to_bits(), once.0.to_bits());
        assert_eq!((&twice.1, twice.2, twice.3, twice.4), (&once.1, once.2, once.3, once.4));
        assert_eq!(SUB_BODIES.with(|n| n.get()) - before, 1, "only sub(2) runs");
    }
}

#[test]
fn a_skip_that_would_pass_the_step_budget_replays_and_stops_where_it_always_did() {
    let (d, u) = (toy(), Utility::efficiency());
    let (record, now) = cut_at_sub2(&d, &u);
    for budget in 1..=16 {
        let mut fresh =
            Runner::new(&d, &u, &record, &now, Seconds(13.0), sim(100, true)).step_budget(budget);
        let want = fresh.run();
        let mut warmed = Runner::new(&d, &u, &record, &now, Seconds(13.0), sim(100, true));
        warmed.run();
        let mut warmed = warmed.step_budget(budget);
        warmed.live.depth = 0;
        let got = warmed.run();
        assert_eq!(got, want, "budget {budget}");
        assert_eq!(warmed.value(&got).to_bits(), fresh.value(&want).to_bits(), "budget {budget}");
        assert_eq!(warmed.state(), fresh.state(), "budget {budget}");
    }
}
