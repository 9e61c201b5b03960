//! The actor books what happened when it happened: waits another root's
//! body ends, rewards at their command's end, costs by one rule shared with
//! the planner's rollouts, arrivals that can come, and a domain's broken
//! `task_class` named.

mod actor_support;

use actor_support::clock::{Clock, Clocked};
use actor_support::{
    drive_method, ops_method, settings, Cmd, Faulty, Obs, ScriptWorld, State, Task, TestDomain,
};
use opmodel::{Decay, Method, Sampled, Seconds, Utility};
use rae::{ActingCost, Actor, ActorError, ActorSettings, Mode, Problem, SimPlatform, SubmitError};
use Cmd::Op;

/// Job(1) waits (Op(99)) until 7 is seen, then runs Op(1); Job(2) runs
/// Op(21) (3 s), writes that 7 is seen, and, if `then_more`, runs Op(22).
fn writer_and_waiter(then_more: bool, wait_timeout: f64) -> TestDomain {
    TestDomain::new(vec![
        ops_method("waiter", Task::Job(1), &[99, 1]),
        Method::new(
            "writer",
            |t| *t == Task::Job(2),
            move |cx: &mut dyn opmodel::Context<TestDomain>, _, _| {
                cx.command(Op(21))?;
                cx.state_mut().seen.push(7);
                if then_more {
                    cx.command(Op(22))?;
                }
                Ok(())
            },
        ),
    ])
    .with_wait(Op(99), 7)
    .with_timeout(Op(99), wait_timeout)
}

#[test]
fn a_wait_ends_when_another_roots_body_writes_its_condition() {
    let world = || ScriptWorld::new().duration(Op(21), 3.0).duration(Op(22), 3.0);
    for (then_more, timeout) in [(true, 50.0), (false, 50.0), (false, f64::INFINITY)] {
        let domain = writer_and_waiter(then_more, timeout);
        let run = actor_support::run_first(&domain, world(), &[Task::Job(1), Task::Job(2)]);
        let r = &run.report;
        let case = format!("writer goes on: {then_more}, wait timeout {timeout} s");
        let wait = r.commands.iter().find(|c| c.command == Op(99)).expect("the wait");
        assert_eq!(wait.ended, Some(Seconds(3.0)), "{case}: the wait ends when Job(2) writes");
        assert_eq!((wait.ok, wait.timed_out), (Some(true), false), "{case}");
        let next = r.commands.iter().find(|c| c.command == Op(1)).expect("Job(1) goes on");
        assert_eq!(next.dispatched, Seconds(3.0), "{case}: Job(1) goes on at once");
        assert!(r.roots.iter().all(|x| x.outcome == Some(Ok(()))), "{case}: {:?}", r.problems);
        assert!(r.problems.is_empty(), "{case}: {:?}", r.problems);
    }
}

/// Eq. 1 with `c1 = 0`, `c2 = 1`, `k = 0.01`: a reward `r` at `t` is worth
/// `r exp(-0.01 t)`.
fn decayed() -> Utility {
    Utility::decayed(Decay { c1: 0.0, c2: 1.0, k: 0.01, eta: Seconds(1000.0) })
        .expect("valid constants")
}

/// The root's one reward, 10, counts at 1 s (where its command ended).
fn reward_counts_at_one_second(root: &rae::RootReport<TestDomain>) {
    let c = root.record.commands().next().expect("the command's record");
    assert_eq!(c.ended(), Seconds(1.0), "the command ended at 1 s");
    let want = 10.0 * (-0.01f64).exp();
    assert!(
        (root.utility - want).abs() < 1e-9,
        "the reward counts at 1 s ({want:.2}), got {:.2}",
        root.utility
    );
}

#[test]
fn a_reward_counts_when_its_command_ended_not_when_a_paused_body_resumed() {
    // Op(1) earns 10 and ends at 1 s; the actor is paused from then to 100 s.
    let domain =
        TestDomain::new(vec![ops_method("job", Task::Job(1), &[1])]).with_reward(Op(1), 10.0);
    let s = settings(Mode::First, 0);
    let platform = SimPlatform::new(ScriptWorld::new());
    let mut actor = Actor::new(&domain, decayed(), s, platform, State::default()).expect("valid");
    actor.submit(Task::Job(1));
    actor.step_until(Seconds(1.0)).expect("simulated");
    assert_eq!(actor.last_command(0).map(|c| c.1), Some("ok"), "Op(1) ended at 1 s");
    actor.set_paused(true);
    actor.step_until(Seconds(100.0)).expect("simulated");
    actor.set_paused(false);
    actor.run_until_idle().expect("simulated");
    let report = actor.into_report();
    let root = &report.roots[0];
    assert_eq!(root.ended, Some(Seconds(100.0)), "the body resumed and ended at 100 s");
    let c = root.record.commands().next().expect("Op(1)'s record");
    assert_eq!(c.time_after, Seconds(100.0), "what the body read on resuming: 100 s");
    reward_counts_at_one_second(root);
}

#[test]
fn a_reward_counts_when_its_command_ended_while_another_root_planned_inline() {
    // Root 0 runs Op(2) then plans its drive (each rollout's drive moves the
    // platform's clock by 0.1 s: 10 s of planning); root 1's Op(1) earns 10
    // and ends at 1 s, like Op(2). Both ends are taken while the actor is
    // paused, so that root 1 resumes after root 0's planner call.
    let clock = Clock::default();
    let moved = clock.clone();
    let domain = TestDomain::new(vec![
        Method::new(
            "parent",
            |t| *t == Task::Parent,
            |cx, _, _| {
                cx.command(Op(2))?;
                cx.task(Task::Go)
            },
        ),
        drive_method("go", Task::Go, &[1, 2, 3]),
        ops_method("job", Task::Job(1), &[1]),
    ])
    .with_reward(Op(1), 10.0)
    .with_model(move |_, _, _| {
        moved.advance(0.1);
        Sampled::success(1.0)
    });
    let planner = upom::Settings::default().with_rollouts(100);
    let s = settings(Mode::Plan(planner), 0);
    let platform = Clocked::new(clock.clone());
    let mut actor = Actor::new(&domain, decayed(), s, platform, State::default()).expect("valid");
    actor.submit(Task::Parent);
    actor.submit(Task::Job(1));
    actor.step_until(Seconds(0.5)).expect("dispatched both");
    actor.set_paused(true);
    while clock.seen().delivered < 2 {
        actor.step_until(Seconds(1.0)).expect("both end at 1 s");
    }
    actor.set_paused(false);
    actor.run_until_idle().expect("clocked platform");
    let report = actor.into_report();
    let root = &report.roots[1];
    let resumed = root.record.commands().next().expect("Op(1)'s record").time_after;
    assert!(resumed.0 > 10.0, "root 1 resumed after the planner call: {resumed:?}");
    reward_counts_at_one_second(root);
}

#[test]
fn an_arrival_time_that_is_not_finite_is_refused() {
    let domain = TestDomain::new(vec![ops_method("job", Task::Job(1), &[1])]);
    let platform = SimPlatform::new(ScriptWorld::new());
    let mut actor = actor_support::actor_on(&domain, Mode::First, platform);
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let refused = actor.submit_at(Task::Job(1), Seconds(bad));
        assert!(matches!(refused, Err(SubmitError::BadTime(t)) if t.to_bits() == bad.to_bits()));
        let queued = actor.queue().submit_at(Task::Job(1), Seconds(bad));
        assert!(matches!(queued, Err(SubmitError::BadTime(_))), "{bad}: {queued:?}");
    }
    assert_eq!(actor.pending_arrivals(), 0);
    actor.submit_at(Task::Job(1), Seconds(5.0)).expect("a finite time is fine");
    // Ends (the run cannot loop for ever on an arrival that never comes).
    actor.run_until_idle().expect("simulated");
    let report = actor.into_report();
    assert_eq!(report.roots.len(), 1);
    assert_eq!(report.roots[0].started, Seconds(5.0));
}

#[test]
fn a_link_lost_while_planning_beside_the_loop_is_reported_once() {
    // The link goes down at 0.2 s of the clock; the planner's model moves
    // the clock and, past 0.3 s, waits until the actor has met the loss.
    let clock = Clock::default();
    let moved = clock.clone();
    let domain = TestDomain::new(vec![drive_method("go", Task::Go, &[1, 2, 3])]).with_model(
        move |_, _, _| {
            moved.advance(0.01);
            if moved.seen().now > 0.3 {
                moved.hold_until(std::time::Duration::from_secs(5), |s| s.lost > 0);
            }
            Sampled::success(1.0)
        },
    );
    let planner = upom::Settings::default().with_rollouts(60);
    let s = ActorSettings { plan_beside: true, ..settings(Mode::Plan(planner), 0) };
    let platform = Clocked::new(clock.clone()).down_at(0.2);
    let mut actor =
        Actor::new(&domain, Utility::efficiency(), s, platform, State::default()).expect("valid");
    actor.submit(Task::Go);
    let ended = actor.run_until_idle().map(|_| ());
    assert!(matches!(ended, Err(ActorError::Platform(_))), "the run ends: {ended:?}");
    let report = actor.into_report();
    let lost = report.problems.iter().filter(|p| matches!(p, Problem::Disconnected { .. }));
    assert_eq!(lost.count(), 1, "{:?}", report.problems);
    assert!(report.roots[0].outcome.as_ref().is_some_and(|o| o.is_err()));
    assert!(report.commands.is_empty(), "nothing was dispatched on a lost link");
}

#[test]
fn a_refused_command_costs_nothing_even_with_a_failure_cost() {
    // Job(1): `a` runs Op(1), which the robot refuses; then `b` runs
    // Op(2), which runs and fails.
    let domain = TestDomain::new(vec![
        ops_method("a", Task::Job(1), &[1]),
        ops_method("b", Task::Job(1), &[2]),
    ]);
    let mut platform = Faulty::new(ScriptWorld::new().duration(Op(2), 3.0).fail(Op(2), 1));
    platform.refuse.push(Op(1));
    let s = ActorSettings { failure_cost: Some(Seconds(20.0)), ..settings(Mode::First, 0) };
    let mut actor =
        Actor::new(&domain, Utility::efficiency(), s, platform, State::default()).expect("valid");
    actor.submit(Task::Job(1));
    actor.run_until_idle().expect("the link holds");
    let report = actor.into_report();
    let costs: Vec<_> = report.roots[0].record.commands().map(|c| (c.command, c.cost.0)).collect();
    assert_eq!(costs, [(Op(1), 0.0), (Op(2), 20.0)], "refused: nothing ran; failed: 20 s");
}

/// Job(1) by `retrying` (Op(1), which fails the first time and is tried
/// again: 1 s each) or `steady` (Op(2): 4 s), in world and model alike.
fn retry_or_steady() -> (TestDomain, ScriptWorld) {
    let domain = TestDomain::new(vec![
        Method::new(
            "retrying",
            |t| *t == Task::Job(1),
            |cx, _, _| {
                if cx.command(Op(1)).is_err() {
                    cx.command(Op(1))?;
                }
                Ok(())
            },
        ),
        ops_method("steady", Task::Job(1), &[2]),
    ])
    .with_model(|c, s, _| match c {
        Op(1) if s.seen.contains(&1) => Sampled::success(1.0),
        Op(1) => {
            s.seen.push(1);
            Sampled::failure(1.0)
        }
        _ => Sampled::success(4.0),
    });
    let world = ScriptWorld::new()
        .duration(Op(1), 1.0)
        .duration(Op(2), 4.0)
        .fail(Op(1), 1)
        .on_fail(Op(1), vec![Obs::Saw(1)]);
    (domain, world)
}

/// The method the planner chose, its Q and the other's, and the utility
/// the actor then reported.
fn planned(domain: &TestDomain, world: ScriptWorld, rule: (ActingCost, Option<f64>)) -> Outcome {
    let planner = upom::Settings::default().with_rollouts(50);
    let s = ActorSettings {
        acting_cost: rule.0,
        failure_cost: rule.1.map(Seconds),
        ..settings(Mode::Plan(planner), 0)
    };
    let mut actor =
        Actor::new(domain, Utility::efficiency(), s, SimPlatform::new(world), State::default())
            .expect("valid");
    actor.submit(Task::Job(1));
    actor.run_until_idle().expect("simulated");
    let report = actor.into_report();
    let d = &report.decisions[0];
    let q = |name: &str| {
        d.candidates.iter().find(|c| c.instance.starts_with(name)).expect("a candidate").q
    };
    Outcome {
        chosen: d.candidates[d.chosen].instance.clone(),
        q_retrying: q("retrying"),
        q_steady: q("steady"),
        reported: report.roots[0].utility,
    }
}

#[derive(Debug)]
struct Outcome {
    chosen: String,
    q_retrying: f64,
    q_steady: f64,
    reported: f64,
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-9
}

#[test]
fn the_rollouts_book_costs_by_the_actors_rule() {
    let (domain, world) = retry_or_steady();
    // Measured: retrying costs 2 s (utility 1/2), steady 4 s (1/4).
    let plain = planned(&domain, world.clone(), (ActingCost::Measured, None));
    assert!(plain.chosen.starts_with("retrying"), "{plain:?}");
    assert!(close(plain.q_retrying, 0.5) && close(plain.q_steady, 0.25), "{plain:?}");
    assert!(close(plain.reported, plain.q_retrying), "{plain:?}");
    // A failure costs 20 s: retrying is worth 1/21, and steady is chosen.
    let costly = planned(&domain, world.clone(), (ActingCost::Measured, Some(20.0)));
    assert!(costly.chosen.starts_with("steady"), "{costly:?}");
    assert!(close(costly.q_retrying, 1.0 / 21.0) && close(costly.q_steady, 0.25), "{costly:?}");
    assert!(
        close(costly.reported, costly.q_steady),
        "the actor reports the planner's Q: {costly:?}"
    );
    // The domain's figure for Op(2) is 1 s: steady is worth 1 in both.
    let table = domain.with_cost(Op(2), 1.0);
    let model = planned(&table, world.clone(), (ActingCost::Model, None));
    assert!(model.chosen.starts_with("steady"), "{model:?}");
    assert!(close(model.q_steady, 1.0) && close(model.reported, 1.0), "{model:?}");
    // The first instance, acted on without planning, books what the
    // planner's Q for it said.
    let s = ActorSettings { failure_cost: Some(Seconds(20.0)), ..settings(Mode::First, 0) };
    let (domain, _) = retry_or_steady();
    let mut actor =
        Actor::new(&domain, Utility::efficiency(), s, SimPlatform::new(world), State::default())
            .expect("valid");
    actor.submit(Task::Job(1));
    actor.run_until_idle().expect("simulated");
    assert!(close(actor.report().roots[0].utility, costly.q_retrying));
}

#[test]
fn a_task_class_that_puts_differently_refined_tasks_together_is_reported() {
    // Job(1) and Job(2) are refined by different methods but share class 0.
    let domain = TestDomain::new(vec![
        Method::new(
            "parent",
            |t| *t == Task::Parent,
            |cx, _, _| {
                cx.task(Task::Job(1))?;
                cx.task(Task::Job(2))
            },
        ),
        ops_method("job1", Task::Job(1), &[1]),
        ops_method("job2", Task::Job(2), &[2]),
    ])
    .with_task_class(|t| match t {
        Task::Job(_) => Some(0),
        _ => None,
    });
    let run = actor_support::run_first(&domain, ScriptWorld::new(), &[Task::Parent]);
    let broken: Vec<_> = run
        .report
        .problems
        .iter()
        .filter_map(|p| match p {
            Problem::TaskClass { task, class, method, .. } => {
                Some((task.clone(), *class, method.clone()))
            }
            _ => None,
        })
        .collect();
    if cfg!(debug_assertions) {
        assert_eq!(
            broken,
            [("Job(2)".to_string(), 0, "job1".to_string())],
            "{:?}",
            run.report.problems
        );
    } else {
        assert!(broken.is_empty(), "checked in debug builds only");
    }
}
