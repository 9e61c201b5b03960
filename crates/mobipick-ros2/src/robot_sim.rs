//! The simulated Mobipick as a ROS 2 node (`/mobipick/robot_sim`): every
//! configured action server, backed by one [`SimWorld`] on a clock that
//! runs `speedup` times the wall clock and is published on `/clock`; the
//! world's e-stops go out on the actor's `estop` topic at their time.

use crate::config::{ConfigError, ResolvedConfig, RobotConfig};
use crate::decode::GoalDecoder;
use mobipick::{Command, ObjId, Place, Scenario, Task};
use opmodel::Seconds;
use rae::{CommandId, Report, World};
use rae_ros2::msgs::{EStop, SetPausedRequest, SetPausedResponse, Time};
use rae_ros2::node::{self, action_server_qos};
use rae_ros2::reply::{Asker, ReplyGate};
use rae_ros2::{Logger, Ros2Error, RosNode, ServerKind};
use ros2_client::action::AsyncActionServer;
use ros2_client::{ActionTypeName, Message, MessageTypeName, ServiceMapping, ServiceTypeName};
use simrobot::{Happening, SimWorld};
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Mutex, MutexGuard};
use std::time::Duration;
use thiserror::Error;

mod clock;
mod serve;

use clock::SimClock;

/// How the simulated robot runs.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotSimOptions {
    /// Simulated seconds per wall second.
    pub speedup: f64,
    /// Seed of the world's randomness.
    pub seed: u64,
    /// The ROS domain id (`None`: the configuration's, else `$ROS_DOMAIN_ID`, else 0).
    pub domain_id: Option<u16>,
    /// Commands whose servers another process provides (not served here).
    pub without: Vec<String>,
}

impl Default for RobotSimOptions {
    fn default() -> Self {
        RobotSimOptions { speedup: 50.0, seed: 0, domain_id: None, without: Vec::new() }
    }
}

impl RobotSimOptions {
    /// The defaults, seeded as the scenario says.
    pub fn for_scenario(sc: &Scenario) -> Self {
        RobotSimOptions { seed: sc.seed, ..RobotSimOptions::default() }
    }
}

/// The largest speedup accepted (a millisecond of wall time is then 100 s).
pub const MAX_SPEEDUP: f64 = 100_000.0;

/// What the simulated robot did, when it stopped.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotSimSummary {
    /// Tools truly on the target table at the end.
    pub collected: Vec<ObjId>,
    /// Their names.
    pub collected_names: Vec<String>,
    /// How many things the world logged.
    pub log_len: usize,
    /// The world's log.
    pub log: Vec<Happening>,
    /// Goals accepted.
    pub accepted: usize,
    /// Goals rejected (undecodable).
    pub rejected: usize,
    /// Goals ended by a cancel request.
    pub canceled: usize,
    /// E-stop messages published.
    pub estops: usize,
    /// The simulated time at the end, s.
    pub sim_time_s: f64,
}

/// The simulated robot could not run.
#[derive(Debug, Error)]
pub enum Error {
    /// The robot configuration does not fit the scenario.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// ROS 2 failed.
    #[error(transparent)]
    Ros(#[from] Ros2Error),
    /// An option makes no sense.
    #[error("robot-sim: {0}")]
    Options(String),
}

/// Serve the clock pause service until stopped.
fn serve_pause(
    sim: &Sim<'_>,
    srv: &ros2_client::Server<SetPausedRequest, SetPausedResponse>,
    gate: &ReplyGate,
    name: &str,
) {
    while !sim.stop.load(Ordering::Acquire) {
        let Ok(Some((id, req))) = srv.receive_request() else {
            std::thread::sleep(Duration::from_millis(5));
            continue;
        };
        let changed = sim.clock.set_paused(req.paused);
        let what = if req.paused { "paused" } else { "running" };
        let message = format!(
            "robot-sim: the clock is {what} at {:.1} s{}",
            sim.clock.now(),
            if changed { "" } else { " (it was already)" }
        );
        sim.logger.info(&message);
        futures::executor::block_on(gate.wait_for(Asker::of(&id)));
        if let Err(e) = srv.send_response(id, SetPausedResponse { ok: true, message }) {
            sim.logger.warn(&format!("{name}: the answer was not sent: {e:?}"));
        }
    }
}

/// The world and where the base is, as commands change them.
pub(crate) struct Robot {
    world: SimWorld,
    /// The place the base last reached (`None` after a failed drive).
    at: Option<Place>,
}

/// What every server thread shares.
pub(crate) struct Sim<'a> {
    pub(crate) decoder: GoalDecoder<'a>,
    robot: Mutex<Robot>,
    pub(crate) clock: SimClock,
    pub(crate) stop: &'a AtomicBool,
    pub(crate) logger: Logger,
    pub(crate) accepted: AtomicUsize,
    pub(crate) rejected: AtomicUsize,
    pub(crate) canceled: AtomicUsize,
    /// The next command id.
    ids: AtomicU64,
}

impl Sim<'_> {
    fn robot(&self) -> MutexGuard<'_, Robot> {
        // A panic while holding the world is a bug in the world; its state
        // is still the best there is for the remaining goals.
        self.robot.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Where a drive starts from (as the domain's drive method says it).
    pub(crate) fn from(&self) -> Place {
        self.robot().at.unwrap_or(Place::Start)
    }

    /// Start `command` now as command `id`: its start time and how long it
    /// takes (`None`: for ever), sim s.
    pub(crate) fn start(&self, id: CommandId, command: &Command) -> (f64, Option<f64>) {
        let mut r = self.robot();
        let now = self.clock.now();
        let took =
            r.world.start(id, command, Seconds(now)).map(|d| if d.0 > 0.0 { d.0 } else { 0.0 });
        (now, took)
    }

    /// A fresh command id (one per goal accepted).
    pub(crate) fn next_id(&self) -> CommandId {
        CommandId(self.ids.fetch_add(1, Ordering::AcqRel))
    }

    /// End `command` (started at `started`) at `ended`: the world's report
    /// and, if the world logged why, the last thing it logged.
    pub(crate) fn finish(
        &self,
        id: CommandId,
        command: &Command,
        started: f64,
        ended: f64,
    ) -> (Report<mobipick::Mobipick>, Option<String>) {
        let mut r = self.robot();
        let before = r.world.log.len();
        let report = r.world.finish(id, command, Seconds(started), Seconds(ended));
        if let Command::Move(_, _, to) = *command {
            r.at = if report.ok { Some(to) } else { None };
        }
        let note = (r.world.log.len() > before)
            .then(|| r.world.log.last().map(|h| h.what.clone()))
            .flatten();
        (report, note)
    }

    /// The world's events due by now.
    fn due_events(&self) -> Vec<Task> {
        let mut r = self.robot();
        let now = self.clock.now();
        let mut due = Vec::new();
        while r.world.next_event().is_some_and(|t| t.0 <= now) {
            match r.world.take_event(Seconds(now)) {
                Some((task, _)) => due.push(task),
                None => break,
            }
        }
        due
    }
}

fn dds<T, E: std::fmt::Debug>(what: &str, r: Result<T, E>) -> Result<T, Ros2Error> {
    r.map_err(|e| Ros2Error::Ros(format!("{what}: {e:?}")))
}

/// Action servers, each with its name.
type Servers<G, R, F> = Vec<(serve::Endpoint, AsyncActionServer<G, R, F>)>;

/// The servers of one kind, created on `ros`.
fn servers<G, R, F>(
    ros: &mut RosNode,
    config: &ResolvedConfig,
    kind: ServerKind,
    ty: &ActionTypeName,
    without: &[String],
) -> Result<Servers<G, R, F>, Ros2Error>
where
    G: Message + Clone + 'static,
    R: Message + Clone + 'static,
    F: Message + 'static,
{
    let mut out = Vec::new();
    let served = |s: &rae_ros2::Server| {
        config.commands_of(&s.name).iter().any(|c| !without.iter().any(|w| w == c))
    };
    for s in config.server_list().into_iter().filter(|s| s.kind == kind && served(s)) {
        let name = node::name(&s.name)?;
        let server =
            ros.node.create_action_server(ServiceMapping::Enhanced, &name, ty, action_server_qos());
        out.push((
            serve::Endpoint { name: s.name.clone(), gates: ros.action_gates(&s.name) },
            AsyncActionServer::new(dds(&format!("action server {}", s.name), server)?),
        ));
    }
    Ok(out)
}

/// Serve the simulated Mobipick of `sc` until `stop` is set: one node
/// (`<namespace>/robot_sim`), every server of `cfg`, `/clock`, and the
/// world's e-stops on `<actor_namespace>/estop`.
pub fn serve_robot(
    sc: &Scenario,
    cfg: &RobotConfig,
    opts: RobotSimOptions,
    stop: &AtomicBool,
) -> Result<RobotSimSummary, Error> {
    if !(opts.speedup > 0.0 && opts.speedup <= MAX_SPEEDUP) {
        return Err(Error::Options(format!(
            "the speedup is {}: it must be more than 0 and at most {MAX_SPEEDUP}",
            opts.speedup
        )));
    }
    if let Some(w) = opts.without.iter().find(|w| !crate::config::COMMANDS.contains(&w.as_str())) {
        return Err(Error::Options(format!(
            "--without {w}: not a command of the domain (one of {})",
            crate::config::COMMANDS.join(", ")
        )));
    }
    let domain = sc.domain();
    let config = cfg.resolve(&domain)?;
    let domain_id = cfg.domain_id(opts.domain_id)?;
    let mut ros = RosNode::new(&cfg.namespace, "robot_sim", domain_id)?;
    let commands = servers(
        &mut ros,
        &config,
        ServerKind::Command,
        &ActionTypeName::new("rae_interfaces", "Command"),
        &opts.without,
    )?;
    let navs = servers(
        &mut ros,
        &config,
        ServerKind::NavigateToPose,
        &ActionTypeName::new("nav2_msgs", "NavigateToPose"),
        &opts.without,
    )?;
    let names: Vec<String> = commands
        .iter()
        .map(|(at, _)| at.name.clone())
        .chain(navs.iter().map(|(at, _)| at.name.clone()))
        .collect();
    let clock_topic = dds(
        "topic /clock",
        ros.node.create_topic(
            &node::name("/clock")?,
            MessageTypeName::new("rosgraph_msgs", "Clock"),
            &node::reliable(1),
        ),
    )?;
    let clock_pub = dds("publisher /clock", ros.node.create_publisher::<Time>(&clock_topic, None))?;
    let estop_name = format!("{}/estop", cfg.actor_namespace.trim_end_matches('/'));
    let estop_topic = dds(
        &format!("topic {estop_name}"),
        ros.node.create_topic(
            &node::name(&estop_name)?,
            MessageTypeName::new("rae_interfaces", "EStop"),
            &node::reliable(10),
        ),
    )?;
    let estop_pub = dds(
        &format!("publisher {estop_name}"),
        ros.node.create_publisher::<EStop>(&estop_topic, None),
    )?;
    let pause_name = cfg.clock_pause_name();
    let pause_srv = dds(
        &format!("service {pause_name}"),
        ros.node.create_server::<SetPausedRequest, SetPausedResponse>(
            ServiceMapping::Enhanced,
            &node::name(&pause_name)?,
            &ServiceTypeName::new("rae_interfaces", "SetPaused"),
            node::reliable(10),
            node::reliable(10),
        ),
    )?;
    let pause_gate = ros.service_gate(&pause_name);
    let logger = ros.logger();
    let sim = Sim {
        decoder: GoalDecoder { domain: &domain, config: &config },
        robot: Mutex::new(Robot { world: SimWorld::new(sc, opts.seed), at: Some(Place::Start) }),
        clock: SimClock::new(opts.speedup),
        stop,
        logger: logger.clone(),
        accepted: AtomicUsize::new(0),
        rejected: AtomicUsize::new(0),
        canceled: AtomicUsize::new(0),
        ids: AtomicU64::new(0),
    };
    let serving =
        format!("robot-sim: serving trial {} at {}x: {}", sc.trial, opts.speedup, names.join(", "));
    logger.info(&serving);
    // The line scripts wait for (stdout, flushed: it may be a pipe).
    println!("{serving}");
    let _ = std::io::Write::flush(&mut std::io::stdout());
    let mut estops = 0;
    std::thread::scope(|s| {
        let sim = &sim;
        for (at, server) in commands {
            s.spawn(move || {
                futures::executor::block_on(serve::serve(sim, &server, &at, serve::CommandGoals))
            });
        }
        for (at, server) in navs {
            s.spawn(move || {
                futures::executor::block_on(serve::serve(sim, &server, &at, serve::DriveGoals))
            });
        }
        s.spawn(move || serve_pause(sim, &pause_srv, &pause_gate, &pause_name));
        // This thread keeps the clock and the world's own events.
        while !stop.load(Ordering::Acquire) {
            let now = sim.clock.now();
            if let Err(e) = clock_pub.publish(Time::from_secs(now)) {
                logger.warn(&format!("robot-sim: /clock not published: {e:?}"));
            }
            for task in sim.due_events() {
                let engaged = matches!(task, Task::EStopEngaged(_));
                logger.info(&format!("robot-sim: at {now:.1} s: {task:?}"));
                match estop_pub.publish(EStop { engaged, source: "robot_sim".into() }) {
                    Ok(()) => estops += 1,
                    Err(e) => {
                        logger.error(&format!("robot-sim: {estop_name} not published: {e:?}"))
                    }
                }
            }
            std::thread::sleep(Duration::from_millis(5));
        }
    });
    let sim_time_s = sim.clock.now();
    let robot = sim.robot();
    let world = &robot.world;
    let collected = world.collected();
    Ok(RobotSimSummary {
        collected_names: collected
            .iter()
            .map(|o| sc.layout.objects[o.0 as usize].name.clone())
            .collect(),
        collected,
        log_len: world.log.len(),
        log: world.log.clone(),
        accepted: sim.accepted.load(Ordering::Acquire),
        rejected: sim.rejected.load(Ordering::Acquire),
        canceled: sim.canceled.load(Ordering::Acquire),
        estops,
        sim_time_s,
    })
}
