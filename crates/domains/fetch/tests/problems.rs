//! Every converted problem parses and checks; the model's contract holds on
//! a dozen varied ones; the converter's output agrees with values read off
//! the reference's files by hand.

mod common;

use domain_fetch::{Clock, DomainSuite, Fetch, Loc, Pos, Problem, Robot, Task, Thing};
use opmodel::testkit::check_domain;
use opmodel::Utility;
use std::sync::Arc;
use suite::Suite;

#[test]
fn every_converted_problem_parses_and_passes_the_check() {
    let files = common::all_files();
    // 123 auto, 25 manual, 123 training, 147 auto_AIJ (one empty file skipped).
    assert_eq!(files.len(), 418);
    for (id, text) in &files {
        let summary = DomainSuite.check(text, id).unwrap_or_else(|e| panic!("{e}"));
        let name = id.rsplit('/').next().expect("set/name");
        assert_eq!(summary.name, name, "{id}");
        let p = domain_fetch::parse(text, id).expect("checked above");
        assert_eq!(summary.roots, p.tasks.len());
        assert!(summary.roots >= 1, "{id} has no task");
        assert!(p.source.starts_with("domains/fetch/problems/"), "{id}");
        // The search of every problem can reach every location from the start.
        for r in &p.initial.robots {
            for &l in &p.map.locations {
                assert!(
                    p.map.distance(r.loc, l).is_some(),
                    "{id}: {} cannot reach {}",
                    r.loc.0,
                    l.0
                );
            }
        }
    }
}

#[test]
fn a_file_of_another_domain_or_with_a_bad_id_is_refused_naming_the_field() {
    let text = common::text("auto/problem1");
    let e = DomainSuite
        .check(&text.replace("domain = \"fetch\"", "domain = \"nav\""), "x.toml")
        .unwrap_err();
    assert_eq!(e.to_string(), "x.toml: domain: is \"nav\", not \"fetch\"");
    let e =
        DomainSuite.check(&text.replace("robot = \"r1\"", "robot = \"r9\""), "x.toml").unwrap_err();
    assert!(e.to_string().starts_with("x.toml: task[0].robot: no robot \"r9\""), "{e}");
    let e = DomainSuite.check(&text.replace("loc = 1", "loc = 12"), "x.toml").unwrap_err();
    assert_eq!(e.to_string(), "x.toml: robot[0].loc: no location 12");
}

fn roots_of(p: &Problem) -> Vec<(Task, domain_fetch::State)> {
    p.tasks.iter().map(|a| (a.task.clone(), p.initial.clone())).collect()
}

#[test]
fn the_replay_contract_holds_on_a_dozen_problems_on_both_clocks() {
    let mut tasks_seen = 0;
    for (k, id) in common::SAMPLE.iter().enumerate() {
        let p = common::problem(id);
        for clock in [Clock::Seconds, Clock::Steps] {
            let d = Fetch::with_clock(p.clone(), clock);
            let c = check_domain(&d, &Utility::efficiency(), &roots_of(&p), 40, k as u64)
                .unwrap_or_else(|broken| panic!("{id}: {broken}"));
            assert_eq!(c.runs, 40 * p.tasks.len());
            assert!(c.entries > 40 * p.tasks.len() * 3, "{id}: only {} entries", c.entries);
            tasks_seen = tasks_seen.max(c.tasks);
        }
    }
    // fetch, search, recharge, moveTo and nonEmergencyMove at least, over
    // their arguments: many distinct tasks in one problem.
    assert!(tasks_seen > 10, "{tasks_seen} distinct tasks");
}

#[test]
fn the_replay_contract_holds_where_a_second_robot_carries_the_charger() {
    // auto/problem100: c1 is with r2, so Recharge_Method1 makes r2 put it
    // down and take it back.
    let p = common::problem("auto/problem100");
    assert_eq!(p.initial.pos[p.charger.0 as usize], Pos::With(Robot(1)));
    let d = Fetch::new(p.clone());
    let c = check_domain(&d, &Utility::efficiency(), &roots_of(&p), 200, 9)
        .unwrap_or_else(|b| panic!("{b}"));
    assert!(c.entries > 2_000 && c.tasks > 5, "{c:?}");
}

// Hand-checked conversions: each value below was read off the reference's
// .py file (rae_release, domains/fetch/problems/...) by eye, not from our output.

#[test]
fn auto_problem100_as_its_file_gives_it() {
    // auto/problem100_fetch.py: DURATION.COUNTER put 5, charge 10,
    // moveToEmergency 20, wait 10; rv.LOCATIONS 1..10, EDGES 4: [5, 3, 6, 7];
    // ROBOTS r1, r2; loc r1 2, r2 1; charge r1 2, r2 3; pos c1 'r2', o1 5;
    // containers 5: ['o1']; tasks {2: [['fetch', 'r1', 'o1']]}.
    let p = common::problem("auto/problem100");
    assert_eq!(p.source, "domains/fetch/problems/auto/problem100_fetch.py");
    assert_eq!(
        (p.counter.put, p.counter.charge, p.counter.move_to_emergency, p.counter.wait),
        (5.0, 10.0, 20.0, 10.0)
    );
    assert_eq!(p.map.locations, (1..=10).map(Loc).collect::<Vec<_>>());
    assert_eq!(p.map.edges[3], vec![Loc(5), Loc(3), Loc(6), Loc(7)]);
    assert_eq!(p.robot_names, ["r1", "r2"]);
    assert_eq!((p.initial.robots[0].loc, p.initial.robots[1].loc), (Loc(2), Loc(1)));
    assert_eq!((p.initial.robots[0].charge, p.initial.robots[1].charge), (2, 3));
    let c1 = p.thing_names.iter().position(|n| n == "c1").expect("c1");
    let o1 = p.thing_names.iter().position(|n| n == "o1").expect("o1");
    assert_eq!(p.initial.pos[c1], Pos::With(Robot(1)));
    assert_eq!(p.initial.pos[o1], Pos::At(Loc(5)));
    assert_eq!(p.containers[4], Some(vec![Thing(o1 as u8)]));
    assert_eq!(p.tasks.len(), 1);
    assert_eq!(p.tasks[0].at, 2.0);
    assert_eq!(p.tasks[0].task, Task::Fetch { r: Robot(0), o: Thing(o1 as u8) });
}

#[test]
fn manual_problem20_as_its_file_gives_it() {
    // manual/problem20_CR.py (old layout, ResetState): COUNTER
    // addressEmergency 15, moveToEmergency 10; OBJECTS {'o1','o2','o3'} (a
    // set: written sorted); load r2 'o3', pos o3 'r2', c1 4; tasks given
    // bare: 1: fetch r1 o1, 2: fetch r2 o2, 3: emergency r1 5 1.
    let p = common::problem("manual/problem20");
    assert_eq!((p.counter.address_emergency, p.counter.move_to_emergency), (15.0, 10.0));
    let names: Vec<&str> = p.objects.iter().map(|t| p.thing_names[t.0 as usize].as_str()).collect();
    assert_eq!(names, ["o1", "o2", "o3"]);
    let o3 = Thing(p.thing_names.iter().position(|n| n == "o3").expect("o3") as u8);
    assert_eq!(p.initial.robots[1].load, Some(o3));
    assert_eq!(p.initial.pos[o3.0 as usize], Pos::With(Robot(1)));
    assert_eq!(p.initial.pos[p.charger.0 as usize], Pos::At(Loc(4)));
    let kinds: Vec<(f64, &Task)> = p.tasks.iter().map(|a| (a.at, &a.task)).collect();
    assert_eq!(kinds.len(), 3);
    assert_eq!(kinds[2], (3.0, &Task::Emergency { r: Robot(0), l: Loc(5), i: 1 }));
    assert!(matches!(kinds[1], (2.0, Task::Fetch { r: Robot(1), .. })));
}

#[test]
fn auto_aij_problem1120_as_its_file_gives_it() {
    // auto_AIJ/problem1120_CR.py (decompiled): every DURATION entry 2;
    // EDGES {1: [2, 3], 2: [1, 4], 3: [1, 4], 4: [2, 3]}; loc r1 3, charge
    // r1 2; containers 2: ['o1']; tasks {7: fetch r1 o1, 9: emergency r1 2 1}.
    let p = common::problem("auto_AIJ/problem1120");
    assert_eq!(p.counter.mv, 2.0);
    assert_eq!(p.time.address_emergency, 2.0);
    assert_eq!(
        p.map.edges,
        vec![
            vec![Loc(2), Loc(3)],
            vec![Loc(1), Loc(4)],
            vec![Loc(1), Loc(4)],
            vec![Loc(2), Loc(3)]
        ]
    );
    assert_eq!((p.initial.robots[0].loc, p.initial.robots[0].charge), (Loc(3), 2));
    assert_eq!(p.map.distance(Loc(3), Loc(2)), Some(2));
    assert_eq!(p.containers[1].as_ref().map(Vec::len), Some(1));
    assert_eq!(p.tasks.iter().map(|a| a.at).collect::<Vec<_>>(), [7.0, 9.0]);
    assert_eq!(p.tasks[1].task, Task::Emergency { r: Robot(0), l: Loc(2), i: 1 });
}

#[test]
fn a_location_without_a_containers_entry_is_kept_as_such() {
    // manual/problem16_CR.py: state.containers has no key 7.
    let p: Arc<Problem> = common::problem("manual/problem16");
    assert_eq!(p.containers[6], None);
    assert_eq!(p.containers[7].as_ref().map(Vec::len), Some(2));
}
