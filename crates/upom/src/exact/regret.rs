//! The planner's regret against the exact optimum: how much expected
//! utility its choice gives away.

use super::{ExactAnswer, ExactError};
use crate::{plan, Answer, Decision, Settings};
use opmodel::{Domain, Utility};
use serde::{Deserialize, Serialize};

/// The regret of a planner answer: the best exact value minus the exact
/// value of the candidate it chose (0 for an optimal choice), by `exact`,
/// computed for the same decision.
pub fn regret<D: Domain>(exact: &ExactAnswer<D>, answer: &Answer<D>) -> Result<f64, ExactError> {
    let same = answer.candidates.len() == exact.candidates.len()
        && answer.candidates.iter().zip(&exact.candidates).all(|(a, e)| a.instance == e.instance);
    if !same {
        return Err(ExactError::Mismatch(format!(
            "{} planner candidates, {} exact ones, or another order",
            answer.candidates.len(),
            exact.candidates.len()
        )));
    }
    let chosen = exact.candidates[answer.chosen_index].value;
    let top = exact.values().into_iter().fold(f64::NEG_INFINITY, f64::max);
    Ok(top - chosen)
}

/// The planner's regret on `decision`, one call per seed in `seeds` (the
/// rest of `settings` as given).
pub fn regret_samples<D: Domain>(
    domain: &D,
    utility: &Utility,
    decision: &Decision<D>,
    exact: &ExactAnswer<D>,
    settings: &Settings,
    seeds: &[u64],
) -> Result<Vec<f64>, ExactError> {
    seeds
        .iter()
        .map(|&seed| {
            let answer = plan(domain, utility, decision, &settings.clone().with_seed(seed))?;
            regret(exact, &answer)
        })
        .collect()
}

/// Mean regret at one rollout budget, over decisions and seeds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RegretRow {
    /// Rollouts per planner call.
    pub rollouts: u32,
    /// Mean regret over every call.
    pub mean_regret: f64,
    /// Its standard error (sample standard deviation over the square root
    /// of the number of calls; 0 for a single call).
    pub se: f64,
    /// Decisions (problem instances) the calls were spread over.
    pub instances: usize,
    /// Planner calls.
    pub samples: usize,
}

impl RegretRow {
    /// The row of `samples` (regrets of calls with `rollouts` rollouts, over
    /// `instances` decisions).
    pub fn new(rollouts: u32, instances: usize, samples: &[f64]) -> RegretRow {
        let n = samples.len();
        let mean = if n == 0 { 0.0 } else { samples.iter().sum::<f64>() / n as f64 };
        let se = if n < 2 {
            0.0
        } else {
            let var = samples.iter().map(|r| (r - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
            (var / n as f64).sqrt()
        };
        RegretRow { rollouts, mean_regret: mean, se, instances, samples: n }
    }
}

#[cfg(test)]
mod tests {
    use super::RegretRow;

    #[test]
    fn a_row_holds_the_mean_and_its_standard_error() {
        let row = RegretRow::new(10, 2, &[0.0, 1.0, 2.0, 3.0]);
        assert_eq!(row.mean_regret, 1.5);
        // Sample variance 5/3, over 4 calls.
        assert!((row.se - (5.0f64 / 3.0 / 4.0).sqrt()).abs() < 1e-15);
        assert_eq!((row.instances, row.samples), (2, 4));
        assert_eq!(RegretRow::new(10, 0, &[]).mean_regret, 0.0);
    }
}
