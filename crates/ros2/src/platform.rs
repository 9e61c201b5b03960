//! [`Ros2Platform`]: the command execution queue as action goals, the
//! command status queue as their results plus the robot's event topics.
//! Each goal runs on a thread of its own (send, accept, result, feedback);
//! the actor's loop only ever reads one channel.

use crate::bindings::{Bindings, EndStatus, Ended, Goal, Server, ServerKind};
use crate::clock::{Clock, SimTime, Tick};
use crate::driver::{drive, Drive, Report};
use crate::error::Ros2Error;
use crate::graph::GraphWatch;
use crate::msgs::*;
use crate::names;
use crate::node::{self, action_client_qos, Logger, RosNode};
use opmodel::{Domain, Seconds};
use rae::{CommandId, Platform, PlatformError, Status};
use ros2_client::action::ActionClient;
use ros2_client::{ActionTypeName, Message, MessageTypeName, ServiceMapping};
use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError, Sender};
use std::sync::Arc;
use std::time::{Duration, Instant};

mod pauser;
mod watch;

use pauser::start_clock_pauser;
use watch::WAIT_SLICE;

type CommandClient = ActionClient<CommandGoal, CommandResult, CommandFeedback>;
type NavClient = ActionClient<NavigateToPoseGoal, NavigateToPoseResult, NavigateToPoseFeedback>;

/// The platform's settings.
#[derive(Clone, Debug, PartialEq)]
pub struct PlatformSettings {
    /// A goal whose server does not answer within this fails (refused), s.
    pub discovery_timeout_s: f64,
    /// Follow `/clock` (the robot's simulated time) instead of the wall clock.
    pub use_sim_time: bool,
    /// Namespace of the actor's event topics (`estop`, `object_sighting`, `event`).
    pub events_namespace: String,
    /// With `use_sim_time`: a `/clock` that has not moved for this many
    /// wall seconds has stopped (every timeout on it would be frozen), so
    /// the commands in flight fail and new ones are refused until it moves.
    pub clock_watchdog_s: f64,
    /// With `use_sim_time`: the robot's `rae_interfaces/srv/SetPaused`
    /// service that pauses its `/clock`, called by
    /// [`Ros2Platform::pause_robot_clock`] (`None`: the robot has none).
    pub clock_pause_service: Option<String>,
    /// Signs of a restart (a `/clock` that jumped back, servers answered by
    /// a new participant) within this many wall seconds of the first are
    /// the same restart, told and acted on once.
    pub restart_window_s: f64,
}

impl Default for PlatformSettings {
    fn default() -> Self {
        PlatformSettings {
            discovery_timeout_s: 5.0,
            use_sim_time: false,
            events_namespace: "/rae".into(),
            clock_watchdog_s: 10.0,
            clock_pause_service: None,
            restart_window_s: 10.0,
        }
    }
}

enum Inbound<D: Domain> {
    Ended { id: CommandId, ended: Ended },
    Refused { id: CommandId, why: String },
    Warning(String),
    ClockJumped { from: f64, to: f64 },
    Status(Status<D>),
    Wake,
}

/// Wakes a waiting [`Ros2Platform`] (new work for the actor arrived).
#[derive(Clone)]
pub struct Waker<D: Domain> {
    tx: Sender<Inbound<D>>,
}

impl<D: Domain> Waker<D> {
    /// Wake the platform's current or next wait.
    pub fn wake(&self) {
        let _ = self.tx.send(Inbound::Wake);
    }
}

struct InFlight<D: Domain> {
    command: D::Command,
    server: Server,
}

/// A robot over ROS 2 actions, for any domain with [`Bindings`].
pub struct Ros2Platform<D: Domain, B: Bindings<D>> {
    bindings: Arc<B>,
    commands: HashMap<String, Arc<CommandClient>>,
    navs: HashMap<String, Arc<NavClient>>,
    command_drivers: HashMap<String, Sender<Drive<CommandGoal>>>,
    nav_drivers: HashMap<String, Sender<Drive<NavigateToPoseGoal>>>,
    tx: Sender<Inbound<D>>,
    rx: Receiver<Inbound<D>>,
    inflight: HashMap<CommandId, InFlight<D>>,
    clock: Clock,
    /// Why `/clock` counts as stopped (the watchdog fired and it has not
    /// moved since).
    clock_stopped: Option<String>,
    /// Asks the robot to pause or run its clock (see `pause_clock`).
    clock_pauser: Option<(Sender<bool>, std::thread::JoinHandle<()>)>,
    /// Whether the robot's clock was last asked to pause.
    robot_paused: bool,
    /// Who else is on the domain (restarted robots, doubled servers and actors).
    graph: GraphWatch,
    graph_looked: Instant,
    /// When the last restart was told (wall): its other signs are not a second one.
    restart_told: Option<Instant>,
    settings: PlatformSettings,
    stop_topics: Arc<AtomicBool>,
    logger: Logger,
    // Last: endpoints above drop before the node.
    ros: RosNode,
}

impl<D: Domain, B: Bindings<D>> Ros2Platform<D, B> {
    /// A platform on `ros`, with a client for every server the bindings
    /// name, subscribed to the event topics (and `/clock` if asked).
    pub fn new(
        mut ros: RosNode,
        bindings: B,
        settings: PlatformSettings,
    ) -> Result<Self, Ros2Error> {
        let mut commands = HashMap::new();
        let mut navs = HashMap::new();
        for Server { name, kind } in bindings.servers() {
            let n = node::name(&name)?;
            let fail = |e| Ros2Error::Ros(format!("action client {name}: {e:?}"));
            match kind {
                ServerKind::Command => {
                    let c = ros
                        .node
                        .create_action_client(
                            ServiceMapping::Enhanced,
                            &n,
                            &ActionTypeName::new("rae_interfaces", "Command"),
                            action_client_qos(),
                        )
                        .map_err(fail)?;
                    commands.insert(name, Arc::new(c));
                }
                ServerKind::NavigateToPose => {
                    let c = ros
                        .node
                        .create_action_client(
                            ServiceMapping::Enhanced,
                            &n,
                            &ActionTypeName::new("nav2_msgs", "NavigateToPose"),
                            action_client_qos(),
                        )
                        .map_err(fail)?;
                    navs.insert(name, Arc::new(c));
                }
            }
        }
        let (tx, rx) = mpsc::channel();
        let clock = if settings.use_sim_time {
            Clock::Sim(Arc::new(SimTime::default()))
        } else {
            Clock::Wall(Instant::now())
        };
        let logger = ros.logger();
        let stop_topics = Arc::new(AtomicBool::new(false));
        let bindings = Arc::new(bindings);
        let discovery = Duration::from_secs_f64(settings.discovery_timeout_s.max(0.0));
        let mut command_drivers = HashMap::new();
        for (name, c) in &commands {
            let end = |status, result, _| Ended::Command { status, result };
            command_drivers
                .insert(name.clone(), start_driver(c.clone(), &tx, name, discovery, end)?);
        }
        let mut nav_drivers = HashMap::new();
        for (name, c) in &navs {
            let end =
                |status, result, last_feedback| Ended::Navigate { status, result, last_feedback };
            nav_drivers.insert(name.clone(), start_driver(c.clone(), &tx, name, discovery, end)?);
        }
        let clock_pauser = match (&settings.clock_pause_service, settings.use_sim_time) {
            (Some(service), true) => Some(start_clock_pauser(&mut ros, service, logger.clone())?),
            _ => None,
        };
        let names: Vec<String> = bindings.servers().into_iter().map(|s| s.name).collect();
        let graph = GraphWatch::new(ros.participant().clone(), &names);
        let mut p = Ros2Platform {
            bindings,
            commands,
            navs,
            command_drivers,
            nav_drivers,
            tx,
            rx,
            inflight: HashMap::new(),
            clock,
            clock_stopped: None,
            clock_pauser,
            robot_paused: false,
            graph,
            graph_looked: Instant::now(),
            restart_told: None,
            settings,
            stop_topics,
            logger,
            ros,
        };
        p.subscribe_events()?;
        Ok(p)
    }

    /// Tell the robot to pause or run its `/clock` (the actor was paused or
    /// resumed), if it follows `/clock` and names a pause service; a robot
    /// without one is said (once) to keep its clock running.
    pub fn pause_robot_clock(&mut self, paused: bool) {
        if !self.settings.use_sim_time || self.robot_paused == paused {
            return;
        }
        self.robot_paused = paused;
        match &self.clock_pauser {
            Some((tx, _)) => {
                let _ = tx.send(paused);
            }
            None if paused => self.logger.warn(
                "no clock pause service is configured: the robot's /clock runs on while the \
                 actor is paused, and every paused second counts as robot time",
            ),
            None => {}
        }
    }

    /// The node (to add endpoints of one's own to it).
    pub fn node_mut(&mut self) -> &mut RosNode {
        &mut self.ros
    }

    /// The node's logger.
    pub fn logger(&self) -> Logger {
        self.logger.clone()
    }

    /// The clock the actor runs on.
    pub fn clock(&self) -> Clock {
        self.clock.clone()
    }

    /// A handle that wakes this platform's waits.
    pub fn waker(&self) -> Waker<D> {
        Waker { tx: self.tx.clone() }
    }

    /// Wait until every server the bindings name has appeared (and, on
    /// simulated time, the first `/clock`), at most `within_s` seconds;
    /// else fail naming the missing ones.
    pub fn wait_for_robot(&self, within_s: f64) -> Result<(), Ros2Error> {
        let until = Instant::now() + Duration::from_secs_f64(within_s.max(0.0));
        let mut missing = Vec::new();
        let node = &self.ros.node;
        for (name, c) in &self.commands {
            if !node::wait_for_action_server(node, c, until) {
                missing.push(name.clone());
            }
        }
        for (name, c) in &self.navs {
            if !node::wait_for_action_server(node, c, until) {
                missing.push(name.clone());
            }
        }
        if let Clock::Sim(sim) = &self.clock {
            while !sim.started() && Instant::now() < until {
                std::thread::sleep(Duration::from_millis(5));
            }
            if !sim.started() {
                missing.push("/clock (use_sim_time is set)".into());
            }
        }
        missing.sort();
        if missing.is_empty() {
            Ok(())
        } else {
            Err(Ros2Error::MissingServers { waited_s: within_s, missing })
        }
    }

    fn subscribe_events(&mut self) -> Result<(), Ros2Error> {
        let ns = self.settings.events_namespace.trim_end_matches('/').to_string();
        let estop = self.subscription::<EStop>(&format!("{ns}/estop"), "EStop")?;
        let sighting = self
            .subscription::<ObjectSighting>(&format!("{ns}/object_sighting"), "ObjectSighting")?;
        let event = self.subscription::<Event>(&format!("{ns}/event"), "Event")?;
        let b = self.bindings.clone();
        self.listen(estop, move |m: EStop| {
            Ok(b.estop(m.engaged)?
                .map(|(event, observations)| Status::Event { event, observations }))
        });
        let b = self.bindings.clone();
        self.listen(sighting, move |m: ObjectSighting| {
            Ok(Some(Status::Observed { observations: b.sighting(&m)? }))
        });
        self.listen(event, |m: Event| {
            let observations = names::observations::<D::Observation>(&m.observations_json)?;
            Ok(Some(if m.task.trim().is_empty() {
                Status::Observed { observations }
            } else {
                Status::Event {
                    event: names::join("event task", &m.task, &m.args_json)?,
                    observations,
                }
            }))
        });
        if let Clock::Sim(sim) = self.clock.clone() {
            let topic = self
                .ros
                .node
                .create_topic(
                    &node::name("/clock")?,
                    MessageTypeName::new("rosgraph_msgs", "Clock"),
                    &node::best_effort(1),
                )
                .map_err(|e| Ros2Error::Ros(format!("topic /clock: {e:?}")))?;
            let sub = self
                .ros
                .node
                .create_subscription::<Time>(&topic, None)
                .map_err(|e| Ros2Error::Ros(format!("subscribe /clock: {e:?}")))?;
            let stop = self.stop_topics.clone();
            let tx = self.tx.clone();
            std::thread::spawn(move || {
                poll_topic(&sub, &stop, |t: Time| {
                    if let Tick::JumpedBack(from, to) = sim.tick(t.secs()) {
                        let _ = tx.send(Inbound::ClockJumped { from, to });
                    }
                })
            });
        }
        Ok(())
    }

    fn subscription<M: Message + 'static>(
        &mut self,
        topic: &str,
        ty: &str,
    ) -> Result<ros2_client::Subscription<M>, Ros2Error> {
        let t = self
            .ros
            .node
            .create_topic(
                &node::name(topic)?,
                MessageTypeName::new("rae_interfaces", ty),
                &node::reliable(10),
            )
            .map_err(|e| Ros2Error::Ros(format!("topic {topic}: {e:?}")))?;
        self.ros
            .node
            .create_subscription::<M>(&t, None)
            .map_err(|e| Ros2Error::Ros(format!("subscribe {topic}: {e:?}")))
    }

    /// Turn each message of `sub` into a status (or, if it does not fit the
    /// domain, a logged rejection: the actor keeps working).
    fn listen<M, F>(&self, sub: ros2_client::Subscription<M>, mut read: F)
    where
        M: Message + std::fmt::Debug + Send + 'static,
        F: FnMut(M) -> Result<Option<Status<D>>, crate::BindError> + Send + 'static,
    {
        let tx = self.tx.clone();
        let stop = self.stop_topics.clone();
        let logger = self.logger.clone();
        std::thread::spawn(move || {
            poll_topic(&sub, &stop, |m: M| {
                let shown = format!("{m:?}");
                match read(m) {
                    Ok(Some(status)) => {
                        let _ = tx.send(Inbound::Status(status));
                    }
                    Ok(None) => {}
                    Err(e) => logger.error(&format!("rejected {shown}: {e}")),
                }
            })
        });
    }

    fn start_goal(&mut self, id: CommandId, goal: Goal) -> Result<(), String> {
        let stopped = "the goal driver of its server has stopped";
        match goal {
            Goal::Command { server, goal } => self
                .command_drivers
                .get(&server)
                .ok_or_else(|| unknown(&server))?
                .send(Drive::Start { id, goal })
                .map_err(|_| stopped.to_string()),
            Goal::Navigate { server, goal } => self
                .nav_drivers
                .get(&server)
                .ok_or_else(|| unknown(&server))?
                .send(Drive::Start { id, goal })
                .map_err(|_| stopped.to_string()),
        }
    }

    fn stop(&self, id: CommandId, server: &Server) {
        match server.kind {
            ServerKind::Command => {
                if let Some(d) = self.command_drivers.get(&server.name) {
                    let _ = d.send(Drive::Stop { id });
                }
            }
            ServerKind::NavigateToPose => {
                if let Some(d) = self.nav_drivers.get(&server.name) {
                    let _ = d.send(Drive::Stop { id });
                }
            }
        }
    }

    fn convert(&mut self, inbound: Inbound<D>) -> Result<Option<Status<D>>, PlatformError> {
        match inbound {
            Inbound::Status(s) => Ok(Some(s)),
            Inbound::Wake => Ok(None),
            Inbound::Warning(w) => {
                self.logger.warn(&w);
                Ok(None)
            }
            Inbound::ClockJumped { from, to } => Ok(self.restarted(&format!(
                "the robot's /clock jumped back from {from:.3} s to {to:.3} s (or two robots \
                 publish /clock)"
            ))),
            Inbound::Refused { id, why } => {
                // A goal already ended or given up on: told once is enough.
                if self.inflight.remove(&id).is_none() {
                    return Ok(None);
                }
                self.logger.warn(&format!("command #{} refused: {why}", id.0));
                Err(PlatformError::Refused { id: id.0, why })
            }
            Inbound::Ended { id, ended } => {
                // A goal the actor already gave up on: its late end is dropped.
                let Some(f) = self.inflight.remove(&id) else { return Ok(None) };
                match self.bindings.ended(&f.command, &ended) {
                    Ok((true, observations)) => {
                        Ok(Some(Status::Done { id, ok: true, observations }))
                    }
                    // The reason goes with the failure, so that it can be told.
                    Ok((false, observations)) => {
                        Ok(Some(Status::Failed { id, why: ended.why_failed(), observations }))
                    }
                    Err(e) => {
                        let why = format!("its result does not fit the domain: {e}");
                        self.logger.error(&format!("command #{} {:?}: {why}", id.0, f.command));
                        Err(PlatformError::Refused { id: id.0, why })
                    }
                }
            }
        }
    }
}

/// A driver thread for one client, reporting on `tx`.
fn start_driver<D: Domain, G, R, F>(
    client: Arc<ActionClient<G, R, F>>,
    tx: &Sender<Inbound<D>>,
    server: &str,
    discovery: Duration,
    end: impl Fn(EndStatus, R, Option<F>) -> Ended + Send + 'static,
) -> Result<Sender<Drive<G>>, Ros2Error>
where
    G: Message + Clone + Send + Sync + 'static,
    R: Message + Clone + Send + Sync + 'static,
    F: Message + Clone + Send + Sync + 'static,
{
    let (dtx, drx) = mpsc::channel();
    let tx = tx.clone();
    let name = server.to_string();
    std::thread::Builder::new()
        .name(format!("goals {server}"))
        .spawn(move || {
            let report = move |r: Report| {
                let _ = tx.send(match r {
                    Report::Ended { id, ended } => Inbound::Ended { id, ended },
                    Report::Refused { id, why } => Inbound::Refused { id, why },
                    Report::Warning(w) => Inbound::Warning(w),
                });
            };
            drive(client, drx, report, name, discovery, end)
        })
        .map_err(|e| Ros2Error::Ros(format!("cannot start the goal driver of {server}: {e}")))?;
    Ok(dtx)
}

fn unknown(server: &str) -> String {
    format!("no client for action server {server} (the bindings did not list it)")
}

/// Read `sub` until `stop`, handing each message to `each`.
fn poll_topic<M: Message + 'static>(
    sub: &ros2_client::Subscription<M>,
    stop: &AtomicBool,
    mut each: impl FnMut(M),
) {
    while !stop.load(Ordering::Acquire) {
        match sub.take() {
            Ok(Some((m, _))) => each(m),
            // Nothing new (or an undecodable sample, which rustdds logs).
            _ => std::thread::sleep(Duration::from_millis(2)),
        }
    }
}

impl<D: Domain, B: Bindings<D>> Platform<D> for Ros2Platform<D, B> {
    fn now(&self) -> Seconds {
        self.clock.now()
    }

    fn dispatch(&mut self, id: CommandId, command: &D::Command) -> Result<(), PlatformError> {
        let refuse = |why: String| PlatformError::Refused { id: id.0, why };
        if let Some(why) = &self.clock_stopped {
            return Err(refuse(why.clone()));
        }
        let goal = self.bindings.goal(command).map_err(|e| refuse(e.to_string()))?;
        let server = goal.server();
        self.start_goal(id, goal).map_err(refuse)?;
        self.inflight.insert(id, InFlight { command: command.clone(), server });
        Ok(())
    }

    fn cancel(&mut self, id: CommandId) {
        if let Some(f) = self.inflight.remove(&id) {
            self.stop(id, &f.server);
        }
    }

    fn timeout(&self, command: &D::Command) -> Option<Seconds> {
        self.bindings.timeout(command)
    }

    fn wait(&mut self, until: Seconds) -> Result<Option<Status<D>>, PlatformError> {
        // A finite wait hands control back at least this often (wall), so
        // that a caller sees a stop request even on a `/clock` that stopped.
        let give_back = Instant::now() + WAIT_SLICE;
        loop {
            self.watch_clock();
            if let Some(status) = self.look_at_graph() {
                return Ok(Some(status));
            }
            let left = (until - self.now()).0;
            if until != Seconds::NEVER && left > 0.0 && Instant::now() >= give_back {
                return match self.rx.try_recv() {
                    Ok(m) => self.convert(m),
                    Err(_) => Ok(None),
                };
            }
            let inbound = if left <= 0.0 {
                match self.rx.try_recv() {
                    Ok(m) => m,
                    Err(_) => return Ok(None),
                }
            } else {
                // On simulated time the robot's clock may run faster than
                // the wall: look again at it often.
                let slice = match self.clock {
                    Clock::Wall(_) => left.min(0.25),
                    Clock::Sim(_) => 0.002,
                };
                match self.rx.recv_timeout(Duration::from_secs_f64(slice)) {
                    Ok(m) => m,
                    Err(RecvTimeoutError::Timeout) => continue,
                    Err(RecvTimeoutError::Disconnected) => {
                        return Err(PlatformError::Disconnected(
                            "the bridge's status channel".into(),
                        ))
                    }
                }
            };
            match inbound {
                // Woken: hand control back, unless the caller waits for ever.
                Inbound::Wake if until == Seconds::NEVER => continue,
                m => match self.convert(m) {
                    Ok(None) if until != Seconds::NEVER => return Ok(None),
                    Ok(None) => continue,
                    other => return other,
                },
            }
        }
    }
}

impl<D: Domain, B: Bindings<D>> Drop for Ros2Platform<D, B> {
    fn drop(&mut self) {
        self.stop_topics.store(true, Ordering::Release);
        let open: Vec<(CommandId, Server)> =
            self.inflight.drain().map(|(id, f)| (id, f.server)).collect();
        for (id, server) in open {
            self.stop(id, &server);
        }
        // A robot left paused would stand still for the next actor.
        if self.robot_paused {
            self.pause_robot_clock(false);
        }
        if let Some((tx, handle)) = self.clock_pauser.take() {
            drop(tx);
            let _ = handle.join();
        }
    }
}
