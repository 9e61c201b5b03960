//! The bare loop: the planner's rollouts of a fetch or search root with
//! nothing of the engine in them, as the floor the engine's cost per
//! rollout is measured against (`cargo bench -p domain-fetch --bench
//! bare_loop`, `examples/profile_bare.rs`).
//!
//! A rollout here samples the same commands from the domain's own model
//! ([`Domain::model`]), books their cost by the same rule
//! ([`CostRule::book`]) and their reward into the same [`Utility`], counts
//! and cuts depth as the planner does and scores a cut with the domain's
//! heuristic; every choice draws one uniform index, as a rollout off the
//! search tree does. What it leaves out: the search tree, the interpreter
//! (the methods' logic is written out below as plain calls, not run as
//! bodies through a context), replay of a record, and allocation: one state
//! is reset in place for every rollout. With a tree of one node (full from
//! the start, so every choice is made as at a fresh node) the planner's
//! rollouts draw the same numbers in the same order, and so score the same
//! utilities, rollout for rollout (tested in `tests/bare_loop.rs`).

use crate::domain::{Clock, Fetch};
use crate::types::{Command, FailWhy, Loc, Pos, Robot, State, Task, Thing};
use opmodel::{CostRule, Domain, Earned, Rng, Seconds, Utility};
use thiserror::Error;
use upom::{DepthCut, Settings};

/// Why a bare loop cannot be set up for a decision.
#[derive(Debug, Error, PartialEq)]
pub enum BareError {
    /// Only fetch and search roots are written out (an emergency root has
    /// no choice to plan).
    #[error("the bare loop runs fetch and search roots only, not {0:?}")]
    Root(Task),
    /// The reference's step clock adds Step commands the loop does not write out.
    #[error("the bare loop runs on our clock (Clock::Seconds) only")]
    Clock,
    /// Rollouts that retry failed instances are not written out.
    #[error("the bare loop lets failures propagate, as rollouts do by default: simulate_retries must be off")]
    Retries,
    /// The planner settings themselves are wrong.
    #[error("bad planner settings: {0}")]
    Settings(String),
}

/// Why a rollout stopped before its root returned.
enum Stop {
    /// A command or a body failed; failures propagate to the root.
    Failed,
    /// The depth limit, with the heuristic at the cut.
    Cut(f64),
    /// Simulated time passed the utility's time limit.
    TimeLimit,
}

type Step = Result<(), Stop>;

/// The root task, checked to be one the loop writes out.
#[derive(Clone, Copy)]
enum Root {
    Fetch(Robot, Thing),
    Search(Robot, Thing),
}

/// One decision's rollouts without the engine: see the module's text.
pub struct BareLoop<'a> {
    domain: &'a Fetch,
    utility: &'a Utility,
    root_task: Task,
    root: Root,
    start: &'a State,
    start_time: Seconds,
    max_depth: u32,
    depth_cut: DepthCut,
    cost: CostRule,
    limit: Option<Seconds>,
    /// The one state every rollout runs on, reset in place.
    state: State,
    earned: Earned,
    time: Seconds,
    depth: u32,
    commands: u32,
    root_pick: usize,
}

impl<'a> BareLoop<'a> {
    /// The loop for root task `root` from `start` at time `now`, with the
    /// planner's depth limit, depth cut and cost rule from `settings`.
    pub fn new(
        domain: &'a Fetch,
        utility: &'a Utility,
        root: &Task,
        start: &'a State,
        now: Seconds,
        settings: &Settings,
    ) -> Result<BareLoop<'a>, BareError> {
        if let Some(problem) = settings.problem() {
            return Err(BareError::Settings(problem));
        }
        if domain.clock != Clock::Seconds {
            return Err(BareError::Clock);
        }
        if settings.simulate_retries {
            return Err(BareError::Retries);
        }
        let checked = match *root {
            Task::Fetch { r, o } => Root::Fetch(r, o),
            Task::Search { r, o } => Root::Search(r, o),
            _ => return Err(BareError::Root(root.clone())),
        };
        Ok(BareLoop {
            domain,
            utility,
            root_task: root.clone(),
            root: checked,
            start,
            start_time: now,
            max_depth: settings.depth,
            depth_cut: settings.depth_cut,
            cost: settings.cost,
            limit: utility.time_limit(),
            state: start.clone(),
            earned: Earned::default(),
            time: now,
            depth: 0,
            commands: 0,
            root_pick: 0,
        })
    }

    /// Run one rollout drawing from `rng`; its utility.
    pub fn rollout(&mut self, rng: &mut Rng) -> f64 {
        self.state.clone_from(self.start);
        self.earned = Earned::default();
        self.time = self.start_time;
        self.depth = 0;
        self.commands = 0;
        let ended = match self.root {
            Root::Fetch(r, o) => self.fetch(r, o, rng, true),
            Root::Search(r, o) => self.search(r, o, rng, true),
        };
        let u = self.utility;
        match ended {
            Ok(()) => u.value(&self.earned, true),
            Err(Stop::Failed) => u.value(&self.earned, false),
            Err(Stop::Cut(h)) => u.value_with_heuristic(&self.earned, h),
            Err(Stop::TimeLimit) => u.value(&self.earned, true),
        }
    }

    /// Commands the last rollout sampled.
    pub fn commands(&self) -> u32 {
        self.commands
    }

    /// The candidate the last rollout chose at the root.
    pub fn root_pick(&self) -> usize {
        self.root_pick
    }

    /// The domain's heuristic with `task` innermost, in the current state.
    fn heuristic(&self, task: &Task) -> f64 {
        self.domain.heuristic(&self.root_task, task, &self.state)
    }

    /// Enter `task`, which has `n` methods: count the step, cut past the
    /// limit, draw the pick.
    fn choose(&mut self, task: &Task, n: usize, rng: &mut Rng, root: bool) -> Result<usize, Stop> {
        self.depth += 1;
        if self.depth > self.max_depth {
            return Err(Stop::Cut(self.heuristic(task)));
        }
        let pick = rng.below(n);
        if root {
            self.root_pick = pick;
        }
        Ok(pick)
    }

    /// Sample `c`, run by the body of `task`, and book it.
    fn command(&mut self, task: &Task, c: Command, rng: &mut Rng) -> Step {
        self.depth += 1;
        if self.depth_cut == DepthCut::AnyStep && self.depth > self.max_depth {
            return Err(Stop::Cut(self.heuristic(task)));
        }
        let d = self.domain;
        let s = d.model(&c, &mut self.state, rng);
        self.commands += 1;
        self.time += s.cost;
        if self.limit.is_some_and(|limit| self.time.0 > limit.0) {
            return Err(Stop::TimeLimit);
        }
        let reward = d.reward(&c, s.ok, &self.state);
        let cost = self.cost.book(d, &c, s.ok, s.cost);
        self.utility.book(&mut self.earned, cost, reward, self.time);
        if s.ok {
            Ok(())
        } else {
            Err(Stop::Failed)
        }
    }

    fn charger(&self) -> Thing {
        self.domain.problem.charger
    }

    /// `fetch(r, o)`: Fetch_Method1 (pick 0) or Fetch_Method2 (1, recharge first).
    fn fetch(&mut self, r: Robot, o: Thing, rng: &mut Rng, root: bool) -> Step {
        let task = Task::Fetch { r, o };
        let recharge_first = self.choose(&task, 2, rng, root)? == 1;
        let pos_o = self.state.pos(o);
        if pos_o == Pos::Unknown {
            return self.search(r, o, rng, false);
        }
        if Pos::At(self.state.robot(r).loc) != pos_o {
            let l = location_of(pos_o)?;
            if recharge_first {
                self.recharge(r, self.charger(), rng)?;
            }
            self.move_to(r, l, rng)?;
        }
        self.put_down_and_take(&task, r, o, rng)
    }

    /// `search(r, o)`: Search_Method1 (pick 0) or Search_Method2 (1, recharge first).
    fn search(&mut self, r: Robot, o: Thing, rng: &mut Rng, root: bool) -> Step {
        let task = Task::Search { r, o };
        let recharge_first = self.choose(&task, 2, rng, root)? == 1;
        if self.state.pos(o) != Pos::Unknown {
            return Ok(());
        }
        let Some(li) = self.state.viewed.iter().position(|v| !v) else {
            return self.command(&task, Command::Fail(FailWhy::NotFound), rng);
        };
        let l = self.domain.problem.map.locations[li];
        if recharge_first {
            self.recharge(r, self.charger(), rng)?;
        }
        self.move_to(r, l, rng)?;
        self.command(&task, Command::Perceive { l }, rng)?;
        if self.state.pos(o) == Pos::At(l) {
            self.put_down_and_take(&task, r, o, rng)
        } else {
            self.search(r, o, rng, false)
        }
    }

    /// `recharge(r, c)`: pick 0 gives the charger back to the robot that
    /// carried it, 1 leaves it, 2 takes it along.
    fn recharge(&mut self, r: Robot, c: Thing, rng: &mut Rng) -> Step {
        let task = Task::Recharge { r, c };
        let give_back = self.choose(&task, 3, rng, false)?;
        let mut carrier = None;
        let pos_c = self.state.pos(c);
        if Pos::At(self.state.robot(r).loc) != pos_c && pos_c != Pos::With(r) {
            if let Pos::With(other) = pos_c {
                carrier = Some(other);
                self.command(&task, Command::Put { r: other, o: c }, rng)?;
                let l = location_of(self.state.pos(c))?;
                self.move_to(r, l, rng)?;
            } else {
                let l = location_of(pos_c)?;
                self.move_to(r, l, rng)?;
            }
        }
        self.command(&task, Command::Charge { r, c }, rng)?;
        match (give_back, carrier) {
            (0, Some(other)) => self.command(&task, Command::Take { r: other, o: c }, rng),
            (2, _) => self.command(&task, Command::Take { r, o: c }, rng),
            _ => Ok(()),
        }
    }

    /// `moveTo(r, l)`: move if the charge covers the distance or the robot
    /// tows the charger; else the charge drains and the body fails.
    fn move_to(&mut self, r: Robot, l: Loc, rng: &mut Rng) -> Step {
        let task = Task::MoveTo { r, l };
        self.choose(&task, 1, rng, false)?;
        let x = self.state.robot(r).loc;
        let dist = self.domain.problem.map.distance(x, l).ok_or(Stop::Failed)?;
        let rs = self.state.robot(r);
        if rs.charge >= dist as i32 || rs.load == Some(self.charger()) {
            self.non_emergency_move(r, x, l, dist, rng)
        } else {
            self.state.robot_mut(r).charge = 0;
            self.command(&task, Command::Fail(FailWhy::Drained(r)), rng)
        }
    }

    /// `nonEmergencyMove(r, l1, l2, dist)`: wait out an emergency, then move.
    fn non_emergency_move(&mut self, r: Robot, l1: Loc, l2: Loc, dist: u32, rng: &mut Rng) -> Step {
        let task = Task::NonEmergencyMove { r, l1, l2, dist };
        self.choose(&task, 1, rng, false)?;
        if self.state.robot(r).emergency {
            self.command(&task, Command::Wait { r }, rng)?;
        }
        self.command(&task, Command::Move { r, l1, l2, dist }, rng)
    }

    /// Put down whatever `r` carries, then take `o`.
    fn put_down_and_take(&mut self, task: &Task, r: Robot, o: Thing, rng: &mut Rng) -> Step {
        if let Some(load) = self.state.robot(r).load {
            self.command(task, Command::Put { r, o: load }, rng)?;
        }
        self.command(task, Command::Take { r, o }, rng)
    }
}

/// The location a move goes to; a robot or an unknown place fails the body.
fn location_of(pos: Pos) -> Result<Loc, Stop> {
    match pos {
        Pos::At(l) => Ok(l),
        Pos::With(_) | Pos::Unknown => Err(Stop::Failed),
    }
}
