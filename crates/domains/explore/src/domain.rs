//! The `Domain` impl: the planner's command models, costs, observations and
//! the reference's heuristic `h2`.

use crate::ids::{Robot, Thing, Where};
use crate::methods::{self, Params, Task};
use crate::state::{self, p, Bot, Command, State};
use crate::terrain::Terrain;
use opmodel::{Cost, Domain, Method, Rng, Sampled, Seconds};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// What the simulated robots report after a command: the new values of the
/// state variables it may have changed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Observation {
    /// A robot's location, charge, data and load.
    Robot(Robot, Bot),
    /// Where a thing is.
    Thing(Thing, Where),
}

/// The heuristic value standing for the reference's `float("inf")` (a
/// rollout cut where the robot already stands at its targets): large
/// enough that combining it with the efficiency earned, `e h / (e + h)`,
/// leaves that efficiency, as the reference's infinite utility does; finite,
/// so that values stay numbers.
pub const NO_PENALTY: f64 = 1e12;

/// The explore domain of one problem: its terrain and the methods.
pub struct Explore {
    terrain: Arc<Terrain>,
    methods: Vec<Method<Explore>>,
}

impl Explore {
    /// The domain over a problem's terrain.
    pub fn new(terrain: Arc<Terrain>) -> Explore {
        Explore { terrain, methods: methods::all() }
    }

    /// The problem's rigid data.
    pub fn terrain(&self) -> &Terrain {
        &self.terrain
    }

    /// The reference's heuristic `h2` for a root task in `s`: for
    /// `doActivities`, 1 over the summed distances from the robot to each
    /// activity's location; for `handleEmergency`, 1 over the distance to
    /// the alien; [`NO_PENALTY`] at distance 0. The reference declares no
    /// heuristic for other root tasks (a cut there stops it with an
    /// error): 0 here.
    pub fn h2(&self, root: &Task, s: &State) -> f64 {
        let t = &self.terrain;
        let dist = match root {
            Task::DoActivities { robot, activities } => {
                let from = s.bot(*robot).at;
                activities.iter().map(|&(_, l)| t.distance(from, l).unwrap_or(0.0)).sum::<f64>()
            }
            Task::HandleEmergency { robot, at } => t.distance(s.bot(*robot).at, *at).unwrap_or(0.0),
            _ => return 0.0,
        };
        if dist == 0.0 {
            NO_PENALTY
        } else {
            1.0 / dist
        }
    }
}

impl Domain for Explore {
    type State = State;
    type Task = Task;
    type Command = Command;
    type Params = Params;
    type Observation = Observation;

    fn methods(&self) -> &[Method<Explore>] {
        &self.methods
    }

    fn features(&self) -> Option<&dyn opmodel::Features<Self>> {
        Some(self)
    }

    /// The reference's command function in planning mode: a flight
    /// succeeds with 0.75 whatever the weather (`SenseFly`). A command that
    /// ran costs its duration; one refused costs nothing (see `cost`).
    fn model(&self, c: &Command, s: &mut State, rng: &mut Rng) -> Sampled {
        let ran = state::run(&self.terrain, c, s, p::FLY_MODEL, rng);
        let took = if ran.timed { state::duration(&self.terrain, c) } else { 0.0 };
        if ran.ok {
            Sampled::success(took)
        } else {
            Sampled::failure(took)
        }
    }

    fn observe(&self, s: &mut State, seen: &Observation) {
        match *seen {
            Observation::Robot(r, b) => *s.bot_mut(r) = b,
            Observation::Thing(t, w) => s.things[t.0 as usize] = w,
        }
    }

    /// A success costs its COUNTER entry, as the reference's efficiency
    /// books it, even when it took no time (a move or flight to where the
    /// robot is); a failure costs what it took (or the rules' failure cost).
    fn cost(&self, c: &Command, ok: bool) -> Option<Cost> {
        ok.then(|| Seconds(state::duration(&self.terrain, c)))
    }

    fn heuristic(&self, root: &Task, _task: &Task, s: &State) -> f64 {
        self.h2(root, s)
    }

    fn task_class(&self, t: &Task) -> Option<u16> {
        // The variant: every method here refines whole variants.
        Some(t.variant())
    }
}
