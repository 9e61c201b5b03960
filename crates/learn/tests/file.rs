//! A dataset file written and read back; rows that break the schema are
//! refused naming the run, the decision and the column.

use learn::{read_file, write_file, Meta, RunInfo, RunRows};
use opmodel::{FeatureSchema, MethodId};
use rae::examples::{CandidateRow, DecisionRow};
use rae::ChoiceBy;
use std::path::PathBuf;

fn meta() -> Meta {
    let features = FeatureSchema {
        domain: "toy".into(),
        version: 2,
        context: vec!["a".into(), "b".into()],
        candidate: vec!["m0".into()],
    };
    Meta::new(features, serde_json::json!({ "seed": 1 }))
}

fn row(context: Vec<f32>, candidate: f32) -> DecisionRow {
    let c = |k: u16| CandidateRow {
        method: MethodId(k),
        instance: format!("m{k}()"),
        features: vec![candidate],
        q: f64::from(k),
        visits: 3,
    };
    DecisionRow {
        decision: 0,
        root: 0,
        root_task: "Root".into(),
        task: "Task".into(),
        context,
        candidates: vec![c(0), c(1)],
        chosen: 1,
        by: ChoiceBy::Planner,
        root_utility: 0.5,
        root_ok: true,
    }
}

fn run(rows: Vec<DecisionRow>) -> RunRows {
    let info = RunInfo {
        run: 7,
        problem: 0,
        problem_name: "p".into(),
        problem_seed: 0,
        seed: 9,
        rollouts: 10,
        run_utility: 1.5,
    };
    RunRows { info, rows }
}

fn temp(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("learn-file");
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir.join(name)
}

#[test]
fn a_file_reads_back_with_its_metadata_and_the_same_bytes_each_time() {
    let runs = [run(vec![row(vec![1.0, 2.0], 0.5), row(vec![3.0, 4.0], 0.25)])];
    let (a, b) = (temp("a.arrow"), temp("b.arrow"));
    assert_eq!(write_file(&a, &meta(), &runs).expect("written"), 2);
    assert_eq!(write_file(&b, &meta(), &runs).expect("written"), 2);
    let (m, rows) = read_file(&a).expect("read back");
    assert_eq!((m, rows), (meta(), 2));
    assert_eq!(std::fs::read(&a).expect("a"), std::fs::read(&b).expect("b"));
    assert!(!a.with_extension("arrow.partial").exists(), "no partial file left");
}

#[test]
fn rows_that_break_the_schema_are_refused_and_nothing_is_written() {
    let path = temp("bad.arrow");
    let _ = std::fs::remove_file(&path);
    let short = write_file(&path, &meta(), &[run(vec![row(vec![1.0], 0.0)])]).expect_err("short");
    assert_eq!(
        short.to_string(),
        "run 7, decision 0: toy context features: 1 values, the schema (version 2) declares 2"
    );
    let nan = write_file(&path, &meta(), &[run(vec![row(vec![1.0, 2.0], f32::NAN)])])
        .expect_err("not finite");
    assert!(nan.to_string().contains("feature `m0` is NaN"), "{nan}");
    assert!(!path.exists(), "nothing written");
    let missing = read_file(&temp("missing.arrow")).expect_err("no file");
    assert!(missing.to_string().contains("missing.arrow"), "{missing}");
}
