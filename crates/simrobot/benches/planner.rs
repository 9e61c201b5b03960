//! Planner benchmarks on a real decision: the first collection decision of
//! trial 1.1 (`benches/data/decision-1.1.json`, saved from a seeded run,
//! replay of the executed prefix included).
//!
//! Run with `cargo bench -p simrobot --bench planner`.

use mobipick::{Mobipick, Scenario};
use std::path::PathBuf;
use upom::{Decision, Expansion, Settings};

fn main() {
    divan::main();
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn inputs() -> (Scenario, Mobipick, opmodel::Utility, Decision<Mobipick>) {
    let sc = Scenario::load(&root().join("scenarios/1.1-box-used.toml"))
        .expect("the 1.1 scenario loads");
    let dec = Decision::load_for(&sc.domain(), &root().join("benches/data/decision-1.1.json"))
        .expect("the saved decision loads");
    let (d, u) = (sc.domain(), sc.utility());
    (sc, d, u, dec)
}

/// The scenario's planner settings (one-node expansion, depth 250, C = 15,
/// retries simulated) with this budget, seed and tree expansion.
fn settings(sc: &Scenario, rollouts: u32, workers: usize, seed: u64, e: Expansion) -> Settings {
    Settings { seed, expansion: e, ..simrobot::bench::settings_of(sc, rollouts, workers) }
}

/// One planner call at 100, 1,000 and 10,000 rollouts (one thread, the
/// scenario's one-node expansion); divan's items count gives rollouts per second.
#[divan::bench(args = [100, 1_000, 10_000], sample_count = 20)]
fn plan_call(bencher: divan::Bencher, rollouts: u32) {
    call(bencher, rollouts, Expansion::One);
}

/// The same with the reference's expansion (every node a rollout visits).
#[divan::bench(args = [100, 1_000, 10_000], sample_count = 10)]
fn plan_call_expand_all(bencher: divan::Bencher, rollouts: u32) {
    call(bencher, rollouts, Expansion::All);
}

fn call(bencher: divan::Bencher, rollouts: u32, e: Expansion) {
    let (sc, d, u, dec) = inputs();
    let mut seed = 0;
    bencher.counter(divan::counter::ItemsCount::new(rollouts as usize)).bench_local(|| {
        seed += 1;
        upom::plan(&d, &u, &dec, &settings(&sc, rollouts, 1, seed, e)).expect("the decision plans")
    });
}

/// Parallel scaling at 10,000 rollouts: 1 and 2 workers.
#[divan::bench(args = [1, 2], sample_count = 10)]
fn parallel_10k(bencher: divan::Bencher, workers: usize) {
    let (sc, d, u, dec) = inputs();
    let mut seed = 0;
    bencher.counter(divan::counter::ItemsCount::new(10_000usize)).bench_local(|| {
        seed += 1;
        let s = settings(&sc, 10_000, workers, seed, Expansion::One);
        upom::plan(&d, &u, &dec, &s).expect("the decision plans")
    });
}

/// Tree growth: 100,000 rollouts with each expansion, reporting the tree's
/// memory once.
#[divan::bench(sample_count = 3)]
fn tree_100k(bencher: divan::Bencher) {
    let (sc, d, u, dec) = inputs();
    for e in [Expansion::One, Expansion::All] {
        let a = upom::plan(&d, &u, &dec, &settings(&sc, 100_000, 1, 1, e)).expect("plans");
        eprintln!(
            "tree after 100,000 rollouts ({e:?}): {} nodes, {:.1} MB",
            a.tree_nodes,
            a.tree_bytes as f64 / 1e6
        );
    }
    bencher.bench_local(|| {
        let s = settings(&sc, 100_000, 1, 2, Expansion::One);
        upom::plan(&d, &u, &dec, &s).expect("plans").tree_bytes
    });
}
