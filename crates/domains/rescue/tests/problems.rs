//! The converted problem files: all parse and pass the suite's check; three
//! are compared with values read off the reference's `.py` files by hand;
//! bad files are refused naming the file and the field; the converter's
//! output is the committed one.

mod common;

use domain_rescue::{
    Altitude, DomainSuite, Duration, Loc, LocStatus, PersonStatus, Point, Problem, Robot,
    RobotKind, RobotStatus, Task, Weather,
};
use suite::Suite;

#[test]
fn every_converted_problem_parses_and_passes_check() {
    let mut count = 0;
    for set in ["auto", "manual", "training"] {
        let names = common::names(set);
        assert!(!names.is_empty(), "{set} has problems");
        for name in names {
            let (text, origin) = common::text(set, &name);
            let summary = DomainSuite.check(&text, &origin).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(summary.name, name);
            assert_eq!(summary.roots, 1, "{origin}: every reference rescue problem has one task");
            // What the file builds passes the domain's checks of outside data.
            let p = common::problem(set, &name);
            let domain = domain_rescue::Rescue::new(p.map.clone());
            opmodel::Domain::check_state(&domain, &p.initial)
                .unwrap_or_else(|e| panic!("{origin}: {e:?}"));
            for (_, t) in &p.tasks {
                opmodel::Domain::check_task(&domain, t)
                    .unwrap_or_else(|e| panic!("{origin}: {e:?}"));
            }
            count += 1;
        }
    }
    // 96 auto, 18 manual, 96 training problems in the reference.
    assert_eq!(count, 210);
}

/// auto/problem19_SR.py, read by hand: w1 (7,24), w2 (24,11), p1 (22,30),
/// a1 (23,15); no medicine; a1 high; (22,30) has debris, clear weather;
/// obstacle (100,100); survey a1 (22,30) at 2; moves cost their distance.
#[test]
fn auto_problem19_holds_what_the_reference_file_says() {
    let p = common::problem("auto", "problem19");
    assert_eq!(p.source, "domains/rescue/problems/auto/problem19_SR.py");
    let names: Vec<_> = p.map.robots.iter().map(|r| (r.name.as_str(), r.kind)).collect();
    assert_eq!(
        names,
        [("w1", RobotKind::Wheeled), ("a1", RobotKind::Uav), ("w2", RobotKind::Wheeled)]
    );
    assert_eq!(p.initial.loc, [Loc(7, 24), Loc(23, 15), Loc(24, 11)]);
    assert_eq!(p.map.persons[0].at, Some(Loc(22, 30)));
    assert_eq!(p.initial.medicine, [0, 0, 0]);
    assert_eq!(
        p.initial.robot_status,
        [RobotStatus::Free, RobotStatus::Unknown, RobotStatus::Free]
    );
    assert_eq!(p.initial.altitude, [None, Some(Altitude::High), None]);
    assert_eq!(p.initial.person_real, [PersonStatus::Ok]);
    assert_eq!(p.initial.loc_real, [(Loc(22, 30), LocStatus::HasDebri)]);
    assert_eq!(p.map.weather, [(Loc(22, 30), Weather::Clear)]);
    assert_eq!(p.map.obstacles, [Point(100.0, 100.0)]);
    assert_eq!(p.map.wheeled, [Robot(0), Robot(2)]);
    assert_eq!(p.tasks, [(2.0, Task::Survey { robot: Robot(1), at: Loc(22, 30) })]);
    assert_eq!(p.map.counter.inspect_person, Some(Duration::Fixed(20.0)));
    assert!(matches!(p.map.counter.move_curved, Some(Duration::Distance(_))));
    // The file assigns DURATION.COUNTER twice and no DURATION.TIME.
    assert_eq!(p.map.time, None);
}

/// training/problem50_SR.py, by hand: w1 carries 5 units; p1 injured at
/// (5,30), which is clear and rainy; obstacle (13,22); survey at 1; it has
/// a DURATION.TIME table (fly 15).
#[test]
fn training_problem50_holds_what_the_reference_file_says() {
    let p = common::problem("training", "problem50");
    assert_eq!(p.initial.medicine, [5, 0, 0]);
    assert_eq!(p.initial.loc, [Loc(21, 13), Loc(25, 20), Loc(16, 16)]);
    assert_eq!(p.initial.person_real, [PersonStatus::Injured]);
    assert_eq!(p.initial.loc_real, [(Loc(5, 30), LocStatus::Clear)]);
    assert_eq!(p.map.weather, [(Loc(5, 30), Weather::Rainy)]);
    assert_eq!(p.map.obstacles, [Point(13.0, 22.0)]);
    assert_eq!(p.tasks, [(1.0, Task::Survey { robot: Robot(1), at: Loc(5, 30) })]);
    assert_eq!(p.map.time.as_ref().and_then(|t| t.fly), Some(Duration::Fixed(15.0)));
}

/// manual/problem10_SR.py, by hand: r1 (4,5) is wheeled but not in
/// WHEELEDROBOTS = {'w1', 'w2'} (a set; kept in the order written);
/// (5,5) really has debris, (1,1) is only in status; rescue r1 p1 at 1; no
/// captureImage entry in its tables.
#[test]
fn manual_problem10_holds_what_the_reference_file_says() {
    let p = common::problem("manual", "problem10");
    let names: Vec<_> = p.map.robots.iter().map(|r| r.name.as_str()).collect();
    assert_eq!(names, ["r1", "w1", "w2"]);
    assert_eq!(p.map.wheeled, [Robot(1), Robot(2)]);
    assert_eq!(p.initial.loc, [Loc(4, 5), Loc(1, 1), Loc(5, 5)]);
    assert_eq!(p.initial.loc_status, [(Loc(1, 1), LocStatus::Unknown)]);
    assert_eq!(p.initial.loc_real, [(Loc(5, 5), LocStatus::HasDebri)]);
    assert_eq!(p.initial.robot_status, [RobotStatus::Unknown; 3]);
    assert_eq!(p.tasks[0].1, Task::Rescue { robot: Robot(0), person: domain_rescue::Person(0) });
    assert_eq!(p.map.counter.capture_image, None);
    assert!(p.map.weather.is_empty());
}

fn refused(text: &str) -> String {
    Problem::parse(text, "bad.toml").expect_err("refused").to_string()
}

#[test]
fn bad_files_are_refused_naming_the_file_and_the_field() {
    let (good, _) = common::text("auto", "problem19");
    let e = refused(&good.replace("robot = \"a1\"", "robot = \"a9\""));
    assert!(e.starts_with("bad.toml: tasks[0].robot: no robot named \"a9\""), "{e}");
    let e = refused(&good.replace("domain = \"rescue\"", "domain = \"fetch\""));
    assert!(e.starts_with("bad.toml: domain:"), "{e}");
    let e = refused(&good.replace("weather = \"clear\"", "weather = \"sunny\""));
    assert!(e.starts_with("bad.toml: file:") && e.contains("sunny"), "{e}");
    let e =
        refused(&good.replace(
            "medicine = 0\nstatus = \"free\"",
            "medicine = 0\ncolour = 1\nstatus = \"free\"",
        ));
    assert!(e.contains("colour"), "unknown fields are refused: {e}");
    let e = refused(&good.replace("wheeled = [\"w1\", \"w2\"]", "wheeled = [\"w1\", \"a1\"]"));
    assert!(e.starts_with("bad.toml: map.wheeled[1]: \"a1\" is not a wheeled robot"), "{e}");
    let e = refused(&good.replace("fly = 15", "fly = \"distance\""));
    assert!(e.starts_with("bad.toml: durations.counter.fly:"), "{e}");
    let e = refused(&good.replace("person = \"p1\"", "person = \"p7\""));
    assert!(e.starts_with("bad.toml: locations[0].person:"), "{e}");
}

/// The converter, run again over the reference checkout, writes exactly the
/// committed files (when the checkout and a python3 are at hand).
#[test]
fn the_converter_reproduces_the_committed_files() {
    let reference = std::path::Path::new("/work/shared/reference-code/rae_release");
    let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../..");
    if !reference.is_dir() {
        eprintln!("no reference checkout at {}: converter not rerun", reference.display());
        return;
    }
    let out = std::env::temp_dir().join(format!("rescue-convert-{}", std::process::id()));
    let status = std::process::Command::new("python3")
        .arg(root.join("tools/reference/convert_rescue.py"))
        .arg(reference)
        .arg(&out)
        .output();
    let Ok(status) = status else {
        eprintln!("no python3: converter not rerun");
        return;
    };
    assert!(status.status.success(), "{}", String::from_utf8_lossy(&status.stderr));
    for set in ["auto", "manual", "training"] {
        for name in common::names(set) {
            let (committed, origin) = common::text(set, &name);
            let fresh = std::fs::read_to_string(out.join(set).join(format!("{name}.toml")))
                .expect("written");
            assert_eq!(fresh, committed, "{origin} differs from the converter's output");
        }
    }
    // A path that is not a checkout is refused.
    let refused = std::process::Command::new("python3")
        .arg(root.join("tools/reference/convert_rescue.py"))
        .arg(&out)
        .arg(out.join("x"))
        .output()
        .expect("python3 ran before");
    assert_eq!(refused.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&refused.stderr).contains("is not a rae_release checkout"));
    let _ = std::fs::remove_dir_all(&out);
}
