//! The fetch benchmark decision ([`domain_fetch::bench`]): the bare loop's
//! rollouts against the engine's (the planner as it runs, and with a tree
//! of one node, whose rollouts are the bare loop's draw for draw).
//!
//! Run with `cargo bench -p domain-fetch --bench bare_loop`.

use domain_fetch::bench::BenchDecision;
use opmodel::Rng;

fn main() {
    divan::main();
}

/// Rollouts of the bare loop; items are rollouts.
#[divan::bench(args = [1_000, 10_000], sample_count = 20)]
fn bare(bencher: divan::Bencher, rollouts: u32) {
    let b = BenchDecision::new().expect("the benchmark problem parses");
    let settings = BenchDecision::settings(rollouts, 1);
    let mut bare = b.bare_loop(&settings).expect("a fetch root on our clock");
    let mut seed = 0;
    bencher.counter(divan::counter::ItemsCount::new(rollouts as usize)).bench_local(|| {
        seed += 1;
        let mut rng = Rng::stream(seed, 0);
        (0..rollouts).map(|_| bare.rollout(&mut rng)).sum::<f64>()
    });
}

/// One planner call; items are rollouts.
#[divan::bench(args = [1_000, 10_000], sample_count = 20)]
fn engine(bencher: divan::Bencher, rollouts: u32) {
    let b = BenchDecision::new().expect("the benchmark problem parses");
    let mut seed = 0;
    bencher.counter(divan::counter::ItemsCount::new(rollouts as usize)).bench_local(|| {
        seed += 1;
        let s = BenchDecision::settings(rollouts, seed);
        upom::plan(&b.domain, &b.utility, &b.decision, &s).expect("the decision plans")
    });
}

/// One planner call with a tree of one node (the bare loop's rollouts); items are rollouts.
#[divan::bench(args = [1_000, 10_000], sample_count = 20)]
fn engine_flat(bencher: divan::Bencher, rollouts: u32) {
    let b = BenchDecision::new().expect("the benchmark problem parses");
    let mut seed = 0;
    bencher.counter(divan::counter::ItemsCount::new(rollouts as usize)).bench_local(|| {
        seed += 1;
        let s = BenchDecision::flat_settings(rollouts, seed);
        upom::plan(&b.domain, &b.utility, &b.decision, &s).expect("the decision plans")
    });
}
