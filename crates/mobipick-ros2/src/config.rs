//! The robot configuration (`ros2/robot.toml`): where Mobipick's action
//! servers are, how long each command may take, the poses of the places the
//! base drives to, and the ROS settings of the actor. Checked field by field
//! like the scenarios: unknown fields are refused and every error names the
//! field and its line.

use mobipick::{Command, Mobipick, Place, Pose, Side, TableId};
use opmodel::Seconds;
use rae_ros2::{PlatformSettings, Ros2Error, Server, ServerKind};
use std::collections::BTreeMap;
use std::path::Path;
use thiserror::Error;

mod parse;

/// Every Mobipick command's name, as `rae_ros2::names::snake` spells its variant.
pub const COMMANDS: [&str; 9] = [
    "move",
    "read_current_pose",
    "grasp",
    "perceive_table",
    "move_arm_to_pose",
    "set_arm_joints",
    "place",
    "store_object",
    "wait",
];

/// The name of a command's variant (one of [`COMMANDS`]).
pub fn command_name(c: &Command) -> &'static str {
    match c {
        Command::Move(..) => "move",
        Command::ReadCurrentPose(..) => "read_current_pose",
        Command::Grasp(..) => "grasp",
        Command::PerceiveTable(..) => "perceive_table",
        Command::MoveArmToPose(..) => "move_arm_to_pose",
        Command::SetArmJoints(..) => "set_arm_joints",
        Command::Place(..) => "place",
        Command::StoreObject(..) => "store_object",
        Command::Wait(..) => "wait",
    }
}

/// The server kind a command's goals take: drives go to Nav2's
/// `NavigateToPose`, everything else to the generic `Command`.
pub fn kind_of(command: &str) -> ServerKind {
    if command == "move" {
        ServerKind::NavigateToPose
    } else {
        ServerKind::Command
    }
}

/// The longest timeout a server may be given, s (a day).
pub const MAX_TIMEOUT_S: f64 = 86_400.0;

/// A robot configuration could not be used.
#[derive(Debug, Error)]
pub enum ConfigError {
    /// The file could not be read.
    #[error("{file}: {cause}")]
    Io {
        /// The file.
        file: String,
        /// Why (shown in the message, so not a `source` to repeat).
        cause: std::io::Error,
    },
    /// The file is not TOML.
    #[error("{file}:{line}: {message}")]
    Syntax {
        /// The file.
        file: String,
        /// The line (1-based; 0 if unknown).
        line: usize,
        /// What the parser said.
        message: String,
    },
    /// A field is unknown, of the wrong type, or its value makes no sense.
    #[error("{file}:{line}: {field}: {message}")]
    Invalid {
        /// The file.
        file: String,
        /// The field's line (1-based; 0 for a built-in default).
        line: usize,
        /// The field, as a path (`servers.grasp.timeout_s`).
        field: String,
        /// What is wrong with it.
        message: String,
    },
}

/// How long the actor waits for a command before giving up on it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Timeout {
    /// This many seconds (on the actor's clock).
    After(f64),
    /// For ever: the command only ends when the robot says so.
    Never,
}

impl Timeout {
    /// As the actor's seconds.
    pub fn seconds(self) -> Seconds {
        match self {
            Timeout::After(s) => Seconds(s),
            Timeout::Never => Seconds::NEVER,
        }
    }
}

/// One `[servers.<command>]` section.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ServerSetting {
    /// The action server's name; a relative name is under `namespace`
    /// (`None`: `navigate_to_pose` for `move`, the command's own name otherwise).
    pub action: Option<String>,
    /// The timeout (`None`: the domain's for that command).
    pub timeout: Option<Timeout>,
}

/// One entry of `[places]`: a place's pose in the map frame.
#[derive(Clone, Debug, PartialEq)]
pub struct PlaceSetting {
    /// The key as written: `start`, `base:<table>` or `scan:<table>`.
    pub key: String,
    /// The pose (`theta` is the `yaw` field, radians).
    pub pose: Pose,
}

/// The robot configuration as read (not yet resolved against a scenario).
#[derive(Clone, Debug, PartialEq)]
pub struct RobotConfig {
    /// The ROS domain id (`None`: `$ROS_DOMAIN_ID`, else 0).
    pub domain_id: Option<u16>,
    /// Namespace of the robot's action servers.
    pub namespace: String,
    /// Namespace of the actor's own endpoints (RunTask, SetPaused, progress, event topics).
    pub actor_namespace: String,
    /// How long to wait at start for every server to appear, s.
    pub wait_robot_s: f64,
    /// A goal no server answers within this is refused, s.
    pub discovery_timeout_s: f64,
    /// Follow the robot's `/clock` instead of the wall clock.
    pub use_sim_time: bool,
    /// With `use_sim_time`: a `/clock` still for this many wall seconds has
    /// stopped (the commands in flight fail), s.
    pub clock_watchdog_s: f64,
    /// With `use_sim_time`: the robot's `rae_interfaces/srv/SetPaused`
    /// service that pauses its `/clock` (relative: under `namespace`),
    /// called when the actor is paused and resumed.
    pub clock_pause_service: String,
    /// Signs of a restart (a clock that jumped back, a new identity) within
    /// this many wall seconds of the first are one restart, s.
    pub restart_window_s: f64,
    /// The frame of every pose sent and read.
    pub frame: String,
    /// Per-command server settings, by command name (only those written).
    pub servers: BTreeMap<String, ServerSetting>,
    /// Place poses written (the others are the domain's own).
    pub places: Vec<PlaceSetting>,
    /// Where this came from (a file name), for errors.
    pub origin: String,
    /// Line of each field written (by field path), for errors found when resolving.
    lines: BTreeMap<String, usize>,
}

/// One command's server, resolved.
#[derive(Clone, Debug, PartialEq)]
pub struct ResolvedServer {
    /// The server's full name (`/mobipick/grasp`).
    pub name: String,
    /// Its action type.
    pub kind: ServerKind,
    /// The timeout (`None`: the domain's).
    pub timeout: Option<Timeout>,
}

/// A configuration resolved against one scenario's domain: every command's
/// server and every place's pose.
#[derive(Clone, Debug, PartialEq)]
pub struct ResolvedConfig {
    /// The configuration it came from.
    pub config: RobotConfig,
    /// The server of each command, by name (all of [`COMMANDS`]).
    pub servers: BTreeMap<&'static str, ResolvedServer>,
    /// Every place of the layout and its pose: the start, then each
    /// table's base and scan poses.
    pub places: Vec<(Place, Pose)>,
}

impl RobotConfig {
    /// The built-in configuration (what the shipped `ros2/robot.toml` says).
    pub fn default_config() -> RobotConfig {
        RobotConfig {
            domain_id: None,
            namespace: "/mobipick".into(),
            actor_namespace: "/rae".into(),
            wait_robot_s: 10.0,
            discovery_timeout_s: 5.0,
            use_sim_time: false,
            clock_watchdog_s: 10.0,
            clock_pause_service: "pause_clock".into(),
            restart_window_s: 10.0,
            frame: "map".into(),
            servers: BTreeMap::new(),
            places: Vec::new(),
            origin: "the built-in robot configuration".into(),
            lines: BTreeMap::new(),
        }
    }

    /// Read and check a configuration file.
    pub fn load(path: &Path) -> Result<RobotConfig, ConfigError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|cause| ConfigError::Io { file: file.clone(), cause })?;
        RobotConfig::parse(&text, &file)
    }

    /// Check a configuration given as text (`origin` names it in errors).
    pub fn parse(text: &str, origin: &str) -> Result<RobotConfig, ConfigError> {
        parse::parse(text, origin)
    }

    /// The ROS domain id: `cli`'s, else the file's, else `$ROS_DOMAIN_ID`, else 0.
    pub fn domain_id(&self, cli: Option<u16>) -> Result<u16, Ros2Error> {
        rae_ros2::domain_id(cli.or(self.domain_id))
    }

    fn invalid(&self, field: String, message: String) -> ConfigError {
        let line = self.lines.get(&field).copied().unwrap_or(0);
        ConfigError::Invalid { file: self.origin.clone(), line, field, message }
    }

    /// A ROS name as written: absolute as is, relative under `namespace`.
    pub fn under_namespace(&self, name: &str) -> String {
        if name.starts_with('/') {
            name.to_string()
        } else {
            format!("{}/{name}", self.namespace.trim_end_matches('/'))
        }
    }

    /// The full name of the robot's clock pause service.
    pub fn clock_pause_name(&self) -> String {
        self.under_namespace(&self.clock_pause_service)
    }

    /// Every server and place pose for `domain`'s layout: places not
    /// written are the domain's own; a place naming an unknown table, or a
    /// server name used for two kinds of action, is an error.
    pub fn resolve(&self, domain: &Mobipick) -> Result<ResolvedConfig, ConfigError> {
        let mut servers = BTreeMap::new();
        let mut kinds: BTreeMap<String, (ServerKind, &str)> = BTreeMap::new();
        for name in COMMANDS {
            let setting = self.servers.get(name).cloned().unwrap_or_default();
            let kind = kind_of(name);
            let default =
                if kind == ServerKind::NavigateToPose { "navigate_to_pose" } else { name };
            let action = setting.action.as_deref().unwrap_or(default);
            let full = if action.starts_with('/') {
                action.to_string()
            } else {
                self.under_namespace(action)
            };
            if let Some(&(other_kind, other)) = kinds.get(&full) {
                if other_kind != kind {
                    // Blame the name that is written (a default clashes only with one).
                    let written = |c: &str| self.lines.contains_key(&format!("servers.{c}.action"));
                    let (blamed, by, by_kind) =
                        if written(name) { (name, other, other_kind) } else { (other, name, kind) };
                    return Err(self.invalid(
                        format!("servers.{blamed}.action"),
                        format!(
                            "{full} is also the {by_kind:?} server of `{by}`: one server has one action type"
                        ),
                    ));
                }
            }
            kinds.entry(full.clone()).or_insert((kind, name));
            servers.insert(name, ResolvedServer { name: full, kind, timeout: setting.timeout });
        }
        let mut places = vec![(Place::Start, domain.place_pose(Place::Start))];
        for (i, t) in domain.layout.tables.iter().enumerate() {
            let tb = TableId(i as u8);
            let sides = t.sides.iter().map(|&side| Place::Side(tb, side));
            for p in [Place::Base(tb), Place::Scan(tb)].into_iter().chain(sides) {
                places.push((p, domain.place_pose(p)));
            }
        }
        for s in &self.places {
            let place = self.place_of(&s.key, domain)?;
            if let Some(entry) = places.iter_mut().find(|(p, _)| *p == place) {
                entry.1 = s.pose;
            }
        }
        Ok(ResolvedConfig { config: self.clone(), servers, places })
    }

    fn place_of(&self, key: &str, domain: &Mobipick) -> Result<Place, ConfigError> {
        if key == "start" {
            return Ok(Place::Start);
        }
        let field = format!("places.\"{key}\"");
        let (kind, table) =
            key.split_once(':').ok_or_else(|| self.invalid(field.clone(), PLACE_KEYS.into()))?;
        let tables = &domain.layout.tables;
        let Some(i) = tables.iter().position(|t| t.name == table) else {
            let known: Vec<&str> = tables.iter().map(|t| t.name.as_str()).collect();
            return Err(self.invalid(
                field,
                format!(
                    "no table named `{table}` in the scenario (its tables: {})",
                    known.join(", ")
                ),
            ));
        };
        let tb = TableId(i as u8);
        let side = Side::ALL.into_iter().find(|s| s.name() == kind);
        match (kind, side) {
            ("base", _) => Ok(Place::Base(tb)),
            ("scan", _) => Ok(Place::Scan(tb)),
            (_, Some(side)) if tables[i].sides.contains(&side) => Ok(Place::Side(tb, side)),
            (_, Some(_)) => Err(self.invalid(
                field,
                format!("table `{table}` declares no {kind} side in the scenario (`sides`)"),
            )),
            _ => Err(self.invalid(field, PLACE_KEYS.into())),
        }
    }
}

/// What a key of `[places]` may be.
const PLACE_KEYS: &str =
    "is not `start`, `base:<table>`, `scan:<table>` or `left:`, `right:` or `back:<table>`";

impl ResolvedConfig {
    /// The server of `command`.
    pub fn server_of(&self, command: &Command) -> &ResolvedServer {
        // Every name of COMMANDS is resolved (see `RobotConfig::resolve`).
        &self.servers[command_name(command)]
    }

    /// The configured pose of a place (`None`: not a place of the layout).
    pub fn place_pose(&self, place: Place) -> Option<Pose> {
        self.places.iter().find(|(p, _)| *p == place).map(|(_, pose)| *pose)
    }

    /// Every server, once each, sorted by name.
    pub fn server_list(&self) -> Vec<Server> {
        let mut list: Vec<Server> =
            self.servers.values().map(|s| Server { name: s.name.clone(), kind: s.kind }).collect();
        list.sort();
        list.dedup();
        list
    }

    /// The command names each server takes.
    pub fn commands_of(&self, server: &str) -> Vec<&'static str> {
        self.servers.iter().filter(|(_, s)| s.name == server).map(|(n, _)| *n).collect()
    }

    /// The platform settings this configuration asks for.
    pub fn platform_settings(&self) -> PlatformSettings {
        PlatformSettings {
            discovery_timeout_s: self.config.discovery_timeout_s,
            use_sim_time: self.config.use_sim_time,
            events_namespace: self.config.actor_namespace.clone(),
            clock_watchdog_s: self.config.clock_watchdog_s,
            clock_pause_service: Some(self.config.clock_pause_name()),
            restart_window_s: self.config.restart_window_s,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_clock_settings_are_read_and_checked() {
        let text =
            "namespace = \"/lab\"\nclock_watchdog_s = 2.5\nclock_pause_service = \"sim/pause\"\n";
        let cfg = RobotConfig::parse(text, "robot.toml").unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(cfg.clock_watchdog_s, 2.5);
        assert_eq!(cfg.restart_window_s, 10.0, "the default when not written");
        let window = RobotConfig::parse("restart_window_s = 3\n", "r.toml");
        assert_eq!(window.map(|c| c.restart_window_s).ok(), Some(3.0));
        let err =
            RobotConfig::parse("restart_window_s = -1\n", "r.toml").err().map(|e| e.to_string());
        assert!(
            err.as_deref()
                .is_some_and(|e| e.contains(":1: restart_window_s") && e.contains("out of range")),
            "{err:?}"
        );
        assert_eq!(cfg.clock_pause_name(), "/lab/sim/pause", "relative: under the namespace");
        let absolute = RobotConfig::parse("clock_pause_service = \"/clock_ctl/pause\"\n", "r.toml");
        assert_eq!(
            absolute.map(|c| c.clock_pause_name()).ok().as_deref(),
            Some("/clock_ctl/pause")
        );
        let err =
            RobotConfig::parse("\nclock_watchdog_s = 0\n", "r.toml").err().map(|e| e.to_string());
        assert!(
            err.as_deref()
                .is_some_and(|e| e.contains(":2: clock_watchdog_s") && e.contains("out of range")),
            "{err:?}"
        );
    }

    #[test]
    fn command_names_are_the_variants_snake_names() {
        use mobipick::{ArmPose, ObjId, Robot, Surface};
        let r = Robot(1);
        let all = [
            Command::Move(r, Place::Start, Place::Base(TableId(0))),
            Command::ReadCurrentPose(r, ObjId(0), 0, 0),
            Command::Grasp(r, ObjId(0), Surface::Table(TableId(0))),
            Command::PerceiveTable(r, TableId(0), 0, 0),
            Command::MoveArmToPose(r, ArmPose::Scan),
            Command::SetArmJoints(r, 0, 0),
            Command::Place(r, ObjId(0), TableId(0)),
            Command::StoreObject(r, TableId(0), ObjId(0), ObjId(1)),
            Command::Wait(r, 3),
        ];
        let names: Vec<&str> = all.iter().map(command_name).collect();
        assert_eq!(names, COMMANDS);
        for c in &all {
            assert_eq!(rae_ros2::names::split(c).unwrap().0, command_name(c));
        }
    }
}
