//! Outputs never overwrite inputs: `--log` or `--mcap` on the scenario
//! read, `--log` and `--mcap` on one file, and `rae trials` whose trial
//! logs would land on one file are refused with exit 2 naming the clash,
//! files compared by device and inode (through symlinks and hard links).

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn rae(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_rae"))
        .current_dir(root())
        .args(args)
        .output()
        .expect("the rae binary runs");
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stderr).into_owned())
}

/// A fresh folder for one test.
fn dir(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("outputs").join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

/// A copy of scenario 1.1 at `path`, with its trial id set to `trial`.
fn scenario(path: &Path, trial: &str) -> String {
    let text = std::fs::read_to_string(root().join("scenarios/1.1-box-used.toml")).expect("1.1");
    let text = text.replacen("trial = \"1.1\"", &format!("trial = {trial:?}"), 1);
    std::fs::write(path, &text).expect("write the scenario");
    text
}

fn s(p: &Path) -> &str {
    p.to_str().expect("a UTF-8 path")
}

/// Refused with exit 2, the message containing `what`, and the scenario
/// untouched.
fn refused(args: &[&str], what: &str, sc: &Path, text: &str) {
    let (code, err) = rae(args);
    assert_eq!(code, 2, "{args:?}: {err}");
    assert!(err.contains(what), "{args:?}: wanted {what:?} in: {err}");
    assert_eq!(std::fs::read_to_string(sc).expect("the scenario is there"), text, "{args:?}");
}

#[test]
fn an_output_on_the_scenario_is_refused() {
    let d = dir("on-scenario");
    let sc = d.join("sc.toml");
    let text = scenario(&sc, "1.1");
    let link = d.join("link.jsonl");
    std::os::unix::fs::symlink(&sc, &link).expect("symlink");
    let hard = d.join("hard.mcap");
    std::fs::hard_link(&sc, &hard).expect("hard link");
    let fast = ["--mode", "first"];
    for flag in ["--log", "--mcap"] {
        for out in [&sc, &link, &hard] {
            let mut args = vec!["run", s(&sc), flag, s(out)];
            args.extend(fast);
            refused(&args, "is the scenario", &sc, &text);
        }
    }
}

#[test]
fn log_and_mcap_on_one_file_are_refused() {
    let d = dir("one-file");
    let sc = d.join("sc.toml");
    let text = scenario(&sc, "1.1");
    let out = d.join("out.bin");
    let run = |log: &Path, mcap: &Path| {
        vec!["run", s(&sc), "--mode", "first", "--log", s(log), "--mcap", s(mcap)]
            .into_iter()
            .map(String::from)
            .collect::<Vec<_>>()
    };
    let args = run(&out, &out);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    refused(&args, "--log and --mcap are one file", &sc, &text);
    // The same file by two names: a path with `.` in it, a symlink, a hard link.
    let dotted = d.join(".").join("out.bin");
    let args = run(&out, &dotted);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    refused(&args, "--log and --mcap are one file", &sc, &text);
    std::fs::write(&out, "old").expect("write");
    let link = d.join("link.bin");
    std::os::unix::fs::symlink(&out, &link).expect("symlink");
    let hard = d.join("hard.bin");
    std::fs::hard_link(&out, &hard).expect("hard link");
    for other in [&link, &hard] {
        let args = run(&out, other);
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        refused(&args, "--log and --mcap are one file", &sc, &text);
    }
    assert_eq!(std::fs::read_to_string(&out).expect("out"), "old", "nothing was written");
}

#[test]
fn trials_whose_logs_would_share_a_file_are_refused() {
    for (a, b, name) in [("1.1", "1.1", "equal"), ("x/y", "x y", "replaced")] {
        let d = dir(name);
        let scs = d.join("scenarios");
        std::fs::create_dir_all(&scs).expect("dir");
        let first = scs.join("a.toml");
        let text = scenario(&first, a);
        scenario(&scs.join("b.toml"), b);
        let log = d.join("run.jsonl");
        let args =
            ["trials", "--dir", s(&scs), "--mode", "first", "--rollouts", "1", "--log", s(&log)];
        refused(&args, "would write one log", &first, &text);
        let mcap = d.join("run.mcap");
        let args =
            ["trials", "--dir", s(&scs), "--mode", "first", "--rollouts", "1", "--mcap", s(&mcap)];
        refused(&args, "would write one log", &first, &text);
        assert!(std::fs::read_dir(&d).expect("dir").count() == 1, "no log was written");
    }
}

#[test]
fn a_trial_log_on_a_scenario_is_refused() {
    let d = dir("trial-on-scenario");
    let scs = d.join("scenarios");
    std::fs::create_dir_all(&scs).expect("dir");
    let victim = scs.join("run-1.1.toml");
    let text = scenario(&victim, "1.1");
    // `--log scenarios/run.toml` makes `scenarios/run-1.1.toml`: the scenario.
    let log = scs.join("run.toml");
    let args = ["trials", "--dir", s(&scs), "--mode", "first", "--log", s(&log)];
    refused(&args, "is the scenario", &victim, &text);
}
