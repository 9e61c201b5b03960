//! `rae run SCENARIO --ros2` against `rae robot-sim --ros2 SCENARIO`, each
//! in its own process, talking ROS 2 inside a network namespace of their
//! own: the result has the in-process format, and over five seeds of trial
//! 1.1 every utility lies within the 5th-95th percentile of 200 in-process
//! seeds (the same actor, planner and simulated world, only the transport
//! and the clock differ).

use std::path::PathBuf;
use std::process::Command;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

const SCENARIO: &str = "scenarios/1.1-box-used.toml";

/// One seed over ROS 2: robot-sim in the background, then the actor, which
/// waits up to 30 s for its servers (RustDDS announces a participant every
/// 10 s: a missed first announcement on a loaded host costs 10 s).
fn over_ros2(seed: u64) -> serde_json::Value {
    over_ros2_with(seed, "")
}

/// [`over_ros2`] with more flags for `rae run`.
fn over_ros2_with(seed: u64, extra: &str) -> serde_json::Value {
    let rae = env!("CARGO_BIN_EXE_rae");
    let log =
        std::env::temp_dir().join(format!("rae-ros2-run-robot-{seed}-{}.out", std::process::id()));
    let log = log.display();
    let script = format!(
        "ip link set lo up || exit 3
        '{rae}' robot-sim --ros2 {SCENARIO} --seed {seed} --speedup 50 >'{log}' 2>&1 &
        SIM=$!
        timeout 120 '{rae}' run {SCENARIO} --ros2 --use-sim-time --seed {seed} --wait-robot 30 --json {extra}
        RC=$?
        kill $SIM; wait $SIM
        exit $RC"
    );
    let out = Command::new("unshare")
        .args(["-n", "sh", "-c", &script])
        .current_dir(repo())
        .output()
        .expect("unshare runs (util-linux; the tests run as root)");
    assert!(
        out.status.success(),
        "seed {seed}: rae run --ros2 failed ({}):\n{}\nrobot-sim said:\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr),
        std::fs::read_to_string(log.to_string()).unwrap_or_default()
    );
    serde_json::from_slice(&out.stdout).expect("rae run --json prints one JSON object")
}

#[test]
fn five_seeds_over_ros2_lie_within_the_in_process_spread() {
    let sc = mobipick::Scenario::load(&repo().join(SCENARIO)).expect("the shipped scenario loads");
    let mut local: Vec<f64> = (1..=200u64)
        .map(|seed| {
            let opts = simrobot::RunOptions { seed: Some(seed), ..simrobot::RunOptions::default() };
            simrobot::run(&sc, &opts).expect("an in-process run").result.utility
        })
        .collect();
    local.sort_by(f64::total_cmp);
    let (p5, p95) = (local[9], local[189]);
    println!(
        "in-process utility over 200 seeds: p5 {p5:.3}, median {:.3}, p95 {p95:.3}",
        local[100]
    );
    for seed in 1..=5u64 {
        let r = over_ros2(seed);
        let u = r["utility"].as_f64().expect("a utility");
        println!("seed {seed} over ROS 2: utility {u:.3}, collected {}", r["collected"]);
        for field in ["trial", "collected", "total", "box_used", "decisions", "views"] {
            assert!(r.get(field).is_some(), "the result lacks {field}: {r}");
        }
        assert!(
            (p5..=p95).contains(&u),
            "seed {seed}: utility {u} over ROS 2 lies outside the in-process 5-95 % range {p5}..{p95}"
        );
    }
}

/// Over ROS 2 the log and the MCAP are written too (what the actor knows),
/// and an unwritable one is an error before the robot is reached.
#[test]
fn a_run_over_ros2_writes_its_log_and_mcap() {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("ros2-run-logs");
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("temp dir");
    let (log, mcap) = (d.join("run.jsonl"), d.join("run.mcap"));
    let r = over_ros2_with(3, &format!("--log '{}' --mcap '{}'", log.display(), mcap.display()));
    let rae = env!("CARGO_BIN_EXE_rae");
    let check = Command::new(rae).arg("check").arg(&log).output().expect("rae check runs");
    assert!(check.status.success(), "{}", String::from_utf8_lossy(&check.stderr));
    let lines = runlog::load_jsonl(&log).expect("the log reads back");
    let decisions = lines.iter().filter(|l| l.event.kind() == "decision").count();
    assert!(decisions > 0, "no decision in the log ({r})");
    let bytes = std::fs::read(&mcap).expect("the MCAP is there");
    let magic = b"\x89MCAP0\r\n";
    assert!(bytes.starts_with(magic) && bytes.ends_with(magic), "{} bytes", bytes.len());
    // An unwritable path: refused before the robot is looked for.
    let out = Command::new(rae)
        .current_dir(repo())
        .args(["run", SCENARIO, "--ros2", "--wait-robot", "0", "--log"])
        .arg(d.join("no/such/dir/run.jsonl"))
        .output()
        .expect("rae runs");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("no/such/dir/run.jsonl") && err.contains("No such file"), "{err}");
}
