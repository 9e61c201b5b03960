//! UPOM converges to the optimum of a small stochastic two-level domain,
//! checked against an exact evaluator written independently of the engine.
//!
//! The domain: a root task `Job` with four routes (method instances by
//! parameter). A route travels (a command that may fail), refines the
//! sub-task `Pick(route)` with one of two or three grasps (commands with
//! their own success probabilities and costs), then places (a command that
//! may fail). Costs are fixed per command, so an outcome label fixes the
//! cost so far. Utility: efficiency (1 / total cost; 0 when a failure
//! propagates to the root, and rollouts do not retry failures).
//!
//! The optimal route (2) is not the first one enumerated, beats the next
//! best (route 0) by about 6% of its value, and only wins when its grasp is
//! chosen well: averaged over its grasps it is the worst route.

mod common;

use opmodel::{Domain, Method, Rng, Sampled, Utility};
use upom::{plan, Answer, Decision, Settings};

use common::warehouse::{self, Cmd, Task, ROUTES};

/// What a failed command costs (irrelevant to efficiency: failures score 0).
const FAIL_COST: f64 = 0.5;

struct Warehouse {
    methods: Vec<Method<Warehouse>>,
}

impl Warehouse {
    fn new() -> Warehouse {
        Warehouse { methods: warehouse::methods() }
    }
}

impl Domain for Warehouse {
    type State = ();
    type Task = Task;
    type Command = Cmd;
    type Params = u32;
    type Observation = ();

    fn methods(&self) -> &[Method<Self>] {
        &self.methods
    }

    fn model(&self, command: &Cmd, _state: &mut (), rng: &mut Rng) -> Sampled {
        common::warehouse::sample(command, rng, FAIL_COST)
    }

    fn observe(&self, _state: &mut (), _seen: &()) {}
}

// ---------------------------------------------------------------------------
// The exact evaluator, independent of the engine: expected efficiency of a
// sequence of commands where any failure ends the run with utility 0, and
// the nested choice is made optimally given the outcomes so far.

/// Expected utility of `route` when its grasp is `grasp`.
fn exact_with(route: usize, grasp: usize) -> f64 {
    let r = &ROUTES[route];
    let g = r.grasps[grasp];
    // Success needs all three commands to succeed; then utility = 1 / cost.
    r.travel.p * g.p * r.place.p / (r.travel.cost + g.cost + r.place.cost)
}

/// Expected utility of `route` with its nested choice made optimally. The
/// grasp choice happens after a successful travel (the only outcome that
/// reaches it), so it is the best grasp for that prefix.
fn exact(route: usize) -> f64 {
    (0..ROUTES[route].grasps.len()).map(|g| exact_with(route, g)).fold(f64::NEG_INFINITY, f64::max)
}

/// Expected utility of `route` if its grasp were chosen uniformly at random.
fn averaged(route: usize) -> f64 {
    let n = ROUTES[route].grasps.len();
    (0..n).map(|g| exact_with(route, g)).sum::<f64>() / n as f64
}

fn optimum() -> (usize, f64) {
    (0..ROUTES.len()).map(|r| (r, exact(r))).fold((0, f64::NEG_INFINITY), |b, x| {
        if x.1 > b.1 {
            x
        } else {
            b
        }
    })
}

/// The exploration constant, scaled to this domain's utilities (1 / cost,
/// about 0.2 to 0.3 here). With the reference's unnormalised C = 2 the
/// search stays almost uniform at these budgets, so the root's Q values
/// average over the grasps and route 2 (the worst on average) is never
/// chosen; with C much below the utility scale the search gets stuck on
/// early failures. Both are properties of UCB1, not of the engine.
const C: f64 = 0.5;

fn solve(rollouts: u32, seed: u64) -> Answer<Warehouse> {
    let s = Settings { exploration: C, ..common::settings(rollouts, seed) };
    plan(&Warehouse::new(), &Utility::efficiency(), &Decision::fresh(Task::Job, ()), &s)
        .expect("plan")
}

#[test]
fn the_domain_is_a_fair_trap() {
    // The exact values, and why the domain is a test worth passing.
    let (best, v) = optimum();
    assert_eq!(best, 2, "the optimum is not the first route");
    let second =
        (0..ROUTES.len()).filter(|&r| r != best).map(exact).fold(f64::NEG_INFINITY, f64::max);
    let margin = (v - second) / v;
    assert!((0.03..=0.08).contains(&margin), "margin {margin}");
    // Choosing grasps at random would make route 2 the worst: a planner that
    // does not back up the nested choice properly picks another route.
    let avg_best = (0..ROUTES.len()).fold(0, |b, r| if averaged(r) > averaged(b) { r } else { b });
    assert_ne!(avg_best, best);
    assert!((0..ROUTES.len()).all(|r| r == best || averaged(r) > averaged(best)));
    // Hand check of one value: route 2, first grasp:
    // 0.97 * 0.95 * 0.96 / (0.9 + 1.0 + 1.0).
    assert!((exact(2) - 0.97 * 0.95 * 0.96 / 2.9).abs() < 1e-15);
    // The candidates UPOM sees are the four routes, in order.
    let a = solve(8, 0);
    assert_eq!(
        a.candidates.iter().map(|c| c.instance.params).collect::<Vec<_>>(),
        vec![0, 1, 2, 3]
    );
}

#[test]
fn upom_picks_the_optimum_with_enough_rollouts() {
    let (best, _) = optimum();
    let seeds = 60u64;
    let mut hits = 0;
    let mut picks = [0u32; 4];
    for seed in 0..seeds {
        let a = solve(3000, 1000 + seed);
        picks[a.chosen_index] += 1;
        if a.chosen_index == best {
            hits += 1;
        }
    }
    assert!(
        hits * 100 >= seeds * 95,
        "optimum picked in {hits} of {seeds} seeds; picks per route {picks:?}"
    );
}

#[test]
fn q_of_the_optimum_converges_to_its_exact_value() {
    let (best, v) = optimum();
    let seeds = 40u64;
    let mut mae = Vec::new();
    for &n in &[100u32, 1_000, 10_000] {
        let err: f64 =
            (0..seeds).map(|seed| (solve(n, 7 + seed).candidates[best].q - v).abs()).sum();
        mae.push(err / seeds as f64);
    }
    eprintln!("mean |Q - exact| of the optimal route at 100, 1000, 10000 rollouts: {mae:?}");
    assert!(mae[1] < 0.8 * mae[0], "MAE did not shrink from 100 to 1000 rollouts: {mae:?}");
    assert!(mae[2] < 0.8 * mae[1], "MAE did not shrink from 1000 to 10000 rollouts: {mae:?}");
    assert!(mae[2] < 0.03 * v, "at 10000 rollouts Q is within 3% of its value: {mae:?}, value {v}");
}
