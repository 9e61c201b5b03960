//! The UCB rule as a setting (issue 13, item 5): on a domain whose
//! utilities are large, normalised UCB1 at its default constant chooses as
//! well as raw UCB1 with a constant tuned to the utility scale, and its
//! choices do not depend on that scale; raw UCB1 at the reference's C = 2
//! does not. The domain is the two-level warehouse of
//! `tests/common/warehouse.rs` (four routes, each travel, a nested choice of
//! grasp, place), paid in the paper's decayed reward: `R exp(-k C)` when
//! the place succeeds, 0 when a failure ends the job.

mod common;

use opmodel::{Decay, Domain, Method, Rng, Sampled, Seconds, Utility};
use upom::{plan, Answer, Decision, Settings, Ucb, NORMALISED_EXPLORATION};

use common::warehouse::{self, Cmd, Task, ROUTES};

/// Decay of the reward per second of cost.
const K: f64 = 0.3;

/// The reward of a job done, in this test's large units.
const REWARD: f64 = 1000.0;

struct Warehouse {
    reward: f64,
    methods: Vec<Method<Warehouse>>,
}

impl Warehouse {
    /// The warehouse paying `reward` for a job done.
    fn new(reward: f64) -> Warehouse {
        Warehouse { reward, methods: warehouse::methods() }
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
        common::warehouse::sample(command, rng, 0.5)
    }

    fn reward(&self, command: &Cmd, ok: bool, _after: &()) -> f64 {
        if ok && matches!(command, Cmd::Place(_)) {
            self.reward
        } else {
            0.0
        }
    }

    fn observe(&self, _state: &mut (), _seen: &()) {}
}

/// Eq. 1 with the whole reward decaying: `R exp(-k C)`.
fn utility() -> Utility {
    Utility::decayed(Decay { c1: 0.0, c2: 1.0, k: K, eta: Seconds::NEVER })
        .expect("valid constants")
}

/// Expected utility (per unit of reward) of `route` with its best grasp:
/// the grasp is chosen after a successful travel, the only outcome that
/// reaches it.
fn exact(route: usize) -> f64 {
    let r = &ROUTES[route];
    r.grasps
        .iter()
        .map(|g| {
            let cost = r.travel.cost + g.cost + r.place.cost;
            r.travel.p * g.p * r.place.p * (-K * cost).exp()
        })
        .fold(f64::NEG_INFINITY, f64::max)
}

fn solve(reward: f64, settings: &Settings) -> Answer<Warehouse> {
    plan(&Warehouse::new(reward), &utility(), &Decision::fresh(Task::Job, ()), settings)
        .expect("plan")
}

fn settings(ucb: Ucb, c: f64, rollouts: u32, seed: u64) -> Settings {
    Settings { exploration: c, ..Settings::default().with_ucb(ucb) }
        .with_rollouts(rollouts)
        .with_seed(seed)
}

/// Over `seeds` calls: how often the optimum was chosen, and the mean
/// exact value of the choice as a share of the optimum's.
fn score(reward: f64, ucb: Ucb, c: f64, rollouts: u32, seeds: u64) -> (u64, f64) {
    let best = (0..4).map(exact).fold(f64::NEG_INFINITY, f64::max);
    let mut hits = 0;
    let mut share = 0.0;
    for seed in 0..seeds {
        let a = solve(reward, &settings(ucb, c, rollouts, 500 + seed));
        hits += u64::from(exact(a.chosen_index) == best);
        share += exact(a.chosen_index) / best;
    }
    (hits, share / seeds as f64)
}

/// Visits per candidate: what a search did, seen from its root.
fn visits(a: &Answer<Warehouse>) -> Vec<u32> {
    a.candidates.iter().map(|c| c.visits).collect()
}

/// The answer as JSON without its wall time (the one field that may differ
/// between two identical calls).
fn json(a: &Answer<Warehouse>) -> serde_json::Value {
    let mut v = serde_json::to_value(a).expect("an answer serialises");
    v.as_object_mut().expect("an object").remove("wall_s");
    v
}

#[test]
fn the_domain_is_a_trap_for_greedy_search() {
    let best = (0..4).fold(0, |b, r| if exact(r) > exact(b) { r } else { b });
    assert_eq!(best, 2, "the optimum is not the first route");
    let second = (0..4).filter(|&r| r != 2).map(exact).fold(f64::NEG_INFINITY, f64::max);
    assert!(exact(2) > 1.05 * second, "{} against {second}", exact(2));
}

#[test]
fn normalised_at_its_default_constant_chooses_as_well_as_raw_with_a_tuned_constant() {
    // C = 400 is the best raw constant of a scan from 0.5 to 1000 (300 and
    // 500 do as well; 100 finds the optimum in 23 seeds of 60, 1000 in 56):
    // about the utility range, which is near 460 here.
    let tuned = score(REWARD, Ucb::Raw, 400.0, 3000, 60);
    let normalised = score(REWARD, Ucb::Normalised, NORMALISED_EXPLORATION, 3000, 60);
    let reference = score(REWARD, Ucb::Raw, 2.0, 3000, 60);
    eprintln!("optimum found, mean share of its value over 60 seeds: raw C = 400 {tuned:?}, normalised C = sqrt 2 {normalised:?}, raw C = 2 {reference:?}");
    assert!(tuned.0 >= 57, "raw, tuned: {tuned:?}");
    assert!(normalised.0 >= 57, "normalised: {normalised:?}");
    assert!(normalised.1 >= tuned.1 - 0.005, "normalised {normalised:?}, raw tuned {tuned:?}");
    // The reference's C = 2 is nothing on this scale: the search is greedy
    // and keeps to what its first rollouts found.
    assert!(reference.0 <= 30, "raw, C = 2: {reference:?}");
}

#[test]
fn scaling_the_utility_by_1000_leaves_normalised_searches_as_they_were() {
    let mut raw_differs = 0;
    for seed in 0..20 {
        let small = solve(1.0, &settings(Ucb::Normalised, NORMALISED_EXPLORATION, 500, seed));
        let big = solve(1000.0, &settings(Ucb::Normalised, NORMALISED_EXPLORATION, 500, seed));
        assert_eq!(visits(&small), visits(&big), "seed {seed}");
        assert_eq!(small.chosen_index, big.chosen_index, "seed {seed}");
        let small = solve(1.0, &settings(Ucb::Raw, 0.5, 500, seed));
        let big = solve(1000.0, &settings(Ucb::Raw, 0.5, 500, seed));
        raw_differs += usize::from(visits(&small) != visits(&big));
    }
    assert!(raw_differs >= 15, "raw searches changed with the scale in {raw_differs} of 20");
}

#[test]
fn normalised_searches_are_deterministic_per_seed() {
    for workers in [1, 2] {
        let s = Settings { workers, ..settings(Ucb::Normalised, 1.0, 4000, 9) };
        let a = solve(REWARD, &s);
        assert_eq!(json(&a), json(&solve(REWARD, &s)), "{workers} workers");
        let other = solve(REWARD, &s.clone().with_seed(10));
        assert_ne!(visits(&a), visits(&other), "another seed, another search");
    }
}

#[test]
fn the_rule_is_named_in_settings_files() {
    let d = Settings::default();
    assert_eq!((d.ucb, d.exploration), (Ucb::Raw, 2.0), "the reference's rule and C");
    let n = Settings::default().with_ucb(Ucb::Normalised);
    assert_eq!((n.ucb, n.exploration), (Ucb::Normalised, std::f64::consts::SQRT_2));
    let text = serde_json::to_string(&n).expect("settings serialise");
    assert!(text.contains(r#""ucb":"normalised""#), "{text}");
    let back: Settings = serde_json::from_str(&text).expect("and read back");
    assert_eq!(back, n);
    let read: Settings = serde_json::from_str(r#"{"ucb": "raw", "exploration": 15}"#)
        .expect("a rule and its constant");
    assert_eq!((read.ucb, read.exploration), (Ucb::Raw, 15.0));
    let bad = serde_json::from_str::<Settings>(r#"{"ucb": "normalized"}"#);
    let err = bad.expect_err("only the two names").to_string();
    assert!(err.contains("raw") && err.contains("normalised"), "{err}");
}
