//! Issue 24's "a pause followed by a second goal killed the first root":
//! an operator pauses while the planner thinks beside the loop for root A;
//! root B's command ends during the pause and changes the belief A's body
//! reads past its decision; on resume A went on from the new belief live
//! but from the old one on replay, and diverged from its own record. The
//! sequence, on the simulated platform and on the wall clock.

use opmodel::{Context, Domain, Method, Outcome, Rng, Sampled, Seconds, Utility};
use rae::{
    Actor, ActorSettings, ChannelPlatform, CommandId, Mode, Platform, PlatformError, Problem,
    Report, RunReport, SimPlatform, Status, TaskQueue, World,
};
use serde::{Deserialize, Serialize};
use std::time::Duration;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
enum Task {
    /// Root A: look, then get the object.
    Fetch,
    /// Get the object (a decision between two ways).
    Get,
    /// Root B: scan the room (which finds the object).
    Scan,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
enum Cmd {
    Look,
    Scan,
    Drive,
    Perceive,
}

#[derive(Clone, Debug, Default, Serialize, Deserialize)]
struct State {
    seen: bool,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
struct Seen;

struct Room {
    methods: Vec<Method<Room>>,
}

impl Domain for Room {
    type State = State;
    type Task = Task;
    type Command = Cmd;
    type Params = ();
    type Observation = Seen;

    fn methods(&self) -> &[Method<Room>] {
        &self.methods
    }

    fn model(&self, _: &Cmd, _: &mut State, _: &mut Rng) -> Sampled {
        Sampled::success(1.0)
    }

    fn observe(&self, s: &mut State, _: &Seen) {
        s.seen = true;
    }
}

/// Both ways read the belief past the decision: a seen object is driven
/// to, an unseen one perceived first.
fn get(cx: &mut dyn Context<Room>, _: &Task, _: &()) -> Outcome {
    if cx.state().seen {
        cx.command(Cmd::Drive)
    } else {
        cx.command(Cmd::Perceive)
    }
}

fn look_then_get(cx: &mut dyn Context<Room>, _: &Task, _: &()) -> Outcome {
    cx.command(Cmd::Look)?;
    cx.task(Task::Get)
}

fn room() -> Room {
    let is = |t: Task| move |x: &Task| *x == t;
    Room {
        methods: vec![
            Method::new("look_then_get", is(Task::Fetch), look_then_get),
            Method::new("by_drive", is(Task::Get), get),
            Method::new("by_arm", is(Task::Get), get),
            Method::new("scan", is(Task::Scan), |cx, _, _| cx.command(Cmd::Scan)),
        ],
    }
}

/// How long each command takes, s; a scan sees the object.
fn takes(c: &Cmd) -> f64 {
    match c {
        Cmd::Look => 1.0,
        Cmd::Scan => 1.5,
        Cmd::Drive | Cmd::Perceive => 1.0,
    }
}

struct Lab;

impl World<Room> for Lab {
    fn start(&mut self, _: CommandId, c: &Cmd, _: Seconds) -> Option<Seconds> {
        Some(Seconds(takes(c)))
    }

    fn finish(&mut self, _: CommandId, c: &Cmd, _: Seconds, _: Seconds) -> Report<Room> {
        let observations = if *c == Cmd::Scan { vec![Seen] } else { vec![] };
        Report { ok: true, observations }
    }
}

/// An operator who pauses the actor while its planner thinks (the first
/// time the actor polls the platform, which it does only then).
struct PausedWhilePlanning<P> {
    inner: P,
    operator: Option<TaskQueue<Room>>,
}

impl<P: Platform<Room>> Platform<Room> for PausedWhilePlanning<P> {
    fn now(&self) -> Seconds {
        self.inner.now()
    }

    fn dispatch(&mut self, id: CommandId, command: &Cmd) -> Result<(), PlatformError> {
        self.inner.dispatch(id, command)
    }

    fn wait(&mut self, until: Seconds) -> Result<Option<Status<Room>>, PlatformError> {
        if until.0 <= self.inner.now().0 {
            if let Some(q) = self.operator.take() {
                q.set_paused(true);
            }
        }
        self.inner.wait(until)
    }
}

fn settings() -> ActorSettings {
    let planner = upom::Settings::default().with_rollouts(50);
    ActorSettings { seed: 3, plan_beside: true, ..ActorSettings::new(Mode::Plan(planner)) }
}

/// Root A first (its look ends at 1 s and it decides), root B beside it
/// (its scan ends at 1.5 s, during the pause); resume once B has ended.
fn pause_second_root_resume<P: Platform<Room>>(platform: P) -> RunReport<Room> {
    let domain = room();
    let platform = PausedWhilePlanning { inner: platform, operator: None };
    let mut actor =
        Actor::new(&domain, Utility::success_ratio(), settings(), platform, State::default())
            .expect("valid settings");
    let a = actor.submit(Task::Fetch);
    let b = actor.submit(Task::Scan);
    // The operator acts once A's look has ended, i.e. at A's decision.
    for _ in 0..10_000 {
        if actor.report().commands.first().is_some_and(|c| c.ok.is_some()) {
            break;
        }
        actor.step_until(actor.platform().now() + Seconds(0.05)).expect("no platform failure");
    }
    assert!(!actor.root_ended(a), "A is still open at its look's end");
    actor.platform_mut().operator = Some(actor.queue());
    let scanned = |r: &RunReport<Room>| {
        r.commands.iter().any(|c| c.root == b && c.command == Cmd::Scan && c.ok.is_some())
    };
    for _ in 0..10_000 {
        if actor.paused() && scanned(actor.report()) {
            break;
        }
        actor.step_until(actor.platform().now() + Seconds(0.05)).expect("no platform failure");
    }
    assert!(actor.paused(), "the operator's pause was served while the planner thought");
    assert!(scanned(actor.report()), "B's scan ended during the pause");
    assert!(actor.state().seen, "and its observation was adopted");
    actor.set_paused(false);
    for _ in 0..10_000 {
        if actor.root_ended(a) && actor.root_ended(b) {
            break;
        }
        actor.step_until(actor.platform().now() + Seconds(0.05)).expect("no platform failure");
    }
    actor.into_report()
}

fn check(report: &RunReport<Room>) {
    let diverged: Vec<_> =
        report.problems.iter().filter(|p| matches!(p, Problem::Divergence { .. })).collect();
    assert!(diverged.is_empty(), "A diverged from its record: {diverged:?}");
    assert_eq!(report.roots[0].outcome, Some(Ok(())), "A succeeded: {:?}", report.problems);
    let a: Vec<&Cmd> = report.commands.iter().filter(|c| c.root == 0).map(|c| &c.command).collect();
    assert_eq!(a, [&Cmd::Look, &Cmd::Drive], "A drives to the object B's scan saw");
}

#[test]
fn a_pause_during_a_decision_with_a_second_root_does_not_diverge_in_simulation() {
    check(&pause_second_root_resume(SimPlatform::new(Lab)));
}

#[test]
fn a_pause_during_a_decision_with_a_second_root_does_not_diverge_on_the_wall_clock() {
    let (platform, link) = ChannelPlatform::<Room>::new();
    // The robot: each command ends after a hundredth of its simulated time.
    let robot = std::thread::spawn(move || {
        while let Ok((id, c)) = link.commands.recv_timeout(Duration::from_secs(30)) {
            let status = link.status.clone();
            std::thread::spawn(move || {
                std::thread::sleep(Duration::from_secs_f64(takes(&c) / 100.0));
                let observations = if c == Cmd::Scan { vec![Seen] } else { vec![] };
                let _ = status.send(Status::Done { id, ok: true, observations });
            });
        }
    });
    let report = pause_second_root_resume(platform);
    check(&report);
    drop(robot);
}
