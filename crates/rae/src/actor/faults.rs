//! What the actor does when a command cannot run as asked: a timeout that
//! is not a number, a refusal by the robot, a wait that nothing can end, a
//! lost link. Each is booked so that every root task still gets an outcome.

use super::{Actor, StackState};
use crate::platform::{CommandId, Platform, PlatformError};
use crate::report::Problem;
use opmodel::{Domain, Fail, Seconds};
use std::panic::{catch_unwind, AssertUnwindSafe};

impl<D: Domain, P: Platform<D>> Actor<'_, D, P> {
    /// The domain's timeout for stack `i`'s `command`: negative counts as
    /// zero; NaN (or a panic) is the domain's error, reported, and the
    /// command then fails at once (the reason is the `Err`).
    pub(super) fn timeout_of(&mut self, i: usize, command: &D::Command) -> Result<Seconds, String> {
        let domain = self.domain;
        let robots = self.platform.timeout(command);
        match catch_unwind(AssertUnwindSafe(|| robots.unwrap_or_else(|| domain.timeout(command)))) {
            Ok(t) if t.0.is_nan() => {
                let why = "the domain's timeout for it is NaN".to_string();
                self.report.problems.push(Problem::InvalidTimeout {
                    root: i,
                    command: format!("{command:?}"),
                    why: why.clone(),
                });
                Err(why)
            }
            Ok(t) => Ok(t.max(Seconds::ZERO)),
            Err(p) => {
                let message = panic_message(&*p);
                self.report.problems.push(Problem::Panic {
                    root: i,
                    method: format!("timeout of {command:?}"),
                    message: message.clone(),
                });
                Err(format!("the domain's timeout for it panicked: {message}"))
            }
        }
    }

    /// Stack `i`'s command failed without running, for `why`: book it as a
    /// failed command, so that Retry goes on. It costs zero even when a
    /// `failure_cost` is set: that cost stands for the time a failed run of
    /// a command wastes (what the planner's model books for a failure), and
    /// a command that never ran wasted none.
    pub(super) fn fail_at_once(&mut self, i: usize, why: String) {
        let StackState::Waiting { log, .. } = self.stacks[i].state else { return };
        self.resume(i, false, false, false);
        self.report.commands[log].refused = Some(why);
    }

    /// The robot said why command `id` failed: booked with its command.
    pub(super) fn failed_because(&mut self, id: CommandId, why: String) {
        let waiting = self
            .stacks
            .iter()
            .position(|s| matches!(s.state, StackState::Waiting { id: w, .. } if w == id));
        let Some(i) = waiting else { return };
        let StackState::Waiting { log, .. } = self.stacks[i].state else { return };
        let command = format!("{:?}", self.report.commands[log].command);
        self.report.problems.push(Problem::Failed { root: i, command, why });
    }

    /// Stack `i`'s command passed its deadline: booked before it fails.
    pub(super) fn timed_out(&mut self, i: usize) {
        let StackState::Waiting { log, dispatched, on_belief, .. } = self.stacks[i].state else {
            return;
        };
        let command = format!("{:?}", self.report.commands[log].command);
        let after = self.platform.now() - dispatched;
        self.report.problems.push(Problem::TimedOut { root: i, command, after, on_belief });
    }

    /// The robot refused command `id` after taking it.
    pub(super) fn refused_late(&mut self, id: CommandId, why: String) {
        let waiting = self
            .stacks
            .iter()
            .position(|s| matches!(s.state, StackState::Waiting { id: w, .. } if w == id));
        let Some(i) = waiting else {
            self.report.problems.push(Problem::UnknownStatus { id: id.0 });
            return;
        };
        let StackState::Waiting { log, .. } = self.stacks[i].state else { return };
        let command = format!("{:?}", self.report.commands[log].command);
        self.report.problems.push(Problem::Refused { root: i, command, why: why.clone() });
        self.fail_at_once(i, why);
    }

    /// The actor waited without a deadline and the platform answered that
    /// no status can ever come: the waiting root tasks cannot go on.
    pub(super) fn stalled(&mut self) {
        let now = self.platform.now();
        for i in 0..self.stacks.len() {
            let StackState::Waiting { log, .. } = self.stacks[i].state else { continue };
            let command = format!("{:?}", self.report.commands[log].command);
            let why = format!("nothing can answer {command}, which has no deadline");
            self.report.problems.push(Problem::Stalled { root: i, command });
            self.finish(i, Err(Fail::because(why)), now);
        }
    }

    /// The robot link is lost: every open root task (and every task still
    /// queued or due to arrive later) ends failed, keeping what it did, and
    /// the report says why.
    pub(super) fn abandon(&mut self, error: &PlatformError) {
        while let Ok(m) = self.tasks.try_recv() {
            // Cancels and pauses mean nothing to a run that ends.
            if let super::Inbox::Submit(task, _) = m {
                self.start_root(task, false);
            }
        }
        for (_, task) in std::mem::take(&mut self.arrivals) {
            self.start_root(task, false);
        }
        let now = self.platform.now();
        let message = error.to_string();
        self.report.problems.push(Problem::Disconnected { message: message.clone() });
        for i in 0..self.stacks.len() {
            if !matches!(self.stacks[i].state, StackState::Finished) {
                let why = format!("the run ended: {message}");
                self.finish(i, Err(Fail::because(why)), now);
            }
        }
    }
}

pub(super) fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    match p.downcast_ref::<&str>() {
        Some(s) => (*s).to_string(),
        None => p.downcast_ref::<String>().cloned().unwrap_or_else(|| "a non-text panic".into()),
    }
}
