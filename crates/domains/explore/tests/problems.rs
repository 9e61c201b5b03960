//! Every converted problem parses and passes the suite's check; bad files
//! are refused naming the file and the field.

mod common;

use domain_explore::{DomainSuite, Problem, ProblemError};
use suite::Suite;

#[test]
fn every_converted_problem_parses_and_passes_the_check() {
    let mut seen = 0;
    for set in ["auto", "manual", "training"] {
        for path in common::files(set) {
            let text = std::fs::read_to_string(&path).expect("readable");
            let origin = path.display().to_string();
            let summary = DomainSuite.check(&text, &origin).unwrap_or_else(|e| panic!("{e}"));
            let p = Problem::parse(&text, &origin).expect("checked above");
            let stem = path.file_stem().and_then(|s| s.to_str()).expect("a file name");
            assert_eq!(summary.name, stem, "{origin}");
            assert_eq!(summary.roots, p.tasks.len() + p.events.len());
            assert!(summary.roots >= 1, "{origin}: no task");
            assert!(
                p.source.ends_with(&format!("{stem}_EE.py")) && p.source.contains(set),
                "{origin}"
            );
            seen += 1;
        }
    }
    // The reference ships 192 auto, 21 manual and 292 training problems.
    assert_eq!(seen, 192 + 21 + 292);
}

fn sample() -> String {
    common::text("auto", "problem100").0
}

fn refused(text: &str) -> ProblemError {
    Problem::parse(text, "x.toml").expect_err("a bad file is refused")
}

#[test]
fn bad_values_are_refused_naming_the_file_and_the_field() {
    let e = refused(&sample().replace("domain = \"explore\"", "domain = \"fetch\""));
    assert!(e.to_string().starts_with("x.toml: domain:"), "{e}");
    let e = refused(&sample().replace(
        "to = \"z2\", length = 20 },\n    { from = \"z2\", to = \"z1\"",
        "to = \"z9\", length = 20 },\n    { from = \"z2\", to = \"z1\"",
    ));
    assert_eq!(
        e,
        ProblemError::Invalid {
            origin: "x.toml".into(),
            field: "map.edges[5].to".into(),
            why: "unknown location \"z9\"".into()
        }
    );
    let e = refused(&sample().replace("robot = \"r1\"", "robot = \"r7\""));
    assert!(e.to_string().contains("tasks[1].robot: unknown robot \"r7\""), "{e}");
    let e =
        refused(&sample().replace("name = \"o1\"\nat = \"UAV\"", "name = \"o1\"\nat = \"moon\""));
    assert!(e.to_string().contains("things[6].at") && e.to_string().contains("moon"), "{e}");
    let e = refused(&sample().replace("at = 8\n", "at = -8\n"));
    assert!(e.to_string().contains("tasks[0].at"), "{e}");
    let e = refused(&sample().replace("survey = 5\nmonitor", "survey = -5\nmonitor"));
    assert!(e.to_string().contains("durations.survey"), "{e}");
}

#[test]
fn unknown_or_missing_fields_and_task_arguments_are_refused() {
    let e = refused(&sample().replace("storm = true", "storm = true\nweather = 1"));
    assert!(matches!(e, ProblemError::Parse { .. }) && e.to_string().contains("weather"), "{e}");
    let e = refused(&sample().replace("[equipment]", "[equipmentz]"));
    assert!(matches!(e, ProblemError::Parse { .. }), "{e}");
    // A doActivities task without its activities, and with a location.
    let e = refused(&sample().replace(
        "activities = [[\"survey\", \"z3\"], [\"survey\", \"base\"]]",
        "location = \"z3\"",
    ));
    assert!(e.to_string().contains("tasks[0].activities: missing"), "{e}");
    let e = refused(&sample().replace(
        "activities = [[\"survey\", \"z3\"], [\"survey\", \"base\"]]",
        "activities = [[\"survey\", \"z3\"]]\nlocation = \"z3\"",
    ));
    assert!(e.to_string().contains("tasks[0].location: not an argument"), "{e}");
    let e = refused(&sample().replace("[\"survey\", \"z3\"]", "[\"dance\", \"z3\"]"));
    assert!(matches!(e, ProblemError::Parse { .. }), "{e}");
    let e = refused("not toml [");
    assert!(e.to_string().starts_with("x.toml: "), "{e}");
}
