//! The converted problem files: every one parses and passes the suite's
//! check; errors name the file and the field; and the converter's output
//! for three problems holds the values read by hand off the reference's
//! `.py` files.

mod common;

use domain_nav::{
    DomainSuite, DoorKind, DoorStatus, Load, Loc, Obj, Place, Problem, ProblemError, Robot, Status,
    Target, Task,
};
use suite::Suite;

#[test]
fn every_converted_problem_parses_and_passes_the_check() {
    let mut roots = 0;
    for (set, count) in [("auto", 228), ("manual", 12), ("training", 256)] {
        let files = common::files(set);
        assert_eq!(files.len(), count, "{set}: one TOML file per reference problem");
        for f in files {
            let text = std::fs::read_to_string(&f).expect("readable");
            let origin = f.display().to_string();
            let summary = DomainSuite.check(&text, &origin).unwrap_or_else(|e| panic!("{e}"));
            let stem = f.file_stem().and_then(|s| s.to_str()).expect("a file stem");
            assert_eq!(summary.name, stem, "{origin}");
            assert!(summary.roots >= 1, "{origin}: no tasks");
            let p = Problem::parse(&text, &origin).expect("checked above");
            assert_eq!(p.source, format!("domains/nav/problems/{set}/{stem}_SD.py"));
            roots += summary.roots;
        }
    }
    // 761 task lines in the sources' `tasks` dictionaries, less 19 that
    // repeat an arrival key in 18 files (Python keeps the last of them).
    assert_eq!(roots, 742);
}

#[test]
fn errors_name_the_file_and_the_field() {
    let good = common::text("auto", "problem1000");
    let origin = "auto/problem1000.toml";
    let bad_robot = good.replacen("robot = \"r1\"", "robot = \"r9\"", 1);
    let e = Problem::parse(&bad_robot, origin).unwrap_err();
    assert!(matches!(&e, ProblemError::Invalid { field, .. } if field == "tasks[0].robot"), "{e}");
    assert!(e.to_string().starts_with(origin) && e.to_string().contains("r9"), "{e}");

    let unknown = good.replacen("[map]", "[map]\ncolour = \"red\"", 1);
    let e = Problem::parse(&unknown, origin).unwrap_err();
    assert!(matches!(e, ProblemError::Parse { .. }), "{e}");
    assert!(e.to_string().contains(origin) && e.to_string().contains("colour"), "{e}");

    let other = good.replacen("domain = \"nav\"", "domain = \"fetch\"", 1);
    let e = DomainSuite.check(&other, origin).unwrap_err();
    assert!(e.to_string().contains("domain") && e.to_string().contains(origin), "{e}");

    let off_map = good.replacen("loc = { r1 = 2,", "loc = { r1 = 9,", 1);
    let e = Problem::parse(&off_map, origin).unwrap_err();
    assert!(e.to_string().contains("state.loc.r1") && e.to_string().contains('9'), "{e}");

    let no_edges = good.replacen("[[map.edges]]\nat = 1\nto = [2]\n", "", 1);
    let e = Problem::parse(&no_edges, origin).unwrap_err();
    assert!(e.to_string().contains("map.edges") && e.to_string().contains("location 1"), "{e}");
}

/// Read by hand off `domains/nav/problems/auto/problem1000_SD.py`:
/// `DURATION.COUNTER` move 7, unlatch1 5; `rv.LOCATIONS = [1, 2, 3, 4]`,
/// `rv.DOORLOCATIONS = {(3, 4): 'd1', (1, 2): 'd2'}`, both doors spring,
/// robots r1 r2 r3 at 2, 1, 3, all free, `pos = {'o1': 1}`, and
/// `tasks = {5: [['fetch', 'r1', 'o1', 4]], 6: [['collision', 'r1']]}`.
#[test]
fn auto_problem1000_holds_what_its_source_says() {
    let p = common::problem("auto", "problem1000");
    assert_eq!(p.map.durations.r#move, 7.0);
    assert_eq!(p.map.durations.unlatch1, 5.0);
    assert_eq!(p.map.durations.help_robot, 7.0, "absent: the reference's 7");
    assert_eq!(p.map.locations, [1, 2, 3, 4].map(Loc).to_vec());
    assert_eq!(p.map.door_between(Loc(4), Loc(3)), Some(domain_nav::Door(0)));
    assert_eq!(p.map.doors[1], "d2");
    assert_eq!(p.map.door_between(Loc(1), Loc(2)), Some(domain_nav::Door(1)));
    assert_eq!(p.map.door_types, vec![DoorKind::Spring, DoorKind::Spring]);
    assert_eq!(p.map.robots, ["r1", "r2", "r3"]);
    assert_eq!(p.state.loc, [2, 1, 3].map(Loc).to_vec());
    assert_eq!(p.state.status, vec![Status::Free; 3]);
    assert_eq!(p.state.load, vec![Load::Nil; 3]);
    assert_eq!(p.state.pos, vec![Place::At(Loc(1))]);
    assert_eq!(p.state.door_type, vec![DoorKind::Unknown; 2]);
    let tasks: Vec<(u32, Task)> = p.tasks.iter().map(|a| (a.at, a.task.clone())).collect();
    assert_eq!(
        tasks,
        vec![
            (5, Task::Fetch { robot: Robot(0), object: Obj(0), to: Loc(4) }),
            (6, Task::Collision { robot: Robot(0) }),
        ]
    );
}

/// Read by hand off `domains/nav/problems/manual/problem3_SD.py`: move 10;
/// seven locations, `rv.EDGES[6] = [5, 7, 4]`; `(7, 4): 'd4'` is a door on
/// no edge; robots r1 at 1 and r2 at 6; `pos = {'o1': 7, 'o2': 5}`;
/// `tasks = {1: [['moveTo', 'r1', 6]], 5: [['moveTo', 'r2', 1]]}`; no
/// `state.status` in the file (so every robot free).
#[test]
fn manual_problem3_holds_what_its_source_says() {
    let p = common::problem("manual", "problem3");
    assert_eq!(p.map.durations.r#move, 10.0);
    assert_eq!(p.map.locations.len(), 7);
    assert_eq!(p.map.neighbours(Loc(6)), [5, 7, 4].map(Loc));
    assert_eq!(p.map.doors[3], "d4");
    assert_eq!(p.map.door_between(Loc(4), Loc(7)), Some(domain_nav::Door(3)));
    assert_eq!(p.map.door_between(Loc(4), Loc(6)), None);
    assert_eq!(p.state.loc, vec![Loc(1), Loc(6)]);
    assert_eq!(p.map.objects, ["o1", "o2"]);
    assert_eq!(p.state.pos, vec![Place::At(Loc(7)), Place::At(Loc(5))]);
    assert_eq!(p.state.status, vec![Status::Free; 2]);
    assert_eq!(p.state.door_status, vec![DoorStatus::Closed; 5]);
    let tasks: Vec<(u32, Task)> = p.tasks.iter().map(|a| (a.at, a.task.clone())).collect();
    assert_eq!(
        tasks,
        vec![
            (1, Task::MoveTo { robot: Robot(0), to: Target::Loc(Loc(6)) }),
            (5, Task::MoveTo { robot: Robot(1), to: Target::Loc(Loc(1)) }),
        ]
    );
}

/// Read by hand off `domains/nav/problems/auto/problem11_SD.py`:
/// `rv.EDGES = {1: [2, 3], 2: [1, 4], 3: [1], 4: [2]}`,
/// `rv.DOORLOCATIONS = {(2, 4): 'd1', (1, 3): 'd2'}`, both ordinary; r1 and
/// r2 at 2; `pos = {'o1': 2, 'o2': 4}`;
/// `tasks = {1: [['moveTo', 'r2', 4]], 5: [['moveTo', 'r2', 3]]}`.
#[test]
fn auto_problem11_holds_what_its_source_says() {
    let p = common::problem("auto", "problem11");
    assert_eq!(p.map.neighbours(Loc(1)), [2, 3].map(Loc));
    assert_eq!(p.map.neighbours(Loc(3)), [Loc(1)]);
    assert_eq!(p.map.door_between(Loc(4), Loc(2)), Some(domain_nav::Door(0)));
    assert_eq!(p.map.door_between(Loc(3), Loc(1)), Some(domain_nav::Door(1)));
    assert_eq!(p.map.door_types, vec![DoorKind::Ordinary, DoorKind::Ordinary]);
    assert_eq!(p.state.loc, vec![Loc(2), Loc(2)]);
    assert_eq!(p.state.pos, vec![Place::At(Loc(2)), Place::At(Loc(4))]);
    assert_eq!(p.tasks.iter().map(|a| a.at).collect::<Vec<_>>(), vec![1, 5]);
    assert_eq!(p.tasks[1].task, Task::MoveTo { robot: Robot(1), to: Target::Loc(Loc(3)) });
    // The route from 2 to 3 goes through 1 and door d2.
    assert_eq!(p.map.path(Loc(2), Loc(3)), Some(vec![Loc(1), Loc(3)]));
}
