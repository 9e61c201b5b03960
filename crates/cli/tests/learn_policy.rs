//! `rae learn train` and the `learned` mode as a user meets them (issue
//! 29, items 2, 4 and 6): a policy trained on `rae learn data --quick`
//! is the same bytes from the same flags, `rae eval --quick --policy`
//! prints a `learned` row (Mobipick and a benchmark domain), and a model
//! for another domain, a missing dataset or a bad flag is refused.

use serde_json::Value;
use std::path::PathBuf;

#[path = "support/refused.rs"]
mod refused;
use refused::{all_refused, ok};

/// A fresh folder of this test binary's.
fn temp(name: &str) -> PathBuf {
    refused::temp_in("learn-policy", name)
}

fn fetch_problems(set: &str) -> String {
    format!("{}/../../problems/reference/fetch/{set}", env!("CARGO_MANIFEST_DIR"))
}

/// Train a policy on the data in `data` into `data/NAME`; its JSON report.
fn train(data: &std::path::Path, name: &str) -> (PathBuf, Value) {
    let model = data.join(name);
    let out = ok(&[
        "learn",
        "train",
        data.to_str().unwrap(),
        "--kind",
        "policy",
        "--epochs",
        "5",
        "--out",
        model.to_str().unwrap(),
        "--json",
    ]);
    (model, serde_json::from_str(&out).expect("one JSON object"))
}

/// The summary's rows of mode `learned`.
fn learned_rows(summary: &str) -> Vec<Value> {
    let v: Value = serde_json::from_str(summary).expect("the summary as JSON");
    let modes = v["modes"].as_array().expect("modes").clone();
    modes.into_iter().filter(|m| m["mode"] == "learned").collect()
}

#[test]
fn a_policy_trained_on_quick_data_is_reproducible_and_evaluated_as_learned() {
    let data = temp("mobipick");
    ok(&["learn", "data", "--quick", "--out", data.to_str().unwrap()]);
    let (model, report) = train(&data, "a.safetensors");
    let (again, _) = train(&data, "b.safetensors");
    assert!(
        std::fs::read(&model).expect("a") == std::fs::read(&again).expect("b"),
        "the same data and flags give the same model bytes"
    );
    assert_eq!(report["domain"], "mobipick");
    let held = &report["heldout"];
    assert!(held["decisions"].as_u64().is_some_and(|n| n > 0), "runs were held out: {report}");
    let summary = ok(&[
        "eval",
        "--quick",
        "--json",
        "--modes",
        "first,learned",
        "--policy",
        model.to_str().unwrap(),
        "--seed",
        "9",
        "--jobs",
        "2",
    ]);
    let rows = learned_rows(&summary);
    assert_eq!(rows.len(), 1, "one learned row: {summary}");
    assert_eq!(rows[0]["runs"], 60, "30 labs x 2 seeds");
}

#[test]
fn a_benchmark_domains_policy_is_evaluated_and_refused_for_mobipick() {
    let data = temp("fetch");
    let training = fetch_problems("training");
    ok(&[
        &["learn", "data", "--domain", "fetch", "--problems", &training][..],
        &["--scenarios", "6", "--seeds", "2", "--rollouts", "20", "--out", data.to_str().unwrap()],
    ]
    .concat());
    let (model, _) = train(&data, "fetch.safetensors");
    let m = model.to_str().unwrap();
    let auto = fetch_problems("auto");
    let summary = ok(&[
        "eval",
        "--domain",
        "fetch",
        "--problems",
        &auto,
        "--quick",
        "--json",
        "--modes",
        "first,learned",
        "--policy",
        m,
    ]);
    assert_eq!(learned_rows(&summary).len(), 1, "{summary}");
    let lab = temp("lab").join("lab.toml");
    let text = ok(&["generate", "--objects", "3", "--tables", "3", "--seed", "4"]);
    std::fs::write(&lab, text).expect("a scenario file");
    let empty = temp("empty");
    let e = empty.to_str().unwrap();
    let out = empty.join("m.safetensors");
    let o = out.to_str().unwrap();
    all_refused(vec![
        (
            vec!["eval", "--quick", "--modes", "first,learned", "--policy", m],
            "it is for domain fetch, not mobipick",
        ),
        (vec!["run", lab.to_str().unwrap(), "--policy", m], "it is for domain fetch, not mobipick"),
        (vec!["learn", "train", e, "--kind", "policy", "--out", o], "no decisions-*.arrow"),
        (vec!["learn", "train", e, "--kind", "heuristic", "--out", o], "not yet"),
        (
            vec![
                "learn",
                "train",
                data.to_str().unwrap(),
                "--kind",
                "policy",
                "--holdout",
                "1",
                "--out",
                o,
            ],
            "--holdout",
        ),
        (vec!["eval", "--quick", "--modes", "first,learned"], "needs --policy"),
        (vec!["eval", "--quick", "--modes", "first", "--policy", m], "add learned to --modes"),
    ]);
    assert!(!out.exists(), "nothing written when refused");
}
