//! The README's claim, on whole logs: a scenario run twice with the same
//! seed writes the same log, line for line, but for the wall-clock figures
//! (the `wall` field set, which `LogLine::deterministic` drops). For every
//! shipped scenario, with one planner worker and, separately, with two.

use runlog::{Event, LogLine};
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("logs-determinism");
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir.join(format!("{}-{name}", std::process::id()))
}

/// Run `scenario` with `workers` planner workers, logging to `log`, and
/// read the log back (the reader checks every rule of the schema).
fn logged_run(scenario: &Path, workers: &str, log: &Path) -> Vec<LogLine> {
    let out = Command::new(env!("CARGO_BIN_EXE_rae"))
        .current_dir(root())
        .arg("run")
        .arg(scenario)
        .args(["--rollouts", "200", "--workers", workers, "--json", "--log"])
        .arg(log)
        .output()
        .expect("the rae binary runs");
    assert!(
        out.status.success(),
        "{} with {workers} workers: {}",
        scenario.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    let lines = runlog::load_jsonl(log)
        .unwrap_or_else(|e| panic!("{}: the log reads back: {e}", scenario.display()));
    std::fs::remove_file(log).expect("the log is removed");
    lines
}

fn text(l: LogLine) -> String {
    serde_json::to_string(&l.deterministic()).expect("a line encodes")
}

#[test]
fn same_seed_same_log_but_for_wall_clock_figures() {
    let mut scenarios: Vec<PathBuf> = std::fs::read_dir(root().join("scenarios"))
        .expect("the scenarios folder")
        .map(|e| e.expect("a folder entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    scenarios.sort();
    assert_eq!(scenarios.len(), 6, "the six trials of Table II");
    for sc in &scenarios {
        for workers in ["1", "2"] {
            let name = sc.file_stem().expect("a file name").to_string_lossy();
            let a = logged_run(sc, workers, &scratch(&format!("{name}-{workers}-a.jsonl")));
            let b = logged_run(sc, workers, &scratch(&format!("{name}-{workers}-b.jsonl")));
            let what = format!("{name}, {workers} workers");
            // The test means something: the planner ran, rollouts were
            // logged, and the wall figures are there to be left out.
            let planned = a
                .iter()
                .filter(|l| matches!(l.event, Event::Decision { wall: Some(_), rollouts: 1.., .. }))
                .count();
            assert!(planned > 0, "{what}: no planned decision with its wall figures");
            assert!(a.iter().any(|l| matches!(l.event, Event::Rollout { .. })), "{what}");
            assert_eq!(a.len(), b.len(), "{what}: line counts");
            for (x, y) in a.into_iter().zip(b) {
                let seq = x.seq;
                assert_eq!(text(x), text(y), "{what}: line {}", seq + 1);
            }
        }
    }
}
