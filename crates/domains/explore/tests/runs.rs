//! Runs in every mode on a sample of problems, under ours and the
//! reference's rules; determinism; the rules' effects on a run.

mod common;

use domain_explore::{measures, run_problem, Command, Explore, Problem};
use rae::{Mode, Problem as Trouble, RunReport};
use suite::{Rules, RunSpec};

const SAMPLE: [(&str, &str); 8] = [
    ("auto", "problem2"),
    ("auto", "problem36"),
    ("auto", "problem110"),
    ("auto", "problem172"),
    ("training", "problem221"),
    ("manual", "problem11"),
    ("manual", "problem23"),
    ("manual", "problem25"),
];

fn modes() -> Vec<(&'static str, Mode)> {
    vec![
        ("first", Mode::First),
        ("random", Mode::Random),
        ("plan10", Mode::Plan(upom::Settings::default().with_rollouts(10))),
    ]
}

fn spec(mode: Mode, seed: u64, rules: Rules) -> RunSpec {
    RunSpec { mode, seed, rules }
}

fn run(p: &Problem, s: &RunSpec) -> RunReport<Explore> {
    run_problem(p, s).unwrap_or_else(|e| panic!("{}: {e}", p.name))
}

#[test]
fn every_mode_runs_every_sampled_problem_to_its_end_without_engine_problems() {
    for (set, name) in SAMPLE {
        let p = common::problem(set, name);
        for (label, mode) in modes() {
            for rules in [Rules::ours(), Rules::reference()] {
                for seed in 0..2 {
                    let r = run(&p, &spec(mode.clone(), seed, rules.clone()));
                    let at = format!(
                        "{set}/{name} {label} seed {seed} reference {}",
                        rules.reference_world
                    );
                    assert_eq!(r.roots.len(), p.tasks.len() + p.events.len(), "{at}");
                    assert!(
                        r.roots.iter().all(|x| x.outcome.is_some()),
                        "{at}: a root did not end"
                    );
                    let bad = r.problems.iter().find(|x| {
                        matches!(
                            x,
                            Trouble::Panic { .. }
                                | Trouble::Divergence { .. }
                                | Trouble::StepBudget { .. }
                                | Trouble::Planner { .. }
                        )
                    });
                    assert!(bad.is_none(), "{at}: {bad:?}");
                    if matches!(mode, Mode::Plan(_)) && !r.decisions.is_empty() {
                        assert!(r.decisions.iter().all(|d| d.rollouts == 10), "{at}");
                    }
                    let m = measures(r);
                    assert_eq!(m.roots, p.tasks.len(), "{at}: the sightings are not counted");
                    assert!((0.0..=1.0).contains(&m.efficiency), "{at}");
                }
            }
        }
    }
}

/// What a run did, to compare runs: every command with its outcome and
/// times, every root's end and recorded costs, every decision's candidates
/// (the planner's wall-clock times left out).
fn fingerprint(r: &RunReport<Explore>) -> Vec<String> {
    let mut out = Vec::new();
    for c in &r.commands {
        out.push(format!("{} {:?} {:?} {} {:?}", c.root, c.command, c.ok, c.dispatched.0, c.ended));
    }
    for x in &r.roots {
        let costs: Vec<(f64, bool)> = x.record.commands().map(|c| (c.cost.0, c.ok)).collect();
        out.push(format!("{} {:?} {:?} {} {costs:?}", x.started.0, x.ended, x.outcome, x.utility));
    }
    for d in &r.decisions {
        out.push(format!(
            "{} {:?} {:?} {} {:?} {}",
            d.root, d.task, d.candidates, d.chosen, d.by, d.rollouts
        ));
    }
    out
}

#[test]
fn the_same_seed_gives_the_same_run_and_other_seeds_other_worlds() {
    let p = common::problem("auto", "problem172");
    for (_, mode) in modes() {
        let s = spec(mode.clone(), 5, Rules::reference());
        assert_eq!(fingerprint(&run(&p, &s)), fingerprint(&run(&p, &s)));
    }
    let runs: std::collections::BTreeSet<String> = (0..8)
        .map(|seed| {
            format!(
                "{:?}",
                run(&p, &spec(Mode::First, seed, Rules::ours()))
                    .commands
                    .iter()
                    .map(|c| c.ok)
                    .collect::<Vec<_>>()
            )
        })
        .collect();
    assert!(runs.len() > 1, "the world's outcomes depend on the seed");
}

#[test]
fn the_references_rules_book_20_per_failure_and_pace_the_world_by_rounds() {
    let p = common::problem("auto", "problem110");
    let ours = run(&p, &spec(Mode::First, 1, Rules::ours()));
    let theirs = run(&p, &spec(Mode::First, 1, Rules::reference()));
    let fails = |r: &RunReport<Explore>| {
        r.roots
            .iter()
            .flat_map(|x| x.record.commands())
            .filter(|c| c.command == Command::Fail)
            .map(|c| c.cost.0)
            .collect::<Vec<_>>()
    };
    let (a, b) = (fails(&ours), fails(&theirs));
    assert!(!a.is_empty() && !b.is_empty());
    assert!(a.iter().all(|c| *c == 0.0), "fail() takes no time: {a:?}");
    assert!(b.iter().all(|c| *c == 20.0), "the reference books 20: {b:?}");
    // A success costs its COUNTER entry under both; the reference's world
    // takes one round (1 s) per command.
    for c in theirs.roots.iter().flat_map(|x| x.record.commands()).filter(|c| c.ok) {
        assert_eq!(c.cost.0, domain_explore::duration(&p.terrain, &c.command));
    }
    for c in &theirs.commands {
        assert_eq!(c.ended.map(|e| e.0 - c.dispatched.0), Some(1.0), "{:?}", c.command);
    }
    let moves: Vec<f64> = ours
        .commands
        .iter()
        .filter(|c| matches!(c.command, Command::Move { .. }) && c.ok == Some(true))
        .map(|c| c.ended.expect("ended").0 - c.dispatched.0)
        .collect();
    assert!(!moves.is_empty() && moves.iter().all(|d| *d == 10.0), "{moves:?}");
}

#[test]
fn tasks_arrive_at_their_times() {
    let p = common::problem("auto", "problem100");
    let r = run(&p, &spec(Mode::First, 0, Rules::ours()));
    let started: Vec<f64> = r.roots.iter().map(|x| x.started.0).collect();
    assert_eq!(started, [8.0, 10.0]);
}
