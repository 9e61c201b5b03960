//! The delivery example over ROS 2, end to end, against a robot written
//! with the official ROS 2 Python client: `ros2/tests/delivery_robot.py`
//! serves `rae_interfaces/action/Command` with rclpy, and the Rust actor
//! (generic [`rae_ros2::JsonBindings`]: every command a Command goal, every
//! result's observations the domain's) delivers the letter through it.
//!
//! The test re-runs itself inside a network namespace of its own (`unshare
//! -n`, loopback up), so no DDS traffic leaves the machine; the Python
//! environment is built (once, cached under target/) by `ros2/env.sh`.

#[path = "../examples/delivery/domain.rs"]
mod domain;

use domain::{scenario, utility, Delivery, Package, Place, Room, Task};
use rae::{Actor, ActorSettings, Mode};
use rae_ros2::{JsonBindings, PlatformSettings, Ros2Platform, RosNode};
use std::io::{BufRead, BufReader};
use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const INNER: &str = "RAE_ROS2_DELIVERY_INNER";

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The activate script of the cached ROS 2 environment (built if needed).
fn ros_env() -> String {
    let out = Command::new("bash")
        .arg(repo().join("ros2/env.sh"))
        .output()
        .expect("ros2/env.sh runs (bash is on every machine this project supports)");
    assert!(
        out.status.success(),
        "ros2/env.sh failed: the ROS 2 environment could not be built:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    stdout.lines().last().unwrap_or_default().trim().to_string()
}

#[test]
fn delivery_through_an_rclpy_robot() {
    if std::env::var_os(INNER).is_some() {
        return inner();
    }
    let activate = ros_env();
    let me = std::env::current_exe().expect("the test binary knows its path");
    let mut child = Command::new("unshare")
        .args(["-n", "sh", "-c", "ip link set lo up && exec \"$0\" \"$@\""])
        .arg(me)
        .args(["--exact", "delivery_through_an_rclpy_robot", "--nocapture", "--test-threads=1"])
        .env(INNER, &activate)
        .spawn()
        .expect("unshare starts (util-linux; the tests run as root)");
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().expect("waiting for the inner test") {
            break s;
        }
        if start.elapsed() > Duration::from_secs(180) {
            let _ = child.kill();
            panic!("the delivery over ROS 2 did not end within 180 s");
        }
        std::thread::sleep(Duration::from_millis(100));
    };
    assert!(status.success(), "the inner run failed: {status}");
}

/// Inside the namespace: the rclpy robot, then the actor.
fn inner() {
    let activate = std::env::var(INNER).expect("set by the outer test");
    let script = repo().join("ros2/tests/delivery_robot.py");
    let mut robot = Command::new("sh")
        .arg("-c")
        .arg(format!(
            ". '{activate}' && exec python3 '{}' --speedup 50 --for 150",
            script.display()
        ))
        .stdout(Stdio::piped())
        .spawn()
        .expect("the Python robot starts");
    let lines = BufReader::new(robot.stdout.take().expect("piped"));
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        for line in lines.lines().map_while(Result::ok) {
            println!("  {line}");
            let _ = tx.send(line);
        }
    });
    let outcome = std::panic::catch_unwind(|| act(&rx));
    let _ = robot.kill();
    let _ = robot.wait();
    if let Err(p) = outcome {
        std::panic::resume_unwind(p);
    }
}

fn act(lines: &std::sync::mpsc::Receiver<String>) {
    let ready = Instant::now() + Duration::from_secs(60);
    loop {
        let left = ready.saturating_duration_since(Instant::now());
        match lines.recv_timeout(left) {
            Ok(l) if l.contains("delivery-robot: serving") => break,
            Ok(_) => {}
            Err(_) => panic!("the Python robot did not say it serves within 60 s"),
        }
    }
    let domain = Delivery::default();
    let ros = RosNode::new("/rae", "rae_actor", 0).expect("a ROS 2 node on loopback");
    let bindings = JsonBindings::<Delivery>::new("/robot/command");
    let platform =
        Ros2Platform::new(ros, bindings, PlatformSettings::default()).expect("the platform");
    platform.wait_for_robot(20.0).expect("the Python robot's Command server is found");
    let planner = upom::Settings {
        rollouts: Some(300),
        simulate_retries: true,
        seed: 7,
        ..upom::Settings::default()
    };
    let settings =
        ActorSettings { seed: 7, plan_beside: true, ..ActorSettings::new(Mode::Plan(planner)) };
    let mut actor = Actor::new(&domain, utility(), settings, platform, scenario()).expect("actor");
    actor.submit(Task::Deliver(Package::Letter));
    let deadline = Instant::now() + Duration::from_secs(90);
    while actor.step().expect("the ROS 2 link holds") {
        assert!(Instant::now() < deadline, "the delivery did not end within 90 s");
    }
    let report = actor.report();
    for c in &report.commands {
        println!("  command {:?} ok={:?} refused={:?}", c.command, c.ok, c.refused);
    }
    // The locked door is the robot's own fault, reported as such; nothing
    // else may go wrong.
    let faults = |p: &&rae::Problem| matches!(p, rae::Problem::Failed { command, .. } if command == "Move(CorridorOffice)");
    let others: Vec<_> = report.problems.iter().filter(|p| !faults(p)).collect();
    assert!(others.is_empty(), "problems: {others:?}");
    assert_eq!(report.problems.len(), 1, "the locked door is reported: {:?}", report.problems);
    let root = &report.roots[0];
    assert!(
        root.outcome.as_ref().is_some_and(|o| o.is_ok()),
        "the delivery failed: {:?}",
        root.outcome
    );
    let letter = actor.state().parcel(Package::Letter).expect("the letter is in the state");
    assert_eq!(letter.at, Place::In(Room::Office), "the letter's believed place");
    // Every command went through the Python robot (none refused).
    assert!(report.commands.len() >= 3 && report.commands.iter().all(|c| c.refused.is_none()));
    assert!(root.utility > 0.0, "utility {}", root.utility);
}
