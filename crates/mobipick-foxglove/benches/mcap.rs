//! The MCAP export of trial 1.1 with the Foxglove scene: the log's lines
//! (every recorded rollout included) and the scene, frames, log and utility
//! messages, written to a file; and the same with the run itself.
//!
//! Run with `cargo bench -p mobipick-foxglove --bench mcap`.

use mobipick::Scenario;
use mobipick_foxglove::{save_mcap, Truth, TruthLog};
use rae::Platform;
use runlog::{LogLine, RunHeader};
use simrobot::RunOptions;
use std::path::PathBuf;

fn main() {
    divan::main();
}

fn scenario() -> Scenario {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    Scenario::load(&root.join("scenarios/1.1-box-used.toml")).expect("the 1.1 scenario loads")
}

/// Trial 1.1 with its rollouts recorded, and the truth after every step.
fn run(sc: &Scenario) -> (Vec<LogLine>, TruthLog) {
    let opts = RunOptions { record_rollouts: true, ..RunOptions::default() };
    let mut truth = TruthLog::default();
    let run = simrobot::run_observed(sc, &opts, &mut |a| {
        truth.note(a.platform().now().0, Truth::of(&a.platform().world))
    })
    .expect("trial 1.1 runs");
    let header = RunHeader { trial: sc.trial.clone(), seed: run.result.seed, ..Default::default() };
    (runlog::events(&header, &run.report).expect("the report makes a log"), truth)
}

fn out() -> PathBuf {
    std::env::temp_dir().join(format!("mobipick-foxglove-bench-{}.mcap", std::process::id()))
}

/// Writing the MCAP (log lines, state channels, the Foxglove channels).
#[divan::bench(sample_count = 10)]
fn export_trial_1_1(bencher: divan::Bencher) {
    let sc = scenario();
    let (lines, truth) = run(&sc);
    let channels = [];
    let path = out();
    bencher
        .bench_local(|| save_mcap(&path, &sc, &lines, &channels, Some(&truth)).expect("written"));
    let _ = std::fs::remove_file(&path);
}

/// The run and its MCAP: what `rae run 1.1 --mcap FILE` does.
#[divan::bench(sample_count = 10)]
fn run_and_export_trial_1_1(bencher: divan::Bencher) {
    let sc = scenario();
    let path = out();
    bencher.bench_local(|| {
        let (lines, truth) = run(&sc);
        save_mcap(&path, &sc, &lines, &[], Some(&truth)).expect("written")
    });
    let _ = std::fs::remove_file(&path);
}
