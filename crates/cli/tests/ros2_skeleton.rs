//! `rae run --ros2` against the skeleton robot `ros2/skeleton/robot.py`,
//! an rclpy robot written from `docs/robot-contract.md` alone, in a
//! network namespace of its own, on the wall clock: it drives trial 1.1
//! and the actor collects every tool.

use std::path::PathBuf;
use std::process::Command;

fn repo() -> PathBuf {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    root.canonicalize().unwrap_or(root)
}

const SCENARIO: &str = "scenarios/1.1-box-used.toml";

/// The `activate.sh` of the ROS 2 Python environment (built on first use,
/// bounded: a cold build on a loaded machine takes up to about 10 minutes).
fn activate() -> String {
    let out = Command::new("timeout")
        .args(["1800", "ros2/env.sh"])
        .current_dir(repo())
        .output()
        .expect("timeout and ros2/env.sh run");
    assert!(
        out.status.success(),
        "ros2/env.sh failed ({}):\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    let act = text.lines().last().unwrap_or_default().trim().to_string();
    assert!(PathBuf::from(&act).is_file(), "ros2/env.sh printed no activate.sh path:\n{text}");
    act
}

#[test]
fn the_skeleton_robot_drives_trial_1_1() {
    let (rae, act) = (env!("CARGO_BIN_EXE_rae"), activate());
    let log = std::env::temp_dir().join(format!("rae-skeleton-{}.out", std::process::id()));
    let log = log.display();
    // The robot in the background; the actor waits up to 30 s for its
    // servers and has 300 s for the trial; the robot is stopped after.
    let script = format!(
        "ip link set lo up || exit 3
        . '{act}' || exit 4
        python3 ros2/skeleton/robot.py {SCENARIO} >'{log}' 2>&1 &
        ROBOT=$!
        timeout 300 '{rae}' run {SCENARIO} --ros2 --seed 3 --wait-robot 30 --json
        RC=$?
        kill -TERM $ROBOT; sleep 1; kill -KILL $ROBOT 2>/dev/null; wait $ROBOT
        exit $RC"
    );
    let out = Command::new("unshare")
        .args(["-n", "sh", "-c", &script])
        .current_dir(repo())
        .output()
        .expect("unshare runs (util-linux; the tests run as root)");
    let robot = std::fs::read_to_string(log.to_string()).unwrap_or_default();
    assert!(
        out.status.success(),
        "rae run --ros2 against the skeleton failed ({}):\n{}\nthe robot said:\n{robot}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    let r: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "rae run --json prints one JSON object ({e}):\n{}",
            String::from_utf8_lossy(&out.stdout)
        )
    });
    let (collected, total) = (r["collected"].as_u64(), r["total"].as_u64());
    println!("skeleton: collected {collected:?} of {total:?}, utility {}", r["utility"]);
    assert!(
        total == Some(4) && collected == total,
        "the skeleton's trial 1.1 collected {collected:?} of {total:?}:\n{r}\nthe robot said:\n{robot}"
    );
    assert!(robot.contains("skeleton-robot: grasp"), "the robot grasped nothing:\n{robot}");
}
