//! Decision files read back against the domain they are planned with, on
//! the delivery example (`examples/delivery/`): `Decision::load_for` parses
//! and validates; every error names the file once, the line and column, and
//! the field as a JSON path; the domain's own checks (battery, docks,
//! parcels, routes) reject what the enums cannot.

#[path = "../examples/delivery/domain.rs"]
mod domain;

use domain::*;
use opmodel::{AbortKind, Domain, Executed, Instance, Live, Rng, Runner};
use serde_json::Value;
use std::path::PathBuf;
use upom::{Decision, PlanError};

/// Drives the delivery from the start, taking each task's first instance
/// and sampling commands from the model, and stops at the first `Pass`.
struct FirstUntilPass(Rng);

impl Live<Delivery> for FirstUntilPass {
    fn retries_failures(&self) -> bool {
        true
    }

    fn choose(
        &mut self,
        t: &Task,
        _: &[Instance<Delivery>],
        _: &State,
    ) -> Result<usize, AbortKind> {
        if matches!(t, Task::Pass(_)) {
            Err(AbortKind::Stop)
        } else {
            Ok(0)
        }
    }

    fn command(&mut self, d: &Delivery, c: &Command, s: &mut State) -> Result<Executed, AbortKind> {
        let x = d.model(c, s, &mut self.0);
        Ok(Executed { ok: x.ok, cost: x.cost, label: x.label })
    }
}

/// The decision at the first door: the letter picked up, a route chosen.
fn at_the_first_door() -> Decision<Delivery> {
    let (d, u) = (Delivery::default(), utility());
    let fresh = Decision::fresh(Task::Deliver(Package::Letter), scenario());
    let mut runner = Runner::new(
        &d,
        &u,
        &fresh.record,
        &fresh.state,
        fresh.time,
        FirstUntilPass(Rng::stream(3, 0)),
    )
    .recording(true);
    assert_eq!(runner.run(), opmodel::Ended::Aborted(AbortKind::Stop));
    let mut dec = fresh.clone();
    dec.record.entries = runner.take_tail();
    dec.state = runner.state().clone();
    dec.time = runner.time();
    dec
}

fn temp(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("decision-files-{}-{name}", std::process::id()))
}

/// The decision as pretty JSON (one value a line), with `edit` applied.
fn pretty(dec: &Decision<Delivery>, edit: impl FnOnce(&mut Value)) -> String {
    let mut v = serde_json::to_value(dec).expect("JSON");
    edit(&mut v);
    serde_json::to_string_pretty(&v).expect("JSON")
}

/// 1-based line of the last line holding `needle`.
fn line_of(text: &str, needle: &str) -> usize {
    let lines: Vec<&str> = text.lines().collect();
    1 + lines
        .iter()
        .rposition(|l| l.contains(needle))
        .unwrap_or_else(|| panic!("no `{needle}` in {text}"))
}

/// The index of the record's entry that chose `method`.
fn choice_of(dec: &Decision<Delivery>, d: &Delivery, method: &str) -> usize {
    dec.record
        .entries
        .iter()
        .position(|e| {
            matches!(e, opmodel::Entry::Choose(i) if d.method(i.method).is_some_and(|m| m.name() == method))
        })
        .expect("the record chose it")
}

#[test]
fn a_saved_decision_loads_for_its_domain_and_plans() {
    let d = Delivery::default();
    let dec = at_the_first_door();
    let path = temp("good.json");
    dec.save(&path).expect("saves");
    let loaded = Decision::load_for(&d, &path).expect("valid for its domain");
    std::fs::remove_file(&path).ok();
    assert_eq!(serde_json::to_string(&loaded).ok(), serde_json::to_string(&dec).ok());
    let answer = upom::plan(&d, &utility(), &loaded, &upom::Settings::default().with_rollouts(100))
        .expect("plans");
    assert_eq!(answer.rollouts, 100);
}

#[test]
fn each_broken_field_is_named_with_its_line_and_column() {
    let d = Delivery::default();
    let dec = at_the_first_door();
    let via = choice_of(&dec, &d, "via");
    type Edit = Box<dyn Fn(&mut Value)>;
    // (the field the error must name, text on the line it must point at
    // (empty: the line of the entry's opening brace), the edit)
    let cases: Vec<(String, &str, Edit)> = vec![
        ("state.battery".into(), "150.25", Box::new(|v| v["state"]["battery"] = 150.25.into())),
        ("time".into(), "-5.5", Box::new(|v| v["time"] = (-5.5).into())),
        (
            "state.parcels[0].reward".into(),
            "1e+300",
            Box::new(|v| v["state"]["parcels"][0]["reward"] = 1e300.into()),
        ),
        (
            "state.docked".into(),
            "CorridorDock",
            Box::new(|v| v["state"]["docked"] = "CorridorDock".into()),
        ),
        (
            "state.parcels[1].package".into(),
            "Letter",
            Box::new(|v| {
                let p = v["state"]["parcels"][0].clone();
                v["state"]["parcels"].as_array_mut().expect("parcels").push(p);
            }),
        ),
        (
            format!("record.entries[{via}].choose.params.Route[0]"),
            "MailroomLobby",
            Box::new(move |v| {
                v["record"]["entries"][via]["choose"]["params"]["Route"][0] = "MailroomLobby".into()
            }),
        ),
        (
            format!("record.entries[{via}].choose.method"),
            "\"method\": 99",
            Box::new(move |v| v["record"]["entries"][via]["choose"]["method"] = 99.into()),
        ),
        (
            "record.entries[0]".into(),
            "",
            Box::new(|v| v["record"]["entries"][0]["task"]["Deliver"] = "Toner".into()),
        ),
    ];
    for (field, needle, edit) in cases {
        let text = pretty(&dec, edit);
        match Decision::parse_for(&d, "d.json", &text) {
            Err(PlanError::Invalid { file: Some(f), line, column, field: got, message }) => {
                assert_eq!(f, "d.json");
                assert_eq!(got, field, "{message}");
                let want = match needle {
                    "" => line_of(&text, "\"entries\": [") + 1,
                    _ => line_of(&text, needle),
                };
                assert_eq!(line, want, "{field}: {message}");
                assert!(column > 1, "{field}: column {column}");
            }
            other => panic!("{field}: expected an invalid decision, got {:?}", other.map(|_| ())),
        }
    }
}

#[test]
fn parse_errors_name_the_json_path_line_and_column() {
    let d = Delivery::default();
    let dec = at_the_first_door();
    type Edit = fn(&mut Value);
    let cases: [(&str, &str, Edit); 3] = [
        ("state.robot", "Attic", |v| v["state"]["robot"] = "Attic".into()),
        ("state.doors[2]", "Ajar", |v| v["state"]["doors"][2] = "Ajar".into()),
        ("state.parcels[0].reward", "\"ten\"", |v| {
            v["state"]["parcels"][0]["reward"] = "ten".into()
        }),
    ];
    for (field, needle, edit) in cases {
        let text = pretty(&dec, edit);
        match Decision::parse_for(&d, "d.json", &text) {
            Err(PlanError::Parse { file, line, column, field: got, message }) => {
                assert_eq!((file.as_str(), got.as_str()), ("d.json", field), "{message}");
                assert_eq!(line, line_of(&text, needle), "{field}: {message}");
                assert!(column > 1 && !message.contains("line"), "{message}");
            }
            other => panic!("{field}: expected a parse error, got {:?}", other.map(|_| ())),
        }
    }
    // A missing field is reported at its object.
    let text = pretty(&dec, |v| {
        v["state"].as_object_mut().expect("state").remove("battery");
    });
    let e = Decision::parse_for(&d, "d.json", &text).map(|_| ()).expect_err("missing");
    assert!(matches!(&e, PlanError::Parse { field, .. } if field == "state"), "{e}");
    assert!(e.to_string().contains("missing field `battery`"), "{e}");
    // An unknown one too (the decision's own fields are closed).
    let text = pretty(&dec, |v| v["extra"] = 1.into());
    let e = Decision::parse_for(&d, "d.json", &text).map(|_| ()).expect_err("unknown");
    assert!(e.to_string().contains("unknown field `extra`"), "{e}");
}

#[test]
fn errors_name_the_file_once_and_count_as_bad_input() {
    let d = Delivery::default();
    let dec = at_the_first_door();
    let missing = temp("missing.json");
    let e = Decision::<Delivery>::load_for(&d, &missing).map(|_| ()).expect_err("no file");
    let msg = e.to_string();
    assert!(e.is_bad_input());
    assert_eq!(msg.matches("missing.json").count(), 1, "{msg}");
    // The cause is in the message, not also a `source` that printers repeat.
    assert!(std::error::Error::source(&e).is_none(), "{msg}");
    // With a byte-order mark, bad and good, from a file.
    let bad = temp("bad.json");
    let text = pretty(&dec, |v| v["state"]["battery"] = (-1.0).into());
    std::fs::write(&bad, format!("\u{feff}{text}")).expect("write");
    let e = Decision::<Delivery>::load_for(&d, &bad).map(|_| ()).expect_err("battery -1");
    let msg = e.to_string();
    assert!(e.is_bad_input());
    assert_eq!(msg.matches("bad.json").count(), 1, "{msg}");
    let at = format!("bad.json:{}:", line_of(&text, "-1.0"));
    assert!(msg.contains(&at) && msg.contains("`state.battery`"), "{msg}");
    // Loading without the domain does not check: that is what `load_for` adds.
    Decision::<Delivery>::load(&bad).expect("unchecked, it parses");
    std::fs::write(&bad, format!("\u{feff}{}", pretty(&dec, |_| {}))).expect("write");
    Decision::<Delivery>::load_for(&d, &bad).expect("a byte-order mark is accepted");
    std::fs::remove_file(&bad).ok();
}

#[test]
fn an_invalid_state_injected_directly_is_rejected_before_planning() {
    let d = Delivery::default();
    let mut dec = at_the_first_door();
    dec.validate(&d).expect("valid");
    dec.state.battery = f64::NAN;
    match dec.validate(&d) {
        Err(PlanError::Invalid { file: None, field, .. }) => assert_eq!(field, "state.battery"),
        other => panic!("expected an invalid decision, got {other:?}"),
    }
    let mut dec = at_the_first_door();
    for p in &mut dec.state.parcels {
        p.at = Place::Carried;
    }
    dec.state.parcels.push(Parcel {
        package: Package::Toner,
        at: Place::Carried,
        destination: Room::Lab,
        reward: 1.0,
    });
    assert!(
        matches!(dec.validate(&d), Err(PlanError::Invalid { field, .. }) if field == "state.parcels[1].at")
    );
}

#[test]
fn robot_reports_are_checked_too() {
    let d = Delivery::default();
    for bad in [f64::NAN, -0.5, 100.5, f64::INFINITY] {
        let e = d.check_observation(&Observation::Battery(bad)).expect_err("out of range");
        assert_eq!(e.field, "Battery");
    }
    d.check_observation(&Observation::Battery(37.0)).expect("a charge");
    d.check_observation(&Observation::RobotIn(Room::Lab)).expect("a room");
}
