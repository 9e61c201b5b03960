//! `rae eval report`: EVALUATION.md's tables are written from a summary,
//! and its deterministic `first` row is what the code gives today.

use std::path::{Path, PathBuf};
use std::process::Command;

fn rae(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_rae")).args(args).output().expect("rae runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn repo(file: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").join(file)
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rae-eval-report-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir.join(name)
}

/// The `first` row of the committed EVALUATION.md equals the one the
/// default evaluation's `first` arm gives now (`first` draws nothing from
/// a planner: 300 runs, a few seconds). Rerun `rae eval report
/// docs/eval/summary.json --write EVALUATION.md` after regenerating.
#[test]
fn the_documented_first_row_is_what_the_code_gives() {
    let out = temp("first");
    let dir = out.to_str().expect("utf-8 path");
    let (code, _, err) = rae(&["eval", "--modes", "first", "--json", "--out", dir]);
    assert_eq!(code, 0, "{err}");
    let summary = out.join("summary.json");
    let (code, tables, err) = rae(&["eval", "report", summary.to_str().expect("utf-8")]);
    assert_eq!(code, 0, "{err}");
    let now = rae_eval::markdown::first_row(&tables).expect("a first row").to_string();
    let doc = std::fs::read_to_string(repo("EVALUATION.md")).expect("EVALUATION.md");
    let block = rae_eval::markdown::generated(&doc).expect("EVALUATION.md has the report markers");
    let documented = rae_eval::markdown::first_row(block).expect("EVALUATION.md has a first row");
    assert_eq!(documented, now, "EVALUATION.md's first row against `rae eval --modes first`");
    std::fs::remove_dir_all(&out).expect("rm");
}

/// The committed tables are exactly what the committed summary gives.
#[test]
fn the_documents_hold_the_tables_of_the_committed_summary() {
    let summary = repo("docs/eval/summary.json");
    let (code, tables, err) = rae(&["eval", "report", summary.to_str().expect("utf-8")]);
    assert_eq!(code, 0, "{err}");
    for file in ["EVALUATION.md", "docs/eval/README.md"] {
        let doc = std::fs::read_to_string(repo(file)).expect("document");
        let block = rae_eval::markdown::generated(&doc)
            .unwrap_or_else(|| panic!("{file} has no report markers"));
        assert_eq!(block, tables.trim(), "{file}: rerun `rae eval report --write {file}`");
    }
}

#[test]
fn write_rewrites_between_the_markers_and_refuses_a_document_without_them() {
    let summary = repo("docs/eval/summary.json");
    let s = summary.to_str().expect("utf-8");
    let doc = temp("doc.md");
    let (b, e) = (rae_eval::markdown::BEGIN, rae_eval::markdown::END);
    std::fs::write(&doc, format!("# Before\n\n{b}\nstale\n{e}\n\nAfter.\n")).expect("write");
    let (code, _, err) = rae(&["eval", "report", s, "--write", doc.to_str().expect("utf-8")]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&doc).expect("read");
    assert!(text.starts_with("# Before\n\n") && text.ends_with(&format!("{e}\n\nAfter.\n")));
    assert!(!text.contains("stale") && text.contains("| first (RAE alone) |"), "{text}");
    std::fs::write(&doc, "no markers\n").expect("write");
    let (code, _, err) = rae(&["eval", "report", s, "--write", doc.to_str().expect("utf-8")]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("begin marker"), "{err}");
    let (code, _, err) = rae(&["eval", "report", doc.to_str().expect("utf-8")]);
    assert_eq!(code, 2, "a summary that is not one: {err}");
    std::fs::remove_file(&doc).expect("rm");
}
