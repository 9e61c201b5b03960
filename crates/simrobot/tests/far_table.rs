//! Planned exploration (issue 11, item 5): with a table so far away that
//! it cannot pay off within the time limit, the robot still collects the
//! near tables. The paper's fixed tour scans the far table first and earns
//! nothing; the planner's choice of which table to scan next, or to end
//! exploring, skips it. Shown on trial 1.1, trial 3.2 mirrored (its
//! navigation fault included) and trial 1.2 turned by 90 degrees, over 10
//! seeds each.

use mobipick::{Command, Exploration, Place, Scenario, TableId};
use simrobot::{run, RunOptions, TrialRun};

mod support;
use support::{mean, mirrored, shipped, turned, with_far_table};

/// The three labs: (name, shipped lab, with the far table planned, with
/// the far table toured), each moved alike.
fn labs() -> Vec<(&'static str, Scenario, Scenario, Scenario)> {
    let lab = |name, file: &str, f: fn(Scenario) -> Scenario| {
        let shipped = Scenario::parse("shipped.toml", &shipped(file)).expect("it loads");
        (
            name,
            f(shipped),
            f(with_far_table(file, Exploration::Planned)),
            f(with_far_table(file, Exploration::Tour)),
        )
    };
    vec![
        lab("1.1", "1.1-box-used.toml", |sc| sc),
        lab("3.2 mirrored", "3.2-navigation-failed.toml", mirrored),
        lab("1.2 turned", "1.2-box-unavailable.toml", turned),
    ]
}

const SEEDS: u64 = 10;

fn go(sc: &Scenario, seed: u64) -> TrialRun {
    run(sc, &RunOptions { seed: Some(seed), ..RunOptions::default() }).expect("a run")
}

/// Whether the robot drove to any pose of table `name`.
fn drove_to(sc: &Scenario, r: &TrialRun, name: &str) -> bool {
    let i = sc.layout.tables.iter().position(|t| t.name == name).expect("the table");
    let tb = TableId(i as u8);
    r.report.commands.iter().any(|c| match c.command {
        Command::Move(_, _, to) => to == Place::Scan(tb) || to.beside() == Some(tb),
        _ => false,
    })
}

#[test]
fn a_far_table_does_not_cost_the_near_ones() {
    for (name, plain, planned, toured) in labs() {
        let plain: Vec<_> = (1..=SEEDS).map(|s| go(&plain, s)).collect();
        let far: Vec<_> = (1..=SEEDS).map(|s| go(&planned, s)).collect();
        let tour: Vec<_> = (1..=SEEDS).map(|s| go(&toured, s)).collect();
        let u = |r: &TrialRun| r.result.utility;
        let objs = |r: &TrialRun| r.result.collected as f64;
        let (u_plain, u_far, u_tour) = (mean(&plain, u), mean(&far, u), mean(&tour, u));
        let visits = far.iter().filter(|r| drove_to(&planned, r, "far_table")).count();
        eprintln!(
            "{name}: mean utility {u_plain:.2} without the far table (tour), {u_far:.2} with it \
             (planned), {u_tour:.2} with it (tour); tools {:.2} / {:.2} / {:.2}; far table \
             visited in {visits} of {SEEDS} planned runs",
            mean(&plain, objs),
            mean(&far, objs),
            mean(&tour, objs),
        );
        // The claim: the near tables are still collected, worth nearly what
        // the lab without the far table earns.
        assert!(u_far >= 0.9 * u_plain, "{name}: {u_far:.2} < 90 % of {u_plain:.2}");
        assert!(
            mean(&far, objs) >= 0.85 * mean(&plain, objs),
            "{name}: the near tables' tools are left behind"
        );
        // What the fixed tour does with it: the claim is the planner's doing.
        assert!(u_tour < 0.2 * u_plain, "{name}: the tour earns {u_tour:.2} with the far table");
        assert!(visits <= 1, "{name}: the far table visited in {visits} runs");
    }
}

#[test]
fn the_paper_methods_explore_by_tour_only() {
    let text =
        shipped("1.1-box-used.toml").replacen("explore = \"tour\"", "explore = \"planned\"", 1);
    let paper = text.replacen("\nname =", "\nmethods = \"paper\"\nname =", 1);
    let err = Scenario::parse("paper.toml", &paper).expect_err("planned needs learning methods");
    assert!(err.to_string().contains("`explore`"), "{err}");
    // Left out, the paper's methods tour and the learning ones plan.
    let text = shipped("1.1-box-used.toml").replacen("explore = \"tour\"", "", 1);
    let learning = Scenario::parse("learning.toml", &text).expect("it loads");
    assert_eq!(learning.explore, Exploration::Planned);
    let paper = text.replacen("\nname =", "\nmethods = \"paper\"\nname =", 1);
    assert_eq!(Scenario::parse("paper.toml", &paper).expect("it loads").explore, Exploration::Tour);
}

#[test]
fn the_changing_lab_file_is_this_lab() {
    // What the README's 200-seed sweeps run is what these tests build.
    let built = with_far_table("1.1-box-used.toml", Exploration::Planned);
    assert_eq!(support::changing_file_as("far-table.toml", &built), built);
}
