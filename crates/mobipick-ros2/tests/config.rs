//! The robot configuration: the shipped file, defaults for every scenario,
//! and errors that name the field and the line.

mod common;

use mobipick::{Command, Place, Pose, Robot, TableId};
use mobipick_ros2::config::{ConfigError, Timeout, COMMANDS};
use mobipick_ros2::RobotConfig;
use rae_ros2::ServerKind;

fn err(text: &str) -> String {
    match RobotConfig::parse(text, "robot.toml") {
        Ok(c) => panic!("accepted:\n{text}\nas {c:?}"),
        Err(e) => e.to_string(),
    }
}

fn err_resolving(text: &str) -> String {
    let cfg = RobotConfig::parse(text, "robot.toml").unwrap_or_else(|e| panic!("{e}"));
    match cfg.resolve(&common::trial_1_1().domain()) {
        Ok(c) => panic!("resolved:\n{text}\nas {c:?}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn the_shipped_file_is_the_default_for_every_scenario() {
    let path = common::root().join("ros2/robot.toml");
    let shipped = RobotConfig::load(&path).unwrap_or_else(|e| panic!("{e}"));
    let default = RobotConfig::default_config();
    for (name, sc) in common::scenarios() {
        let d = sc.domain();
        let a = shipped.resolve(&d).unwrap_or_else(|e| panic!("{name}: {e}"));
        let b = default.resolve(&d).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(a.servers, b.servers, "{name}");
        assert_eq!(a.places, b.places, "{name}");
        assert_eq!(a.platform_settings(), b.platform_settings(), "{name}");
        // Every place is the domain's own, every server where the defaults say.
        assert_eq!(b.places.len(), 1 + 2 * d.layout.tables.len(), "{name}");
        for (p, pose) in &b.places {
            assert_eq!(*pose, d.place_pose(*p), "{name}: {p:?}");
        }
        for c in COMMANDS {
            let s = &b.servers[c];
            let (server, kind) = match c {
                "move" => ("/mobipick/navigate_to_pose".to_string(), ServerKind::NavigateToPose),
                _ => (format!("/mobipick/{c}"), ServerKind::Command),
            };
            assert_eq!(
                (s.name.as_str(), s.kind, s.timeout),
                (server.as_str(), kind, None),
                "{name}"
            );
        }
        assert_eq!(b.server_list().len(), COMMANDS.len());
    }
    for (field, a, b) in [
        ("namespace", &shipped.namespace, &default.namespace),
        ("actor_namespace", &shipped.actor_namespace, &default.actor_namespace),
        ("frame", &shipped.frame, &default.frame),
    ] {
        assert_eq!(a, b, "{field}");
    }
    assert_eq!(
        (
            shipped.domain_id,
            shipped.wait_robot_s,
            shipped.discovery_timeout_s,
            shipped.use_sim_time
        ),
        (None, 10.0, 5.0, false)
    );
}

#[test]
fn settings_are_read() {
    let text = r#"
domain_id = 42
namespace = "/robots/mp1"
actor_namespace = "/actor"
wait_robot_s = 2.5
discovery_timeout_s = 1
use_sim_time = true
frame = "odom"

[servers.move]
action = "/nav/navigate_to_pose"
timeout_s = 300

[servers.grasp]
action = "skills"
timeout_s = "never"

[servers.place]
action = "skills"

[places]
start = { x = 1.0, y = -2.0 }
"base:table_2" = { x = 5.0, y = -4.0, yaw = 1.5 }
"#;
    let cfg = RobotConfig::parse(text, "robot.toml").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(cfg.domain_id(None).unwrap(), 42);
    assert_eq!(cfg.domain_id(Some(7)).unwrap(), 7, "the command line wins");
    let d = common::trial_1_1().domain();
    let r = cfg.resolve(&d).unwrap_or_else(|e| panic!("{e}"));
    let s = r.platform_settings();
    assert_eq!(
        (s.discovery_timeout_s, s.use_sim_time, s.events_namespace.as_str()),
        (1.0, true, "/actor")
    );
    assert_eq!(r.servers["move"].name, "/nav/navigate_to_pose");
    assert_eq!(r.servers["move"].timeout, Some(Timeout::After(300.0)));
    assert_eq!(r.servers["grasp"].name, "/robots/mp1/skills");
    assert_eq!(r.servers["grasp"].timeout, Some(Timeout::Never));
    assert_eq!(Timeout::Never.seconds(), opmodel::Seconds::NEVER);
    assert_eq!(r.servers["wait"].name, "/robots/mp1/wait");
    assert_eq!(r.commands_of("/robots/mp1/skills"), vec!["grasp", "place"]);
    assert_eq!(r.server_list().len(), COMMANDS.len() - 1, "grasp and place share a server");
    let robot = Robot(1);
    assert_eq!(r.server_of(&Command::Wait(robot, 3)).timeout, None, "the domain's");
    assert_eq!(r.place_pose(Place::Start), Some(Pose::new(1.0, -2.0, 0.0)));
    assert_eq!(r.place_pose(Place::Base(TableId(1))), Some(Pose::new(5.0, -4.0, 1.5)));
    assert_eq!(r.place_pose(Place::Scan(TableId(1))), Some(d.place_pose(Place::Scan(TableId(1)))));
    assert_eq!(r.place_pose(Place::Base(TableId(9))), None);
}

#[test]
fn out_of_range_values_name_field_and_line() {
    let text = "namespace = \"/mobipick\"\n\n[servers.grasp]\naction = \"grasp\"\ntimeout_s = -3\n";
    assert_eq!(
        err(text),
        r#"robot.toml:5: servers.grasp.timeout_s: -3 is out of range 0..=86400 (or "never")"#
    );
    assert_eq!(
        err("[servers.wait]\ntimeout_s = 1e6\n"),
        r#"robot.toml:2: servers.wait.timeout_s: 1e6 is out of range 0..=86400 (or "never")"#
    );
    assert_eq!(
        err("\nwait_robot_s = 4000\n"),
        "robot.toml:2: wait_robot_s: 4000 is out of range 0..=3600"
    );
    assert_eq!(
        err("discovery_timeout_s = 0\n"),
        "robot.toml:1: discovery_timeout_s: 0 is out of range 0.01..=3600"
    );
    assert_eq!(
        err("wait_robot_s = nan\n"),
        "robot.toml:1: wait_robot_s: nan is out of range 0..=3600"
    );
    assert_eq!(
        err("domain_id = 300\n"),
        "robot.toml:1: domain_id: 300 is not a ROS domain id (an integer 0..=232)"
    );
    assert_eq!(
        err("domain_id = 1.5\n"),
        "robot.toml:1: domain_id: 1.5 is not a ROS domain id (an integer 0..=232)"
    );
    assert_eq!(
        err("[places]\n\"base:table_1\" = { x = 2000.0, y = 0 }\n"),
        r#"robot.toml:2: places."base:table_1".x: 2000.0 is out of range -1000..=1000"#
    );
}

#[test]
fn wrong_types_name_field_and_line() {
    assert_eq!(
        err("[servers.grasp]\ntimeout_s = true\n"),
        r#"robot.toml:2: servers.grasp.timeout_s: expected a number of seconds (or "never"), found boolean"#
    );
    assert_eq!(
        err("[servers.grasp]\ntimeout_s = \"soon\"\n"),
        r#"robot.toml:2: servers.grasp.timeout_s: "soon" is not a number of seconds (or "never")"#
    );
    assert_eq!(
        err("use_sim_time = \"yes\"\n"),
        "robot.toml:1: use_sim_time: expected true or false, found string"
    );
    assert_eq!(err("frame = 3\n"), "robot.toml:1: frame: expected a string, found integer");
    assert_eq!(
        err("wait_robot_s = \"10\"\n"),
        "robot.toml:1: wait_robot_s: expected a number (s), found string"
    );
    assert_eq!(err("servers = 3\n"), "robot.toml:1: servers: must be a table, found integer");
    assert_eq!(
        err("[places]\nstart = [1, 2]\n"),
        "robot.toml:2: places.start: must be a table, found array"
    );
    let e = err("namespace = \"mobipick\"\n");
    assert_eq!(e, "robot.toml:1: namespace: `mobipick` must start with `/`");
    let e = err("[servers.place]\naction = \"place me\"\n");
    assert!(
        e.starts_with("robot.toml:2: servers.place.action: `place me` is not a ROS name"),
        "{e}"
    );
    let e = err("[servers.place]\naction = \"2place\"\n");
    assert!(e.starts_with("robot.toml:2: servers.place.action: `2place` is not a ROS name"), "{e}");
    assert_eq!(
        err("frame = \"my map\"\n"),
        r#"robot.toml:1: frame: `my map` is not a frame id (a word, e.g. "map")"#
    );
}

#[test]
fn unknown_fields_are_refused() {
    let e = err("namespace = \"/m\"\nspeed = 3\n");
    assert!(
        e.starts_with("robot.toml:2: speed: unknown field; expected one of: domain_id, namespace"),
        "{e}"
    );
    let e = err("[servers.grasp]\naction = \"grasp\"\ntimeout = 3\n");
    assert_eq!(
        e,
        "robot.toml:3: servers.grasp.timeout: unknown field; expected one of: action, timeout_s"
    );
    let e = err("[servers.fly]\naction = \"fly\"\n");
    assert!(
        e.starts_with(
            "robot.toml:1: servers.fly: unknown field; expected one of: move, read_current_pose"
        ),
        "{e}"
    );
    let e = err("[places]\nstart = { x = 0, y = 0, z = 1 }\n");
    assert_eq!(e, "robot.toml:2: places.start.z: unknown field; expected one of: x, y, yaw");
    let e = err("[places]\nhome = { x = 0, y = 0 }\n");
    assert_eq!(
        e,
        "robot.toml:2: places.home: is not `start`, `base:<table name>`, `scan:<table name>` or a declared side (`left:`, `right:`, `back:<table name>`)"
    );
    let e = err("[places]\n\"dock:table_1\" = { x = 0, y = 0 }\n");
    assert!(e.starts_with("robot.toml:2: places.\"dock:table_1\": is not"), "{e}");
    let e = err("[places]\n\n\"base:table_1\" = { x = 0 }\n");
    assert!(e.starts_with("robot.toml:3: places.\"base:table_1\".y: missing"), "{e}");
}

#[test]
fn unknown_tables_and_kind_clashes_are_refused_when_resolving() {
    let e = err_resolving(
        "# poses\n[places]\nstart = { x = 0, y = 0 }\n\"scan:table_9\" = { x = 1, y = 2 }\n",
    );
    assert_eq!(
        e,
        "robot.toml:4: places.\"scan:table_9\": no table named `table_9` in the scenario \
         (its tables: table_1, table_2, table_3, target_table)"
    );
    let e = err_resolving("[servers.move]\naction = \"grasp\"\n");
    assert_eq!(
        e,
        "robot.toml:2: servers.move.action: /mobipick/grasp is also the Command server of `grasp`: \
         one server has one action type"
    );
}

#[test]
fn syntax_errors_have_lines_and_files_are_named() {
    let e = err("namespace = \"/m\"\n\n[servers.grasp\n");
    assert!(e.starts_with("robot.toml:3: "), "{e}");
    let e = err("namespace = \"/m\"\nnamespace = \"/n\"\n");
    assert!(e.starts_with("robot.toml:2: "), "{e}");
    let missing = common::root().join("ros2/no-such-robot.toml");
    match RobotConfig::load(&missing) {
        Err(ConfigError::Io { file, .. }) => assert!(file.ends_with("no-such-robot.toml")),
        other => panic!("{other:?}"),
    }
    // A byte-order mark is not an error.
    assert!(RobotConfig::parse("\u{feff}frame = \"map\"\n", "robot.toml").is_ok());
}
