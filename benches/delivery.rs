//! Planner throughput on the example domain (the delivery robot): the
//! first decision of its default scenario, a fresh root task.
//!
//! Run with `cargo bench --bench delivery`.

#[allow(dead_code)]
#[path = "../examples/delivery/domain.rs"]
mod domain;

use domain::{scenario, utility, Delivery, Package, Task};
use upom::{Decision, Settings};

fn main() {
    divan::main();
}

/// One planner call at 100, 1,000 and 10,000 rollouts; items are rollouts.
#[divan::bench(args = [100, 1_000, 10_000], sample_count = 20)]
fn plan_call(bencher: divan::Bencher, rollouts: u32) {
    let d = Delivery::default();
    let u = utility();
    let dec = Decision::fresh(Task::Deliver(Package::Letter), scenario());
    let mut seed = 0;
    bencher.counter(divan::counter::ItemsCount::new(rollouts as usize)).bench_local(|| {
        seed += 1;
        let s = Settings {
            rollouts: Some(rollouts),
            simulate_retries: true,
            seed,
            ..Settings::default()
        };
        upom::plan(&d, &u, &dec, &s).expect("the delivery decision plans")
    });
}
