//! The exact optimum of small decisions (`upom::exact`): checked against a
//! hand computation, against UPOM's estimates at 10^5 and 10^6 rollouts,
//! and used to measure UPOM's regret as its rollouts grow.
//!
//! The hand toy, a courier with three levels of tasks:
//!
//! - `Deliver` (the root): `direct` = `Reach`, then `Hand`; or
//!   `call_first` = `Call` (asks whether the door is open), `Reach`, `Hand`.
//! - `Reach`: `door` = `Pass` (not when the door is known locked); or
//!   `around` = `Detour`.
//! - `Pass`: `push` = `Push`; or `swipe` = `Swipe`.
//!
//! Commands (cost in seconds; the door starts unknown):
//!
//! | command | door unknown | door open | door locked |
//! |---|---|---|---|
//! | `Call` | 10: 0.6 open, 0.4 locked | 10 | 10 |
//! | `Push` | 10: 0.6 through (open), 0.4 fails (locked) | 10, through | 0, fails |
//! | `Swipe` | 20: 0.8 through (open), 0.2 fails (locked) | 10, through | 0, fails |
//! | `Detour` | 30, through | 30, through | 30, through |
//!
//! `Hand` (10 s) succeeds with 0.9 once through, earning 10, and fails at
//! once otherwise. Utility: Eq. 1 with c1 = c2 = 0.5 and k = ln 2 / 10 (half
//! the reward decays with a half-life of 10 s), so a reward of 10 earned at
//! t seconds is worth `5 + 5 * 2^(-t/10)`: 6.25 at 20 s, 5.625 at 30 s,
//! 5.3125 at 40 s, 5.15625 at 50 s. Failures keep what they earned (none
//! here before `Hand`) and rollouts do not retry.

mod common;

use opmodel::outcomes::{check_against_model, Branch, OutcomesError};
use opmodel::{
    Context, Decay, Domain, Entry, Instance, Label, Method, MethodId, MethodInstance, Outcome, Rng,
    Sampled, Seconds, Utility,
};
use serde::{Deserialize, Serialize};
use std::time::Instant;
use upom::exact::{self, random::RandomTree, ExactAnswer, ExactError, ExactSettings, RegretRow};
use upom::{plan, Decision, Settings};

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
enum Door {
    Unknown,
    Open,
    Locked,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct State {
    door: Door,
    through: bool,
    handed: bool,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
enum Task {
    Deliver,
    Reach,
    Pass,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
enum Cmd {
    Call,
    Push,
    Swipe,
    Detour,
    Hand,
}

/// Labels of `Call`'s two answers (both successes).
const OPEN: Label = Label(2);
const LOCKED: Label = Label(3);

/// How the toy's `outcomes` behaves: as its model, not at all, or wrongly.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Listing {
    Exact,
    None,
    /// `Call`'s probabilities add up to 1.1.
    BadSum,
}

struct Courier {
    methods: Vec<Method<Courier>>,
    listing: Listing,
    /// `call_first` forgets the door before handing over (a state write).
    forgets: bool,
}

fn deliver(cx: &mut dyn Context<Courier>, _: &Task, _: &()) -> Outcome {
    cx.task(Task::Reach)?;
    cx.command(Cmd::Hand)
}

fn call_first(cx: &mut dyn Context<Courier>, _: &Task, _: &()) -> Outcome {
    cx.command(Cmd::Call)?;
    cx.task(Task::Reach)?;
    if cx.domain().forgets {
        // A body's own write between two steps: the door is not known any more.
        cx.state_mut().door = Door::Unknown;
    }
    cx.command(Cmd::Hand)
}

impl Courier {
    fn new(listing: Listing) -> Courier {
        let on = |task: Task| move |t: &Task| *t == task;
        let methods = vec![
            Method::new("direct", on(Task::Deliver), deliver),
            Method::new("call_first", on(Task::Deliver), call_first),
            Method::<Courier>::new("door", on(Task::Reach), |cx, _, _| cx.task(Task::Pass))
                .pre(|_, _, s| s.door != Door::Locked),
            Method::<Courier>::new("around", on(Task::Reach), |cx, _, _| cx.command(Cmd::Detour)),
            Method::<Courier>::new("push", on(Task::Pass), |cx, _, _| cx.command(Cmd::Push)),
            Method::<Courier>::new("swipe", on(Task::Pass), |cx, _, _| cx.command(Cmd::Swipe)),
        ];
        Courier { methods, listing, forgets: false }
    }

    /// The outcomes of `c` in `s`: (probability, outcome, state after).
    fn table(&self, c: &Cmd, s: &State) -> Vec<(f64, Sampled, State)> {
        let with = |f: &dyn Fn(&mut State)| {
            let mut after = s.clone();
            f(&mut after);
            after
        };
        let open = |x: &mut State| x.door = Door::Open;
        let locked = |x: &mut State| x.door = Door::Locked;
        let through = |x: &mut State| {
            x.door = Door::Open;
            x.through = true;
        };
        match (c, s.door) {
            (Cmd::Call, Door::Unknown) => {
                let skew = if self.listing == Listing::BadSum { 0.1 } else { 0.0 };
                vec![
                    (0.6 + skew, Sampled::success(10.0).labelled(OPEN), with(&open)),
                    (0.4, Sampled::success(10.0).labelled(LOCKED), with(&locked)),
                ]
            }
            (Cmd::Call, _) => vec![(1.0, Sampled::success(10.0), s.clone())],
            (Cmd::Push, Door::Unknown) => vec![
                (0.6, Sampled::success(10.0), with(&through)),
                (0.4, Sampled::failure(10.0), with(&locked)),
            ],
            (Cmd::Swipe, Door::Unknown) => vec![
                (0.8, Sampled::success(20.0), with(&through)),
                (0.2, Sampled::failure(20.0), with(&locked)),
            ],
            (Cmd::Push | Cmd::Swipe, Door::Open) => {
                vec![(1.0, Sampled::success(10.0), with(&through))]
            }
            (Cmd::Push | Cmd::Swipe, Door::Locked) => {
                vec![(1.0, Sampled::failure(0.0), s.clone())]
            }
            (Cmd::Detour, _) => vec![(1.0, Sampled::success(30.0), with(&|x| x.through = true))],
            (Cmd::Hand, _) if s.through && !s.handed => vec![
                (0.9, Sampled::success(10.0), with(&|x| x.handed = true)),
                (0.1, Sampled::failure(10.0), s.clone()),
            ],
            (Cmd::Hand, _) => vec![(1.0, Sampled::failure(0.0), s.clone())],
        }
    }
}

impl Domain for Courier {
    type State = State;
    type Task = Task;
    type Command = Cmd;
    type Params = ();
    type Observation = ();

    fn methods(&self) -> &[Method<Self>] {
        &self.methods
    }

    /// Sampling from the same table the enumeration lists.
    fn model(&self, c: &Cmd, s: &mut State, rng: &mut Rng) -> Sampled {
        let table = self.table(c, s);
        let mut u = rng.unit();
        let last = table.len() - 1;
        for (i, (p, out, after)) in table.into_iter().enumerate() {
            if u < p || i == last {
                *s = after;
                return out;
            }
            u -= p;
        }
        unreachable!("the last row is always taken")
    }

    fn outcomes(&self, c: &Cmd, s: &State) -> Option<Vec<Branch<State>>> {
        if self.listing == Listing::None {
            return None;
        }
        Some(self.table(c, s).into_iter().map(|(p, o, a)| Branch::new(p, o, a)).collect())
    }

    fn reward(&self, c: &Cmd, ok: bool, after: &State) -> f64 {
        if *c == Cmd::Hand && ok && after.handed {
            10.0
        } else {
            0.0
        }
    }

    /// At a depth cut: 3 once through the door, 1 before.
    fn heuristic(&self, _root: &Task, _task: &Task, s: &State) -> f64 {
        if s.through {
            3.0
        } else {
            1.0
        }
    }

    fn observe(&self, _: &mut State, _: &()) {}
}

fn start() -> State {
    State { door: Door::Unknown, through: false, handed: false }
}

fn utility() -> Utility {
    let k = std::f64::consts::LN_2 / 10.0;
    Utility::decayed(Decay { c1: 0.5, c2: 0.5, k, eta: Seconds::NEVER }).expect("valid constants")
}

/// What a reward of 10 earned at `t` seconds is worth: `5 + 5 * 2^(-t/10)`.
fn worth(t: f64) -> f64 {
    5.0 + 5.0 * 2f64.powf(-t / 10.0)
}

fn solve(d: &Courier, decision: &Decision<Courier>, s: &ExactSettings) -> ExactAnswer<Courier> {
    exact::best(d, &utility(), decision, s).unwrap_or_else(|e| panic!("exact: {e}"))
}

fn names(d: &Courier, a: &ExactAnswer<Courier>) -> Vec<String> {
    a.candidates.iter().map(|c| opmodel::describe(d, &c.instance)).collect()
}

fn instance(method: u16) -> Instance<Courier> {
    MethodInstance { method: MethodId(method), params: () }
}

// Hand computation (no retries, depth 50: nothing is cut).
//
// direct: Reach with the door unknown.
//   door, Pass: push = 0.6 (through at 10 s) * 0.9 * worth(20) = 0.6 * 0.9 * 6.25 = 3.375;
//               swipe = 0.8 (through at 20 s) * 0.9 * worth(30) = 0.8 * 5.0625 = 4.05;
//               door = max = 4.05.
//   around = Detour (30 s), Hand at 40 s: 0.9 * worth(40) = 0.9 * 5.3125 = 4.78125.
//   direct = max(4.05, 4.78125) = 4.78125.
// call_first: Call (10 s).
//   0.6 open: door, Pass (open): push or swipe, through at 20 s either way:
//             0.9 * worth(30) = 5.0625; around: Hand at 50 s: 0.9 * 5.15625 =
//             4.640625; Reach = 5.0625.
//   0.4 locked: only around: 4.640625.
//   call_first = 0.6 * 5.0625 + 0.4 * 4.640625 = 3.0375 + 1.85625 = 4.89375.
// Best: call_first (asking first is worth 0.1125 more).
const DIRECT: f64 = 4.78125;
const CALL_FIRST: f64 = 4.89375;

#[test]
fn the_exact_values_are_the_hand_computed_ones() {
    // The arithmetic above, from the decay formula.
    assert!((0.6 * 0.9 * worth(20.0) - 3.375).abs() < 1e-12);
    assert!((0.9 * worth(40.0) - DIRECT).abs() < 1e-12);
    assert!((0.6 * 0.9 * worth(30.0) + 0.4 * 0.9 * worth(50.0) - CALL_FIRST).abs() < 1e-12);

    let d = Courier::new(Listing::Exact);
    let a = solve(&d, &Decision::fresh(Task::Deliver, start()), &ExactSettings::default());
    assert_eq!(names(&d, &a), ["direct", "call_first"]);
    assert!((a.candidates[0].value - DIRECT).abs() < 1e-12, "{:?}", a.values());
    assert!((a.candidates[1].value - CALL_FIRST).abs() < 1e-12, "{:?}", a.values());
    assert_eq!(a.best, 1);
    assert!((a.value - CALL_FIRST).abs() < 1e-12);
}

#[test]
fn a_decision_deep_in_the_root_task_is_valued_on_the_whole_root() {
    // After call_first and Call answered "open" (10 s): the choice for Reach.
    let d = Courier::new(Listing::Exact);
    let open = State { door: Door::Open, ..start() };
    let mut decision = Decision::fresh(Task::Deliver, start());
    decision.record.entries = vec![
        Entry::Task(Task::Deliver),
        Entry::Choose(instance(1)),
        common::command_entry::<Courier>(Cmd::Call, true, 10.0, 0.0, 10.0, open.clone()),
        Entry::Task(Task::Reach),
    ];
    decision.state = open;
    decision.time = Seconds(10.0);
    decision.validate(&d).expect("a valid decision");
    let a = solve(&d, &decision, &ExactSettings::default());
    assert_eq!(names(&d, &a), ["door", "around"]);
    // door: through at 20 s, Hand at 30 s; around: Hand at 50 s.
    assert!((a.candidates[0].value - 0.9 * 5.625).abs() < 1e-12, "{:?}", a.values());
    assert!((a.candidates[1].value - 0.9 * 5.15625).abs() < 1e-12, "{:?}", a.values());
    assert_eq!(a.best, 0);
}

#[test]
fn depth_cuts_score_with_the_heuristic_as_rollouts_do() {
    // Depth 3 (choices and commands from the decision point on):
    // direct: choose Deliver (1), choose Reach (2); door: choose Pass (3),
    //   then Push is cut (4) before going through: heuristic 1; around:
    //   Detour (3), Hand is cut (4) once through: 3. direct = 3.
    // call_first: Call (2), choose Reach (3), then every next step is cut
    //   before going through: 1.
    let d = Courier::new(Listing::Exact);
    let s = ExactSettings { depth: 3, ..ExactSettings::default() };
    let a = solve(&d, &Decision::fresh(Task::Deliver, start()), &s);
    assert_eq!(a.values(), [3.0, 1.0]);
    assert_eq!(a.best, 0);
}

#[test]
fn sharing_values_changes_none_of_them() {
    let d = Courier::new(Listing::Exact);
    let decision = Decision::fresh(Task::Deliver, start());
    let shared = solve(&d, &decision, &ExactSettings::default());
    let full = solve(&d, &decision, &ExactSettings { memo: false, ..ExactSettings::default() });
    assert_eq!(shared.values(), full.values());
    assert_eq!(full.memo_hits, 0);
    // After "open", push and swipe both go through at 20 s: Hand's
    // configuration is reached twice and evaluated once.
    assert!(shared.memo_hits >= 1 && shared.nodes < full.nodes, "{} {}", shared.nodes, full.nodes);
    // A body that writes the state between steps: values are shared less
    // (sub-tasks keep their whole history), and none changes.
    let writes = Courier { forgets: true, ..Courier::new(Listing::Exact) };
    let less = solve(&writes, &decision, &ExactSettings::default());
    let full = solve(&writes, &decision, &ExactSettings { memo: false, ..Default::default() });
    assert_eq!(less.values(), full.values());
    assert!((less.values()[1] - CALL_FIRST).abs() < 1e-12, "Hand does not read the door");
    assert!(less.memo_hits < shared.memo_hits, "{} {}", less.memo_hits, shared.memo_hits);
    // The same on random domains, where values rarely coincide.
    for seed in 0..8 {
        let r = RandomTree::generate(seed);
        let u = RandomTree::utility();
        let on = exact::best(&r, &u, &r.decision(), &ExactSettings::default()).expect("exact");
        let off = exact::best(
            &r,
            &u,
            &r.decision(),
            &ExactSettings { memo: false, ..Default::default() },
        )
        .expect("exact");
        assert_eq!(on.values(), off.values(), "seed {seed}");
    }
}

#[test]
fn the_models_sample_what_the_enumerations_list() {
    let d = Courier::new(Listing::Exact);
    let mut rng = Rng::seed(5);
    let states = [
        start(),
        State { door: Door::Open, ..start() },
        State { door: Door::Locked, ..start() },
        State { door: Door::Open, through: true, handed: false },
    ];
    for s in &states {
        for c in [Cmd::Call, Cmd::Push, Cmd::Swipe, Cmd::Detour, Cmd::Hand] {
            let listed = check_against_model(&d, &c, s, 4_000, &mut rng);
            assert_eq!(listed, Ok(true), "{c:?} in {s:?}");
        }
    }
    let r = RandomTree::generate(3);
    for c in 0..10 {
        for flags in [0u8, 0b0101, 0b1111] {
            let s = upom::exact::random::State { flags, last: 0 };
            let listed =
                check_against_model(&r, &upom::exact::random::Command(c), &s, 4_000, &mut rng);
            assert_eq!(listed, Ok(true), "command {c}, flags {flags:b}");
        }
    }
}

#[test]
fn what_cannot_be_enumerated_exactly_is_an_error() {
    let decision = Decision::fresh(Task::Deliver, start());
    let u = utility();
    let err = exact::best(&Courier::new(Listing::None), &u, &decision, &ExactSettings::default());
    assert!(
        matches!(&err, Err(ExactError::NotEnumerable { command }) if command == "Hand" || command == "Push" || command == "Swipe" || command == "Detour" || command == "Call"),
        "{err:?}"
    );
    let err = exact::best(&Courier::new(Listing::BadSum), &u, &decision, &ExactSettings::default());
    match err {
        Err(ExactError::Outcomes { command, source: OutcomesError::Sum { sum } }) => {
            assert_eq!(command, "Call");
            assert!((sum - 1.1).abs() < 1e-12);
        }
        other => panic!("expected a sum error, got {:?}", other.map(|a| a.values())),
    }
    // Too many configurations: an error, never a partial answer.
    let d = Courier::new(Listing::Exact);
    let all = solve(&d, &decision, &ExactSettings::default()).nodes;
    let small = ExactSettings::default().with_max_nodes(all - 1);
    let err = exact::best(&d, &u, &decision, &small);
    assert!(matches!(err, Err(ExactError::TooLarge { max_nodes }) if max_nodes == all - 1));
    assert!(exact::best(&d, &u, &decision, &ExactSettings::default().with_max_nodes(all)).is_ok());
    // A command first is no decision.
    let mut at_command = decision.clone();
    at_command.record.entries = vec![Entry::Task(Task::Deliver), Entry::Choose(instance(1))];
    let err = exact::best(&d, &u, &at_command, &ExactSettings::default());
    assert!(matches!(err, Err(ExactError::NotADecision)), "{:?}", err.map(|a| a.values()));
}

/// How closely UPOM's Q must meet a candidate's exact value.
#[derive(Clone, Copy, PartialEq)]
enum Bound {
    /// Every candidate: within 0.01, or within four standard errors of its
    /// rollouts' mean.
    Every,
    /// The best candidate so; the others' Q at most that far above their
    /// value. A rarely chosen candidate's Q is the mean of rollouts that
    /// still explore below it, so it may lie far below its optimal value
    /// (never far above: no way of choosing beats the optimum on average).
    Best,
}

/// Check UPOM's answer at `settings` against `exact`; the report of each
/// candidate.
fn agrees<D: Domain>(
    domain: &D,
    utility: &Utility,
    decision: &Decision<D>,
    exact: &ExactAnswer<D>,
    settings: Settings,
    bound: Bound,
) -> Vec<String> {
    let settings = Settings { record_rollouts: true, ..settings };
    let started = Instant::now();
    let a = plan(domain, utility, decision, &settings).expect("plan");
    let mut report = Vec::new();
    let mut fine = true;
    for (i, (c, e)) in a.candidates.iter().zip(&exact.candidates).enumerate() {
        let mine: Vec<f64> =
            a.records.iter().filter(|r| r.choice as usize == i).map(|r| r.utility).collect();
        assert_eq!(c.visits as usize, mine.len());
        let n = mine.len() as f64;
        let sd = (mine.iter().map(|u| (u - c.q).powi(2)).sum::<f64>() / (n - 1.0).max(1.0)).sqrt();
        let tolerance = (4.0 * sd / n.max(1.0).sqrt()).max(0.01);
        let off = c.q - e.value;
        report.push(format!(
            "candidate {i}: exact {:.6}, Q {:.6} over {} rollouts, off by {off:+.6} (bound {tolerance:.6})",
            e.value, c.q, c.visits
        ));
        let two_sided = bound == Bound::Every || i == exact.best;
        fine &= if two_sided { off.abs() <= tolerance } else { off <= tolerance };
    }
    assert!(fine, "{}", report.join("\n"));
    assert_eq!(a.chosen_index, exact.best, "{}", report.join("\n"));
    report.push(format!("{} rollouts in {:.2} s", a.rollouts, started.elapsed().as_secs_f64()));
    report
}

#[test]
fn a_million_rollouts_agree_with_the_exact_values_of_the_hand_toy() {
    let d = Courier::new(Listing::Exact);
    let decision = Decision::fresh(Task::Deliver, start());
    let e = solve(&d, &decision, &ExactSettings::default());
    let report =
        agrees(&d, &utility(), &decision, &e, common::settings(1_000_000, 11), Bound::Every);
    eprintln!("{}", report.join("\n"));
}

#[test]
fn rollouts_that_retry_agree_with_the_exact_values_that_retry() {
    // With retries a failed attempt goes on with another instance (a
    // failed push with the detour, a failed hand-over with call_first):
    // direct gets better than call_first. Not computed by hand: this
    // checks the search's branching on retries against the rollouts'.
    let d = Courier::new(Listing::Exact);
    let decision = Decision::fresh(Task::Deliver, start());
    let settings = Settings { simulate_retries: true, ..common::settings(100_000, 3) };
    let e = solve(&d, &decision, &ExactSettings::matching(&settings));
    let plain = solve(&d, &decision, &ExactSettings::default());
    assert!(e.values()[0] > plain.values()[0], "{:?} {:?}", e.values(), plain.values());
    assert_eq!(e.best, 0);
    let report = agrees(&d, &utility(), &decision, &e, settings, Bound::Every);
    eprintln!("{}", report.join("\n"));
}

#[test]
fn a_million_rollouts_agree_with_the_exact_values_of_a_random_domain() {
    // Three levels of tasks, 1,847 configurations.
    let r = RandomTree::generate(2);
    let u = RandomTree::utility();
    let root = r.decision();
    let e = exact::best(&r, &u, &root, &ExactSettings::default()).expect("exact");
    let report = agrees(&r, &u, &root, &e, common::settings(1_000_000, 5), Bound::Best);
    eprintln!("{} configurations\n{}", e.nodes, report.join("\n"));
    // Each candidate on its own: the decision after choosing it (its first
    // step is a sub-task's choice) is worth the candidate's value, and
    // UPOM's estimate there (its best Q, over most of the rollouts) meets it.
    for (i, c) in e.candidates.iter().enumerate() {
        let mut after = r.decision();
        after.record.entries =
            vec![Entry::Task(RandomTree::root()), Entry::Choose(c.instance.clone())];
        let inner = exact::best(&r, &u, &after, &ExactSettings::default()).expect("exact");
        assert!(
            (inner.value - c.value).abs() < 1e-12,
            "candidate {i}: {} {}",
            inner.value,
            c.value
        );
        let report =
            agrees(&r, &u, &after, &inner, common::settings(1_000_000, 6 + i as u64), Bound::Best);
        eprintln!("after candidate {i}:\n{}", report.join("\n"));
    }
}

/// UPOM's mean regret at each budget over `instances` shallow random
/// domains and `seeds` calls each.
fn regret_table(instances: u64, seeds: u64, budgets: &[u32]) -> Vec<RegretRow> {
    let u = RandomTree::utility();
    let seeds: Vec<u64> = (0..seeds).collect();
    let mut samples = vec![Vec::new(); budgets.len()];
    for i in 0..instances {
        let r = RandomTree::shallow(i);
        let decision = r.decision();
        let e = exact::best(&r, &u, &decision, &ExactSettings::default()).expect("exact");
        for (row, &n) in samples.iter_mut().zip(budgets) {
            let s = Settings::default().with_rollouts(n);
            row.extend(exact::regret_samples(&r, &u, &decision, &e, &s, &seeds).expect("regret"));
        }
    }
    budgets.iter().zip(&samples).map(|(&n, s)| RegretRow::new(n, instances as usize, s)).collect()
}

#[test]
fn regret_at_10000_rollouts_is_at_most_a_tenth_of_regret_at_10() {
    let rows = regret_table(40, 20, &[10, 100, 1_000, 10_000]);
    for r in &rows {
        eprintln!("{:>6} rollouts: mean regret {:.6} +- {:.6}", r.rollouts, r.mean_regret, r.se);
    }
    let (at10, at10k) = (rows[0].mean_regret, rows[3].mean_regret);
    assert!(at10 > 0.0, "the instances are too easy: no regret at 10 rollouts");
    assert!(at10k <= 0.1 * at10, "regret {at10k} at 10,000 rollouts, {at10} at 10");
    assert!(rows.windows(2).all(|w| w[1].mean_regret <= w[0].mean_regret), "{rows:?}");
}
