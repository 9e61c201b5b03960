//! The reference's measures of a real run: a parcel goes upstairs by a
//! lift that fails in the world, then by the stairs.

use opmodel::{Context, Domain, Method, Outcome, Rng, Sampled, Seconds, Utility};
use rae::{Actor, ActorSettings, CommandId, Mode, Report, SimPlatform, World};
use serde::{Deserialize, Serialize};
use suite::{summarise, Rules};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
enum Task {
    Deliver,
}
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
enum Cmd {
    Lift,
    Stairs,
}
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
struct State {
    upstairs: bool,
}
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct Arrived;

struct Parcel {
    methods: Vec<Method<Parcel>>,
}
impl Domain for Parcel {
    type State = State;
    type Task = Task;
    type Command = Cmd;
    type Params = ();
    type Observation = Arrived;
    fn methods(&self) -> &[Method<Parcel>] {
        &self.methods
    }
    fn model(&self, c: &Cmd, s: &mut State, rng: &mut Rng) -> Sampled {
        match c {
            Cmd::Lift if rng.chance(0.2) => Sampled::failure(5.0),
            Cmd::Lift | Cmd::Stairs => {
                s.upstairs = true;
                Sampled::success(if *c == Cmd::Lift { 10.0 } else { 60.0 })
            }
        }
    }
    fn observe(&self, s: &mut State, _: &Arrived) {
        s.upstairs = true;
    }
}

fn by(cmd: Cmd) -> impl Fn(&mut dyn Context<Parcel>, &Task, &()) -> Outcome + Send + Sync {
    move |cx, _, _| cx.command(cmd.clone())
}

/// The lift is out of order today.
struct House;
impl World<Parcel> for House {
    fn start(&mut self, _: CommandId, c: &Cmd, _: Seconds) -> Option<Seconds> {
        Some(Seconds(if *c == Cmd::Lift { 5.0 } else { 60.0 }))
    }
    fn finish(&mut self, _: CommandId, c: &Cmd, _: Seconds, _: Seconds) -> Report<Parcel> {
        Report { ok: *c == Cmd::Stairs, observations: vec![] }
    }
}

fn run(rules: &Rules, tasks: usize) -> suite::RunResult {
    let parcel = Parcel {
        methods: vec![
            Method::new("by_lift", |_| true, by(Cmd::Lift)),
            Method::new("by_stairs", |_| true, by(Cmd::Stairs)),
        ],
    };
    let mut settings =
        ActorSettings { seed: 1, ..ActorSettings::new(Mode::Plan(upom::Settings::default())) };
    rules.apply(&mut settings);
    let mut actor = Actor::new(
        &parcel,
        Utility::efficiency(),
        settings,
        SimPlatform::new(House),
        State::default(),
    )
    .expect("valid settings");
    for _ in 0..tasks {
        actor.submit(Task::Deliver);
    }
    summarise(actor.run_until_idle().expect("a simulated platform does not fail"))
}

#[test]
fn a_failed_lift_is_one_retry_and_its_time_counts_in_the_efficiency() {
    let r = run(&Rules::ours(), 1);
    assert_eq!((r.roots, r.succeeded, r.retries, r.commands), (1, 1, 1, 2));
    assert!((r.efficiency - 1.0 / 65.0).abs() < 1e-12, "{}", r.efficiency);
    assert_eq!(r.success_ratio(), 1.0);
    assert_eq!(r.retry_ratio(), 1.0);
    assert_eq!(r.acting_s, 65.0);
    assert_eq!(r.decisions, 1);
    assert_eq!(r.rollouts, 100);
}

#[test]
fn the_reference_books_twenty_for_the_failed_lift() {
    let r = run(&Rules::reference(), 1);
    assert!((r.efficiency - 1.0 / 80.0).abs() < 1e-12, "{}", r.efficiency);
}

#[test]
fn two_roots_are_averaged() {
    let r = run(&Rules::ours(), 2);
    assert_eq!((r.roots, r.succeeded, r.retries), (2, 2, 2));
    assert!((r.efficiency - 1.0 / 65.0).abs() < 1e-12, "{}", r.efficiency);
}
