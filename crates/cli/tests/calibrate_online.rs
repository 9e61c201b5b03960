//! Online calibration (`[planner] calibrate_online`, issue 28 item 3): on
//! the lab whose grasps work half the time, the estimates move within one
//! run and the log records each update; the updates are the evidence `rae
//! calibrate` reads from the same log (without forgetting, the last update
//! of each estimate is what `rae calibrate` fits); and a file that says
//! `calibrate_online = false` logs what it logged before, byte for byte.

use runlog::{Event, LogLine};
use std::collections::BTreeMap;
#[path = "support/rae_cmd.rs"]
mod rae_cmd;

use rae_cmd::{rae, root, s};
use std::path::{Path, PathBuf};

fn scratch(test: &str) -> PathBuf {
    rae_cmd::scratch("online", test)
}

/// Run `scenario` (100 rollouts a decision) logging to `log`, and read the
/// log back (the reader checks every rule of the schema).
fn logged(scenario: &Path, log: &Path) -> Vec<LogLine> {
    let out = rae(&["run", s(scenario), "--rollouts", "100", "--json", "--log", s(log)]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    runlog::load_jsonl(log).unwrap_or_else(|e| panic!("{}: {e}", log.display()))
}

/// Every `estimates_updated` value in order: (line, name, value).
fn updates(lines: &[LogLine]) -> Vec<(u64, String, f64)> {
    let mut out = Vec::new();
    for l in lines {
        if let Event::EstimatesUpdated { values, .. } = &l.event {
            out.extend(values.iter().map(|v| (l.seq, v.name.clone(), v.value)));
        }
    }
    out
}

/// `text` with `line` added at the top of its `[planner]` table.
fn with_planner_line(text: &str, line: &str) -> String {
    assert!(text.contains("\n[planner]\n"));
    text.replacen("\n[planner]\n", &format!("\n[planner]\n{line}\n"), 1)
}

#[test]
fn grasps_worse_than_believed_move_the_estimates_within_one_run() {
    let dir = scratch("worse");
    let scenario = root().join("scenarios/changing/grasps-worse.toml");
    let lines = logged(&scenario, &dir.join("run.jsonl"));
    let ups = updates(&lines);
    assert!(!ups.is_empty(), "no estimates_updated line");
    // The grasps' estimates (0.85-0.95 believed, 0.5 true) fell on the
    // whole: the last value of each object's success seen, below its prior.
    let mut last: BTreeMap<&str, f64> = BTreeMap::new();
    for (_, name, v) in &ups {
        if let Some(o) = name.strip_suffix(".success") {
            last.insert(o, *v);
        }
    }
    let prior = |o: &str| match o {
        "multimeter" | "relay" => 0.9,
        "power_drill" => 0.88,
        "mustard" => 0.85,
        "klt_box" => 0.95,
        other => panic!("no object {other}"),
    };
    assert!(!last.is_empty(), "no grasp moved an estimate: {ups:?}");
    let drop: f64 = last.iter().map(|(o, v)| prior(o) - v).sum::<f64>() / last.len() as f64;
    assert!(drop > 0.02, "mean fall of the grasped objects' success {drop}: {last:?}");
    // The planner decided after the first update (so its rollouts could use it).
    let first = ups[0].0;
    let decided_after = lines
        .iter()
        .any(|l| l.seq > first && matches!(l.event, Event::Decision { rollouts: 1.., .. }));
    assert!(decided_after, "no planned decision after the first update");
    // rae calibrate still reads such a log.
    let new = dir.join("calibrated.toml");
    let out = rae(&[
        "calibrate",
        s(&dir.join("run.jsonl")),
        "--scenario",
        s(&scenario),
        "--out",
        s(&new),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    std::fs::remove_dir_all(&dir).expect("cleaned");
}

#[test]
fn without_forgetting_the_last_updates_are_what_rae_calibrate_fits() {
    let dir = scratch("same");
    let text = std::fs::read_to_string(root().join("scenarios/changing/grasps-worse.toml"))
        .expect("the lab variant");
    let text = text.replace("forgetting = 0.05 ", "forgetting = 0.0  ");
    assert!(text.contains("forgetting = 0.0 "));
    let scenario = dir.join("no-forgetting.toml");
    std::fs::write(&scenario, &text).expect("written");
    let log = dir.join("run.jsonl");
    let lines = logged(&scenario, &log);
    let mut last: BTreeMap<String, f64> = BTreeMap::new();
    for (_, name, v) in updates(&lines) {
        last.insert(name, v);
    }
    let new = dir.join("calibrated.toml");
    let out = rae(&["calibrate", s(&log), "--scenario", s(&scenario), "--out", s(&new)]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let fitted: toml::Value =
        toml::from_str(&std::fs::read_to_string(&new).expect("NEW")).expect("NEW parses");
    let objects = fitted["objects"].as_array().expect("objects");
    let value = |name: &str| match name.strip_suffix(".success") {
        Some(o) => objects.iter().find(|x| x["name"].as_str() == Some(o)).expect("object")
            ["success"]
            .as_float(),
        None => fitted["estimates"].get(name).and_then(toml::Value::as_float),
    };
    assert!(last.len() > 5, "{last:?}");
    for (name, v) in &last {
        assert_eq!(value(name), Some(*v), "{name}: online {v}, offline {:?}", value(name));
    }
    std::fs::remove_dir_all(&dir).expect("cleaned");
}

#[test]
fn calibrate_online_off_logs_the_same_bytes() {
    let dir = scratch("off");
    let trial = root().join("scenarios/1.1-box-used.toml");
    let text = std::fs::read_to_string(&trial).expect("1.1");
    let off = dir.join("1.1-off.toml");
    std::fs::write(&off, with_planner_line(&text, "calibrate_online = false")).expect("written");
    let a = logged(&trial, &dir.join("a.jsonl"));
    let b = logged(&off, &dir.join("b.jsonl"));
    assert!(updates(&a).is_empty());
    let det = |l: &LogLine| serde_json::to_string(&l.clone().deterministic()).expect("encodes");
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(det(x), det(y), "line {}", x.seq + 1);
    }
    // The header's settings carry no trace of the new settings when off.
    let Event::Run { header, .. } = &a[0].event else { panic!("a header first") };
    let planner = header.settings["planner"].as_object().expect("planner settings");
    assert!(!planner.contains_key("calibrate_online") && !planner.contains_key("forgetting"));
    // On, the same trial updates its estimates.
    let on = dir.join("1.1-on.toml");
    std::fs::write(&on, with_planner_line(&text, "calibrate_online = true")).expect("written");
    assert!(!updates(&logged(&on, &dir.join("c.jsonl"))).is_empty());
    std::fs::remove_dir_all(&dir).expect("cleaned");
}
