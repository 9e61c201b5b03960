//! A collection and an emergency for the same robot two ticks apart: with
//! shared roots the collection's planner calls see the emergency (arriving,
//! or open) and their rollouts run it too; off, they plan the collection alone.

mod common;

use domain_fetch::{actor_settings, Fetch, FetchWorld};
use opmodel::{Seconds, Utility};
use rae::{Actor, Mode, RunReport, SimPlatform};
use suite::{Rules, RunSpec};
use upom::{Doing, SharedRoots};

/// problem25 (a fetch at 3, an emergency at 5) at `rollouts`, decision inputs kept.
fn run(shared: SharedRoots, rollouts: u32, seed: u64) -> RunReport<Fetch> {
    let p = common::problem("auto/problem25");
    let mode = Mode::Plan(upom::Settings::default().with_rollouts(rollouts));
    let spec = RunSpec { mode, seed, rules: Rules { shared_roots: shared, ..Rules::ours() } };
    let settings = rae::ActorSettings { keep_decision_inputs: true, ..actor_settings(&spec) };
    let domain = Fetch::new(p.clone());
    let world = FetchWorld::new(p.clone(), domain.clock, seed);
    let mut actor = Actor::new(
        &domain,
        Utility::efficiency(),
        settings,
        SimPlatform::new(world),
        p.initial.clone(),
    )
    .expect("valid settings");
    for a in &p.tasks {
        actor.submit_at(a.task.clone(), Seconds(a.at)).expect("a task");
    }
    actor.run_until_idle().expect("the simulated platform does not fail");
    actor.into_report()
}

#[test]
fn the_collections_first_call_sees_the_emergency_arriving_and_its_rollouts_run_it() {
    let report = run(SharedRoots::Scheduled, 50, 1);
    let first = report.decisions.first().expect("the collection plans");
    let input = first.input.as_ref().expect("inputs are kept");
    assert_eq!(input.others.len(), 1, "{:?}", input.others);
    let Doing::Arriving { left } = input.others[0].doing else {
        panic!("the emergency has not arrived at 3: {:?}", input.others[0])
    };
    assert!((left.0 - 2.0).abs() < 1e-9, "it arrives two ticks later: {left:?}");
    // The same call with and without the other root: the emergency's
    // rollouts move the robot, and the candidates' values change.
    let p = common::problem("auto/problem25");
    let domain = Fetch::new(p);
    let u = Utility::efficiency();
    let settings = |shared_roots| upom::Settings {
        shared_roots,
        seed: 9,
        ..upom::Settings::default().with_rollouts(200)
    };
    let on = upom::plan(&domain, &u, input, &settings(SharedRoots::Scheduled)).expect("plans");
    let off = upom::plan(&domain, &u, input, &settings(SharedRoots::Off)).expect("plans");
    let qs = |a: &upom::Answer<Fetch>| a.candidates.iter().map(|c| c.q).collect::<Vec<_>>();
    assert_ne!(qs(&on), qs(&off));
    // Open roots only: the first call is alone (nothing else has started).
    let open = run(SharedRoots::Open, 50, 1);
    let input = open.decisions[0].input.as_ref().expect("inputs are kept");
    assert!(input.others.is_empty());
}

#[test]
fn off_the_decisions_carry_no_other_roots_and_every_root_ends() {
    for seed in 0..3 {
        for shared in [SharedRoots::Off, SharedRoots::Open, SharedRoots::Scheduled] {
            let report = run(shared, 20, seed);
            assert!(report.roots.iter().all(|r| r.outcome.is_some()), "{shared:?} {seed}");
            if shared == SharedRoots::Off {
                assert!(report
                    .decisions
                    .iter()
                    .all(|d| d.input.as_ref().is_some_and(|i| i.others.is_empty())));
            }
        }
    }
}
