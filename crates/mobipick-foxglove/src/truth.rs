//! What the simulator knows and the robot does not: the true base pose and
//! where each object truly is, and its timeline over a run.

use mobipick::Pose;
use simrobot::{SimWorld, Whereabouts};

/// The world's truth at one moment.
#[derive(Clone, Debug, PartialEq)]
pub struct Truth {
    /// The true base pose.
    pub base: Pose,
    /// Where each object truly is, in the scenario's order.
    pub objects: Vec<Whereabouts>,
}

impl Truth {
    /// The truth of a simulated world now.
    pub fn of(world: &SimWorld) -> Truth {
        Truth { base: world.base, objects: world.objects.clone() }
    }
}

/// The truth over a run, kept only when it changes (a drive, a grasp, a
/// place, a person's doing): as many entries as the run has changes.
#[derive(Clone, Debug, Default)]
pub struct TruthLog {
    entries: Vec<(f64, Truth)>,
}

impl TruthLog {
    /// Note the truth at simulated time `t` (times never decrease).
    pub fn note(&mut self, t: f64, truth: Truth) {
        if self.entries.last().is_some_and(|(_, last)| *last == truth) {
            return;
        }
        self.entries.push((t, truth));
    }

    /// The truth at `t`: the last noted at or before it (the first one
    /// before anything was noted at all).
    pub fn at(&self, t: f64) -> Option<&Truth> {
        let k = self.entries.partition_point(|(at, _)| *at <= t);
        self.entries.get(k.saturating_sub(1)).map(|(_, tr)| tr)
    }

    /// How many changes were noted.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// Whether nothing was noted.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn truth(x: f64) -> Truth {
        Truth { base: Pose::new(x, 0.0, 0.0), objects: vec![Whereabouts::Gone] }
    }

    #[test]
    fn the_truth_at_a_time_is_the_last_change_before_it() {
        let mut log = TruthLog::default();
        assert!(log.at(3.0).is_none());
        log.note(0.0, truth(0.0));
        log.note(1.0, truth(0.0)); // unchanged: not kept
        log.note(2.0, truth(1.0));
        assert_eq!(log.len(), 2);
        assert_eq!(log.at(-1.0), Some(&truth(0.0)));
        assert_eq!(log.at(1.5), Some(&truth(0.0)));
        assert_eq!(log.at(2.0), Some(&truth(1.0)));
        assert_eq!(log.at(9.0), Some(&truth(1.0)));
    }
}
