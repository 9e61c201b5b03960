//! Trial 1.1 with a large camera view set, 361 pan values times 3 lift
//! values (1,083 views): a run ends and collects objects, planning with a
//! modest rollout count and with the first-instance baseline, whose Retry
//! walks through hundreds of views of one perception (each attempt replays
//! the record, so bookkeeping that is not linear in the candidates shows
//! here first), both with the paper's methods, which offer every view to
//! each perception; and with the learning methods, which offer the views
//! that can show the object (133 of them at most on this run). What such a
//! run costs is measured by `rae bench`
//! (`simrobot::bench::Figures::large_views_run_s`), not here.

use mobipick::{Scenario, Task};
use simrobot::{Chooser, RunOptions, TrialRun};

fn scenario() -> Scenario {
    let sc = simrobot::bench::large_view_scenario(&base());
    assert_eq!(sc.perception.pan_set.len() * sc.perception.lift_set.len(), 1083);
    sc
}

fn base() -> Scenario {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/1.1-box-used.toml");
    Scenario::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn run(sc: &Scenario, chooser: Chooser, rollouts: u32) -> TrialRun {
    let opts = RunOptions { chooser, rollouts: Some(rollouts), ..RunOptions::default() };
    simrobot::run(sc, &opts).unwrap_or_else(|e| panic!("{chooser:?}: {e}"))
}

fn check_ended_and_collected(run: &TrialRun, sc: &Scenario) {
    assert!(run.report.roots.iter().all(|r| r.outcome.is_some()), "every root task ended");
    assert!(run.result.collected >= 1, "collected {}", run.result.collected);
    let p = &sc.perception;
    for &(pan, lift) in &run.result.views {
        assert!(p.pan_set.contains(&pan) && p.lift_set.contains(&lift), "view ({pan}, {lift})");
    }
}

#[test]
fn the_planner_run_ends_and_collects() {
    let sc = scenario();
    let run = run(&sc, Chooser::Planner, 100);
    check_ended_and_collected(&run, &sc);
    let widest = run.report.decisions.iter().map(|d| d.candidates.len()).max().unwrap_or(0);
    assert!(widest > 1000, "a perception chose among all views: {widest} candidates");
}

#[test]
fn the_baseline_walks_hundreds_of_views_by_retry_and_collects() {
    let sc = scenario();
    let run = run(&sc, Chooser::First, 100);
    check_ended_and_collected(&run, &sc);
    let perceptions =
        run.report.decisions.iter().filter(|d| matches!(d.task, Task::Perceive(..))).count();
    assert!(perceptions > 300, "only {perceptions} perception decisions");
}

#[test]
fn the_learning_methods_offer_the_views_that_can_show_the_object() {
    let mut sc = scenario();
    sc.methods = mobipick::Methods::Learning;
    let run = run(&sc, Chooser::Planner, 100);
    check_ended_and_collected(&run, &sc);
    let perceptions = run.report.decisions.iter().filter(|d| matches!(d.task, Task::Perceive(..)));
    let widest = perceptions.map(|d| d.candidates.len()).max().unwrap_or(0);
    eprintln!("the widest perception offered {widest} of 1,083 views");
    assert!(widest > 1 && widest < 1083, "{widest} candidates");
}
