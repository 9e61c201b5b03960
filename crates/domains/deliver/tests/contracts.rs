//! The replay contract (`opmodel::testkit::check_domain`) on a dozen varied
//! problems, the world against the model (`rae::check_world`), every mode
//! on a sample of problems, and determinism.

mod common;

use domain_deliver::{Deliver, Factory, RunOptions, Task};
use opmodel::testkit::check_domain;
use opmodel::Utility;
use rae::{check_world, WorldCheck, WorldCheckError};
use suite::{Rules, RunSpec};

/// One and two orders, one to five machines and robots, heavy objects,
/// a pallet without a location (manual/problem6), long orders (manual/problem9).
const VARIED: [&str; 12] = [
    "auto/problem11",
    "auto/problem12",
    "auto/problem15",
    "auto/problem19",
    "auto/problem33",
    "auto/problem57",
    "auto/problem100",
    "manual/problem2",
    "manual/problem3",
    "manual/problem6",
    "manual/problem8",
    "manual/problem9",
];

fn roots(d: &Deliver) -> Vec<(Task, domain_deliver::State)> {
    d.roots().into_iter().map(|(_, t)| (t, d.problem().start.clone())).collect()
}

#[test]
fn bodies_keep_the_replay_contract_on_a_dozen_problems() {
    let mut entries = 0;
    for name in VARIED {
        let d = common::domain(name);
        let c = check_domain(&d, &Utility::efficiency(), &roots(&d), 40, 3)
            .unwrap_or_else(|b| panic!("{name}: {b}"));
        assert_eq!(c.runs, 40 * d.roots().len(), "{name}");
        // Every task kind but the pallet's is met in every problem (an order
        // tried directly first); many distinct tasks per problem.
        assert!(c.tasks >= 10, "{name}: {} tasks", c.tasks);
        assert!(c.entries > 40 * 20, "{name}: {} entries", c.entries);
        entries += c.entries;
    }
    assert!(entries > 50_000, "{entries}");
}

#[test]
fn the_world_reports_what_the_model_changes() {
    for name in ["auto/problem11", "auto/problem15", "manual/problem2", "manual/problem9"] {
        let d = common::domain(name);
        let mut world = Factory::new(&d, 5, false);
        let tasks: Vec<Task> = d.roots().into_iter().map(|(_, t)| t).collect();
        let r = match check_world(
            &d,
            &mut world,
            &tasks,
            d.problem().start.clone(),
            &WorldCheck::default(),
        ) {
            Ok(r) => r,
            Err(WorldCheckError::Unreported(r)) => {
                // The check tells outcomes apart by success alone; a try the
                // world ended with a redo (ok, nothing done) is compared with
                // the model's real successes. Only such tries may show a gap.
                for g in &r.gaps {
                    let redone =
                        world.log.iter().any(|(c, st)| format!("{c:?}") == g.command && st.redo);
                    assert!(redone, "{name}: {g:?} is not a redo");
                }
                *r
            }
            Err(e) => panic!("{name}: {e}"),
        };
        assert!(r.commands > 10, "{name}: {r:?}");
        assert!(r.compared * 10 >= r.commands * 9, "{name}: {r:?}");
    }
}

#[test]
fn every_mode_runs_a_sample_of_problems_without_problems() {
    let modes = [rae::Mode::First, rae::Mode::Random, common::plan(10)];
    for name in
        ["auto/problem11", "auto/problem16", "auto/problem41", "manual/problem4", "manual/problem6"]
    {
        let d = common::domain(name);
        for mode in &modes {
            for rules in [Rules::ours(), Rules::reference()] {
                let spec = RunSpec { mode: mode.clone(), seed: 2, rules };
                let report = domain_deliver::run(&d, &RunOptions::from_spec(&spec)).expect("a run");
                assert_eq!(report.roots.len(), d.roots().len(), "{name}");
                assert!(
                    report.roots.iter().all(|r| r.outcome.is_some()),
                    "{name}: a root did not end"
                );
                assert!(
                    report.problems.iter().all(|p| matches!(p, rae::Problem::GaveUp { .. })),
                    "{name} {mode:?}: {:?}",
                    report.problems
                );
                assert!(!report.commands.is_empty());
                if matches!(mode, rae::Mode::Plan(_)) {
                    assert!(!report.decisions.is_empty(), "{name}: the planner was asked");
                }
            }
        }
    }
}

#[test]
fn the_same_seed_gives_the_same_run() {
    for rules in [Rules::ours(), Rules::reference()] {
        for name in ["auto/problem15", "auto/problem18"] {
            let a = common::run(name, common::plan(30), 11, rules.clone());
            let b = common::run(name, common::plan(30), 11, rules.clone());
            let strip = |mut r: suite::RunResult| {
                r.planning_s = 0.0;
                r
            };
            assert_eq!(strip(a), strip(b), "{name}");
        }
    }
    // And the runs' commands, byte for byte.
    let d = common::domain("auto/problem16");
    let spec = RunSpec { mode: rae::Mode::Random, seed: 4, rules: Rules::ours() };
    let json = |r: &rae::RunReport<Deliver>| {
        serde_json::to_string(
            &r.commands.iter().map(|c| (&c.command, c.ok, c.dispatched)).collect::<Vec<_>>(),
        )
        .expect("commands serialise")
    };
    let a = domain_deliver::run(&d, &RunOptions::from_spec(&spec)).expect("a run");
    let b = domain_deliver::run(&d, &RunOptions::from_spec(&spec)).expect("a run");
    assert_eq!(json(&a), json(&b));
    let other = RunSpec { seed: 5, ..spec };
    let c = domain_deliver::run(&d, &RunOptions::from_spec(&other)).expect("a run");
    assert_ne!(json(&a), json(&c), "another seed, another run");
}

#[test]
fn every_converted_problem_runs_first_and_planned_without_engine_problems() {
    for (name, text) in common::all_problems() {
        let d = Deliver::new(
            domain_deliver::Problem::parse(&text, &name).unwrap_or_else(|e| panic!("{e}")),
        );
        for (mode, rules) in
            [(rae::Mode::First, Rules::reference()), (common::plan(10), Rules::ours())]
        {
            let spec = RunSpec { mode, seed: 1, rules };
            let report = domain_deliver::run(&d, &RunOptions::from_spec(&spec)).expect("a run");
            assert!(report.roots.iter().all(|r| r.outcome.is_some()), "{name}: a root did not end");
            assert!(
                report.problems.iter().all(|p| matches!(p, rae::Problem::GaveUp { .. })),
                "{name}: {:?}",
                report.problems
            );
        }
    }
}
