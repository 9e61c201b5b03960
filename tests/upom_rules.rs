//! The rules of the UPOM planner, one at a time: untried children first,
//! UCB1, running means, the depth cut-off and its heuristic, budgets and
//! settings, determinism, the fallback, aborts that are not failures,
//! caught panics, and saved decisions.

mod common;

use common::{answer_json, close, command_entry, reward_sum, settings, unique_temp_path};
use opmodel::{
    Context, Decay, Domain, Entry, Label, Method, MethodId, MethodInstance, Outcome, Record, Rng,
    Sampled, Seconds, Utility,
};
use serde::{Deserialize, Serialize};
use upom::{plan, Answer, Decision, PlanError, RolloutEnd, Settings};

// ---------------------------------------------------------------------------
// A bench domain: one task per rule under test.

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
enum Task {
    /// `k` candidates, each running one deterministic command `Run(i)`.
    Pick(u32),
    /// `k` candidates with stochastic costs and failures.
    Noisy(u32),
    /// Endless recursion: a step, then the next level.
    Walk(u32),
    /// A body that catches a command failure and "recovers" by collecting.
    Guarded,
    /// A body that catches a sub-task failure and "recovers" by collecting.
    SubGuarded,
    /// A sub-task whose only command fails.
    Sub,
    /// A body that ignores every error and issues commands forever.
    Stubborn,
    /// A body that reads the state forever.
    Spin,
    /// One method panics, the other succeeds.
    Boom,
    /// One method's command model panics, the other succeeds.
    BoomModel,
    /// `k` candidates that all fail, except the one numbered `survivor`.
    Doomed { k: u32, survivor: u32 },
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
enum Cmd {
    Run(u32),
    Noisy(u32),
    Step,
    Risky,
    Collect,
    Fail,
    Explode,
}

#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
struct State {
    steps: u32,
    charge: f64,
}

struct Bench {
    /// Cost of `Run(i)`.
    costs: Vec<f64>,
    /// Success probability of `Step`.
    step_ok: f64,
    /// Whether `Walk` has a heuristic.
    walk_heuristic: bool,
    methods: Vec<Method<Bench>>,
}

fn upto(k: u32, out: &mut Vec<u32>) {
    out.extend(0..k);
}

impl Bench {
    fn new(costs: Vec<f64>) -> Bench {
        let methods = vec![
            Method::new(
                "pick",
                |t| matches!(t, Task::Pick(_)),
                |cx: &mut dyn Context<Bench>, _t, p: &u32| cx.command(Cmd::Run(*p)),
            )
            .params(|t, _s, out| {
                if let Task::Pick(k) = t {
                    upto(*k, out)
                }
            }),
            Method::new(
                "noisy",
                |t| matches!(t, Task::Noisy(_)),
                |cx: &mut dyn Context<Bench>, _t, p: &u32| {
                    cx.command(Cmd::Noisy(*p))?;
                    cx.command(Cmd::Noisy(*p))
                },
            )
            .params(|t, _s, out| {
                if let Task::Noisy(k) = t {
                    upto(*k, out)
                }
            }),
            Method::new("walk", |t| matches!(t, Task::Walk(_)), walk)
                .params(|_t, _s, out| upto(2, out)),
            Method::new(
                "guarded",
                |t| *t == Task::Guarded,
                |cx: &mut dyn Context<Bench>, _t, _p: &u32| -> Outcome {
                    if cx.command(Cmd::Risky).is_err() {
                        // "Recovery" that earns a reward, if it is allowed to run.
                        let _ = cx.command(Cmd::Collect);
                    }
                    Ok(())
                },
            )
            .params(|_t, _s, out| upto(2, out)),
            Method::new(
                "sub_guarded",
                |t| *t == Task::SubGuarded,
                |cx: &mut dyn Context<Bench>, _t, _p: &u32| -> Outcome {
                    if cx.task(Task::Sub).is_err() {
                        let _ = cx.command(Cmd::Collect);
                    }
                    Ok(())
                },
            )
            .params(|_t, _s, out| upto(2, out)),
            Method::new(
                "sub",
                |t| *t == Task::Sub,
                |cx: &mut dyn Context<Bench>, _t, _p: &u32| cx.command(Cmd::Risky),
            ),
            Method::new(
                "stubborn",
                |t| *t == Task::Stubborn,
                |cx: &mut dyn Context<Bench>, _t, _p: &u32| -> Outcome {
                    loop {
                        let _ = cx.command(Cmd::Step);
                    }
                },
            )
            .params(|_t, _s, out| upto(2, out)),
            Method::new(
                "spin",
                |t| *t == Task::Spin,
                |cx: &mut dyn Context<Bench>, _t, _p: &u32| -> Outcome {
                    loop {
                        let _ = cx.state();
                    }
                },
            )
            .params(|_t, _s, out| upto(2, out)),
            Method::new(
                "exploding",
                |t| *t == Task::Boom,
                |_cx: &mut dyn Context<Bench>, _t, _p: &u32| -> Outcome {
                    panic!("boom in the body")
                },
            ),
            Method::new(
                "steady",
                |t| matches!(t, Task::Boom | Task::BoomModel),
                |cx: &mut dyn Context<Bench>, _t, _p: &u32| cx.command(Cmd::Run(0)),
            ),
            Method::new(
                "shaky",
                |t| *t == Task::BoomModel,
                |cx: &mut dyn Context<Bench>, _t, _p: &u32| cx.command(Cmd::Explode),
            ),
            Method::new(
                "doomed",
                |t| matches!(t, Task::Doomed { .. }),
                |cx: &mut dyn Context<Bench>, t, p: &u32| match t {
                    Task::Doomed { survivor, .. } if survivor == p => cx.command(Cmd::Run(0)),
                    _ => cx.command(Cmd::Fail),
                },
            )
            .params(|t, _s, out| {
                if let Task::Doomed { k, .. } = t {
                    upto(*k, out)
                }
            }),
        ];
        Bench { costs, step_ok: 1.0, walk_heuristic: true, methods }
    }

    fn id(&self, name: &str) -> MethodId {
        let i = self.methods.iter().position(|m| m.name() == name).expect("a method of the bench");
        MethodId(i as u16)
    }
}

fn walk(cx: &mut dyn Context<Bench>, t: &Task, _p: &u32) -> Outcome {
    let Task::Walk(level) = t else { unreachable!("walk refines Walk only") };
    cx.command(Cmd::Step)?;
    cx.task(Task::Walk(level + 1))
}

impl Domain for Bench {
    type State = State;
    type Task = Task;
    type Command = Cmd;
    type Params = u32;
    type Observation = State;

    fn methods(&self) -> &[Method<Self>] {
        &self.methods
    }

    fn model(&self, command: &Cmd, state: &mut State, rng: &mut Rng) -> Sampled {
        match command {
            Cmd::Run(i) => Sampled::success(self.costs[*i as usize]),
            Cmd::Noisy(i) => {
                let p = [0.9, 0.6, 0.8][*i as usize % 3];
                let cost = rng.uniform(1.0, 2.0 + *i as f64);
                if rng.chance(p) {
                    let label = if cost < 1.5 + *i as f64 / 2.0 { 2 } else { 3 };
                    Sampled::success(cost).labelled(Label(label))
                } else {
                    Sampled::failure(cost)
                }
            }
            Cmd::Step => {
                if rng.chance(self.step_ok) {
                    state.steps += 1;
                    state.charge -= 0.1;
                    Sampled::success(1.0 / 3.0 + state.charge.abs())
                } else {
                    Sampled::failure(0.7)
                }
            }
            Cmd::Risky | Cmd::Fail => Sampled::failure(1.0),
            Cmd::Collect => Sampled::success(1.0),
            Cmd::Explode => panic!("boom in the model"),
        }
    }

    fn reward(&self, command: &Cmd, ok: bool, _after: &State) -> f64 {
        match (command, ok) {
            (Cmd::Collect, true) => 10.0,
            (Cmd::Step, true) => 1.0,
            _ => 0.0,
        }
    }

    fn observe(&self, state: &mut State, seen: &State) {
        *state = seen.clone();
    }

    fn heuristic(&self, _root: &Task, task: &Task, state: &State) -> f64 {
        match task {
            Task::Walk(level) if self.walk_heuristic => {
                1000.0 + 10.0 * *level as f64 + state.steps as f64
            }
            Task::Guarded | Task::SubGuarded | Task::Sub => 0.25,
            Task::Stubborn => 0.5,
            _ => 0.0,
        }
    }
}

fn bench() -> Bench {
    Bench::new(vec![10.0 / 3.0, 10.0 / 9.0, 10.0 / 6.0, 2.0])
}

fn fresh(task: Task) -> Decision<Bench> {
    Decision::fresh(task, State::default())
}

fn recorded(s: Settings) -> Settings {
    Settings { record_rollouts: true, ..s }
}

fn run(
    domain: &Bench,
    utility: &Utility,
    decision: &Decision<Bench>,
    s: &Settings,
) -> Answer<Bench> {
    match plan(domain, utility, decision, s) {
        Ok(a) => a,
        Err(e) => panic!("plan failed: {e}"),
    }
}

// ---------------------------------------------------------------------------
// Untried children first.

#[test]
fn k_rollouts_visit_each_of_k_candidates_once() {
    let d = bench();
    for k in 1..=4u32 {
        for seed in 0..20 {
            let a = run(
                &d,
                &Utility::efficiency(),
                &fresh(Task::Pick(k)),
                &recorded(settings(k, seed)),
            );
            assert_eq!(a.candidates.len(), k as usize);
            for (i, c) in a.candidates.iter().enumerate() {
                assert_eq!(
                    c.visits, 1,
                    "k = {k}, seed {seed}: candidate {i} has {} visits",
                    c.visits
                );
            }
            let mut choices: Vec<u32> = a.records.iter().map(|r| r.choice).collect();
            choices.sort_unstable();
            assert_eq!(
                choices,
                (0..k).collect::<Vec<_>>(),
                "seed {seed}: the first k rollouts try every candidate"
            );
        }
    }
}

#[test]
fn the_first_pick_is_uniform_among_untried_candidates() {
    let d = bench();
    let k = 4u32;
    let seeds = 800u64;
    let mut first = [0u32; 4];
    let mut second = [[0u32; 4]; 4];
    for seed in 0..seeds {
        let a =
            run(&d, &Utility::efficiency(), &fresh(Task::Pick(k)), &recorded(settings(2, seed)));
        let (c0, c1) = (a.records[0].choice as usize, a.records[1].choice as usize);
        assert_ne!(c0, c1, "the second rollout must pick an untried candidate");
        first[c0] += 1;
        second[c0][c1] += 1;
    }
    // Expected 200 each (sd about 12): a wide band that a biased pick
    // (e.g. always the first, or never the last) cannot meet.
    for (i, &n) in first.iter().enumerate() {
        assert!(
            (140..=260).contains(&n),
            "candidate {i} was the first pick {n} times of {seeds}: {first:?}"
        );
    }
    // The second pick spreads over the three untried ones as well.
    let mut pairs_seen = 0;
    for (i, row) in second.iter().enumerate() {
        for (j, &n) in row.iter().enumerate() {
            if i != j && n > 0 {
                pairs_seen += 1;
            }
        }
    }
    assert_eq!(pairs_seen, 12, "every ordered pair of distinct first picks occurs: {second:?}");
}

// ---------------------------------------------------------------------------
// UCB1.

#[test]
fn ucb_is_q_plus_c_sqrt_ln_total_over_visits() {
    for &(q, n, total, c) in &[
        (0.5, 3u32, 10u64, 2.0),
        (0.0, 1, 2, 2.0),
        (1.25, 7, 100, 0.5),
        (0.3, 40, 41, 0.0),
        (-2.0, 2, 5000, 1.0),
    ] {
        let want = q + c * ((total as f64).ln() / n as f64).sqrt();
        let got = upom::ucb(q, n, total, c);
        assert!((got - want).abs() <= 1e-12, "ucb({q}, {n}, {total}, {c}) = {got}, want {want}");
    }
    // More visits, less bonus; more total visits, more bonus.
    assert!(upom::ucb(0.0, 2, 10, 2.0) > upom::ucb(0.0, 3, 10, 2.0));
    assert!(upom::ucb(0.0, 2, 20, 2.0) > upom::ucb(0.0, 2, 10, 2.0));
}

/// The visit sequence UCB1 (ties to the lowest index) makes over arms whose
/// utilities are constants, after each arm was tried once.
fn ucb1_sequence(u: &[f64], budget: usize, c: f64) -> (Vec<usize>, Vec<u32>) {
    let k = u.len();
    let mut n = vec![1u32; k];
    let mut q = u.to_vec();
    let mut seq = Vec::new();
    for _ in k..budget {
        let total: u64 = n.iter().map(|&x| x as u64).sum();
        let mut best = (0, f64::NEG_INFINITY);
        for i in 0..k {
            let v = q[i] + c * ((total as f64).ln() / n[i] as f64).sqrt();
            if v > best.1 {
                best = (i, v);
            }
        }
        let i = best.0;
        q[i] = (u[i] + n[i] as f64 * q[i]) / (n[i] as f64 + 1.0);
        n[i] += 1;
        seq.push(i);
    }
    (seq, n)
}

#[test]
fn after_every_child_was_tried_the_picks_follow_ucb1() {
    let d = bench();
    let u: Vec<f64> = d.costs.iter().map(|c| 1.0 / c).collect();
    let k = u.len();
    for &c in &[0.05, 0.25, 1.0, 2.0] {
        for budget in k..=30 {
            let (seq, visits) = ucb1_sequence(&u, budget, c);
            let s = Settings { exploration: c, ..recorded(settings(budget as u32, budget as u64)) };
            let a = run(&d, &Utility::efficiency(), &fresh(Task::Pick(k as u32)), &s);
            let got: Vec<u32> = a.candidates.iter().map(|x| x.visits).collect();
            assert_eq!(got, visits, "C = {c}, {budget} rollouts: visits per candidate");
            let picks: Vec<usize> = a.records[k..].iter().map(|r| r.choice as usize).collect();
            assert_eq!(picks, seq, "C = {c}, {budget} rollouts: picks after the untried phase");
            for (i, x) in a.candidates.iter().enumerate() {
                assert!(
                    close(x.q, u[i], 1e-12),
                    "C = {c}: Q of candidate {i} is {}, its utility is {}",
                    x.q,
                    u[i]
                );
            }
        }
    }
    // With C = 0 the planner is greedy: after the untried phase it only
    // visits the best candidate (index 1, utility 0.9).
    let s = Settings { exploration: 0.0, ..settings(30, 5) };
    let a = run(&d, &Utility::efficiency(), &fresh(Task::Pick(4)), &s);
    let got: Vec<u32> = a.candidates.iter().map(|x| x.visits).collect();
    assert_eq!(got, vec![1, 27, 1, 1]);
    assert_eq!(a.chosen_index, 1);
}

// ---------------------------------------------------------------------------
// Running means.

#[test]
fn q_is_the_mean_utility_of_the_rollouts_that_chose_the_candidate() {
    let d = bench();
    for &(seed, workers) in &[(1u64, 1usize), (2, 1), (3, 2)] {
        let s = Settings { workers, ..recorded(settings(600, seed)) };
        let a = run(&d, &Utility::efficiency(), &fresh(Task::Noisy(3)), &s);
        assert_eq!(a.records.len(), 600);
        let mut distinct = std::collections::BTreeSet::new();
        for (i, c) in a.candidates.iter().enumerate() {
            let us: Vec<f64> =
                a.records.iter().filter(|r| r.choice as usize == i).map(|r| r.utility).collect();
            assert_eq!(c.visits as usize, us.len(), "seed {seed}: visits of candidate {i}");
            assert!(!us.is_empty());
            let mean = us.iter().sum::<f64>() / us.len() as f64;
            assert!(
                close(c.q, mean, 1e-9),
                "seed {seed}: Q of candidate {i} is {}, mean of its rollouts {mean}",
                c.q
            );
            for u in &us {
                distinct.insert(u.to_bits());
            }
        }
        assert!(
            distinct.len() > 50,
            "the domain is stochastic: {} distinct utilities",
            distinct.len()
        );
        assert!(a.records.iter().any(|r| r.end == RolloutEnd::Failure && r.utility == 0.0));
        let best =
            a.candidates
                .iter()
                .enumerate()
                .fold(0, |b, (i, c)| if c.q > a.candidates[b].q { i } else { b });
        assert_eq!(a.chosen_index, best, "the recommendation is the candidate with the highest Q");
        assert_eq!(a.q, a.candidates[best].q);
    }
}

// ---------------------------------------------------------------------------
// Depth cut-off and heuristic.

#[test]
fn the_depth_cut_adds_the_heuristic_of_the_task_where_it_happens() {
    let d = bench();
    // Depth counts choices and commands from the decision point:
    // choose Walk(0), Step, choose Walk(1), Step, ...
    // depth 7: three steps done, cut at the fourth step inside Walk(3):
    //   3 rewards + h(Walk(3), 3 steps) = 3 + 1000 + 30 + 3.
    // depth 8: four steps done, cut at the choice for Walk(4):
    //   4 rewards + h(Walk(4), 4 steps) = 4 + 1000 + 40 + 4.
    for &(depth, want) in &[(7u32, 1036.0), (8, 1048.0), (1, 1000.0 + 0.0 + 0.0)] {
        let s = Settings { depth, ..recorded(settings(20, 3)) };
        let a = run(&d, &reward_sum(), &fresh(Task::Walk(0)), &s);
        assert_eq!(a.rollouts, 20);
        for r in &a.records {
            assert_eq!(r.end, RolloutEnd::DepthCut, "depth {depth}");
            assert!(
                close(r.utility, want, 1e-12),
                "depth {depth}: rollout utility {}, want {want}",
                r.utility
            );
        }
        for c in &a.candidates {
            assert!(close(c.q, want, 1e-12), "depth {depth}: Q {}, want {want}", c.q);
        }
    }
}

/// `s` with `depth_cut` set by its name in settings files (as a scenario's
/// `[planner] depth_cut` reads it).
fn with_depth_cut(s: Settings, cut: &str) -> Settings {
    let mut v = serde_json::to_value(&s).expect("settings serialise");
    v["depth_cut"] = serde_json::Value::String(cut.into());
    serde_json::from_value(v).expect("depth_cut is a setting")
}

#[test]
fn under_task_entry_only_entering_a_task_is_cut_as_in_the_reference() {
    let d = bench();
    // Commands count, but only a choice checks the count: at depth 7 the
    // Step inside Walk(3) (step 8) runs, and the choice for Walk(4) (step
    // 9) is cut: 4 rewards + h(Walk(4), 4 steps) = 4 + 1000 + 40 + 4, where
    // any_step cuts at the Step (1036, the test above).
    for depth in [7u32, 8] {
        let s = with_depth_cut(Settings { depth, ..recorded(settings(20, 3)) }, "task_entry");
        let a = run(&d, &reward_sum(), &fresh(Task::Walk(0)), &s);
        for r in &a.records {
            assert_eq!(r.end, RolloutEnd::DepthCut, "depth {depth}");
            assert!(close(r.utility, 1048.0, 1e-12), "depth {depth}: utility {}", r.utility);
        }
    }
    let any = with_depth_cut(Settings { depth: 7, ..recorded(settings(20, 3)) }, "any_step");
    assert_eq!(
        any,
        Settings { depth: 7, ..recorded(settings(20, 3)) },
        "today's rule, the default"
    );
    // A body that only runs commands is never cut under task entry: the
    // step budget stops it (a failure), where any_step cuts it.
    let s = Settings { depth: 4, step_budget: 200, ..recorded(settings(10, 1)) };
    for (cut, end) in [("any_step", RolloutEnd::DepthCut), ("task_entry", RolloutEnd::StepBudget)] {
        let a = run(&d, &reward_sum(), &fresh(Task::Stubborn), &with_depth_cut(s.clone(), cut));
        assert!(a.records.iter().all(|r| r.end == end), "{cut}: {:?}", a.records[0].end);
    }
}

fn walk_prefix(d: &Bench, levels: u32) -> Decision<Bench> {
    let mut record = Record::new(Task::Walk(0), State::default());
    let mut state = State::default();
    for level in 0..levels {
        record.entries.push(Entry::Task(Task::Walk(level)));
        record.entries.push(Entry::Choose(MethodInstance { method: d.id("walk"), params: 0 }));
        state.steps += 1;
        record.entries.push(command_entry(
            Cmd::Step,
            true,
            1.0,
            1.0,
            (level + 1) as f64,
            state.clone(),
        ));
    }
    record.entries.push(Entry::Task(Task::Walk(levels)));
    Decision { record, state, time: Seconds(levels as f64), others: Vec::new() }
}

#[test]
fn replayed_steps_do_not_count_toward_the_depth() {
    let d = bench();
    // 20 recorded levels: 61 entries, 20 commands, far more than depth 5.
    let decision = walk_prefix(&d, 20);
    assert!(decision.record.entries.len() > 60);
    let s = Settings { depth: 5, ..recorded(settings(30, 1)) };
    let a = run(&d, &reward_sum(), &decision, &s);
    assert_eq!(a.rollouts, 30);
    assert_eq!(a.candidates.len(), 2);
    assert!(a.candidates.iter().all(|c| c.visits > 0));
    // Live: choose Walk(20), Step, choose Walk(21), Step, choose Walk(22),
    // cut at its Step: 20 recorded + 2 simulated rewards, plus
    // h(Walk(22), 22 steps) = 1000 + 220 + 22.
    let want = 22.0 + 1242.0;
    for r in &a.records {
        assert_eq!(r.end, RolloutEnd::DepthCut);
        assert!(close(r.utility, want, 1e-12), "rollout utility {}, want {want}", r.utility);
    }
}

// ---------------------------------------------------------------------------
// Budgets and settings.

#[test]
fn the_rollout_budget_is_respected_exactly() {
    let d = bench();
    for &(n, workers) in &[(1u32, 1usize), (2, 1), (7, 1), (100, 1), (2, 2), (7, 2), (101, 2)] {
        let s = Settings { workers, ..recorded(settings(n, 9)) };
        let a = run(&d, &Utility::efficiency(), &fresh(Task::Noisy(3)), &s);
        assert_eq!(a.rollouts, n, "{n} rollouts over {workers} workers");
        assert_eq!(a.records.len(), n as usize);
        assert_eq!(a.candidates.iter().map(|c| c.visits).sum::<u32>(), n);
    }
}

/// Engine bug: with fewer rollouts than workers, a worker with a zero quota
/// sees no candidate and the whole call fails with `NoCandidates`.
#[test]
fn fewer_rollouts_than_workers_still_answers() {
    let d = bench();
    let s = Settings { workers: 2, ..settings(1, 0) };
    match plan(&d, &Utility::efficiency(), &fresh(Task::Pick(3)), &s) {
        Ok(a) => {
            assert_eq!(a.rollouts, 1);
            assert_eq!(a.candidates.len(), 3);
            assert_eq!(a.candidates.iter().map(|c| c.visits).sum::<u32>(), 1);
        }
        Err(e) => {
            panic!("1 rollout over 2 workers: expected an answer, got the error `{e}` ({e:?})")
        }
    }
}

#[test]
fn a_deadline_alone_is_a_budget() {
    let d = bench();
    for workers in [1usize, 2] {
        let s = Settings { rollouts: None, deadline_s: Some(0.05), workers, ..Settings::default() };
        let a = run(&d, &Utility::efficiency(), &fresh(Task::Noisy(3)), &s);
        assert!(a.rollouts >= workers as u32, "{workers} workers: {} rollouts", a.rollouts);
        assert_eq!(a.candidates.iter().map(|c| c.visits).sum::<u32>(), a.rollouts);
        assert!(a.found_utility);
    }
}

/// A clock that moves `step` seconds every time it is read: the planner's
/// stop rule can then be checked exactly, with no timing.
struct Ticking {
    reads: std::sync::atomic::AtomicU64,
    step: f64,
}

impl Ticking {
    fn new(step: f64) -> Self {
        Ticking { reads: std::sync::atomic::AtomicU64::new(0), step }
    }
}

impl upom::Clock for Ticking {
    fn now_s(&self) -> f64 {
        self.reads.fetch_add(1, std::sync::atomic::Ordering::Relaxed) as f64 * self.step
    }
}

#[test]
fn the_deadline_stops_the_call_on_its_clock() {
    let d = bench();
    let task = fresh(Task::Noisy(3));
    // One read at the start, one before every rollout after the first: with
    // a tick of 1 s and a deadline of 10 s, exactly 10 rollouts run.
    let s = Settings { rollouts: Some(1_000), deadline_s: Some(10.0), ..settings(1_000, 3) };
    let a = upom::plan_with_clock(&d, &Utility::efficiency(), &task, &s, &Ticking::new(1.0))
        .expect("plans");
    assert_eq!(a.rollouts, 10, "the deadline, not the budget, ended the call");
    assert_eq!(a.candidates.iter().map(|c| c.visits).sum::<u32>(), 10);
    assert!(a.found_utility, "the best so far is answered");
    // The budget ends it first when it is smaller.
    let s = Settings { rollouts: Some(4), ..s };
    let a = upom::plan_with_clock(&d, &Utility::efficiency(), &task, &s, &Ticking::new(1.0))
        .expect("plans");
    assert_eq!(a.rollouts, 4);
    // A deadline already passed still gets one rollout, and an answer.
    let s = Settings { rollouts: None, deadline_s: Some(1e-9), ..s };
    let a = upom::plan_with_clock(&d, &Utility::efficiency(), &task, &s, &Ticking::new(1.0))
        .expect("plans");
    assert_eq!(a.rollouts, 1);
    assert!(a.chosen_index < a.candidates.len());
    // Two workers: each runs at least one rollout, none past its deadline.
    let s = Settings { rollouts: None, deadline_s: Some(1e-9), workers: 2, ..s };
    let a = upom::plan_with_clock(&d, &Utility::efficiency(), &task, &s, &Ticking::new(1.0))
        .expect("plans");
    assert_eq!(a.rollouts, 2);
}

#[test]
fn workers_rollouts_and_deadlines_have_upper_bounds() {
    let d = bench();
    let bad = [
        Settings { workers: upom::MAX_WORKERS + 1, ..Settings::default() },
        Settings { workers: usize::MAX, ..Settings::default() },
        Settings { rollouts: Some(upom::MAX_ROLLOUTS + 1), ..Settings::default() },
        Settings { deadline_s: Some(upom::MAX_DEADLINE_S * 2.0), ..Settings::default() },
        Settings { deadline_s: Some(f64::INFINITY), ..Settings::default() },
    ];
    for s in bad {
        match plan(&d, &Utility::efficiency(), &fresh(Task::Pick(3)), &s) {
            Err(PlanError::Settings(msg)) => assert!(msg.contains(", "), "names its range: {msg}"),
            other => {
                panic!("{s:?}: expected PlanError::Settings, got {:?}", other.map(|a| a.rollouts))
            }
        }
    }
    let fine = Settings {
        workers: upom::MAX_WORKERS,
        rollouts: Some(upom::MAX_WORKERS as u32),
        ..Settings::default()
    };
    assert!(fine.problem().is_none());
}

#[test]
fn settings_that_make_no_sense_are_refused() {
    let d = bench();
    let bad = [
        ("rollouts 0", Settings { rollouts: Some(0), ..Settings::default() }),
        ("no budget", Settings { rollouts: None, deadline_s: None, ..Settings::default() }),
        ("workers 0", Settings { workers: 0, ..Settings::default() }),
        ("depth 0", Settings { depth: 0, ..Settings::default() }),
        ("negative C", Settings { exploration: -1.0, ..Settings::default() }),
        ("NaN deadline", Settings { deadline_s: Some(f64::NAN), ..Settings::default() }),
        (
            "zero deadline",
            Settings { rollouts: None, deadline_s: Some(0.0), ..Settings::default() },
        ),
    ];
    for (what, s) in bad {
        match plan(&d, &Utility::efficiency(), &fresh(Task::Pick(3)), &s) {
            Err(PlanError::Settings(msg)) => assert!(!msg.is_empty()),
            Err(e) => panic!("{what}: expected PlanError::Settings, got {e:?}"),
            Ok(_) => panic!("{what}: expected PlanError::Settings, got an answer"),
        }
    }
    // The default settings themselves are fine.
    assert!(Settings::default().problem().is_none());
}

// ---------------------------------------------------------------------------
// Determinism.

#[test]
fn the_same_seed_gives_the_same_answer() {
    let d = bench();
    for workers in [1usize, 2] {
        let s = Settings { workers, ..recorded(settings(400, 42)) };
        let a = run(&d, &Utility::efficiency(), &fresh(Task::Noisy(3)), &s);
        let b = run(&d, &Utility::efficiency(), &fresh(Task::Noisy(3)), &s);
        assert_eq!(answer_json(&a), answer_json(&b), "{workers} workers, same seed");
        if workers == 2 {
            assert!(a.records.iter().any(|r| r.worker == 0));
            assert!(a.records.iter().any(|r| r.worker == 1));
        }
    }
}

#[test]
fn different_seeds_usually_give_different_searches() {
    let d = bench();
    let base = run(&d, &Utility::efficiency(), &fresh(Task::Noisy(3)), &recorded(settings(200, 0)));
    let mut differ = 0;
    for seed in 1..=10 {
        let other =
            run(&d, &Utility::efficiency(), &fresh(Task::Noisy(3)), &recorded(settings(200, seed)));
        if answer_json(&other) != answer_json(&base) {
            differ += 1;
        }
    }
    assert!(differ >= 9, "only {differ} of 10 other seeds changed the search");
    // Two workers are two different streams, not one stream twice.
    let s = Settings { workers: 2, ..recorded(settings(200, 0)) };
    let two = run(&d, &Utility::efficiency(), &fresh(Task::Noisy(3)), &s);
    let sig = |w: u32| {
        two.records.iter().filter(|r| r.worker == w).map(|r| r.signature).collect::<Vec<_>>()
    };
    assert_ne!(sig(0), sig(1));
}

// ---------------------------------------------------------------------------
// Fallback.

#[test]
fn when_nothing_earns_utility_the_first_candidate_is_the_fallback() {
    let d = bench();
    let a = run(
        &d,
        &Utility::success_ratio(),
        &fresh(Task::Doomed { k: 3, survivor: 99 }),
        &settings(60, 4),
    );
    assert!(!a.found_utility);
    assert_eq!(a.chosen_index, 0);
    assert_eq!(a.chosen, a.candidates[0].instance);
    assert_eq!(a.q, 0.0);
    assert!(a.candidates.iter().all(|c| c.q == 0.0 && c.visits > 0));
    // Control: when the last candidate can succeed, it is recommended.
    let b = run(
        &d,
        &Utility::success_ratio(),
        &fresh(Task::Doomed { k: 3, survivor: 2 }),
        &settings(60, 4),
    );
    assert!(b.found_utility);
    assert_eq!(b.chosen_index, 2);
    assert_eq!(b.q, 1.0);
}

// ---------------------------------------------------------------------------
// Planner aborts are not failures, and runaway bodies are stopped.

#[test]
fn a_body_cannot_turn_a_depth_cut_into_a_recovery() {
    let d = bench();
    // Guarded: choose (1), Risky (2), Collect (3). SubGuarded: choose (1),
    // choose Sub (2), Risky (3), Collect (4).
    for (task, cut_depth, full_depth) in [(Task::Guarded, 1u32, 3u32), (Task::SubGuarded, 2, 4)] {
        // Deep enough: Risky really fails and the recovery earns 10.
        let s = Settings { depth: full_depth, ..recorded(settings(10, 1)) };
        let a = run(&d, &reward_sum(), &fresh(task.clone()), &s);
        for r in &a.records {
            assert_eq!(r.end, RolloutEnd::Success, "{task:?} at depth {full_depth}");
            assert_eq!(r.utility, 10.0, "{task:?} at depth {full_depth}");
        }
        // Cut at Risky: the body sees an error and tries to recover, but the
        // run is over: no reward, a depth cut with the heuristic only.
        let s = Settings { depth: cut_depth, ..recorded(settings(10, 1)) };
        let a = run(&d, &reward_sum(), &fresh(task.clone()), &s);
        for r in &a.records {
            assert_eq!(r.end, RolloutEnd::DepthCut, "{task:?} at depth {cut_depth}");
            assert_eq!(
                r.utility, 0.25,
                "{task:?} at depth {cut_depth}: the recovery must not earn"
            );
        }
        // Cut at Collect itself (one less than enough): Risky failed for
        // real, the recovery command is cut.
        let s = Settings { depth: full_depth - 1, ..recorded(settings(10, 1)) };
        let a = run(&d, &reward_sum(), &fresh(task.clone()), &s);
        for r in &a.records {
            assert_eq!(r.end, RolloutEnd::DepthCut, "{task:?} at depth {}", full_depth - 1);
            assert_eq!(r.utility, 0.25);
        }
    }
}

#[test]
fn a_body_that_ignores_the_cut_is_still_cut() {
    let d = bench();
    // choose (1), four steps (2..=5), cut at the fifth; the body keeps
    // calling: it must be stopped, and the rollout stays a depth cut.
    let s = Settings { depth: 5, ..recorded(settings(6, 2)) };
    let a = run(&d, &reward_sum(), &fresh(Task::Stubborn), &s);
    assert_eq!(a.rollouts, 6);
    for r in &a.records {
        assert_eq!(r.end, RolloutEnd::DepthCut);
        assert_eq!(r.utility, 4.0 + 0.5);
    }
}

#[test]
fn a_body_that_loops_forever_is_stopped_by_the_step_budget() {
    let d = bench();
    let s = Settings { step_budget: 500, ..recorded(settings(8, 2)) };
    let a = run(&d, &reward_sum(), &fresh(Task::Spin), &s);
    assert_eq!(a.rollouts, 8);
    for r in &a.records {
        assert_eq!(r.end, RolloutEnd::StepBudget);
        assert_eq!(r.utility, 0.0);
    }
    assert!(!a.found_utility);
}

// ---------------------------------------------------------------------------
// Panics in domain code.

#[test]
fn a_panic_in_a_body_is_caught_and_scored_as_a_failure() {
    let d = bench();
    let a = run(&d, &Utility::success_ratio(), &fresh(Task::Boom), &recorded(settings(40, 6)));
    assert_eq!(a.rollouts, 40);
    assert!(!a.panics.is_empty(), "the panic is reported");
    for p in &a.panics {
        assert_eq!(p.method, "exploding");
        assert!(p.message.contains("boom in the body"), "message: {}", p.message);
    }
    assert_eq!(a.candidates[0].q, 0.0, "the exploding candidate failed");
    assert_eq!(a.candidates[1].q, 1.0);
    assert_eq!(a.chosen_index, 1);
    for r in a.records.iter().filter(|r| r.choice == 0) {
        assert_eq!(r.end, RolloutEnd::Failure);
    }
}

#[test]
fn a_panic_in_a_command_model_is_a_failed_command() {
    let d = bench();
    let a = run(&d, &Utility::success_ratio(), &fresh(Task::BoomModel), &recorded(settings(30, 6)));
    assert_eq!(a.rollouts, 30);
    assert!(!a.panics.is_empty());
    for p in &a.panics {
        assert!(p.method.contains("Explode"), "the panic names the command: {p:?}");
        assert!(p.message.contains("boom in the model"), "message: {}", p.message);
    }
    let names: Vec<String> =
        a.candidates.iter().map(|c| opmodel::describe(&d, &c.instance)).collect();
    assert_eq!(names, vec!["steady", "shaky"]);
    assert_eq!(a.candidates[0].q, 1.0);
    assert_eq!(a.candidates[1].q, 0.0);
    assert!(a.records.iter().filter(|r| r.choice == 1).all(|r| r.end == RolloutEnd::Failure));
}

// ---------------------------------------------------------------------------
// Retries inside rollouts.

#[test]
fn rollouts_retry_failed_instances_only_when_asked() {
    let d = bench();
    let task = Task::Doomed { k: 3, survivor: 2 };
    // The reference: a failure propagates at once.
    let a = run(&d, &Utility::success_ratio(), &fresh(task.clone()), &recorded(settings(60, 1)));
    let q: Vec<f64> = a.candidates.iter().map(|c| c.q).collect();
    assert_eq!(q, vec![0.0, 0.0, 1.0]);
    // Like the actor: a failed instance is dropped and another one tried,
    // so every rollout ends up at the survivor and succeeds.
    let s = Settings { simulate_retries: true, ..recorded(settings(60, 1)) };
    let b = run(&d, &Utility::success_ratio(), &fresh(task), &s);
    assert!(b.records.iter().all(|r| r.end == RolloutEnd::Success), "{:?}", b.records);
    let q: Vec<f64> = b.candidates.iter().map(|c| c.q).collect();
    assert_eq!(q, vec![1.0, 1.0, 1.0]);
    assert_eq!(
        b.candidates.iter().map(|c| c.visits).sum::<u32>(),
        60,
        "retries are not root visits"
    );
}

// ---------------------------------------------------------------------------
// Saved decisions.

/// Engine bug: `Decision::save`/`load` go through serde_json without its
/// `float_roundtrip` feature, so some floats (times, costs, state) come back
/// one ulp off and the loaded decision is not the saved one.
#[test]
fn a_saved_decision_plans_to_the_same_answer() {
    let mut d = bench();
    d.step_ok = 0.8;
    d.walk_heuristic = false;
    // A recorded prefix as an actor writes it: measured (arbitrary) costs,
    // their running sum as the time, a drifting charge in the state.
    let mut decision = walk_prefix(&d, 6);
    let mut measured = Rng::seed(18);
    let (mut t, mut charge) = (0.0, 0.0);
    for e in decision.record.entries.iter_mut() {
        if let Entry::Command(c) = e {
            let cost = measured.uniform(0.5, 3.0);
            t += cost;
            charge -= measured.uniform(0.05, 0.15);
            c.cost = Seconds(cost);
            c.reward = 0.0;
            c.time_after = Seconds(t);
            let mut s = (*c.state_after).clone();
            s.charge = charge;
            c.state_after = std::sync::Arc::new(s);
        }
    }
    decision.state.charge = charge;
    decision.time = Seconds(t);
    let utility =
        Utility::decayed(Decay { c1: 0.0, c2: 1.0, k: 0.5, eta: Seconds(1e6) }).expect("valid");
    let path = unique_temp_path("decision");
    decision.save(&path).expect("save the decision");
    let loaded = Decision::<Bench>::load(&path);
    let _ = std::fs::remove_file(&path);
    let loaded = loaded.expect("load the decision");
    let s = Settings { depth: 12, ..recorded(settings(300, 8)) };
    let a = run(&d, &utility, &decision, &s);
    let b = run(&d, &utility, &loaded, &s);
    assert!(a.found_utility);
    let stats =
        |x: &Answer<Bench>| x.candidates.iter().map(|c| (c.q, c.visits)).collect::<Vec<_>>();
    assert_eq!(
        stats(&b),
        stats(&a),
        "the loaded decision plans differently: (Q, visits) per candidate"
    );
    assert!(
        answer_json(&a) == answer_json(&b),
        "the loaded decision plans differently (rollout records)"
    );
    let times = |x: &Decision<Bench>| {
        x.record.commands().map(|c| c.time_after.0.to_bits()).collect::<Vec<_>>()
    };
    assert_eq!(times(&loaded), times(&decision), "recorded times survive the file bit for bit");
    assert_eq!(loaded.time.0.to_bits(), decision.time.0.to_bits());
    assert_eq!(loaded.state.charge.to_bits(), decision.state.charge.to_bits());
    assert_eq!(
        serde_json::to_string(&loaded).expect("json"),
        serde_json::to_string(&decision).expect("json"),
        "the loaded decision is the saved one"
    );
    // A missing file is an I/O error naming the file.
    match Decision::<Bench>::load(&path) {
        Err(PlanError::Io { path: p, .. }) => assert!(p.contains("upom-test-decision")),
        other => panic!("expected PlanError::Io, got {:?}", other.map(|_| "a decision")),
    }
}

// ---------------------------------------------------------------------------
// Tree expansion and the node cap.

#[test]
fn one_node_expansion_adds_one_node_per_rollout_and_keeps_the_root_statistics() {
    let d = bench();
    for seed in 1..=3u64 {
        let all =
            run(&d, &Utility::efficiency(), &fresh(Task::Noisy(3)), &recorded(settings(400, seed)));
        let one_settings =
            Settings { expansion: upom::Expansion::One, ..recorded(settings(400, seed)) };
        let one = run(&d, &Utility::efficiency(), &fresh(Task::Noisy(3)), &one_settings);
        assert!(one.tree_nodes <= 401, "seed {seed}: {} nodes for 400 rollouts", one.tree_nodes);
        assert!(all.tree_nodes >= one.tree_nodes, "seed {seed}: expanding all paths grows no less");
        // The root's statistics are still the running means of its rollouts.
        for (i, c) in one.candidates.iter().enumerate() {
            let us: Vec<f64> =
                one.records.iter().filter(|r| r.choice as usize == i).map(|r| r.utility).collect();
            assert_eq!(c.visits as usize, us.len());
            let mean = us.iter().sum::<f64>() / us.len().max(1) as f64;
            assert!(close(c.q, mean, 1e-9), "seed {seed}: candidate {i}");
        }
    }
}

#[test]
fn a_full_tree_stops_growing_and_rollouts_go_on() {
    let d = bench();
    let s = Settings { max_tree_nodes: 50, ..settings(500, 4) };
    let a = run(&d, &Utility::efficiency(), &fresh(Task::Noisy(3)), &s);
    assert_eq!(a.rollouts, 500);
    assert!(a.tree_nodes <= 50, "{} nodes", a.tree_nodes);
    assert_eq!(a.candidates.iter().map(|c| c.visits).sum::<u32>(), 500);
}
