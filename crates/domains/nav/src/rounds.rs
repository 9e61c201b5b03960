//! The reference's clock, for `Rules::reference_world`: rounds of its
//! actor's loop. Each round every stack takes one step, a step being a
//! method attempt or a command, and the tasks of key `k` arrive in round
//! `k`. Our actor has steps only for commands, so this platform times each
//! command by the attempts its root made since its previous command: a
//! command that follows `a` attempts takes effect on the truth `a` rounds
//! after its dispatch and is answered one round later. [`run_in_rounds`]
//! drives the actor and tells the platform the attempts of each command it
//! dispatched (read off the root's record) before any time passes.

use crate::world::NavWorld;
use crate::Nav;
use opmodel::{Entry, Seconds};
use rae::{Actor, ActorError, CommandId, Platform, PlatformError, Status, World};

struct Pending {
    id: CommandId,
    command: crate::Command,
    dispatched: Seconds,
    /// Its root: within a round the roots step in index order.
    root: usize,
    /// When it takes effect; `None` until [`RoundPlatform::time`] says.
    effect_at: Option<Seconds>,
    applied: bool,
}

/// A platform whose clock counts the reference's rounds.
pub struct RoundPlatform {
    /// The simulated world.
    pub world: NavWorld,
    clock: Seconds,
    pending: Vec<Pending>,
}

impl RoundPlatform {
    /// A platform over `world`, at round 0.
    pub fn new(world: NavWorld) -> RoundPlatform {
        RoundPlatform { world, clock: Seconds::ZERO, pending: Vec::new() }
    }

    /// Commands dispatched whose timing is not set yet.
    pub fn untimed(&self) -> Vec<CommandId> {
        self.pending.iter().filter(|p| p.effect_at.is_none()).map(|p| p.id).collect()
    }

    /// Command `id` of root `root` follows `attempts` method attempts.
    pub fn time(&mut self, id: CommandId, root: usize, attempts: usize) {
        if let Some(p) = self.pending.iter_mut().find(|p| p.id == id) {
            p.root = root;
            p.effect_at = Some(Seconds(p.dispatched.0 + attempts as f64));
        }
    }
}

impl Platform<Nav> for RoundPlatform {
    fn now(&self) -> Seconds {
        self.clock
    }

    fn dispatch(&mut self, id: CommandId, command: &crate::Command) -> Result<(), PlatformError> {
        self.pending.push(Pending {
            id,
            command: command.clone(),
            dispatched: self.clock,
            root: 0,
            effect_at: None,
            applied: false,
        });
        Ok(())
    }

    fn cancel(&mut self, id: CommandId) {
        self.pending.retain(|p| p.id != id);
    }

    fn wait(&mut self, until: Seconds) -> Result<Option<Status<Nav>>, PlatformError> {
        // No time passes before every command dispatched is timed.
        if self.pending.iter().any(|p| p.effect_at.is_none()) {
            return Ok(None);
        }
        // The next step: an effect (the command runs) or an answer (its
        // root resumes), the earliest round first, then the lowest root.
        let next = self
            .pending
            .iter()
            .enumerate()
            .filter_map(|(i, p)| {
                let at = p.effect_at?;
                let at = if p.applied { at.0 + 1.0 } else { at.0 };
                Some((i, at, p.root))
            })
            .min_by(|a, b| a.1.total_cmp(&b.1).then(a.2.cmp(&b.2)).then(a.0.cmp(&b.0)));
        match next {
            Some((i, at, _)) if at <= until.0 => {
                self.clock = self.clock.max(Seconds(at));
                if self.pending[i].applied {
                    let p = self.pending.remove(i);
                    let r = self.world.finish(p.id, &p.command, p.dispatched, self.clock);
                    Ok(Some(Status::Done { id: p.id, ok: r.ok, observations: r.observations }))
                } else {
                    let p = &mut self.pending[i];
                    p.applied = true;
                    // The round clock ignores the world's durations.
                    let _ = self.world.start(p.id, &p.command, self.clock);
                    // The reference's methods read the one state its
                    // commands change: the effect is seen at once.
                    Ok(Some(Status::Observed { observations: self.world.observations() }))
                }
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

/// Method attempts in `root`'s record since its last command (the
/// attempts of our own `collision` method, which the reference does not
/// have, left out). A root starts a round after its arrival (see
/// [`arrival`]), its first attempt made in that round: one less.
fn attempts_since_command(actor: &Actor<'_, Nav, RoundPlatform>, root: usize) -> usize {
    let Some(record) = actor.record(root) else { return 0 };
    let first = !record.entries.iter().any(|e| matches!(e, Entry::Command(_)));
    let n = record
        .entries
        .iter()
        .rev()
        .take_while(|e| !matches!(e, Entry::Command(_)))
        .filter(|e| matches!(e, Entry::Choose(i) if i.method != crate::methods::COLLISION))
        .count();
    if first {
        n.saturating_sub(1)
    } else {
        n
    }
}

/// When a task of arrival key `at` starts on the round clock: the
/// reference makes the root's first method attempt in round `at` and runs
/// its body in the next round; ours runs the body when the root starts.
pub fn arrival(at: u32) -> Seconds {
    Seconds(at as f64 + 1.0)
}

/// Time every command dispatched and not yet timed.
fn time_dispatched(actor: &mut Actor<'_, Nav, RoundPlatform>) {
    for id in actor.platform().untimed() {
        let root = actor.report().commands.iter().rev().find(|c| c.id == id).map(|c| c.root);
        let attempts = root.map_or(0, |r| attempts_since_command(actor, r));
        actor.platform_mut().time(id, root.unwrap_or(0), attempts);
    }
}

/// Run the actor until idle on the round clock.
pub fn run_in_rounds(actor: &mut Actor<'_, Nav, RoundPlatform>) -> Result<(), ActorError> {
    loop {
        let more = actor.step()?;
        time_dispatched(actor);
        if !more && actor.platform().untimed().is_empty() {
            return Ok(());
        }
    }
}
