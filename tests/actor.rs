//! Behaviour tests of the RAE actor on a small scripted domain: Retry order
//! and retry counts, applicability in the current state, failure
//! propagation, no rollback, interleaved root tasks, timeouts, events, the
//! planning and no-planning modes, robustness, determinism, and the channel
//! platform. Every time below is simulated (the platform's clock), except in
//! the channel-platform test, which asserts no times.

mod actor_support;

use actor_support::*;
use opmodel::{Fail, Method, Sampled, Seconds, Utility};
use rae::{
    ActingCost, Actor, ActorError, ActorSettings, ChannelPlatform, ChoiceBy, CommandId, Mode,
    Platform, PlatformError, Problem, RunReport, SimPlatform, Status,
};
use std::collections::{BTreeSet, VecDeque};
use Cmd::{Drive, Op};

fn planner(rollouts: u32) -> Mode {
    Mode::Plan(upom::Settings::default().with_rollouts(rollouts))
}

fn command_oks(report: &RunReport<TestDomain>) -> Vec<Option<bool>> {
    report.commands.iter().map(|c| c.ok).collect()
}

fn candidate_names(report: &RunReport<TestDomain>, decision: usize) -> Vec<String> {
    report.decisions[decision].candidates.iter().map(|c| c.instance.clone()).collect()
}

// ---------------------------------------------------------------- Retry ----

#[test]
fn retry_tries_instances_in_enumeration_order_until_one_succeeds() {
    let domain = TestDomain::new(vec![drive_method("drive", Task::Go, &[1, 2, 3])]);
    let world = ScriptWorld::new().fail(Drive(1), 1).fail(Drive(2), 1);
    let run = run_first(&domain, world, &[Task::Go]);

    assert_eq!(commands(&run.report), vec![Drive(1), Drive(2), Drive(3)]);
    assert_eq!(command_oks(&run.report), vec![Some(false), Some(false), Some(true)]);
    let root = &run.report.roots[0];
    assert_eq!(root.outcome, Some(Ok(())));
    assert_eq!(routes(&root.record.entries), vec![1, 2, 3]);
    assert_eq!(attempt_ends(&root.record.entries), vec![false, false, true]);

    // Two real choices (3 then 2 candidates), both the first one; the last
    // instance was the only one left, so no decision was needed.
    assert_eq!(run.report.decisions.len(), 2);
    assert!(run.report.decisions.iter().all(|d| d.by == ChoiceBy::First && d.chosen == 0));
    assert_eq!(
        candidate_names(&run.report, 0),
        ["drive(Route(1))", "drive(Route(2))", "drive(Route(3))"]
    );
    assert_eq!(candidate_names(&run.report, 1), ["drive(Route(2))", "drive(Route(3))"]);
}

#[test]
fn retry_count_gives_the_same_instance_three_attempts() {
    let domain = TestDomain::new(vec![drive_method("drive", Task::Go, &[1, 2]).retries(2)]);
    let world = ScriptWorld::new().fail(Drive(1), 2);
    let run = run_first(&domain, world, &[Task::Go]);

    assert_eq!(commands(&run.report), vec![Drive(1), Drive(1), Drive(1)]);
    assert_eq!(command_oks(&run.report), vec![Some(false), Some(false), Some(true)]);
    let root = &run.report.roots[0];
    assert_eq!(root.outcome, Some(Ok(())));
    assert_eq!(routes(&root.record.entries), vec![1, 1, 1]);
    assert_eq!(attempt_ends(&root.record.entries), vec![false, false, true]);
    // Retrying the same instance is not a new decision.
    assert_eq!(run.report.decisions.len(), 1);
}

#[test]
fn an_instance_is_discarded_after_its_retries_are_used_up() {
    let domain = TestDomain::new(vec![drive_method("drive", Task::Go, &[1, 2]).retries(2)]);
    let world = ScriptWorld::new().fail(Drive(1), 3);
    let run = run_first(&domain, world, &[Task::Go]);

    assert_eq!(commands(&run.report), vec![Drive(1), Drive(1), Drive(1), Drive(2)]);
    assert_eq!(command_oks(&run.report), vec![Some(false), Some(false), Some(false), Some(true)]);
    let root = &run.report.roots[0];
    assert_eq!(root.outcome, Some(Ok(())));
    assert_eq!(routes(&root.record.entries), vec![1, 1, 1, 2]);
}

#[test]
fn retry_skips_instances_whose_precondition_became_false() {
    // An observation made by the failed attempt blocks route 2.
    let domain = TestDomain::new(vec![drive_method("drive", Task::Go, &[1, 2, 3])]);
    let world = ScriptWorld::new().fail(Drive(1), 1).on_fail(Drive(1), vec![Obs::Blocked(2)]);
    let run = run_first(&domain, world, &[Task::Go]);
    assert_eq!(commands(&run.report), vec![Drive(1), Drive(3)]);
    assert_eq!(run.state.blocked, vec![2]);
    assert_eq!(run.report.roots[0].outcome, Some(Ok(())));
    // Only one real decision: after the failure route 3 was the only one left.
    assert_eq!(run.report.decisions.len(), 1);

    // A state assignment made by the failed attempt blocks route 2.
    let scout = Method::<TestDomain>::new(
        "scout",
        |t| *t == Task::Go,
        |cx, _, _| {
            cx.state_mut().blocked.push(2);
            cx.command(Op(1))
        },
    );
    let domain = TestDomain::new(vec![scout, drive_method("drive", Task::Go, &[2, 3])]);
    let world = ScriptWorld::new().fail(Op(1), 1);
    let run = run_first(&domain, world, &[Task::Go]);
    assert_eq!(commands(&run.report), vec![Op(1), Drive(3)]);
    assert_eq!(chosen_methods(&domain, &run.report.roots[0].record.entries), ["scout", "drive"]);
    assert_eq!(run.report.roots[0].outcome, Some(Ok(())));
}

#[test]
fn retry_does_not_repeat_an_instance_whose_precondition_became_false() {
    // Route 1 may be retried twice, but its failure reveals that it is
    // blocked: its precondition is false in the current state, so Retry
    // must move on to route 2 instead of driving route 1 again.
    let domain = TestDomain::new(vec![drive_method("drive", Task::Go, &[1, 2]).retries(2)]);
    let world = ScriptWorld::new().fail(Drive(1), 1).on_fail(Drive(1), vec![Obs::Blocked(1)]);
    let run = run_first(&domain, world, &[Task::Go]);
    assert_eq!(run.state.blocked, vec![1]);
    assert_eq!(
        commands(&run.report),
        vec![Drive(1), Drive(2)],
        "a retried instance must still be applicable in the current state"
    );
    assert_eq!(run.report.roots[0].outcome, Some(Ok(())));
}

// -------------------------------------------------- failure propagation ----

/// `Parent` by `p_direct` (calls `Go`, notes the failure it sees) or `p_alt`
/// (runs `Op(9)`); `Go` by driving route 1 or 2.
fn parent_domain() -> TestDomain {
    let p_direct = Method::<TestDomain>::new(
        "p_direct",
        |t| *t == Task::Parent,
        |cx, _, _| match cx.task(Task::Go) {
            Ok(()) => Ok(()),
            Err(e) if e.is_abort() => Err(e),
            Err(e) => {
                cx.state_mut().notes.push(format!("p_direct saw: {e}"));
                Err(e)
            }
        },
    );
    TestDomain::new(vec![
        p_direct,
        ops_method("p_alt", Task::Parent, &[9]),
        drive_method("drive", Task::Go, &[1, 2]),
    ])
}

#[test]
fn failure_reaches_the_parent_whose_alternative_method_runs_next() {
    let domain = parent_domain();
    let world = ScriptWorld::new().fail(Drive(1), 1).fail(Drive(2), 1);
    let run = run_first(&domain, world, &[Task::Parent]);

    assert_eq!(commands(&run.report), vec![Drive(1), Drive(2), Op(9)]);
    let root = &run.report.roots[0];
    assert_eq!(root.outcome, Some(Ok(())));
    assert_eq!(
        chosen_methods(&domain, &root.record.entries),
        ["p_direct", "drive", "drive", "p_alt"]
    );
    // drive 1, drive 2, then p_direct (its sub-task failed), then p_alt.
    assert_eq!(attempt_ends(&root.record.entries), vec![false, false, false, true]);
    // The parent's body saw the failure, once.
    assert_eq!(run.state.notes, vec!["p_direct saw: command failed".to_string()]);
}

#[test]
fn the_root_fails_when_nothing_works() {
    let domain = parent_domain();
    let world = ScriptWorld::new().fail(Drive(1), 1).fail(Drive(2), 1).fail(Op(9), 1);
    let run = run_first(&domain, world, &[Task::Parent]);
    assert_eq!(commands(&run.report), vec![Drive(1), Drive(2), Op(9)]);
    let root = &run.report.roots[0];
    assert!(matches!(root.outcome, Some(Err(_))), "outcome {:?}", root.outcome);
    assert_eq!(root.ended, Some(Seconds(3.0)));
    assert_eq!(root.utility, 0.0, "efficiency of a failed root is 0");

    // No applicable instance at all: the root fails at once with NoMethod.
    let domain = TestDomain::new(vec![drive_method("drive", Task::Go, &[1])]);
    let blocked = State { blocked: vec![1], ..State::default() };
    let run = run_sim(
        &domain,
        Utility::efficiency(),
        settings(Mode::First, 0),
        ScriptWorld::new(),
        blocked,
        &[Task::Go],
    );
    assert!(run.report.commands.is_empty());
    assert_eq!(run.report.roots[0].outcome, Some(Err(Fail::NoMethod)));
}

// ---------------------------------------------------------- no rollback ----

#[test]
fn a_failed_attempt_leaves_its_state_changes_in_place() {
    let m1 = Method::<TestDomain>::new(
        "m1",
        |t| *t == Task::Go,
        |cx, _, _| {
            cx.state_mut().notes.push("m1 was here".into());
            if let Err(e) = cx.command(Op(1)) {
                if !e.is_abort() {
                    cx.state_mut().notes.push("m1 saw its command fail".into());
                }
                return Err(e);
            }
            Ok(())
        },
    );
    let m2 = Method::<TestDomain>::new(
        "m2",
        |t| *t == Task::Go,
        |cx, _, _| {
            if !cx.state().notes.iter().any(|n| n == "m1 was here") {
                return Err(Fail::because("m1's assignment was rolled back"));
            }
            if !cx.state().seen.contains(&7) {
                return Err(Fail::because("the observation of m1's command was rolled back"));
            }
            cx.command(Op(2))
        },
    );
    let domain = TestDomain::new(vec![m1, m2]);
    let world = ScriptWorld::new().fail(Op(1), 1).on_fail(Op(1), vec![Obs::Saw(7)]);
    let run = run_first(&domain, world, &[Task::Go]);

    assert_eq!(commands(&run.report), vec![Op(1), Op(2)]);
    assert_eq!(run.report.roots[0].outcome, Some(Ok(())));
    assert_eq!(run.state.seen, vec![7]);
    assert_eq!(run.state.notes, vec!["m1 was here", "m1 saw its command fail"]);
}

// ------------------------------------------------------ concurrent roots ----

fn jobs_domain() -> TestDomain {
    TestDomain::new(vec![
        ops_method("job1", Task::Job(1), &[11]),
        ops_method("job2", Task::Job(2), &[21, 22]),
    ])
}

fn jobs_world() -> ScriptWorld {
    ScriptWorld::new().duration(Op(11), 10.0).duration(Op(21), 3.0).duration(Op(22), 3.0)
}

#[test]
fn two_root_tasks_interleave_on_the_simulated_clock() {
    let domain = jobs_domain();
    let run = run_first(&domain, jobs_world(), &[Task::Job(1), Task::Job(2)]);
    let r = &run.report;
    let log = |c: Cmd| r.commands.iter().find(|l| l.command == c).expect("dispatched");

    let (a, b1, b2) = (log(Op(11)), log(Op(21)), log(Op(22)));
    assert_eq!((a.root, b1.root, b2.root), (0, 1, 1));
    assert_eq!((a.dispatched, a.ended), (Seconds(0.0), Some(Seconds(10.0))));
    // The second root's commands run while the first root's command runs.
    assert!(b1.dispatched.0 < a.ended.unwrap().0, "second root waited for the first");
    assert_eq!((b1.dispatched, b1.ended), (Seconds(0.0), Some(Seconds(3.0))));
    assert_eq!((b2.dispatched, b2.ended), (Seconds(3.0), Some(Seconds(6.0))));

    assert_eq!(r.roots.len(), 2);
    assert_eq!(r.roots[0].outcome, Some(Ok(())));
    assert_eq!(r.roots[1].outcome, Some(Ok(())));
    assert_eq!(r.roots[0].ended, Some(Seconds(10.0)));
    assert_eq!(r.roots[1].ended, Some(Seconds(6.0)));
    assert_eq!(r.finished_at(), Seconds(10.0));
}

#[test]
fn the_world_is_told_each_command_id_even_for_identical_commands_at_one_time() {
    // Two roots dispatch the same command at the same instant: start time and
    // command cannot tell them apart, the id can.
    let domain = jobs_domain();
    let run = run_first(&domain, jobs_world(), &[Task::Job(1), Task::Job(1)]);
    let dispatched: Vec<_> = run.report.commands.iter().map(|c| (c.id, c.command)).collect();
    assert_eq!(dispatched.len(), 2);
    assert_ne!(dispatched[0].0, dispatched[1].0, "two commands, two ids");
    let told: Vec<_> = run.world.ids.iter().map(|&(id, finished)| (id, finished)).collect();
    let want: Vec<_> = dispatched.iter().map(|&(id, c)| (id, Some(c))).collect();
    assert_eq!(told, want, "each id started once and finished under the same id");
}

#[test]
fn root_tasks_arrive_at_their_times_on_the_simulated_clock() {
    let domain = jobs_domain();
    let mut actor = actor_on(&domain, Mode::First, SimPlatform::new(jobs_world()));
    actor.submit(Task::Job(1));
    // Two arrivals at one time start in submission order; one from another
    // thread through the queue; one already due starts at once.
    actor.submit_at(Task::Job(2), Seconds(20.0)).expect("a finite time");
    actor.submit_at(Task::Job(1), Seconds(20.0)).expect("a finite time");
    let queue = actor.queue();
    std::thread::spawn(move || queue.submit_at(Task::Job(2), Seconds(4.0)))
        .join()
        .expect("submitting thread")
        .expect("a finite time");
    assert_eq!(actor.pending_arrivals(), 2);
    actor.run_until_idle().expect("simulated run");
    assert_eq!(actor.pending_arrivals(), 0);
    let report = actor.into_report();
    let roots: Vec<(Task, f64)> =
        report.roots.iter().map(|r| (r.record.root, r.started.0)).collect();
    assert_eq!(
        roots,
        vec![(Task::Job(1), 0.0), (Task::Job(2), 4.0), (Task::Job(2), 20.0), (Task::Job(1), 20.0)]
    );
    assert!(report.roots.iter().all(|r| r.outcome == Some(Ok(()))));
    // The last arrival's command runs from 20 s to 30 s; the run ends then.
    assert_eq!(report.finished_at(), Seconds(30.0));
}

#[test]
fn acting_cost_is_the_measured_time_or_the_domains_figure_and_a_failure_may_cost_more() {
    // Job(2) runs Op(21) then Op(22), 3 s each; Op(22) fails once (no retry
    // instance: the root fails) in the second world.
    let domain = jobs_domain().with_cost(Op(21), 7.0);
    let costs = |acting_cost, failure_cost, world: ScriptWorld| -> Vec<(bool, f64)> {
        let s = ActorSettings { acting_cost, failure_cost, ..settings(Mode::First, 0) };
        let mut actor = Actor::new(
            &domain,
            opmodel::Utility::efficiency(),
            s,
            SimPlatform::new(world),
            State::default(),
        )
        .expect("valid settings");
        actor.submit(Task::Job(2));
        actor.run_until_idle().expect("simulated run");
        let report = actor.into_report();
        report.roots[0].record.commands().map(|c| (c.ok, c.cost.0)).collect()
    };
    assert_eq!(costs(ActingCost::Measured, None, jobs_world()), [(true, 3.0), (true, 3.0)]);
    // The domain's figure where it has one, the measured time where not.
    assert_eq!(costs(ActingCost::Model, None, jobs_world()), [(true, 7.0), (true, 3.0)]);
    let failing = || jobs_world().fail(Op(22), 1);
    assert_eq!(costs(ActingCost::Measured, None, failing()), [(true, 3.0), (false, 3.0)]);
    assert_eq!(
        costs(ActingCost::Model, Some(Seconds(20.0)), failing()),
        [(true, 7.0), (false, 20.0)],
        "a failed command books the failure cost"
    );
}

#[test]
fn a_wait_on_the_belief_ends_when_another_root_changes_it_or_at_its_timeout() {
    // Job(1) waits (Op(99)) until 7 is seen, then runs Op(1); Job(2)'s
    // Op(21) takes 3 s and, in the first world, reports seeing 7.
    let domain = TestDomain::new(vec![
        ops_method("job1", Task::Job(1), &[99, 1]),
        ops_method("job2", Task::Job(2), &[21]),
    ])
    .with_wait(Op(99), 7)
    .with_timeout(Op(99), 5.0);
    let world = || ScriptWorld::new().duration(Op(21), 3.0).duration(Op(1), 1.0);
    let seen = world().on_ok(Op(21), vec![Obs::Saw(7)]);
    let run = run_first(&domain, seen, &[Task::Job(1), Task::Job(2)]);
    let r = &run.report;
    let log = |c: Cmd| r.commands.iter().find(|l| l.command == c).expect("logged");
    let (wait, after) = (log(Op(99)), log(Op(1)));
    assert_eq!(
        (wait.dispatched, wait.ended, wait.ok),
        (Seconds(0.0), Some(Seconds(3.0)), Some(true))
    );
    assert_eq!(after.dispatched, Seconds(3.0), "the body went on when 7 was seen");
    assert!(!run.world.started.iter().any(|(c, _)| *c == Op(99)), "a wait never reaches the robot");
    assert_eq!(r.roots[0].outcome, Some(Ok(())));
    // Nobody reports 7: the wait fails at its 5 s timeout.
    let run = run_first(&domain, world(), &[Task::Job(1), Task::Job(2)]);
    let wait = run.report.commands.iter().find(|l| l.command == Op(99)).expect("logged");
    assert_eq!((wait.ended, wait.ok, wait.timed_out), (Some(Seconds(5.0)), Some(false), true));
    assert!(run.report.roots[0].outcome.as_ref().is_some_and(|o| o.is_err()));
    // Already true when the body asks: it ends at once.
    let mut known = State::default();
    known.seen.push(7);
    let run = run_sim(
        &domain,
        opmodel::Utility::efficiency(),
        settings(Mode::First, 0),
        world(),
        known,
        &[Task::Job(1)],
    );
    let wait = run.report.commands.iter().find(|l| l.command == Op(99)).expect("logged");
    assert_eq!(
        (wait.dispatched, wait.ended, wait.ok),
        (Seconds(0.0), Some(Seconds(0.0)), Some(true))
    );
}

#[test]
fn tasks_submitted_through_the_queue_from_another_thread_run() {
    let domain = jobs_domain();
    let mut actor = actor_on(&domain, Mode::First, SimPlatform::new(jobs_world()));
    let queue = actor.queue();
    let sent = std::thread::spawn(move || (queue.submit(Task::Job(1)), queue.submit(Task::Job(2))))
        .join()
        .expect("submitting thread");
    assert_eq!(sent, (true, true));

    actor.run_until_idle().expect("simulated run");
    let late = actor.queue();
    let report = actor.into_report();
    let roots: Vec<Task> = report.roots.iter().map(|r| r.record.root).collect();
    assert_eq!(roots, vec![Task::Job(1), Task::Job(2)]);
    assert!(report.roots.iter().all(|r| r.outcome == Some(Ok(()))));
    assert_eq!(commands(&report), vec![Op(11), Op(21), Op(22)]);
    assert_eq!(report.finished_at(), Seconds(10.0), "the two roots overlapped");
    assert!(!late.submit(Task::Go), "submitting to a dropped actor reports false");
}

#[test]
fn a_root_replays_the_state_it_first_saw_when_another_root_changed_it_first() {
    // Both roots start in the same state; the first one's body assigns a
    // note before its first command, and the second one reads it before
    // its own first command. Whatever the second body saw when it first ran
    // must be what it sees when the actor re-runs it from its record.
    let first = Method::<TestDomain>::new(
        "first",
        |t| *t == Task::Job(1),
        |cx, _, _| {
            cx.state_mut().notes.push("job 1 started".into());
            cx.command(Op(11))
        },
    );
    let second = Method::<TestDomain>::new(
        "second",
        |t| *t == Task::Job(2),
        |cx, _, _| {
            let saw = cx.state().notes.iter().any(|n| n == "job 1 started");
            cx.command(Op(if saw { 21 } else { 22 }))?;
            cx.command(Op(23))
        },
    );
    let domain = TestDomain::new(vec![first, second]);
    let run = run_first(&domain, ScriptWorld::new(), &[Task::Job(1), Task::Job(2)]);
    let r = &run.report;
    assert!(r.problems.is_empty(), "problems {:?}", r.problems);
    assert_eq!(r.roots[0].outcome, Some(Ok(())));
    assert_eq!(r.roots[1].outcome, Some(Ok(())), "record {:?}", r.roots[1].record);
    let second_cmds: Vec<Cmd> =
        r.commands.iter().filter(|c| c.root == 1).map(|c| c.command).collect();
    assert_eq!(second_cmds.len(), 2);
    assert_eq!(second_cmds[1], Op(23));
}

#[test]
fn a_root_replays_the_state_it_resumed_with_after_a_simultaneous_timeout() {
    // Both roots' commands never answer and time out at the same instant.
    // The first root, resumed first, assigns a note; the second then reads
    // it. Its re-run from the record must see the same state again.
    let first = Method::<TestDomain>::new(
        "first",
        |t| *t == Task::Job(1),
        |cx, _, _| match cx.command(Op(11)) {
            Err(e) if !e.is_abort() => {
                cx.state_mut().notes.push("job 1 recovering".into());
                cx.command(Op(12))
            }
            other => other,
        },
    );
    let second = Method::<TestDomain>::new(
        "second",
        |t| *t == Task::Job(2),
        |cx, _, _| match cx.command(Op(21)) {
            Err(e) if !e.is_abort() => {
                let saw = cx.state().notes.iter().any(|n| n == "job 1 recovering");
                cx.command(Op(if saw { 22 } else { 24 }))?;
                cx.command(Op(23))
            }
            other => other,
        },
    );
    let domain =
        TestDomain::new(vec![first, second]).with_timeout(Op(11), 5.0).with_timeout(Op(21), 5.0);
    let world = ScriptWorld::new().never(Op(11)).never(Op(21));
    let run = run_first(&domain, world, &[Task::Job(1), Task::Job(2)]);
    let r = &run.report;
    assert!(r.commands[0].timed_out && r.commands[1].timed_out);
    assert!(only_timeouts(r, &["Op(11)", "Op(21)"]), "problems {:?}", r.problems);
    assert_eq!(r.roots[0].outcome, Some(Ok(())));
    assert_eq!(r.roots[1].outcome, Some(Ok(())), "record {:?}", r.roots[1].record);
}

// -------------------------------------------------------------- timeout ----

#[test]
fn a_command_that_never_answers_times_out_in_simulated_time() {
    let domain = TestDomain::new(vec![
        ops_method("stall", Task::Go, &[1]),
        ops_method("backup", Task::Go, &[2]),
    ])
    .with_timeout(Op(1), 5.0);
    let world = ScriptWorld::new().never(Op(1)).duration(Op(2), 2.0);
    let mut actor = actor_on(&domain, Mode::First, SimPlatform::new(world));
    actor.submit(Task::Go);
    actor.run_until_idle().expect("simulated run");
    assert_eq!(actor.platform().running(), 0, "the timed-out command was cancelled");
    assert_eq!(actor.platform().world.finished.len(), 1, "only the backup command ended");
    let report = actor.into_report();

    let (stall, backup) = (&report.commands[0], &report.commands[1]);
    assert_eq!(stall.command, Op(1));
    assert!(stall.timed_out);
    assert_eq!(stall.ok, Some(false));
    assert_eq!((stall.dispatched, stall.ended), (Seconds(0.0), Some(Seconds(5.0))));
    assert_eq!(backup.command, Op(2));
    assert!(!backup.timed_out);
    assert_eq!(backup.ok, Some(true));
    assert_eq!((backup.dispatched, backup.ended), (Seconds(5.0), Some(Seconds(7.0))));

    let root = &report.roots[0];
    assert_eq!(root.outcome, Some(Ok(())));
    assert_eq!(root.ended, Some(Seconds(7.0)));
    assert_eq!(chosen_methods(&domain, &root.record.entries), ["stall", "backup"]);
    let costs: Vec<Seconds> = root.record.commands().map(|c| c.cost).collect();
    assert_eq!(costs, vec![Seconds(5.0), Seconds(2.0)]);
}

#[test]
fn a_timed_out_command_fails_the_root_when_nothing_else_applies() {
    let domain =
        TestDomain::new(vec![ops_method("stall", Task::Go, &[1])]).with_timeout(Op(1), 3.5);
    let run = run_first(&domain, ScriptWorld::new().never(Op(1)), &[Task::Go]);
    assert!(run.report.commands[0].timed_out);
    assert!(matches!(run.report.roots[0].outcome, Some(Err(Fail::Command))));
    assert_eq!(run.report.finished_at(), Seconds(3.5));
}

// --------------------------------------------------------------- events ----

#[test]
fn an_event_from_the_world_is_refined_like_a_task() {
    let on_alarm = Method::<TestDomain>::new(
        "on_alarm",
        |t| matches!(t, Task::Alarm(_)),
        |cx, t, _| {
            let Task::Alarm(k) = *t else { return Err(Fail::because("not an alarm")) };
            cx.state_mut().notes.push(format!("alarm {k}"));
            cx.command(Op(50))
        },
    );
    let domain = TestDomain::new(vec![ops_method("job", Task::Job(1), &[1]), on_alarm]);
    let world = ScriptWorld::new().duration(Op(1), 10.0).duration(Op(50), 1.0).event(
        4.0,
        Task::Alarm(3),
        vec![Obs::Saw(3)],
    );
    let run = run_first(&domain, world, &[Task::Job(1)]);
    let r = &run.report;

    assert_eq!(r.roots.len(), 2);
    let (job, alarm) = (&r.roots[0], &r.roots[1]);
    assert!(!job.event);
    assert!(alarm.event);
    assert_eq!(alarm.record.root, Task::Alarm(3));
    assert_eq!(alarm.started, Seconds(4.0));
    assert_eq!(alarm.ended, Some(Seconds(5.0)));
    assert_eq!(alarm.outcome, Some(Ok(())));
    assert_eq!(chosen_methods(&domain, &alarm.record.entries), ["on_alarm"]);
    assert_eq!(job.ended, Some(Seconds(10.0)));
    assert_eq!(job.outcome, Some(Ok(())));

    let handled = &r.commands[1];
    assert_eq!((handled.command, handled.root), (Op(50), 1));
    assert_eq!(handled.dispatched, Seconds(4.0));
    assert_eq!(run.state.seen, vec![3], "the event's observation was adopted");
    assert_eq!(run.state.notes, vec!["alarm 3"]);
}

// ------------------------------------------------ planning vs baselines ----

/// `Go` by `slow` (10 s) or `fast` (1 s): the first instance is the worse one.
fn choice_domain() -> TestDomain {
    TestDomain::new(vec![ops_method("slow", Task::Go, &[1]), ops_method("fast", Task::Go, &[2])])
        .with_model(|c, _, _| match c {
            Op(1) => Sampled::success(10.0),
            _ => Sampled::success(1.0),
        })
}

fn choice_world() -> ScriptWorld {
    ScriptWorld::new().duration(Op(1), 10.0).duration(Op(2), 1.0)
}

fn run_choice(mode: Mode, seed: u64) -> Run {
    run_sim(
        &choice_domain(),
        Utility::efficiency(),
        settings(mode, seed),
        choice_world(),
        State::default(),
        &[Task::Go],
    )
}

#[test]
fn the_no_planning_baseline_takes_the_first_instance() {
    let run = run_choice(Mode::First, 0);
    assert_eq!(commands(&run.report), vec![Op(1)]);
    let d = &run.report.decisions[0];
    assert_eq!((d.by, d.chosen, d.rollouts), (ChoiceBy::First, 0, 0));
    assert_eq!(run.report.roots[0].ended, Some(Seconds(10.0)));
}

#[test]
fn the_planner_takes_the_better_instance() {
    let run = run_choice(planner(200), 0);
    assert_eq!(run.report.decisions.len(), 1);
    let d = &run.report.decisions[0];
    assert_eq!(d.by, ChoiceBy::Planner);
    assert_eq!(d.chosen, 1, "candidates {:?}", d.candidates);
    assert_eq!(d.rollouts, 200);
    assert_eq!(d.candidates.iter().map(|c| c.visits).sum::<u32>(), 200);
    assert!(d.candidates[1].q > d.candidates[0].q, "candidates {:?}", d.candidates);
    assert!((d.candidates[1].q - 1.0).abs() < 1e-9, "fast: efficiency 1/1");
    assert!((d.candidates[0].q - 0.1).abs() < 1e-9, "slow: efficiency 1/10");
    assert_eq!(commands(&run.report), vec![Op(2)]);
    assert_eq!(run.report.roots[0].ended, Some(Seconds(1.0)));
    assert!((run.report.roots[0].utility - 1.0).abs() < 1e-9);
}

#[test]
fn the_random_baseline_varies_with_the_seed() {
    let mut picks = BTreeSet::new();
    for seed in 0..16 {
        let run = run_choice(Mode::Random, seed);
        let d = &run.report.decisions[0];
        assert_eq!(d.by, ChoiceBy::Random);
        assert_eq!(commands(&run.report), vec![Op(1 + d.chosen as u8)]);
        picks.insert(d.chosen);
    }
    assert_eq!(picks, BTreeSet::from([0, 1]), "16 seeds never varied the choice");
}

#[test]
fn without_utility_the_planner_falls_back_to_the_first_untried_instance() {
    // The model says every command fails: no rollout can earn utility.
    let domain = TestDomain::new(vec![
        ops_method("a", Task::Go, &[1]),
        ops_method("b", Task::Go, &[2]),
        ops_method("c", Task::Go, &[3]),
    ])
    .with_model(|_, _, _| Sampled::failure(1.0));
    let world = ScriptWorld::new().fail(Op(1), 1);
    let run = run_sim(
        &domain,
        Utility::success_ratio(),
        settings(planner(50), 3),
        world,
        State::default(),
        &[Task::Go],
    );
    let r = &run.report;
    assert_eq!(r.decisions.len(), 2);
    for d in &r.decisions {
        assert_eq!((d.by, d.chosen), (ChoiceBy::Fallback, 0));
        assert!(d.candidates.iter().all(|c| c.q == 0.0));
    }
    assert_eq!(candidate_names(r, 0), ["a", "b", "c"]);
    assert_eq!(candidate_names(r, 1), ["b", "c"], "the failed instance is not a candidate again");
    assert_eq!(commands(r), vec![Op(1), Op(2)]);
    assert_eq!(r.roots[0].outcome, Some(Ok(())));
}

// ----------------------------------------------------------- robustness ----

fn panicky_domain() -> TestDomain {
    let explode = Method::<TestDomain>::new(
        "explode",
        |t| *t == Task::Go,
        |_, _, _| panic!("boom in explode"),
    );
    TestDomain::new(vec![explode, ops_method("steady", Task::Go, &[1, 2])])
}

#[test]
fn a_panicking_body_is_caught_and_the_next_instance_runs() {
    let domain = panicky_domain();
    let run = run_first(&domain, ScriptWorld::new(), &[Task::Go]);
    let r = &run.report;
    assert!(
        r.problems.iter().any(|p| matches!(p,
            Problem::Panic { root: 0, method, message }
                if method == "explode" && message.contains("boom"))),
        "problems {:?}",
        r.problems
    );
    assert_eq!(commands(r), vec![Op(1), Op(2)]);
    assert_eq!(r.roots[0].outcome, Some(Ok(())));
    assert_eq!(chosen_methods(&domain, &r.roots[0].record.entries), ["explode", "steady"]);
    assert_eq!(attempt_ends(&r.roots[0].record.entries), vec![false, true]);
}

#[test]
fn a_panic_is_reported_once_per_attempt() {
    // The body panicked in one attempt; the report must say so once, not
    // once more every time the actor re-runs the root task from its record.
    let domain = panicky_domain();
    let run = run_first(&domain, ScriptWorld::new(), &[Task::Go]);
    let panics: Vec<&Problem> =
        run.report.problems.iter().filter(|p| matches!(p, Problem::Panic { .. })).collect();
    assert_eq!(panics.len(), 1, "problems {:?}", run.report.problems);
}

#[test]
fn a_body_that_never_returns_uses_up_its_step_budget_and_the_run_goes_on() {
    let spin = Method::<TestDomain>::new(
        "spin",
        |t| *t == Task::Job(1),
        |cx, _, _| loop {
            let _ = cx.state();
        },
    );
    let domain = TestDomain::new(vec![spin, ops_method("job2", Task::Job(2), &[21])]);
    let mut s = settings(Mode::First, 0);
    s.step_budget = 500;
    let run = run_sim(
        &domain,
        Utility::efficiency(),
        s,
        ScriptWorld::new(),
        State::default(),
        &[Task::Job(1), Task::Job(2)],
    );
    let r = &run.report;
    assert_eq!(r.problems, vec![Problem::StepBudget { root: 0 }]);
    assert!(matches!(r.roots[0].outcome, Some(Err(_))));
    assert_eq!(r.roots[1].outcome, Some(Ok(())));
    assert_eq!(commands(r), vec![Op(21)]);
}

/// A simulated platform that also delivers statuses nobody waits for.
struct Injector {
    sim: Sim,
    pending: VecDeque<Status<TestDomain>>,
    echo_first_done: bool,
}

impl Platform<TestDomain> for Injector {
    fn now(&self) -> Seconds {
        self.sim.now()
    }

    fn dispatch(&mut self, id: CommandId, command: &Cmd) -> Result<(), PlatformError> {
        self.sim.dispatch(id, command)
    }

    fn cancel(&mut self, id: CommandId) {
        self.sim.cancel(id)
    }

    fn wait(&mut self, until: Seconds) -> Result<Option<Status<TestDomain>>, PlatformError> {
        if let Some(s) = self.pending.pop_front() {
            return Ok(Some(s));
        }
        let status = self.sim.wait(until)?;
        if let Some(Status::Done { id, .. }) = &status {
            if std::mem::take(&mut self.echo_first_done) {
                // The same command answered twice, the second time "failed".
                self.pending.push_back(Status::Done { id: *id, ok: false, observations: vec![] });
            }
        }
        Ok(status)
    }
}

#[test]
fn a_status_with_an_unknown_command_id_is_reported_and_ignored() {
    let domain = TestDomain::new(vec![ops_method("pair", Task::Go, &[1, 2])]);
    let platform = Injector {
        sim: SimPlatform::new(ScriptWorld::new()),
        pending: VecDeque::from([Status::Done {
            id: CommandId(999),
            ok: false,
            observations: vec![],
        }]),
        echo_first_done: true,
    };
    let report = run_on(&domain, Mode::First, platform, &[Task::Go]);
    assert_eq!(
        report.problems,
        vec![Problem::UnknownStatus { id: 999 }, Problem::UnknownStatus { id: 1 }]
    );
    assert_eq!(commands(&report), vec![Op(1), Op(2)]);
    assert_eq!(command_oks(&report), vec![Some(true), Some(true)]);
    assert_eq!(report.roots[0].outcome, Some(Ok(())));
    assert_eq!(report.finished_at(), Seconds(2.0));
}

#[test]
fn invalid_planner_settings_are_refused() {
    let domain = choice_domain();
    let base = upom::Settings::default();
    let bad = [
        ("zero rollouts", upom::Settings { rollouts: Some(0), ..base.clone() }),
        ("no budget", upom::Settings { rollouts: None, deadline_s: None, ..base.clone() }),
        ("negative deadline", upom::Settings { deadline_s: Some(-1.0), ..base.clone() }),
        ("NaN exploration", upom::Settings { exploration: f64::NAN, ..base.clone() }),
        ("zero depth", upom::Settings { depth: 0, ..base.clone() }),
        ("zero workers", upom::Settings { workers: 0, ..base.clone() }),
    ];
    for (what, s) in bad {
        let made = Actor::new(
            &domain,
            Utility::efficiency(),
            settings(Mode::Plan(s), 0),
            SimPlatform::new(choice_world()),
            State::default(),
        );
        match made {
            Err(ActorError::Settings(msg)) => assert!(!msg.is_empty(), "{what}"),
            Err(e) => panic!("{what}: wrong error {e}"),
            Ok(_) => panic!("{what}: accepted"),
        }
    }
    let fine = Actor::new(
        &domain,
        Utility::efficiency(),
        settings(Mode::Plan(base), 0),
        SimPlatform::new(choice_world()),
        State::default(),
    );
    assert!(fine.is_ok(), "default planner settings are valid");
}

// ---------------------------------------------------------- determinism ----

/// Two jobs that each need `Go` (three routes, one retry each, blocked on
/// failure) and then their own operation; failures are random in the world.
fn busy_domain() -> TestDomain {
    let job = Method::<TestDomain>::new(
        "job",
        |t| matches!(t, Task::Job(_)),
        |cx, t, _| {
            let Task::Job(k) = *t else { return Err(Fail::because("not a job")) };
            cx.task(Task::Go)?;
            cx.command(Op(k))
        },
    );
    TestDomain::new(vec![job, drive_method("drive", Task::Go, &[1, 2, 3]).retries(1)]).with_model(
        |c, s, rng| match *c {
            Drive(r) => {
                if rng.chance(0.95 - 0.25 * f64::from(r)) {
                    Sampled::success(f64::from(r))
                } else {
                    s.blocked.push(r);
                    Sampled::failure(f64::from(r))
                }
            }
            Op(_) => Sampled::success(1.0),
        },
    )
}

fn busy_world() -> ScriptWorld {
    let mut w = ScriptWorld::new().random_failures(11, 0.4);
    for r in 1..=3 {
        w = w.duration(Drive(r), f64::from(r)).on_fail(Drive(r), vec![Obs::Blocked(r)]);
    }
    w
}

fn busy_json(mode: Mode, seed: u64) -> (String, RunReport<TestDomain>) {
    let run = run_sim(
        &busy_domain(),
        Utility::efficiency(),
        settings(mode, seed),
        busy_world(),
        State::default(),
        &[Task::Job(1), Task::Job(2)],
    );
    let mut report = run.report;
    for d in &mut report.decisions {
        d.planning_s = 0.0;
    }
    (serde_json::to_string(&report).expect("report serialises"), report)
}

#[test]
fn the_same_seed_and_world_give_the_same_report() {
    // Two workers of 60 rollouts each: above MIN_ROLLOUTS_PER_WORKER, so
    // both really run.
    let plan = Mode::Plan(upom::Settings {
        rollouts: Some(2 * 60),
        workers: 2,
        record_rollouts: true,
        ..upom::Settings::default()
    });
    let (a, report) = busy_json(plan.clone(), 5);
    let (b, _) = busy_json(plan, 5);
    assert!(report.decisions.iter().any(|d| d.by == ChoiceBy::Planner), "the planner was used");
    assert!(report.commands.len() >= 4);
    assert!(a == b, "same seed, different reports:\n{a}\n{b}");

    let (a, report) = busy_json(Mode::Random, 5);
    let (b, _) = busy_json(Mode::Random, 5);
    assert!(!report.decisions.is_empty());
    assert!(a == b, "same seed, different reports:\n{a}\n{b}");
}

// ------------------------------------------------------ channel platform ----

#[test]
fn the_actor_runs_against_a_robot_thread_over_channels() {
    let domain = TestDomain::new(vec![
        drive_method("drive", Task::Go, &[1, 2]),
        ops_method("on_alarm", Task::Alarm(1), &[50]),
    ])
    .with_default_timeout(30.0);
    let (platform, link) = ChannelPlatform::<TestDomain>::new();
    let robot = std::thread::spawn(move || {
        let mut got = Vec::new();
        for _ in 0..100 {
            let Ok((id, command)) = link.commands.recv() else { break };
            got.push(command);
            if got.len() == 1 {
                let event =
                    Status::Event { event: Task::Alarm(1), observations: vec![Obs::Saw(1)] };
                if link.status.send(event).is_err() {
                    break;
                }
            }
            let ok = command != Drive(1);
            let observations = if ok { vec![] } else { vec![Obs::Blocked(1)] };
            if link.status.send(Status::Done { id, ok, observations }).is_err() {
                break;
            }
        }
        got
    });

    let mut actor = actor_on(&domain, Mode::First, platform);
    actor.submit(Task::Go);
    actor.run_until_idle().expect("the robot answers every command");
    let state = actor.state().clone();
    let report = actor.into_report(); // closes the command queue: the robot stops
    let got = robot.join().expect("robot thread");

    assert_eq!(got, vec![Drive(1), Op(50), Drive(2)]);
    assert_eq!(commands(&report), got);
    assert_eq!(command_oks(&report), vec![Some(false), Some(true), Some(true)]);
    assert!(report.commands.iter().all(|c| !c.timed_out));
    assert_eq!(report.roots.len(), 2);
    assert!(report.roots[1].event);
    assert!(report.roots.iter().all(|r| r.outcome == Some(Ok(()))));
    assert_eq!(state.blocked, vec![1]);
    assert_eq!(state.seen, vec![1]);
    assert!(report.problems.is_empty(), "problems {:?}", report.problems);
}

// --------------------------------------------------------------- faults ----

#[test]
fn a_command_without_deadline_is_waited_for_while_other_roots_time_out_and_go_on() {
    let domain = TestDomain::new(vec![
        ops_method("slow", Task::Job(1), &[11]),
        ops_method("stall", Task::Job(2), &[21]),
        ops_method("backup", Task::Job(2), &[22]),
    ])
    .with_timeout(Op(11), f64::INFINITY)
    .with_timeout(Op(21), 5.0);
    let world = ScriptWorld::new().duration(Op(11), 100.0).never(Op(21));
    let run = run_first(&domain, world, &[Task::Job(1), Task::Job(2)]);
    let r = &run.report;
    assert_eq!(commands(r), vec![Op(11), Op(21), Op(22)]);
    assert_eq!(command_oks(r), vec![Some(true), Some(false), Some(true)]);
    assert!(!r.commands[0].timed_out && r.commands[1].timed_out);
    assert_eq!(r.commands[0].ended, Some(Seconds(100.0)));
    assert_eq!(r.roots[0].outcome, Some(Ok(())));
    assert_eq!(r.roots[1].outcome, Some(Ok(())));
    assert_eq!(r.finished_at(), Seconds(100.0));
    assert!(only_timeouts(r, &["Op(21)"]), "problems {:?}", r.problems);
}

#[test]
fn a_command_without_deadline_that_nothing_can_answer_ends_its_root_with_a_problem() {
    let domain = TestDomain::new(vec![
        ops_method("stall", Task::Go, &[1]),
        ops_method("backup", Task::Go, &[2]),
    ])
    .with_timeout(Op(1), f64::INFINITY);
    let run = run_first(&domain, ScriptWorld::new().never(Op(1)), &[Task::Go]);
    let r = &run.report;
    assert_eq!(commands(r), vec![Op(1)]);
    assert_eq!(command_oks(r), vec![None], "it never answered");
    assert!(matches!(r.roots[0].outcome, Some(Err(_))), "{:?}", r.roots[0].outcome);
    assert_eq!(r.problems, vec![Problem::Stalled { root: 0, command: "Op(1)".into() }]);
}

#[test]
fn over_channels_a_command_without_deadline_is_waited_for() {
    let domain = TestDomain::new(vec![ops_method("one", Task::Go, &[1])])
        .with_default_timeout(f64::INFINITY);
    let (platform, link) = ChannelPlatform::<TestDomain>::new();
    let robot = std::thread::spawn(move || {
        let (id, _) = link.commands.recv().expect("one command");
        std::thread::sleep(std::time::Duration::from_millis(30));
        let _ = link.status.send(Status::Done { id, ok: true, observations: vec![] });
    });
    let report = run_on(&domain, Mode::First, platform, &[Task::Go]);
    robot.join().expect("robot thread");
    assert_eq!(report.roots[0].outcome, Some(Ok(())));
    assert_eq!(command_oks(&report), vec![Some(true)]);
}

fn refusal_domain() -> TestDomain {
    TestDomain::new(vec![
        drive_method("drive", Task::Go, &[1, 2]),
        ops_method("job", Task::Job(1), &[11, 12]),
    ])
}

#[test]
fn a_refused_command_fails_and_retry_takes_the_next_instance_while_other_roots_go_on() {
    for late in [false, true] {
        let mut platform = Faulty::new(ScriptWorld::new());
        if late {
            platform.refuse_late.push(Drive(1));
        } else {
            platform.refuse.push(Drive(1));
        }
        let report = run_on(&refusal_domain(), Mode::First, platform, &[Task::Go, Task::Job(1)]);
        // Refused at dispatch, the root tries its next route at once; refused
        // later, job 1 has dispatched its first command meanwhile.
        let (why, order) = if late {
            ("busy", [Drive(1), Op(11), Drive(2), Op(12)])
        } else {
            ("arm not ready", [Drive(1), Drive(2), Op(11), Op(12)])
        };
        assert_eq!(commands(&report), order, "late {late}");
        let refused: Vec<_> = report.commands.iter().map(|c| c.refused.as_deref()).collect();
        assert_eq!(refused, vec![Some(why), None, None, None]);
        assert!(report.commands[1..].iter().all(|c| c.ok == Some(true)));
        assert_eq!(report.commands[0].ok, Some(false));
        assert_eq!(report.commands[0].ended, Some(Seconds(0.0)));
        assert!(!report.commands[0].timed_out);
        assert_eq!(report.roots[0].outcome, Some(Ok(())));
        assert_eq!(report.roots[1].outcome, Some(Ok(())));
        assert_eq!(routes(&report.roots[0].record.entries), vec![1, 2]);
        assert_eq!(
            report.problems,
            vec![Problem::Refused { root: 0, command: "Drive(1)".into(), why: why.into() }]
        );
    }
}

#[test]
fn a_lost_link_ends_the_run_and_every_root_keeps_what_it_did_and_says_why() {
    let domain = TestDomain::new(vec![
        ops_method("long", Task::Job(1), &[11]),
        ops_method("pair", Task::Job(2), &[21, 22]),
        ops_method("short", Task::Job(3), &[31]),
    ]);
    let world = ScriptWorld::new().duration(Op(11), 5.0).duration(Op(31), 0.5);
    for cut in [Cut::AtDispatch(Op(22)), Cut::AfterEnded(2)] {
        let mut platform = Faulty::new(world.clone());
        platform.cut = cut;
        let mut actor = actor_on(&domain, Mode::First, platform);
        for job in 1..=3 {
            actor.submit(Task::Job(job));
        }
        let err = actor.run_until_idle().err();
        assert!(
            matches!(err, Some(ActorError::Platform(PlatformError::Disconnected(_)))),
            "{cut:?}: {err:?}"
        );
        assert!(actor.queue().submit(Task::Job(3)), "the actor still takes tasks");
        assert!(actor.step().is_err(), "{cut:?}: the link stays down");
        let r = actor.into_report();
        assert_eq!(r.roots.len(), 4);
        assert!(r.roots.iter().all(|root| root.outcome.is_some()), "{cut:?}");
        assert!(matches!(r.roots[3].outcome, Some(Err(_))), "{cut:?}");
        assert_eq!(r.roots[2].outcome, Some(Ok(())), "done before the cut: {cut:?}");
        assert!(matches!(r.roots[0].outcome, Some(Err(_))), "{cut:?}");
        assert!(matches!(r.roots[1].outcome, Some(Err(_))), "{cut:?}");
        let kept: Vec<_> = r.roots[1].record.commands().map(|c| (c.command, c.ok)).collect();
        assert_eq!(kept, vec![(Op(21), true)], "{cut:?}");
        assert_eq!(commands(&r)[..3], [Op(11), Op(21), Op(31)], "{cut:?}");
        assert_eq!(r.commands[0].ok, None, "{cut:?}: it never answered");
        let lost = r.problems.iter().filter(|p| matches!(p, Problem::Disconnected { .. }));
        assert!(lost.count() >= 1, "{cut:?}: {:?}", r.problems);
    }
}

#[test]
fn a_nan_timeout_fails_its_command_at_once_with_a_problem() {
    let domain = TestDomain::new(vec![
        ops_method("odd", Task::Go, &[1]),
        ops_method("backup", Task::Go, &[2]),
    ])
    .with_timeout(Op(1), f64::NAN);
    let run = run_first(&domain, ScriptWorld::new(), &[Task::Go]);
    let r = &run.report;
    assert_eq!(commands(r), vec![Op(1), Op(2)]);
    assert_eq!(command_oks(r), vec![Some(false), Some(true)]);
    assert_eq!(run.world.started, vec![(Op(2), 0.0)], "Op(1) never went to the robot");
    assert_eq!(r.roots[0].outcome, Some(Ok(())));
    assert_eq!(r.problems.len(), 1, "{:?}", r.problems);
    assert!(
        matches!(&r.problems[0], Problem::InvalidTimeout { root: 0, command, .. } if command == "Op(1)"),
        "{:?}",
        r.problems
    );
}

#[test]
fn a_panicking_timeout_fails_its_command_at_once_with_a_problem() {
    let domain = TestDomain::new(vec![
        ops_method("odd", Task::Go, &[1]),
        ops_method("backup", Task::Go, &[2]),
    ])
    .with_panicking_timeout(Op(1));
    let run = run_first(&domain, ScriptWorld::new(), &[Task::Go]);
    let r = &run.report;
    assert_eq!(command_oks(r), vec![Some(false), Some(true)]);
    assert_eq!(run.world.started, vec![(Op(2), 0.0)], "Op(1) never went to the robot");
    assert_eq!(r.roots[0].outcome, Some(Ok(())));
    assert!(r.commands[0].refused.as_deref().is_some_and(|why| why.contains("no timeout for")));
    assert_eq!(
        r.problems,
        vec![Problem::Panic {
            root: 0,
            method: "timeout of Op(1)".into(),
            message: "no timeout for Op(1)".into()
        }]
    );
}

#[test]
fn a_negative_timeout_counts_as_zero() {
    for timeout in [-5.0, f64::NEG_INFINITY] {
        let domain = TestDomain::new(vec![
            ops_method("hasty", Task::Go, &[1]),
            ops_method("backup", Task::Go, &[2]),
        ])
        .with_timeout(Op(1), timeout);
        let run = run_first(&domain, ScriptWorld::new(), &[Task::Go]);
        let r = &run.report;
        assert!(r.commands[0].timed_out, "{timeout}");
        assert_eq!(r.commands[0].ended, Some(Seconds(0.0)));
        assert_eq!(command_oks(r), vec![Some(false), Some(true)]);
        assert_eq!(r.roots[0].outcome, Some(Ok(())));
        assert_eq!(r.finished_at(), Seconds(1.0));
        assert!(only_timeouts(r, &["Op(1)"]), "{:?}", r.problems);
    }
}

/// Whether the run's problems are exactly the timeouts of `commands`, in
/// order: a command that timed out is reported by name (and is nothing
/// worse).
fn only_timeouts(r: &RunReport<TestDomain>, commands: &[&str]) -> bool {
    let timed_out: Vec<&str> = (r.problems.iter())
        .filter_map(|p| match p {
            rae::Problem::TimedOut { command, .. } => Some(command.as_str()),
            _ => None,
        })
        .collect();
    timed_out == commands && r.problems.len() == commands.len()
}
