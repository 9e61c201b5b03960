//! The decision the benchmarks use is a real one: it loads, it is the
//! first collection decision of trial 1.1 for the seed it was saved with,
//! and the planner answers it.

use mobipick::{Mobipick, Scenario, Task};
use std::path::PathBuf;
use upom::Decision;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

#[test]
fn the_benchmark_decision_is_trial_1_1s_first_collection_decision() {
    let sc = Scenario::load(&root().join("scenarios/1.1-box-used.toml")).expect("scenario loads");
    let saved: Decision<Mobipick> =
        Decision::load_for(&sc.domain(), &root().join("benches/data/decision-1.1.json"))
            .expect("the saved decision loads and validates");
    let fresh = simrobot::bench::first_collection_decision(&sc, sc.seed).expect("the run decides");
    assert_eq!(
        serde_json::to_string(&saved).expect("serialises"),
        serde_json::to_string(&fresh).expect("serialises"),
        "regenerate with `cargo run --release -p rae-cli -- save-decision` after a domain change"
    );
    assert!(!saved.record.entries.is_empty(), "the decision replays an executed prefix");
    let answer = upom::plan(
        &sc.domain(),
        &sc.utility(),
        &saved,
        &upom::Settings::default().with_rollouts(200),
    )
    .expect("plans");
    assert_eq!(
        answer.candidates.len(),
        3,
        "every source table is worth a visit to the learning belief"
    );
    assert!(matches!(saved.record.root, Task::CollectAllObjs(_)));
}
