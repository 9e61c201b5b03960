//! A loaded box that cannot be grasped (issue 11, item 7): after the
//! carrying attempts fail, the learning methods take the tools out of the
//! box one by one and carry each; the paper's methods leave them in the
//! box. Shown on trials 1.1 and 3.3 and on 1.1 turned by 90 degrees (a
//! generated layout), each with every grasp of a loaded box failing in
//! truth, over 20 seeds.

use mobipick::{Methods, Scenario};
use simrobot::{run, RunOptions, TrialRun};

mod support;
use support::{shipped, turned};

/// `file` with the truth's loaded-box grasp factor at 0 (the planner's
/// estimate unchanged: it does not know).
fn unliftable(file: &str) -> Scenario {
    let text: Vec<String> = shipped(file)
        .lines()
        .map(|l| if l.trim() == "loaded_box_grasp = 0.9" { "loaded_box_grasp = 0.0" } else { l })
        .map(str::to_string)
        .collect();
    let sc = Scenario::parse("variant.toml", &text.join("\n")).expect("a valid variant");
    assert_eq!(sc.truth.loaded_box_grasp, 0.0, "{file}: the truth's factor was replaced");
    sc
}

fn go(sc: &Scenario, seed: u64) -> TrialRun {
    run(sc, &RunOptions { seed: Some(seed), ..RunOptions::default() }).expect("a run")
}

/// The tools the robot put in the box during the run.
fn stored(r: &TrialRun) -> Vec<String> {
    let names = r.world.log.iter().filter_map(|h| h.what.strip_prefix("stored "));
    names.filter_map(|w| w.strip_suffix(" in the box")).map(str::to_string).collect()
}

/// Over seeds 1..=20: how many runs filled the box, and in how many of
/// those every stored tool was delivered all the same.
fn recovered(sc: &Scenario) -> (usize, usize) {
    let (mut filled, mut delivered) = (0, 0);
    for seed in 1..=20 {
        let r = go(sc, seed);
        let inside = stored(&r);
        if inside.is_empty() {
            continue;
        }
        filled += 1;
        if inside.iter().all(|n| r.result.collected_names.contains(n)) {
            delivered += 1;
        }
    }
    (filled, delivered)
}

#[test]
fn the_tools_of_a_box_that_cannot_be_lifted_are_carried_singly() {
    let labs = [
        ("1.1", unliftable("1.1-box-used.toml")),
        ("3.3", unliftable("3.3-perception-failed.toml")),
        ("1.1 turned", turned(unliftable("1.1-box-used.toml"))),
    ];
    for (name, sc) in labs {
        let (filled, delivered) = recovered(&sc);
        eprintln!("{name}: box filled in {filled} seeds, its tools delivered in {delivered}");
        assert!(filled >= 10, "{name}: the box is still used ({filled} of 20 seeds)");
        assert!(delivered * 10 >= filled * 8, "{name}: {delivered} of {filled} recovered");
    }
}

#[test]
fn the_papers_methods_leave_them_in_the_box() {
    let mut sc = unliftable("1.1-box-used.toml");
    sc.methods = Methods::Paper;
    let (filled, delivered) = recovered(&sc);
    assert!(filled >= 10, "the box is used ({filled} of 20 seeds)");
    assert_eq!(delivered, 0, "no recovery without the learning methods");
}
