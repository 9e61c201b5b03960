//! The simulated world: the reference's execution. In the reference, acting
//! runs the same command functions as planning, with `Sense` drawing from
//! numpy; here the world holds the true state, runs [`commands::apply`] on
//! it with its own generator, and reports every state variable the command
//! changed.
//!
//! Time: the reference's clock (its `Counter` mode) advances by a command's
//! `DURATION.COUNTER` entry only for the commands that wait on it (moves and
//! `fly`); the others answer at once. So do ours.
//!
//! The reference's world rule ([`RescueWorld::new`]'s `reference`): after
//! every successful wheeled move the reference calls the move's cost
//! function under `numpy.random.seed(5000)`, so its world's later draws are
//! numpy's seed-5000 stream until the next such move. With the rule on, the
//! world switches to that stream ([`Mt19937`]) there, draw for draw (the
//! first draws all succeed for a move, so after one successful move every
//! later move succeeds in the reference).

use crate::commands;
use crate::map::Map;
use crate::numpy::Mt19937;
use crate::types::{Command, Observation, State};
use opmodel::{Rng, Seconds};
use rae::{CommandId, Report, World};
use std::sync::Arc;

/// The seed numpy is reset to after a successful wheeled move.
const RESEED: u32 = 5000;

/// The rescue area's truth, behind a [`rae::SimPlatform`].
pub struct RescueWorld {
    map: Arc<Map>,
    truth: State,
    rng: Rng,
    reference: bool,
    numpy: Option<Mt19937>,
}

impl RescueWorld {
    /// The world of a problem, starting in `truth`, drawing from `rng`;
    /// `reference` turns on the reference's reseeding (module doc).
    pub fn new(map: Arc<Map>, truth: State, rng: Rng, reference: bool) -> RescueWorld {
        RescueWorld { map, truth, rng, reference, numpy: None }
    }

    /// The true state now.
    pub fn truth(&self) -> &State {
        &self.truth
    }
}

impl World<crate::Rescue> for RescueWorld {
    fn start(&mut self, _: CommandId, command: &Command, _: Seconds) -> Option<Seconds> {
        let waits = command.is_wheeled_move() || matches!(command, Command::Fly { .. });
        Some(Seconds(if waits { self.map.counter.of(command) } else { 0.0 }))
    }

    fn finish(
        &mut self,
        _: CommandId,
        command: &Command,
        _: Seconds,
        _: Seconds,
    ) -> Report<crate::Rescue> {
        let before = self.truth.clone();
        let (rng, numpy) = (&mut self.rng, &mut self.numpy);
        let ok = commands::apply(&self.map, command, &mut self.truth, &mut |_, p| match numpy {
            Some(mt) => mt.sense(p),
            None => rng.chance(p),
        });
        if ok && self.reference && command.is_wheeled_move() {
            self.numpy = Some(Mt19937::new(RESEED));
        }
        Report { ok, observations: changes(&before, &self.truth) }
    }
}

/// Every state variable that differs between `before` and `after`, as
/// observations (robots first, then persons, locations, drones).
pub fn changes(before: &State, after: &State) -> Vec<Observation> {
    use crate::types::{Person, Robot};
    let mut out = Vec::new();
    for (i, (a, b)) in before.loc.iter().zip(&after.loc).enumerate() {
        if a != b {
            out.push(Observation::RobotAt { robot: Robot(i as u8), at: *b });
        }
    }
    for (i, (a, b)) in before.medicine.iter().zip(&after.medicine).enumerate() {
        if a != b {
            out.push(Observation::Medicine { robot: Robot(i as u8), units: *b });
        }
    }
    for (i, (a, b)) in before.person_status.iter().zip(&after.person_status).enumerate() {
        if a != b {
            out.push(Observation::PersonStatus { person: Person(i as u8), status: *b });
        }
    }
    for (i, (a, b)) in before.person_real.iter().zip(&after.person_real).enumerate() {
        if a != b {
            out.push(Observation::PersonReal { person: Person(i as u8), status: *b });
        }
    }
    for &(at, status) in &after.loc_status {
        if crate::types::lookup(&before.loc_status, at) != Some(status) {
            out.push(Observation::LocStatus { at, status });
        }
    }
    for &(at, status) in &after.loc_real {
        if crate::types::lookup(&before.loc_real, at) != Some(status) {
            out.push(Observation::LocReal { at, status });
        }
    }
    for (i, (a, b)) in before.altitude.iter().zip(&after.altitude).enumerate() {
        if let (true, Some(altitude)) = (a != b, b) {
            out.push(Observation::Altitude { robot: Robot(i as u8), altitude: *altitude });
        }
    }
    for (i, (a, b)) in before.image.iter().zip(&after.image).enumerate() {
        // An image equal to the last needs no report: the belief has it.
        if let (true, Some(image)) = (a != b, b) {
            out.push(Observation::Image { robot: Robot(i as u8), image: *image });
        }
    }
    out
}
