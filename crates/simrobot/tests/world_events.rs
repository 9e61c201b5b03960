//! World events in scenario files (a person moves an object, an object
//! appears or disappears, a table cannot be reached for a while): checked
//! like every field, and applied by the simulated world, on variants of
//! trial 1.1.

use mobipick::{Scenario, ScenarioError};
use simrobot::{run, RunOptions, TrialRun, Whereabouts};

fn shipped() -> String {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/1.1-box-used.toml");
    std::fs::read_to_string(path).expect("the shipped scenario reads")
}

fn with(events: &str) -> Result<Scenario, ScenarioError> {
    Scenario::parse("variant.toml", &format!("{}\n{events}", shipped()))
}

fn go(sc: &Scenario, seed: u64) -> TrialRun {
    run(sc, &RunOptions { seed: Some(seed), ..RunOptions::default() }).expect("a run")
}

fn obj(sc: &Scenario, name: &str) -> usize {
    sc.layout.objects.iter().position(|o| o.name == name).expect("the object exists")
}

#[test]
fn bad_events_are_refused_naming_field_and_line() {
    let cases = [
        ("[[events]]\nkind = \"move\"\nobject = \"relay\"\ntable = \"table_1\"\nx = 0.0\ny = 0.0\n", "events[0].at", "needs `at`"),
        ("[[events]]\nkind = \"disappear\"\nobject = \"relay\"\nat = 5.0\nafter_perceived = \"table_1\"\n", "events[0].after_perceived", "not both"),
        ("[[events]]\nkind = \"disappear\"\nobject = \"ruler\"\nat = 5.0\n", "events[0].object", "no object named `ruler`"),
        ("[[events]]\nkind = \"block\"\ntable = \"table_9\"\nduration = 5.0\nat = 1.0\n", "events[0].table", "no table named `table_9`"),
        ("[[events]]\nkind = \"move\"\nobject = \"relay\"\ntable = \"table_1\"\nx = 0.9\ny = 0.0\nat = 1.0\n", "events[0].x", "not on the top"),
        ("[[events]]\nkind = \"move\"\nobject = \"relay\"\ntable = \"table_1\"\nx = nan\ny = 0.0\nat = 1.0\n", "events[0].x", "not on the top"),
        ("[[events]]\nkind = \"disappear\"\nobject = \"relay\"\ntable = \"table_1\"\nat = 1.0\n", "events[0].table", "has no `table`"),
        ("[[events]]\nkind = \"block\"\ntable = \"table_1\"\nduration = 0.0\nat = 1.0\n", "events[0].duration", "must be in"),
        ("[[events]]\nkind = \"disappear\"\nobject = \"relay\"\nat = -1.0\n", "events[0].at", "must be in"),
        ("[[events]]\nkind = \"appear\"\nobject = \"relay\"\nat = 1.0\n[[events]]\nkind = \"appear\"\nobject = \"relay\"\nat = 2.0\n", "events[1].object", "appears once"),
    ];
    let base_lines = shipped().lines().count() + 1;
    for (text, field, message) in cases {
        match with(text) {
            Err(ScenarioError::Invalid { field: f, message: m, line, .. }) => {
                assert_eq!(f, field, "for {text}");
                assert!(m.contains(message), "for {text}: {m}");
                assert!(line > base_lines, "the line ({line}) is the event's, past {base_lines}");
            }
            other => panic!("{text}: expected a refusal of {field}, got {other:?}"),
        }
    }
    let e = with("[[events]]\nkind = \"vanish\"\nobject = \"relay\"\nat = 1.0\n").unwrap_err();
    assert!(e.to_string().contains("vanish"), "{e}");
}

#[test]
fn a_person_moves_an_object_to_another_table() {
    let sc = with("[[events]]\nkind = \"move\"\nobject = \"relay\"\ntable = \"table_1\"\nx = 0.1\ny = -0.3\nat = 0.0\n")
        .expect("valid");
    let relay = obj(&sc, "relay");
    for seed in 1..=5 {
        let r = go(&sc, seed);
        assert!(
            r.world.log.iter().any(|h| h.what == "a person moved relay to table_1"),
            "seed {seed}"
        );
        // Wherever the robot took it from, it was never from table_2.
        assert!(
            !r.world.grasps.iter().any(|&(o, tb)| o.0 as usize == relay && tb.0 == 1),
            "seed {seed}: the relay was grasped from table_2, where it no longer was"
        );
    }
}

#[test]
fn an_object_that_disappears_is_never_collected() {
    let sc =
        with("[[events]]\nkind = \"disappear\"\nobject = \"relay\"\nat = 0.0\n").expect("valid");
    let relay = obj(&sc, "relay");
    let base = Scenario::parse("1.1.toml", &shipped()).expect("valid");
    let mut lost = 0;
    for seed in 1..=5 {
        let r = go(&sc, seed);
        assert!(!r.result.collected_names.iter().any(|n| n == "relay"), "seed {seed}");
        assert_eq!(r.world.objects[relay], Whereabouts::Gone);
        lost += usize::from(go(&base, seed).result.collected_names.iter().any(|n| n == "relay"));
    }
    assert!(lost > 0, "without the event the relay is collected in some seed: the test can tell");
}

#[test]
fn an_object_appears_only_when_its_time_comes() {
    // Never during the run: the multimeter is not there to collect.
    let late = with("[[events]]\nkind = \"appear\"\nobject = \"multimeter\"\nat = 100000.0\n")
        .expect("valid");
    // At once: as if it had always been there.
    let early =
        with("[[events]]\nkind = \"appear\"\nobject = \"multimeter\"\nat = 0.0\n").expect("valid");
    let m = obj(&late, "multimeter");
    let (mut late_got, mut early_got) = (0, 0);
    for seed in 1..=5 {
        let r = go(&late, seed);
        assert_eq!(r.world.objects[m], Whereabouts::Gone, "seed {seed}");
        late_got += usize::from(r.result.collected_names.iter().any(|n| n == "multimeter"));
        early_got +=
            usize::from(go(&early, seed).result.collected_names.iter().any(|n| n == "multimeter"));
    }
    assert_eq!(late_got, 0);
    assert!(early_got > 0, "an object that appears at 0 s is collected in some seed");
}

#[test]
fn a_blocked_table_cannot_be_reached() {
    let sc =
        with("[[events]]\nkind = \"block\"\ntable = \"table_2\"\nduration = 100000.0\nat = 0.0\n")
            .expect("valid");
    for seed in 1..=5 {
        let r = go(&sc, seed);
        assert!(
            !r.world.grasps.iter().any(|&(_, tb)| tb.0 == 1),
            "seed {seed}: grasped at table_2"
        );
        assert!(
            r.world.log.iter().any(|h| h.what.contains("cannot be reached")),
            "seed {seed}: the world says the table is blocked"
        );
    }
}

#[test]
fn an_object_moved_right_after_its_table_was_perceived() {
    // Someone puts the relay back down on table_2 at another spot the moment
    // the robot has looked at table_2.
    let sc = with("[[events]]\nkind = \"move\"\nobject = \"relay\"\ntable = \"table_3\"\nx = 0.0\ny = 0.2\nafter_perceived = \"table_2\"\n")
        .expect("valid");
    let mut seen = 0;
    for seed in 1..=3 {
        let r = go(&sc, seed);
        let moved = r.world.log.iter().find(|h| h.what == "a person moved relay to table_3");
        let perceived = r.report.commands.iter().find(|c| {
            matches!(c.command, mobipick::Command::PerceiveTable(_, tb, ..) if tb.0 == 1)
                && c.ok == Some(true)
        });
        match (moved, perceived) {
            (Some(m), Some(p)) => {
                seen += 1;
                assert_eq!(Some(m.at), p.ended, "seed {seed}: moved when table_2 was perceived")
            }
            (None, None) => {}
            other => panic!("seed {seed}: moved and perceived disagree: {:?}", other.0),
        }
    }
    assert!(seen > 0, "table_2 was perceived in some seed, and the relay moved then");
}
