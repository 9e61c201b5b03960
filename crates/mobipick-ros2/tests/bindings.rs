//! The bindings without ROS: every command → goal → the simulated robot's
//! decoding gives the command back; results and events become what the
//! in-process simulator reports.

mod common;

use mobipick::{Command, ObjId, Observation, Place, Pose, Robot, TableId, Task};
use mobipick_ros2::bindings::stamped;
use mobipick_ros2::{GoalDecoder, MobipickBindings, RobotConfig};
use rae::World;
use rae_ros2::msgs::{
    CommandGoal, CommandResult, NavigateToPoseFeedback, NavigateToPoseGoal, NavigateToPoseResult,
    ObjectSighting, PoseStamped,
};
use rae_ros2::{Bindings, EndStatus, Ended, Goal};
use simrobot::SimWorld;

/// A configuration that moves places and shares one server.
const MOVED: &str = r#"
namespace = "/robots/mp"
frame = "lab"
[servers.move]
action = "/nav2/navigate_to_pose"
[servers.grasp]
action = "arm"
timeout_s = 33
[servers.place]
action = "arm"
[places]
start = { x = 0.5, y = 0.25, yaw = 0.1 }
"base:table_1" = { x = 0.3, y = 2.9, yaw = 3.0 }
"#;

fn round_trip(cfg: &RobotConfig) {
    for (name, sc) in common::scenarios() {
        let d = sc.domain();
        let b = MobipickBindings::new(cfg, &d).unwrap_or_else(|e| panic!("{name}: {e}"));
        let dec = GoalDecoder { domain: &d, config: b.config() };
        let servers = b.servers();
        let commands = common::every_command(&d);
        for c in &commands {
            let goal = b.goal(c).unwrap_or_else(|e| panic!("{name}: {c:?}: {e}"));
            assert!(servers.contains(&goal.server()), "{name}: {c:?} goes to an unlisted server");
            let back = match &goal {
                Goal::Navigate { goal, .. } => {
                    let Command::Move(_, from, _) = *c else { panic!("{c:?} sent as a drive") };
                    assert_eq!(goal.pose.header.frame_id, cfg.frame);
                    dec.navigate(goal, from)
                }
                Goal::Command { server, goal } => dec.command(server, goal),
            };
            assert_eq!(back.as_ref(), Ok(c), "{name}: {c:?} came back as {back:?}");
        }
        assert!(commands.len() > 50, "{name}: {} commands", commands.len());
    }
}

#[test]
fn every_command_comes_back_from_its_goal_with_the_default_config() {
    round_trip(&RobotConfig::default_config());
}

#[test]
fn every_command_comes_back_from_its_goal_with_moved_places_and_shared_servers() {
    round_trip(&RobotConfig::parse(MOVED, "moved.toml").unwrap_or_else(|e| panic!("{e}")));
}

#[test]
fn goals_that_are_no_command_are_refused_saying_why() {
    let d = common::trial_1_1().domain();
    let b =
        MobipickBindings::new(&RobotConfig::default_config(), &d).unwrap_or_else(|e| panic!("{e}"));
    let dec = GoalDecoder { domain: &d, config: b.config() };
    let cmd = |name: &str, args: &str| CommandGoal { name: name.into(), args_json: args.into() };
    let why = |r: Result<Command, mobipick_ros2::Undecodable>| r.expect_err("refused").0;
    let e = why(dec.command("/mobipick/grasp", &cmd("fly", "[1]")));
    assert!(e.contains("'fly'") && e.contains("unknown name"), "{e}");
    let e = why(dec.command("/mobipick/grasp", &cmd("grasp", "[1, 0,")));
    assert!(e.contains("not JSON"), "{e}");
    let e = why(dec.command("/mobipick/grasp", &cmd("place", "[1, 0, 1]")));
    assert!(e.contains("does not go to /mobipick/grasp") && e.contains("/mobipick/place"), "{e}");
    let e = why(dec.command("/mobipick/grasp", &cmd("grasp", r#"[1, 40, {"Table": 0}]"#)));
    assert!(e.contains("does not fit the scenario"), "{e}");
    let e = why(dec.command("/mobipick/wait", &cmd("wait", "[2, 5]")));
    assert!(e.contains("no such robot"), "{e}");
    let nav = |x: f64, y: f64, yaw: f64, frame: &str| NavigateToPoseGoal {
        pose: PoseStamped::planar(frame, x, y, yaw),
        behavior_tree: String::new(),
    };
    let base = d.place_pose(Place::Base(TableId(0)));
    assert_eq!(
        dec.navigate(&nav(base.x + 0.03, base.y - 0.03, base.theta + 0.04, "map"), Place::Start),
        Ok(Command::Move(Robot(1), Place::Start, Place::Base(TableId(0))))
    );
    let e = why(dec.navigate(&nav(base.x + 0.2, base.y, base.theta, "map"), Place::Start));
    assert!(e.contains("no place of the layout") && e.contains("Base(TableId(0))"), "{e}");
    let e = why(dec.navigate(&nav(base.x, base.y, base.theta + 0.3, "map"), Place::Start));
    assert!(e.contains("no place of the layout"), "{e}");
    let e = why(dec.navigate(&nav(base.x, base.y, base.theta, "odom"), Place::Start));
    assert!(e.contains("frame `odom`"), "{e}");
    let e = why(dec.navigate(&nav(f64::NAN, base.y, base.theta, "map"), Place::Start));
    assert!(e.contains("not finite"), "{e}");
}

fn drive_end(status: EndStatus, error_code: u16, feedback: Option<Pose>) -> Ended {
    Ended::Navigate {
        status,
        result: NavigateToPoseResult { error_code, error_msg: String::new() },
        last_feedback: feedback.map(|p| NavigateToPoseFeedback {
            current_pose: stamped("map", p),
            ..NavigateToPoseFeedback::default()
        }),
    }
}

#[test]
fn drive_results_are_what_the_simulator_reports() {
    let sc = common::trial_1_1();
    let d = sc.domain();
    let b =
        MobipickBindings::new(&RobotConfig::default_config(), &d).unwrap_or_else(|e| panic!("{e}"));
    let r = d.robot;
    // The in-process world's report of a successful drive.
    let mut world = SimWorld::new(&sc, 5);
    let to = Place::Scan(TableId(1));
    let mv = Command::Move(r, Place::Start, to);
    let mut t = 0.0;
    let sim = loop {
        let took = world
            .start(rae::CommandId(t as u64), &mv, opmodel::Seconds(t))
            .expect("a drive ends")
            .0;
        let report = world.finish(
            rae::CommandId(t as u64),
            &mv,
            opmodel::Seconds(t),
            opmodel::Seconds(t + took),
        );
        t += took;
        if report.ok {
            break report.observations;
        }
    };
    let near = Pose::new(3.0, -1.0, 0.5);
    for fb in [None, Some(near)] {
        assert_eq!(b.ended(&mv, &drive_end(EndStatus::Succeeded, 0, fb)), Ok((true, sim.clone())));
    }
    // A failed drive: where the last feedback put the base, at no place.
    let failed = b.ended(&mv, &drive_end(EndStatus::Aborted, 9000, Some(near)));
    assert_eq!(failed, Ok((false, vec![Observation::Base(near, None)])));
    // Without feedback: the base pose last reported.
    let failed = b.ended(&mv, &drive_end(EndStatus::Aborted, 9000, None));
    assert_eq!(failed, Ok((false, vec![Observation::Base(near, None)])));
    let failed = b.ended(&mv, &drive_end(EndStatus::Succeeded, 9000, None));
    assert_eq!(failed.map(|x| x.0), Ok(false), "an error code is a failure");
    let wrong = Ended::Command { status: EndStatus::Succeeded, result: CommandResult::default() };
    assert!(b.ended(&mv, &wrong).is_err());
    let mut odd = drive_end(EndStatus::Aborted, 9000, Some(near));
    if let Ended::Navigate { last_feedback: Some(f), .. } = &mut odd {
        f.current_pose.header.frame_id = "odom".into();
    }
    assert!(b.ended(&mv, &odd).unwrap_err().0.contains("frame `odom`"));
    assert_eq!(b.timeout(&mv), None, "the domain's");
}

#[test]
fn command_results_carry_the_observations() {
    let d = common::trial_1_1().domain();
    let cfg = RobotConfig::parse(MOVED, "moved.toml").unwrap_or_else(|e| panic!("{e}"));
    let b = MobipickBindings::new(&cfg, &d).unwrap_or_else(|e| panic!("{e}"));
    let r = d.robot;
    let grasp = Command::Grasp(r, ObjId(1), mobipick::Surface::Table(TableId(1)));
    let obs = vec![Observation::Holding(Some(ObjId(1)))];
    let json = serde_json::to_string(&obs).unwrap();
    let end = |status, ok| Ended::Command {
        status,
        result: CommandResult { ok, observations_json: json.clone(), message: String::new() },
    };
    assert_eq!(b.ended(&grasp, &end(EndStatus::Succeeded, true)), Ok((true, obs.clone())));
    assert_eq!(b.ended(&grasp, &end(EndStatus::Aborted, false)), Ok((false, obs.clone())));
    assert_eq!(b.timeout(&grasp), Some(opmodel::Seconds(33.0)));
    let bad = Ended::Command {
        status: EndStatus::Succeeded,
        result: CommandResult {
            ok: true,
            observations_json: "[{\"Fly\": 1}]".into(),
            message: String::new(),
        },
    };
    assert!(b.ended(&grasp, &bad).is_err());
}

#[test]
fn estops_and_sightings_are_events_and_observations() {
    let sc = common::trial_1_1();
    let d = sc.domain();
    let b =
        MobipickBindings::new(&RobotConfig::default_config(), &d).unwrap_or_else(|e| panic!("{e}"));
    // As the in-process world's own e-stop events.
    let mut with_estop = sc.clone();
    with_estop.faults = vec![mobipick::Fault::EStop { at: 5.0, duration: 10.0 }];
    let mut world = SimWorld::new(&with_estop, 1);
    for engaged in [true, false] {
        let sim = world.take_event(opmodel::Seconds(5.0)).expect("two events");
        assert_eq!(b.estop(engaged), Ok(Some(sim)));
    }
    assert_eq!(b.estop(true).unwrap().unwrap().0, Task::EStopEngaged(d.robot));
    let seen = |object: &str, kind| ObjectSighting {
        kind,
        object: object.into(),
        pose: PoseStamped::planar("map", 6.1, -4.4, 0.3),
        fine: true,
    };
    let got = b.sighting(&seen("mustard", ObjectSighting::MOVED)).unwrap();
    let [Observation::Object(o, p, true)] = got.as_slice() else { panic!("{got:?}") };
    assert_eq!(*o, ObjId(2));
    assert!(
        (p.x - 6.1).abs() < 1e-12 && (p.y + 4.4).abs() < 1e-12 && (p.theta - 0.3).abs() < 1e-12
    );
    let e = b.sighting(&seen("banana", ObjectSighting::SEEN)).unwrap_err().0;
    assert!(e.contains("`banana`") && e.contains("mustard"), "{e}");
    assert!(b.sighting(&seen("mustard", 7)).is_err());
}
