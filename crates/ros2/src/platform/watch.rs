//! The platform's watch over its robot: a `/clock` that stopped (the
//! watchdog) and a robot that changed (restarted, doubled, shared), and the
//! slice a finite wait keeps control for.

use super::{Inbound, Ros2Platform};
use crate::bindings::{Bindings, Server};
use crate::clock::Clock;
use crate::graph::Finding;
use opmodel::Domain;
use rae::{CommandId, Status};
use std::time::{Duration, Instant};

/// How often the discovery tables are read for a changed robot (wall).
const GRAPH_LOOK: Duration = Duration::from_secs(1);

impl<D: Domain, B: Bindings<D>> Ros2Platform<D, B> {
    /// A robot found restarted: said on stderr, and the domain's event for
    /// it (see [`Bindings::restarted`]), if it has one. A sign that comes
    /// within `restart_window_s` of the last restart told is that restart
    /// seen again (one restart shows both a clock that jumps back and a new
    /// identity, a second or so apart): said, but no second event.
    pub(super) fn restarted(&mut self, why: &str) -> Option<Status<D>> {
        let now = Instant::now();
        let window = Duration::from_secs_f64(self.settings.restart_window_s.max(0.0));
        if let Some(told) = self.restart_told.filter(|t| now.duration_since(*t) < window) {
            let ago = now.duration_since(told).as_secs_f64();
            self.logger.warn(&format!(
                "{why}: the same restart as the one told {ago:.1} s ago (restart_window_s is {}), \
                 not a second one",
                self.settings.restart_window_s
            ));
            return None;
        }
        self.restart_told = Some(now);
        let event = self.bindings.restarted();
        let then = match &event {
            Some((task, _)) => format!("its belief is stale: the actor starts {task:?}"),
            None => "the actor's belief may be stale (the domain has no event for it)".into(),
        };
        self.logger.warn(&format!("the robot was restarted: {why}; {then}"));
        event.map(|(event, observations)| Status::Event { event, observations })
    }

    /// Read the discovery tables (at most every [`GRAPH_LOOK`]).
    pub(super) fn look_at_graph(&mut self) -> Option<Status<D>> {
        if self.graph_looked.elapsed() < GRAPH_LOOK {
            return None;
        }
        self.graph_looked = Instant::now();
        let mut event = None;
        for f in self.graph.look() {
            match f {
                Finding::Warning(w) => self.logger.warn(&w),
                Finding::Restarted(why) => event = event.or(self.restarted(&why)),
            }
        }
        event
    }
}

/// The longest wall time one finite [`Platform::wait`] keeps control.
pub(super) const WAIT_SLICE: Duration = Duration::from_millis(250);

impl<D: Domain, B: Bindings<D>> Ros2Platform<D, B> {
    /// The `/clock` watchdog: a clock still for longer than the setting
    /// fails every command in flight (once) and refuses new ones until it
    /// moves again.
    pub(super) fn watch_clock(&mut self) {
        let Clock::Sim(sim) = &self.clock else { return };
        let still = sim.still_for(Instant::now());
        let limit = self.settings.clock_watchdog_s;
        match &self.clock_stopped {
            Some(_) if still < limit => {
                self.clock_stopped = None;
                self.logger.warn("the robot's /clock moves again: commands are sent again");
            }
            None if limit > 0.0 && still >= limit => {
                let why = format!(
                    "the robot's /clock has not moved for {still:.1} s (wall; clock_watchdog_s \
                     is {limit}): every timeout on it is frozen"
                );
                // Failed through the inbound channel, so that each ends once.
                let open: Vec<(CommandId, Server)> =
                    self.inflight.iter().map(|(id, f)| (*id, f.server.clone())).collect();
                self.logger.error(&format!("{why}; failing the {} commands in flight", open.len()));
                for (id, server) in open {
                    self.stop(id, &server);
                    let _ = self.tx.send(Inbound::Refused { id, why: why.clone() });
                }
                self.clock_stopped = Some(why);
            }
            _ => {}
        }
    }
}
