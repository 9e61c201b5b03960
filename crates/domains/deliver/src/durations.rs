//! The reference's `DURATION` tables: how long a command takes, what it
//! costs, and where its draws come from.

use serde::Deserialize;

use crate::mt::NumpyLegacy;
use crate::problem::{invalid, ProblemError};

/// How long a command takes, as the reference's `DURATION` tables say.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Duration {
    /// A fixed number of seconds.
    Fixed {
        /// Seconds.
        seconds: f64,
    },
    /// `seconds + dist` (the reference's `1 + dist` for a move).
    PlusDistance {
        /// Seconds added to the distance.
        seconds: f64,
    },
    /// `max(min, normal(mean, sd))`.
    Normal {
        /// Mean.
        mean: f64,
        /// Standard deviation.
        sd: f64,
        /// Lower clip, if any.
        min: Option<f64>,
    },
    /// `max(min, beta(a, b))` (only the unused `lookupDB` has one).
    Beta {
        /// Shape a.
        a: f64,
        /// Shape b.
        b: f64,
        /// Lower clip, if any.
        min: Option<f64>,
    },
    /// `max(min, uniform(low, high))`.
    Uniform {
        /// Low end.
        low: f64,
        /// High end.
        high: f64,
        /// Lower clip, if any.
        min: Option<f64>,
    },
}

/// Where the draws of [`Duration::sample`] and of the commands' outcomes come from.
pub trait Chance {
    /// A normal draw.
    fn normal(&mut self, mean: f64, sd: f64) -> f64;
    /// The reference's `Sense`: true (success) with probability `p_ok / (p_ok + p_fail)`.
    fn sense(&mut self, p_ok: f64, p_fail: f64) -> bool;
}

impl Chance for opmodel::Rng {
    fn normal(&mut self, mean: f64, sd: f64) -> f64 {
        opmodel::Rng::normal(self, mean, sd)
    }
    fn sense(&mut self, p_ok: f64, p_fail: f64) -> bool {
        self.chance(p_ok / (p_ok + p_fail))
    }
}

impl Chance for NumpyLegacy {
    fn normal(&mut self, mean: f64, sd: f64) -> f64 {
        NumpyLegacy::normal(self, mean, sd)
    }
    fn sense(&mut self, p_ok: f64, p_fail: f64) -> bool {
        NumpyLegacy::sense(self, p_ok, p_fail)
    }
}

impl Duration {
    /// A draw of it, for a move of `dist` (ignored by the other kinds).
    /// Only fixed, plus-distance and normal durations are drawn (the
    /// checks refuse the others for the commands the domain has).
    pub fn sample(&self, dist: f64, chance: &mut impl Chance) -> f64 {
        match *self {
            Duration::Fixed { seconds } => seconds,
            Duration::PlusDistance { seconds } => seconds + dist,
            Duration::Normal { mean, sd, min } => {
                let x = chance.normal(mean, sd);
                min.map_or(x, |m| x.max(m))
            }
            // Refused by `check_drawable` for every command of the domain.
            Duration::Beta { .. } | Duration::Uniform { .. } => 0.0,
        }
    }

    /// Whether drawing it needs a normal draw (the reference's cost
    /// functions that call `numpy.random.normal`).
    pub fn draws(&self) -> bool {
        matches!(self, Duration::Normal { .. })
    }

    /// Whether the reference's table holds a function here (a fixed number
    /// is not one: booking it does not reseed numpy).
    pub fn is_function(&self) -> bool {
        !matches!(self, Duration::Fixed { .. })
    }

    /// The cost the reference books for it: the table's function called
    /// right after `numpy.random.seed(5000)` (its `GetEfficiency`), so one
    /// fixed figure per command kind (plus the distance for a move).
    pub fn reference_cost(&self, dist: f64) -> f64 {
        self.sample(dist, &mut NumpyLegacy::seeded(5000))
    }

    pub(crate) fn check_drawable(&self, origin: &str, field: &str) -> Result<(), ProblemError> {
        let finite = |x: f64| x.is_finite() && x >= 0.0;
        let ok = match *self {
            Duration::Fixed { seconds } | Duration::PlusDistance { seconds } => finite(seconds),
            Duration::Normal { mean, sd, min } => {
                mean.is_finite() && finite(sd) && min.is_none_or(finite)
            }
            Duration::Beta { .. } | Duration::Uniform { .. } => {
                return Err(invalid(
                    origin,
                    field,
                    "this command's duration must be fixed, plus_distance or normal",
                ));
            }
        };
        if ok {
            Ok(())
        } else {
            Err(invalid(origin, field, "durations must be finite and not negative"))
        }
    }
}

/// One of the reference's `DURATION` tables.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DurationTable {
    /// `lookupDB` (no command of the domain uses it).
    pub lookup_db: Option<Duration>,
    /// `wrap`.
    pub wrap: Duration,
    /// `pickup`.
    pub pickup: Duration,
    /// `putdown`.
    pub putdown: Duration,
    /// `loadMachine`.
    pub load_machine: Duration,
    /// `moveRobot`.
    pub move_robot: Duration,
    /// `acquireRobot`.
    pub acquire_robot: Duration,
    /// `freeRobot`.
    pub free_robot: Duration,
    /// `wait`.
    pub wait: Duration,
}

impl DurationTable {
    pub(crate) fn check(&self, origin: &str, table: &str) -> Result<(), ProblemError> {
        let entries = [
            ("wrap", &self.wrap),
            ("pickup", &self.pickup),
            ("putdown", &self.putdown),
            ("load_machine", &self.load_machine),
            ("move_robot", &self.move_robot),
            ("acquire_robot", &self.acquire_robot),
            ("free_robot", &self.free_robot),
            ("wait", &self.wait),
        ];
        for (name, d) in entries {
            d.check_drawable(origin, &format!("durations.{table}.{name}"))?;
        }
        Ok(())
    }
}

/// Both tables: the reference runs in its `Counter` clock mode, where
/// `COUNTER` gives both the simulated time and the booked cost; `TIME` is
/// for its wall-clock mode only (kept, not used).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Durations {
    /// `DURATION.COUNTER`.
    pub counter: DurationTable,
    /// `DURATION.TIME`.
    pub time: DurationTable,
}
