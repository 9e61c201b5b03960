//! The simulated world: the reference's acting, where the same command
//! functions run on the true state with their random outcomes (a flight's
//! chance set by the weather, as `SenseFly` does when acting), drawn from
//! the world's own generator.

use crate::domain::{Explore, Observation};
use crate::methods::Task;
use crate::state::{self, p, Ran, State};
use crate::terrain::Terrain;
use opmodel::{Rng, Seconds};
use rae::{CommandId, Report, World};
use std::sync::Arc;

/// How long a command takes in the world.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pace {
    /// Its COUNTER entry when it runs, nothing when it is refused (ours).
    Durations,
    /// One second each, refused or not: the reference's actor advances its
    /// stacks one step per round whatever a command's duration, and counts
    /// task arrivals in rounds, so with this pace the root tasks interleave
    /// as the reference's do (the reference's rules, `reference_world`).
    Rounds,
}

/// The true state of the terrain and its robots, and the weather.
pub struct Field {
    terrain: Arc<Terrain>,
    truth: State,
    p_fly: f64,
    pace: Pace,
    rng: Rng,
    running: Vec<(CommandId, Ran)>,
    events: Vec<(f64, Task)>,
    next_event: usize,
}

impl Field {
    /// A world starting in `truth`; `storm` as the problem says (a file
    /// without one: calm), its events, its pace, its generator.
    pub fn new(
        terrain: Arc<Terrain>,
        truth: State,
        storm: Option<bool>,
        events: Vec<(f64, Task)>,
        pace: Pace,
        rng: Rng,
    ) -> Field {
        let p_fly = if storm == Some(true) { p::FLY_STORM } else { p::FLY_CALM };
        let mut events = events;
        // Stable: events due at one time keep the file's order.
        events.sort_by(|a, b| a.0.total_cmp(&b.0));
        Field { terrain, truth, p_fly, pace, rng, running: Vec::new(), events, next_event: 0 }
    }

    /// The true state.
    pub fn truth(&self) -> &State {
        &self.truth
    }
}

impl World<Explore> for Field {
    /// The command runs at once on the truth, as the reference's command
    /// functions do in its counter clock mode; its report comes after its
    /// duration.
    fn start(&mut self, id: CommandId, c: &state::Command, _now: Seconds) -> Option<Seconds> {
        let ran = state::run(&self.terrain, c, &mut self.truth, self.p_fly, &mut self.rng);
        self.running.push((id, ran));
        Some(Seconds(match self.pace {
            Pace::Rounds => 1.0,
            Pace::Durations if ran.timed => state::duration(&self.terrain, c),
            Pace::Durations => 0.0,
        }))
    }

    fn finish(
        &mut self,
        id: CommandId,
        c: &state::Command,
        _: Seconds,
        _: Seconds,
    ) -> Report<Explore> {
        let ok = match self.running.iter().position(|(i, _)| *i == id) {
            Some(k) => self.running.remove(k).1.ok,
            None => false,
        };
        let (robots, thing) = state::touched(c);
        let mut observations: Vec<Observation> =
            robots.into_iter().map(|r| Observation::Robot(r, *self.truth.bot(r))).collect();
        if let Some(t) = thing {
            observations.push(Observation::Thing(t, self.truth.pos(t)));
        }
        Report { ok, observations }
    }

    fn next_event(&self) -> Option<Seconds> {
        self.events.get(self.next_event).map(|e| Seconds(e.0))
    }

    fn take_event(&mut self, _now: Seconds) -> Option<(Task, Vec<Observation>)> {
        let e = self.events.get(self.next_event)?.1.clone();
        self.next_event += 1;
        Some((e, Vec::new()))
    }
}
