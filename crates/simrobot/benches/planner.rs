//! Planner benchmarks on a real decision: the first collection decision of
//! trial 1.1 (`benches/data/decision-1.1.json`, saved from a seeded run,
//! replay of the executed prefix included).
//!
//! Run with `cargo bench -p simrobot --bench planner`.

use mobipick::{Mobipick, Scenario};
use std::path::PathBuf;
use upom::{Decision, Settings};

fn main() {
    divan::main();
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn inputs() -> (Mobipick, opmodel::Utility, Decision<Mobipick>) {
    let sc = Scenario::load(&root().join("scenarios/1.1-box-used.toml"))
        .expect("the 1.1 scenario loads");
    let dec = Decision::load(&root().join("benches/data/decision-1.1.json"))
        .expect("the saved decision loads");
    (sc.domain(), sc.utility(), dec)
}

fn settings(rollouts: u32, workers: usize, seed: u64) -> Settings {
    Settings {
        rollouts: Some(rollouts),
        workers,
        seed,
        depth: 250,
        exploration: 15.0,
        simulate_retries: true,
        ..Settings::default()
    }
}

/// One planner call at 100, 1,000 and 10,000 rollouts (one thread);
/// divan's items count gives rollouts per second.
#[divan::bench(args = [100, 1_000, 10_000], sample_count = 20)]
fn plan_call(bencher: divan::Bencher, rollouts: u32) {
    let (d, u, dec) = inputs();
    let mut seed = 0;
    bencher.counter(divan::counter::ItemsCount::new(rollouts as usize)).bench_local(|| {
        seed += 1;
        upom::plan(&d, &u, &dec, &settings(rollouts, 1, seed)).expect("the decision plans")
    });
}

/// Parallel scaling at 10,000 rollouts: 1 and 2 workers.
#[divan::bench(args = [1, 2], sample_count = 10)]
fn parallel_10k(bencher: divan::Bencher, workers: usize) {
    let (d, u, dec) = inputs();
    let mut seed = 0;
    bencher.counter(divan::counter::ItemsCount::new(10_000usize)).bench_local(|| {
        seed += 1;
        upom::plan(&d, &u, &dec, &settings(10_000, workers, seed)).expect("the decision plans")
    });
}

/// Tree growth: 100,000 rollouts, reporting the tree's memory once.
#[divan::bench(sample_count = 3)]
fn tree_100k(bencher: divan::Bencher) {
    let (d, u, dec) = inputs();
    let a = upom::plan(&d, &u, &dec, &settings(100_000, 1, 1)).expect("the decision plans");
    eprintln!(
        "tree after 100,000 rollouts: {} nodes, {:.1} MB",
        a.tree_nodes,
        a.tree_bytes as f64 / 1e6
    );
    bencher.bench_local(|| {
        upom::plan(&d, &u, &dec, &settings(100_000, 1, 2)).expect("plans").tree_bytes
    });
}
