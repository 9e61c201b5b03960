//! `collected` counts what the robot delivered: a tool that stands on the
//! target table from the start is neither collected nor to be collected.

use mobipick::Scenario;
use simrobot::{run, RunOptions};

/// Trial 1.1 with one more tool, standing on the target table already.
fn with_tool_on_target() -> Scenario {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/1.1-box-used.toml");
    let text = std::fs::read_to_string(path).expect("the shipped scenario reads");
    let extra = r#"
[[objects]]
name = "spare_relay"
size = [0.1, 0.06, 0.04]
class = "tool"
reward = 14.0
success = 0.9
grasp = 0.9
table = "target_table"
x = 0.0
y = 0.3
"#;
    let text = match text.find("[[objects]]") {
        Some(at) => format!("{}{extra}\n{}", &text[..at], &text[at..]),
        None => panic!("trial 1.1 has objects"),
    };
    Scenario::parse("1.1-with-tool-on-target.toml", &text).expect("the variant is valid")
}

#[test]
fn a_tool_already_on_the_target_is_not_counted() {
    let shipped = Scenario::load(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/1.1-box-used.toml"
    )))
    .expect("the shipped scenario loads");
    let variant = with_tool_on_target();
    for seed in 1..=5 {
        let opts = RunOptions { seed: Some(seed), ..RunOptions::default() };
        let base = run(&shipped, &opts).expect("a run").result;
        let r = run(&variant, &opts).expect("a run").result;
        assert_eq!(r.total, base.total, "seed {seed}: the spare tool is not one to collect");
        assert!(
            !r.collected_names.iter().any(|n| n == "spare_relay"),
            "seed {seed}: the spare relay was never moved, yet counted: {:?}",
            r.collected_names
        );
        assert!(r.collected <= r.total, "seed {seed}: {} of {}", r.collected, r.total);
    }
}
