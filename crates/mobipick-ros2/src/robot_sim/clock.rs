//! The simulated robot's clock: `speedup` times the wall clock, and
//! pausable (the `pause_clock` service), so that an actor that pauses does
//! not lose robot time while it waits.

use std::sync::Mutex;
use std::time::{Duration, Instant};

/// The simulated clock: robot seconds, running at `speedup` times the wall
/// clock unless paused.
pub(crate) struct SimClock {
    speedup: f64,
    run: Mutex<Run>,
}

struct Run {
    /// Robot seconds at `since` (or now, if paused).
    base_s: f64,
    /// When the clock last started running (`None`: paused).
    since: Option<Instant>,
}

impl SimClock {
    /// A clock reading 0 now, running.
    pub(crate) fn new(speedup: f64) -> SimClock {
        SimClock { speedup, run: Mutex::new(Run { base_s: 0.0, since: Some(Instant::now()) }) }
    }

    fn run(&self) -> std::sync::MutexGuard<'_, Run> {
        // Two plain numbers: a panic elsewhere cannot leave them half-written.
        self.run.lock().unwrap_or_else(|p| p.into_inner())
    }

    fn read(&self, run: &Run, now: Instant) -> f64 {
        run.base_s + run.since.map_or(0.0, |t| now.duration_since(t).as_secs_f64() * self.speedup)
    }

    /// Now, in robot seconds.
    pub(crate) fn now(&self) -> f64 {
        let run = self.run();
        self.read(&run, Instant::now())
    }

    /// Pause or resume; whether that changed anything.
    pub(crate) fn set_paused(&self, paused: bool) -> bool {
        let mut run = self.run();
        let now = Instant::now();
        match (paused, run.since) {
            (true, Some(_)) => {
                run.base_s = self.read(&run, now);
                run.since = None;
                true
            }
            (false, None) => {
                run.since = Some(now);
                true
            }
            _ => false,
        }
    }

    /// The wall time until the clock reads `sim_s` (zero if it has;
    /// `None` while paused).
    pub(crate) fn wall_until(&self, sim_s: f64) -> Option<Duration> {
        let run = self.run();
        run.since?;
        let left = (sim_s - self.read(&run, Instant::now())) / self.speedup;
        Some(Duration::from_secs_f64(left.clamp(0.0, 1e9)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_paused_clock_stands_still_and_resumes_where_it_stood() {
        let c = SimClock::new(1000.0);
        std::thread::sleep(Duration::from_millis(20));
        assert!(c.set_paused(true));
        assert!(!c.set_paused(true), "pausing twice changes nothing");
        let at = c.now();
        assert!(at >= 20.0, "ran at 1000x for 20 ms: {at}");
        assert_eq!(c.wall_until(at + 1.0), None, "nothing comes due while paused");
        std::thread::sleep(Duration::from_millis(20));
        assert_eq!(c.now(), at, "paused: no robot time passes");
        assert!(c.set_paused(false));
        let left = c.wall_until(at + 1000.0).expect("running");
        assert!(
            left <= Duration::from_secs(1),
            "1000 robot s at 1000x is at most 1 s away: {left:?}"
        );
        assert!(c.now() >= at);
    }
}
