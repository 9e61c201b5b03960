//! `rae calibrate`: logs of a lab whose grasps work about half as often as
//! the expert believes and take longer, fitted into a new scenario whose
//! estimates moved toward the truth and whose every other byte (the
//! `[truth]` included) is the original's; bad logs refused naming the
//! file and line; no file overwritten.

#[path = "support/rae_cmd.rs"]
mod rae_cmd;

use rae_cmd::{rae, root, s};
use std::path::{Path, PathBuf};

fn scratch(test: &str) -> PathBuf {
    rae_cmd::scratch("calibrate", test)
}

/// Trial 1.1 with grasps of about half the chance the expert gives
/// (0.85-0.95) and 20 s where the expert says 14.
fn worse_grasps(dir: &Path) -> PathBuf {
    let text = std::fs::read_to_string(root().join("scenarios/1.1-box-used.toml")).expect("1.1");
    let mut out = String::new();
    for line in text.lines() {
        let line = match line.strip_prefix("grasp = ") {
            Some(_) => "grasp = 0.45                  # the truth: half as good".to_string(),
            None => line.to_string(),
        };
        out.push_str(&line);
        out.push('\n');
        if line.starts_with("[truth]") {
            out.push_str("grasp_time = 20.0\n");
        }
    }
    let path = dir.join("worse-grasps.toml");
    std::fs::write(&path, out).expect("the variant is written");
    path
}

/// Run `scenario` with `seed`, logging to `log`.
fn logged(scenario: &Path, seed: u64, log: &Path) {
    let seed = seed.to_string();
    let out =
        rae(&["run", s(scenario), "--seed", &seed, "--rollouts", "100", "--json", "--log", s(log)]);
    assert!(out.status.success(), "run {seed}: {}", String::from_utf8_lossy(&out.stderr));
}

/// The lines of a scenario that are not estimates: everything outside
/// `[estimates]` but objects' `success` lines.
fn not_estimates(text: &str) -> Vec<&str> {
    let mut table = "";
    text.lines()
        .filter(|l| {
            if l.starts_with('[') {
                table = l;
                return true;
            }
            !(table.starts_with("[estimates]")
                || (table == "[[objects]]" && l.starts_with("success =")))
        })
        .collect()
}

fn success_of(v: &toml::Value, object: &str) -> f64 {
    let objects = v["objects"].as_array().expect("objects");
    let o = objects.iter().find(|o| o["name"].as_str() == Some(object)).expect("the object");
    o["success"].as_float().expect("a success")
}

#[test]
fn logs_of_a_worse_lab_move_the_estimates_and_nothing_else() {
    let dir = scratch("fit");
    let scenario = worse_grasps(&dir);
    let before = std::fs::read(&scenario).expect("the scenario");
    let logs: Vec<PathBuf> = (1..=4).map(|k| dir.join(format!("run-{k}.jsonl"))).collect();
    for (k, log) in logs.iter().enumerate() {
        logged(&scenario, 100 + k as u64, log);
    }
    let new = dir.join("calibrated.toml");
    let mut args = vec!["calibrate"];
    args.extend(logs.iter().map(|p| s(p)));
    args.extend(["--scenario", s(&scenario), "--out", s(&new)]);
    let out = rae(&args);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(stdout.contains("grasp_time") && stdout.contains("95 % interval"), "{stdout}");
    assert_eq!(std::fs::read(&scenario).expect("the scenario"), before, "FILE untouched");

    let (old_text, new_text) =
        (String::from_utf8(before).expect("text"), std::fs::read_to_string(&new).expect("NEW"));
    assert_eq!(not_estimates(&old_text), not_estimates(&new_text), "only estimates change");
    let old: toml::Value = toml::from_str(&old_text).expect("the scenario parses");
    let fitted: toml::Value = toml::from_str(&new_text).expect("NEW parses");
    assert_eq!(old["truth"], fitted["truth"]);
    // Grasp times: 20 s in the lab, 14 believed: moved up, not past the truth.
    let g = fitted["estimates"]["grasp_time"].as_float().expect("grasp_time written");
    assert!(g > 14.0 && g <= 20.5, "grasp_time {g}");
    // With its fitted spread, for the model to draw grasp times from.
    let spread = fitted["estimates"]["grasp_time_spread"].as_float().expect("a spread written");
    assert!(spread > 0.0 && spread < 1.0, "grasp_time_spread {spread}");
    // The tools' grasps, about half as good as believed: their fitted
    // successes are lower on the whole (a tool grasped 4 times, 4 times
    // well, may move up), and the box's loaded grasps too.
    let tools = ["multimeter", "power_drill", "mustard", "relay"];
    let mean = |v: &toml::Value| tools.iter().map(|o| success_of(v, o)).sum::<f64>() / 4.0;
    assert!(mean(&fitted) < mean(&old) - 0.02, "{} -> {}: {stdout}", mean(&old), mean(&fitted));
    let loaded = fitted["estimates"]["loaded_box_grasp"].as_float().expect("loaded_box_grasp");
    assert!(loaded < 0.9, "loaded_box_grasp {loaded}");
    // NEW reads as a scenario rae runs.
    let check = rae(&["check", s(&new)]);
    assert!(check.status.success(), "{}", String::from_utf8_lossy(&check.stderr));
    // Calibrating again does not overwrite NEW.
    let again = rae(&args);
    assert_eq!(again.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&again.stderr).contains("exists"),
        "{}",
        String::from_utf8_lossy(&again.stderr)
    );
    assert_eq!(std::fs::read_to_string(&new).expect("NEW"), new_text);
    std::fs::remove_dir_all(&dir).expect("cleaned");
}

#[test]
fn truncated_logs_and_logs_of_other_scenarios_are_refused() {
    let dir = scratch("refuse");
    let scenario = worse_grasps(&dir);
    let log = dir.join("run.jsonl");
    logged(&scenario, 7, &log);
    let text = std::fs::read_to_string(&log).expect("the log");
    let lines: Vec<&str> = text.lines().collect();
    let cut = dir.join("cut.jsonl");
    std::fs::write(&cut, lines[..lines.len() - 1].join("\n") + "\n").expect("cut");
    let new = dir.join("new.toml");
    let out = rae(&["calibrate", s(&log), s(&cut), "--scenario", s(&scenario), "--out", s(&new)]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("cut.jsonl") && err.contains(&format!("line {}", lines.len() - 1)),
        "{err}"
    );
    assert!(!new.exists());
    // A log of trial 1.2 is not a log of this scenario.
    let other = dir.join("other.jsonl");
    logged(&root().join("scenarios/1.2-box-unavailable.toml"), 1, &other);
    let out = rae(&["calibrate", s(&other), "--scenario", s(&scenario), "--out", s(&new)]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("other.jsonl, line 1, field `header.trial`"), "{err}");
    assert!(!new.exists());
    // NEW may not be the scenario itself.
    let out = rae(&["calibrate", s(&log), "--scenario", s(&scenario), "--out", s(&scenario)]);
    assert_eq!(out.status.code(), Some(2));
    // A prior weight of nothing is no prior.
    let flag = [
        "calibrate",
        s(&log),
        "--scenario",
        s(&scenario),
        "--out",
        s(&new),
        "--probability-weight",
        "0",
    ];
    let out = rae(&flag);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("--probability-weight 0 is out of range"), "{err}");
    assert!(!new.exists());
    std::fs::remove_dir_all(&dir).expect("cleaned");
}
