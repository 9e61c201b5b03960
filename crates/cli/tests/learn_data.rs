//! `rae learn data` as a user meets it (issue 29, item 1): a tiny dataset
//! whose rows are the planner decisions `rae eval` logs for the same
//! plan, the same bytes from the same seed, and bad flags refused.

use serde_json::Value;
use std::path::{Path, PathBuf};

#[path = "support/refused.rs"]
mod refused;
use refused::{all_refused, ok};

/// A fresh folder of this test binary's.
fn temp(name: &str) -> PathBuf {
    refused::temp_in("learn", name)
}

/// The planner decisions `rae eval` logged in its rows (runs-1-of-1.jsonl).
fn eval_decisions(dir: &Path) -> usize {
    let text = std::fs::read_to_string(dir.join("runs-1-of-1.jsonl")).expect("eval rows");
    text.lines()
        .map(|l| {
            let v: Value = serde_json::from_str(l).expect("a JSON row");
            v["decisions"].as_u64().expect("decisions") as usize
        })
        .sum()
}

/// The context length docs/learning-data.md gives a domain's schema
/// version: its section's `C = N`.
fn documented_context(domain: &str, version: u32) -> Option<usize> {
    let doc = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../docs/learning-data.md"
    ))
    .expect("the dataset guide")
    .to_lowercase();
    let heading = format!("### {} (schema version {version})", domain.to_lowercase());
    let section = doc.split(&heading).nth(1)?.split("\n### ").next()?;
    let n = section.split("(c = ").nth(1)?.split(')').next()?;
    n.trim().parse().ok()
}

/// Learn data and evaluate the same plan; rows, decisions and the file.
fn dataset_and_eval(name: &str, domain: &[&str]) {
    let (data, eval) = (temp(&format!("{name}-data")), temp(&format!("{name}-eval")));
    let plan = ["--scenarios", "2", "--seeds", "1", "--rollouts", "20", "--seed", "5"];
    let out =
        ok(&[&["learn", "data", "--json", "--out", data.to_str().unwrap()], domain, &plan[..]]
            .concat());
    let v: Value = serde_json::from_str(&out).expect("one JSON object");
    let rows = v["rows"].as_u64().expect("rows") as usize;
    assert!(rows > 0, "a tiny set still has planner decisions: {out}");
    assert_eq!(v["planner_decisions"].as_u64(), Some(rows as u64), "{out}");
    let file = data.join("decisions-1-of-1.arrow");
    let (meta, read) = learn::read_file(&file).expect("the file reads back");
    assert_eq!(read, rows);
    assert_eq!(meta.format, learn::FORMAT);
    assert_eq!(
        Some(meta.features.context.len()),
        documented_context(&meta.features.domain, meta.features.version),
        "docs/learning-data.md gives the {name} context's length as the schema has it"
    );
    ok(&[
        &["eval", "--modes", "upom", "--jobs", "1", "--json", "--out", eval.to_str().unwrap()],
        domain,
        &plan[..],
    ]
    .concat());
    assert_eq!(rows, eval_decisions(&eval), "rows = the evaluation's planner decisions");

    // The same flags, on another number of threads: the same bytes.
    let again = temp(&format!("{name}-again"));
    ok(&[&["learn", "data", "--jobs", "1", "--out", again.to_str().unwrap()], domain, &plan[..]]
        .concat());
    let a = std::fs::read(&file).expect("first file");
    let b = std::fs::read(again.join("decisions-1-of-1.arrow")).expect("second file");
    assert!(a == b, "the same seed gives the same bytes");
}

#[test]
fn mobipick_rows_are_the_planner_decisions_and_reproducible() {
    dataset_and_eval("mobipick", &[]);
}

#[test]
fn fetch_rows_are_the_planner_decisions_and_reproducible() {
    let problems = concat!(env!("CARGO_MANIFEST_DIR"), "/../../problems/reference/fetch/training");
    dataset_and_eval("fetch", &["--domain", "fetch", "--problems", problems]);
}

#[test]
fn shards_write_one_file_each_and_add_up() {
    let dir = temp("shards");
    let d = dir.to_str().unwrap();
    let plan = ["--scenarios", "3", "--seeds", "1", "--rollouts", "10", "--json"];
    let rows = |out: String| {
        let v: Value = serde_json::from_str(&out).expect("JSON");
        v["rows"].as_u64().expect("rows")
    };
    let whole = rows(ok(&[&["learn", "data", "--out", d], &plan[..]].concat()));
    let one = rows(ok(&[&["learn", "data", "--out", d, "--shard", "1/2"], &plan[..]].concat()));
    let two = rows(ok(&[&["learn", "data", "--out", d, "--shard", "2/2"], &plan[..]].concat()));
    assert_eq!(one + two, whole);
    for f in ["decisions-1-of-1.arrow", "decisions-1-of-2.arrow", "decisions-2-of-2.arrow"] {
        assert!(dir.join(f).is_file(), "{f}");
    }
}

#[test]
fn bad_flags_are_refused_saying_what_is_wrong() {
    let d = temp("bad");
    let d = d.to_str().unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["learn", "data", "--out", d, "--shard", "3/2"], "--shard 3/2"),
        (vec!["learn", "data", "--out", d, "--shard", "x"], "expected K/N"),
        (vec!["learn", "data", "--out", d, "--domain", "chess"], "--domain"),
        (vec!["learn", "data", "--out", d, "--rollouts", "0"], "--rollouts"),
        (vec!["learn", "data", "--out", d, "--domain", "deliver"], "no such problem folder"),
        (vec!["learn", "data", "--out", d, "--quick", "--seeds", "2"], "--seeds"),
    ];
    all_refused(cases);
}

#[test]
fn nav_rows_are_the_planner_decisions_and_reproducible() {
    let problems = concat!(env!("CARGO_MANIFEST_DIR"), "/../../problems/reference/nav/training");
    dataset_and_eval("nav", &["--domain", "nav", "--problems", problems]);
}

#[test]
fn rescue_rows_are_the_planner_decisions_and_reproducible() {
    let problems = concat!(env!("CARGO_MANIFEST_DIR"), "/../../problems/reference/rescue/training");
    dataset_and_eval("rescue", &["--domain", "rescue", "--problems", problems]);
}

/// deliver has no `training/` problems: its `auto/` ones, named.
#[test]
fn deliver_rows_are_the_planner_decisions_and_reproducible() {
    let problems = concat!(env!("CARGO_MANIFEST_DIR"), "/../../problems/reference/deliver/auto");
    dataset_and_eval("deliver", &["--domain", "deliver", "--problems", problems]);
}

#[test]
fn explore_rows_are_the_planner_decisions_and_reproducible() {
    let problems =
        concat!(env!("CARGO_MANIFEST_DIR"), "/../../problems/reference/explore/training");
    dataset_and_eval("explore", &["--domain", "explore", "--problems", problems]);
}
