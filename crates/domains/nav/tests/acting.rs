//! The domain under the test kit, the world check, the actor in every
//! mode, determinism, and UPOM at 100 rollouts against the first-instance
//! actor.

mod common;

use std::sync::Arc;

use domain_nav::{run_problem, Nav, NavWorld, Problem};
use opmodel::{testkit::check_domain, Utility};
use rae::Mode;
use suite::{Rules, RunSpec};

/// A dozen varied problems: one and two roots, fetch / moveTo / collision
/// roots, spring and ordinary doors, two and three robots, each set.
const VARIED: [(&str, &str); 12] = [
    ("auto", "problem1000"),
    ("auto", "problem1005"),
    ("auto", "problem1010"),
    ("auto", "problem1050"),
    ("auto", "problem1100"),
    ("auto", "problem11"),
    ("auto", "problem58"),
    ("auto", "problem96"),
    ("manual", "problem1"),
    ("manual", "problem3"),
    ("training", "problem2000"),
    ("training", "problem2100"),
];

fn varied() -> Vec<Problem> {
    VARIED.iter().map(|(set, name)| common::problem(set, name)).collect()
}

#[test]
fn the_test_kit_finds_no_contract_break_on_a_dozen_problems() {
    for p in varied() {
        let domain = Nav::new(p.map.clone());
        let roots: Vec<_> = p.tasks.iter().map(|a| (a.task.clone(), p.state.clone())).collect();
        let c = check_domain(&domain, &Utility::efficiency(), &roots, 60, 7)
            .unwrap_or_else(|b| panic!("{}: {b}", p.name));
        assert_eq!(c.runs, 60 * roots.len(), "{}", p.name);
        assert!(c.entries > 500 * roots.len(), "{}: only {} entries", p.name, c.entries);
        assert!(c.tasks >= 4, "{}: only {} distinct tasks", p.name, c.tasks);
    }
}

#[test]
fn the_world_reports_every_effect_the_model_has() {
    for p in varied() {
        let domain = Nav::new(p.map.clone());
        let mut world = NavWorld::new(Arc::new(p.map.clone()), p.state.clone(), 3, &p.source);
        let roots: Vec<_> = p.tasks.iter().map(|a| a.task.clone()).collect();
        let r = rae::check_world(&domain, &mut world, &roots, p.state.clone(), &Default::default())
            .unwrap_or_else(|e| panic!("{}: {e}", p.name));
        assert!(r.commands > 0 && r.gaps.is_empty(), "{}: {r:?}", p.name);
        // The world judges passDoor by the true kind, the model by the
        // belief: a pass the model says may fail can succeed, no more.
        assert!(r.compared * 10 >= r.commands * 8, "{}: {r:?}", p.name);
    }
}

fn sample() -> Vec<Problem> {
    let mut v: Vec<Problem> = common::files("auto")
        .iter()
        .step_by(23)
        .map(|f| {
            let text = std::fs::read_to_string(f).expect("readable");
            Problem::parse(&text, &f.display().to_string()).expect("valid")
        })
        .collect();
    v.push(common::problem("manual", "problem6"));
    v
}

#[test]
fn every_mode_runs_a_sample_of_problems_without_problems() {
    let modes = [
        ("first", Mode::First),
        ("random", Mode::Random),
        ("plan", Mode::Plan(upom::Settings::default().with_rollouts(10))),
    ];
    for p in sample() {
        for (what, mode) in &modes {
            for rules in [Rules::ours(), Rules::reference()] {
                let spec = RunSpec { mode: mode.clone(), seed: 5, rules };
                let (report, world) = run_problem(&p, &spec).unwrap_or_else(|e| panic!("{e}"));
                assert!(report.problems.is_empty(), "{} {what}: {:?}", p.name, report.problems);
                assert_eq!(report.roots.len(), p.tasks.len(), "{} {what}", p.name);
                assert!(report.roots.iter().all(|r| r.outcome.is_some()), "{} {what}", p.name);
                assert_eq!(world.log.len(), report.commands.len(), "{} {what}", p.name);
            }
        }
    }
}

#[test]
fn the_same_seed_gives_the_same_run() {
    let p = common::problem("auto", "problem1000");
    let spec = RunSpec {
        mode: Mode::Plan(upom::Settings::default().with_rollouts(30)),
        seed: 11,
        rules: Rules::reference(),
    };
    let (a, wa) = run_problem(&p, &spec).expect("runs");
    let (b, wb) = run_problem(&p, &spec).expect("runs");
    assert_eq!(wa.log, wb.log);
    let (ra, rb) = (suite::summarise(&a), suite::summarise(&b));
    assert_eq!(
        (ra.succeeded, ra.efficiency, ra.retries, ra.commands, ra.rollouts),
        (rb.succeeded, rb.efficiency, rb.retries, rb.commands, rb.rollouts)
    );
    let records = |r: &rae::RunReport<Nav>| {
        r.roots.iter().map(|x| format!("{:?}", x.record)).collect::<Vec<_>>()
    };
    assert_eq!(records(&a), records(&b));
    // Another seed, another world.
    let (_, wc) = run_problem(&p, &RunSpec { seed: 12, ..spec }).expect("runs");
    assert_ne!(wa.log, wc.log);
}
