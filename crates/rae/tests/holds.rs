//! A domain's hold on a root ([`Domain::holds_root`]): while the belief says
//! so, the held root dispatches nothing and the other roots go on; once the
//! belief changes it resumes. A hold that no open root lifts never stops
//! the actor: with nothing else left to run, the held root goes on.

use opmodel::{Context, Domain, Method, Outcome, Rng, Sampled, Seconds, Utility};
use rae::{Actor, ActorSettings, CommandId, Mode, Report, RunReport, SimPlatform, World};
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
enum Task {
    /// Ten steps of work, held while the belief is stale.
    Work,
    /// Repair in two steps; after the first (when `lifts`) the belief is
    /// fresh again.
    Repair { lifts: bool },
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
enum Cmd {
    Step,
    Fix,
}

/// The state: whether the belief is stale.
struct Shop {
    methods: Vec<Method<Shop>>,
}

impl Domain for Shop {
    type State = bool;
    type Task = Task;
    type Command = Cmd;
    type Params = ();
    type Observation = bool;

    fn methods(&self) -> &[Method<Shop>] {
        &self.methods
    }

    fn model(&self, _: &Cmd, _: &mut bool, _: &mut Rng) -> Sampled {
        Sampled::success(1.0)
    }

    fn observe(&self, s: &mut bool, stale: &bool) {
        *s = *stale;
    }

    fn holds_root(&self, root: &Task, stale: &bool) -> bool {
        *stale && *root == Task::Work
    }
}

fn work(cx: &mut dyn Context<Shop>, _: &Task, _: &()) -> Outcome {
    for _ in 0..10 {
        cx.command(Cmd::Step)?;
    }
    Ok(())
}

fn repair(cx: &mut dyn Context<Shop>, t: &Task, _: &()) -> Outcome {
    let Task::Repair { lifts } = *t else { unreachable!("refines only Repair") };
    cx.command(Cmd::Fix)?;
    if lifts {
        *cx.state_mut() = false;
    }
    cx.command(Cmd::Fix)
}

fn shop() -> Shop {
    Shop {
        methods: vec![
            Method::new("work", |t| *t == Task::Work, work),
            Method::new("repair", |t| matches!(t, Task::Repair { .. }), repair),
        ],
    }
}

/// Every command takes a second and works; at 2.5 s the belief goes stale
/// and a repair arrives (as a restarted robot's event).
struct Bench {
    lifts: bool,
    told: bool,
}

impl World<Shop> for Bench {
    fn start(&mut self, _: CommandId, _: &Cmd, _: Seconds) -> Option<Seconds> {
        Some(Seconds(1.0))
    }

    fn finish(&mut self, _: CommandId, _: &Cmd, _: Seconds, _: Seconds) -> Report<Shop> {
        Report { ok: true, observations: vec![] }
    }

    fn next_event(&self) -> Option<Seconds> {
        (!self.told).then_some(Seconds(2.5))
    }

    fn take_event(&mut self, _: Seconds) -> Option<(Task, Vec<bool>)> {
        self.told = true;
        Some((Task::Repair { lifts: self.lifts }, vec![true]))
    }
}

fn run(lifts: bool) -> RunReport<Shop> {
    let domain = shop();
    let platform = SimPlatform::new(Bench { lifts, told: false });
    let settings = ActorSettings::new(Mode::First);
    let mut actor =
        Actor::new(&domain, Utility::success_ratio(), settings, platform, false).expect("valid");
    actor.submit(Task::Work);
    actor.run_until_idle().expect("the platform does not fail");
    actor.into_report()
}

/// When each root's commands were dispatched: (work, repair).
fn dispatched(report: &RunReport<Shop>) -> (Vec<f64>, Vec<f64>) {
    let at = |cmd: Cmd| -> Vec<f64> {
        report.commands.iter().filter(|c| c.command == cmd).map(|c| c.dispatched.0).collect()
    };
    (at(Cmd::Step), at(Cmd::Fix))
}

#[test]
fn a_held_root_waits_for_the_root_that_lifts_the_hold() {
    let report = run(true);
    let (work, fix) = dispatched(&report);
    assert_eq!(fix, [2.5, 3.5], "the repair runs at once");
    // Steps at 0, 1, 2; the one in flight at 2.5 ends at 3; the repair's
    // first step lifts the hold at 3.5, and the work goes on from there
    // beside the repair's second step.
    assert_eq!(work, [0.0, 1.0, 2.0, 3.5, 4.5, 5.5, 6.5, 7.5, 8.5, 9.5]);
    assert!(report.roots.iter().all(|r| matches!(r.outcome, Some(Ok(())))), "both succeed");
}

#[test]
fn a_hold_nothing_lifts_ends_with_the_last_other_root() {
    let report = run(false);
    let (work, fix) = dispatched(&report);
    assert_eq!(fix, [2.5, 3.5]);
    // Still stale after the repair, but once it has ended nothing else is
    // open: the work goes on (at 4.5) rather than stall.
    assert_eq!(work, [0.0, 1.0, 2.0, 4.5, 5.5, 6.5, 7.5, 8.5, 9.5, 10.5]);
    assert!(report.roots.iter().all(|r| matches!(r.outcome, Some(Ok(())))), "both succeed");
}
