//! What the tests with real rclpy processes share: bounded child
//! processes (their whole process group killed at the limit) and the
//! Python environment `ros2/env.sh` builds.

#![allow(dead_code)] // each test file uses part of it

use std::io::Read;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// The longest `ros2/env.sh` may take (a cold build of the venv and colcon).
pub const ENV_TIMEOUT: Duration = Duration::from_secs(1800);

/// Reads a child's pipe to the end on a thread of its own (so a full pipe
/// never blocks the child).
pub fn drain(pipe: Option<impl Read + Send + 'static>) -> JoinHandle<String> {
    std::thread::spawn(move || {
        let mut buf = Vec::new();
        if let Some(mut p) = pipe {
            let _ = p.read_to_end(&mut buf);
        }
        String::from_utf8_lossy(&buf).into_owned()
    })
}

/// Kills the child's whole process group (it leads one: see `process_group`).
pub fn kill_group(child: &mut Child) {
    let _ = Command::new("kill").args(["-KILL", &format!("-{}", child.id())]).status();
    let _ = child.kill();
}

/// Runs `cmd` (its own process group) for at most `limit`: (exit code or
/// `None` if killed at the limit, stdout, stderr).
pub fn run_bounded(mut cmd: Command, limit: Duration) -> (Option<i32>, String, String) {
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
pub fn activate(root: &Path) -> String {
    let mut cmd = Command::new(root.join("ros2/env.sh"));
    cmd.current_dir(root);
    let (code, out, err) = run_bounded(cmd, ENV_TIMEOUT);
    assert_eq!(code, Some(0), "ros2/env.sh failed (exit {code:?}):\n{err}\n{out}");
    let act = out.lines().last().unwrap_or_default().trim().to_string();
    assert!(Path::new(&act).is_file(), "ros2/env.sh printed no activate.sh path:\n{out}\n{err}");
    act
}

/// Single-quoted for `sh`.
pub fn quoted(s: &str) -> String {
    format!("'{}'", s.replace('\'', r"'\''"))
}
