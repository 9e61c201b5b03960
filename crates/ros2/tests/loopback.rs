//! The bridge end to end in Rust, in a network namespace of its own: the
//! actor on [`Ros2Platform`] against a Rust `Command` server, and the actor
//! as a node ([`rae_ros2::serve`]) taking `RunTask` goals.

mod support;

use rae::{Actor, ActorSettings, Mode};
use rae_ros2::{JsonBindings, PlatformSettings, Ros2Platform, RosNode};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};
use support::{echo_robot, Echo, Task, TaskClient};

fn platform(domain_id: u16, discovery_s: f64) -> Ros2Platform<Echo, JsonBindings<Echo>> {
    let ros = RosNode::new("/rae", "rae_actor", domain_id).expect("actor node");
    let settings =
        PlatformSettings { discovery_timeout_s: discovery_s, ..PlatformSettings::default() };
    Ros2Platform::new(ros, JsonBindings::new("/echo/command"), settings).expect("platform")
}

#[test]
fn commands_round_trip_and_faults() {
    if !support::in_netns("commands_round_trip_and_faults") {
        return;
    }
    let stop = Arc::new(AtomicBool::new(false));
    let robot = echo_robot(0, Duration::from_millis(20), stop.clone());
    let domain = Echo::new();
    let p = platform(0, 3.0);
    p.wait_for_robot(10.0).expect("the echo server appears");
    let settings = ActorSettings { plan_beside: true, ..ActorSettings::new(Mode::First) };
    let mut actor = Actor::new(&domain, opmodel::Utility::success_ratio(), settings, p, Vec::new())
        .expect("actor");
    actor.submit(Task::Say(3));
    let t = Instant::now();
    while actor.step().expect("link") {
        assert!(t.elapsed() < Duration::from_secs(20), "Say(3) did not end");
    }
    assert!(actor.report().roots[0].outcome.as_ref().is_some_and(|o| o.is_ok()));
    assert_eq!(actor.state(), &vec![0, 1, 2], "the observations were adopted in order");
    // A goal the server rejects: that command fails (refused), the run goes on.
    actor.submit(Task::Once(666));
    actor.submit(Task::Once(7));
    let t = Instant::now();
    while actor.step().expect("link") {
        assert!(t.elapsed() < Duration::from_secs(20), "Once(666), Once(7) did not end");
    }
    let roots = &actor.report().roots;
    assert!(roots[1].outcome.as_ref().is_some_and(|o| o.is_err()), "the rejected ping fails");
    assert!(
        roots[2].outcome.as_ref().is_some_and(|o| o.is_ok()),
        "the next one goes through: {:?} {:?}",
        roots[2].outcome,
        actor
            .report()
            .commands
            .iter()
            .map(|c| (c.command.clone(), c.ok, c.refused.clone()))
            .collect::<Vec<_>>()
    );
    let refused: Vec<_> =
        actor.report().commands.iter().filter_map(|c| c.refused.clone()).collect();
    assert!(refused.len() == 1 && refused[0].contains("rejected"), "{refused:?}");
    stop.store(true, Ordering::Release);
    robot.join().expect("the robot thread ends");
    // No server at all now: the command is refused after the discovery timeout.
    actor.submit(Task::Say(1));
    let t = Instant::now();
    while actor.step().expect("link") {
        assert!(t.elapsed() < Duration::from_secs(20), "Say(1) without a robot did not end");
    }
    let root = &actor.report().roots[3];
    assert!(root.outcome.as_ref().is_some_and(|o| o.is_err()), "without a server it fails");
    let c = actor.report().commands.last().expect("a command was tried");
    assert!(c.refused.as_deref().is_some_and(|w| w.contains("/echo/command")), "{:?}", c.refused);
}

#[test]
fn serve_takes_goals_and_rejects_bad_ones() {
    if !support::in_netns("serve_takes_goals_and_rejects_bad_ones") {
        return;
    }
    let stop_robot = Arc::new(AtomicBool::new(false));
    let robot = echo_robot(0, Duration::from_millis(10), stop_robot.clone());
    let domain = Echo::new();
    let p = platform(0, 2.0);
    p.wait_for_robot(10.0).expect("the echo server appears");
    let stop = AtomicBool::new(false);
    std::thread::scope(|s| {
        let served = s.spawn(|| support::serve_echo(&domain, p, &stop));
        // Whatever happens below, the served actor is stopped (else the
        // scope would wait for it for ever).
        struct StopOnDrop<'a>(&'a AtomicBool);
        impl Drop for StopOnDrop<'_> {
            fn drop(&mut self) {
                self.0.store(true, Ordering::Release);
            }
        }
        let _guard = StopOnDrop(&stop);
        let client = TaskClient::new(0);
        let within = Duration::from_secs(20);
        let (accepted, result) = client.run("say", "2", within).expect("a result for say 2");
        assert!(accepted);
        assert_eq!(result.outcome, "succeeded");
        assert!(result.utility > 0.0, "utility {}", result.utility);
        let report: serde_json::Value = serde_json::from_str(&result.report_json).expect("JSON");
        assert_eq!(report["commands"].as_array().map(Vec::len), Some(2));
        // A refused goal is accepted and ends at once, "rejected", saying why
        // (a goal response has no room for a reason).
        for (task, args, why) in
            [("fly", "1", "unknown name"), ("say", "[1,", "not JSON"), ("say", "1000", "1000")]
        {
            let (accepted, result) = client.run(task, args, within).expect("an answer");
            let report: serde_json::Value =
                serde_json::from_str(&result.report_json).expect("JSON");
            let reason = report["reason"].as_str().unwrap_or_default();
            assert!(
                accepted && result.outcome == "rejected" && reason.contains(why),
                "{task} {args}: {} {reason:?}",
                result.outcome
            );
        }
        let (accepted, result) = client.run("say", "1", within).expect("the actor still works");
        assert!(accepted && result.outcome == "succeeded");
        stop.store(true, Ordering::Release);
        let served = served.join().expect("serve ends").expect("serve ran");
        assert_eq!(served.goals, 2);
    });
    stop_robot.store(true, Ordering::Release);
    robot.join().expect("the robot thread ends");
}
