//! How long the actor keeps trying a command that keeps failing: a budget
//! of failures per command kind and per root task, and a growing pause
//! between tries once a kind has failed a few times in a row. A robot that
//! fails the same way every time (a broken gripper, observations the domain
//! cannot read) then costs a bounded number of tries, not the run's limit.
//!
//! The kind of a command is its variant's name in its serde form (what a
//! middleware bridge names it by too), so the budget needs no knowledge of
//! any domain.

use super::{Actor, StackState};
use crate::platform::{Platform, PlatformError};
use crate::report::Problem;
use opmodel::{Domain, Fail, Seconds};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The retry budget and the pause between tries (see the module doc).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RetryPolicy {
    /// Failures in a row of one command kind within one root task (each of
    /// a command that failed before in this root) after which the root
    /// gives up (the next try is not sent; the root ends
    /// failed). Default 12: twice what a robot that fails by chance
    /// produces (over 200 seeds of each of the six trials, one kind fails
    /// at most 5 times in a row), few enough that a robot failing every time
    /// is given up on after 12 tries and 61 s of pauses.
    pub per_kind: u32,
    /// Failed commands one root task may have in all before it gives up.
    /// Default 60: six times the most the six trials fail in one root over
    /// 200 seeds each (10); a body that alternates between kinds that all
    /// fail still ends.
    pub per_root: u32,
    /// Failures in a row of one kind retried at once, before the pauses
    /// begin. Default 6: the trials' chance failures (at most 5 in a row
    /// over 200 seeds each) are retried at once, as before this policy, so
    /// that their figures do not move.
    pub free: u32,
    /// The first pause (platform time). Default 1 s: a robot's transient
    /// fault (a goal pre-empted, a driver restarting) usually clears in it.
    pub pause: Seconds,
    /// Each further pause is this many times the one before. Default 2.
    pub growth: f64,
    /// The longest pause. Default 30 s.
    pub max_pause: Seconds,
}

impl Default for RetryPolicy {
    fn default() -> Self {
        RetryPolicy {
            per_kind: 12,
            per_root: 60,
            free: 6,
            pause: Seconds(1.0),
            growth: 2.0,
            max_pause: Seconds(30.0),
        }
    }
}

impl RetryPolicy {
    /// No budget and no pauses: a failing command is retried as often as
    /// the methods say, at once (the reference's actor, and this actor
    /// before the policy existed).
    pub fn unlimited() -> Self {
        RetryPolicy {
            per_kind: u32::MAX,
            per_root: u32::MAX,
            free: u32::MAX,
            pause: Seconds::ZERO,
            growth: 1.0,
            max_pause: Seconds::ZERO,
        }
    }

    /// What is wrong with these settings, if anything.
    pub fn problem(&self) -> Option<String> {
        let finite = |s: Seconds| s.0.is_finite() && s.0 >= 0.0;
        if !finite(self.pause) || !finite(self.max_pause) {
            return Some(format!(
                "retry pauses must be finite and not negative, got {} and {}",
                self.pause.0, self.max_pause.0
            ));
        }
        if !(self.growth.is_finite() && self.growth >= 1.0) {
            return Some(format!("retry pause growth must be at least 1, got {}", self.growth));
        }
        if self.per_kind == 0 || self.per_root == 0 {
            return Some("retry budgets must be at least 1".into());
        }
        None
    }

    /// The pause before the next try of a kind that failed `in_row` times
    /// in a row.
    pub fn pause_after(&self, in_row: u32) -> Seconds {
        if in_row < self.free {
            return Seconds::ZERO;
        }
        let steps = (in_row - self.free).min(64) as i32;
        Seconds((self.pause.0 * self.growth.powi(steps)).min(self.max_pause.0))
    }
}

/// What ran out.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Budget {
    /// Failures in a row of one command kind.
    Kind,
    /// Failed commands of the root task in all.
    Root,
}

/// What the budget says about the next try of a command.
#[derive(Debug, PartialEq)]
pub(crate) enum Verdict {
    /// Send it now.
    Go,
    /// Send it after this pause.
    Wait(Seconds),
    /// Do not: the root gives up; which budget ran out, after how many failures.
    GiveUp(Budget, u32),
}

/// One root task's failures so far. Only a failure of a command that
/// has failed before in this root counts (the robot failing the same way
/// again): a body that tries a command once each with other arguments (a
/// walk over hundreds of camera views, each failing once) is not cut
/// short, while a grasp of the same object failing again and again is.
#[derive(Debug, Default)]
pub(crate) struct Tries {
    in_row: BTreeMap<String, u32>,
    failed: u32,
    /// The commands (debug form) that have failed in this root.
    seen: std::collections::BTreeSet<String>,
}

impl Tries {
    /// Book the end of `command` (debug form `shown`) of `kind`.
    pub(crate) fn book(&mut self, kind: &str, shown: String, ok: bool) {
        if ok {
            self.in_row.remove(kind);
        } else if !self.seen.insert(shown) {
            *self.in_row.entry(kind.to_string()).or_default() += 1;
            self.failed += 1;
        }
    }

    /// Whether to send a command of `kind` now.
    pub(crate) fn verdict(&self, kind: &str, policy: &RetryPolicy) -> Verdict {
        let in_row = self.in_row.get(kind).copied().unwrap_or(0);
        if in_row >= policy.per_kind {
            return Verdict::GiveUp(Budget::Kind, in_row);
        }
        if self.failed >= policy.per_root {
            return Verdict::GiveUp(Budget::Root, self.failed);
        }
        let pause = policy.pause_after(in_row);
        if pause.0 > 0.0 {
            Verdict::Wait(pause)
        } else {
            Verdict::Go
        }
    }
}

impl<D: Domain, P: Platform<D>> Actor<'_, D, P> {
    /// Whether stack `i` may send `command` now under the retry budget;
    /// if not, it sits out a pause (the command is held) or gives up.
    pub(super) fn may_send(&mut self, i: usize, command: &D::Command, now: Seconds) -> bool {
        let kind = command_kind(command);
        match self.stacks[i].tries.verdict(&kind, &self.settings.retry) {
            Verdict::Go => true,
            Verdict::Wait(pause) => {
                let stack = &mut self.stacks[i];
                stack.held = Some(command.clone());
                stack.state = StackState::Resting { until: now + pause };
                false
            }
            Verdict::GiveUp(budget, failures) => {
                let shown = format!("{command:?}");
                let why = match budget {
                    Budget::Kind => {
                        format!("gave up on {shown}: {kind} failed {failures} times in a row")
                    }
                    Budget::Root => {
                        format!("gave up on {shown}: {failures} commands of this root task failed")
                    }
                };
                self.report.problems.push(Problem::GaveUp {
                    root: i,
                    command: shown,
                    command_kind: kind,
                    budget,
                    failures,
                });
                self.finish(i, Err(Fail::because(why)), now);
                false
            }
        }
    }

    /// Send the held command of every stack whose pause has ended (none
    /// while the actor is paused).
    pub(super) fn end_rests(&mut self) -> Result<(), PlatformError> {
        if self.paused {
            return Ok(());
        }
        let now = self.platform.now();
        for i in 0..self.stacks.len() {
            let StackState::Resting { until } = self.stacks[i].state else { continue };
            if until.0 > now.0 {
                continue;
            }
            self.stacks[i].state = StackState::Runnable;
            if let Some(command) = self.stacks[i].held.take() {
                // Failed at once: the stack is runnable and its body goes on.
                self.dispatch(i, command, now)?;
            }
        }
        Ok(())
    }
}

/// The kind of a command: its variant's name in its serde form (a unit
/// variant is a string, any other an object of one key); its debug form up
/// to the first parenthesis or brace if it serialises otherwise.
pub(crate) fn command_kind<C: Serialize + std::fmt::Debug>(command: &C) -> String {
    match serde_json::to_value(command) {
        Ok(serde_json::Value::String(s)) => s,
        Ok(serde_json::Value::Object(m)) if m.len() == 1 => {
            m.keys().next().cloned().unwrap_or_default()
        }
        _ => {
            let shown = format!("{command:?}");
            shown.split(['(', '{', ' ']).next().unwrap_or(&shown).to_string()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, Serialize)]
    enum Cmd {
        Look,
        Grasp(u8, u8),
    }

    #[test]
    fn kinds_are_variant_names() {
        assert_eq!(command_kind(&Cmd::Look), "Look");
        assert_eq!(command_kind(&Cmd::Grasp(1, 2)), "Grasp");
        assert_eq!(command_kind(&7u8), "7");
    }

    #[test]
    fn pauses_begin_after_the_free_tries_grow_and_stop_at_the_cap() {
        let p = RetryPolicy::default();
        let pauses: Vec<f64> = (4..14).map(|n| p.pause_after(n).0).collect();
        assert_eq!(pauses, [0.0, 0.0, 1.0, 2.0, 4.0, 8.0, 16.0, 30.0, 30.0, 30.0]);
    }

    #[test]
    fn a_success_clears_its_kind_but_not_the_roots_count() {
        let p = RetryPolicy { per_kind: 2, per_root: 3, free: 1, ..RetryPolicy::default() };
        let mut t = Tries::default();
        let g = || "Grasp(1)".to_string();
        t.book("Grasp", g(), false);
        assert_eq!(t.verdict("Grasp", &p), Verdict::Go, "a first failure does not count");
        t.book("Grasp", "Grasp(2)".into(), false);
        assert_eq!(t.verdict("Grasp", &p), Verdict::Go, "nor one of another grasp");
        t.book("Grasp", g(), false);
        assert_eq!(t.verdict("Grasp", &p), Verdict::Wait(Seconds(1.0)));
        t.book("Grasp", g(), false);
        assert_eq!(t.verdict("Grasp", &p), Verdict::GiveUp(Budget::Kind, 2));
        assert_eq!(t.verdict("Look", &p), Verdict::Go);
        t.book("Grasp", g(), true);
        assert_eq!(t.verdict("Grasp", &p), Verdict::Go);
        t.book("Look", "Look".into(), false);
        t.book("Look", "Look".into(), false);
        assert_eq!(t.verdict("Grasp", &p), Verdict::GiveUp(Budget::Root, 3));
    }

    #[test]
    fn nonsense_settings_are_named() {
        assert_eq!(RetryPolicy::unlimited().problem(), None);
        let bad = RetryPolicy { growth: 0.5, ..RetryPolicy::default() };
        assert!(bad.problem().is_some_and(|m| m.contains("growth")));
        assert!(RetryPolicy::default().problem().is_none());
    }
}
