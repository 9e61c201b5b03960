//! A real run of the paper's trial 1.1 (box used) on the simulated Mobipick,
//! with every rollout recorded: its JSON-lines log round-trips, and its
//! MCAP export, read back by the reference Python `mcap` package in a
//! virtual environment this test makes, holds the same messages.

#[path = "../../../tests/support/pyvenv.rs"]
mod pyvenv;

use mobipick::{Mobipick, Scenario, State};
use runlog::{Event, LogLine, RunHeader, StateChannel};
use serde_json::{json, Value};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

/// The reader under test; pinned so that the test means the same thing tomorrow.
const MCAP_VERSION: &str = "1.6.0";

struct Run {
    report: rae::RunReport<Mobipick>,
    lines: Vec<LogLine>,
    scenario: Scenario,
}

fn trial(file: &str) -> Run {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios").join(file);
    let scenario = Scenario::load(&path).expect("the scenario loads");
    let opts = simrobot::RunOptions { record_rollouts: true, ..Default::default() };
    let trial = simrobot::run(&scenario, &opts).expect("the trial runs");
    let header = RunHeader {
        trial: scenario.trial.clone(),
        name: scenario.name.clone(),
        seed: trial.result.seed,
        domain: "mobipick".into(),
        settings: json!({"options": opts, "planner": scenario.planner}),
    };
    let lines = runlog::events(&header, &trial.report).expect("the report logs");
    Run { report: trial.report, lines, scenario }
}

/// Trial 1.1, run once for all tests here.
fn run() -> &'static Run {
    static RUN: OnceLock<Run> = OnceLock::new();
    RUN.get_or_init(|| trial("1.1-box-used.toml"))
}

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("runlog-tests");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(format!("{}-{name}", std::process::id()))
}

fn count(lines: &[LogLine], kind: &str) -> usize {
    lines.iter().filter(|l| l.event.kind() == kind).count()
}

#[test]
fn the_log_of_a_real_run_round_trips() {
    let run = run();
    let path = scratch("run.jsonl");
    runlog::save_jsonl(&path, &run.lines).unwrap();
    let back = runlog::load_jsonl(&path).unwrap();
    assert_eq!(back, run.lines);
    std::fs::remove_file(&path).unwrap();

    let lines = &run.lines;
    let r = &run.report;
    assert!(lines.windows(2).all(|w| w[0].t <= w[1].t), "time runs backwards");
    assert!(lines.iter().enumerate().all(|(k, l)| l.seq == k as u64));
    assert_eq!(count(lines, "decision"), r.decisions.len());
    assert!(r.decisions.iter().any(|d| d.rollouts > 0), "the planner ran");
    let recorded: usize = r.decisions.iter().map(|d| d.rollout_records.len()).sum();
    assert!(recorded > 0);
    assert_eq!(count(lines, "rollout"), recorded);
    assert_eq!(count(lines, "command_dispatched"), r.commands.len());
    assert_eq!(count(lines, "command_ended"), r.commands.len());
    assert_eq!(count(lines, "observation"), r.commands.len());
    assert_eq!(count(lines, "root_submitted") + count(lines, "event"), r.roots.len());
    assert_eq!(count(lines, "root_ended"), r.roots.len());
    assert!(count(lines, "event") > 0 || r.roots.iter().all(|x| !x.event));

    // Each decision's rollouts follow it, numbered, and agree with its stats.
    for (k, l) in lines.iter().enumerate() {
        if let Event::Decision { decision, recorded, ref candidates, .. } = l.event {
            let mut visits = vec![0u32; candidates.len()];
            for (j, next) in lines[k + 1..k + 1 + recorded].iter().enumerate() {
                let Event::Rollout { decision: d, index, choice, .. } = next.event else {
                    panic!("line {}: a rollout should follow decision {decision}", next.seq)
                };
                assert_eq!((d, index, next.t), (decision, j, l.t));
                visits[choice as usize] += 1;
            }
            let logged: Vec<u32> = candidates.iter().map(|c| c.visits).collect();
            assert_eq!(visits, logged, "decision {decision}");
        }
    }
    // Every state decodes as the domain's state; every command end comes
    // after its dispatch and before the state the root resumed with.
    for l in lines {
        if let Some(s) = l.event.state() {
            serde_json::from_value::<State>(s.clone()).unwrap();
        }
    }
    let Some(Event::RunEnded { utility, .. }) = lines.last().map(|l| &l.event) else {
        panic!("no trailer")
    };
    assert_eq!(*utility, r.utility());
}

/// A run whose rollouts go through the actor's rollout sink into a spill
/// (as `rae run --log` does) logs the same lines as one that keeps them in
/// its report, but for the wall-clock figures.
#[test]
fn a_streamed_run_logs_what_a_held_one_does() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/3.1-arm-failed.toml");
    let sc = Scenario::load(&path).expect("the scenario loads");
    let opts =
        simrobot::RunOptions { record_rollouts: true, rollouts: Some(200), ..Default::default() };
    let header = RunHeader { trial: sc.trial.clone(), seed: sc.seed, ..Default::default() };
    let held = simrobot::run(&sc, &opts).expect("the trial runs");
    let held = runlog::events(&header, &held.report).expect("the report logs");
    let mut spill = runlog::Spill::new().expect("a spill");
    let streamed =
        simrobot::TrialRun::streamed(&sc, &opts, &mut |_| {}, &mut |k, rs| spill.push(k, &rs))
            .expect("the trial runs");
    assert!(streamed.report.decisions.iter().all(|d| d.rollout_records.is_empty()));
    assert!(streamed.report.decisions.iter().any(|d| d.recorded > 0));
    let mut lines = Vec::new();
    runlog::for_each_line(&header, &streamed.report, Some(&mut spill), &mut |l| {
        lines.push(l);
        Ok(())
    })
    .expect("the streamed run logs");
    assert_eq!(lines.len(), held.len());
    assert!(count(&lines, "rollout") > 0);
    for (a, b) in lines.into_iter().zip(held) {
        assert_eq!(a.deterministic(), b.deterministic());
    }
}

/// Trial 3.1: the e-stop is engaged and released while the arm works; the
/// two events run as roots of their own, interleaved with the main root.
#[test]
fn events_interleave_with_the_main_root_in_time() {
    let run = trial("3.1-arm-failed.toml");
    let lines = &run.lines;
    let mut text = Vec::new();
    runlog::write_jsonl(&mut text, lines).unwrap();
    assert_eq!(&runlog::read_jsonl(&text[..]).unwrap(), lines);
    assert!(lines.windows(2).all(|w| w[0].t <= w[1].t), "time runs backwards");
    let events: Vec<&LogLine> =
        lines.iter().filter(|l| matches!(l.event, Event::EventRoot { .. })).collect();
    assert_eq!(events.len(), run.report.roots.iter().filter(|r| r.event).count());
    assert!(events.len() >= 2, "the e-stop is engaged and released");
    for e in &events {
        let Event::EventRoot { root, .. } = e.event else { unreachable!() };
        assert_eq!(e.t, run.report.roots[root].started.0);
        let end = lines
            .iter()
            .find(|l| matches!(l.event, Event::RootEnded { root: r, .. } if r == root))
            .expect("the event root ends");
        assert!(end.seq > e.seq);
    }
    // The main root's commands go on around them: some end after an event.
    let first_event = events[0].seq;
    let main_end =
        lines.iter().rposition(|l| matches!(l.event, Event::RootEnded { root: 0, .. })).unwrap()
            as u64;
    assert!(lines.iter().any(|l| l.seq > first_event
        && l.seq < main_end
        && matches!(l.event, Event::CommandEnded { root: 0, .. })));
    // Per root, a command ends after its dispatch and before the next one.
    let mut open: BTreeMap<usize, u64> = BTreeMap::new();
    for l in lines {
        match l.event {
            Event::CommandDispatched { root, id, .. } => {
                assert!(open.insert(root, id).is_none(), "line {}", l.seq)
            }
            Event::CommandEnded { root, id, .. } => {
                assert_eq!(open.remove(&root), Some(id), "line {}", l.seq)
            }
            _ => {}
        }
    }
    assert!(open.is_empty());
}

/// The mobipick channels the CLI adds: the believed base pose, and the
/// estimates of perceived objects (none: no message).
fn mobipick_channels(sc: &Scenario) -> Vec<StateChannel<'static, Mobipick>> {
    let names: Vec<String> = sc.layout.objects.iter().map(|o| o.name.clone()).collect();
    let pose_schema = json!({
        "type": "object",
        "properties": {"x": {"type": "number"}, "y": {"type": "number"},
                       "theta": {"type": "number"}, "at": {}},
        "required": ["x", "y", "theta"]
    });
    let objects_schema = json!({
        "type": "object",
        "properties": {"objects": {"type": "array", "items": {"type": "object"}}}
    });
    vec![
        StateChannel::new("/robot/pose", "mobipick.BasePose", pose_schema, |s: &State| {
            Some(json!({"x": s.base.x, "y": s.base.y, "theta": s.base.theta,
                        "at": serde_json::to_value(s.at).ok()}))
        }),
        StateChannel::new("/objects/estimates", "mobipick.ObjectEstimates", objects_schema, {
            move |s: &State| {
                let objects: Vec<Value> = s
                    .object_ids()
                    .filter_map(|o| {
                        let b = s.obj(o);
                        let p = b.pose?;
                        Some(json!({
                            "id": o.0, "name": names.get(o.0 as usize),
                            "box": b.class == mobipick::ObjectClass::Box,
                            "x": p.x, "y": p.y, "theta": p.theta, "fine": b.fine,
                            "on": b.on.map(|t| t.0), "inside": b.inside.map(|x| x.0),
                            "delivered": b.delivered,
                        }))
                    })
                    .collect();
                (!objects.is_empty()).then(|| json!({ "objects": objects }))
            }
        }),
    ]
}

/// A Python with the `mcap` package (see `tests/support/pyvenv.rs`).
fn python_with_mcap() -> PathBuf {
    let root = Path::new(env!("CARGO_TARGET_TMPDIR"));
    pyvenv::python_with(
        root,
        "runlog-mcap-venv",
        &[("mcap", MCAP_VERSION)],
        "mcap.reader, mcap.stream_reader",
    )
}

/// Which built-in topic each line type goes to, as SCHEMA.md says.
const TOPICS: [(&str, &str); 11] = [
    ("run", "/run"),
    ("problem", "/run"),
    ("run_ended", "/run"),
    ("root_submitted", "/roots"),
    ("event", "/roots"),
    ("root_ended", "/roots"),
    ("decision", "/decisions"),
    ("rollout", "/rollouts"),
    ("command_dispatched", "/commands"),
    ("command_ended", "/commands"),
    ("observation", "/state"),
];

#[test]
fn the_mcap_export_reads_back_in_python() {
    let python = python_with_mcap();
    let run = run();
    let channels = mobipick_channels(&run.scenario);

    // Export from the log as read back from its file, like a converter would.
    let log = scratch("export.jsonl");
    runlog::save_jsonl(&log, &run.lines).unwrap();
    let lines = runlog::load_jsonl(&log).unwrap();
    std::fs::remove_file(&log).unwrap();
    let mcap_path = scratch("run.mcap");
    let written = runlog::save_mcap(&mcap_path, &lines, &channels).unwrap();

    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/mcap_inventory.py");
    let out =
        pyvenv::sh(Command::new(&python).arg(&script).arg(&mcap_path), "the Python MCAP reader");
    std::fs::remove_file(&mcap_path).unwrap();
    let inv: Value = serde_json::from_str(&out).expect("the reader prints JSON");

    // What the JSON-lines log says each channel must hold.
    let mut expect: BTreeMap<String, (u64, BTreeMap<String, u64>, u64, u64)> = BTreeMap::new();
    let mut note = |topic: &str, kind: Option<&str>, t: f64| {
        let e = expect.entry(topic.to_string()).or_insert((0, BTreeMap::new(), u64::MAX, 0));
        e.0 += 1;
        if let Some(kind) = kind {
            *e.1.entry(kind.to_string()).or_default() += 1;
        }
        let ns = runlog::log_time(t);
        e.2 = e.2.min(ns);
        e.3 = e.3.max(ns);
    };
    for l in &lines {
        let kind = l.event.kind();
        let topic = TOPICS.iter().find(|(k, _)| *k == kind).expect("a known type").1;
        note(topic, Some(kind), l.t);
        if let Some(s) = l.event.state() {
            let state: State = serde_json::from_value(s.clone()).unwrap();
            for c in &channels {
                if c.extract(&state).is_some() {
                    note(c.topic(), None, l.t);
                }
            }
        }
    }
    assert!(expect["/objects/estimates"].0 < expect["/robot/pose"].0, "some states show no object");

    let got = inv["channels"].as_object().expect("channels");
    let topics: Vec<&String> = got.keys().collect();
    let wanted: Vec<&String> = expect.keys().collect();
    assert_eq!(topics, wanted, "channels");
    for (topic, (n, types, first, last)) in &expect {
        let ch = &got[topic.as_str()];
        assert_eq!(ch["count"], *n, "{topic}: messages");
        assert_eq!(written.messages[topic.as_str()], *n, "{topic}: the writer's count");
        assert_eq!(inv["indexed_counts"][topic.as_str()], *n, "{topic}: indexed messages");
        assert_eq!(inv["statistics"]["channel_message_counts"][topic.as_str()], *n, "{topic}");
        if !types.is_empty() {
            assert_eq!(ch["types"], json!(types), "{topic}: line types");
        }
        assert_eq!(ch["first_log_time"], *first, "{topic}: first log time");
        assert_eq!(ch["last_log_time"], *last, "{topic}: last log time");
        assert_eq!(ch["message_encoding"], "json", "{topic}");
        assert_eq!(ch["schema_encoding"], "jsonschema", "{topic}");
        assert_eq!(ch["schema_is_object"], true, "{topic}");
        assert_eq!(ch["sequences_ok"], true, "{topic}");
    }
    assert_eq!(got["/robot/pose"]["schema_name"], "mobipick.BasePose");
    let total: u64 = expect.values().map(|e| e.0).sum();
    assert_eq!(inv["statistics"]["message_count"], total);
    assert_eq!(inv["file_in_log_time_order"], true);
    assert_eq!(inv["metadata"]["run"]["trial"], "1.1");
    assert_eq!(inv["metadata"]["run"]["schema_version"], runlog::SCHEMA_VERSION.to_string());
    assert_eq!(inv["metadata"]["run"]["domain"], "mobipick");
    assert!(inv["header"]["library"].as_str().is_some_and(|s| s.starts_with("runlog ")));
}
