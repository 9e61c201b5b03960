//! Enumerated command outcomes: every outcome a command model can sample,
//! with its probability ([`Domain::outcomes`]), and the checks that such a
//! list is a distribution and agrees with the model.
//!
//! Sampling ([`Domain::model`]) is what the planner's rollouts use; an
//! enumeration lets the exact optimum of a small decision be computed by
//! expectation instead (`upom::exact`), to measure the planner against it.

use crate::domain::{Domain, Sampled};
use crate::rng::Rng;
use serde::{Deserialize, Serialize};
use std::panic::{catch_unwind, AssertUnwindSafe};
use thiserror::Error;

/// How far the probabilities of one command's outcomes may add up away
/// from 1 (rounding of decimal probabilities, not a modelling slack).
pub const SUM_TOLERANCE: f64 = 1e-9;

/// One possible outcome of a command in a state, with its probability.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Branch<S> {
    /// How likely it is (the branches of one command add up to 1).
    pub probability: f64,
    /// What the model returns for it.
    pub outcome: Sampled,
    /// The state the model leaves for it.
    pub after: S,
}

impl<S> Branch<S> {
    /// The outcome `outcome` leaving `after`, with probability `probability`.
    pub fn new(probability: f64, outcome: Sampled, after: S) -> Branch<S> {
        Branch { probability, outcome, after }
    }
}

/// An enumeration that is no distribution, or that the model does not follow.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum OutcomesError {
    /// The list is empty: a command always ends somehow.
    #[error("no outcome listed")]
    Empty,
    /// A probability is not a number in [0, 1].
    #[error("outcome {index}: probability {value} is not in [0, 1]")]
    Probability {
        /// Index of the branch.
        index: usize,
        /// Its probability.
        value: f64,
    },
    /// The probabilities do not add up to 1.
    #[error("the probabilities add up to {sum}, not 1")]
    Sum {
        /// Their sum.
        sum: f64,
    },
    /// A cost is negative or not finite.
    #[error("outcome {index}: cost {value} s is not a finite number >= 0")]
    Cost {
        /// Index of the branch.
        index: usize,
        /// Its cost in seconds.
        value: f64,
    },
    /// `outcomes` panicked (the panic was caught).
    #[error("`outcomes` panicked: {message}")]
    Panicked {
        /// The panic message.
        message: String,
    },
    /// The model sampled an outcome (or a state after it) that no branch lists.
    #[error("the model sampled {sampled:?} leaving {after}, which no branch lists")]
    Unlisted {
        /// What it sampled.
        sampled: Sampled,
        /// The state it left (`Debug` form).
        after: String,
    },
    /// The model samples a branch far more or less often than its probability.
    #[error(
        "outcome {index}: the model sampled it {seen} times in {samples}, expected {expected:.1}"
    )]
    Frequency {
        /// Index of the (first equal) branch.
        index: usize,
        /// How often it was sampled.
        seen: u64,
        /// How often it should have been, on average.
        expected: f64,
        /// Samples drawn.
        samples: u64,
    },
}

/// Check that `branches` are a distribution: not empty, probabilities in
/// [0, 1] adding up to 1 within [`SUM_TOLERANCE`], costs finite and >= 0.
pub fn check_branches<S>(branches: &[Branch<S>]) -> Result<(), OutcomesError> {
    if branches.is_empty() {
        return Err(OutcomesError::Empty);
    }
    let mut sum = 0.0;
    for (index, b) in branches.iter().enumerate() {
        let value = b.probability;
        if !(0.0..=1.0).contains(&value) {
            return Err(OutcomesError::Probability { index, value });
        }
        let cost = b.outcome.cost.0;
        if !(cost.is_finite() && cost >= 0.0) {
            return Err(OutcomesError::Cost { index, value: cost });
        }
        sum += value;
    }
    if (sum - 1.0).abs() > SUM_TOLERANCE {
        return Err(OutcomesError::Sum { sum });
    }
    Ok(())
}

/// [`Domain::outcomes`] of `command` in `state`, checked with
/// [`check_branches`], with a panic caught: `Ok(None)` when the command
/// cannot enumerate its outcomes.
pub fn checked<D: Domain>(
    domain: &D,
    command: &D::Command,
    state: &D::State,
) -> Result<Option<Vec<Branch<D::State>>>, OutcomesError> {
    let listed = catch_unwind(AssertUnwindSafe(|| domain.outcomes(command, state)))
        .map_err(|p| OutcomesError::Panicked { message: panic_message(p.as_ref()) })?;
    match listed {
        Some(branches) => {
            check_branches(&branches)?;
            Ok(Some(branches))
        }
        None => Ok(None),
    }
}

/// Check that [`Domain::model`] follows [`Domain::outcomes`] for `command`
/// in `state`: `samples` draws from `rng`, each an outcome and a state some
/// branch lists, each branch drawn as often as its probability says within
/// five standard deviations (plus one draw). Branches listed twice count
/// together. `Ok(false)` when the command cannot enumerate its outcomes.
/// States are compared by their `Debug` form, which tells floats apart.
pub fn check_against_model<D: Domain>(
    domain: &D,
    command: &D::Command,
    state: &D::State,
    samples: u64,
    rng: &mut Rng,
) -> Result<bool, OutcomesError> {
    let Some(branches) = checked(domain, command, state)? else { return Ok(false) };
    // Equal branches merged: (outcome, state after, probability, first index).
    let mut kinds: Vec<(Sampled, String, f64, usize)> = Vec::new();
    for (i, b) in branches.iter().enumerate() {
        let after = format!("{:?}", b.after);
        match kinds.iter_mut().find(|k| k.0 == b.outcome && k.1 == after) {
            Some(k) => k.2 += b.probability,
            None => kinds.push((b.outcome, after, b.probability, i)),
        }
    }
    let mut seen = vec![0u64; kinds.len()];
    for _ in 0..samples {
        let mut s = state.clone();
        let sampled = domain.model(command, &mut s, rng);
        let after = format!("{s:?}");
        match kinds.iter().position(|k| k.0 == sampled && k.1 == after) {
            Some(k) => seen[k] += 1,
            None => return Err(OutcomesError::Unlisted { sampled, after }),
        }
    }
    let n = samples as f64;
    for (k, &count) in kinds.iter().zip(&seen) {
        let expected = n * k.2;
        let sd = (n * k.2 * (1.0 - k.2)).sqrt();
        if (count as f64 - expected).abs() > 5.0 * sd + 1.0 {
            return Err(OutcomesError::Frequency { index: k.3, seen: count, expected, samples });
        }
    }
    Ok(true)
}

fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    match p.downcast_ref::<&str>() {
        Some(s) => (*s).to_string(),
        None => p.downcast_ref::<String>().cloned().unwrap_or_else(|| "a non-text panic".into()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::domain::Method;

    /// A fair coin whose listing is as wrong as its `heads` and `cost` say.
    struct Coin {
        heads: f64,
        cost: f64,
        methods: Vec<Method<Coin>>,
    }

    impl Coin {
        fn new(heads: f64, cost: f64) -> Coin {
            Coin { heads, cost, methods: Vec::new() }
        }
    }

    impl Domain for Coin {
        type State = bool;
        type Task = ();
        type Command = ();
        type Params = ();
        type Observation = ();

        fn methods(&self) -> &[Method<Coin>] {
            &self.methods
        }

        fn model(&self, _: &(), s: &mut bool, rng: &mut Rng) -> Sampled {
            *s = rng.chance(0.5);
            Sampled::success(1.0)
        }

        fn outcomes(&self, _: &(), _: &bool) -> Option<Vec<Branch<bool>>> {
            if self.heads < 0.0 {
                return None;
            }
            let (heads, tails) = (self.heads, 1.0 - self.heads);
            let out = Sampled::success(self.cost);
            Some(vec![Branch::new(heads, out, true), Branch::new(tails, out, false)])
        }

        fn observe(&self, _: &mut bool, _: &()) {}
    }

    #[test]
    fn the_model_is_checked_against_its_listing() {
        let mut rng = Rng::seed(1);
        let check = |coin: Coin, rng: &mut Rng| check_against_model(&coin, &(), &false, 2000, rng);
        assert_eq!(check(Coin::new(0.5, 1.0), &mut rng), Ok(true));
        assert_eq!(check(Coin::new(-1.0, 1.0), &mut rng), Ok(false), "not enumerable");
        assert!(matches!(
            check(Coin::new(0.7, 1.0), &mut rng),
            Err(OutcomesError::Frequency { index: 0, .. })
        ));
        assert!(matches!(
            check(Coin::new(0.5, 2.0), &mut rng),
            Err(OutcomesError::Unlisted { .. })
        ));
        assert_eq!(
            checked(&Coin::new(0.5, -1.0), &(), &false),
            Err(OutcomesError::Cost { index: 0, value: -1.0 })
        );
    }

    fn b(p: f64, cost: f64) -> Branch<u8> {
        Branch::new(p, Sampled::success(cost), 0)
    }

    #[test]
    fn a_distribution_passes_and_each_defect_is_named() {
        assert_eq!(check_branches(&[b(0.25, 1.0), b(0.75, 2.0)]), Ok(()));
        assert_eq!(check_branches(&[b(0.1, 1.0), b(0.2, 1.0), b(0.7, 1.0)]), Ok(()), "rounding");
        assert_eq!(check_branches::<u8>(&[]), Err(OutcomesError::Empty));
        assert_eq!(
            check_branches(&[b(0.5, 1.0), b(0.6, 1.0)]),
            Err(OutcomesError::Sum { sum: 1.1 })
        );
        assert!(matches!(
            check_branches(&[b(1.5, 1.0), b(-0.5, 1.0)]),
            Err(OutcomesError::Probability { index: 0, .. })
        ));
        assert!(matches!(
            check_branches(&[b(f64::NAN, 1.0)]),
            Err(OutcomesError::Probability { index: 0, .. })
        ));
        assert!(matches!(
            check_branches(&[b(0.5, 1.0), b(0.5, f64::INFINITY)]),
            Err(OutcomesError::Cost { index: 1, .. })
        ));
    }
}
