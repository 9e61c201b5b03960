//! Utility functions as values: what a rollout or a run is worth.

use crate::time::{Cost, Seconds};
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// A utility function the planner maximises and the actor reports.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Utility {
    /// Which function.
    pub kind: UtilityKind,
    /// What a failed run is worth.
    #[serde(default)]
    pub on_failure: OnFailure,
}

/// The utility functions of the reference code and the paper.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum UtilityKind {
    /// 1 / total cost (the reference's `e1*e2/(e1+e2)` composition); 0 on failure.
    Efficiency,
    /// 1 on success, 0 on failure.
    SuccessRatio,
    /// The paper's Eq. 1: `sum R(o_i) * (c1 + c2 * exp(-k * C_i))`.
    DecayedReward(Decay),
}

/// The constants of the paper's time-decayed reward (not published: settings).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Decay {
    /// Constant share of a reward.
    pub c1: f64,
    /// Decaying share of a reward (`c1 + c2 = 1`).
    pub c2: f64,
    /// Decay per second of cumulative cost.
    pub k: f64,
    /// Time limit: rewards after it do not count and rollouts stop there.
    pub eta: Seconds,
}

/// Whether a failed run keeps what it earned before failing.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum OnFailure {
    /// The paper's change: a failed rollout keeps the rewards already earned.
    #[default]
    KeepEarned,
    /// The 2021 code: a failed rollout scores 0.
    Zero,
}

/// A utility setting that makes no sense.
#[derive(Debug, Error, PartialEq)]
pub enum UtilityError {
    /// c1 and c2 must add up to 1.
    #[error("decayed reward: c1 + c2 must be 1, got c1 = {c1}, c2 = {c2}")]
    Shares { c1: f64, c2: f64 },
    /// A constant is negative or not a number.
    #[error("decayed reward: {name} must be a finite number >= 0, got {value}")]
    Negative { name: &'static str, value: f64 },
}

/// Efficiency of a run that cost nothing would be infinite; costs below this
/// count as this much.
pub const MIN_COST: f64 = 1e-3;

impl Utility {
    /// Efficiency (1/cost), failures score 0.
    pub fn efficiency() -> Utility {
        Utility { kind: UtilityKind::Efficiency, on_failure: OnFailure::Zero }
    }

    /// Success ratio.
    pub fn success_ratio() -> Utility {
        Utility { kind: UtilityKind::SuccessRatio, on_failure: OnFailure::Zero }
    }

    /// The paper's decayed reward, checked; failures keep what they earned.
    pub fn decayed(decay: Decay) -> Result<Utility, UtilityError> {
        for (name, value) in
            [("c1", decay.c1), ("c2", decay.c2), ("k", decay.k), ("eta", decay.eta.0)]
        {
            let fine = value >= 0.0 && (value.is_finite() || name == "eta");
            if !fine {
                return Err(UtilityError::Negative { name, value });
            }
        }
        if (decay.c1 + decay.c2 - 1.0).abs() > 1e-9 {
            return Err(UtilityError::Shares { c1: decay.c1, c2: decay.c2 });
        }
        Ok(Utility { kind: UtilityKind::DecayedReward(decay), on_failure: OnFailure::KeepEarned })
    }

    /// The same function with another failure rule.
    pub fn with_failure(self, on_failure: OnFailure) -> Utility {
        Utility { on_failure, ..self }
    }

    /// The time limit η, if the function has one.
    pub fn time_limit(&self) -> Option<Seconds> {
        match &self.kind {
            UtilityKind::DecayedReward(d) => Some(d.eta),
            _ => None,
        }
    }

    /// Book a command that ended at `time` (since the root task started).
    pub fn book(&self, earned: &mut Earned, cost: Cost, reward: f64, time: Seconds) {
        earned.cost += cost;
        if reward == 0.0 {
            return;
        }
        earned.raw += reward;
        if let UtilityKind::DecayedReward(d) = &self.kind {
            if time.0 <= d.eta.0 {
                earned.decayed += reward * (d.c1 + d.c2 * (-d.k * time.0).exp());
            }
        }
    }

    /// What a run is worth, given what it earned and whether it succeeded.
    pub fn value(&self, earned: &Earned, success: bool) -> f64 {
        match &self.kind {
            UtilityKind::Efficiency if success => 1.0 / earned.cost.0.max(MIN_COST),
            UtilityKind::SuccessRatio if success => 1.0,
            UtilityKind::Efficiency | UtilityKind::SuccessRatio => 0.0,
            UtilityKind::DecayedReward(_) => {
                if success || self.on_failure == OnFailure::KeepEarned {
                    earned.decayed
                } else {
                    0.0
                }
            }
        }
    }
}

impl Utility {
    /// What a run cut off at the depth limit is worth with heuristic `h`,
    /// combined as the reference combines utilities: efficiency by
    /// `e (+) h = e h / (e + h)` (`h` alone before any cost, and so 0 with
    /// a zero heuristic: a cut is no success), success ratio by product
    /// (every command so far succeeded, so `1 x h = h`), the decayed reward
    /// by adding `h` to what was earned.
    pub fn value_with_heuristic(&self, earned: &Earned, h: f64) -> f64 {
        match &self.kind {
            UtilityKind::Efficiency if h > 0.0 => {
                if earned.cost.0 <= 0.0 {
                    h
                } else {
                    let e = 1.0 / earned.cost.0.max(MIN_COST);
                    e * h / (e + h)
                }
            }
            UtilityKind::Efficiency => 0.0,
            UtilityKind::SuccessRatio => h,
            UtilityKind::DecayedReward(_) => self.value(earned, true) + h,
        }
    }
}

/// What a run has earned so far.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Earned {
    /// Sum of command costs.
    pub cost: Cost,
    /// Sum of rewards, undecayed.
    pub raw: f64,
    /// Sum of decayed rewards (Eq. 1), within the time limit.
    pub decayed: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn decay() -> Decay {
        Decay { c1: 0.4, c2: 0.6, k: 0.01, eta: Seconds(100.0) }
    }

    #[test]
    fn a_cut_with_a_zero_heuristic_is_worth_nothing_under_efficiency() {
        let u = Utility::efficiency();
        let mut earned = Earned::default();
        u.book(&mut earned, Seconds(10.0), 0.0, Seconds(10.0));
        assert_eq!(u.value_with_heuristic(&earned, 0.0), 0.0, "e (+) 0 = 0, not 1/cost");
        // 1/10 (+) 1/10 = 1/20: the heuristic stands for the rest's cost.
        assert!((u.value_with_heuristic(&earned, 0.1) - 0.05).abs() < 1e-12);
        assert_eq!(u.value_with_heuristic(&Earned::default(), 0.25), 0.25, "h alone");
        assert_eq!(u.value(&earned, true), 0.1, "a finished run is still 1/cost");
    }

    #[test]
    fn a_cut_under_success_ratio_is_worth_the_heuristic_alone() {
        let u = Utility::success_ratio();
        let mut earned = Earned::default();
        u.book(&mut earned, Seconds(10.0), 0.0, Seconds(10.0));
        // The reference combines success ratios by product: 1 x h = h.
        assert_eq!(u.value_with_heuristic(&earned, 0.0), 0.0, "a cut with h = 0 is no success");
        assert_eq!(u.value_with_heuristic(&earned, 1.0), 1.0, "1 x 1, not 1 + 1");
        assert_eq!(u.value_with_heuristic(&earned, 0.4), 0.4, "1 x 0.4");
        assert_eq!(u.value(&earned, true), 1.0, "a finished run is still 1");
    }

    #[test]
    fn efficiency_is_one_over_total_cost_and_zero_on_failure() {
        let u = Utility::efficiency();
        let mut e = Earned::default();
        u.book(&mut e, Seconds(2.0), 0.0, Seconds(2.0));
        u.book(&mut e, Seconds(3.0), 0.0, Seconds(5.0));
        // 1/2 (+) 1/3 = (1/6)/(5/6) = 1/5
        assert!((u.value(&e, true) - 0.2).abs() < 1e-12);
        assert_eq!(u.value(&e, false), 0.0);
    }

    #[test]
    fn decayed_reward_follows_eq1_and_the_failure_rule() {
        let u = Utility::decayed(decay()).expect("valid constants");
        let mut e = Earned::default();
        u.book(&mut e, Seconds(10.0), 5.0, Seconds(10.0));
        u.book(&mut e, Seconds(20.0), 0.0, Seconds(30.0));
        u.book(&mut e, Seconds(20.0), 2.0, Seconds(50.0));
        let want = 5.0 * (0.4 + 0.6 * (-0.1f64).exp()) + 2.0 * (0.4 + 0.6 * (-0.5f64).exp());
        assert!((u.value(&e, true) - want).abs() < 1e-12);
        assert!((u.value(&e, false) - want).abs() < 1e-12, "paper: failure keeps what was earned");
        let zero = u.clone().with_failure(OnFailure::Zero);
        assert_eq!(zero.value(&e, false), 0.0);
        // Past the time limit nothing more counts.
        u.book(&mut e, Seconds(60.0), 9.0, Seconds(110.0));
        assert!((u.value(&e, true) - want).abs() < 1e-12);
        assert_eq!(e.raw, 16.0);
    }

    #[test]
    fn bad_constants_are_named() {
        let bad = Decay { c1: 0.5, c2: 0.6, ..decay() };
        assert_eq!(Utility::decayed(bad), Err(UtilityError::Shares { c1: 0.5, c2: 0.6 }));
        let neg = Decay { k: -1.0, ..decay() };
        assert!(matches!(Utility::decayed(neg), Err(UtilityError::Negative { name: "k", .. })));
    }
}
