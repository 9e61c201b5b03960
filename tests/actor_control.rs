//! What an operator does to a running actor, and planning beside the loop:
//! the actor's side of serving goals on a real robot (rae_ros2::serve).

mod actor_support;

use actor_support::clock::{Clock, Clocked};
use actor_support::{drive_method, ops_method, settings, Cmd, State, Task, TestDomain};
use opmodel::{Sampled, Seconds};
use rae::{
    Actor, ActorSettings, ChannelPlatform, Mode, Platform, Problem, RobotLink, Status, TaskQueue,
};
use std::sync::{Arc, Mutex};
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

/// Go plans among three routes; each rollout's drive moves the platform's
/// clock by 0.01 s (40 rollouts: 0.4 s of planning). `hook` runs at each
/// model call with the clock, after it moved.
fn slow_go(
    clock: &Clock,
    hook: impl Fn(&Clock) + Send + Sync + 'static,
) -> (TestDomain, upom::Settings) {
    let moved = clock.clone();
    let d = domain().with_model(move |_, _, _| {
        moved.advance(0.01);
        hook(&moved);
        Sampled::success(1.0)
    });
    (d, upom::Settings::default().with_rollouts(40))
}

/// Long enough that only a broken actor reaches it.
const HOLD: Duration = Duration::from_secs(5);

/// When Job(1)'s command (0.05 s of the clock) ended, as the actor booked
/// it, on the clock, relative to the start of Go's planner call; and when
/// that call ended. Beside the loop, the planner's model waits at 0.2 s
/// until the actor has taken the status (it would wait in vain inline).
fn job_end_during_planning(beside: bool) -> (f64, f64) {
    let clock = Clock::default();
    let (d, planner) = slow_go(&clock, move |c| {
        if beside && c.seen().now >= 0.2 {
            c.hold_until(HOLD, |s| s.delivered > 0);
        }
    });
    let mut s = settings(Mode::Plan(planner), 1);
    s.plan_beside = beside;
    let platform = Clocked::new(clock.clone()).duration(Cmd::Op(5), Some(0.05));
    let mut actor = Actor::new(&d, opmodel::Utility::efficiency(), s, platform, State::default())
        .expect("valid settings");
    actor.submit(Task::Job(1));
    actor.submit(Task::Go);
    actor.run_until_idle().expect("the clocked platform holds");
    let report = actor.into_report();
    let job = report.commands.iter().find(|c| c.command == Cmd::Op(5)).expect("Job(1)'s command");
    let decision = report.decisions.iter().find(|x| x.task == Task::Go).expect("Go's decision");
    let drive = report.commands.iter().find(|c| matches!(c.command, Cmd::Drive(_)));
    let planned = drive.expect("Go drove").dispatched.0 - decision.at.0;
    (job.ended.expect("it ended").0 - decision.at.0, planned)
}

#[test]
fn statuses_are_adopted_while_the_planner_thinks_beside_the_loop() {
    let (ended, planned) = job_end_during_planning(true);
    assert!(planned >= 0.4 - 1e-9, "the planner thought {planned} s of the clock");
    assert!(ended < 0.2 + 1e-9, "beside the loop, Job(1)'s end is booked when it comes: {ended} s");
    // Without it, the same end waits for the planner: the test can tell.
    let (ended, planned) = job_end_during_planning(false);
    assert!(ended >= planned - 1e-9, "inline planning books it only after the call: {ended} s");
}

#[test]
fn timeouts_cancels_and_pauses_are_served_while_the_planner_thinks_beside_the_loop() {
    // Job(3)'s Op(99) never answers; the operator acts through the queue at
    // 0.1 s of the clock, and the planner's model waits (from `hold_at` on)
    // until the actor has cancelled Op(99) on the platform.
    let run = |timeout: Option<f64>, hold_at: f64, operator: fn(&TaskQueue<TestDomain>)| {
        let clock = Clock::default();
        let queue: Arc<Mutex<Option<TaskQueue<TestDomain>>>> = Arc::default();
        let q = queue.clone();
        let (d, planner) = slow_go(&clock, move |c| {
            if c.seen().now >= 0.1 {
                if let Some(q) = q.lock().expect("queue slot").take() {
                    operator(&q);
                }
            }
            if c.seen().now >= hold_at {
                c.hold_until(HOLD, |s| s.cancelled > 0);
            }
        });
        let d = match timeout {
            Some(t) => d.with_timeout(Cmd::Op(99), t),
            None => d,
        };
        let s = ActorSettings { plan_beside: true, ..settings(Mode::Plan(planner), 1) };
        let platform = Clocked::new(clock.clone()).duration(Cmd::Op(99), None);
        let mut actor =
            Actor::new(&d, opmodel::Utility::efficiency(), s, platform, State::default())
                .expect("valid settings");
        *queue.lock().expect("queue slot") = Some(actor.queue());
        actor.submit(Task::Job(3));
        actor.submit(Task::Go);
        actor.run_until_idle().expect("the clocked platform holds");
        let paused = actor.paused();
        actor.set_paused(false);
        let dispatched_while_paused = actor.report().commands.len();
        actor.run_until_idle().expect("the clocked platform holds");
        (actor.into_report(), paused, dispatched_while_paused)
    };
    let planned_at = |r: &rae::RunReport<TestDomain>| {
        let drive = r.commands.iter().find(|c| matches!(c.command, Cmd::Drive(_)));
        drive.expect("Go drove").dispatched.0
    };
    // A timeout of 0.05 s fires at its deadline, not when the planner returns.
    let (r, _, _) = run(Some(0.05), 0.05, |_| {});
    let wait = r.commands.iter().find(|c| c.command == Cmd::Op(99)).expect("Op(99)");
    let ended = wait.ended.expect("timed out").0;
    // Within one model step (0.01 s of the clock) of its deadline.
    assert!(wait.timed_out && (0.05..0.07).contains(&ended), "timed out at {ended} s");
    assert!(planned_at(&r) >= 0.4 - 1e-9, "while the planner thought");
    // An operator's cancel, sent while the planner thinks, is served then.
    let (r, _, _) = run(None, 0.1, |q| assert!(q.cancel_root(0, "the operator said so")));
    let ended = r.roots[0].ended.expect("cancelled").0;
    assert!(ended < 0.2 + 1e-9, "root 0 was cancelled at {ended} s, before the planner returned");
    assert!(r.problems.iter().any(|p| matches!(p, Problem::Cancelled { root: 0, .. })));
    assert_eq!(r.roots[1].outcome, Some(Ok(())), "Go went on");
    // A pause, sent while the planner thinks, holds Go's drive back.
    let (r, paused, before) = run(Some(0.05), 0.05, |q| assert!(q.set_paused(true)));
    assert!(paused, "the actor was paused when its run went idle");
    assert_eq!(before, 1, "only Job(3)'s command went out while paused");
    assert_eq!(r.roots[1].outcome, Some(Ok(())), "Go drove once resumed");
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
