//! The model never sees the truth: for the same decision (the same record
//! and belief), the planner's answer is the same whatever the scenario's
//! `[truth]` section and objects' true grasp rates say (issue 11, item 11).

use mobipick::Scenario;
use simrobot::bench::first_collection_decision;

fn scenario(truth: &str, grasp: &str) -> Scenario {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/1.1-box-used.toml");
    let text = std::fs::read_to_string(path).expect("the shipped scenario reads");
    let text = text
        .replace(
            "[truth]                       # how the simulated lab really behaves",
            &format!("[truth]\n{truth}"),
        )
        .replace("grasp = 0.92                  # the truth", &format!("grasp = {grasp}"));
    Scenario::parse("truth-variant.toml", &text).expect("the variant is valid")
}

#[test]
fn the_planner_answers_the_same_whatever_the_truth() {
    let shipped = scenario("", "0.92");
    let other = scenario(
        "nav_failure = 0.4\nspeed = 0.2\ndetect_range = 1.0\nplace_success = 0.5\ngrasp_time = 40.0",
        "0.1",
    );
    assert_ne!(shipped.truth, other.truth, "the variant's truth differs");
    assert_ne!(shipped.objects, other.objects, "and so do the objects' true grasp rates");
    let utility = shipped.utility();
    let estimated = {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/1.1-box-used.toml");
        let text = std::fs::read_to_string(path).expect("the shipped scenario reads");
        let text = text.replace("reward = 30.0", "reward = 3.0");
        Scenario::parse("estimate-variant.toml", &text).expect("valid")
    };
    for seed in 1..=3 {
        let decision =
            first_collection_decision(&shipped, seed).expect("trial 1.1 has that decision");
        let settings = simrobot::planner_settings(&shipped, &simrobot::RunOptions::default());
        let a = upom::plan(&shipped.domain(), &utility, &decision, &settings).expect("plans");
        let b = upom::plan(&other.domain(), &other.utility(), &decision, &settings).expect("plans");
        let stats = |x: &upom::Answer<mobipick::Mobipick>| {
            x.candidates.iter().map(|c| (c.q, c.visits)).collect::<Vec<_>>()
        };
        assert_eq!(a.chosen, b.chosen, "seed {seed}: the choice changed with the truth");
        assert_eq!(stats(&a), stats(&b), "seed {seed}: Q values or visits changed with the truth");
        // An estimate, by contrast, is the model's: changing it changes the
        // answer, so the comparison above can tell.
        let c = upom::plan(&estimated.domain(), &utility, &decision, &settings).expect("plans");
        assert_ne!(stats(&a), stats(&c), "seed {seed}: an estimate changed nothing");
    }
}
