//! A replay divergence in the actor names both bodies: the one that read a
//! value and diverged, and the one that ran before it (whose hidden state
//! most likely changed).

use opmodel::{Context, Domain, Method, Outcome, Rng, Sampled, Seconds, Utility};
use rae::{Actor, ActorSettings, CommandId, Mode, Problem, Report, SimPlatform, World};
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicU8, Ordering};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
enum Task {
    Parent,
    Go,
}

struct Counting {
    methods: Vec<Method<Counting>>,
}

impl Domain for Counting {
    type State = ();
    type Task = Task;
    type Command = u8;
    type Params = ();
    type Observation = ();

    fn methods(&self) -> &[Method<Counting>] {
        &self.methods
    }

    fn model(&self, _: &u8, _: &mut (), _: &mut Rng) -> Sampled {
        Sampled::success(1.0)
    }

    fn observe(&self, _: &mut (), _: &()) {}
}

/// Every command takes a second and succeeds.
struct Always;

impl World<Counting> for Always {
    fn start(&mut self, _: CommandId, _: &u8, _: Seconds) -> Option<Seconds> {
        Some(Seconds(1.0))
    }

    fn finish(&mut self, _: CommandId, _: &u8, _: Seconds, _: Seconds) -> Report<Counting> {
        Report { ok: true, observations: vec![] }
    }
}

/// A counter outside the domain's state: written by `count` each time its
/// body runs, replays included.
static HIDDEN: AtomicU8 = AtomicU8::new(0);

fn count(cx: &mut dyn Context<Counting>, _: &Task, _: &()) -> Outcome {
    HIDDEN.fetch_add(1, Ordering::Relaxed);
    cx.task(Task::Go)
}

/// Reads the counter: the replay after its command asks for another one.
fn read(cx: &mut dyn Context<Counting>, _: &Task, _: &()) -> Outcome {
    cx.command(HIDDEN.load(Ordering::Relaxed))
}

#[test]
fn the_actor_names_the_body_before_the_one_that_diverged() {
    let domain = Counting {
        methods: vec![
            Method::new("count", |t| *t == Task::Parent, count),
            Method::new("read", |t| *t == Task::Go, read),
        ],
    };
    let settings = ActorSettings::new(Mode::First);
    let platform = SimPlatform::new(Always);
    let mut actor = Actor::new(&domain, Utility::success_ratio(), settings, platform, ())
        .expect("valid settings");
    actor.submit(Task::Parent);
    let report = actor.run_until_idle().expect("the simulated platform does not fail");
    let messages: Vec<&str> = report
        .problems
        .iter()
        .filter_map(|p| match p {
            Problem::Divergence { message, .. } => Some(message.as_str()),
            _ => None,
        })
        .collect();
    assert_eq!(messages.len(), 1, "one divergence: {:?}", report.problems);
    let m = messages[0];
    assert!(m.contains("method `read` diverged"), "the body that diverged: {m}");
    assert!(m.contains("the last body that ran before it was `count`"), "and the one before: {m}");
}
