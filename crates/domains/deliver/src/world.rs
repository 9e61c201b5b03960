//! The simulated factory behind `rae::SimPlatform`: the reference's
//! execution. Acting, the reference runs the same command functions as its
//! planner, drawing from numpy's global generator (`env_deliver.py`'s
//! `Sense` and `SenseWrap`, the duration functions of the problem); so does
//! [`Factory`], with its own generator seeded from the run's seed.
//!
//! Under the reference's rules ([`Factory::new`]'s `reference`), the
//! generator is numpy's legacy one and the reference's quirk is kept: after
//! every command that did not fail and whose cost is a function, booking
//! its cost reseeds numpy with 5000 and calls the function again (twice:
//! `GetUtility`, then `GetEfficiency`), so from then on the draws follow
//! from the sequence of commands alone. Under ours it is this project's
//! `opmodel::Rng`, never reseeded.
//!
//! Time: the reference schedules its stacks by rounds, one step of each
//! stack per round (a command, or a method call), and a task arrives at a
//! round; its clock does not order anything. Under our rules a command
//! takes its `COUNTER` draw; under the reference's it takes the rounds it
//! stands for there (`reference_rounds`, [`ROUND_SECONDS`] each), so that
//! waits for a busy robot last as many of the other stacks' steps as in
//! the reference. Neither changes the booked cost (the crate doc).

use std::sync::Arc;

use opmodel::{Rng, Seconds};
use rae::{CommandId, Report, World};

use crate::commands::{step, Step};
use crate::mt::NumpyLegacy;
use crate::problem::{Chance, Duration, Problem};
use crate::types::{Command, MachineId, ObjId, Observation, RobotId, State};
use crate::{Deliver, ROUND_SECONDS};

/// The stream index of the world's generator under our rules (apart from
/// the actor's and the planner's streams of the same seed).
const WORLD_STREAM: u64 = 0xDE11_7E12;

enum Source {
    Ours(Rng),
    Numpy(NumpyLegacy),
}

impl Chance for Source {
    fn normal(&mut self, mean: f64, sd: f64) -> f64 {
        match self {
            Source::Ours(r) => Chance::normal(r, mean, sd),
            Source::Numpy(n) => Chance::normal(n, mean, sd),
        }
    }
    fn sense(&mut self, p_ok: f64, p_fail: f64) -> bool {
        match self {
            Source::Ours(r) => r.sense(p_ok, p_fail),
            Source::Numpy(n) => n.sense(p_ok, p_fail),
        }
    }
}

/// How many rounds of the reference's round-robin loop a command stands
/// for: every command dispatch yields once, and so does every method call
/// (`CallMethod_OperationalModel`); a command through its redoer is the
/// redoer's call and the command (2), `wait` and `fail` are called directly
/// (1). Acquiring and freeing a robot take 1: the busy flag they set is what
/// other stacks read, and the reference shows it at once, while our belief
/// learns it when the command ends. (Against the reference's printed
/// figures on auto problems 11-20 this reproduces 9 of 10 exactly; 3
/// rounds for an acquire, its task method's call included, 7.)
fn reference_rounds(c: &Command) -> f64 {
    match c {
        Command::Wait
        | Command::Fail
        | Command::AcquireRobot { .. }
        | Command::FreeRobot { .. } => 1.0,
        _ => 2.0,
    }
}

/// The truth of one run.
pub struct Factory {
    problem: Arc<Problem>,
    /// The true state now.
    pub truth: State,
    source: Source,
    running: Vec<(CommandId, Step)>,
    /// Commands take the reference's rounds, not their durations.
    rounds: bool,
    /// Commands executed, in order, with how they ended.
    pub log: Vec<(Command, Step)>,
}

impl Factory {
    /// The factory of `domain`'s problem, its chance drawn from `seed`;
    /// `reference`: numpy's generator with the reference's reseeding.
    pub fn new(domain: &Deliver, seed: u64, reference: bool) -> Factory {
        // Keyed by the problem too (see `suite::problem_stream`).
        let stream = suite::problem_stream(WORLD_STREAM, &domain.problem().source);
        let source = if reference {
            // The reference's numpy starts unseeded (from the OS); ours from the seed.
            let s = Rng::stream(seed, stream).next_u64();
            Source::Numpy(NumpyLegacy::seeded((s >> 32) as u32))
        } else {
            Source::Ours(Rng::stream(seed, stream))
        };
        Factory {
            problem: Arc::new(domain.problem().clone()),
            truth: domain.problem().start.clone(),
            source,
            running: Vec::new(),
            rounds: reference,
            log: Vec::new(),
        }
    }

    /// The `COUNTER` entry of a command (none for `fail`).
    fn entry(&self, c: &Command) -> Option<&Duration> {
        let t = &self.problem.durations.counter;
        Some(match c {
            Command::Fail => return None,
            Command::Wrap { .. } => &t.wrap,
            Command::Pickup { .. } => &t.pickup,
            Command::Putdown { .. } => &t.putdown,
            Command::LoadMachine { .. } => &t.load_machine,
            Command::MoveRobot { .. } => &t.move_robot,
            Command::AcquireRobot { .. } => &t.acquire_robot,
            Command::FreeRobot { .. } => &t.free_robot,
            Command::Wait => &t.wait,
        })
    }
}

impl World<Deliver> for Factory {
    fn start(&mut self, id: CommandId, command: &Command, _now: Seconds) -> Option<Seconds> {
        let out = step(&self.problem, command, &mut self.truth, &mut self.source);
        // The truth keeps no redo list: the report says it (`finish`).
        self.truth.redo.clear();
        if out.reseeds {
            if let Source::Numpy(_) = self.source {
                // Booking the cost: seed(5000), call the function; twice.
                let draws = self.entry(command).is_some_and(Duration::draws);
                let mut n = NumpyLegacy::seeded(5000);
                if draws {
                    n.gauss();
                }
                self.source = Source::Numpy(n);
            }
        }
        self.log.push((command.clone(), out));
        self.running.push((id, out));
        Some(Seconds(if self.rounds {
            reference_rounds(command) * ROUND_SECONDS
        } else {
            out.seconds
        }))
    }

    fn finish(
        &mut self,
        id: CommandId,
        command: &Command,
        _started: Seconds,
        _now: Seconds,
    ) -> Report<Deliver> {
        let Some(i) = self.running.iter().position(|r| r.0 == id) else {
            return Report { ok: false, observations: Vec::new() };
        };
        let (_, out) = self.running.remove(i);
        // Everything the reference's shared state holds that commands
        // change: robots, machines, objects' places, packages.
        let t = &self.truth;
        let mut obs: Vec<Observation> = t
            .robots
            .iter()
            .enumerate()
            .map(|(r, x)| Observation::Robot(RobotId(r as u16), *x))
            .collect();
        obs.extend(
            t.machines
                .iter()
                .enumerate()
                .map(|(m, x)| Observation::Machine(MachineId(m as u16), *x)),
        );
        obs.extend(
            t.objects.iter().enumerate().map(|(o, x)| Observation::Object(ObjId(o as u16), x.at)),
        );
        obs.extend(t.packages.iter().map(|p| Observation::Package(*p)));
        if let (true, Some(id)) = (out.redo, command.redo_id()) {
            obs.push(Observation::Redo(id));
        }
        Report { ok: out.ok, observations: obs }
    }
}
