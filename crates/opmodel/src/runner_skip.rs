//! Skipping the completed sub-tasks of the record.
//!
//! Every rollout of a planner call replays the same record from its root
//! to the frontier, re-running each body over it. A sub-task whose
//! refinement ended with success before the frontier is replayed the same
//! way each time (the replay contract: a body does the same given the same
//! answers): the same entries, the same number of context calls, the same
//! commands booked, the same state after it. So the first replay of such a
//! span measures it, and later replays in the same runner jump over it:
//! its commands booked in their order, the state and time of its last
//! command taken, its context calls counted against the step budget, the
//! method of its last attempt remembered for divergence messages. Not
//! skipped: a span that failed (its caller may read the failure, which
//! the record does not hold), reached the frontier, wrote the state
//! directly (`state_mut`: the record does not hold the state it left), or
//! would pass the step budget (so that the budget stops a run where it
//! always did).

use super::Runner;
use crate::domain::{Domain, MethodId};
use crate::live::Live;
use crate::record::Entry;

/// What is known of the sub-task whose `Task` entry is at one position.
#[derive(Clone, Copy, Debug, Default)]
pub(super) enum Span {
    /// Not replayed yet in this runner.
    #[default]
    Unknown,
    /// Replayed, not skippable (see the module doc).
    Replay,
    /// Completed with success: skippable.
    Skip {
        /// The position after its last entry.
        end: usize,
        /// Context calls its replay makes after the task's own.
        ticks: u64,
        /// The method of the last attempt that ended in it.
        last: Option<MethodId>,
    },
}

/// Where a span's first replay began (see [`Runner::measured`]).
pub(super) struct Measure {
    at: usize,
    steps: u64,
    mutations: u64,
}

impl<'a, D: Domain, L: Live<D>> Runner<'a, D, L> {
    /// After the `Task` entry at `at` was consumed: jump over its span if it
    /// is known to be skippable (true), or else say how to measure it.
    pub(super) fn skip_or_measure(&mut self, at: usize) -> Result<(), Measure> {
        let measure = Measure { at, steps: self.steps.get(), mutations: self.mutations };
        if self.live_mode {
            return Err(measure);
        }
        let Some(&Span::Skip { end, ticks, last }) = self.spans.get(at) else {
            return Err(measure);
        };
        let steps = self.steps.get() + ticks;
        if steps > self.budget.get() {
            return Err(measure);
        }
        self.steps.set(steps);
        let entries = &self.record.entries;
        for e in &entries[self.pos..end] {
            if let Entry::Command(rec) = e {
                self.snapshot = Some(&rec.state_after);
                self.time = rec.time_after;
                self.utility.book(&mut self.earned, rec.cost, rec.reward, rec.ended());
            }
        }
        self.pos = end;
        self.last_ended = last;
        if self.pos == entries.len() {
            self.go_live();
        }
        Ok(())
    }

    /// The task measured by `m` returned `ok`: remember whether its span
    /// can be skipped from now on.
    pub(super) fn measured(&mut self, m: Measure, ok: bool) {
        if self.spans.len() <= m.at {
            self.spans.resize(self.record.entries.len().max(m.at + 1), Span::Unknown);
        }
        let slot = &mut self.spans[m.at];
        if !matches!(slot, Span::Unknown) {
            return;
        }
        let complete = ok && !self.live_mode && self.abort.is_none();
        *slot = if complete && self.mutations == m.mutations {
            Span::Skip { end: self.pos, ticks: self.steps.get() - m.steps, last: self.last_ended }
        } else {
            Span::Replay
        };
    }
}
