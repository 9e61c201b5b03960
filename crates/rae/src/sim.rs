//! A discrete-event simulated platform: a [`World`] holds the truth and says
//! how long each command takes and how it ends; time jumps to the next
//! completion or event, so simulated runs are fast and deterministic.

use crate::platform::{CommandId, Platform, PlatformError, Status};
use opmodel::{Domain, Seconds};

/// How a simulated command ends.
pub struct Report<D: Domain> {
    /// Whether it succeeded.
    pub ok: bool,
    /// What the robot observes.
    pub observations: Vec<D::Observation>,
}

/// The simulated robot and world: the truth behind a [`SimPlatform`].
pub trait World<D: Domain> {
    /// Command `id` starts at `now`: how long until it answers (`None`: never).
    fn start(&mut self, id: CommandId, command: &D::Command, now: Seconds) -> Option<Seconds>;
    /// Command `id`, started at `started`, ends at `now`: its outcome.
    fn finish(
        &mut self,
        id: CommandId,
        command: &D::Command,
        started: Seconds,
        now: Seconds,
    ) -> Report<D>;
    /// When the world's next own event happens, if it has one. Once
    /// [`World::take_event`] has been called for it, this must move on.
    fn next_event(&self) -> Option<Seconds> {
        None
    }
    /// The event due at `now` (called when `next_event` is reached).
    fn take_event(&mut self, _now: Seconds) -> Option<(D::Task, Vec<D::Observation>)> {
        None
    }
}

struct Running<D: Domain> {
    ends: Seconds,
    seq: u64,
    id: CommandId,
    command: D::Command,
    started: Seconds,
}

/// A platform whose clock jumps from one completion or event to the next.
pub struct SimPlatform<D: Domain, W: World<D>> {
    /// The simulated world.
    pub world: W,
    clock: Seconds,
    running: Vec<Running<D>>,
    seq: u64,
}

impl<D: Domain, W: World<D>> SimPlatform<D, W> {
    /// A platform over `world`, its clock at zero.
    pub fn new(world: W) -> Self {
        SimPlatform { world, clock: Seconds::ZERO, running: Vec::new(), seq: 0 }
    }

    /// Commands started and not yet answered.
    pub fn running(&self) -> usize {
        self.running.len()
    }
}

impl<D: Domain, W: World<D>> Platform<D> for SimPlatform<D, W> {
    fn now(&self) -> Seconds {
        self.clock
    }

    fn dispatch(&mut self, id: CommandId, command: &D::Command) -> Result<(), PlatformError> {
        let ends = match self.world.start(id, command, self.clock) {
            Some(d) => self.clock + d.max(Seconds::ZERO),
            None => Seconds::NEVER,
        };
        self.seq += 1;
        self.running.push(Running {
            ends,
            seq: self.seq,
            id,
            command: command.clone(),
            started: self.clock,
        });
        Ok(())
    }

    fn cancel(&mut self, id: CommandId) {
        self.running.retain(|r| r.id != id);
    }

    fn wait(&mut self, until: Seconds) -> Result<Option<Status<D>>, PlatformError> {
        let next_cmd = self
            .running
            .iter()
            .enumerate()
            .filter(|(_, r)| r.ends.0.is_finite())
            .min_by(|a, b| a.1.ends.0.total_cmp(&b.1.ends.0).then(a.1.seq.cmp(&b.1.seq)))
            .map(|(i, r)| (i, r.ends));
        let next_event = self.world.next_event();
        // Events win ties: an e-stop at the instant a command ends affects it.
        match (next_cmd, next_event) {
            (_, Some(te)) if te.0 <= until.0 && next_cmd.is_none_or(|(_, tc)| te.0 <= tc.0) => {
                self.clock = self.clock.max(te);
                match self.world.take_event(self.clock) {
                    Some((event, observations)) => Ok(Some(Status::Event { event, observations })),
                    None => Ok(None),
                }
            }
            (Some((i, tc)), _) if tc.0 <= until.0 => {
                self.clock = self.clock.max(tc);
                let r = self.running.remove(i);
                let report = self.world.finish(r.id, &r.command, r.started, self.clock);
                Ok(Some(Status::Done {
                    id: r.id,
                    ok: report.ok,
                    observations: report.observations,
                }))
            }
            _ => {
                if until.0.is_finite() {
                    self.clock = self.clock.max(until);
                }
                Ok(None)
            }
        }
    }
}
