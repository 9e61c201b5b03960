//! A check of a [`World`] against the domain's model: the effects the
//! model says a command has and the world never reports.
//!
//! The actor knows only what the robot reports: an effect the world leaves
//! out of its [`Report`] (the robot's new position, say) never reaches the
//! belief, the bodies go on from a stale state, and nothing says so:
//! `check_domain` runs the models alone and passes. [`check_world`] runs a
//! domain's root tasks on a real world as the actor does (random choices
//! from a seeded generator, failed instances retried, each command started
//! and finished on the world and its observations adopted into the belief
//! through [`Domain::observe`]) and, after each command, compares two
//! changes of the belief it had before the command: what the world's
//! reports did to it, and what the model's outcome for that command does
//! to it. A state field the model changes and no report changed is named,
//! as a path in the state's JSON tree (`robot.pose`, `objects[2].on`).
//!
//! The model's outcome is random and the world's is one draw, so the two
//! are compared like for like: the model is sampled from the belief before
//! the command until [`WorldCheck::samples`] draws (32 by default) end the
//! way the world's command ended (succeeded or failed), giving up after 16
//! times as many, and a field counts as the model's effect only if *every*
//! kept draw changes it. An effect that only some outcomes have (a
//! detection that may find a second object) is thus not blamed on a world
//! that drew another outcome: one the model gives in a share `q` of the
//! draws that end this way looks certain with probability `q^32`, which
//! is small unless `q` is near 1. Sampling with the world's way of ending,
//! rather than comparing only when both succeed, checks failures too (a
//! failed grasp that the model says opens the gripper). A command whose
//! way of ending no draw had is not compared and is listed in
//! [`WorldReport::unmatched`] (the model may be missing that outcome).
//! Only the direction the issue asks for is checked: a report that changes
//! what the model leaves alone is not a gap.
//!
//! Not taken: the world's own events ([`World::next_event`]); commands
//! that wait on the belief ([`Domain::wait_condition`]), which the actor
//! never sends either, end at once as their condition says; a command
//! past its [`Domain::timeout`] fails without a report, as in the actor.

mod diff;

use crate::platform::CommandId;
use crate::sim::{Report, World};
use opmodel::{
    AbortKind, Domain, DomainPanic, Ended, Executed, Instance, Label, Live, Record, Rng, Runner,
    Seconds, Utility,
};
use serde::Serialize;
use serde_json::Value;
use std::collections::BTreeSet;
use std::fmt;
use thiserror::Error;

/// How [`check_world`] runs.
#[derive(Clone, Debug)]
pub struct WorldCheck {
    /// Seed of the choices among instances and of the model's draws.
    pub seed: u64,
    /// Draws of the model per command that end the way the world's command
    /// ended (see the module docs); at most 16 times as many are made.
    pub samples: usize,
    /// Context calls one root task may make before it is stopped.
    pub step_budget: u64,
}

impl Default for WorldCheck {
    fn default() -> Self {
        WorldCheck { seed: 1, samples: 32, step_budget: 200_000 }
    }
}

/// A state field the model changes and the world's reports did not.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Gap {
    /// The field's path in the state's JSON tree (empty: the whole state).
    pub path: String,
    /// The first command that showed it.
    pub command: String,
    /// How that command ended on the world.
    pub ok: bool,
    /// Commands that showed it.
    pub times: usize,
}

impl fmt::Display for Gap {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let path = if self.path.is_empty() { "the whole state" } else { &self.path };
        let how = if self.ok { "succeeded" } else { "failed" };
        write!(
            f,
            "`{path}`: the model of {} changes it when the command {how}, and no report of the \
             world did ({} command(s))",
            self.command, self.times
        )
    }
}

/// What a check covered.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct WorldReport {
    /// Commands run on the world (waits on the belief included).
    pub commands: usize,
    /// Commands whose reports were compared with the model.
    pub compared: usize,
    /// Commands that ended in a way no draw of the model did (not
    /// compared): `command: succeeded|failed`, once each.
    pub unmatched: Vec<String>,
    /// Fields the model changes and the world did not report, by path.
    pub gaps: Vec<Gap>,
}

/// Why a world check did not pass.
#[derive(Debug, Error)]
pub enum WorldCheckError {
    /// The world leaves effects of the model unreported.
    #[error("the world does not report what the model says its commands do: {}",
        .0.gaps.iter().map(ToString::to_string).collect::<Vec<_>>().join("; "))]
    Unreported(Box<WorldReport>),
    /// A command the world never answers, without a timeout to end it.
    #[error("the world never answers {0} and its timeout is infinite")]
    Silent(String),
    /// A report the domain refuses.
    #[error("the world reported {observation} after {command}, which the domain refuses: {why}")]
    InvalidObservation {
        /// The command.
        command: String,
        /// The observation.
        observation: String,
        /// Why it is refused.
        why: String,
    },
    /// The state does not serialise to a JSON tree.
    #[error("the state does not serialise to JSON: {0}")]
    State(String),
    /// Domain code panicked.
    #[error("`{}` panicked: {}", .0.method, .0.message)]
    Panicked(DomainPanic),
    /// A root task ran out of its step budget.
    #[error("root task {0} ran out of its step budget")]
    Steps(String),
}

/// Run `roots` one after another on `world`, the belief starting at
/// `belief`, and compare every command's reports with the model (module
/// docs); the gaps found, named, as [`WorldCheckError::Unreported`].
pub fn check_world<D: Domain, W: World<D>>(
    domain: &D,
    world: &mut W,
    roots: &[D::Task],
    belief: D::State,
    check: &WorldCheck,
) -> Result<WorldReport, WorldCheckError> {
    let utility = Utility::success_ratio();
    let mut belief = belief;
    let mut live = OnWorld {
        world,
        now: Seconds::ZERO,
        next_id: 0,
        choices: Rng::stream(check.seed, 0),
        draws: Rng::stream(check.seed, 1),
        samples: check.samples,
        report: WorldReport::default(),
        error: None,
    };
    for root in roots {
        let record = Record::new(root.clone(), belief.clone());
        let mut runner = Runner::new(domain, &utility, &record, &belief, Seconds::ZERO, live)
            .step_budget(check.step_budget);
        let ended = runner.run();
        if let Some(p) = runner.panics().first() {
            return Err(WorldCheckError::Panicked(p.clone()));
        }
        let end = runner.state().clone();
        live = runner.live;
        if let Some(e) = live.error.take() {
            return Err(e);
        }
        if ended == Ended::Aborted(AbortKind::Steps) {
            return Err(WorldCheckError::Steps(format!("{root:?}")));
        }
        belief = end;
    }
    if live.report.gaps.is_empty() {
        Ok(live.report)
    } else {
        Err(WorldCheckError::Unreported(Box::new(live.report)))
    }
}

/// Draws of the model per kept draw at most: an outcome rarer than one in
/// this many is not looked for further.
const DRAWS_PER_KEPT: usize = 16;

/// The live driver: random choices, commands run on the world.
struct OnWorld<'w, W> {
    world: &'w mut W,
    now: Seconds,
    next_id: u64,
    choices: Rng,
    draws: Rng,
    samples: usize,
    report: WorldReport,
    /// The first error; the run is stopped at it.
    error: Option<WorldCheckError>,
}

fn json<S: Serialize>(s: &S) -> Result<Value, WorldCheckError> {
    serde_json::to_value(s).map_err(|e| WorldCheckError::State(e.to_string()))
}

impl<W> OnWorld<'_, W> {
    fn fail(&mut self, e: WorldCheckError) -> AbortKind {
        self.error.get_or_insert(e);
        AbortKind::Stop
    }

    /// Compare what the reports did to `before` (giving `after`) with what
    /// the model's draws that end `ok` do to it.
    fn compare<D: Domain>(
        &mut self,
        domain: &D,
        command: &D::Command,
        before: &D::State,
        after: &D::State,
        ok: bool,
    ) -> Result<(), WorldCheckError> {
        let base = json(before)?;
        let reported = diff::changed(&base, &json(after)?);
        let mut certain: Option<BTreeSet<String>> = None;
        let mut kept = 0;
        for _ in 0..self.samples.saturating_mul(DRAWS_PER_KEPT) {
            if kept == self.samples {
                break;
            }
            let mut s = before.clone();
            if domain.model(command, &mut s, &mut self.draws).ok != ok {
                continue;
            }
            kept += 1;
            let changed = diff::changed(&base, &json(&s)?);
            certain = Some(match certain {
                None => changed,
                Some(c) => c.intersection(&changed).cloned().collect(),
            });
        }
        let Some(certain) = certain else {
            let how = if ok { "succeeded" } else { "failed" };
            let what = format!("{command:?}: {how}");
            if !self.report.unmatched.contains(&what) {
                self.report.unmatched.push(what);
            }
            return Ok(());
        };
        self.report.compared += 1;
        let missing: BTreeSet<String> =
            certain.into_iter().filter(|p| !diff::covered(p, &reported)).collect();
        for path in diff::named(&base, &missing) {
            match self.report.gaps.iter_mut().find(|g| g.path == path) {
                Some(g) => g.times += 1,
                None => self.report.gaps.push(Gap {
                    path,
                    command: format!("{command:?}"),
                    ok,
                    times: 1,
                }),
            }
        }
        Ok(())
    }

    /// Adopt `report` into `state` as the actor does, refusing what the
    /// domain refuses.
    fn adopt<D: Domain>(
        domain: &D,
        command: &D::Command,
        report: &Report<D>,
        state: &mut D::State,
    ) -> Result<(), WorldCheckError> {
        for o in &report.observations {
            if let Err(why) = domain.check_observation(o) {
                return Err(WorldCheckError::InvalidObservation {
                    command: format!("{command:?}"),
                    observation: format!("{o:?}"),
                    why: why.to_string(),
                });
            }
            domain.observe(state, o);
        }
        Ok(())
    }
}

fn executed(ok: bool, cost: Seconds) -> Executed {
    Executed { ok, cost, label: if ok { Label::OK } else { Label::FAILED } }
}

impl<D: Domain, W: World<D>> Live<D> for OnWorld<'_, W> {
    fn retries_failures(&self) -> bool {
        true
    }

    fn choose(&mut self, _: &D::Task, c: &[Instance<D>], _: &D::State) -> Result<usize, AbortKind> {
        Ok(self.choices.below(c.len()))
    }

    fn command(
        &mut self,
        domain: &D,
        command: &D::Command,
        state: &mut D::State,
    ) -> Result<Executed, AbortKind> {
        self.report.commands += 1;
        // A wait on the belief: nothing else runs here to make it true.
        if let Some(holds) = domain.wait_condition(command, state) {
            return Ok(executed(holds, Seconds::ZERO));
        }
        self.next_id += 1;
        let id = CommandId(self.next_id);
        let timeout = domain.timeout(command);
        let started = self.now;
        let took = self.world.start(id, command, started).map(|d| d.max(Seconds::ZERO));
        match took {
            Some(d) if d.0 <= timeout.0 => {
                self.now = started + d;
                let report = self.world.finish(id, command, started, self.now);
                let before = state.clone();
                let checked = Self::adopt(domain, command, &report, state)
                    .and_then(|()| self.compare(domain, command, &before, state, report.ok));
                match checked {
                    Ok(()) => Ok(executed(report.ok, d)),
                    Err(e) => Err(self.fail(e)),
                }
            }
            _ if timeout.0.is_finite() => {
                // Timed out: the actor cancels it and books a failure.
                self.now = started + timeout;
                Ok(executed(false, timeout))
            }
            _ => Err(self.fail(WorldCheckError::Silent(format!("{command:?}")))),
        }
    }
}

#[cfg(test)]
mod tests;
