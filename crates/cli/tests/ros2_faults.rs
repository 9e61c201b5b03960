//! Issue 24's silent and endless faults, over ROS 2 with a real rclpy
//! robot: `rae robot-sim --ros2 --without NAME` serves every command but
//! one, `ros2/tests/faulty_robot.py` serves that one and fails it the same
//! way every time (ok=false, unreadable observations, an aborted goal, a
//! Nav2 error code, no answer ever). Each run must end within its limit,
//! name the failing command and how on stderr, and list the faults in its
//! JSON result; a command failing every time is given up on (the retry
//! budget, `rae::RetryPolicy`). Each case runs in a network namespace of
//! its own, in the Python environment `ros2/env.sh` builds (never skipped).

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Mutex;
use std::time::{Duration, Instant};

#[path = "support/ros.rs"]
mod ros;
use ros::{activate, quoted, run_bounded};

/// Two cores: one case at a time.
static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());

const SCENARIO: &str = "scenarios/1.1-box-used.toml";

fn repo() -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    root.canonicalize().unwrap_or(root)
}

/// What one faulty run printed.
struct Faulty {
    code: Option<i32>,
    json: serde_json::Value,
    stderr: String,
    took_s: f64,
}

/// `rae run --ros2` against robot-sim without `command`, whose server the
/// faulty robot provides with `fault`; the actor is given `limit_s` wall
/// seconds (killed then: the case fails).
fn faulty(command: &str, action: &str, fault: &str, nav: bool, limit_s: u64) -> Faulty {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|p| p.into_inner());
    let root = repo();
    let act = activate(&root);
    let rae = quoted(env!("CARGO_BIN_EXE_rae"));
    let tmp = std::env::temp_dir();
    let sim_log = tmp.join(format!("rae-faults-sim-{fault}-{}.out", std::process::id()));
    let py_log = tmp.join(format!("rae-faults-py-{fault}-{}.out", std::process::id()));
    let (sim_log, py_log) = (sim_log.display().to_string(), py_log.display().to_string());
    let script = format!(
        "ip link set lo up || exit 3
        . {act} || exit 4
        {rae} robot-sim --ros2 {SCENARIO} --seed 1 --speedup 50 --without {command} >{sl} 2>&1 &
        SIM=$!
        python3 ros2/tests/faulty_robot.py --fault {fault} --action /mobipick/{action} {nav} --for {life} >{pl} 2>&1 &
        PY=$!
        timeout -s KILL {limit_s} {rae} run {SCENARIO} --ros2 --use-sim-time --wait-robot 30 --json
        RC=$?
        kill $SIM $PY; wait $SIM $PY
        exit $RC",
        act = quoted(&act),
        sl = quoted(&sim_log),
        pl = quoted(&py_log),
        nav = if nav { "--nav" } else { "" },
        life = limit_s + 30,
    );
    let mut cmd = Command::new("unshare");
    cmd.args(["-n", "sh", "-c", &script]).current_dir(&root);
    let start = Instant::now();
    let (code, out, stderr) = run_bounded(cmd, Duration::from_secs(limit_s + 60));
    let took_s = start.elapsed().as_secs_f64();
    let logs = format!(
        "robot-sim said:\n{}\nfaulty robot said:\n{}",
        std::fs::read_to_string(&sim_log).unwrap_or_default(),
        std::fs::read_to_string(&py_log).unwrap_or_default()
    );
    assert_eq!(
        code,
        Some(0),
        "{fault}: rae run --ros2 did not end by itself within {limit_s} s (exit {code:?}, 137: \
         killed at the limit); stderr:\n{stderr}\n{logs}"
    );
    let json = serde_json::from_str(&out)
        .unwrap_or_else(|e| panic!("{fault}: no JSON result ({e}):\n{out}\n{stderr}\n{logs}"));
    Faulty { code, json, stderr, took_s }
}

/// The faults of the result naming `command` (its debug form's prefix).
fn faults_of<'a>(json: &'a serde_json::Value, command: &str) -> Vec<&'a serde_json::Value> {
    json["faults"]
        .as_array()
        .map(|a| {
            a.iter()
                .filter(|f| f["command"].as_str().is_some_and(|c| c.starts_with(command)))
                .collect()
        })
        .unwrap_or_default()
}

/// The checks every case shares: ended by itself, the command and how on
/// stderr and in the result; given up on (the retry budget) where the
/// run's own limit does not come first.
fn check(r: &Faulty, command: &str, how: &str, gives_up: bool) {
    assert_eq!(r.code, Some(0));
    let line = format!("rae: command {command}(");
    let named = r.stderr.lines().filter(|l| l.starts_with(&line) && l.contains(how)).count();
    assert!(named > 0, "stderr names no `{command}` {how}:\n{}", r.stderr);
    let gave_up = format!("{command}(");
    let said = r.stderr.lines().any(|l| l.contains("gave up") && l.contains(&gave_up));
    assert!(said || !gives_up, "stderr says nothing was given up on:\n{}", r.stderr);
    let listed = faults_of(&r.json, command);
    assert!(
        listed.iter().any(|f| f["how"] == how.replace(' ', "_")),
        "the result lists no {how} fault of {command}: {}",
        r.json["faults"]
    );
    let listed_gave_up = listed.iter().any(|f| f["how"] == "gave_up");
    assert!(listed_gave_up || !gives_up, "no gave_up in {}", r.json["faults"]);
    eprintln!("{command} {how}: ended in {:.1} s, {} faults", r.took_s, listed.len());
}

#[test]
fn a_grasp_answered_ok_false_every_time_is_given_up_on_and_named() {
    let r = faulty("grasp", "grasp", "fail", false, 150);
    check(&r, "Grasp", "failed", true);
    assert!(r.stderr.contains("the gripper holds nothing"), "the robot's message:\n{}", r.stderr);
}

#[test]
fn observations_the_domain_cannot_read_are_given_up_on_and_named() {
    let r = faulty("grasp", "grasp", "garbage", false, 150);
    check(&r, "Grasp", "refused", true);
    assert!(r.stderr.contains("does not fit the domain"), "why:\n{}", r.stderr);
}

#[test]
fn an_aborted_goal_is_named_with_its_status() {
    let r = faulty("grasp", "grasp", "abort", false, 150);
    check(&r, "Grasp", "failed", true);
    assert!(r.stderr.contains("the goal ended Aborted"), "its status:\n{}", r.stderr);
}

/// The domain's own retry counts end this run first (each place is driven
/// to three times, twice again: under the budget's 12).
#[test]
fn a_nav2_error_code_is_named_with_its_drive() {
    let r = faulty("move", "navigate_to_pose", "nav_error", true, 150);
    check(&r, "Move", "failed", false);
    assert!(r.stderr.contains("Nav2 error code 204"), "the code:\n{}", r.stderr);
}

/// Each grasp waits out its 90 s timeout: the collection loop's own limit
/// (trial 1.1's `limit`, 900 s of the robot's clock) ends the run after 8
/// tries, before the budget's 12; each timeout is said.
#[test]
fn a_command_that_never_answers_times_out_and_is_named() {
    let r = faulty("grasp", "grasp", "silent", false, 200);
    check(&r, "Grasp", "timed out", false);
    let said = r.stderr.lines().filter(|l| l.contains("timed out: no answer within 9")).count();
    assert!(said >= 2, "each timeout is said, with its wait:\n{}", r.stderr);
}

/// SIGTERM ends `rae run --ros2` within seconds with the partial result
/// (`"interrupted": true`), exit code 130 and its log closed (the robot
/// runs at 5 times real time, so the run is midway at 12 s).
#[test]
fn sigterm_ends_a_run_over_ros2_with_its_partial_result() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|p| p.into_inner());
    let root = repo();
    let rae = quoted(env!("CARGO_BIN_EXE_rae"));
    let log = std::env::temp_dir().join(format!("rae-faults-sigterm-{}.jsonl", std::process::id()));
    let script = format!(
        "ip link set lo up || exit 3
        {rae} robot-sim --ros2 {SCENARIO} --seed 1 --speedup 5 >/dev/null 2>&1 &
        SIM=$!
        {rae} run {SCENARIO} --ros2 --use-sim-time --wait-robot 30 --json --log {log} &
        RUN=$!
        sleep 12
        kill -TERM $RUN
        wait $RUN
        RC=$?
        kill $SIM; wait $SIM
        exit $RC",
        log = quoted(&log.display().to_string()),
    );
    let mut cmd = Command::new("unshare");
    cmd.args(["-n", "sh", "-c", &script]).current_dir(&root);
    let (code, out, err) = run_bounded(cmd, Duration::from_secs(60));
    assert_eq!(code, Some(130), "exit {code:?} (143: killed by the signal); stderr:\n{err}");
    let json: serde_json::Value =
        serde_json::from_str(&out).unwrap_or_else(|e| panic!("no JSON ({e}):\n{out}\n{err}"));
    assert_eq!(json["interrupted"], true, "{json}");
    let check = Command::new(env!("CARGO_BIN_EXE_rae")).arg("check").arg(&log).output();
    let check = check.expect("rae check runs");
    let said = String::from_utf8_lossy(&check.stderr);
    assert!(check.status.success(), "the log was not closed: {said}");
    let _ = std::fs::remove_file(&log);
}
