//! The actor's clock: the wall clock, or the robot's `/clock` together with
//! what a wall-clock watchdog needs to see that `/clock` has stopped (every
//! timeout on it would then be frozen) or jumped back (a robot restarted).

use opmodel::Seconds;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::time::Instant;

/// The actor's clock: the wall clock from the platform's start, or the
/// robot's `/clock` (seconds, as published).
#[derive(Clone)]
pub enum Clock {
    /// Wall seconds since this instant.
    Wall(Instant),
    /// The robot's `/clock`.
    Sim(Arc<SimTime>),
}

impl Clock {
    /// Now, in the actor's seconds.
    pub fn now(&self) -> Seconds {
        match self {
            Clock::Wall(t) => Seconds(t.elapsed().as_secs_f64()),
            Clock::Sim(sim) => sim.now(),
        }
    }
}

/// A jump back of `/clock` by more than this (s) is a restarted robot, not
/// jitter between two publishers' samples.
pub const JUMP_BACK_S: f64 = 1.0;

/// The last `/clock` value and the wall time it last moved at.
pub struct SimTime {
    /// The last value, as f64 bits (0 before the first).
    bits: AtomicU64,
    /// Wall nanoseconds since `base` at which the value last moved
    /// (`u64::MAX` before the first).
    moved_ns: AtomicU64,
    base: Instant,
}

/// What one `/clock` sample did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Tick {
    /// Forward, or the same time again.
    On,
    /// Back by more than [`JUMP_BACK_S`]: from, to (s).
    JumpedBack(f64, f64),
}

impl Default for SimTime {
    fn default() -> Self {
        SimTime {
            bits: AtomicU64::new(0f64.to_bits()),
            moved_ns: AtomicU64::new(u64::MAX),
            base: Instant::now(),
        }
    }
}

impl SimTime {
    /// The last value (0 before the first sample).
    pub fn now(&self) -> Seconds {
        Seconds(f64::from_bits(self.bits.load(Ordering::Acquire)))
    }

    /// Whether a sample has arrived.
    pub fn started(&self) -> bool {
        self.moved_ns.load(Ordering::Acquire) != u64::MAX
    }

    /// Adopt a sample of `/clock`, seen now.
    pub fn tick(&self, t: f64) -> Tick {
        self.tick_at(t, Instant::now())
    }

    fn tick_at(&self, t: f64, seen: Instant) -> Tick {
        let before = f64::from_bits(self.bits.swap(t.to_bits(), Ordering::AcqRel));
        let first = !self.started();
        if first || t != before {
            let ns = seen.saturating_duration_since(self.base).as_nanos();
            self.moved_ns.store(u64::try_from(ns).unwrap_or(u64::MAX - 1), Ordering::Release);
        }
        if !first && t < before - JUMP_BACK_S {
            Tick::JumpedBack(before, t)
        } else {
            Tick::On
        }
    }

    /// Wall seconds since the value last moved, as of `now` (0 before the
    /// first sample: waiting for the first is `wait_for_robot`'s business).
    pub fn still_for(&self, now: Instant) -> f64 {
        match self.moved_ns.load(Ordering::Acquire) {
            u64::MAX => 0.0,
            ns => {
                let since = now.saturating_duration_since(self.base).as_nanos() as f64;
                ((since - ns as f64) / 1e9).max(0.0)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    #[test]
    fn a_clock_that_stops_is_still_for_the_wall_time_since() {
        let sim = SimTime::default();
        let t0 = sim.base;
        assert_eq!(sim.still_for(t0 + Duration::from_secs(30)), 0.0, "no sample yet");
        assert_eq!(sim.tick_at(5.0, t0 + Duration::from_secs(1)), Tick::On);
        assert_eq!(sim.tick_at(5.0, t0 + Duration::from_secs(4)), Tick::On);
        let still = sim.still_for(t0 + Duration::from_secs(11));
        assert!((still - 10.0).abs() < 1e-6, "still for {still} s, expected 10");
        sim.tick_at(5.5, t0 + Duration::from_secs(11));
        assert!(sim.still_for(t0 + Duration::from_secs(11)) < 1e-6);
    }

    #[test]
    fn a_jump_back_is_told_jitter_is_not() {
        let sim = SimTime::default();
        let t0 = sim.base;
        assert_eq!(sim.tick_at(455.0, t0), Tick::On);
        assert_eq!(sim.tick_at(454.5, t0), Tick::On, "half a second back is jitter");
        assert_eq!(sim.tick_at(39.0, t0), Tick::JumpedBack(454.5, 39.0));
        assert_eq!(sim.now(), Seconds(39.0));
    }
}
