//! What an operator does to a running actor: cancel one root task, pause
//! and resume, and (on a real robot) plan beside the loop so that the other
//! root tasks' statuses are adopted while the planner thinks; and which
//! roots the domain holds back for now.

use super::{Actor, StackState};
use crate::platform::{Platform, PlatformError};
use crate::report::Problem;
use opmodel::{Domain, Entry, Fail};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::time::Duration;

impl<D: Domain, P: Platform<D>> Actor<'_, D, P> {
    /// Cancel root task `root`: its command in flight is cancelled on the
    /// robot, the root ends failed (the other roots go on). False if there
    /// is no such root or it has already ended.
    pub fn cancel_root(&mut self, root: usize, why: &str) -> bool {
        let Some(stack) = self.stacks.get(root) else { return false };
        match stack.state {
            StackState::Finished => return false,
            StackState::Waiting { id, log, .. } => {
                self.platform.cancel(id);
                let now = self.platform.now();
                let c = &mut self.report.commands[log];
                c.ended = Some(now);
                c.ok = Some(false);
                c.refused = Some(format!("cancelled: {why}"));
            }
            StackState::Runnable | StackState::Resting { .. } => {}
        }
        self.report.problems.push(Problem::Cancelled { root, why: why.to_string() });
        let now = self.platform.now();
        self.finish(root, Err(Fail::because(format!("cancelled: {why}"))), now);
        true
    }

    /// Whether stack `i` is held now ([`Domain::holds_root`]) while another
    /// open root can go on: a hold never stops every root at once (a domain
    /// whose hold outlived the root that should lift it would stall).
    pub(super) fn held(&self, i: usize) -> bool {
        let blocked = |j: usize| {
            matches!(self.stacks[j].state, StackState::Finished)
                || (matches!(self.stacks[j].state, StackState::Runnable) && self.root_held(j))
        };
        self.root_held(i) && (0..self.stacks.len()).any(|j| j != i && !blocked(j))
    }

    /// The domain's hold on stack `i`'s root (a panic in it: no hold).
    fn root_held(&self, i: usize) -> bool {
        let (domain, state, root) = (self.domain, &self.state, &self.stacks[i].record.root);
        catch_unwind(AssertUnwindSafe(|| domain.holds_root(root, state))).unwrap_or(false)
    }

    /// Pause (no new command is dispatched, no body advances; statuses are
    /// still adopted) or resume.
    pub fn set_paused(&mut self, paused: bool) {
        self.paused = paused;
    }

    /// Whether the actor is paused.
    pub fn paused(&self) -> bool {
        self.paused
    }

    /// Whether root `root` has ended (false for an unknown root).
    pub fn root_ended(&self, root: usize) -> bool {
        matches!(self.stacks.get(root).map(|s| &s.state), Some(StackState::Finished))
    }

    /// The last command dispatched for root `root` and how it stands:
    /// "running", "ok", "failed", "timed_out" (`None` before the first).
    pub fn last_command(&self, root: usize) -> Option<(&D::Command, &'static str)> {
        let c = self.report.commands.iter().rev().find(|c| c.root == root)?;
        let how = match (c.ok, c.timed_out) {
            (None, _) => "running",
            (Some(_), true) => "timed_out",
            (Some(true), false) => "ok",
            (Some(false), false) => "failed",
        };
        Some((&c.command, how))
    }

    /// A decision is valid only on the belief it was made on: what the body
    /// reads past it is, on replay, the belief of the command before it. If
    /// the belief changed since stack `i`'s body last stopped (statuses of
    /// other roots adopted while the planner thought beside the loop or the
    /// actor was paused, another body's writes), the body would go on from
    /// the new belief live and from the old one on replay, and diverge from
    /// its own record. So the entries past its last command are dropped and
    /// the body resumes from that command on the new belief (deciding again).
    pub(super) fn drop_stale_decision(&mut self, i: usize) {
        let stack = &mut self.stacks[i];
        if stack.seen == self.belief
            || matches!(stack.record.entries.last(), Some(Entry::Command(_)) | None)
        {
            return;
        }
        let keep = stack
            .record
            .entries
            .iter()
            .rposition(|e| matches!(e, Entry::Command(_)))
            .map_or(0, |k| k + 1);
        let task = stack.record.entries[keep..].iter().rev().find_map(|e| match e {
            Entry::Task(t) => Some(format!("{t:?}")),
            _ => None,
        });
        stack.record.entries.truncate(keep);
        stack.seen = self.belief;
        self.report.problems.push(Problem::StaleDecision {
            root: i,
            task: task.unwrap_or_else(|| format!("{:?}", stack.record.root)),
        });
    }

    /// Plan in a thread of its own while this one adopts what the robot
    /// reports (command ends, events, observations, timeouts) for the other
    /// root tasks; their bodies advance once the decision is made.
    pub(super) fn plan_beside(
        &mut self,
        model: Option<&D>,
        decision: &upom::Decision<D>,
        settings: &upom::Settings,
    ) -> Result<upom::Answer<D>, upom::PlanError> {
        let domain = model.unwrap_or(self.domain);
        let utility = self.utility.clone();
        let mut lost: Option<PlatformError> = None;
        let planned = std::thread::scope(|s| {
            let planner = s.spawn(|| upom::plan(domain, &utility, decision, settings));
            while !planner.is_finished() {
                // An operator's cancel or pause is served now, as a status.
                self.serve_queue();
                let now = self.platform.now();
                match self.platform.wait(now) {
                    Ok(None) => {
                        // Commands past their deadline time out now, not
                        // when the planner returns.
                        self.time_out();
                        std::thread::sleep(Duration::from_millis(1));
                    }
                    Err(e @ PlatformError::Disconnected(_)) => {
                        lost = Some(e);
                        break;
                    }
                    status => {
                        self.take(status, now);
                        self.end_waits();
                    }
                }
            }
            planner.join()
        });
        // What the operator sent as the planner returned is served before
        // the decision is acted on.
        self.serve_queue();
        // The run ends once the decision is booked; `abandon` reports the
        // lost link (once).
        self.lost = lost;
        match planned {
            Ok(answer) => answer,
            Err(p) => {
                let message = super::faults::panic_message(&*p);
                Err(upom::PlanError::Worker(format!("the planner panicked: {message}")))
            }
        }
    }
}
