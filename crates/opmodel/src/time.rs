//! One quantity of time everywhere: command costs, clocks, simulated time.

use serde::{Deserialize, Serialize};
use std::fmt;
use std::ops::{Add, AddAssign, Sub};

/// A duration or an instant, in seconds; also the unit of command cost.
#[derive(Clone, Copy, Debug, Default, PartialEq, PartialOrd, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Seconds(pub f64);

/// A command's cost is the time it takes.
pub type Cost = Seconds;

impl Seconds {
    /// Zero seconds.
    pub const ZERO: Seconds = Seconds(0.0);
    /// Later than any real instant; used for "no deadline".
    pub const NEVER: Seconds = Seconds(f64::INFINITY);

    /// The value in seconds.
    pub fn get(self) -> f64 {
        self.0
    }

    /// The larger of two instants.
    pub fn max(self, other: Seconds) -> Seconds {
        Seconds(self.0.max(other.0))
    }

    /// The smaller of two instants.
    pub fn min(self, other: Seconds) -> Seconds {
        Seconds(self.0.min(other.0))
    }
}

impl Add for Seconds {
    type Output = Seconds;
    fn add(self, rhs: Seconds) -> Seconds {
        Seconds(self.0 + rhs.0)
    }
}

impl AddAssign for Seconds {
    fn add_assign(&mut self, rhs: Seconds) {
        self.0 += rhs.0;
    }
}

impl Sub for Seconds {
    type Output = Seconds;
    fn sub(self, rhs: Seconds) -> Seconds {
        Seconds(self.0 - rhs.0)
    }
}

impl fmt::Display for Seconds {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.pad(&format!("{:.2}s", self.0))
    }
}
