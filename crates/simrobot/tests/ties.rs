//! A choice where every candidate is worth the same is reported as a tie,
//! not as the planner's recommendation: after trial 1.2's utility time limit
//! (500 s) nothing earns more, though every Q holds what the run earned.

use rae::ChoiceBy;
use simrobot::{run, RunOptions};

mod support;
use support::shipped;

#[test]
fn choices_after_the_time_limit_are_ties() {
    let sc = mobipick::Scenario::parse("1.2.toml", &shipped("1.2-box-unavailable.toml"))
        .expect("the shipped file parses");
    let r = run(&sc, &RunOptions { seed: Some(1), ..RunOptions::default() }).expect("a run");
    let spread = |d: &rae::DecisionLog<mobipick::Mobipick>| {
        let qs = d.candidates.iter().map(|c| c.q);
        qs.clone().fold(f64::MIN, f64::max) - qs.fold(f64::MAX, f64::min)
    };
    let ties: Vec<_> = r.report.decisions.iter().filter(|d| d.by == ChoiceBy::Tie).collect();
    assert!(!ties.is_empty(), "some choice after 500 s ties");
    for d in &ties {
        assert!(d.candidates.len() > 1 && d.chosen == 0, "{:?}: the first of several", d.task);
        assert!(spread(d) <= 1e-6 * d.candidates[0].q.abs(), "{:?}: the Q agree", d.task);
        assert!(d.candidates[0].q > 0.0, "{:?}: with utility earned", d.task);
    }
    let planned = r.report.decisions.iter().filter(|d| d.by == ChoiceBy::Planner);
    for d in planned.filter(|d| d.candidates.len() > 1) {
        assert!(spread(d) > 0.0, "{:?} at {:.0} s: a recommendation among equals", d.task, d.at.0);
    }
}
