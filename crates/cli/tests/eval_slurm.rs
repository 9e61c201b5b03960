//! Beyond one machine (issue 13): a real single-node Slurm (Debian's
//! `slurm-wlm` and `munge`, installed if missing; configuration in a
//! temporary folder through `SLURM_CONF`) runs `rae eval --quick` as a
//! 4-task job array; `rae eval merge` of the shares must give the unsharded
//! summary, byte for byte but for its timing section. The work is in
//! `slurm_eval.sh`; this bounds it to three minutes, install included. It
//! fails, never skips, when Slurm cannot be started.

use serde_json::Value;
use std::path::PathBuf;
use std::process::Command;
use std::time::{Duration, Instant};

/// The whole test's budget, the package install included.
const BUDGET: Duration = Duration::from_secs(180);

fn without_timing(path: &PathBuf) -> (String, Value) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut v: Value = serde_json::from_str(&text).expect("a summary");
    let timing = v.as_object_mut().expect("an object").remove("timing").expect("timing");
    (serde_json::to_string_pretty(&v).expect("text"), timing)
}

#[test]
fn a_slurm_job_array_merges_into_the_unsharded_summary() {
    let started = Instant::now();
    // Under the system's temp folder, not the target dir: munged runs as
    // its own user and must reach its folder, and a clone may sit in a
    // folder only root can enter (`mktemp -d` makes them 0700).
    let work = std::env::temp_dir().join(format!("rae-eval-slurm-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&work);
    std::fs::create_dir_all(&work).expect("work folder");
    let script = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/slurm_eval.sh");
    let mut child = Command::new("bash")
        .arg(&script)
        .arg(env!("CARGO_BIN_EXE_rae"))
        .arg(&work)
        .spawn()
        .expect("bash runs");
    // Leave the script time to stop its daemons if it must be stopped.
    let deadline = started + BUDGET - Duration::from_secs(15);
    let status = loop {
        if let Some(s) = child.try_wait().expect("waiting for the script") {
            break s;
        }
        if Instant::now() > deadline {
            // TERM first: the script's trap stops the daemons it started.
            let _ = Command::new("kill").arg("-TERM").arg(child.id().to_string()).status();
            std::thread::sleep(Duration::from_secs(10));
            let _ = child.kill();
            let _ = child.wait();
            panic!("the Slurm evaluation took over {:?}", BUDGET - Duration::from_secs(15));
        }
        std::thread::sleep(Duration::from_millis(200));
    };
    assert!(status.success(), "slurm_eval.sh failed ({status}): see its messages above");
    let (merged, timing) = without_timing(&work.join("merged.json"));
    let (unsharded, _) = without_timing(&work.join("unsharded.json"));
    assert_eq!(merged, unsharded, "the merged shares differ from the unsharded run");
    let shards: Vec<&str> = timing["shards"]
        .as_array()
        .expect("shards")
        .iter()
        .map(|s| s["shard"].as_str().expect("a name"))
        .collect();
    assert_eq!(shards, ["1/4", "2/4", "3/4", "4/4"], "four array tasks, one share each");
    assert!(started.elapsed() < BUDGET, "took {:?}", started.elapsed());
    let _ = std::fs::remove_dir_all(&work);
}
