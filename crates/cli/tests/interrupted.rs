//! An interrupted run keeps what it did: `rae run --log --mcap` killed
//! with SIGKILL midway leaves a log that `rae check` reads up to where it
//! was cut (naming the line) and our heatmap draws, and an MCAP whose
//! every message before the cut PyPI `mcap`'s streaming reader reads. A
//! full disk under the MCAP leaves it readable, says "No space left on
//! device" once, and the log on another disk is whole.

#[path = "../../../tests/support/pyvenv.rs"]
mod pyvenv;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn dir(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("interrupted").join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

fn s(p: &Path) -> &str {
    p.to_str().expect("a UTF-8 path")
}

fn rae(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_rae"))
        .current_dir(root())
        .args(args)
        .output()
        .expect("the rae binary runs");
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stderr).into_owned())
}

/// The whole lines of a log file (a last half line left out).
fn whole_lines(path: &Path) -> Vec<serde_json::Value> {
    let text = std::fs::read_to_string(path).expect("the log is there");
    let end = text.rfind('\n').map_or(0, |k| k + 1);
    text[..end].lines().map(|l| serde_json::from_str(l).expect("a whole JSON line")).collect()
}

/// The `seq`-ordered log lines in an MCAP file, read with PyPI `mcap`'s
/// streaming reader until the file ends or is cut.
fn mcap_lines(mcap: &Path) -> Vec<serde_json::Value> {
    let script = r#"
import json, sys
from mcap.stream_reader import StreamReader
from mcap.records import Channel, Message
topics, out = {}, []
try:
    with open(sys.argv[1], "rb") as f:
        for r in StreamReader(f, skip_magic=False, emit_chunks=False).records:
            if isinstance(r, Channel):
                topics[r.id] = r.topic
            elif isinstance(r, Message) and topics.get(r.channel_id) in (
                    "/run", "/roots", "/decisions", "/rollouts", "/commands", "/state"):
                out.append(json.loads(r.data))
except Exception as e:  # the cut: everything before it was read
    print("cut:", type(e).__name__, file=sys.stderr)
out.sort(key=lambda l: l["seq"])
print(json.dumps(out))
"#;
    let python = pyvenv::foxglove_python();
    let text = pyvenv::sh(Command::new(python).arg("-c").arg(script).arg(mcap), "reading the MCAP");
    serde_json::from_str(&text).expect("the script prints JSON")
}

#[test]
fn a_killed_run_keeps_what_it_wrote() {
    let d = dir("killed");
    let (log, mcap) = (d.join("run.jsonl"), d.join("run.mcap"));
    // Paced (40 simulated seconds per second): the run lasts some seconds.
    let mut child = Command::new(env!("CARGO_BIN_EXE_rae"))
        .current_dir(root())
        .args(["run", "scenarios/1.1-box-used.toml", "--rollouts", "30"])
        .args(["--foxglove", "127.0.0.1:0", "--speed", "40"])
        .args(["--log", s(&log), "--mcap", s(&mcap)])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("rae starts");
    // Wait for some decisions to be written, then a little more.
    let start = Instant::now();
    let decisions =
        || std::fs::read_to_string(&log).map_or(0, |t| t.matches(r#""type":"decision""#).count());
    while decisions() < 5 {
        assert!(start.elapsed() < Duration::from_secs(30), "no decisions written in 30 s");
        assert!(child.try_wait().expect("wait").is_none(), "the run ended before the kill");
        std::thread::sleep(Duration::from_millis(50));
    }
    std::thread::sleep(Duration::from_millis(1500));
    assert!(child.try_wait().expect("wait").is_none(), "the run ended before the kill");
    child.kill().expect("SIGKILL");
    child.wait().expect("reaped");

    let lines = whole_lines(&log);
    assert!(lines.len() > 10, "{} lines", lines.len());
    assert!(lines.iter().all(|l| l["type"] != "run_ended"), "the run was not cut");
    let (code, err) = rae(&["check", s(&log)]);
    assert_eq!(code, 2, "a cut log is not a whole log: {err}");
    assert!(err.contains("cut short") && err.contains(&format!("line {}", lines.len())), "{err}");
    let svg = d.join("heatmap.svg");
    let (code, err) = rae(&["plot", "heatmap", s(&log), "--out", s(&svg)]);
    assert_eq!(code, 0, "the heatmap of a cut log: {err}");
    assert!(std::fs::metadata(&svg).expect("svg").len() > 0);

    // The MCAP: the log's lines, from the first, up to its last closed chunk.
    let from_mcap = mcap_lines(&mcap);
    assert!(from_mcap.len() > 10, "{} lines in the MCAP", from_mcap.len());
    for (k, l) in from_mcap.iter().enumerate() {
        assert_eq!(l["seq"], k, "the MCAP's lines go on from the first");
        if let Some(logged) = lines.get(k) {
            assert_eq!(l, logged, "line {k} of the MCAP is the log's");
        }
    }
}

/// Unmounts the tmpfs when the test ends, passed or not.
struct Mount(PathBuf);

impl Drop for Mount {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(&self.0).status();
    }
}

#[test]
fn a_full_disk_under_the_mcap_spares_the_log() {
    let d = dir("full");
    let small = d.join("small");
    std::fs::create_dir_all(&small).expect("dir");
    let ok = Command::new("mount")
        .args(["-t", "tmpfs", "-o", "size=64k", "tmpfs", s(&small)])
        .status()
        .expect("mount runs");
    assert!(ok.success(), "mount a 64 KiB tmpfs (the test runs as root)");
    let _mount = Mount(small.clone());
    let (log, mcap) = (d.join("run.jsonl"), small.join("run.mcap"));
    let (code, err) = rae(&[
        "run",
        "scenarios/1.1-box-used.toml",
        "--rollouts",
        "30",
        "--log",
        s(&log),
        "--mcap",
        s(&mcap),
    ]);
    assert_eq!(code, 1, "{err}");
    assert_eq!(err.matches("No space left on device").count(), 1, "{err}");
    assert!(!err.contains("compression stream"), "{err}");
    assert!(err.contains(s(&mcap)), "the message names the file: {err}");
    // The log on the healthy disk is whole.
    let (code, err) = rae(&["check", s(&log)]);
    assert_eq!(code, 0, "{err}");
    let lines = whole_lines(&log);
    assert_eq!(lines.last().expect("lines")["type"], "run_ended");
    // The MCAP holds the lines of its closed chunks, from the first.
    let from_mcap = mcap_lines(&mcap);
    assert!(!from_mcap.is_empty(), "nothing readable in the MCAP");
    for (k, l) in from_mcap.iter().enumerate() {
        assert_eq!(l, &lines[k], "line {k} of the MCAP is the log's");
    }
}
