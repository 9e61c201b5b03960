//! The converter's output for three problems, against values read by hand
//! off the reference's problem files (patras91/rae_release).

mod common;

use domain_explore::{Activity, Loc, Robot, Task, Thing, Where};

#[test]
fn auto_problem100_matches_the_reference_file() {
    // domains/explore/problems/auto/problem100_EE.py, read by hand:
    //   rv.LOCATIONS = ['base', 'z1', 'z2', 'z3', 'z4', 'z5', 'z6']
    //   rv.EDGES['z4'] = {'z3': 90, 'z5': 35}; 'z3' has no edge to 'z4'
    //   state.charge = {'UAV': 50, 'r1': 50, 'r2': 80}; data = {'UAV': 1, 'r1': 3, 'r2': 3}
    //   state.load['UAV'] = 'o1', state.pos['o1'] = 'UAV'; storm active
    //   tasks = {8: doActivities UAV [survey z3, survey base], 10: doActivities r1 [...]}
    let (text, _) = common::text("auto", "problem100");
    assert!(text.contains("source = \"domains/explore/problems/auto/problem100_EE.py\""));
    assert!(text.contains("{ from = \"z4\", to = \"z3\", length = 90 }"));
    assert!(!text.contains("{ from = \"z3\", to = \"z4\""));
    let p = common::problem("auto", "problem100");
    let t = &p.terrain;
    assert_eq!(t.locations, ["base", "z1", "z2", "z3", "z4", "z5", "z6"]);
    assert_eq!(t.robots, ["r1", "r2", "UAV"]);
    assert_eq!(p.storm, Some(true));
    let uav = Robot(2);
    assert_eq!(t.uav, Some(uav));
    assert_eq!(p.state.bot(uav).charge, 50.0);
    assert_eq!(p.state.bot(Robot(1)).charge, 80.0);
    assert_eq!(p.state.bot(Robot(0)).data, 3);
    assert_eq!(p.state.bot(uav).data, 1);
    let o1 = Thing(t.things.iter().position(|x| x == "o1").expect("o1") as u8);
    assert_eq!(p.state.bot(uav).load, Some(o1));
    assert_eq!(p.state.pos(o1), Where::With(uav));
    // base -> z4 is 40; z4 -> z3 is 90 directly, 140 back by base (z4 -> z5 -> z6 -> base -> z3).
    assert_eq!(t.distance(Loc(0), Loc(4)), Some(40.0));
    assert_eq!(t.distance(Loc(4), Loc(3)), Some(90.0));
    assert_eq!(t.durations.move_, 10.0);
    assert_eq!(t.durations.transfer_data, 1.0);
    assert_eq!(p.tasks.len(), 2);
    assert_eq!(
        p.tasks[0],
        (
            8.0,
            Task::DoActivities {
                robot: uav,
                activities: [(Activity::Survey, Loc(3)), (Activity::Survey, Loc(0))].into()
            }
        )
    );
    assert_eq!(p.tasks[1].0, 10.0);
    assert!(p.events.is_empty());
}

#[test]
fn manual_problem11_matches_the_reference_file() {
    // domains/explore/problems/manual/problem11_EE.py, read by hand:
    //   rv.LOCATIONS = ['base', 'z1', ..., 'z7']; rv.EDGES['base'] = {'z1': 15, 'z4': 15, 'z5': 35, 'z6': 35, 'z7': 35}
    //   state.loc = {'r1': 'base', 'UAV': 'base'}; charge 75 each; data 0 each; storm off
    //   tasks = {1: [['doActivities', 'UAV', [['survey', 'z1']]]]}; eventsEnv = {1: [alienSpotted, ['z2']]}
    let p = common::problem("manual", "problem11");
    let t = &p.terrain;
    assert_eq!(t.locations.len(), 8);
    assert_eq!(t.robots, ["r1", "UAV"]);
    assert_eq!(p.storm, Some(false));
    assert_eq!(t.distance(Loc(0), Loc(1)), Some(15.0));
    assert_eq!(t.distance(Loc(0), Loc(7)), Some(35.0));
    // z2 from base: by z1 (15 + 30), not by z4 and z3 (15 + 30 + 30).
    assert_eq!(t.route(Loc(0), Loc(2)), Some(&[Loc(1), Loc(2)][..]));
    assert_eq!(p.state.bot(Robot(1)).charge, 75.0);
    assert_eq!(
        p.tasks,
        vec![(
            1.0,
            Task::DoActivities { robot: Robot(1), activities: [(Activity::Survey, Loc(1))].into() }
        )]
    );
    assert_eq!(p.events, vec![(1.0, Task::AlienSpotted { at: Loc(2) })]);
}

#[test]
fn training_problem221_matches_the_reference_file() {
    // domains/explore/problems/training/problem221_EE.py, read by hand:
    //   the map of problem100 (7 locations, base -> z3 50, z3 -> base 50)
    //   state.charge = {'UAV': 80, 'r1': 80, 'r2': 80}; data = {'UAV': 3, 'r1': 3, 'r2': 1}
    //   every equipment and c1 at 'base', nobody loaded; storm off
    //   tasks at 7 (doActivities UAV), 9 (doActivities r1: sample z6, process z3, sample z1),
    //   10 (handleEmergency r2 'z4'); eventsEnv = {10: [alienSpotted, ['z2']]}
    let (text, _) = common::text("training", "problem221");
    let p = common::problem("training", "problem221");
    let t = &p.terrain;
    assert_eq!(t.locations, ["base", "z1", "z2", "z3", "z4", "z5", "z6"]);
    assert!(text.contains("{ from = \"z3\", to = \"base\", length = 50 }"));
    assert_eq!(p.storm, Some(false));
    let charges: Vec<f64> = p.state.robots.iter().map(|b| b.charge).collect();
    assert_eq!(charges, [80.0, 80.0, 80.0]);
    let data: Vec<u32> = p.state.robots.iter().map(|b| b.data).collect();
    assert_eq!(data, [3, 1, 3], "r1, r2, UAV");
    assert!(p.state.robots.iter().all(|b| b.load.is_none()));
    assert!(p.state.things.iter().all(|w| *w == Where::At(Loc(0))));
    let times: Vec<f64> = p.tasks.iter().map(|(at, _)| *at).collect();
    assert_eq!(times, [7.0, 9.0, 10.0]);
    assert_eq!(
        p.tasks[1].1,
        Task::DoActivities {
            robot: Robot(0),
            activities: [
                (Activity::Sample, Loc(6)),
                (Activity::Process, Loc(3)),
                (Activity::Sample, Loc(1))
            ]
            .into()
        }
    );
    assert_eq!(p.tasks[2].1, Task::HandleEmergency { robot: Robot(1), at: Loc(4) });
    assert_eq!(p.events, vec![(10.0, Task::AlienSpotted { at: Loc(2) })]);
}
