//! Exit codes by their rule (1: the run failed, e.g. an output that cannot
//! be written; 2: bad input), and no input taken from the working
//! directory without the user naming it.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Run `rae` in `dir`: exit code and standard error.
fn rae_in(dir: &Path, args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_rae"))
        .current_dir(dir)
        .args(args)
        .output()
        .expect("the rae binary runs");
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stderr).into_owned())
}

/// An empty folder outside the repository.
fn elsewhere(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("exit-rules").join(name);
    std::fs::create_dir_all(&dir).expect("a temporary folder");
    dir
}

#[test]
fn an_output_that_cannot_be_written_exits_1() {
    // Nothing can be created in /proc, not even by root.
    let (code, err) = rae_in(&root(), &["save-decision", "--out", "/proc/rae-decision.json"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("/proc/rae-decision.json") && err.contains("cannot write"), "{err}");
}

#[test]
fn a_figure_without_a_known_extension_is_bad_input_found_before_the_run() {
    for out in ["/tmp/figure", "/tmp/figure.jpeg"] {
        let (code, err) =
            rae_in(&root(), &["plot", "tree", "scenarios/1.1-box-used.toml", "--out", out]);
        assert_eq!(code, 2, "{out}: {err}");
        assert!(err.contains("unknown figure format"), "{err}");
    }
}

#[test]
fn a_decision_file_needs_its_scenario_named() {
    let dir = elsewhere("check");
    let decision = root().join("benches/data/decision-1.1.json");
    let decision = decision.to_str().expect("utf-8 path");
    let (code, err) = rae_in(&dir, &["check", decision]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("give --scenario FILE"), "{err}");
    assert!(!err.contains("scenarios/1.1-box-used.toml"), "no file the user never named: {err}");
    let scenario = root().join("scenarios/1.1-box-used.toml");
    let (code, err) = rae_in(&dir, &["check", decision, "--scenario", scenario.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
}

#[test]
fn a_default_input_that_is_not_here_names_its_flag() {
    let dir = elsewhere("bench");
    let (code, err) = rae_in(&dir, &["bench"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("give --scenario FILE"), "{err}");
    let scenario = root().join("scenarios/1.1-box-used.toml");
    let (code, err) = rae_in(&dir, &["bench", "--scenario", scenario.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("give --decision FILE"), "{err}");
    let (code, err) = rae_in(&dir, &["save-decision"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("give --scenario FILE"), "{err}");
}

#[test]
fn an_empty_scenario_is_named_without_a_line() {
    let dir = elsewhere("empty");
    std::fs::write(dir.join("empty.toml"), "").expect("write");
    let (code, err) = rae_in(&dir, &["check", "empty.toml"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.starts_with("rae: empty.toml: the file is empty"), "{err}");
}

#[test]
fn an_endless_scenario_is_refused_at_its_cap() {
    let (code, err) = rae_in(&root(), &["run", "/dev/zero"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("larger than"), "{err}");
}
