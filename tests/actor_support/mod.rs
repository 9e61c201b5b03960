//! A small test domain and a scripted world for the actor's behaviour tests.
//!
//! The domain is built per test from a list of methods; its command model,
//! rewards and timeouts are settable. The world's truth is a script: how long
//! each command takes, how many of its next attempts fail, which command
//! never answers, what is observed, and which events happen when.

#![allow(dead_code)]

pub mod clock;

use opmodel::{Context, Domain, Entry, Fail, Instance, Method, Outcome, Rng, Sampled, Seconds};
use rae::{Actor, ActorSettings, CommandId, Mode, Platform, Report, RunReport, SimPlatform, World};
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

/// Tasks (and events).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Task {
    /// Get somewhere, by one of several routes.
    Go,
    /// A task whose methods call `Go`.
    Parent,
    /// A numbered job (used for several concurrent roots).
    Job(u8),
    /// An event the world raises.
    Alarm(u8),
}

/// Commands.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Cmd {
    /// Drive along a route.
    Drive(u8),
    /// Some numbered operation.
    Op(u8),
}

/// What the actor believes.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct State {
    /// Routes known to be blocked (preconditions read this).
    pub blocked: Vec<u8>,
    /// Things the robot reported seeing (observations).
    pub seen: Vec<u8>,
    /// Notes written by bodies (state assignments).
    pub notes: Vec<String>,
}

/// What the robot reports.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Obs {
    /// A route is blocked.
    Blocked(u8),
    /// Something was seen.
    Saw(u8),
}

/// Method parameters.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Params {
    /// No parameters.
    #[default]
    None,
    /// A route.
    Route(u8),
}

/// The planner's model of a command.
pub type Model = Box<dyn Fn(&Cmd, &mut State, &mut Rng) -> Sampled + Send + Sync>;

/// The test domain.
pub struct TestDomain {
    pub methods: Vec<Method<TestDomain>>,
    model: Model,
    timeouts: Vec<(Cmd, f64)>,
    /// A command whose timeout panics (a domain bug).
    timeout_panics: Option<Cmd>,
    default_timeout: f64,
    rewards: Vec<(Cmd, f64)>,
    costs: Vec<(Cmd, f64)>,
    waits: Vec<(Cmd, u8)>,
    classes: Option<fn(&Task) -> Option<u16>>,
}

impl TestDomain {
    /// A domain with these methods; every command's model succeeds at cost 1.
    pub fn new(methods: Vec<Method<TestDomain>>) -> Self {
        TestDomain {
            methods,
            model: Box::new(|_, _, _| Sampled::success(1.0)),
            timeouts: Vec::new(),
            timeout_panics: None,
            default_timeout: 600.0,
            rewards: Vec::new(),
            costs: Vec::new(),
            waits: Vec::new(),
            classes: None,
        }
    }

    /// The domain's `task_class` (none by default).
    pub fn with_task_class(mut self, class: fn(&Task) -> Option<u16>) -> Self {
        self.classes = Some(class);
        self
    }

    /// `command` is a wait on the belief: until the robot has reported
    /// seeing `x` (`Domain::wait_condition`).
    pub fn with_wait(mut self, command: Cmd, x: u8) -> Self {
        self.waits.push((command, x));
        self
    }

    /// The fixed cost the domain books for `command` (`Domain::cost`).
    pub fn with_cost(mut self, command: Cmd, cost: f64) -> Self {
        self.costs.push((command, cost));
        self
    }

    /// Another command model for the planner.
    pub fn with_model(
        mut self,
        model: impl Fn(&Cmd, &mut State, &mut Rng) -> Sampled + Send + Sync + 'static,
    ) -> Self {
        self.model = Box::new(model);
        self
    }

    /// The actor's timeout for one command.
    pub fn with_timeout(mut self, command: Cmd, seconds: f64) -> Self {
        self.timeouts.push((command, seconds));
        self
    }

    /// Asking for `command`'s timeout panics.
    pub fn with_panicking_timeout(mut self, command: Cmd) -> Self {
        self.timeout_panics = Some(command);
        self
    }

    /// The actor's timeout for every other command.
    pub fn with_default_timeout(mut self, seconds: f64) -> Self {
        self.default_timeout = seconds;
        self
    }

    /// The reward a successful command earns.
    pub fn with_reward(mut self, command: Cmd, reward: f64) -> Self {
        self.rewards.push((command, reward));
        self
    }
}

impl Domain for TestDomain {
    type State = State;
    type Task = Task;
    type Command = Cmd;
    type Params = Params;
    type Observation = Obs;

    fn methods(&self) -> &[Method<TestDomain>] {
        &self.methods
    }

    fn model(&self, command: &Cmd, state: &mut State, rng: &mut Rng) -> Sampled {
        (self.model)(command, state, rng)
    }

    fn reward(&self, command: &Cmd, ok: bool, _after: &State) -> f64 {
        if !ok {
            return 0.0;
        }
        lookup(&self.rewards, command).unwrap_or(0.0)
    }

    fn wait_condition(&self, command: &Cmd, state: &State) -> Option<bool> {
        let x = self.waits.iter().find(|(c, _)| c == command)?.1;
        Some(state.seen.contains(&x))
    }

    fn task_class(&self, task: &Task) -> Option<u16> {
        self.classes.and_then(|class| class(task))
    }

    fn cost(&self, command: &Cmd, _ok: bool) -> Option<Seconds> {
        lookup(&self.costs, command).map(Seconds)
    }

    fn observe(&self, state: &mut State, observation: &Obs) {
        match *observation {
            Obs::Blocked(r) => {
                if !state.blocked.contains(&r) {
                    state.blocked.push(r);
                }
            }
            Obs::Saw(x) => state.seen.push(x),
        }
    }

    fn timeout(&self, command: &Cmd) -> Seconds {
        assert!(self.timeout_panics != Some(*command), "no timeout for {command:?}");
        Seconds(lookup(&self.timeouts, command).unwrap_or(self.default_timeout))
    }
}

fn lookup(table: &[(Cmd, f64)], command: &Cmd) -> Option<f64> {
    table.iter().find(|(c, _)| c == command).map(|&(_, v)| v)
}

/// A method for `task` with one instance per route (in the given order),
/// applicable while its route is not blocked; its body drives the route.
pub fn drive_method(name: &str, task: Task, routes: &[u8]) -> Method<TestDomain> {
    let routes = routes.to_vec();
    Method::new(name, move |t| *t == task, drive_body)
        .params(move |_, _, out| out.extend(routes.iter().map(|&r| Params::Route(r))))
        .pre(|_, p, s: &State| match p {
            Params::Route(r) => !s.blocked.contains(r),
            Params::None => false,
        })
}

fn drive_body(cx: &mut dyn Context<TestDomain>, _task: &Task, params: &Params) -> Outcome {
    match *params {
        Params::Route(r) => cx.command(Cmd::Drive(r)),
        Params::None => Err(Fail::because("drive needs a route")),
    }
}

/// A method for `task` whose body runs `ops` in sequence.
pub fn ops_method(name: &str, task: Task, ops: &[u8]) -> Method<TestDomain> {
    let ops = ops.to_vec();
    Method::new(
        name,
        move |t| *t == task,
        move |cx, _, _| {
            for &o in &ops {
                cx.command(Cmd::Op(o))?;
            }
            Ok(())
        },
    )
}

/// The scripted truth behind a [`SimPlatform`].
#[derive(Clone, Debug, Default)]
pub struct ScriptWorld {
    durations: Vec<(Cmd, f64)>,
    failures: Vec<(Cmd, u32)>,
    never: Vec<Cmd>,
    on_fail: Vec<(Cmd, Vec<Obs>)>,
    on_ok: Vec<(Cmd, Vec<Obs>)>,
    events: VecDeque<(f64, Task, Vec<Obs>)>,
    random: Option<(Rng, f64)>,
    /// Every command started, with its start time.
    pub started: Vec<(Cmd, f64)>,
    /// Every command finished, with its end time and outcome.
    pub finished: Vec<(Cmd, f64, bool)>,
    /// The id of every command started, and the command finished under it.
    pub ids: Vec<(CommandId, Option<Cmd>)>,
}

impl ScriptWorld {
    /// Every command succeeds after one second.
    pub fn new() -> Self {
        ScriptWorld::default()
    }

    /// `command` takes `seconds`.
    pub fn duration(mut self, command: Cmd, seconds: f64) -> Self {
        self.durations.push((command, seconds));
        self
    }

    /// The next `times` attempts of `command` fail.
    pub fn fail(mut self, command: Cmd, times: u32) -> Self {
        self.failures.push((command, times));
        self
    }

    /// `command` never answers.
    pub fn never(mut self, command: Cmd) -> Self {
        self.never.push(command);
        self
    }

    /// When `command` fails, the robot observes `obs`.
    pub fn on_fail(mut self, command: Cmd, obs: Vec<Obs>) -> Self {
        self.on_fail.push((command, obs));
        self
    }

    /// When `command` succeeds, the robot observes `obs`.
    pub fn on_ok(mut self, command: Cmd, obs: Vec<Obs>) -> Self {
        self.on_ok.push((command, obs));
        self
    }

    /// At `at` seconds the world raises `event` with `obs`.
    pub fn event(mut self, at: f64, event: Task, obs: Vec<Obs>) -> Self {
        let k = self.events.iter().position(|e| e.0 > at).unwrap_or(self.events.len());
        self.events.insert(k, (at, event, obs));
        self
    }

    /// Besides the script, every command fails with probability `p`.
    pub fn random_failures(mut self, seed: u64, p: f64) -> Self {
        self.random = Some((Rng::seed(seed), p));
        self
    }
}

impl World<TestDomain> for ScriptWorld {
    fn start(&mut self, id: CommandId, command: &Cmd, now: Seconds) -> Option<Seconds> {
        self.started.push((*command, now.0));
        self.ids.push((id, None));
        if self.never.contains(command) {
            return None;
        }
        Some(Seconds(lookup(&self.durations, command).unwrap_or(1.0)))
    }

    fn finish(
        &mut self,
        id: CommandId,
        command: &Cmd,
        _started: Seconds,
        now: Seconds,
    ) -> Report<TestDomain> {
        if let Some(e) = self.ids.iter_mut().find(|(i, _)| *i == id) {
            e.1 = Some(*command);
        }
        let scripted = self.failures.iter_mut().find(|(c, n)| c == command && *n > 0);
        let ok = match scripted {
            Some((_, n)) => {
                *n -= 1;
                false
            }
            None => match &mut self.random {
                Some((rng, p)) => !rng.chance(*p),
                None => true,
            },
        };
        let table = if ok { &self.on_ok } else { &self.on_fail };
        let observations =
            table.iter().filter(|(c, _)| c == command).flat_map(|(_, o)| o.clone()).collect();
        self.finished.push((*command, now.0, ok));
        Report { ok, observations }
    }

    fn next_event(&self) -> Option<Seconds> {
        self.events.front().map(|e| Seconds(e.0))
    }

    fn take_event(&mut self, _now: Seconds) -> Option<(Task, Vec<Obs>)> {
        self.events.pop_front().map(|(_, t, o)| (t, o))
    }
}

/// The simulated platform over a script.
pub type Sim = SimPlatform<TestDomain, ScriptWorld>;

/// What a finished simulated run left behind.
pub struct Run {
    pub report: RunReport<TestDomain>,
    pub state: State,
    pub world: ScriptWorld,
}

/// Actor settings for a mode and a seed.
pub fn settings(mode: Mode, seed: u64) -> ActorSettings {
    let mut s = ActorSettings::new(mode);
    s.seed = seed;
    s
}

/// Run `roots` to the end on a simulated platform over `world`.
pub fn run_sim(
    domain: &TestDomain,
    utility: opmodel::Utility,
    settings: ActorSettings,
    world: ScriptWorld,
    state: State,
    roots: &[Task],
) -> Run {
    let mut actor = Actor::new(domain, utility, settings, SimPlatform::new(world), state)
        .expect("valid actor settings");
    for &r in roots {
        actor.submit(r);
    }
    actor.run_until_idle().expect("the simulated platform does not fail");
    let state = actor.state().clone();
    let world = actor.platform().world.clone();
    Run { report: actor.into_report(), state, world }
}

/// Run `roots` in `Mode::First` with the efficiency utility from a default state.
pub fn run_first(domain: &TestDomain, world: ScriptWorld, roots: &[Task]) -> Run {
    run_sim(
        domain,
        opmodel::Utility::efficiency(),
        settings(Mode::First, 0),
        world,
        State::default(),
        roots,
    )
}

/// An actor in `mode` (seed 0) on `platform`, with the efficiency utility,
/// from a default state.
pub fn actor_on<P: Platform<TestDomain>>(
    domain: &TestDomain,
    mode: Mode,
    platform: P,
) -> Actor<'_, TestDomain, P> {
    Actor::new(
        domain,
        opmodel::Utility::efficiency(),
        settings(mode, 0),
        platform,
        State::default(),
    )
    .expect("valid actor settings")
}

/// Run a platform to the end.
pub fn run_on<P: Platform<TestDomain>>(
    domain: &TestDomain,
    mode: Mode,
    platform: P,
    roots: &[Task],
) -> RunReport<TestDomain> {
    let mut actor = actor_on(domain, mode, platform);
    for &r in roots {
        actor.submit(r);
    }
    actor.run_until_idle().expect("the platform does not fail");
    actor.into_report()
}

/// The commands the actor dispatched, in order.
pub fn commands(report: &RunReport<TestDomain>) -> Vec<Cmd> {
    report.commands.iter().map(|c| c.command).collect()
}

/// The instances chosen in a record, in order (retries included).
pub fn choices(entries: &[Entry<TestDomain>]) -> Vec<Instance<TestDomain>> {
    entries
        .iter()
        .filter_map(|e| match e {
            Entry::Choose(i) => Some(i.clone()),
            _ => None,
        })
        .collect()
}

/// The routes chosen in a record, in order (retries included).
pub fn routes(entries: &[Entry<TestDomain>]) -> Vec<u8> {
    choices(entries)
        .into_iter()
        .filter_map(|i| match i.params {
            Params::Route(r) => Some(r),
            Params::None => None,
        })
        .collect()
}

/// The ok flags of the attempts ended in a record, in order.
pub fn attempt_ends(entries: &[Entry<TestDomain>]) -> Vec<bool> {
    entries
        .iter()
        .filter_map(|e| match e {
            Entry::AttemptEnd { ok } => Some(*ok),
            _ => None,
        })
        .collect()
}

/// The names of the methods chosen in a record, in order.
pub fn chosen_methods(domain: &TestDomain, entries: &[Entry<TestDomain>]) -> Vec<String> {
    choices(entries)
        .iter()
        .map(|i| domain.methods[i.method.0 as usize].name().to_string())
        .collect()
}

/// When a [`Faulty`] platform's link goes down.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Cut {
    /// Never.
    Never,
    /// When the actor dispatches this command.
    AtDispatch(Cmd),
    /// When the actor next waits once this many commands have ended.
    AfterEnded(usize),
}

/// A simulated platform with faults: it refuses some commands outright at
/// dispatch, refuses others later (from `wait`, as a robot that first took
/// the command), and can lose its link.
pub struct Faulty {
    /// The simulated robot behind the faults.
    pub sim: Sim,
    /// Commands refused at dispatch (each once).
    pub refuse: Vec<Cmd>,
    /// Commands taken, then refused at the next wait (each once).
    pub refuse_late: Vec<Cmd>,
    /// When the link goes down (for good).
    pub cut: Cut,
    late: Vec<(rae::CommandId, Cmd)>,
    ended: usize,
    down: bool,
}

impl Faulty {
    /// No faults yet over `world`.
    pub fn new(world: ScriptWorld) -> Self {
        Faulty {
            sim: SimPlatform::new(world),
            refuse: Vec::new(),
            refuse_late: Vec::new(),
            cut: Cut::Never,
            late: Vec::new(),
            ended: 0,
            down: false,
        }
    }
}

fn take(list: &mut Vec<Cmd>, command: &Cmd) -> bool {
    let found = list.iter().position(|c| c == command);
    found.map(|k| list.remove(k)).is_some()
}

impl Platform<TestDomain> for Faulty {
    fn now(&self) -> Seconds {
        self.sim.now()
    }

    fn dispatch(&mut self, id: rae::CommandId, command: &Cmd) -> Result<(), rae::PlatformError> {
        self.down |= self.cut == Cut::AtDispatch(*command);
        if self.down {
            return Err(rae::PlatformError::Disconnected("cable pulled".into()));
        }
        if take(&mut self.refuse, command) {
            return Err(rae::PlatformError::Refused { id: id.0, why: "arm not ready".into() });
        }
        if take(&mut self.refuse_late, command) {
            self.late.push((id, *command));
            return Ok(());
        }
        self.sim.dispatch(id, command)
    }

    fn cancel(&mut self, id: rae::CommandId) {
        self.sim.cancel(id)
    }

    fn wait(
        &mut self,
        until: Seconds,
    ) -> Result<Option<rae::Status<TestDomain>>, rae::PlatformError> {
        self.down |= self.cut == Cut::AfterEnded(self.ended);
        if self.down {
            return Err(rae::PlatformError::Disconnected("cable pulled".into()));
        }
        if let Some((id, _)) = self.late.pop() {
            return Err(rae::PlatformError::Refused { id: id.0, why: "busy".into() });
        }
        let status = self.sim.wait(until)?;
        if matches!(status, Some(rae::Status::Done { .. })) {
            self.ended += 1;
        }
        Ok(status)
    }
}
