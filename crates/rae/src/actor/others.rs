//! The other open root tasks, as a planner call with shared roots sees
//! them ([`upom::Settings::shared_roots`]).

use super::{Actor, StackState};
use crate::platform::Platform;
use opmodel::{Domain, Seconds};
use upom::{Doing, OtherRoot};

impl<D: Domain, P: Platform<D>> Actor<'_, D, P> {
    /// Every open root task but `i`, in the actor's order: its record, its
    /// time since it started and what its stack is doing at `now`.
    pub(super) fn others_of(&self, i: usize, now: Seconds) -> Vec<OtherRoot<D>> {
        let mut others = Vec::new();
        for (j, s) in self.stacks.iter().enumerate() {
            if j == i {
                continue;
            }
            let doing = match s.state {
                StackState::Finished => continue,
                StackState::Runnable => Doing::Runnable,
                StackState::Waiting { dispatched, log, on_belief, .. } => {
                    let command = self.report.commands[log].command.clone();
                    let elapsed = now - dispatched;
                    if on_belief {
                        Doing::Waiting { command, elapsed }
                    } else {
                        Doing::Running { command, elapsed }
                    }
                }
                StackState::Resting { until } => {
                    Doing::Resting { command: s.held.clone(), left: until - now }
                }
            };
            others.push(OtherRoot { record: s.record.clone(), time: now - s.started, doing });
        }
        others
    }
}
