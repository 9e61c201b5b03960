//! The limits RELIABILITY.md states are the program's: each sentence is
//! built here from the constant the code checks against, so that changing
//! a limit without its document (or the document alone) fails.

use rae_eval::markdown::thousands;
use std::path::Path;

fn reliability() -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../RELIABILITY.md");
    std::fs::read_to_string(path).expect("RELIABILITY.md at the repository's root")
}

#[test]
fn reliability_md_states_the_limits_the_code_checks() {
    let doc = reliability();
    let mib = mobipick::MAX_SCENARIO_BYTES >> 20;
    assert_eq!(mib << 20, mobipick::MAX_SCENARIO_BYTES, "the cap is a whole number of MiB");
    let expected = [
        format!("1 to {} tables (`mobipick::MAX_TABLES`", mobipick::MAX_TABLES),
        format!("1 to {} objects (`mobipick::MAX_OBJECTS`", mobipick::MAX_OBJECTS),
        format!("at most {} views (`mobipick::MAX_VIEWS`)", thousands(mobipick::MAX_VIEWS as u64)),
        format!("at most {} (`mobipick::MAX_EVENTS`)", thousands(mobipick::MAX_EVENTS as u64)),
        format!(
            "| camera views | {} (`mobipick::MAX_VIEWS`)",
            thousands(mobipick::MAX_VIEWS as u64)
        ),
        format!(
            "| world events | {} per scenario (`mobipick::MAX_EVENTS`)",
            thousands(mobipick::MAX_EVENTS as u64)
        ),
        format!("| scenario files | {mib} MiB (`mobipick::MAX_SCENARIO_BYTES`)"),
        format!("| names in scenario files | {} bytes (`mobipick::NAME_CAP`)", mobipick::NAME_CAP),
        format!("| saved decisions | {} MiB |", upom::MAX_DECISION_BYTES >> 20),
        format!("1 to {} (`upom::MAX_WORKERS`)", upom::MAX_WORKERS),
        format!(
            "| an evaluation's runs | {} scenarios x seeds x modes (`rae_eval::MAX_RUNS`)",
            thousands(rae_eval::MAX_RUNS as u64)
        ),
    ];
    let missing: Vec<&String> = expected.iter().filter(|e| !doc.contains(e.as_str())).collect();
    assert!(missing.is_empty(), "RELIABILITY.md does not say: {missing:#?}");
}
