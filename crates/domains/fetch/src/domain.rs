//! The `Domain` implementation: models, observations, costs, the heuristic,
//! and the checks of data from outside.

use crate::commands::{self, counter_cost, Perceive};
use crate::methods;
use crate::problem::Problem;
use crate::types::{Command, FailWhy, Loc, Observation, Pos, Robot, State, Task, Thing};
use opmodel::check::index;
use opmodel::{Cost, Domain, Invalid, Method, Rng, Sampled, Seconds};
use std::sync::Arc;

/// The fetch domain for one problem (its map, durations and charger).
///
/// Costs and time: the reference's efficiency counts each command that
/// succeeded by its `DURATION.COUNTER` entry and each that failed as 20 (its
/// rule, `Rules::failure_cost`); its simulated clock (counter mode, the
/// default) advances by the same COUNTER entries, except that
/// `moveToEmergency` is timed by `move`'s entry and a command that returns
/// before running (a refused precondition, a move to where the robot is, a
/// location already viewed, `fail`) takes no time. `DURATION.TIME` serves its
/// wall-clock mode only. So [`Domain::cost`] gives the COUNTER entry of a
/// command that succeeded (booked under `ActingCost::Model`), the world and
/// the model take the reference's clock times, and a failed command costs
/// what it took unless a failure cost is set. Task arrival times are the
/// reference's task counter values (one per round of its stacks), read as
/// seconds of this clock.
pub struct Fetch {
    /// The problem: map, durations, charger.
    pub problem: Arc<Problem>,
    /// Which clock the run keeps.
    pub clock: Clock,
    methods: Vec<Method<Fetch>>,
}

/// The clock a run keeps: what task arrival times count, and how long
/// commands take in the world.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Clock {
    /// Ours: commands take their reference clock time (COUNTER seconds),
    /// arrivals are read as seconds, method bodies start in no time.
    #[default]
    Seconds,
    /// The reference's acting clock: one tick per round of its stacks.
    /// There each stack takes one step per round, in the order the stacks
    /// were made: the start of a method body, or a command, which runs at
    /// once (its thread changes the one state before the next stack moves)
    /// and is answered at the stack's next turn; the task counter that times
    /// arrivals counts rounds, and a new stack moves after the old ones.
    /// Here each method body starts with a [`Command::Step`], every command
    /// is followed by one, a Step ends at the next whole tick (Steps ending
    /// at one tick end in the order they were sent, a thousandth apart),
    /// every other command takes no time, and a task arrives half a tick
    /// after its counter value: so root tasks interleave step for step as
    /// there, and see each other's effects as there (`Rules::reference_world`).
    Steps,
}

impl Fetch {
    /// The domain for `problem`, on our clock.
    pub fn new(problem: Arc<Problem>) -> Fetch {
        Fetch::with_clock(problem, Clock::Seconds)
    }

    /// The domain for `problem`, on `clock`.
    pub fn with_clock(problem: Arc<Problem>, clock: Clock) -> Fetch {
        Fetch { problem, clock, methods: methods::all() }
    }
}

impl Domain for Fetch {
    type State = State;
    type Task = Task;
    type Command = Command;
    type Params = ();
    type Observation = Observation;

    fn methods(&self) -> &[Method<Fetch>] {
        &self.methods
    }

    fn model(&self, command: &Command, state: &mut State, rng: &mut Rng) -> Sampled {
        let ran = commands::run(&self.problem, command, state, rng, Perceive::Sample);
        if ran.ok {
            Sampled::success(ran.seconds)
        } else {
            Sampled::failure(ran.seconds)
        }
    }

    fn observe(&self, s: &mut State, seen: &Observation) {
        match *seen {
            Observation::RobotAt(r, l) => s.robot_mut(r).loc = l,
            Observation::Charge(r, c) => s.robot_mut(r).charge = c,
            Observation::Load(r, t) => s.robot_mut(r).load = t,
            Observation::ThingAt(t, p) => s.pos[t.0 as usize] = p,
            Observation::Viewed(li) => s.viewed[li] = true,
            Observation::EmergencyOver(r) => s.robot_mut(r).emergency = false,
        }
    }

    /// The reference's `Heuristic2` (its `--heuristic domainSpecific`): five
    /// times the charge of the root task's robot, for fetch and search roots
    /// (the only ones it declares; an emergency root never plans: each of its
    /// tasks has one method).
    fn heuristic(&self, root: &Task, _task: &Task, state: &State) -> f64 {
        match *root {
            Task::Fetch { r, .. } | Task::Search { r, .. } => 5.0 * state.robot(r).charge as f64,
            _ => 0.0,
        }
    }

    fn cost(&self, command: &Command, ok: bool) -> Option<Cost> {
        if ok {
            counter_cost(&self.problem.counter, command).map(Seconds)
        } else {
            None
        }
    }

    fn wait_condition(&self, command: &Command, state: &State) -> Option<bool> {
        match *command {
            Command::Wait { r } => Some(!state.robot(r).emergency),
            _ => None,
        }
    }

    fn task_class(&self, task: &Task) -> Option<u16> {
        // The variant: every method here refines whole variants.
        Some(task.variant())
    }

    fn features(&self) -> Option<&dyn opmodel::Features<Self>> {
        Some(self)
    }

    fn check_state(&self, s: &State) -> Result<(), Invalid> {
        let p = &self.problem;
        if s.robots.len() != p.robot_names.len() {
            return Err(Invalid::new(
                "robots",
                format!("{} robots, the problem has {}", s.robots.len(), p.robot_names.len()),
            ));
        }
        if s.pos.len() != p.thing_names.len() {
            return Err(Invalid::new(
                "pos",
                format!("{} things, the problem has {}", s.pos.len(), p.thing_names.len()),
            ));
        }
        if s.viewed.len() != p.map.locations.len() {
            return Err(Invalid::new("viewed", "one entry per location"));
        }
        for (i, r) in s.robots.iter().enumerate() {
            self.loc(&format!("robots[{i}].loc"), r.loc)?;
            if let Some(t) = r.load {
                self.thing(&format!("robots[{i}].load"), t)?;
            }
        }
        for (i, &pos) in s.pos.iter().enumerate() {
            match pos {
                Pos::Unknown => {}
                Pos::At(l) => self.loc(&format!("pos[{i}]"), l)?,
                Pos::With(r) => self.robot(&format!("pos[{i}]"), r)?,
            }
        }
        Ok(())
    }

    fn check_task(&self, t: &Task) -> Result<(), Invalid> {
        match *t {
            Task::Fetch { r, o } | Task::Search { r, o } => {
                self.robot("r", r)?;
                self.thing("o", o)
            }
            Task::Recharge { r, c } => {
                self.robot("r", r)?;
                self.thing("c", c)
            }
            Task::MoveTo { r, l } | Task::Emergency { r, l, .. } => {
                self.robot("r", r)?;
                self.loc("l", l)
            }
            Task::NonEmergencyMove { r, l1, l2, .. } => {
                self.robot("r", r)?;
                self.loc("l1", l1)?;
                self.loc("l2", l2)
            }
        }
    }

    fn check_command(&self, c: &Command) -> Result<(), Invalid> {
        match *c {
            Command::Put { r, o } | Command::Take { r, o } | Command::Charge { r, c: o } => {
                self.robot("r", r)?;
                self.thing("o", o)
            }
            Command::Perceive { l } => self.loc("l", l),
            Command::MoveToEmergency { r, l1, l2, .. } | Command::Move { r, l1, l2, .. } => {
                self.robot("r", r)?;
                self.loc("l1", l1)?;
                self.loc("l2", l2)
            }
            Command::AddressEmergency { r, l, .. } => {
                self.robot("r", r)?;
                self.loc("l", l)
            }
            Command::Wait { r } | Command::Fail(FailWhy::Drained(r)) => self.robot("r", r),
            Command::Fail(_) | Command::Step => Ok(()),
        }
    }

    fn check_observation(&self, o: &Observation) -> Result<(), Invalid> {
        match *o {
            Observation::RobotAt(r, l) => {
                self.robot("RobotAt[0]", r)?;
                self.loc("RobotAt[1]", l)
            }
            Observation::Charge(r, _) | Observation::EmergencyOver(r) => self.robot("robot", r),
            Observation::Load(r, t) => {
                self.robot("Load[0]", r)?;
                t.map_or(Ok(()), |t| self.thing("Load[1]", t))
            }
            Observation::ThingAt(t, p) => {
                self.thing("ThingAt[0]", t)?;
                match p {
                    Pos::Unknown => Ok(()),
                    Pos::At(l) => self.loc("ThingAt[1]", l),
                    Pos::With(r) => self.robot("ThingAt[1]", r),
                }
            }
            Observation::Viewed(li) => {
                index("Viewed", li, self.problem.map.locations.len(), "location")
            }
        }
    }
}

impl Fetch {
    fn robot(&self, field: &str, r: Robot) -> Result<(), Invalid> {
        index(field, r.0 as usize, self.problem.robot_names.len(), "robot")
    }
    fn thing(&self, field: &str, t: Thing) -> Result<(), Invalid> {
        index(field, t.0 as usize, self.problem.thing_names.len(), "item")
    }
    fn loc(&self, field: &str, l: Loc) -> Result<(), Invalid> {
        if commands::is_location(&self.problem, l) {
            Ok(())
        } else {
            Err(Invalid::new(field, format!("no location {}", l.0)))
        }
    }
}
