//! `rae run FILE --foxglove [ADDR]`, as a Foxglove client that is not ours
//! meets it: a Python client (PyPI's `websockets`, Foxglove's published
//! protobuf schemas) watches a whole run served live, in process and over
//! ROS 2; without the flag nothing listens; bad live flags exit 2. Every
//! server runs in a network namespace of its own (`unshare -n`, loopback
//! only), so ports cannot clash; every process is bounded by `timeout` and
//! killed, with its process group, when the test ends, even on failure.

#[path = "../../../tests/support/pyvenv.rs"]
mod pyvenv;

use serde_json::Value;
use std::collections::BTreeSet;
use std::fs::File;
use std::io::{BufRead, BufReader};
use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Output, Stdio};
use std::time::{Duration, Instant};

const SCENARIO: &str = "scenarios/1.1-box-used.toml";
/// Simulated seconds per wall-clock second of the live runs.
const SPEED: f64 = 400.0;
/// The Python client's own limit, s (the `timeout` around it is longer).
const CLIENT_GIVE_UP_S: u32 = 60;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn rae() -> &'static str {
    env!("CARGO_BIN_EXE_rae")
}

fn script(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests").join(name)
}

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("foxglove-live");
    std::fs::create_dir_all(&dir).expect("the scratch dir");
    dir.join(format!("{}-{name}", std::process::id()))
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_default()
}

// ---- processes that die with the test ----------------------------------

/// A child in a process group of its own: on drop the whole group is
/// killed (by its id) and the child reaped.
struct Proc {
    child: Child,
    what: String,
    reaped: bool,
}

impl Proc {
    fn spawn(cmd: &mut Command, what: &str) -> Proc {
        let child = cmd
            .process_group(0)
            .spawn()
            .unwrap_or_else(|e| panic!("{what}: cannot start {cmd:?}: {e}"));
        Proc { child, what: what.to_string(), reaped: false }
    }

    fn running(&mut self) -> bool {
        match self.child.try_wait().expect("the child can be waited for") {
            Some(_) => {
                self.reaped = true;
                false
            }
            None => true,
        }
    }

    /// Wait at most `limit` for it to exit.
    fn wait(&mut self, limit: Duration) -> ExitStatus {
        let start = Instant::now();
        loop {
            if let Some(s) = self.child.try_wait().expect("the child can be waited for") {
                self.reaped = true;
                return s;
            }
            assert!(start.elapsed() < limit, "{} still runs after {limit:?}", self.what);
            std::thread::sleep(Duration::from_millis(20));
        }
    }
}

impl Drop for Proc {
    fn drop(&mut self) {
        if !self.reaped {
            // The child is not reaped, so its id (the group's) is not reused.
            let group = format!("-{}", self.child.id());
            let _ = Command::new("kill").args(["-KILL", "--", &group]).status();
            let _ = self.child.kill();
            let _ = self.child.wait();
        }
    }
}

/// A network namespace with only loopback, up, held open by a sleeping
/// process; commands enter it with `nsenter`.
struct Netns {
    holder: Proc,
}

impl Netns {
    fn new() -> Netns {
        let mut holder = Proc::spawn(
            Command::new("unshare")
                .args(["-n", "sh", "-c", "ip link set lo up || exit 3; echo up; exec sleep 300"])
                .stdin(Stdio::null())
                .stdout(Stdio::piped())
                .stderr(Stdio::inherit()),
            "the namespace holder (unshare -n; the tests run as root)",
        );
        // It answers at once, or exits (and the pipe closes).
        let mut line = String::new();
        let out = holder.child.stdout.take().expect("piped");
        BufReader::new(out).read_line(&mut line).expect("the holder's answer");
        assert_eq!(line.trim(), "up", "the namespace's loopback did not come up");
        Netns { holder }
    }

    /// `prog` inside the namespace (nsenter execs it: the child is `prog`).
    fn command(&self, prog: impl AsRef<std::ffi::OsStr>) -> Command {
        let mut c = Command::new("nsenter");
        c.arg("-t").arg(self.holder.child.id().to_string()).args(["-n", "--"]).arg(prog);
        c.current_dir(repo()).stdin(Stdio::null());
        c
    }
}

fn text(out: &Output) -> String {
    format!(
        "{}\nstdout:\n{}\nstderr:\n{}",
        out.status,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    )
}

// ---- the Python side ----------------------------------------------------

// ---- a live run, watched ------------------------------------------------

/// What one live run showed: the client's report, rae's JSON result and
/// its standard error.
struct Watched {
    client: Value,
    result: Value,
    stderr: String,
}

impl Watched {
    /// The client's report (scenes counted, not listed) and rae's stderr.
    fn brief(&self) -> String {
        let mut v = self.client.clone();
        for list in ["scenes", "log"] {
            let n = self.client[list].as_array().map_or(0, |a| a.len());
            v[list] = Value::from(format!("{n} messages"));
        }
        format!("{v}\nrae's result: {}\nrae said:\n{}", self.result, self.stderr)
    }

    fn assert_none(&self, fails: &[String]) {
        assert!(fails.is_empty(), "{}\n\nthe client saw: {}", fails.join("\n"), self.brief());
    }
}

/// Start `rae run` (its arguments: `args`) in the background in `ns`,
/// serving on `port` and holding until a client comes; check it still
/// waits after 1.5 s; watch it with ws_watch.py to the end.
fn watch(ns: &Netns, args: &[&str], port: u16, name: &str) -> Watched {
    let python = pyvenv::foxglove_python();
    let (out, err) = (scratch(&format!("{name}.out")), scratch(&format!("{name}.err")));
    let addr = format!("127.0.0.1:{port}");
    let speed = SPEED.to_string();
    let started = Instant::now();
    let mut run = Proc::spawn(
        ns.command("timeout")
            .args(["120", rae(), "run", SCENARIO])
            .args(args)
            .args(["--foxglove", &addr, "--wait-client", "--speed", &speed, "--json"])
            .stdout(File::create(&out).unwrap())
            .stderr(File::create(&err).unwrap()),
        "rae run --foxglove",
    );
    // It listens (it says so), then holds: no result after 1.5 s.
    while !read(&err).contains("waiting for a client") {
        assert!(run.running(), "rae run stopped before serving:\n{}", read(&err));
        assert!(started.elapsed() < Duration::from_secs(30), "no server:\n{}", read(&err));
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_millis(1500).saturating_sub(started.elapsed()));
    assert!(run.running(), "--wait-client did not hold the run:\n{}", read(&err));
    assert_eq!(read(&out), "", "a result before any client came");
    let stderr = read(&err);
    assert!(stderr.contains(&format!("ws://{addr}")), "the address is not printed:\n{stderr}");

    let client = ns
        .command("timeout")
        .arg((CLIENT_GIVE_UP_S + 15).to_string())
        .arg(&python)
        .arg(script("ws_watch.py"))
        .args([port.to_string(), CLIENT_GIVE_UP_S.to_string()])
        .output()
        .expect("the client starts");
    assert!(client.status.success(), "the client failed: {}", text(&client));
    let client: Value = serde_json::from_slice(&client.stdout)
        .unwrap_or_else(|e| panic!("the client prints JSON ({e}): {}", text(&client)));

    let status = run.wait(Duration::from_secs(30));
    let (stdout, stderr) = (read(&out), read(&err));
    let _ = std::fs::remove_file(&out);
    let _ = std::fs::remove_file(&err);
    assert!(status.success(), "rae run --foxglove failed ({status}):\n{stdout}\n{stderr}");
    let result: Value = serde_json::from_str(&stdout)
        .unwrap_or_else(|e| panic!("rae run --json prints JSON ({e}):\n{stdout}\n{stderr}"));
    Watched { client, result, stderr }
}

fn f64_of(v: &Value, what: &str) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("{what} is not a number: {v}"))
}

/// What every watched run must show: the client got the whole run, its
/// scenes in time order, the utility rising to the run's, the actor's log;
/// paced no faster than asked. The ids of every scene's entities, and what
/// is wrong (each problem found, not only the first).
fn check_watched(w: &Watched, sc: &mobipick::Scenario) -> (BTreeSet<String>, Vec<String>) {
    let c = &w.client;
    assert!(c.get("error").is_none(), "the client failed: {}", w.brief());
    assert_eq!(c["connected"], true, "{}", w.brief());
    assert_eq!(c["timed_out"], false, "the server did not close within 60 s: {}", w.brief());
    assert_eq!(c["closed_by_server"], true, "{}", w.brief());
    assert_eq!(c["subprotocol"], "foxglove.sdk.v1");
    let topics: BTreeSet<&str> =
        c["topics"].as_array().unwrap().iter().filter_map(|t| t.as_str()).collect();
    let want: BTreeSet<&str> = ["/lab/scene", "/tf", "/actor/log", "/actor/utility"].into();
    assert_eq!(topics, want, "the topics advertised");
    assert_eq!(c["unknown"], 0, "messages on no subscription");
    let mut fails = Vec::new();

    // Several scenes, their entities stamped in time order.
    let scenes = c["scenes"].as_array().unwrap();
    if scenes.len() < 5 {
        fails.push(format!("only {} scenes", scenes.len()));
    }
    let mut last = f64::NEG_INFINITY;
    let mut ids = BTreeSet::new();
    for (k, s) in scenes.iter().enumerate() {
        let (lo, hi) = (f64_of(&s["t_min"], "t_min"), f64_of(&s["t_max"], "t_max"));
        if lo < last - 1e-9 {
            fails.push(format!("scene {k}: entities stamped {lo} s after {last} s"));
        }
        last = hi;
        if s["deletions"] != serde_json::json!([1]) {
            fails.push(format!("scene {k}: not a delete-all first: {}", s["deletions"]));
        }
        ids.extend(s["ids"].as_array().unwrap().iter().map(|i| i.as_str().unwrap().to_string()));
    }
    for t in &sc.layout.tables {
        if !ids.contains(&format!("table/{}", t.name)) {
            fails.push(format!("no table/{} in the scenes", t.name));
        }
    }
    if !ids.contains("robot/base") {
        fails.push("no robot/base in the scenes".into());
    }

    // The utility so far: rising (never falling) to the run's.
    let utility = f64_of(&w.result["utility"], "the result's utility");
    let us: Vec<f64> =
        c["utility"].as_array().unwrap().iter().map(|u| f64_of(&u["utility"], "utility")).collect();
    if us.len() < 2 {
        fails.push(format!("too few utility messages: {us:?}"));
    }
    if !us.windows(2).all(|p| p[1] >= p[0] - 1e-9) {
        fails.push(format!("the utility fell: {us:?}"));
    }
    match us.last() {
        Some(u) if (u - utility).abs() <= 1e-6 => {}
        got => fails.push(format!("the last utility {got:?} is not the run's {utility}: {us:?}")),
    }

    // The actor's log: commands sent, decisions.
    let log: Vec<&str> =
        c["log"].as_array().unwrap().iter().map(|l| l["message"].as_str().unwrap()).collect();
    if log.len() < 10 || !log.iter().any(|m| m.starts_with("sent ")) {
        fails.push(format!("{} log messages, too few commands: {log:?}", log.len()));
    }
    if !log.iter().any(|m| m.starts_with("decide ")) {
        fails.push(format!("no decision in the log: {log:?}"));
    }

    // Paced: the acting time at SPEED is a lower bound on the wall time
    // from the client's connection to the run's end (never an upper one).
    let acting = f64_of(&w.result["acting_s"], "acting_s");
    let wall = f64_of(&c["wall_s"], "wall_s");
    let bound = acting / SPEED;
    eprintln!(
        "acting {acting:.1} s at {SPEED}x: at least {bound:.3} s due; watched {wall:.3} s; \
         {} scenes, {} utilities, {} log lines",
        scenes.len(),
        us.len(),
        log.len()
    );
    if wall < 0.8 * bound {
        fails.push(format!("paced too fast: {wall} s watched, {bound} s due"));
    }
    (ids, fails)
}

fn scenario() -> mobipick::Scenario {
    mobipick::Scenario::load(&repo().join(SCENARIO)).expect("the shipped scenario loads")
}

#[test]
fn the_live_view_serves_a_simulated_run() {
    let start = Instant::now();
    let plain = Command::new("timeout")
        .args(["60", rae(), "run", SCENARIO, "--json"])
        .current_dir(repo())
        .output()
        .expect("rae runs");
    assert!(plain.status.success(), "{}", text(&plain));
    let plain: Value = serde_json::from_slice(&plain.stdout).expect("JSON");

    let ns = Netns::new();
    let w = &watch(&ns, &[], 9876, "sim");
    let (ids, mut fails) = check_watched(w, &scenario());
    // The simulator's truth is drawn.
    if !ids.iter().any(|i| i.starts_with("object/") && i.ends_with("/true")) {
        fails.push(format!("no truth drawn: {ids:?}"));
    }
    // Watching does not change the run.
    let (a, b) = (f64_of(&w.result["utility"], "utility"), f64_of(&plain["utility"], "utility"));
    if w.result["seed"] != plain["seed"] || (a - b).abs() > 1e-6 {
        fails.push(format!(
            "watched: utility {a}, seed {}; plain: {b}, {}",
            w.result["seed"], plain["seed"]
        ));
    }
    w.assert_none(&fails);
    eprintln!("the_live_view_serves_a_simulated_run: {:.2?}", start.elapsed());
}

/// The view must show each run to its end: the root task's end in the log,
/// the last scene at the run's end (three runs: losing the end is a race).
#[test]
fn the_live_view_shows_the_end_of_the_run() {
    let start = Instant::now();
    let ns = Netns::new();
    let mut fails = Vec::new();
    for k in 0..3u16 {
        let w = watch(&ns, &[], 9880 + k, &format!("end-{k}"));
        let log: Vec<&str> = w.client["log"]
            .as_array()
            .unwrap()
            .iter()
            .map(|l| l["message"].as_str().unwrap())
            .collect();
        if !log.iter().any(|m| m.starts_with("root 0 done")) {
            fails.push(format!("run {k}: no `root 0 done` in the log; its last: {:?}", log.last()));
        }
        let acting = f64_of(&w.result["acting_s"], "acting_s");
        let t = w.client["scenes"].as_array().unwrap().last().map(|s| f64_of(&s["t_max"], "t"));
        if !t.is_some_and(|t| t >= acting - 1e-6) {
            fails.push(format!(
                "run {k}: the last scene is at {t:?} s, the run ended at {acting} s"
            ));
        }
    }
    assert!(fails.is_empty(), "{}", fails.join("\n"));
    eprintln!("the_live_view_shows_the_end_of_the_run: {:.2?}", start.elapsed());
}

#[test]
fn the_live_view_serves_a_run_over_ros2() {
    let start = Instant::now();
    let ns = Netns::new();
    let sim_log = scratch("robot-sim.log");
    eprintln!("robot-sim's output: {}", sim_log.display());
    let log = File::create(&sim_log).unwrap();
    let _robot = Proc::spawn(
        ns.command("timeout")
            .args(["180", rae(), "robot-sim", "--ros2", SCENARIO, "--speedup", "50"])
            .stdout(log.try_clone().unwrap())
            .stderr(log),
        "rae robot-sim --ros2",
    );
    let w = watch(&ns, &["--ros2", "--use-sim-time", "--wait-robot", "30"], 9877, "ros2");
    let (ids, mut fails) = check_watched(&w, &scenario());
    // The robot's truth is in its process: only the belief is drawn.
    let truth: Vec<&String> = ids.iter().filter(|i| i.ends_with("/true")).collect();
    if !truth.is_empty() {
        fails.push(format!("truth drawn over ROS 2: {truth:?}"));
    }
    if !ids.iter().any(|i| i.starts_with("object/") && i.ends_with("/belief")) {
        fails.push(format!("no belief drawn: {ids:?}"));
    }
    w.assert_none(&fails);
    let _ = std::fs::remove_file(&sim_log);
    eprintln!("the_live_view_serves_a_run_over_ros2: {:.2?}", start.elapsed());
}

/// Connection attempts to 127.0.0.1:8765 every 2 ms while `rae` (argv[1:])
/// runs: how many, and how they ended.
const PROBE: &str = r#"
import errno, json, socket, subprocess, sys, time
counts = {"attempts": 0, "refused": 0, "connected": 0, "other": []}
run = subprocess.Popen(sys.argv[1:], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
deadline = time.monotonic() + 60
while run.poll() is None and time.monotonic() < deadline:
    s = socket.socket()
    s.settimeout(1)
    try:
        s.connect(("127.0.0.1", 8765))
        counts["connected"] += 1
    except ConnectionRefusedError:
        counts["refused"] += 1
    except OSError as e:
        counts["other"].append(str(e))
    finally:
        s.close()
    counts["attempts"] += 1
    time.sleep(0.002)
counts["rc"] = run.wait(timeout=5) if run.poll() is None else run.returncode
print(json.dumps(counts))
"#;

fn probe(ns: &Netns, flags: &[&str]) -> Value {
    let out = ns
        .command("timeout")
        .args(["90", "python3", "-c", PROBE, rae(), "run", SCENARIO, "--json"])
        .args(flags)
        .output()
        .expect("python3 runs");
    assert!(out.status.success(), "the probe failed: {}", text(&out));
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| panic!("JSON ({e}): {}", text(&out)))
}

#[test]
fn no_flag_serves_nothing() {
    let start = Instant::now();
    let ns = Netns::new();
    let v = probe(&ns, &[]);
    eprintln!("without --foxglove: {v}");
    assert_eq!(v["rc"], 0, "the run failed: {v}");
    assert!(v["attempts"].as_u64().unwrap() >= 3, "too few attempts during the run: {v}");
    assert_eq!(v["refused"], v["attempts"], "something listened on 8765: {v}");
    // The probe can see a server: the default address with the flag.
    let v = probe(&ns, &["--foxglove", "--speed", "2000"]);
    eprintln!("with --foxglove: {v}");
    assert_eq!(v["rc"], 0, "the run failed: {v}");
    assert!(v["connected"].as_u64().unwrap() >= 1, "the probe saw no server: {v}");
    eprintln!("no_flag_serves_nothing: {:.2?}", start.elapsed());
}

#[test]
fn bad_live_flags_are_refused() {
    let start = Instant::now();
    // With --wait-client: a server started by mistake would hold the run
    // until `timeout` ends it (exit 124, not 2).
    let cases: [(&[&str], &[&str]); 8] = [
        (&["--foxglove", "--speed", "0", "--wait-client"], &["--speed"]),
        (&["--foxglove", "--speed", "nan", "--wait-client"], &["--speed"]),
        (&["--foxglove", "--speed", "2e6", "--wait-client"], &["--speed"]),
        (&["--foxglove", "nonsense", "--wait-client"], &["--foxglove", "nonsense"]),
        (&["--foxglove", "127.0.0.1:99999", "--wait-client"], &["--foxglove", "99999"]),
        (&["--foxglove", ":8765", "--wait-client"], &["--foxglove"]),
        (&["--speed", "5"], &["--speed", "--foxglove"]),
        (&["--wait-client"], &["--wait-client", "--foxglove"]),
    ];
    let mut wrong = Vec::new();
    for (flags, names) in cases {
        let out = Command::new("unshare")
            .args(["-n", "timeout", "20", rae(), "run", SCENARIO, "--json"])
            .args(flags)
            .current_dir(repo())
            .stdin(Stdio::null())
            .output()
            .expect("unshare runs");
        let (code, stdout, err) = (
            out.status.code().unwrap_or(-1),
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr),
        );
        if code != 2
            || !names.iter().all(|n| err.contains(n))
            || err.contains("panicked")
            || err.contains("Foxglove: open")
            || !stdout.is_empty()
        {
            wrong.push(format!(
                "rae run {}: exit {code}, stderr `{}`",
                flags.join(" "),
                err.trim()
            ));
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
    eprintln!("bad_live_flags_are_refused: {:.2?}", start.elapsed());
}
