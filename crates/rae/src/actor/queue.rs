//! How work reaches the actor: root tasks submitted now or for later, and,
//! from any thread, an operator's cancels and pauses (served between rounds
//! and, with `plan_beside`, while the planner thinks).

use super::Actor;
use crate::platform::Platform;
use opmodel::{Domain, Seconds};
use std::sync::mpsc::Sender;
use thiserror::Error;

/// A root task could not be submitted.
#[derive(Debug, Error, PartialEq)]
pub enum SubmitError {
    /// The arrival time is not a finite number of seconds (it would never
    /// come, or never be passed).
    #[error("a root task's arrival time must be a finite number of seconds, got {0}")]
    BadTime(f64),
    /// The actor is gone.
    #[error("the actor is gone")]
    Gone,
}

/// What the actor's queue carries.
pub(super) enum Inbox<D: Domain> {
    /// A root task, to start now or at a platform time.
    Submit(D::Task, Option<Seconds>),
    /// Cancel root task `root`, for this reason.
    Cancel(usize, String),
    /// Pause or resume.
    Pause(bool),
}

/// Submit root tasks to a running actor, and cancel or pause it (cloneable,
/// usable from any thread).
pub struct TaskQueue<D: Domain> {
    pub(super) tx: Sender<Inbox<D>>,
}

impl<D: Domain> Clone for TaskQueue<D> {
    fn clone(&self) -> Self {
        TaskQueue { tx: self.tx.clone() }
    }
}

impl<D: Domain> TaskQueue<D> {
    /// Put a task on the queue; false if the actor is gone.
    pub fn submit(&self, task: D::Task) -> bool {
        self.tx.send(Inbox::Submit(task, None)).is_ok()
    }

    /// Put a task on the queue to arrive at platform time `at` (at once if
    /// that has passed); refused if `at` is not finite or the actor is gone.
    pub fn submit_at(&self, task: D::Task, at: Seconds) -> Result<(), SubmitError> {
        finite(at)?;
        self.tx.send(Inbox::Submit(task, Some(at))).map_err(|_| SubmitError::Gone)
    }

    /// Cancel root task `root` (as [`Actor::cancel_root`]) at the actor's
    /// next look at its queue; false if the actor is gone.
    pub fn cancel_root(&self, root: usize, why: &str) -> bool {
        self.tx.send(Inbox::Cancel(root, why.to_string())).is_ok()
    }

    /// Pause or resume the actor (as [`Actor::set_paused`]) at its next
    /// look at its queue; false if the actor is gone.
    pub fn set_paused(&self, paused: bool) -> bool {
        self.tx.send(Inbox::Pause(paused)).is_ok()
    }
}

fn finite(at: Seconds) -> Result<(), SubmitError> {
    if at.0.is_finite() {
        Ok(())
    } else {
        Err(SubmitError::BadTime(at.0))
    }
}

impl<D: Domain, P: Platform<D>> Actor<'_, D, P> {
    /// The task queue, for submitting root tasks (and cancelling or pausing)
    /// while the actor runs.
    pub fn queue(&self) -> TaskQueue<D> {
        TaskQueue { tx: self.queue.clone() }
    }

    /// Submit a root task; its index among the run's roots.
    pub fn submit(&mut self, task: D::Task) -> usize {
        self.start_root(task, false);
        self.stacks.len() - 1
    }

    /// Submit a root task that arrives at platform time `at`: it starts in
    /// the first round at or after `at` (at once if that has passed), and
    /// the actor waits for it as for a command. Tasks due at one time start
    /// in the order they were submitted. Refused if `at` is not finite.
    pub fn submit_at(&mut self, task: D::Task, at: Seconds) -> Result<(), SubmitError> {
        finite(at)?;
        if at.0 <= self.platform.now().0 {
            self.start_root(task, false);
            return Ok(());
        }
        let k = self.arrivals.iter().position(|(t, _)| t.0 > at.0).unwrap_or(self.arrivals.len());
        self.arrivals.insert(k, (at, task));
        Ok(())
    }

    /// Root tasks submitted to arrive later and not started yet.
    pub fn pending_arrivals(&self) -> usize {
        self.arrivals.len()
    }

    /// Start every arrival that is due.
    pub(super) fn start_arrivals(&mut self) {
        let now = self.platform.now();
        let due = self.arrivals.iter().take_while(|(t, _)| t.0 <= now.0).count();
        for (_, task) in self.arrivals.drain(..due).collect::<Vec<_>>() {
            self.start_root(task, false);
        }
    }

    /// Serve what came on the queue: tasks, cancels, pauses.
    pub(super) fn serve_queue(&mut self) {
        while let Ok(m) = self.tasks.try_recv() {
            match m {
                // Checked when it was put on the queue.
                Inbox::Submit(task, Some(at)) => {
                    let _ = self.submit_at(task, at);
                }
                Inbox::Submit(task, None) => self.start_root(task, false),
                Inbox::Cancel(root, why) => {
                    self.cancel_root(root, &why);
                }
                Inbox::Pause(p) => self.set_paused(p),
            }
        }
    }
}
