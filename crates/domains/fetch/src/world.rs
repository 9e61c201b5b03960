//! The simulated world: the reference's execution. Acting, the reference
//! runs the very command functions its planner runs, on its one state, with
//! `numpy` chance and the true contents of each location (`containers`);
//! this world does the same on its own copy of the truth with its own
//! generator, and reports every variable a command changed.

use crate::commands::{self, Perceive, Ran};
use crate::domain::{Clock, Fetch};
use crate::problem::Problem;
use crate::types::{Command, Observation, State};
use opmodel::{Rng, Seconds};
use rae::{CommandId, Report, World};
use std::collections::BTreeMap;
use std::sync::Arc;

/// The stream of a run's seed the world draws from (the actor's choices and
/// planner calls draw from others).
pub const WORLD_STREAM: u64 = 0xF37C;

/// The truth behind a simulated fetch run.
pub struct FetchWorld {
    problem: Arc<Problem>,
    clock: Clock,
    /// The true state variables (the initial ones, then what commands did).
    pub truth: State,
    rng: Rng,
    /// Commands started and not yet answered: how they ended, what to report.
    running: BTreeMap<CommandId, (Ran, Vec<Observation>)>,
    /// On the step clock: how many Steps end at each tick so far.
    steps_at: BTreeMap<u64, u32>,
}

/// On the step clock, Steps that end at one tick end this far apart, in the
/// order they were sent (the reference's stacks move in a fixed order).
pub const STEP_ORDER: f64 = 1e-3;

impl FetchWorld {
    /// The world of `problem`, its chance drawn from `seed`'s stream
    /// [`suite::problem_stream`] of [`WORLD_STREAM`] and the problem's source.
    /// Commands take the time `clock` says (one tick each on the step clock).
    pub fn new(problem: Arc<Problem>, clock: Clock, seed: u64) -> FetchWorld {
        let truth = problem.initial.clone();
        let rng = Rng::stream(seed, suite::problem_stream(WORLD_STREAM, &problem.source));
        FetchWorld {
            problem,
            clock,
            truth,
            rng,
            running: BTreeMap::new(),
            steps_at: BTreeMap::new(),
        }
    }
}

/// What changed between two states, as observations.
fn changes(before: &State, after: &State) -> Vec<Observation> {
    let mut seen = Vec::new();
    for (i, (b, a)) in before.robots.iter().zip(&after.robots).enumerate() {
        let r = crate::types::Robot(i as u8);
        if b.loc != a.loc {
            seen.push(Observation::RobotAt(r, a.loc));
        }
        if b.charge != a.charge {
            seen.push(Observation::Charge(r, a.charge));
        }
        if b.load != a.load {
            seen.push(Observation::Load(r, a.load));
        }
    }
    for (i, (b, a)) in before.pos.iter().zip(&after.pos).enumerate() {
        if b != a {
            seen.push(Observation::ThingAt(crate::types::Thing(i as u8), *a));
        }
    }
    for (i, (b, a)) in before.viewed.iter().zip(&after.viewed).enumerate() {
        if b != a {
            seen.push(Observation::Viewed(i));
        }
    }
    seen
}

impl World<Fetch> for FetchWorld {
    /// The command runs at once on the truth, as the reference's command
    /// thread does when it is dispatched; it answers after its clock time.
    fn start(&mut self, id: CommandId, command: &Command, now: Seconds) -> Option<Seconds> {
        let before = self.truth.clone();
        let ran = commands::run(
            &self.problem,
            command,
            &mut self.truth,
            &mut self.rng,
            Perceive::Truth(&self.problem.containers),
        );
        let mut seen = changes(&before, &self.truth);
        // The flag is the belief's (a method body sets it); clearing it is
        // these commands' doing, so they report it whatever the truth held.
        match *command {
            Command::AddressEmergency { r, .. } => seen.push(Observation::EmergencyOver(r)),
            Command::MoveToEmergency { r, .. } if !ran.ok => {
                seen.push(Observation::EmergencyOver(r))
            }
            _ => {}
        }
        let seconds = match (self.clock, command) {
            (Clock::Seconds, _) => ran.seconds,
            (Clock::Steps, Command::Step) => {
                // Times stay far below 2^52, so the tick is exact.
                let tick = now.0.floor() as u64 + 1;
                let order = self.steps_at.entry(tick).or_default();
                let ends = tick as f64 + STEP_ORDER * *order as f64;
                *order += 1;
                ends - now.0
            }
            (Clock::Steps, _) => 0.0,
        };
        self.running.insert(id, (ran, seen));
        Some(Seconds(seconds))
    }

    fn finish(
        &mut self,
        id: CommandId,
        _command: &Command,
        _started: Seconds,
        _now: Seconds,
    ) -> Report<Fetch> {
        match self.running.remove(&id) {
            Some((ran, observations)) => Report { ok: ran.ok, observations },
            // Only a command this world started is finished by the platform.
            None => Report { ok: false, observations: Vec::new() },
        }
    }
}
