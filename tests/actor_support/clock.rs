//! A platform on a clock the test owns: commands take scripted times of it,
//! and the planner's model (or the test) can move it too, so that a test of
//! what happens while the planner thinks is about order and booked times,
//! never about wall time.

use super::{Cmd, TestDomain};
use opmodel::Seconds;
use rae::{CommandId, Platform, PlatformError, Status};
use std::sync::{Arc, Condvar, Mutex};
use std::time::{Duration, Instant};

/// What the platform has done so far, on the shared clock.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Seen {
    /// The clock, seconds.
    pub now: f64,
    /// Command ends delivered to the actor.
    pub delivered: usize,
    /// Commands the actor cancelled (a timeout or an operator's cancel).
    pub cancelled: usize,
    /// Times the actor was told the link is lost.
    pub lost: usize,
    /// A hold ran out (the actor never did what was waited for): later
    /// holds give up at once, so that a broken actor fails fast.
    pub gave_up: bool,
}

/// A clock shared by the platform and whoever else moves it.
#[derive(Clone, Default)]
pub struct Clock(Arc<(Mutex<Seen>, Condvar)>);

impl Clock {
    fn with<R>(&self, f: impl FnOnce(&mut Seen) -> R) -> R {
        let (lock, wake) = &*self.0;
        let mut seen = lock.lock().unwrap_or_else(|p| p.into_inner());
        let r = f(&mut seen);
        wake.notify_all();
        r
    }

    /// What has happened so far.
    pub fn seen(&self) -> Seen {
        self.with(|s| *s)
    }

    /// Move the clock on by `dt` seconds.
    pub fn advance(&self, dt: f64) {
        self.with(|s| s.now += dt);
    }

    /// Block until `done` holds of what the platform has done, for at most
    /// `limit` of wall time (so that a broken actor fails the test's
    /// assertions instead of hanging it; after one such miss, not at all);
    /// whether it held.
    pub fn hold_until(&self, limit: Duration, done: impl Fn(&Seen) -> bool) -> bool {
        let (lock, wake) = &*self.0;
        let end = Instant::now() + limit;
        let mut seen = lock.lock().unwrap_or_else(|p| p.into_inner());
        while !done(&seen) {
            let left = end.saturating_duration_since(Instant::now());
            if left.is_zero() || seen.gave_up {
                seen.gave_up = true;
                return false;
            }
            seen = wake.wait_timeout(seen, left).unwrap_or_else(|p| p.into_inner()).0;
        }
        true
    }
}

/// The platform: each command ends after its scripted time on the clock
/// (one second unless told; `None`: never), successfully.
pub struct Clocked {
    /// The clock.
    pub clock: Clock,
    durations: Vec<(Cmd, Option<f64>)>,
    running: Vec<(CommandId, f64)>,
    /// From this clock time on, the link is lost.
    down_at: Option<f64>,
}

impl Clocked {
    /// A platform on `clock`.
    pub fn new(clock: Clock) -> Self {
        Clocked { clock, durations: Vec::new(), running: Vec::new(), down_at: None }
    }

    /// `command` takes `seconds` of the clock (`None`: it never ends).
    pub fn duration(mut self, command: Cmd, seconds: Option<f64>) -> Self {
        self.durations.push((command, seconds));
        self
    }

    /// The link is lost from clock time `at` on.
    pub fn down_at(mut self, at: f64) -> Self {
        self.down_at = Some(at);
        self
    }

    fn down(&self) -> Result<(), PlatformError> {
        let now = self.clock.seen().now;
        if self.down_at.is_some_and(|t| now >= t) {
            self.clock.with(|s| s.lost += 1);
            return Err(PlatformError::Disconnected("the test cut the link".into()));
        }
        Ok(())
    }
}

impl Platform<TestDomain> for Clocked {
    fn now(&self) -> Seconds {
        Seconds(self.clock.seen().now)
    }

    fn dispatch(&mut self, id: CommandId, command: &Cmd) -> Result<(), PlatformError> {
        self.down()?;
        let took = self.durations.iter().find(|(c, _)| c == command).map_or(Some(1.0), |d| d.1);
        let now = self.clock.seen().now;
        self.running.push((id, took.map_or(f64::INFINITY, |t| now + t)));
        Ok(())
    }

    fn cancel(&mut self, id: CommandId) {
        self.running.retain(|r| r.0 != id);
        self.clock.with(|s| s.cancelled += 1);
    }

    fn wait(&mut self, until: Seconds) -> Result<Option<Status<TestDomain>>, PlatformError> {
        self.down()?;
        let next = (0..self.running.len())
            .min_by(|&a, &b| self.running[a].1.total_cmp(&self.running[b].1).then(a.cmp(&b)));
        let now = self.clock.seen().now;
        match next {
            Some(k) if self.running[k].1 <= now.max(until.0) => {
                let (id, ends) = self.running.remove(k);
                self.clock.with(|s| {
                    s.now = s.now.max(ends);
                    s.delivered += 1;
                });
                Ok(Some(Status::Done { id, ok: true, observations: vec![] }))
            }
            _ => {
                if until.0.is_finite() {
                    self.clock.with(|s| s.now = s.now.max(until.0));
                }
                Ok(None)
            }
        }
    }
}
