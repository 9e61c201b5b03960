//! Round-trip latency over ROS 2 (loopback, in a network namespace of its
//! own): a command (goal sent by the actor's platform to its result adopted
//! as a status) and a `RunTask` goal (sent by a client to its result, one
//! command inside). `cargo bench -p rae-ros2 --bench latency [-- N]`.

#[path = "../tests/support/mod.rs"]
mod support;

use rae::{CommandId, Platform, Status};
use rae_ros2::{JsonBindings, PlatformSettings, Ros2Platform, RosNode};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};
use support::{echo_robot, Command, Echo, TaskClient};

fn stats(name: &str, mut ms: Vec<f64>) {
    ms.sort_by(f64::total_cmp);
    let q = |p: f64| ms[((ms.len() - 1) as f64 * p).round() as usize];
    println!(
        "{name}: n={} median {:.2} ms, p10 {:.2} ms, p90 {:.2} ms, max {:.2} ms",
        ms.len(),
        q(0.5),
        q(0.1),
        q(0.9),
        q(1.0)
    );
}

fn main() {
    if std::env::var_os("RAE_ROS2_NETNS_INNER").is_none() {
        let me = std::env::current_exe().expect("the benchmark knows its path");
        let status = std::process::Command::new("unshare")
            .args(["-n", "sh", "-c", "ip link set lo up && exec \"$0\" \"$@\""])
            .arg(me)
            .args(std::env::args().skip(1))
            .env("RAE_ROS2_NETNS_INNER", "1")
            .status()
            .expect("unshare runs (util-linux, as root)");
        std::process::exit(status.code().unwrap_or(1));
    }
    let n: usize = std::env::args().skip(1).find_map(|a| a.parse().ok()).unwrap_or(200);
    let stop = Arc::new(AtomicBool::new(false));
    let robot = echo_robot(0, Duration::ZERO, stop.clone());
    let ros = RosNode::new("/rae", "rae_actor", 0).expect("actor node");
    let mut p: Ros2Platform<Echo, JsonBindings<Echo>> =
        Ros2Platform::new(ros, JsonBindings::new("/echo/command"), PlatformSettings::default())
            .expect("platform");
    p.wait_for_robot(10.0).expect("the echo robot appears");
    let mut ms = Vec::with_capacity(n);
    for k in 0..n + 10 {
        let t = Instant::now();
        p.dispatch(CommandId(k as u64 + 1), &Command::Ping(k as u32)).expect("dispatch");
        let deadline = p.now() + opmodel::Seconds(5.0);
        match p.wait(deadline).expect("link") {
            Some(Status::Done { ok: true, .. }) => {}
            other => panic!("ping {k}: {other:?}"),
        }
        if k >= 10 {
            ms.push(t.elapsed().as_secs_f64() * 1e3);
        }
    }
    stats("command round trip (goal sent -> result adopted)", ms);

    let domain = Echo::new();
    let served_stop = AtomicBool::new(false);
    std::thread::scope(|s| {
        let served = s.spawn(|| support::serve_echo(&domain, p, &served_stop));
        let client = TaskClient::new(0);
        let mut ms = Vec::new();
        for k in 0..(n / 4).max(10) + 3 {
            let t = Instant::now();
            let (ok, r) =
                client.run("once", &k.to_string(), Duration::from_secs(10)).expect("a result");
            assert!(ok && r.outcome == "succeeded", "goal {k}: {}", r.outcome);
            if k >= 3 {
                ms.push(t.elapsed().as_secs_f64() * 1e3);
            }
        }
        stats("RunTask round trip (goal sent -> result received, one command)", ms);
        served_stop.store(true, Ordering::Release);
        let _ = served.join();
    });
    stop.store(true, Ordering::Release);
    let _ = robot.join();
}
