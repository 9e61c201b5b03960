//! The replay contract on varied problems, the method order, the heuristic,
//! and the world's reports against the models.

mod common;

use domain_explore::{Activity, Explore, Field, Loc, Pace, Robot, Task, NO_PENALTY};
use opmodel::{describe, instances, testkit, Rng, Utility};

/// Twelve problems: both generated maps and the third, storms on and off,
/// one and two activity tasks, emergencies, and the manual problems' other
/// root tasks (flyTo, moveTo, getEquipment, depositData, handleEmergency by the UAV).
const VARIED: [(&str, &str); 12] = [
    ("auto", "problem1"),
    ("auto", "problem2"),
    ("auto", "problem100"),
    ("auto", "problem110"),
    ("auto", "problem172"),
    ("auto", "problem188"),
    ("training", "problem221"),
    ("training", "problem341"),
    ("manual", "problem21"),
    ("manual", "problem25"),
    ("manual", "problem23"),
    ("manual", "problem31"),
];

#[test]
fn every_body_replays_its_record_on_a_dozen_varied_problems() {
    let mut entries = 0;
    let mut tasks = 0;
    for (set, name) in VARIED {
        let p = common::problem(set, name);
        let d = Explore::new(p.terrain.clone());
        let roots: Vec<_> = p.tasks.iter().map(|(_, t)| (t.clone(), p.state.clone())).collect();
        let c = testkit::check_domain(&d, &Utility::efficiency(), &roots, 60, 7)
            .unwrap_or_else(|broken| panic!("{set}/{name}: {broken}"));
        assert_eq!(c.runs, 60 * roots.len());
        entries += c.entries;
        tasks += c.tasks;
    }
    // Runs get deep into the methods, not stopped at their first step.
    assert!(entries > 40_000, "{entries} entries");
    assert!(tasks > 170, "{tasks} distinct tasks");
}

fn names(d: &Explore, t: &Task, p: &domain_explore::Problem) -> Vec<String> {
    instances(d, t, &p.state).iter().map(|i| describe(d, i)).collect()
}

#[test]
fn instances_come_in_the_references_declaration_order() {
    let p = common::problem("auto", "problem110");
    let d = Explore::new(p.terrain.clone());
    let r = Robot(0);
    let acts = Task::DoActivities { robot: r, activities: [(Activity::Process, Loc(3))].into() };
    assert_eq!(
        names(&d, &acts, &p),
        ["DoActivities_Method1", "DoActivities_Method2", "DoActivities_Method3"]
    );
    let em = Task::HandleEmergency { robot: r, at: Loc(1) };
    assert_eq!(
        names(&d, &em, &p),
        ["HandleEmergency_Method2", "HandleEmergency_Method1", "HandleEmergency_Method3"]
    );
    let eq = Task::GetEquipment { robot: r, activity: Activity::Survey };
    assert_eq!(
        names(&d, &eq, &p),
        ["GetEquipment_Method1", "GetEquipment_Method2", "GetEquipment_Method3"]
    );
    assert_eq!(
        names(&d, &Task::Recharge { robot: r }, &p),
        ["Recharge_Method1", "Recharge_Method2"]
    );
    assert_eq!(
        names(&d, &Task::DepositData { robot: r }, &p),
        ["DepositData_Method1", "DepositData_Method2"]
    );
    assert_eq!(
        names(&d, &Task::FlyTo { robot: r, to: Loc(1) }, &p),
        ["FlyTo_Method1", "FlyTo_Method2"]
    );
    assert_eq!(names(&d, &Task::MoveTo { robot: r, to: Loc(1) }, &p), ["MoveTo_Method1"]);
}

#[test]
fn the_heuristic_is_one_over_the_distances_left_from_the_root_robot() {
    // problem100's map: base -> z1 50, base -> z3 50, base -> z4 40.
    let p = common::problem("auto", "problem100");
    let d = Explore::new(p.terrain.clone());
    let uav = Robot(2);
    let root = Task::DoActivities {
        robot: uav,
        activities: [(Activity::Survey, Loc(1)), (Activity::Survey, Loc(4))].into(),
    };
    assert!((d.h2(&root, &p.state) - 1.0 / 90.0).abs() < 1e-12);
    let em = Task::HandleEmergency { robot: uav, at: Loc(3) };
    assert!((d.h2(&em, &p.state) - 1.0 / 50.0).abs() < 1e-12);
    let here = Task::HandleEmergency { robot: uav, at: Loc(0) };
    assert_eq!(d.h2(&here, &p.state), NO_PENALTY, "the reference's infinity");
    assert_eq!(d.h2(&Task::Recharge { robot: uav }, &p.state), 0.0, "no heuristic declared");
    // Combined with the efficiency earned, the stand-in for infinity leaves it.
    let e = Utility::efficiency();
    let earned = opmodel::Earned { cost: opmodel::Seconds(20.0), ..Default::default() };
    assert!((e.value_with_heuristic(&earned, NO_PENALTY) - 0.05).abs() < 1e-9);
}

#[test]
fn the_world_reports_every_change_the_models_make() {
    for (set, name) in [
        ("auto", "problem110"),
        ("auto", "problem172"),
        ("training", "problem221"),
        ("manual", "problem25"),
    ] {
        let p = common::problem(set, name);
        let d = Explore::new(p.terrain.clone());
        for seed in 0..4 {
            let mut world = Field::new(
                p.terrain.clone(),
                p.state.clone(),
                p.storm,
                vec![],
                Pace::Durations,
                Rng::seed(seed),
            );
            let roots: Vec<Task> = p.tasks.iter().map(|(_, t)| t.clone()).collect();
            let check = rae::WorldCheck { seed, ..Default::default() };
            let r = rae::check_world(&d, &mut world, &roots, p.state.clone(), &check)
                .unwrap_or_else(|e| panic!("{set}/{name}: {e}"));
            assert!(r.gaps.is_empty(), "{set}/{name}: {:?}", r.gaps);
            // The world differs from the model only in its flights' odds.
            assert!(
                r.compared * 10 >= r.commands * 9,
                "{set}/{name}: {} of {}",
                r.compared,
                r.commands
            );
        }
    }
}
