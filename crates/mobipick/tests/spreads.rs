//! Durations as distributions (issue 28, item 4): a command time with a
//! spread in `[estimates]` is drawn log-normally around the estimate by the
//! planner's model; without one it is the point estimate and nothing is
//! drawn, so the rollouts of the shipped trials stay as they were.

use mobipick::{ArmPose, Command, Place, Robot, Scenario, TableId};
use opmodel::{Domain, Rng};

fn scenario(extra: &str) -> Scenario {
    let text = include_str!("../../../scenarios/1.1-box-used.toml");
    let text = text.replace("[estimates]", &format!("[estimates]\n{extra}"));
    Scenario::parse("1.1.toml", &text).expect("the scenario parses")
}

/// The times of `n` model runs of `command` from the initial state.
fn times(sc: &Scenario, command: Command, n: usize) -> (Vec<f64>, Rng) {
    let d = sc.domain();
    let mut rng = Rng::seed(5);
    let t = (0..n)
        .map(|_| {
            let mut s = d.initial_state();
            d.model(&command, &mut s, &mut rng).cost.get()
        })
        .collect();
    (t, rng)
}

const ARM: Command = Command::MoveArmToPose(Robot(1), ArmPose::Scan);

#[test]
fn without_a_spread_the_time_is_the_estimate_and_nothing_is_drawn() {
    let sc = scenario("");
    let (t, mut rng) = times(&sc, ARM, 5);
    assert!(t.iter().all(|&x| x == sc.estimates.arm_time), "{t:?}");
    // The generator was not touched: it gives what a fresh one gives.
    assert_eq!(rng.uniform(0.0, 1.0), Rng::seed(5).uniform(0.0, 1.0));
}

#[test]
fn with_a_spread_times_are_drawn_around_the_estimate() {
    let sc = scenario("arm_time_spread = 0.3\ngrasp_time_spread = 0.2");
    let (mut t, _) = times(&sc, ARM, 4001);
    t.sort_by(f64::total_cmp);
    let median = t[2000];
    assert!((median / sc.estimates.arm_time - 1.0).abs() < 0.05, "median {median}");
    // About 68 % within one spread of the median (in logs).
    let within = t.iter().filter(|x| (x.ln() - sc.estimates.arm_time.ln()).abs() < 0.3).count();
    assert!((2600..=2860).contains(&within), "{within} of 4001");
    // Same seed, same draws.
    assert_eq!(times(&sc, ARM, 20).0, times(&sc, ARM, 20).0);
}

#[test]
fn a_drive_samples_its_speed() {
    let drive = Command::Move(Robot(1), Place::Start, Place::Base(TableId(1)));
    let fixed = times(&scenario(""), drive, 50).0;
    let drawn = times(&scenario("speed_spread = 0.25"), drive, 50).0;
    // Successful and failed drives cost the full and half time: two values.
    let mut kinds = fixed.clone();
    kinds.sort_by(f64::total_cmp);
    kinds.dedup();
    assert!(kinds.len() <= 2, "{kinds:?}");
    let mut many = drawn.clone();
    many.sort_by(f64::total_cmp);
    many.dedup();
    assert!(many.len() > 10, "{many:?}");
}

#[test]
fn spreads_out_of_range_are_refused_naming_the_field() {
    let text = include_str!("../../../scenarios/1.1-box-used.toml")
        .replace("[estimates]", "[estimates]\ngrasp_time_spread = -0.1");
    let e = Scenario::parse("1.1.toml", &text).unwrap_err().to_string();
    assert!(e.contains("estimates.grasp_time_spread"), "{e}");
}
