//! Exit codes and the closed pipe, as a user meets them: 2 for bad input
//! (naming what is wrong), 0 and silence when the reader of standard output
//! goes away, a deadline that bounds a run asked for a billion rollouts.

use std::io::Read;
use std::path::PathBuf;
use std::process::{Command, Stdio};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn rae(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_rae"))
        .current_dir(root())
        .args(args)
        .output()
        .expect("the rae binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn temp(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("exits");
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir.join(name)
}

#[test]
fn bad_input_exits_2_and_names_what_is_wrong() {
    let scenario = "scenarios/1.1-box-used.toml";
    let bad_toml = temp("bad.toml");
    let text = std::fs::read_to_string(root().join(scenario)).expect("1.1");
    std::fs::write(&bad_toml, text.replace("c2 = 0.8", "c2 = 0.8\nk2 = 1")).expect("write");
    let nan_toml = temp("nan.toml");
    std::fs::write(&nan_toml, text.replace("angle_sensitivity = 1.0", "angle_sensitivity = nan"))
        .expect("write");
    let (bad, nan) = (bad_toml.to_str().expect("utf-8"), nan_toml.to_str().expect("utf-8"));
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["run", "no-such-file.toml"], "no-such-file.toml"),
        (vec!["run", bad], "k2"),
        (vec!["run", nan], "objects[2].angle_sensitivity"),
        (vec!["check", nan], "objects[2].angle_sensitivity"),
        (vec!["run", scenario, "--rollouts", "0"], "--rollouts"),
        (vec!["run", scenario, "--workers", "65"], "--workers"),
        (vec!["run", scenario, "--deadline", "0"], "--deadline"),
        (vec!["run", scenario, "--deadline=-1"], "--deadline"),
        (vec!["sweep", "--seeds", "0"], "--seeds"),
        (vec!["sweep", "--jobs", "0"], "--jobs"),
        (vec!["plot", "heatmap", scenario, "x.jsonl", "--out", "h.png"], "x.jsonl"),
        (vec!["plot", "tree", "notes.txt", "--out", "t.svg"], "notes.txt"),
        (vec!["bench", "--decision", "no-such-decision.json"], "no-such-decision.json"),
        (vec!["trials", "--dir", "no-such-folder"], "no-such-folder"),
        (vec!["run", "--frobnicate"], "--frobnicate"),
    ];
    let mut wrong = Vec::new();
    for (args, names) in cases {
        let (code, _, err) = rae(&args);
        if code != 2 || !err.contains(names) || err.contains("panicked") {
            wrong.push(format!("rae {}: exit {code}, stderr `{}`", args.join(" "), err.trim()));
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

#[test]
fn an_io_error_keeps_its_path_and_says_its_cause_once() {
    let (code, _, err) = rae(&["run", "no-such-file.toml"]);
    assert_eq!(code, 2);
    assert_eq!(err.matches("No such file").count(), 1, "{err}");
    assert_eq!(err.matches("no-such-file.toml").count(), 1, "{err}");
}

#[test]
fn check_accepts_the_planner_settings_named_in_a_scenario_and_refuses_other_names() {
    let text = std::fs::read_to_string(root().join("scenarios/1.1-box-used.toml")).expect("1.1");
    let with = |line: &str, name: &str| {
        let path = temp(name);
        std::fs::write(&path, text.replacen("\n[planner]\n", &format!("\n[planner]\n{line}\n"), 1))
            .expect("write");
        path
    };
    for line in
        [r#"outcome_keys = "label""#, r#"outcome_keys = "state""#, r#"depth_cut = "task_entry""#]
    {
        let path = with(line, "planner-ok.toml");
        let (code, out, err) = rae(&["check", path.to_str().expect("utf-8")]);
        assert_eq!(code, 0, "{line}: {err}");
        assert!(out.contains("valid"), "{line}: {out}");
    }
    let path = with(r#"outcome_keys = "hash""#, "planner-bad.toml");
    let (code, _, err) = rae(&["check", path.to_str().expect("utf-8")]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("planner.outcome_keys") && err.contains("`state`"), "{err}");
}

#[test]
fn a_byte_order_mark_is_accepted() {
    let text = std::fs::read(root().join("scenarios/1.1-box-used.toml")).expect("1.1");
    let path = temp("bom.toml");
    std::fs::write(&path, [&b"\xef\xbb\xbf"[..], &text].concat()).expect("write");
    let (code, out, err) = rae(&["check", path.to_str().expect("utf-8")]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("valid"), "{out}");
}

#[test]
fn a_closed_pipe_ends_every_command_quietly() {
    let commands: [&[&str]; 5] = [
        &["sweep", "--seeds", "3", "--rollouts", "20"],
        &["trials", "--rollouts", "20"],
        &["trials", "--rollouts", "20", "--json"],
        &["run", "scenarios/1.1-box-used.toml", "--rollouts", "20"],
        &["ranges"],
    ];
    for args in commands {
        for keep in [0usize, 10] {
            let mut child = Command::new(env!("CARGO_BIN_EXE_rae"))
                .current_dir(root())
                .args(args)
                .stdout(Stdio::piped())
                .stderr(Stdio::piped())
                .spawn()
                .expect("rae starts");
            let mut stdout = child.stdout.take().expect("piped");
            let mut first = vec![0u8; keep];
            stdout.read_exact(&mut first).expect("some output");
            drop(stdout); // the reader goes away, as `| head -c 10` does
            let out = child.wait_with_output().expect("rae ends");
            let err = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(0), "rae {}: {err}", args.join(" "));
            assert!(err.is_empty(), "rae {}: stderr `{err}`", args.join(" "));
        }
    }
}

#[test]
fn a_deadline_bounds_a_run_asked_for_a_billion_rollouts() {
    let (code, out, err) = rae(&[
        "run",
        "scenarios/1.1-box-used.toml",
        "--rollouts",
        "100000000",
        "--deadline",
        "0.01",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("a JSON result");
    assert!(v["collected"].as_u64().is_some_and(|n| n > 0), "{v}");
    // Seven or so decisions of 10 ms each: far below what 10^8 rollouts take.
    assert!(v["planning_s"].as_f64().is_some_and(|s| s < 5.0), "{v}");
}
