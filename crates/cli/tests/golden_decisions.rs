//! Golden decisions: what the actor and the planner decided in the six
//! trials and in every lab variant of `scenarios/changing/`, seeds 1 to 20,
//! as digests of their `rae run --log` files (decision and command lines,
//! without their wall-clock fields). Speed work must keep every decision:
//! an optimisation that changes one is not an optimisation.
//!
//! The digests are in `tests/golden/decisions.txt`. They are written by
//! `RAE_GOLDEN_WRITE=1 cargo test -p rae-cli --test golden_decisions`,
//! only in a commit that changes behaviour on purpose (and says so); the
//! speed issue's commits never write them.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Mutex;

const SEEDS: u64 = 20;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn golden_file() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/golden/decisions.txt")
}

/// The scenario files, relative to the root, sorted.
fn scenarios() -> Vec<String> {
    let mut out = Vec::new();
    for dir in ["scenarios", "scenarios/changing"] {
        for f in std::fs::read_dir(root().join(dir)).expect("a scenario folder") {
            let p = f.expect("a folder entry").path();
            if p.extension().is_some_and(|e| e == "toml") {
                out.push(format!("{dir}/{}", p.file_name().expect("a name").to_string_lossy()));
            }
        }
    }
    out.sort();
    out
}

/// FNV-1a, 64 bits: a stable digest that needs no dependency.
fn fnv(bytes: &[u8], mut h: u64) -> u64 {
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// The digest of a log's decision and command lines, without `wall`.
fn digest(log: &Path) -> (u64, usize) {
    let text = std::fs::read_to_string(log).expect("the log was written");
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    let mut decisions = 0;
    for line in text.lines() {
        let mut v: serde_json::Value = serde_json::from_str(line).expect("a JSON line");
        let kind = v["type"].as_str().unwrap_or_default().to_string();
        if !matches!(kind.as_str(), "decision" | "command_dispatched" | "command_ended") {
            continue;
        }
        decisions += usize::from(kind == "decision");
        let obj = v.as_object_mut().expect("a log line is an object");
        obj.remove("wall");
        // The line's index moves when other kinds of lines are added.
        obj.remove("seq");
        h = fnv(v.to_string().as_bytes(), h);
        h = fnv(b"\n", h);
    }
    (h, decisions)
}

fn run_one(file: &str, seed: u64, dir: &Path) -> String {
    let log = dir.join(format!("{}-{seed}.jsonl", file.replace('/', "_")));
    let _ = std::fs::remove_file(&log);
    let out = Command::new(env!("CARGO_BIN_EXE_rae"))
        .current_dir(root())
        .args(["run", file, "--json", "--seed", &seed.to_string(), "--log"])
        .arg(&log)
        .output()
        .expect("the rae binary runs");
    assert!(out.status.success(), "{file} seed {seed}: {}", String::from_utf8_lossy(&out.stderr));
    let (h, n) = digest(&log);
    let _ = std::fs::remove_file(&log);
    format!("{file} {seed} {n} {h:016x}")
}

#[test]
fn every_decision_of_the_trials_and_the_changing_lab_is_as_recorded() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("golden");
    std::fs::create_dir_all(&dir).expect("temp dir");
    let jobs: Vec<(String, u64)> =
        scenarios().into_iter().flat_map(|f| (1..=SEEDS).map(move |s| (f.clone(), s))).collect();
    let results = Mutex::new(BTreeMap::new());
    let next = std::sync::atomic::AtomicUsize::new(0);
    std::thread::scope(|scope| {
        for _ in 0..2 {
            scope.spawn(|| loop {
                let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                let Some((f, s)) = jobs.get(i) else { break };
                let line = run_one(f, *s, &dir);
                results.lock().expect("no thread panicked holding it").insert(i, line);
            });
        }
    });
    let lines: Vec<String> = results.into_inner().expect("no panic").into_values().collect();
    let now = lines.join("\n") + "\n";
    if std::env::var_os("RAE_GOLDEN_WRITE").is_some() {
        std::fs::create_dir_all(golden_file().parent().expect("a folder")).expect("folder");
        std::fs::write(golden_file(), &now).expect("golden file written");
        return;
    }
    let recorded = std::fs::read_to_string(golden_file()).expect(
        "tests/golden/decisions.txt: write it with RAE_GOLDEN_WRITE=1 (see this file's doc)",
    );
    let changed: Vec<String> = recorded
        .lines()
        .zip(now.lines())
        .filter(|(a, b)| a != b)
        .map(|(a, b)| format!("recorded {a}\n     now {b}"))
        .collect();
    assert_eq!(recorded.lines().count(), now.lines().count(), "the set of runs changed");
    assert!(
        changed.is_empty(),
        "{} runs decided differently:\n{}",
        changed.len(),
        changed.join("\n")
    );
}
