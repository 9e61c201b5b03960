//! The actor and the simulated robot as ROS 2 nodes, driven by the
//! official ROS 2 Python client (rclpy): each test runs one case of
//! `ros2/tests/interop.py` in a network namespace of its own (loopback
//! only), in the Python environment `ros2/env.sh` builds. A failing
//! environment fails the test: it is never skipped.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::Mutex;
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// The machine has two cores: one case at a time (each starts an actor, a
/// robot and a Python node).
static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());

/// The longest `ros2/env.sh` may take (a cold build of the venv and colcon).
const ENV_TIMEOUT: Duration = Duration::from_secs(1800);

fn repo() -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    root.canonicalize().unwrap_or(root)
}

/// Reads a child's pipe to the end on a thread of its own (so a full pipe
/// never blocks the child).
fn drain(pipe: Option<impl Read + Send + 'static>) -> JoinHandle<String> {
    std::thread::spawn(move || {
        let mut buf = Vec::new();
        if let Some(mut p) = pipe {
            let _ = p.read_to_end(&mut buf);
        }
        String::from_utf8_lossy(&buf).into_owned()
    })
}

/// Kills the child's whole process group (it leads one: see `process_group`).
fn kill_group(child: &mut Child) {
    let _ = Command::new("kill").args(["-KILL", &format!("-{}", child.id())]).status();
    let _ = child.kill();
}

/// Runs `cmd` (its own process group) for at most `limit`: (exit code or
/// `None` if killed at the limit, stdout, stderr).
fn run_bounded(mut cmd: Command, limit: Duration) -> (Option<i32>, String, String) {
    use std::os::unix::process::CommandExt;
    cmd.stdin(Stdio::null()).stdout(Stdio::piped()).stderr(Stdio::piped()).process_group(0);
    let mut child = match cmd.spawn() {
        Ok(c) => c,
        Err(e) => panic!("cannot start {cmd:?}: {e}"),
    };
    let (out, err) = (drain(child.stdout.take()), drain(child.stderr.take()));
    let start = Instant::now();
    let code = loop {
        match child.try_wait() {
            Ok(Some(status)) => break status.code().or(Some(-1)),
            Ok(None) if start.elapsed() > limit => {
                kill_group(&mut child);
                let _ = child.wait();
                break None;
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(100)),
            Err(e) => {
                kill_group(&mut child);
                panic!("waiting for {cmd:?}: {e}");
            }
        }
    };
    // The group was killed or exited: the pipes close, the readers end.
    let text = |h: JoinHandle<String>| h.join().unwrap_or_else(|_| "(reader panicked)".into());
    (code, text(out), text(err))
}

/// The `activate.sh` of the ROS 2 Python environment (built on first use).
fn activate(root: &Path) -> String {
    let mut cmd = Command::new(root.join("ros2/env.sh"));
    cmd.current_dir(root);
    let (code, out, err) = run_bounded(cmd, ENV_TIMEOUT);
    assert_eq!(code, Some(0), "ros2/env.sh failed (exit {code:?}):\n{err}\n{out}");
    let act = out.lines().last().unwrap_or_default().trim().to_string();
    assert!(Path::new(&act).is_file(), "ros2/env.sh printed no activate.sh path:\n{out}\n{err}");
    act
}

/// Single-quoted for `sh`.
fn quoted(s: &str) -> String {
    format!("'{}'", s.replace('\'', r"'\''"))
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
