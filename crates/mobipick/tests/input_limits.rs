//! Scenario inputs that pass the field ranges but no honest lab writes, and
//! inputs of any size: each refused early, with an error that names the
//! field (or the file) and stays short.

use mobipick::{Scenario, ScenarioError, MAX_EVENTS, MAX_SCENARIO_BYTES, MAX_VIEWS};
use std::path::Path;

/// Trial 1.1, a valid scenario.
const TRIAL_1_1: &str = include_str!("../../../scenarios/1.1-box-used.toml");

fn refused(text: &str) -> ScenarioError {
    match Scenario::parse("variant.toml", text) {
        Ok(_) => panic!("the variant was accepted"),
        Err(e) => e,
    }
}

fn field_of(e: &ScenarioError) -> &str {
    match e {
        ScenarioError::Invalid { field, .. } => field,
        other => panic!("not a field error: {other}"),
    }
}

#[test]
fn trial_1_1_is_valid() {
    Scenario::parse("1.1.toml", TRIAL_1_1).expect("the shipped trial is valid");
}

#[test]
fn an_empty_table_name_is_refused() {
    // table_3 holds no object, so nothing else refers to its name.
    let text = TRIAL_1_1.replacen("name = \"table_3\"", "name = \"\"", 1);
    let e = refused(&text);
    assert_eq!(field_of(&e), "tables[2].name", "{e}");
    assert!(e.to_string().contains("must not be empty"), "{e}");
    let text = TRIAL_1_1.replacen("name = \"multimeter\"", "name = \"  \"", 1);
    assert_eq!(field_of(&refused(&text)), "objects[0].name");
}

#[test]
fn an_object_larger_than_its_table_is_refused() {
    let text = TRIAL_1_1.replacen(
        "table = \"table_1\"\nx = -0.1",
        "table = \"table_1\"\nsize = [5.0, 5.0, 0.2]\nx = -0.1",
        1,
    );
    let e = refused(&text);
    assert_eq!(field_of(&e), "objects[0].size", "{e}");
    assert!(e.to_string().contains("does not fit on table `table_1`"), "{e}");
    // Long but narrow fits the 1.2 m side in some orientation.
    let fits = TRIAL_1_1.replacen(
        "table = \"table_1\"\nx = -0.1",
        "table = \"table_1\"\nsize = [1.1, 0.1, 0.2]\nx = -0.1",
        1,
    );
    Scenario::parse("fits.toml", &fits).expect("a 1.1 x 0.1 m tool fits a 0.8 x 1.2 m top");
}

#[test]
fn an_empty_file_is_named_without_a_line_zero() {
    for text in ["", "\n\n  \n"] {
        let e = refused(text).to_string();
        assert!(e.starts_with("variant.toml: the file is empty"), "{e}");
        assert!(!e.contains(":0"), "{e}");
    }
}

#[test]
fn a_huge_key_is_not_echoed_whole() {
    let text = format!("{}b = 1\n{TRIAL_1_1}", "a.".repeat(100_000));
    let e = refused(&text).to_string();
    assert!(e.len() < 1_000, "the error is {} bytes long", e.len());
    assert!(e.contains("bytes cut"), "{e}");
}

#[test]
fn more_views_than_the_limit_are_refused() {
    let pans: Vec<String> = (-180..=180).map(|p| p.to_string()).collect();
    let lifts: Vec<String> = (-96..-84).map(|l| l.to_string()).collect();
    assert!(pans.len() * lifts.len() > MAX_VIEWS);
    let views =
        format!("[perception]\npan_set = [{}]\nlift_set = [{}]\n", pans.join(","), lifts.join(","));
    let text = TRIAL_1_1.replacen("[estimates]", &format!("{views}\n[estimates]"), 1);
    let e = refused(&text);
    assert_eq!(field_of(&e), "perception.lift_set", "{e}");
    assert!(e.to_string().contains(&format!("at most {MAX_VIEWS}")), "{e}");
    // Just under the limit is fine: 361 x 11.
    let lifts: Vec<String> = (-95..-84).map(|l| l.to_string()).collect();
    let views =
        format!("[perception]\npan_set = [{}]\nlift_set = [{}]\n", pans.join(","), lifts.join(","));
    let text = TRIAL_1_1.replacen("[estimates]", &format!("{views}\n[estimates]"), 1);
    Scenario::parse("views.toml", &text).expect("3,971 views are accepted");
}

#[test]
fn more_events_than_the_limit_are_refused() {
    let event = "\n[[events]]\nkind = \"block\"\ntable = \"table_1\"\nat = 1.0\nduration = 1.0\n";
    let text = format!("{TRIAL_1_1}{}", event.repeat(MAX_EVENTS + 1));
    let e = refused(&text);
    assert_eq!(field_of(&e), format!("events[{MAX_EVENTS}]"), "{e}");
}

#[test]
fn a_file_over_the_cap_is_refused_before_it_is_parsed() {
    let dir = std::env::temp_dir().join(format!("input-limits-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary folder");
    let big = dir.join("big.toml");
    let pad = "#".repeat(MAX_SCENARIO_BYTES as usize);
    std::fs::write(&big, format!("{TRIAL_1_1}\n{pad}")).expect("write the file");
    let e = Scenario::load(&big).expect_err("over the cap").to_string();
    assert!(e.contains(&format!("larger than {MAX_SCENARIO_BYTES} bytes")), "{e}");
    std::fs::remove_dir_all(&dir).ok();
    #[cfg(unix)]
    {
        let e = Scenario::load(Path::new("/dev/zero")).expect_err("endless").to_string();
        assert!(e.starts_with("/dev/zero: larger than"), "{e}");
    }
}
