//! Dead ends (issue 25): whatever the robot holds when the step that was
//! to use it fails, it delivers or puts down, and it never repeats one
//! failing command without end. Each claim of a `scenarios/changing/`
//! file is checked here on its lab, mirrored and turned, over 20 seeds:
//! the planner against RAE alone (the first applicable instance) and the
//! paper's methods, paired by seed.

use mobipick::{Command, Methods, Scenario};
use simrobot::{run, Chooser, RunOptions, TrialRun};

mod support;
use support::{changing_file_as, mirrored, shipped, turned};

/// Once the robot has explored, a person moves the box from table_2 to
/// table_3 (scenarios/changing/box-moved.toml).
const BOX_MOVED: &str = "[[events]]\nkind = \"move\"\nobject = \"klt_box\"\n\
    table = \"table_3\"\nx = 0.0\ny = 0.3\nafter_perceived = \"table_3\"\n";

/// A shipped trial with extra TOML (events) appended.
fn with(file: &str, extra: &str) -> Scenario {
    Scenario::parse("variant.toml", &format!("{}\n{extra}", shipped(file))).expect("valid variant")
}

/// The lab, mirrored and turned.
fn variants(file: &str, extra: &str) -> Vec<(&'static str, Scenario)> {
    vec![
        ("lab", with(file, extra)),
        ("mirrored", mirrored(with(file, extra))),
        ("turned", turned(with(file, extra))),
    ]
}

const SEEDS: u64 = 20;

fn go(sc: &Scenario, seed: u64, chooser: Chooser) -> TrialRun {
    run(sc, &RunOptions { seed: Some(seed), chooser, ..RunOptions::default() }).expect("a run")
}

/// A command's kind and what it is aimed at (a place, an object, a table),
/// as text: failures are counted per pair.
fn kind_and_target(c: &Command) -> (std::mem::Discriminant<Command>, String) {
    let at = match *c {
        Command::Move(_, _, to) => format!("{to:?}"),
        Command::ReadCurrentPose(_, o, ..) | Command::Grasp(_, o, _) => format!("{o:?}"),
        Command::PerceiveTable(_, tb, ..) | Command::Place(_, _, tb) => format!("{tb:?}"),
        Command::StoreObject(_, _, _, b) => format!("{b:?}"),
        Command::MoveArmToPose(..) | Command::SetArmJoints(..) | Command::Wait(..) => String::new(),
    };
    (std::mem::discriminant(c), at)
}

/// The longest run of failures, without a success between them, of one
/// kind of command to one target.
fn longest_failing_streak(r: &TrialRun) -> usize {
    let mut streaks = std::collections::HashMap::new();
    let mut longest = 0;
    for c in &r.report.commands {
        let n = streaks.entry(kind_and_target(&c.command)).or_insert(0usize);
        *n = if c.ok == Some(false) { *n + 1 } else { 0 };
        longest = longest.max(*n);
    }
    longest
}

/// The longest time, s, from a failed store (the step that could not use
/// what the gripper held) to the next successful place or store; the end
/// of the run when none came.
fn longest_held_after_failed_store(r: &TrialRun) -> f64 {
    let cs = &r.report.commands;
    let end = |i: usize| cs[i].ended.map_or(f64::INFINITY, |t| t.0);
    let mut longest: f64 = 0.0;
    for (i, c) in cs.iter().enumerate() {
        if !matches!(c.command, Command::StoreObject(..)) || c.ok != Some(false) {
            continue;
        }
        let settled = cs[i + 1..].iter().position(|d| {
            d.ok == Some(true) && matches!(d.command, Command::Place(..) | Command::StoreObject(..))
        });
        let until = settled.map_or(r.result.acting_s, |j| end(i + 1 + j));
        longest = longest.max(until - end(i));
    }
    longest
}

/// The tools on the target table at the end that arrived there within the
/// utility's time limit (`eta`): those that earn something.
fn tools_in_time(sc: &Scenario, r: &TrialRun) -> f64 {
    let w = &r.world;
    let arrived = |o| w.deliveries.iter().rev().find(|d| d.1 == o).map(|d| d.0 .0);
    let in_time = |o| arrived(o).is_some_and(|t| t <= sc.decay.eta.0);
    w.collected().into_iter().filter(|&o| in_time(o)).count() as f64
}

/// The paired mean difference of `f` between two runs per seed.
fn paired(a: &[TrialRun], b: &[TrialRun], f: impl Fn(&TrialRun) -> f64) -> f64 {
    a.iter().zip(b).map(|(x, y)| f(x) - f(y)).sum::<f64>() / a.len() as f64
}

fn mean(runs: &[TrialRun], f: impl Fn(&TrialRun) -> f64) -> f64 {
    support::mean(runs, f)
}

#[test]
fn the_changing_lab_file_is_this_lab() {
    let built = with("1.1-box-used.toml", BOX_MOVED);
    assert_eq!(changing_file_as("box-moved.toml", &built), built);
}

#[test]
fn a_box_moved_away_costs_no_more_than_going_without_it() {
    let mut failed = Vec::new();
    for (name, sc) in variants("1.1-box-used.toml", BOX_MOVED) {
        let mut paper_sc = sc.clone();
        paper_sc.methods = Methods::Paper;
        let plan: Vec<_> = (1..=SEEDS).map(|s| go(&sc, s, Chooser::Planner)).collect();
        let first: Vec<_> = (1..=SEEDS).map(|s| go(&sc, s, Chooser::First)).collect();
        let paper: Vec<_> = (1..=SEEDS).map(|s| go(&paper_sc, s, Chooser::Planner)).collect();
        for r in &plan {
            let moved = r.world.log.iter().any(|h| h.what.contains("moved klt_box"));
            assert!(moved, "{name} seed {}: the move happened", r.result.seed);
        }
        let u = |r: &TrialRun| r.result.utility;
        let tools = |r: &TrialRun| r.result.collected as f64;
        let timely = |r: &TrialRun| tools_in_time(&sc, r);
        let streak = plan.iter().chain(&first).map(longest_failing_streak).max().unwrap_or(0);
        let held = plan.iter().chain(&first).map(longest_held_after_failed_store);
        let held = held.fold(0.0, f64::max);
        eprintln!(
            "box-moved {name}: utility {:.2} planner, {:.2} RAE alone, {:.2} paper's methods \
             (paired planner - RAE alone {:.2}, - paper {:.2}); tools {:.2} / {:.2} / {:.2}; \
             in time {:.2} / {:.2} (paired {:.2}); longest failing streak {streak}; held at \
             most {held:.1} s after a failed store",
            mean(&plan, u),
            mean(&first, u),
            mean(&paper, u),
            paired(&plan, &first, u),
            paired(&plan, &paper, u),
            mean(&plan, tools),
            mean(&first, tools),
            mean(&paper, tools),
            mean(&plan, timely),
            mean(&first, timely),
            paired(&plan, &first, timely),
        );
        for (p, f) in plan.iter().zip(&first).filter(|(p, f)| tools(p) < tools(f)) {
            eprintln!(
                "  seed {}: the planner delivered {} tools ({:.2}, {:.0} s), RAE alone {} \
                 ({:.2}, {:.0} s)",
                p.result.seed,
                p.result.collected,
                p.result.utility,
                p.result.acting_s,
                f.result.collected,
                f.result.utility,
                f.result.acting_s
            );
        }
        let checks = [
            (paired(&plan, &first, u) >= 0.0, "the planner earns less than RAE alone"),
            // Counted when they earn: after the time limit every choice is
            // worth nothing and the planner takes the first, stopping.
            (paired(&plan, &first, timely) >= 0.0, "it delivers fewer tools in time"),
            (paired(&plan, &paper, u) >= 0.0, "it earns less than the paper's methods"),
            (streak <= 10, "more than 10 failed commands of one kind to one target"),
            (held <= 120.0, "an object held more than 120 s after its store failed"),
        ];
        failed.extend(checks.iter().filter(|c| !c.0).map(|c| format!("{name}: {}", c.1)));
    }
    assert!(failed.is_empty(), "{}", failed.join("; "));
}
