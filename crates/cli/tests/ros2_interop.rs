//! The actor and the simulated robot as ROS 2 nodes, driven by the
//! official ROS 2 Python client (rclpy): each test runs one case of
//! `ros2/tests/interop.py` in a network namespace of its own (loopback
//! only), in the Python environment `ros2/env.sh` builds. A failing
//! environment fails the test: it is never skipped.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Mutex;

#[path = "support/ros.rs"]
mod ros;
use ros::{activate, quoted, run_bounded};
use std::time::{Duration, Instant};

/// The machine has two cores: one case at a time (each starts an actor, a
/// robot and a Python node).
static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());

fn repo() -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    root.canonicalize().unwrap_or(root)
}

/// Runs one case of the driver, in a network namespace of its own, for at
/// most `limit_s` seconds (the driver's own budget is 20 s less).
fn case(name: &str, limit_s: u64) {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    let root = repo();
    let act = activate(&root);
    let script = format!(
        "ip link set lo up && . {} && exec python3 ros2/tests/interop.py {name} --rae {} --repo {} --budget {}",
        quoted(&act),
        quoted(env!("CARGO_BIN_EXE_rae")),
        quoted(&root.display().to_string()),
        limit_s - 20,
    );
    let mut cmd = Command::new("unshare");
    cmd.args(["-n", "sh", "-c", &script]).current_dir(&root);
    let start = Instant::now();
    let (code, out, err) = run_bounded(cmd, Duration::from_secs(limit_s));
    let took = start.elapsed().as_secs_f64();
    assert!(
        code == Some(0),
        "interop case {name}: {} after {took:.1} s\n--- stdout ---\n{out}\n--- stderr ---\n{err}",
        match code {
            None => format!("killed at the {limit_s} s limit"),
            Some(c) => format!("exit {c}"),
        }
    );
    eprintln!("interop case {name}: passed in {took:.1} s\n{out}");
}

#[test]
fn run_task() {
    case("run-task", 180);
}

#[test]
fn cancel() {
    case("cancel", 150);
}

#[test]
fn queued() {
    case("queued", 180);
}

#[test]
fn estop() {
    case("estop", 180);
}

#[test]
fn navigate() {
    case("navigate", 120);
}

#[test]
fn never() {
    case("never", 150);
}

#[test]
fn reject() {
    case("reject", 150);
}

#[test]
fn no_server() {
    case("no-server", 200);
}

#[test]
fn malformed() {
    case("malformed", 150);
}

#[test]
fn robot_killed() {
    case("robot-killed", 200);
}

#[test]
fn pause() {
    case("pause", 200);
}

#[test]
fn term_robot_gone() {
    case("term-robot-gone", 150);
}

#[test]
fn late_accept() {
    case("late-accept", 150);
}

#[test]
fn clock_stops() {
    case("clock-stops", 150);
}

#[test]
fn pause_clock() {
    case("pause-clock", 200);
}

#[test]
fn robot_restarted() {
    case("robot-restarted", 200);
}

#[test]
fn doubled() {
    case("doubled", 200);
}

#[test]
fn shutdown() {
    case("shutdown", 150);
}

#[test]
fn max_goals() {
    case("max-goals", 150);
}
