//! The `rae` command as a user runs it: trials as JSON, a log turned into a
//! figure, and a bad scenario file refused with its line.

use std::path::PathBuf;
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn rae(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_rae"))
        .current_dir(root())
        .args(args)
        .output()
        .expect("the rae binary runs")
}

#[test]
fn trials_json_has_the_documented_keys_for_all_six_trials() {
    let out = rae(&["trials", "--json", "--rollouts", "100"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let rows: Vec<serde_json::Value> = serde_json::from_slice(&out.stdout).expect("a JSON array");
    let trials: Vec<&str> =
        rows.iter().map(|r| r["trial"].as_str().expect("trial is a string")).collect();
    assert_eq!(trials, ["1.1", "1.2", "2.1", "3.1", "3.2", "3.3"]);
    for r in &rows {
        for key in ["utility", "collected", "total", "planning_s", "acting_s"] {
            assert!(r[key].is_number(), "{key} in {r}");
        }
        assert!(r["box_used"].is_boolean());
        assert!(r["first_table"].is_string() || r["first_table"].is_null());
    }
}

#[test]
fn a_log_becomes_a_heatmap_and_an_mcap_file() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli-log");
    std::fs::create_dir_all(&dir).expect("temp dir");
    let (log, mcap, png) = (dir.join("run.jsonl"), dir.join("run.mcap"), dir.join("heat.png"));
    let out = rae(&[
        "run",
        "scenarios/1.2-box-unavailable.toml",
        "--rollouts",
        "50",
        "--log",
        log.to_str().expect("utf-8 path"),
        "--mcap",
        mcap.to_str().expect("utf-8 path"),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let out = rae(&[
        "plot",
        "heatmap",
        log.to_str().expect("utf-8"),
        "--out",
        png.to_str().expect("utf-8"),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let bytes = std::fs::read(&png).expect("the figure was written");
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    let head = std::fs::read(&mcap).expect("the MCAP file was written");
    assert_eq!(&head[..8], b"\x89MCAP0\r\n");
}

#[test]
fn a_bad_scenario_is_refused_with_its_field_and_line() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli-bad");
    std::fs::create_dir_all(&dir).expect("temp dir");
    let good = std::fs::read_to_string(root().join("scenarios/1.1-box-used.toml")).expect("reads");
    let bad = good.replacen("reward = 30.0", "reward = -3.0", 1);
    let line = bad.lines().position(|l| l.starts_with("reward = -3.0")).expect("edited") + 1;
    let file = dir.join("bad.toml");
    std::fs::write(&file, bad).expect("writes");
    let out = rae(&["run", file.to_str().expect("utf-8")]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains(&format!("bad.toml:{line}:")), "{err}");
    assert!(err.contains("objects[1].reward"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}
