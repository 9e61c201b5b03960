//! SIGINT and SIGTERM end `rae run` with the partial result it has (JSON
//! with `--json`, `"interrupted": true`), its log and MCAP files closed
//! (the log ends with its trailer and checks valid, the MCAP with its
//! closing magic), and exit code 130.

use std::io::Read;
use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Start a long run (many rollouts per decision: the whole run takes
/// about 25 s of one core, where 20,000 rollouts took 2.5 s and could end
/// before the signal), send `signal` after a second and a half, and wait
/// at most 60 s for it to end.
fn interrupted(signal: &str) {
    let dir = std::env::temp_dir().join(format!("rae-signals-{signal}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary folder");
    let (log, mcap) = (dir.join("run.jsonl"), dir.join("run.mcap"));
    let mut child = Command::new(env!("CARGO_BIN_EXE_rae"))
        .current_dir(root())
        .args(["run", "scenarios/1.1-box-used.toml", "--rollouts", "200000", "--json"])
        .arg("--log")
        .arg(&log)
        .arg("--mcap")
        .arg(&mcap)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("rae starts");
    std::thread::sleep(Duration::from_millis(1500));
    if let Some(early) = child.try_wait().expect("waitable") {
        let mut err = String::new();
        let _ = child.stderr.take().expect("piped").read_to_string(&mut err);
        panic!("the run ended before the signal ({early}): {err}");
    }
    let sent = Command::new("kill").args([&format!("-{signal}"), &child.id().to_string()]).status();
    assert!(sent.is_ok_and(|s| s.success()), "kill -{signal} failed");
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().expect("waitable") {
            break s;
        }
        if start.elapsed() > Duration::from_secs(60) {
            let _ = child.kill();
            panic!("SIGTERM did not end the run within 60 s");
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    let (mut out, mut err) = (String::new(), String::new());
    child.stdout.take().expect("piped").read_to_string(&mut out).expect("stdout");
    child.stderr.take().expect("piped").read_to_string(&mut err).expect("stderr");
    assert_eq!(status.code(), Some(130), "{signal}: exit {status:?}, stderr: {err}");
    assert!(err.contains("stopped by SIGINT or SIGTERM"), "stderr says why: {err}");
    let json: serde_json::Value =
        serde_json::from_str(&out).unwrap_or_else(|e| panic!("{signal}: no JSON ({e}): {out}"));
    assert_eq!(json["interrupted"], true, "{json}");
    assert!(json["collected"].as_u64().is_some_and(|c| c < 4), "partial: {}", json["collected"]);
    let check = Command::new(env!("CARGO_BIN_EXE_rae")).arg("check").arg(&log).output();
    let check = check.expect("rae check runs");
    assert!(
        check.status.success(),
        "the log is not closed: {}",
        String::from_utf8_lossy(&check.stderr)
    );
    let bytes = std::fs::read(&mcap).expect("the MCAP file is there");
    assert!(bytes.ends_with(b"\x89MCAP0\r\n"), "the MCAP file lacks its closing magic");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn sigterm_ends_a_run_with_its_partial_result_and_closed_files() {
    interrupted("TERM");
}

#[test]
fn sigint_ends_a_run_with_its_partial_result_and_closed_files() {
    interrupted("INT");
}
