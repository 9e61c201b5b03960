//! The converted problems: every one parses and passes the suite's check,
//! and the converter's output holds values read off the reference's files
//! by hand.

mod common;

use domain_deliver::{ClassId, Loc, ObjId, Problem};
use suite::Suite;

#[test]
fn every_converted_problem_parses_and_passes_the_check() {
    let all = common::all_problems();
    // 101 auto and 8 manual problems (the reference has no training set here).
    assert_eq!(all.iter().filter(|(n, _)| n.starts_with("auto/")).count(), 101);
    assert_eq!(all.iter().filter(|(n, _)| n.starts_with("manual/")).count(), 8);
    for (name, text) in &all {
        let summary =
            domain_deliver::DomainSuite.check(text, name).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(format!("{}/{}", name.split('/').next().unwrap_or(""), summary.name), *name);
        assert_eq!(summary.roots, text.matches("[[task]]").count(), "{name}");
        assert!(summary.roots >= 1, "{name}");
        assert_eq!(suite::domain_of(text), Ok(suite::DomainName::Deliver), "{name}");
    }
}

#[test]
fn a_file_of_another_domain_or_a_broken_one_is_refused_naming_it() {
    let text =
        common::text("auto/problem100").replace("domain = \"deliver\"", "domain = \"fetch\"");
    let e = domain_deliver::DomainSuite.check(&text, "x.toml").unwrap_err().to_string();
    assert!(e.contains("x.toml") && e.contains("domain"), "{e}");
    let text = common::text("auto/problem100").replace("at = 2\nbusy", "at = 77\nbusy");
    let e = domain_deliver::DomainSuite.check(&text, "y.toml").unwrap_err().to_string();
    assert_eq!(e, "y.toml: robot[0].at: location 77 is not on the map");
}

/// Values read by hand off the reference's
/// `domains/deliver/problems/auto/problem100_OF.py`.
#[test]
fn problem100_holds_what_the_reference_file_says() {
    let p = Problem::parse(&common::text("auto/problem100"), "auto/problem100").unwrap();
    assert_eq!(p.source, "domains/deliver/problems/auto/problem100_OF.py");
    // rv.LOCATIONS = [0, 1, 2, 3, 4, 5, 6, 200]; rv.SHIPPING_DOC = {rv.FACTORY1: 0}
    assert_eq!(p.map.locations, [0, 1, 2, 3, 4, 5, 6, 200].map(Loc));
    assert_eq!(p.shipping_doc, Loc(0));
    // GROUND_WEIGHTS (0, 5): 1, (5, 6): 8.324862737970296, (0, 6): 8.02085200477692:
    // the shortest 0 -> 6 is the direct road.
    assert_eq!(p.map.distance(Loc(0), Loc(6)), Some(8.02085200477692));
    // (0, 5): 1 and (2, 5): 6.246771259584574 give 0 -> 2 = 7.246771259584574.
    assert_eq!(p.map.distance(Loc(0), Loc(2)), Some(1.0 + 6.246771259584574));
    // rv.ROBOT_CAPACITY 'r3': 7.852320918582579; state.loc 'r3': 1
    assert_eq!(p.robots.len(), 5);
    assert_eq!(p.robots[3].capacity, 7.852320918582579);
    assert_eq!(p.start.robots[3].at, Loc(1));
    // rv.MACHINES = {'m0'}; state.loc 'm0': 5; state.numUses {'m0': 9}
    assert_eq!(p.machines[0].at, Loc(5));
    assert_eq!(p.start.machines[0].uses, 9);
    // rv.PALLETS = {'p0', 'p1', 'p2'}: p1 at 5
    assert_eq!(p.pallets.iter().map(|x| x.name.as_str()).collect::<Vec<_>>(), ["p0", "p1", "p2"]);
    assert_eq!(p.pallets[1].at, Some(Loc(5)));
    // OBJ_WEIGHT 'o2': 9.437170329293028, state.loc 'o2': 1; OBJ_CLASS type0 = [o0..o3]
    assert_eq!(p.objects[2].weight, 9.437170329293028);
    assert_eq!(p.start.objects[2].at, domain_deliver::Place::At(Loc(1)));
    assert_eq!(p.classes[0].objects, [0, 1, 2, 3].map(ObjId));
    // tasks = {1: [['orderStart', ['type0']]]}
    assert_eq!(p.tasks.len(), 1);
    assert_eq!((p.tasks[0].round, p.tasks[0].order.clone()), (1, vec![ClassId(0)]));
}

/// Values read by hand off `domains/deliver/problems/auto/problem12_OF.py`:
/// two orders, the second arriving in round 3.
#[test]
fn problem12_holds_what_the_reference_file_says() {
    let p = Problem::parse(&common::text("auto/problem12"), "auto/problem12").unwrap();
    // tasks = {1: [['orderStart', ['type0']]], 3: [['orderStart', ['type0']]]}
    assert_eq!(p.tasks.iter().map(|t| t.round).collect::<Vec<_>>(), [1, 3]);
    // four machines m0..m3 at 2, 1, 1, 3 with numUses 9, 8, 7, 9
    assert_eq!(p.machines.iter().map(|m| m.at).collect::<Vec<_>>(), [2, 1, 1, 3].map(Loc));
    assert_eq!(p.start.machines.iter().map(|m| m.uses).collect::<Vec<_>>(), [9, 8, 7, 9]);
    // ROBOT_CAPACITY 'r0': 7.66898197157909 == OBJ_WEIGHT 'o1' (so o1 is liftable)
    assert_eq!(p.robots[0].capacity, 7.66898197157909);
    assert_eq!(p.objects[1].weight, 7.66898197157909);
    // SHIPPING_DOC 1; r0 at 200; (1, 200): 2.1840209818791765
    assert_eq!(p.shipping_doc, Loc(1));
    assert_eq!(p.map.distance(Loc(200), Loc(1)), Some(2.1840209818791765));
    // COUNTER: 'wait': 5, 'moveRobot': 1 + dist, 'pickup': max(1, normal(4, 1))
    let c = &p.durations.counter;
    assert_eq!(c.wait, domain_deliver::problem::Duration::Fixed { seconds: 5.0 });
    assert_eq!(c.move_robot, domain_deliver::problem::Duration::PlusDistance { seconds: 1.0 });
    assert_eq!(
        c.pickup,
        domain_deliver::problem::Duration::Normal { mean: 4.0, sd: 1.0, min: Some(1.0) }
    );
}

/// Values read by hand off `domains/deliver/problems/manual/problem6_OF.py`,
/// whose pallet has no location.
#[test]
fn manual_problem6_holds_what_the_reference_file_says() {
    let p = Problem::parse(&common::text("manual/problem6"), "manual/problem6").unwrap();
    // rv.PALLETS = {'p1'}, and state.loc has no 'p1'
    assert_eq!(p.pallets.len(), 1);
    assert_eq!(p.pallets[0].at, None);
    // GROUND_WEIGHTS (5,6): 50; 4 -> 7 is 15 + 50 + 10
    assert_eq!(p.map.distance(Loc(4), Loc(7)), Some(75.0));
    // robots r1 at 8 (capacity 9), r2 at 1 (capacity 10); o1, o2 weigh 7, at 2 and 3
    assert_eq!(p.start.robots.iter().map(|r| r.at).collect::<Vec<_>>(), [Loc(8), Loc(1)]);
    assert_eq!(p.robots.iter().map(|r| r.capacity).collect::<Vec<_>>(), [9.0, 10.0]);
    assert_eq!(p.objects.iter().map(|o| o.weight).collect::<Vec<_>>(), [7.0, 7.0]);
    // OBJ_CLASS = {'type1': ['o1', 'o2']}; tasks = {1: [['orderStart', ['type1']]]}
    assert_eq!(p.classes[0].objects, [ObjId(0), ObjId(1)]);
    assert_eq!(p.tasks.len(), 1);
}
