//! A check by code that is not ours: a run of trial 1.1 (box used), read
//! back by Python with PyPI's `mcap` and Foxglove's published protobuf
//! schemas (`foxglove-schemas-protobuf`), must draw the scenario's lab (each
//! table's and object's pose and size to 1 mm, the camera frustum's opening
//! to 0.1 degree); and a Python WebSocket client (`websockets`) that comes
//! after the run was sent must still get the scene from the live server.
//! The Python packages live in a virtual environment this test makes once
//! under the cargo target dir; if it cannot be made, the tests fail.

#[path = "../../../tests/support/pyvenv.rs"]
mod pyvenv;

use mobipick::Scenario;
use mobipick_foxglove::{LineFeed, LiveServer, LiveSettings, Message, Topic, Truth, TruthLog};
use rae::Platform;
use runlog::{LogLine, RunHeader};
use serde_json::{json, Value};
use std::collections::BTreeSet;
use std::fs::File;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

/// How long the Rust side lets the WebSocket client run (it gives up at 20 s).
const CLIENT_LIMIT: Duration = Duration::from_secs(30);

struct Run {
    sc: Scenario,
    lines: Vec<LogLine>,
    truth: TruthLog,
}

/// Trial 1.1 with the truth noted after every step of the actor, run once
/// for both tests.
fn run() -> &'static Run {
    static RUN: OnceLock<Run> = OnceLock::new();
    RUN.get_or_init(|| {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/1.1-box-used.toml");
        let sc = Scenario::load(&path).expect("the scenario loads");
        let mut truth = TruthLog::default();
        let run = simrobot::run_observed(&sc, &simrobot::RunOptions::default(), &mut |a| {
            truth.note(a.platform().now().0, Truth::of(&a.platform().world))
        })
        .expect("the trial runs");
        let header = RunHeader { trial: "1.1".into(), seed: run.result.seed, ..Default::default() };
        let lines = runlog::events(&header, &run.report).expect("the report logs");
        assert!(!truth.is_empty(), "the truth was noted");
        Run { sc, lines, truth }
    })
}

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("mobipick-foxglove-tests");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(format!("{}-{name}", std::process::id()))
}

fn script(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests").join(name)
}

/// What the scenario says the scene must show, for the Python check.
fn expected(sc: &Scenario) -> Value {
    let tables: Vec<Value> = sc
        .layout
        .tables
        .iter()
        .map(|t| {
            json!({"name": t.name, "x": t.center.x, "y": t.center.y, "theta": t.center.theta,
                   "depth": t.depth, "width": t.width, "height": t.height})
        })
        .collect();
    let objects: Vec<Value> = sc
        .layout
        .objects
        .iter()
        .zip(&sc.objects)
        .map(|(o, tr)| {
            json!({"name": o.name, "size": o.size,
                   "table": sc.layout.table(tr.table).name,
                   "x": tr.pose.x, "y": tr.pose.y, "theta": tr.pose.theta})
        })
        .collect();
    json!({
        "tables": tables,
        "objects": objects,
        "perception": {"hfov_deg": sc.perception.hfov_deg, "vfov_deg": sc.perception.vfov_deg},
    })
}

fn check_scene(python: &Path, mcap: &Path, want: &Value, name: &str) -> Value {
    let path = scratch(name);
    std::fs::write(&path, want.to_string()).unwrap();
    let out = pyvenv::sh(
        Command::new(python).arg(script("scene_check.py")).arg(mcap).arg(&path),
        "the Python scene check",
    );
    std::fs::remove_file(&path).unwrap();
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("the check prints JSON ({e}): {out}"))
}

fn failure_keys(verdict: &Value) -> BTreeSet<String> {
    verdict["failures"].as_object().expect("failures by key").keys().cloned().collect()
}

#[test]
fn the_scene_reads_back_in_python() {
    let python = pyvenv::foxglove_python();
    let run = run();
    let mcap = scratch("run.mcap");
    let written = mobipick_foxglove::save_mcap(&mcap, &run.sc, &run.lines, &[], Some(&run.truth))
        .expect("the MCAP is written");
    let want = expected(&run.sc);

    let v = check_scene(&python, &mcap, &want, "expected.json");
    eprintln!("the Python check: {v}");
    assert_eq!(v["ok"], true, "the scene does not match the scenario: {v:#}");
    for (topic, n) in &v["messages"].as_object().unwrap().clone() {
        assert_eq!(
            n.as_u64(),
            written.messages.get(topic).copied(),
            "{topic}: Python decoded as many messages as were written"
        );
    }
    let scenes = written.messages["/lab/scene"];
    assert!(scenes > 1, "more than one scene");
    assert_eq!(v["messages"]["/lab/scene"], scenes);
    let n_tables = run.sc.layout.tables.len() as u64;
    assert_eq!(v["tables_checked"], n_tables * scenes, "every table in every scene");
    assert_eq!(v["objects_checked"], run.sc.layout.objects.len());
    assert!(v["frusta_checked"].as_u64().unwrap() > 0);
    assert!(v["perceptions_visible"].as_u64().unwrap() > 0);
    for (topic, schema) in [
        ("/lab/scene", "foxglove.SceneUpdate"),
        ("/tf", "foxglove.FrameTransforms"),
        ("/actor/log", "foxglove.Log"),
    ] {
        let s = &v["schemas"][topic];
        assert_eq!(s["schema_name"], schema, "{topic}");
        assert_eq!(s["schema_encoding"], "protobuf", "{topic}");
        assert_eq!(s["message_encoding"], "protobuf", "{topic}");
    }

    // The check can fail: a table 2 mm off, an object 2 mm wider, the
    // camera 0.2 degree wider than the file shows are each caught, and
    // nothing else is.
    let mut off = want.clone();
    let x = off["tables"][0]["x"].as_f64().unwrap();
    off["tables"][0]["x"] = json!(x + 0.002);
    let w = off["objects"][0]["size"][1].as_f64().unwrap();
    off["objects"][0]["size"][1] = json!(w + 0.002);
    let h = off["perception"]["hfov_deg"].as_f64().unwrap();
    off["perception"]["hfov_deg"] = json!(h + 0.2);
    let v = check_scene(&python, &mcap, &off, "off.json");
    std::fs::remove_file(&mcap).unwrap();
    assert_eq!(v["ok"], false, "the check missed the mismatches: {v:#}");
    let table = &run.sc.layout.tables[0].name;
    let object = &run.sc.layout.objects[0].name;
    let expect: BTreeSet<String> = [
        format!("table/{table} centre x"),
        format!("table/{table} metadata x"),
        format!("object/{object}/true size y"),
        "perception hfov (degrees)".to_string(),
        "perception metadata hfov_deg".to_string(),
    ]
    .into_iter()
    .collect();
    assert_eq!(failure_keys(&v), expect, "{v:#}");
    assert_eq!(v["failures"][format!("table/{table} centre x")]["count"], scenes);
}

/// The run's Foxglove messages, made from its lines.
fn messages(run: &Run) -> Vec<Message> {
    let mut feed = LineFeed::new(&run.sc, Some(&run.truth));
    let mut out = Vec::new();
    for l in &run.lines {
        feed.line(l, &mut out).expect("the line makes messages");
    }
    out
}

fn hex(data: &[u8]) -> String {
    data.iter().map(|b| format!("{b:02x}")).collect()
}

#[test]
fn a_python_client_sees_the_live_scene() {
    let python = pyvenv::foxglove_python();
    let run = run();
    let msgs = messages(run);
    let last_scene = msgs.iter().rev().find(|m| m.topic == Topic::Scene).expect("a scene").clone();

    let server =
        LiveServer::start(&LiveSettings { host: "127.0.0.1".into(), port: 0, speed: 10.0 })
            .expect("the server starts");
    let port = server.port();
    assert_ne!(port, 0);
    // All of the run before anyone listens: the client must get the
    // latest scene re-sent when it subscribes.
    server.send(&msgs);

    let (out_path, err_path) = (scratch("ws.out"), scratch("ws.err"));
    let started = Instant::now();
    let mut child = Command::new(&python)
        .arg(script("ws_client.py"))
        .arg(port.to_string())
        .stdin(Stdio::null())
        .stdout(File::create(&out_path).unwrap())
        .stderr(File::create(&err_path).unwrap())
        .spawn()
        .expect("the client starts");
    let status = loop {
        if let Some(s) = child.try_wait().expect("the client can be waited for") {
            break Some(s);
        }
        if started.elapsed() > CLIENT_LIMIT {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    let came = server.wait_for_client(Some(Duration::ZERO));
    server.stop();
    let out = std::fs::read_to_string(&out_path).unwrap();
    let err = std::fs::read_to_string(&err_path).unwrap();
    let _ = std::fs::remove_file(&out_path);
    let _ = std::fs::remove_file(&err_path);
    let status = status.unwrap_or_else(|| panic!("the client ran over {CLIENT_LIMIT:?}:\n{err}"));
    assert!(status.success(), "the client failed ({status}):\n{out}\n{err}");
    assert!(came, "the server saw the client connect");
    let v: Value = serde_json::from_str(&out)
        .unwrap_or_else(|e| panic!("the client prints JSON ({e}): {out}"));

    assert_eq!(v["subprotocol"], "foxglove.sdk.v1");
    assert_eq!(v["server_name"], "rae mobipick");
    let topics: BTreeSet<&str> =
        v["topics"].as_array().unwrap().iter().filter_map(|t| t.as_str()).collect();
    assert_eq!(topics, Topic::ALL.iter().map(|t| t.name()).collect());
    assert_eq!(v["channel"]["encoding"], "protobuf");
    assert_eq!(v["channel"]["schemaName"], "foxglove.SceneUpdate");
    assert_eq!(v["channel"]["schemaEncoding"], "protobuf");
    assert_eq!(v["subscription_id"], 7);
    // What came is the run's last scene, byte for byte, and it decodes as
    // a full snapshot of the lab.
    assert_eq!(v["payload_len"], last_scene.data.len());
    assert_eq!(v["payload_hex"].as_str(), Some(hex(&last_scene.data).as_str()));
    assert_eq!(v["deletions"], json!([1]), "a delete-all first");
    let ids: BTreeSet<&str> =
        v["ids"].as_array().unwrap().iter().filter_map(|t| t.as_str()).collect();
    assert_eq!(v["entities"].as_u64(), Some(ids.len() as u64));
    for t in &run.sc.layout.tables {
        assert!(ids.contains(format!("table/{}", t.name).as_str()), "{ids:?}");
    }
    for id in ["robot/base", "robot/arm"] {
        assert!(ids.contains(id), "{ids:?}");
    }
    assert!(ids.iter().any(|id| id.starts_with("perception/")), "{ids:?}");
}
