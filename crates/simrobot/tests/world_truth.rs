//! Runs are scored by what the world holds (issue 22): a tool a person
//! takes back out of the box after the robot stored it earns nothing,
//! though the actor's record booked it (scenarios/changing/taken-back.toml);
//! in the unchanged lab the two agree.

use mobipick::Scenario;
use simrobot::{run, RunOptions, TrialRun};

mod support;
use support::shipped;

/// The mustard taken out of the box at 420 s (after the box reached the
/// target table in these seeds).
const TAKEN_BACK: &str = "\n[[events]]\nkind = \"disappear\"\nobject = \"mustard\"\nat = 420.0\n";

fn go(sc: &Scenario, seed: u64) -> TrialRun {
    run(sc, &RunOptions { seed: Some(seed), ..RunOptions::default() }).expect("a run")
}

fn labs() -> (Scenario, Scenario) {
    let text = shipped("1.1-box-used.toml");
    let still = Scenario::parse("1.1.toml", &text).expect("valid");
    let taken = Scenario::parse("taken.toml", &format!("{text}{TAKEN_BACK}")).expect("valid");
    (still, taken)
}

/// The mustard's decayed reward, booked when its box reached the target.
fn mustard_worth(sc: &Scenario, r: &TrialRun) -> f64 {
    let m = sc.layout.objects.iter().position(|o| o.name == "mustard").expect("mustard");
    let at = r.world.deliveries.iter().find(|d| d.1 .0 as usize == m).expect("delivered").0;
    let d = sc.decay;
    sc.layout.objects[m].reward * (d.c1 + d.c2 * (-d.k * at.0).exp())
}

#[test]
fn a_tool_taken_back_out_of_the_box_earns_nothing() {
    let (still, taken) = labs();
    for seed in 1..=5 {
        let (a, b) = (go(&still, seed), go(&taken, seed));
        assert_eq!((a.result.collected, b.result.collected), (4, 3), "seed {seed}");
        assert!(!b.result.collected_names.contains(&"mustard".to_string()), "seed {seed}");
        // The runs act alike (the robot does not see into the box): the
        // world's utility differs by the mustard's share alone.
        let lost = a.result.utility - b.result.utility;
        let worth = mustard_worth(&still, &a);
        assert!(
            (lost - worth).abs() < 1e-9 && worth > 10.0,
            "seed {seed}: the world's utility fell by {lost}, the mustard was worth {worth} \
             ({} against {})",
            b.result.utility,
            a.result.utility
        );
    }
}

#[test]
fn the_actors_own_record_still_books_the_taken_tool() {
    let (still, taken) = labs();
    for seed in 1..=5 {
        let (a, b) = (go(&still, seed), go(&taken, seed));
        assert_eq!(a.result.actor_utility, b.result.actor_utility, "seed {seed}");
        assert!(b.result.actor_utility > b.result.utility + 10.0, "seed {seed}");
    }
}

#[test]
fn in_the_unchanged_trials_the_world_and_the_actor_agree() {
    for file in [
        "1.1-box-used.toml",
        "1.2-box-unavailable.toml",
        "2.1-spread-out.toml",
        "3.1-arm-failed.toml",
        "3.2-navigation-failed.toml",
        "3.3-perception-failed.toml",
    ] {
        let sc = Scenario::parse(file, &shipped(file)).expect("valid");
        for seed in 1..=4 {
            let r = go(&sc, seed).result;
            assert!(
                (r.utility - r.actor_utility).abs() < 1e-9,
                "{file} seed {seed}: the world {} and the actor {}",
                r.utility,
                r.actor_utility
            );
        }
    }
}

#[test]
fn the_taken_back_file_is_this_lab() {
    let (_, taken) = labs();
    assert_eq!(support::changing_file_as("taken-back.toml", &taken), taken);
}
