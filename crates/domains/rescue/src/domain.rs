//! The domain value: the problem's map, the methods, the models (the
//! command functions with the planner's generator), costs, the heuristic.

use crate::commands;
use crate::map::Map;
use crate::types::{assign, Command, Observation, Params, State, Task};
use opmodel::{Cost, Domain, Invalid, Method, Rng, Sampled, Seconds};
use std::sync::Arc;

/// What the reference's heuristic `h2` returns as infinity, made finite: the
/// efficiency combination `e h / (e + h)` then gives `e` (what the rollout
/// earned), as the reference's `inf` does, without dividing infinities.
pub const NO_ESTIMATE: f64 = 1e9;

/// The rescue domain for one problem's map.
pub struct Rescue {
    map: Arc<Map>,
    methods: Vec<Method<Rescue>>,
}

impl Rescue {
    /// The domain over a problem's map.
    pub fn new(map: Arc<Map>) -> Rescue {
        Rescue { map, methods: crate::methods::all() }
    }

    /// The problem's rigid facts and duration tables.
    pub fn map(&self) -> &Map {
        &self.map
    }
}

impl Domain for Rescue {
    type State = State;
    type Task = Task;
    type Command = Command;
    type Params = Params;
    type Observation = Observation;

    fn methods(&self) -> &[Method<Rescue>] {
        &self.methods
    }

    /// The reference's command function, its `Sense` drawn from the
    /// planner's generator; the rollout's clock advances by the command's
    /// `DURATION.COUNTER` entry (its cost).
    fn model(&self, command: &Command, state: &mut State, rng: &mut Rng) -> Sampled {
        let ok = commands::apply(&self.map, command, state, &mut |_, p| rng.chance(p));
        let cost = self.map.counter.of(command);
        if ok {
            Sampled::success(cost)
        } else {
            Sampled::failure(cost)
        }
    }

    fn observe(&self, state: &mut State, seen: &Observation) {
        match *seen {
            Observation::RobotAt { robot, at } => state.loc[robot.0 as usize] = at,
            Observation::Medicine { robot, units } => state.medicine[robot.0 as usize] = units,
            Observation::PersonStatus { person, status } => {
                state.person_status[person.0 as usize] = status
            }
            Observation::PersonReal { person, status } => {
                state.person_real[person.0 as usize] = status
            }
            Observation::LocStatus { at, status } => assign(&mut state.loc_status, at, status),
            Observation::LocReal { at, status } => assign(&mut state.loc_real, at, status),
            Observation::Altitude { robot, altitude } => {
                state.altitude[robot.0 as usize] = Some(altitude)
            }
            Observation::Image { robot, image } => state.image[robot.0 as usize] = Some(image),
        }
    }

    /// The reference's cost of a command: its `DURATION.COUNTER` entry (the
    /// reference's `GetUtility`/`GetEfficiency` read COUNTER; TIME is read
    /// only in its `Clock` mode, never in the benchmark runs). A failed
    /// command costs the same here; the reference books 20 for it, which is
    /// `Rules::failure_cost`. `fail` has no entry and costs 0.
    fn cost(&self, command: &Command, _ok: bool) -> Option<Cost> {
        Some(Seconds(self.map.counter.of(command)))
    }

    /// The reference's default heuristic `h2` (declared for `survey` roots
    /// only): infinite when the drone is at the surveyed location, else
    /// 1 / its distance to it. The drone never moves in this domain, so it
    /// is the latter unless it starts there. Other roots have none (the
    /// reference would fail looking it up); 0.
    fn heuristic(&self, root: &Task, _task: &Task, state: &State) -> f64 {
        match *root {
            Task::Survey { robot, at } => {
                let here = state.loc[robot.0 as usize];
                if here == at {
                    NO_ESTIMATE
                } else {
                    1.0 / here.euclidean(at)
                }
            }
            _ => 0.0,
        }
    }

    fn features(&self) -> Option<&dyn opmodel::Features<Self>> {
        Some(self)
    }

    fn check_state(&self, state: &State) -> Result<(), Invalid> {
        crate::check::state(&self.map, state)
    }

    fn check_task(&self, task: &Task) -> Result<(), Invalid> {
        crate::check::task(&self.map, task)
    }

    fn check_command(&self, command: &Command) -> Result<(), Invalid> {
        crate::check::command(&self.map, command)
    }

    fn check_observation(&self, seen: &Observation) -> Result<(), Invalid> {
        crate::check::observation(&self.map, seen)
    }

    /// Every method refines whole variants of `Task`.
    fn task_class(&self, task: &Task) -> Option<u16> {
        Some(match task {
            Task::MoveTo { .. } => 0,
            Task::Rescue { .. } => 1,
            Task::HelpPerson { .. } => 2,
            Task::GetSupplies { .. } => 3,
            Task::Survey { .. } => 4,
            Task::GetRobot => 5,
            Task::AdjustAltitude { .. } => 6,
        })
    }
}
