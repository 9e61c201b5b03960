//! The simulated building behind `rae::SimPlatform`: its own truth, which
//! the planner never sees. The doors' kinds are fixed by the problem (the
//! belief starts with all unknown, the model guesses a fair coin); the
//! latches and drives behave as the problem's `physics` says, a little
//! differently from the estimates (in the six problems, [`building_physics`]).

use opmodel::{Rng, Seconds};
use rae::{Actor, ActorSettings, CommandId, Mode, RunReport, SimPlatform};
use upom::Settings;

use super::{
    step, utility, Command, DoorId, Kind, Layout, Model, Obj, Observation, Problem, Robot,
    SpringDoors, State, Status,
};

/// The truth of one run.
pub struct Building {
    layout: Layout,
    physics: Model,
    /// The true state now.
    pub truth: State,
    rng: Rng,
    running: Vec<(CommandId, bool, Option<DoorId>)>,
    /// Commands executed, in order, with their outcome (for printing).
    pub log: Vec<(Command, bool)>,
}

/// The truth of the six problems' building (ours): the handle works better
/// than feared, the shove worse, drives fail less, everything takes 10 %
/// longer than the default estimates say.
pub fn building_physics() -> Model {
    let est = Model::default();
    Model {
        move_s: est.move_s * 1.1,
        unlatch_s: est.unlatch_s.map(|s| s * 1.1),
        hold_s: est.hold_s * 1.1,
        pass_s: est.pass_s * 1.1,
        release_s: est.release_s * 1.1,
        take_s: est.take_s * 1.1,
        put_s: est.put_s * 1.1,
        p_move: 0.97,
        p_unlatch: [0.85, 0.4],
        p_spring: 0.0, // unused: every kind is known in the truth
        door_s: est.door_s,
    }
}

impl Building {
    /// The building of `problem`, its chance drawn from `seed`.
    pub fn new(problem: &Problem, seed: u64) -> Building {
        let mut truth = problem.start.clone();
        for (d, k) in truth.doors.iter_mut().zip(&problem.truth) {
            d.kind = *k;
        }
        Building {
            layout: problem.layout.clone(),
            physics: problem.physics.clone(),
            truth,
            rng: Rng::stream(seed, 0x5D),
            running: Vec::new(),
            log: Vec::new(),
        }
    }
}

impl rae::World<SpringDoors> for Building {
    fn start(&mut self, id: CommandId, command: &Command, _now: Seconds) -> Option<Seconds> {
        // A pass through an unlatched door shows what kind of door it is.
        let seen = match *command {
            Command::Pass { door, .. } if self.truth.door(door).status != Status::Closed => {
                Some(door)
            }
            _ => None,
        };
        let out = step(&self.layout, &self.physics, command, &mut self.truth, &mut self.rng);
        self.log.push((command.clone(), out.ok));
        self.running.push((id, out.ok, seen));
        Some(out.cost)
    }

    fn finish(
        &mut self,
        id: CommandId,
        _command: &Command,
        _started: Seconds,
        _now: Seconds,
    ) -> rae::Report<SpringDoors> {
        let Some(i) = self.running.iter().position(|r| r.0 == id) else {
            return rae::Report { ok: false, observations: Vec::new() };
        };
        let (_, ok, seen) = self.running.remove(i);
        // The robots report everything they can see: every robot, every
        // door's stance, every object, and the kind of a door just passed.
        let t = &self.truth;
        let mut observations: Vec<Observation> = t
            .robots
            .iter()
            .enumerate()
            .map(|(r, b)| Observation::Robot(Robot(r as u8), *b))
            .collect();
        observations.extend(
            t.doors.iter().enumerate().map(|(d, x)| Observation::Door(DoorId(d as u8), x.status)),
        );
        observations
            .extend(t.items.iter().enumerate().map(|(o, x)| Observation::Item(Obj(o as u8), x.at)));
        if let Some(d) = seen {
            let k = t.door(d).kind;
            debug_assert!(k != Kind::Unknown);
            observations.push(Observation::Kind(d, k));
        }
        rae::Report { ok, observations }
    }
}

/// The planner's settings of the example and its test (the seed is
/// replaced per decision by the actor).
pub fn planner() -> Settings {
    Settings {
        rollouts: Some(200),
        // The actor retries failed doorway methods; let rollouts do so too.
        simulate_retries: true,
        // The decayed reward is on a scale of 10 per object (ours).
        exploration: 4.0,
        depth: 120,
        ..Settings::default()
    }
}

/// One run of `problem`'s root tasks with `mode` and `seed` in its building.
pub fn run(
    problem: &Problem,
    domain: &SpringDoors,
    mode: Mode,
    seed: u64,
) -> RunReport<SpringDoors> {
    let settings = ActorSettings { seed, ..ActorSettings::new(mode) };
    let world = SimPlatform::new(Building::new(problem, seed));
    let mut actor = Actor::new(domain, utility(), settings, world, problem.start.clone())
        .expect("valid actor settings");
    for t in &problem.roots {
        actor.submit(t.clone());
    }
    actor.run_until_idle().expect("the simulated platform does not fail");
    actor.into_report()
}
