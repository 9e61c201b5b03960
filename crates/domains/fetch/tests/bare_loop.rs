//! The bare loop is the planner's model, not a cheaper one: with a search
//! tree of one node the planner's rollouts draw as the bare loop's do, so
//! the two must score the same utility and make the same root choice,
//! rollout for rollout, on the benchmark decision and on a sample of
//! problems, under several planner settings; and independent runs of the
//! two agree in mean within sampling error.

mod common;

use domain_fetch::bench::BenchDecision;
use domain_fetch::{BareError, Clock, Fetch};
use opmodel::{Rng, Seconds};
use upom::{DepthCut, Settings};

/// The planner's rollouts with a one-node tree: (utility, root choice) each.
fn engine(b: &BenchDecision, settings: &Settings) -> Vec<(f64, usize)> {
    let s = Settings { max_tree_nodes: 1, record_rollouts: true, ..settings.clone() };
    let answer = upom::plan(&b.domain, &b.utility, &b.decision, &s).expect("the decision plans");
    answer.records.iter().map(|r| (r.utility, r.choice as usize)).collect()
}

/// The bare loop's rollouts from the planner's first worker's stream.
fn bare(b: &BenchDecision, settings: &Settings) -> Vec<(f64, usize)> {
    let mut bare = b.bare_loop(settings).expect("a fetch or search root on our clock");
    let mut rng = Rng::stream(settings.seed, 0);
    let n = settings.rollouts.expect("a rollout budget");
    (0..n).map(|_| (bare.rollout(&mut rng), bare.root_pick())).collect()
}

/// Settings that reach every branch of the loop's booking and cutting.
fn variants(seed: u64) -> Vec<Settings> {
    let ours = BenchDecision::settings(2_000, seed);
    let mut failing = ours.clone();
    failing.cost.failure = Some(Seconds(20.0));
    vec![
        ours.clone(),
        Settings { depth: 6, ..ours.clone() },
        Settings { depth: 6, depth_cut: DepthCut::TaskEntry, ..ours.clone() },
        failing,
    ]
}

/// Whether any rollout earned something (so the comparison saw costs).
fn assert_same(id: &str, b: &BenchDecision, settings: &Settings) -> bool {
    let (e, m) = (engine(b, settings), bare(b, settings));
    assert_eq!(e.len(), m.len());
    for (k, (x, y)) in e.iter().zip(&m).enumerate() {
        assert!(
            x.0.to_bits() == y.0.to_bits() && x.1 == y.1,
            "{id}, rollout {k}: engine {x:?}, bare loop {y:?} ({settings:?})"
        );
    }
    m.iter().any(|r| r.0 > 0.0)
}

#[test]
fn the_bare_loop_scores_every_rollout_as_the_planner_does_on_the_benchmark_decision() {
    let b = BenchDecision::new().expect("the benchmark problem parses");
    for seed in 1..=3 {
        for s in variants(seed) {
            assert!(assert_same("benchmark", &b, &s), "no rollout earned anything");
        }
    }
}

#[test]
fn the_bare_loop_scores_every_rollout_as_the_planner_does_on_a_sample_of_problems() {
    let (mut compared, mut earned) = (0, 0);
    for id in common::SAMPLE.iter().chain(&["manual/problem26", "manual/problem24"]) {
        let b = BenchDecision::of(&common::text(id), id).expect("parses");
        if b.bare_loop(&BenchDecision::settings(1, 1)).is_err() {
            continue; // an emergency first: no choice to plan
        }
        for s in variants(7) {
            earned += usize::from(assert_same(id, &b, &s));
        }
        compared += 1;
    }
    assert!(compared >= 10, "only {compared} problems compared");
    // Some problems earn nothing (every rollout fails): most must.
    assert!(earned >= 4 * compared * 3 / 4, "{earned} of {} runs earned anything", 4 * compared);
}

#[test]
fn independent_runs_of_the_two_agree_in_mean_within_sampling_error() {
    let b = BenchDecision::new().expect("the benchmark problem parses");
    let n = 20_000;
    let e: Vec<f64> = engine(&b, &BenchDecision::settings(n, 11)).iter().map(|r| r.0).collect();
    let m: Vec<f64> = bare(&b, &BenchDecision::settings(n, 12)).iter().map(|r| r.0).collect();
    let stats = |x: &[f64]| {
        let mean = x.iter().sum::<f64>() / x.len() as f64;
        let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (x.len() - 1) as f64;
        (mean, var / x.len() as f64)
    };
    let ((me, ve), (mm, vm)) = (stats(&e), stats(&m));
    let se = (ve + vm).sqrt();
    assert!(me > 0.0 && se > 0.0);
    assert!((me - mm).abs() < 4.0 * se, "engine {me}, bare loop {mm}, se of the difference {se}");
}

#[test]
fn what_the_loop_does_not_write_out_is_refused() {
    let b = BenchDecision::new().expect("the benchmark problem parses");
    let retrying = Settings { simulate_retries: true, ..BenchDecision::settings(10, 1) };
    assert!(matches!(b.bare_loop(&retrying), Err(BareError::Retries)));
    let bad = Settings { rollouts: Some(0), ..BenchDecision::settings(10, 1) };
    assert!(matches!(b.bare_loop(&bad), Err(BareError::Settings(_))));
    let steps = Fetch::with_clock(b.domain.problem.clone(), Clock::Steps);
    let d = &b.decision;
    let s = BenchDecision::settings(10, 1);
    let got = domain_fetch::BareLoop::new(&steps, &b.utility, &d.record.root, &d.state, d.time, &s);
    assert!(matches!(got, Err(BareError::Clock)));
    let emergency =
        domain_fetch::Task::Emergency { r: domain_fetch::Robot(0), l: domain_fetch::Loc(1), i: 1 };
    let got = domain_fetch::BareLoop::new(&b.domain, &b.utility, &emergency, &d.state, d.time, &s);
    assert!(matches!(got, Err(BareError::Root(_))));
}
