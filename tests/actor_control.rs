//! What an operator does to a running actor, and planning beside the loop:
//! the actor's side of serving goals on a real robot (rae_ros2::serve).

mod actor_support;

use actor_support::{drive_method, ops_method, settings, Cmd, State, Task, TestDomain};
use opmodel::Seconds;
use rae::{Actor, ChannelPlatform, Mode, Platform, Problem, RobotLink, Status};
use std::time::Duration;

/// A robot on the far end of a channel: `Op(n)` answers after `n` × 10 ms,
/// drives after 10 ms; `Op(99)` never answers.
fn robot(link: RobotLink<TestDomain>) -> std::thread::JoinHandle<()> {
    std::thread::spawn(move || {
        while let Ok((id, cmd)) = link.commands.recv() {
            let ms = match cmd {
                Cmd::Op(99) => continue,
                Cmd::Op(n) => 10 * n as u64,
                Cmd::Drive(_) => 10,
            };
            let status = link.status.clone();
            std::thread::spawn(move || {
                std::thread::sleep(Duration::from_millis(ms));
                let _ = status.send(Status::Done { id, ok: true, observations: vec![] });
            });
        }
    })
}

fn domain() -> TestDomain {
    TestDomain::new(vec![
        ops_method("job1", Task::Job(1), &[5]),
        ops_method("job2", Task::Job(2), &[1, 1]),
        ops_method("job3", Task::Job(3), &[99]),
        drive_method("go", Task::Go, &[1, 2, 3]),
    ])
}

/// When Job(1)'s command (50 ms) ended, as the actor booked it, relative
/// to the start of Go's planner call (400 ms of planning).
fn job_end_during_planning(beside: bool) -> (f64, f64) {
    let d = domain();
    let planner =
        upom::Settings { rollouts: None, deadline_s: Some(0.4), ..upom::Settings::default() };
    let mut s = settings(Mode::Plan(planner), 1);
    s.plan_beside = beside;
    let (platform, link) = ChannelPlatform::new();
    let robot = robot(link);
    let mut actor = Actor::new(&d, opmodel::Utility::efficiency(), s, platform, State::default())
        .expect("valid settings");
    actor.submit(Task::Job(1));
    actor.submit(Task::Go);
    actor.run_until_idle().expect("the channel holds");
    let report = actor.into_report();
    drop(robot);
    let job = report.commands.iter().find(|c| c.command == Cmd::Op(5)).expect("Job(1)'s command");
    let decision = report.decisions.iter().find(|x| x.task == Task::Go).expect("Go's decision");
    (job.ended.expect("it ended").0 - decision.at.0, decision.planning_s)
}

#[test]
fn statuses_are_adopted_while_the_planner_thinks_beside_the_loop() {
    let (ended, planning) = job_end_during_planning(true);
    assert!(planning >= 0.35, "the planner thought {planning} s");
    assert!(ended < 0.25, "beside the loop, Job(1)'s end is booked when it comes: {ended} s after");
    // Without it, the same end waits for the planner: the test can tell.
    let (ended, _) = job_end_during_planning(false);
    assert!(ended >= 0.35, "inline planning books it only after the call: {ended} s");
}

/// An actor taking the first instance, on a channel to [`robot`].
fn first_on_channel(d: &TestDomain) -> Actor<'_, TestDomain, ChannelPlatform<TestDomain>> {
    let (platform, link) = ChannelPlatform::new();
    robot(link);
    let s = settings(Mode::First, 0);
    Actor::new(d, opmodel::Utility::efficiency(), s, platform, State::default())
        .expect("valid settings")
}

#[test]
fn a_cancelled_root_ends_and_the_others_go_on() {
    let d = domain();
    let mut actor = first_on_channel(&d);
    let stuck = actor.submit(Task::Job(3));
    let other = actor.submit(Task::Job(2));
    let until = actor.platform().now() + Seconds(0.05);
    actor.step_until(until).expect("the channel holds");
    assert!(actor.last_command(stuck).is_some_and(|(_, how)| how == "running"));
    assert!(actor.cancel_root(stuck, "the operator said so"));
    assert!(!actor.cancel_root(stuck, "twice"), "an ended root cannot be cancelled again");
    assert!(actor.root_ended(stuck));
    actor.run_until_idle().expect("the channel holds");
    let report = actor.report();
    assert!(report.roots[stuck].outcome.as_ref().is_some_and(|o| o.is_err()));
    assert!(
        report.roots[other].outcome.as_ref().is_some_and(|o| o.is_ok()),
        "the other root went on"
    );
    assert!(report
        .problems
        .iter()
        .any(|p| matches!(p, Problem::Cancelled { root, .. } if *root == stuck)));
    let c = report.commands.iter().find(|c| c.command == Cmd::Op(99)).expect("the stuck command");
    assert!(c.refused.as_deref().is_some_and(|w| w.contains("cancelled")));
}

#[test]
fn a_paused_actor_dispatches_nothing_until_resumed() {
    let d = domain();
    let mut actor = first_on_channel(&d);
    actor.set_paused(true);
    let root = actor.submit(Task::Job(2));
    for _ in 0..5 {
        let until = actor.platform().now() + Seconds(0.02);
        actor.step_until(until).expect("the channel holds");
    }
    assert!(actor.report().commands.is_empty(), "nothing dispatched while paused");
    assert!(actor.paused());
    actor.set_paused(false);
    actor.run_until_idle().expect("the channel holds");
    assert!(actor.report().roots[root].outcome.as_ref().is_some_and(|o| o.is_ok()));
    assert_eq!(actor.report().commands.len(), 2);
}
