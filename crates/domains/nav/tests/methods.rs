//! The methods' instances in the reference's order, the cost table, the
//! heuristic, and a whole fetch acted on the world.

mod common;

use domain_nav::{Command, Door, Loc, Nav, Obj, Robot, Target, Task, AT_GOAL, NO_FREE_ROBOT};
use opmodel::{describe, instances, Domain, Seconds};

fn names(d: &Nav, task: &Task, s: &domain_nav::State) -> Vec<String> {
    instances(d, task, s).iter().map(|i| describe(d, i)).collect()
}

#[test]
fn instances_come_in_the_reference_order_with_the_helpers_the_task_carries() {
    let p = common::problem("auto", "problem1000");
    let d = Nav::new(p.map.clone());
    let doorway = Task::Doorway {
        robot: Robot(0),
        door: Door(1),
        to: Loc(1),
        helpers: vec![Robot(1), Robot(2)],
    };
    assert_eq!(
        names(&d, &doorway, &p.state),
        [
            "MoveThroughDoorway_Method1",
            "MoveThroughDoorway_Method3",
            "MoveThroughDoorway_Method4",
            "MoveThroughDoorway_Method2(Helper(Robot(1)))",
            "MoveThroughDoorway_Method2(Helper(Robot(2)))",
        ]
    );
    let unlatch = Task::Unlatch { robot: Robot(0), door: Door(0) };
    assert_eq!(names(&d, &unlatch, &p.state), ["Unlatch_Method1", "Unlatch_Method2"]);
    let recover = Task::Recover { robot: Robot(0), helpers: vec![Robot(2)] };
    assert_eq!(names(&d, &recover, &p.state), ["Recover_Method1(Helper(Robot(2)))"]);
    let fetch = Task::Fetch { robot: Robot(0), object: Obj(0), to: Loc(4) };
    assert_eq!(names(&d, &fetch, &p.state), ["Fetch_Method1"]);
}

#[test]
fn costs_are_the_counter_table_and_the_heuristic_is_h2() {
    let p = common::problem("manual", "problem3"); // move 10 in its table
    let d = Nav::new(p.map.clone());
    let mv = Command::Move { robot: Robot(0), from: Loc(1), to: Loc(2) };
    assert_eq!(d.cost(&mv, true), Some(Seconds(10.0)));
    assert_eq!(d.cost(&mv, false), None, "a failure books its time, or the rule's 20");
    let help = Command::HelpRobot { helper: Robot(1), robot: Robot(0) };
    assert_eq!(d.cost(&help, true), Some(Seconds(7.0)));
    assert_eq!(d.cost(&Command::Fail, false), None);
    // r1 at 1, r2 at 6: the path 1-2-4-6 has three steps.
    let to6 = Task::MoveTo { robot: Robot(0), to: Target::Loc(Loc(6)) };
    assert_eq!(d.heuristic(&to6, &to6, &p.state), 1.0 / 3.0);
    let here = Task::MoveTo { robot: Robot(1), to: Target::Loc(Loc(6)) };
    assert_eq!(d.heuristic(&here, &here, &p.state), AT_GOAL);
    let collision = Task::Collision { robot: Robot(0) };
    assert_eq!(d.heuristic(&collision, &collision, &p.state), 1.0);
    let mut busy = p.state.clone();
    busy.status = vec![domain_nav::Status::Busy; 2];
    assert_eq!(d.heuristic(&collision, &collision, &busy), NO_FREE_ROBOT);
}

#[test]
fn a_first_instance_fetch_goes_through_the_doorway_methods_in_order() {
    // auto/problem1005: r1 takes o1 at 2, moves to 3, and meets spring door
    // d1 to 4 with its load: Method1 and Method3 fail at once, Method4 puts
    // the object down, unlatches, takes it and fails to pass; Method2 sends
    // r2 over from 1 (through spring door d2) to hold d1.
    let p = common::problem("auto", "problem1005");
    let spec = suite::RunSpec { mode: rae::Mode::First, seed: 1, rules: suite::Rules::reference() };
    let (report, world) = domain_nav::run_problem(&p, &spec).expect("runs");
    assert_eq!(report.roots[0].outcome, Some(Ok(())));
    let kinds: Vec<&str> = world.log.iter().map(|(c, _)| c.name()).collect();
    assert_eq!(&kinds[..5], ["take", "move", "fail", "fail", "put"]);
    assert_eq!(kinds.last(), Some(&"releaseDoor"));
    let (last_pass, ok) = &world.log[world.log.len() - 2];
    assert_eq!(*last_pass, Command::PassDoor { robot: Robot(0), door: Door(0), to: Loc(4) });
    assert!(ok);
    assert_eq!(world.truth.loc[0], Loc(4));
    // The round clock: the task of key 2 makes its attempts fetch (round 2)
    // and moveTo (3); its take runs in round 4 and is answered in 5, as in
    // the reference.
    let take = &report.commands[0];
    assert_eq!((take.dispatched, take.ended), (Seconds(3.0), Some(Seconds(5.0))));
    // Failed commands book 20 under the reference's rules.
    let failed: Vec<f64> =
        report.roots[0].record.commands().filter(|c| !c.ok).map(|c| c.cost.0).collect();
    assert!(!failed.is_empty() && failed.iter().all(|c| *c == 20.0), "{failed:?}");
}
