//! Runs in every mode on a sample of problems; the same seed gives the same
//! run; the reference's world rule; a run checked against the reference's.

mod common;

use domain_rescue::{run_problem, Command, DomainSuite, Mt19937};
use rae::Mode;
use suite::{summarise, Rules, RunSpec, Suite};

fn modes() -> Vec<Mode> {
    vec![Mode::First, Mode::Random, Mode::Plan(upom::Settings::default().with_rollouts(10))]
}

const SAMPLE: [&str; 8] = [
    "problem19",
    "problem22",
    "problem43",
    "problem50",
    "problem67",
    "problem72",
    "problem91",
    "problem104",
];

#[test]
fn every_mode_runs_the_sample_to_the_end_without_problems() {
    for name in SAMPLE {
        let (text, origin) = common::text("auto", name);
        for mode in modes() {
            for rules in [Rules::ours(), Rules::reference()] {
                let spec = RunSpec { mode: mode.clone(), seed: 3, rules };
                let p = common::problem("auto", name);
                let report = run_problem(&p, &spec).expect("runs");
                assert_eq!(report.roots.len(), 1);
                assert!(report.roots[0].outcome.is_some(), "{origin}: the root ended");
                // Only the robots' own failures are problems here: no panic,
                // divergence or budget.
                for problem in &report.problems {
                    assert!(
                        matches!(problem, rae::Problem::Failed { .. }),
                        "{origin} {mode:?}: {problem:?}"
                    );
                }
                assert!(report.commands.len() >= 3, "{origin}: it acted");
                let planned = matches!(mode, Mode::Plan(_));
                assert_eq!(
                    report.decisions.iter().any(|d| d.rollouts > 0),
                    planned,
                    "{origin} {mode:?}"
                );
                // The suite's run gives the same figures.
                let mut by_suite = DomainSuite.run(&text, &origin, &spec).expect("runs");
                by_suite.planning_s = 0.0;
                assert_eq!(by_suite, suite::RunResult { planning_s: 0.0, ..summarise(&report) });
            }
        }
    }
}

fn without_wall_clock(mut v: serde_json::Value) -> serde_json::Value {
    if let Some(decisions) = v.get_mut("decisions").and_then(|d| d.as_array_mut()) {
        for d in decisions {
            d["planning_s"] = serde_json::Value::Null;
        }
    }
    v
}

#[test]
fn the_same_seed_gives_the_same_run_and_other_seeds_other_runs() {
    let p = common::problem("auto", "problem50");
    let mut differ = false;
    for mode in modes() {
        let spec = |seed| RunSpec { mode: mode.clone(), seed, rules: Rules::reference() };
        let once = serde_json::to_value(run_problem(&p, &spec(5)).expect("runs")).expect("json");
        let again = serde_json::to_value(run_problem(&p, &spec(5)).expect("runs")).expect("json");
        assert_eq!(without_wall_clock(once.clone()), without_wall_clock(again), "{mode:?}");
        for seed in 6..12 {
            let other =
                serde_json::to_value(run_problem(&p, &spec(seed)).expect("runs")).expect("json");
            differ |= without_wall_clock(other) != without_wall_clock(once.clone());
        }
    }
    assert!(differ, "the seed matters");
}

/// numpy.random.seed(5000); numpy.random.random_sample(3) in the reference's
/// Python 3.7 / numpy gives 0.22904787, 0.36066976, 0.727653; the first
/// draws of eight `Sense`s (every 50th sample) are 0.229, 0.9149, 0.7275,
/// 0.0252, 0.5549, 0.2341, 0.2578, 0.9321.
#[test]
fn the_reseeded_stream_is_numpys() {
    let mut mt = Mt19937::new(5000);
    for want in [0.22904787, 0.36066976, 0.727653] {
        assert!((mt.next_f64() - want).abs() < 1e-8);
    }
    // fly (0.9) after a reseed: the second Sense fails, as numpy's 0.9149.
    let mut mt = Mt19937::new(5000);
    let outcomes: Vec<bool> = (0..8).map(|_| mt.sense(0.9)).collect();
    assert_eq!(outcomes, [true, false, true, true, true, true, true, false]);
}

/// Under the reference's world rule every wheeled move after a successful
/// one succeeds (the reseeded stream's first draw is 0.229 < 0.95), and a
/// drone's altitude change after one follows numpy's seed-5000 stream;
/// without the rule, later moves fail about one time in twenty.
#[test]
fn the_reference_world_rule_makes_every_move_after_a_successful_one_succeed() {
    use domain_rescue::{Altitude, Loc, RescueWorld, Robot};
    use rae::{CommandId, World};
    let p = common::problem("auto", "problem19");
    let w1 = Robot(0);
    for reference in [false, true] {
        let mut failed_after_success = 0;
        for seed in 0..20 {
            let mut world = RescueWorld::new(
                p.map.clone(),
                p.initial.clone(),
                opmodel::Rng::seed(seed),
                reference,
            );
            let mut moved = false;
            for i in 0..40u64 {
                let from = world.truth().loc[0];
                let to = if from == Loc(7, 24) { Loc(3, 9) } else { Loc(7, 24) };
                let c = Command::MoveEuclidean { robot: w1, from, to, dist: from.euclidean(to) };
                let r =
                    world.finish(CommandId(i), &c, opmodel::Seconds(0.0), opmodel::Seconds(0.0));
                failed_after_success += usize::from(moved && !r.ok);
                moved |= r.ok;
            }
        }
        if reference {
            assert_eq!(failed_after_success, 0);
        } else {
            assert!(failed_after_success > 10, "{failed_after_success} of ~800");
        }
    }
    // After one successful move, the drone's altitude changes succeed, fail,
    // succeed as numpy's draws 0.229, 0.9149, 0.7275 against 0.8.
    let mut world = RescueWorld::new(p.map.clone(), p.initial.clone(), opmodel::Rng::seed(1), true);
    let mv = |from: Loc, to: Loc| Command::MoveEuclidean {
        robot: w1,
        from,
        to,
        dist: from.euclidean(to),
    };
    while !world
        .finish(
            CommandId(0),
            &mv(world.truth().loc[0], Loc(3, 9)),
            opmodel::Seconds(0.0),
            opmodel::Seconds(0.0),
        )
        .ok
    {}
    let a1 = Robot(1);
    let mut outcomes = vec![];
    for to in [Altitude::Low, Altitude::High, Altitude::High] {
        outcomes.push(
            world
                .finish(
                    CommandId(1),
                    &Command::ChangeAltitude { robot: a1, to },
                    opmodel::Seconds(0.0),
                    opmodel::Seconds(0.0),
                )
                .ok,
        );
    }
    assert_eq!(outcomes, [true, false, true]);
}

/// The reference, RAE alone on auto/problem19 (run through
/// tools/run_reference.py, 2 of 3 runs), printed efficiency
/// 0.005794420622698628 and 3 retries: changeAltitude, captureImage, fail (Rescue_Method1
/// for the drone), fail (MoveTo_Method4 for w1), moveCurved to the base,
/// replenishSupplies, fail, moveCurved to (22,30), inspectLocation,
/// clearLocation; 4 failures at 20 plus 3 + 2 + 4 + 5 + 5 and the two
/// curved distances. Ours, on a seed whose first move succeeds, the same.
#[test]
fn a_run_books_what_the_reference_booked() {
    let p = common::problem("auto", "problem19");
    let r = summarise(
        &run_problem(&p, &RunSpec { mode: Mode::First, seed: 1, rules: Rules::reference() })
            .expect("runs"),
    );
    assert_eq!(r.success_ratio(), 1.0);
    assert_eq!(r.commands, 10);
    // The reference's retry count: Rescue_Method1, MoveTo_Method4 twice.
    assert_eq!(r.retries, 3);
    assert!((r.efficiency - 0.005794420622698628).abs() < 1e-15, "{}", r.efficiency);
}
