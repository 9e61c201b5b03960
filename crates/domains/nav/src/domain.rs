//! The domain value and its `opmodel::Domain` impl: the planner's models
//! (the reference's commands in planning mode), the cost table, the
//! reference's heuristic `h2`, and the checks of data from outside.

use std::sync::Arc;

use crate::commands::{run, Side};
use crate::map::Map;
use crate::methods::methods;
use crate::types::{Command, Observation, Params, State, Status, Target, Task};
use opmodel::check::index;
use opmodel::{Cost, Domain, Invalid, Method, MethodId, Rng, Sampled, Seconds};

/// The heuristic's stand-in for the reference's `float("inf")` ("the
/// robot is there": a cut rollout keeps what it earned, `e (+) inf = e`),
/// finite so that `e h / (e + h)` stays a number.
pub const AT_GOAL: f64 = 1e12;

/// `collision_Heuristic2` when no robot is free.
pub const NO_FREE_ROBOT: f64 = 0.001;

/// The nav domain over one problem's map.
pub struct Nav {
    map: Arc<Map>,
    methods: Vec<Method<Nav>>,
}

impl Nav {
    /// The domain over `map`.
    pub fn new(map: Map) -> Nav {
        Nav { map: Arc::new(map), methods: methods() }
    }

    /// The map.
    pub fn map(&self) -> &Map {
        &self.map
    }

    /// The map, shared (for bodies that call tasks while they read it).
    pub fn shared_map(&self) -> Arc<Map> {
        self.map.clone()
    }

    /// What a command's outcome took: its table duration if it ran its
    /// course, nothing if it was refused at once (the reference only waits
    /// out a duration when the command goes ahead).
    pub fn took(&self, c: &Command, ran: bool) -> f64 {
        if ran {
            self.map.durations.of(c).unwrap_or(0.0)
        } else {
            0.0
        }
    }

    fn robot(&self, field: &str, r: crate::types::Robot) -> Result<(), Invalid> {
        index(field, r.0 as usize, self.map.robots.len(), "robot")
    }

    fn door(&self, field: &str, d: crate::types::Door) -> Result<(), Invalid> {
        index(field, d.0 as usize, self.map.doors.len(), "door")
    }

    fn object(&self, field: &str, o: crate::types::Obj) -> Result<(), Invalid> {
        index(field, o.0 as usize, self.map.objects.len(), "object")
    }

    fn loc(&self, field: &str, l: crate::types::Loc) -> Result<(), Invalid> {
        if self.map.has(l) {
            Ok(())
        } else {
            Err(Invalid::new(field, format!("location {l} is not on the map")))
        }
    }
}

impl Domain for Nav {
    type State = State;
    type Task = Task;
    type Command = Command;
    type Params = Params;
    type Observation = Observation;

    fn methods(&self) -> &[Method<Nav>] {
        &self.methods
    }

    /// The reference's command run in planning mode, its outcome drawn from
    /// `rng`; the cost is the time it took (see [`Nav::took`]).
    fn model(&self, c: &Command, s: &mut State, rng: &mut Rng) -> Sampled {
        let ended = run(&self.map, Side::Model, c, s, rng);
        let took = self.took(c, ended.ran);
        if ended.ok {
            Sampled::success(took)
        } else {
            Sampled::failure(took)
        }
    }

    fn observe(&self, s: &mut State, seen: &Observation) {
        match *seen {
            Observation::Load(r, l) => s.load[r.0 as usize] = l,
            Observation::Loc(r, l) => s.loc[r.0 as usize] = l,
            Observation::Pos(o, p) => s.pos[o.0 as usize] = p,
            Observation::DoorStatus(d, x) => s.door_status[d.0 as usize] = x,
            Observation::DoorType(d, k) => s.door_type[d.0 as usize] = k,
        }
    }

    /// The reference's efficiency books a succeeded command at its
    /// `DURATION.COUNTER` entry (`helpRobot` at 7), whether or not it had
    /// anything to do; a failed one at 20 (its rule; ours: the time taken).
    fn cost(&self, c: &Command, ok: bool) -> Option<Cost> {
        if ok {
            self.map.durations.of(c).map(Seconds)
        } else {
            None
        }
    }

    /// The reference's `h2`, read off the root task (its planner passes the
    /// main task's arguments): for `fetch(r, o, l)` one over the path
    /// length from `r` to `l` (the reference's infinity when there), for
    /// `collision` 1 if any robot is free, else 0.001. The reference has
    /// none for a `moveTo` root (it would stop with a `KeyError`); ours
    /// treats it as `fetch` treats its goal.
    fn heuristic(&self, root: &Task, _task: &Task, s: &State) -> f64 {
        let towards = |robot: crate::types::Robot, to: crate::types::Loc| match self
            .map
            .path(s.loc[robot.0 as usize], to)
        {
            Some(p) if p.is_empty() => AT_GOAL,
            Some(p) => 1.0 / p.len() as f64,
            None => 0.0,
        };
        match *root {
            Task::Fetch { robot, to, .. } => towards(robot, to),
            Task::MoveTo { robot, to: Target::Loc(l) } => towards(robot, l),
            Task::MoveTo { robot, to: Target::Robot(o) } => towards(robot, s.loc[o.0 as usize]),
            Task::Collision { .. } | Task::Recover { .. } => {
                if s.status.contains(&Status::Free) {
                    1.0
                } else {
                    NO_FREE_ROBOT
                }
            }
            Task::Doorway { .. } | Task::Unlatch { .. } => AT_GOAL,
        }
    }

    fn task_class(&self, t: &Task) -> Option<u16> {
        // The variant: every method here refines whole variants.
        Some(t.variant())
    }

    fn features(&self) -> Option<&dyn opmodel::Features<Self>> {
        Some(self)
    }

    fn check_state(&self, s: &State) -> Result<(), Invalid> {
        let (nr, nd, no) = (self.map.robots.len(), self.map.doors.len(), self.map.objects.len());
        let lens = [
            ("load", s.load.len(), nr),
            ("status", s.status.len(), nr),
            ("loc", s.loc.len(), nr),
            ("pos", s.pos.len(), no),
            ("door_status", s.door_status.len(), nd),
            ("door_type", s.door_type.len(), nd),
        ];
        for (field, got, want) in lens {
            if got != want {
                return Err(Invalid::new(field, format!("{got} entries, the map has {want}")));
            }
        }
        for (i, l) in s.loc.iter().enumerate() {
            self.loc(&format!("loc[{i}]"), *l)?;
        }
        for (i, p) in s.pos.iter().enumerate() {
            match *p {
                crate::types::Place::At(l) => self.loc(&format!("pos[{i}]"), l)?,
                crate::types::Place::With(r) => self.robot(&format!("pos[{i}]"), r)?,
            }
        }
        for (i, l) in s.load.iter().enumerate() {
            if let crate::types::Load::Object(o) = *l {
                self.object(&format!("load[{i}]"), o)?;
            }
        }
        Ok(())
    }

    fn check_task(&self, t: &Task) -> Result<(), Invalid> {
        match t {
            Task::Fetch { robot, object, to } => {
                self.robot("robot", *robot)?;
                self.object("object", *object)?;
                self.loc("to", *to)
            }
            Task::MoveTo { robot, to } => {
                self.robot("robot", *robot)?;
                match *to {
                    Target::Loc(l) => self.loc("to", l),
                    Target::Robot(r) => self.robot("to", r),
                }
            }
            Task::Doorway { robot, door, to, helpers } => {
                self.robot("robot", *robot)?;
                self.door("door", *door)?;
                self.loc("to", *to)?;
                helpers.iter().try_for_each(|h| self.robot("helpers", *h))
            }
            Task::Unlatch { robot, door } => {
                self.robot("robot", *robot)?;
                self.door("door", *door)
            }
            Task::Collision { robot } => self.robot("robot", *robot),
            Task::Recover { robot, helpers } => {
                self.robot("robot", *robot)?;
                helpers.iter().try_for_each(|h| self.robot("helpers", *h))
            }
        }
    }

    fn check_command(&self, c: &Command) -> Result<(), Invalid> {
        match *c {
            Command::Unlatch1 { robot, door }
            | Command::Unlatch2 { robot, door }
            | Command::HoldDoor { robot, door }
            | Command::ReleaseDoor { robot, door } => {
                self.robot("robot", robot)?;
                self.door("door", door)
            }
            Command::PassDoor { robot, door, to } => {
                self.robot("robot", robot)?;
                self.door("door", door)?;
                self.loc("to", to)
            }
            Command::Move { robot, from, to } => {
                self.robot("robot", robot)?;
                self.loc("from", from)?;
                self.loc("to", to)
            }
            Command::Take { robot, object } | Command::Put { robot, object } => {
                self.robot("robot", robot)?;
                self.object("object", object)
            }
            Command::HelpRobot { helper, robot } => {
                self.robot("helper", helper)?;
                self.robot("robot", robot)
            }
            Command::Fail => Ok(()),
        }
    }

    fn check_params(&self, _t: &Task, _m: MethodId, p: &Params) -> Result<(), Invalid> {
        match *p {
            Params::None => Ok(()),
            Params::Helper(h) => self.robot("helper", h),
        }
    }

    fn check_observation(&self, o: &Observation) -> Result<(), Invalid> {
        match *o {
            Observation::Load(r, l) => {
                self.robot("load.robot", r)?;
                match l {
                    crate::types::Load::Object(x) => self.object("load.object", x),
                    _ => Ok(()),
                }
            }
            Observation::Loc(r, l) => {
                self.robot("loc.robot", r)?;
                self.loc("loc.at", l)
            }
            Observation::Pos(x, p) => {
                self.object("pos.object", x)?;
                match p {
                    crate::types::Place::At(l) => self.loc("pos.at", l),
                    crate::types::Place::With(r) => self.robot("pos.with", r),
                }
            }
            Observation::DoorStatus(d, _) | Observation::DoorType(d, _) => self.door("door", d),
        }
    }
}
