//! # domain_deliver: the reference's deliver domain ("OF", order fulfilment)
//!
//! Robots fetch objects of the ordered classes from the warehouse floor,
//! load them into a machine that wraps them into a package, and carry the
//! package to the shipping dock; objects may first be gathered on a pallet.
//! Commands fail now and then (a dropped item, a jammed machine) and are
//! done again up to three times; robots and machines are reserved by the
//! orders that use them, and an order waits for them.
//!
//! Written in this project's words from the authors'
//! `domains/deliver/domain_deliver.py` and `env_deliver.py`
//! (patras91/rae_release, BSD-3): the same tasks, methods in the same order,
//! the same checks, outcome probabilities and durations. Its problems are
//! converted to TOML by `tools/reference/convert_deliver.py` (format:
//! [`problem`], README.md).
//!
//! **Time and cost.** The reference runs in its `Counter` clock mode: a
//! command's `DURATION.COUNTER` entry, drawn with numpy's generator as it
//! stands, is the simulated time it takes (`World::start`); the same entry
//! called right after `numpy.random.seed(5000)` is the cost booked for
//! efficiency, in acting and in its planner's rollouts alike, so one figure
//! per command kind (plus the distance for a move): [`Deliver`]'s
//! `Domain::cost`, booked under `ActingCost::Model`. `DURATION.TIME` is for
//! its wall-clock mode only and is not used. A failed command books 20 in
//! the reference (`Rules::failure_cost`); the `fail` command books 20 always.
//!
//! Files: `types.rs` the vocabulary and state, `problem.rs` the format and
//! its checks (`map.rs` the floor plan, `durations.rs` the duration
//! tables), `commands.rs` what commands do (model and world share it),
//! `methods.rs` the methods, `world.rs` the simulated factory, `suite.rs`
//! the benchmark interface, `mt.rs` the reference's random generators.
//!
//! This room must not know about the CLI, other domains or the side-by-side
//! scripts: it gives the engine a domain and the suite a [`DomainSuite`].

mod commands;
mod durations;
mod features;
mod map;
mod methods;
mod mt;
pub mod problem;
mod suite;
mod types;
mod world;

use std::sync::Arc;

use opmodel::{Cost, Domain, Method, Rng, Sampled, Seconds};

pub use commands::{step, wants_redo, Step, P_LOAD, P_MOVE, P_PICKUP, P_PUTDOWN, REDO};
pub use features::FEATURE_VERSION;
pub use methods::{focus, shuffled};
pub use mt::{NumpyLegacy, PyRandom};
pub use problem::{Problem, ProblemError};
pub use suite::{run, DomainSuite, RunOptions, ROUND_SECONDS};
pub use types::*;
pub use world::Factory;

/// What the reference books for a failure and for its `fail` command.
pub const FAILURE_COST: f64 = 20.0;

/// The deliver domain for one problem.
pub struct Deliver {
    problem: Arc<Problem>,
    methods: Vec<Method<Deliver>>,
    /// The reference's booked cost of each command kind (see the crate doc).
    costs: Costs,
    machine_at: Vec<Loc>,
    /// The reference's planner quirk, if kept (see [`Deliver::reference_planner`]).
    planner_sense: Option<f64>,
}

/// The draws of the reference's planner: numpy reseeded with 5000 by the
/// booking of the command before, so every `Sense` reads the same uniform.
struct ReseededSense<'a> {
    rng: &'a mut Rng,
    uniform: f64,
}

impl problem::Chance for ReseededSense<'_> {
    fn normal(&mut self, mean: f64, sd: f64) -> f64 {
        // Rollout durations only move the rollout's clock (the reference's
        // planner draws none); keep them from the planner's generator.
        self.rng.normal(mean, sd)
    }
    fn sense(&mut self, p_ok: f64, p_fail: f64) -> bool {
        self.uniform < p_ok / (p_ok + p_fail)
    }
}

#[derive(Clone, Copy, Debug)]
struct Costs {
    wrap: f64,
    pickup: f64,
    putdown: f64,
    load: f64,
    move_base: f64,
    move_plus_dist: bool,
    acquire: f64,
    free: f64,
    wait: f64,
}

impl Deliver {
    /// The domain of `problem`.
    pub fn new(problem: Problem) -> Deliver {
        let problem = Arc::new(problem);
        let t = &problem.durations.counter;
        let costs = Costs {
            wrap: t.wrap.reference_cost(0.0),
            pickup: t.pickup.reference_cost(0.0),
            putdown: t.putdown.reference_cost(0.0),
            load: t.load_machine.reference_cost(0.0),
            move_base: t.move_robot.reference_cost(0.0),
            move_plus_dist: matches!(t.move_robot, problem::Duration::PlusDistance { .. }),
            acquire: t.acquire_robot.reference_cost(0.0),
            free: t.free_robot.reference_cost(0.0),
            wait: t.wait.reference_cost(0.0),
        };
        Deliver {
            methods: methods::methods(&problem),
            machine_at: problem.machine_locations(),
            costs,
            problem,
            planner_sense: None,
        }
    }

    /// The domain with the reference's planner quirk: its rollouts run the
    /// command functions with numpy's global generator, which booking every
    /// command's cost reseeds with 5000 (`UPOM.GetUtility`), so each
    /// `Sense` reads the first uniform after `seed(5000)` and one normal
    /// draw: 0.7277 (the command before a wrap is always a load or a wrap,
    /// both normal-cost; after a move the uniform is 0.2290, which decides
    /// no probability of this domain differently). Commands then never fail
    /// by chance in rollouts, and a wrap jams only from 32 uses on.
    pub fn reference_planner(mut self) -> Deliver {
        let mut n = NumpyLegacy::seeded(5000);
        n.gauss();
        self.planner_sense = Some(n.random_sample());
        self
    }

    /// The problem.
    pub fn problem(&self) -> &Problem {
        &self.problem
    }

    /// The root tasks with their arrival rounds.
    pub fn roots(&self) -> Vec<(u32, Task)> {
        self.problem
            .tasks
            .iter()
            .map(|a| (a.round, Task::OrderStart { order: a.order.clone() }))
            .collect()
    }

    /// The reference's heuristic `Heuristic2` for an order: 100 over one
    /// plus the sum, over the ordered classes, of the shortest ground
    /// distance from an object of the class (carried or loaded ones where
    /// their robot or machine is) to the shipping dock.
    pub fn order_heuristic(&self, order: &[ClassId], s: &State) -> f64 {
        let mut total = 1.0;
        for c in order {
            let mut best = f64::INFINITY;
            for o in &self.problem.classes[c.0 as usize].objects {
                let at = s.location_of(s.object(*o).at, &self.machine_at);
                if let Some(d) = self.problem.map.distance(at, self.problem.shipping_doc) {
                    best = best.min(d);
                }
            }
            total += best;
        }
        100.0 / total
    }
}

impl Domain for Deliver {
    type State = State;
    type Task = Task;
    type Command = Command;
    type Params = Params;
    type Observation = Observation;

    fn methods(&self) -> &[Method<Deliver>] {
        &self.methods
    }

    /// The reference's command functions, with the planner's generator.
    fn model(&self, c: &Command, s: &mut State, rng: &mut Rng) -> Sampled {
        let st = match self.planner_sense {
            None => step(&self.problem, c, s, rng),
            Some(uniform) => step(&self.problem, c, s, &mut ReseededSense { rng, uniform }),
        };
        let sampled =
            if st.ok { Sampled::success(st.seconds) } else { Sampled::failure(st.seconds) };
        sampled.labelled(st.label())
    }

    fn observe(&self, s: &mut State, seen: &Observation) {
        match *seen {
            Observation::Robot(r, robot) => *s.robot_mut(r) = robot,
            Observation::Machine(m, machine) => *s.machine_mut(m) = machine,
            Observation::Object(o, at) => s.objects[o.0 as usize].at = at,
            Observation::Package(p) => match s.packages.iter_mut().find(|k| k.order == p.order) {
                Some(k) => *k = p,
                None => s.packages.push(p),
            },
            Observation::Redo(id) => {
                if !s.redo.contains(&id) {
                    s.redo.push(id);
                }
            }
        }
    }

    /// The reference's booked cost (see the crate doc); failures as well,
    /// unless the rules book them at 20.
    fn cost(&self, c: &Command, _ok: bool) -> Option<Cost> {
        let k = &self.costs;
        Some(Seconds(match c {
            Command::Fail => FAILURE_COST,
            Command::Wrap { .. } => k.wrap,
            Command::Pickup { .. } => k.pickup,
            Command::Putdown { .. } => k.putdown,
            Command::LoadMachine { .. } => k.load,
            Command::MoveRobot { dist, .. } => {
                k.move_base + if k.move_plus_dist { *dist } else { 0.0 }
            }
            Command::AcquireRobot { .. } => k.acquire,
            Command::FreeRobot { .. } => k.free,
            Command::Wait => k.wait,
        }))
    }

    /// The reference's `Heuristic2`, of the rollout's root order (its
    /// planner evaluates the heuristic of the root task at every cut).
    fn features(&self) -> Option<&dyn opmodel::Features<Self>> {
        Some(self)
    }

    fn heuristic(&self, root: &Task, _task: &Task, s: &State) -> f64 {
        match root {
            Task::OrderStart { order } | Task::Order { order, .. } => {
                self.order_heuristic(order, s)
            }
            _ => 0.0,
        }
    }

    fn task_class(&self, t: &Task) -> Option<u16> {
        Some(match t {
            Task::OrderStart { .. } => 0,
            Task::Order { .. } => 1,
            Task::PickupAndLoad { .. } => 2,
            Task::UnloadAndDeliver { .. } => 3,
            Task::MoveToPallet { .. } => 4,
            Task::Redo(_) => 5,
        })
    }
}
