//! The other open root tasks, as a planner call with shared roots sees
//! them ([`upom::Settings::shared_roots`]).

use super::{Actor, StackState};
use crate::platform::Platform;
use opmodel::{Domain, Record, Seconds};
use upom::{Doing, OtherRoot};

impl<D: Domain, P: Platform<D>> Actor<'_, D, P> {
    /// Every open root task but `i`, in the actor's order: its record, its
    /// time since it started and what its stack is doing at `now`; with
    /// `scheduled`, then every root task submitted to arrive later, in
    /// arrival order (as the actor will start them).
    pub(super) fn others_of(&self, i: usize, now: Seconds, scheduled: bool) -> Vec<OtherRoot<D>> {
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
        if scheduled {
            for (at, task) in &self.arrivals {
                others.push(OtherRoot {
                    record: Record::new(task.clone(), self.state.clone()),
                    time: Seconds::ZERO,
                    doing: Doing::Arriving { left: *at - now },
                });
            }
        }
        others
    }
}
