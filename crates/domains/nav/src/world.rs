//! The simulated world behind `rae::SimPlatform`: the reference's acting,
//! where the same command functions run on the true state with their
//! random outcomes (`env_nav.py`'s `Sense`), drawn here from the world's
//! own generator.

use std::sync::Arc;

use crate::commands::{run, Side};
use crate::map::Map;
use crate::types::{Command, Door, Obj, Observation, Robot, State};
use opmodel::{Rng, Seconds};
use rae::{CommandId, Report};

/// The truth of one run.
pub struct NavWorld {
    map: Arc<Map>,
    /// The true state (the status variable is the methods' own and unused here).
    pub truth: State,
    rng: Rng,
    running: Vec<(CommandId, bool)>,
    /// Commands started, in order, with their outcome.
    pub log: Vec<(Command, bool)>,
}

/// The stream of the world's generator (distinct from the actor's and the planner's).
const WORLD_STREAM: u64 = 0x5D_0000;

impl NavWorld {
    /// The world of the problem read from `source` (`Problem::source`),
    /// starting in `truth`, its chance drawn from `seed` (the stream
    /// [`suite::problem_stream`] of the source).
    pub fn new(map: Arc<Map>, truth: State, seed: u64, source: &str) -> NavWorld {
        NavWorld {
            map,
            truth,
            rng: Rng::stream(seed, suite::problem_stream(WORLD_STREAM, source)),
            running: Vec::new(),
            log: Vec::new(),
        }
    }

    /// Everything the commands change, as it stands now.
    pub fn observations(&self) -> Vec<Observation> {
        let t = &self.truth;
        let mut out = Vec::new();
        for (i, (load, loc)) in t.load.iter().zip(&t.loc).enumerate() {
            out.push(Observation::Load(Robot(i as u8), *load));
            out.push(Observation::Loc(Robot(i as u8), *loc));
        }
        for (i, p) in t.pos.iter().enumerate() {
            out.push(Observation::Pos(Obj(i as u8), *p));
        }
        for (i, (st, k)) in t.door_status.iter().zip(&t.door_type).enumerate() {
            out.push(Observation::DoorStatus(Door(i as u8), *st));
            out.push(Observation::DoorType(Door(i as u8), *k));
        }
        out
    }
}

impl rae::World<crate::Nav> for NavWorld {
    /// The command runs at once on the truth, as the reference's command
    /// thread does; its answer comes after its `DURATION.COUNTER` entry if
    /// it ran its course, at once if it was refused (our clock; the
    /// reference's is [`crate::RoundPlatform`]'s).
    fn start(&mut self, id: CommandId, command: &Command, _now: Seconds) -> Option<Seconds> {
        let ended = run(&self.map, Side::World, command, &mut self.truth, &mut self.rng);
        self.log.push((command.clone(), ended.ok));
        self.running.push((id, ended.ok));
        let took = if ended.ran { self.map.durations.of(command).unwrap_or(0.0) } else { 0.0 };
        Some(Seconds(took))
    }

    fn finish(&mut self, id: CommandId, _: &Command, _: Seconds, _: Seconds) -> Report<crate::Nav> {
        let Some(i) = self.running.iter().position(|r| r.0 == id) else {
            return Report { ok: false, observations: Vec::new() };
        };
        let (_, ok) = self.running.remove(i);
        Report { ok, observations: self.observations() }
    }
}
