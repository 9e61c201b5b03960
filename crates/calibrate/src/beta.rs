//! Probabilities: a Beta prior centred on the declared value, with a weight
//! of pseudo-observations, updated by trials.
//!
//! A trial whose chance the model gives as the estimate itself (factor 1)
//! updates the Beta exactly (conjugate). A trial whose chance is a known
//! factor times the estimate (a grasp without a fine pose estimate: half
//! the object's chance) has no conjugate update; then the posterior is
//! worked out on a grid of [`GRID`] cells over [0, 1] (the prior's mass per
//! cell times the likelihood at its centre).

use crate::special::{beta_quantile, inc_beta};

/// Pseudo-counts below this are raised to it, so that a prior of exactly 0
/// or 1 still makes a proper Beta (the posterior mean moves by < 1e-6).
const MIN_PSEUDO: f64 = 1e-6;

/// Cells of the grid posterior.
pub const GRID: usize = 4000;

/// A fitted probability.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BetaFit {
    /// Posterior mean.
    pub mean: f64,
    /// 95 % credible interval (2.5 % and 97.5 % quantiles).
    pub interval: (f64, f64),
    /// Trials behind it.
    pub trials: usize,
}

/// Trials of one factor: `successes` of `trials`, each counted with its
/// weight (1 offline; less for older evidence online).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trials {
    /// The model's factor on the estimate.
    pub factor: f64,
    /// Successes, weighed.
    pub successes: f64,
    /// Trials, weighed.
    pub trials: f64,
    /// Trials, counted.
    pub count: usize,
}

/// The posterior of a probability with prior mean `prior` and `weight`
/// pseudo-observations, after `groups` of trials.
pub fn fit(prior: f64, weight: f64, groups: &[Trials]) -> BetaFit {
    let a = (weight * prior).max(MIN_PSEUDO);
    let b = (weight * (1.0 - prior)).max(MIN_PSEUDO);
    let trials = groups.iter().map(|g| g.count).sum();
    if groups.iter().all(|g| g.factor >= 1.0) {
        let k: f64 = groups.iter().map(|g| g.successes).sum();
        let n: f64 = groups.iter().map(|g| g.trials).sum();
        let (a, b) = (a + k, b + (n - k));
        let interval = (beta_quantile(a, b, 0.025), beta_quantile(a, b, 0.975));
        return BetaFit { mean: a / (a + b), interval, trials };
    }
    grid(a, b, groups, trials)
}

fn grid(a: f64, b: f64, groups: &[Trials], trials: usize) -> BetaFit {
    let n = GRID;
    let edge = |i: usize| i as f64 / n as f64;
    let cdf: Vec<f64> = (0..=n).map(|i| inc_beta(a, b, edge(i))).collect();
    let centre = |i: usize| (i as f64 + 0.5) / n as f64;
    let log_lik: Vec<f64> = (0..n)
        .map(|i| {
            let p = centre(i);
            groups
                .iter()
                .map(|g| {
                    let q = (g.factor * p).clamp(1e-300, 1.0);
                    let fails = g.trials - g.successes;
                    g.successes * q.ln() + if fails > 0.0 { fails * (-q).ln_1p() } else { 0.0 }
                })
                .sum()
        })
        .collect();
    let top = log_lik.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mass: Vec<f64> =
        (0..n).map(|i| (cdf[i + 1] - cdf[i]).max(0.0) * (log_lik[i] - top).exp()).collect();
    let total: f64 = mass.iter().sum();
    let mean = (0..n).map(|i| mass[i] * centre(i)).sum::<f64>() / total;
    let quantile = |q: f64| {
        let mut acc = 0.0;
        for (i, m) in mass.iter().enumerate() {
            let next = acc + m / total;
            if next >= q {
                let within = if *m > 0.0 { (q - acc) / (m / total) } else { 0.5 };
                return edge(i) + within / n as f64;
            }
            acc = next;
        }
        1.0
    };
    BetaFit { mean, interval: (quantile(0.025), quantile(0.975)), trials }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ones(successes: usize, trials: usize) -> Vec<Trials> {
        vec![group(1.0, successes, trials)]
    }

    fn group(factor: f64, successes: usize, trials: usize) -> Trials {
        Trials { factor, successes: successes as f64, trials: trials as f64, count: trials }
    }

    #[test]
    fn without_trials_the_prior_stands() {
        let f = fit(0.9, 10.0, &[]);
        assert!((f.mean - 0.9).abs() < 1e-12);
        assert!(f.interval.0 < 0.9 && 0.9 < f.interval.1);
        assert_eq!(f.trials, 0);
    }

    #[test]
    fn the_update_is_conjugate() {
        // Beta(9, 1) after 3 of 6: Beta(12, 4), mean 0.75.
        let f = fit(0.9, 10.0, &ones(3, 6));
        assert!((f.mean - 0.75).abs() < 1e-12, "{}", f.mean);
    }

    #[test]
    fn few_trials_move_a_little_many_move_to_the_data() {
        // The truth: half the grasps work; the expert said 0.9.
        let few = fit(0.9, 10.0, &ones(1, 2));
        assert!(few.mean > 0.8, "{}", few.mean);
        let many = fit(0.9, 10.0, &ones(500, 1000));
        assert!((many.mean - 0.5).abs() < 0.01, "{}", many.mean);
        // The interval shrinks with the trials and holds the data.
        let width = |f: BetaFit| f.interval.1 - f.interval.0;
        assert!(width(many) < width(few) / 4.0);
        assert!(many.interval.0 < 0.5 && 0.5 < many.interval.1);
    }

    #[test]
    fn the_weight_is_the_prior_pseudo_observations() {
        // 10 trials against a weight of 10: half way; against 90: a tenth.
        let even = fit(0.9, 10.0, &ones(5, 10));
        assert!((even.mean - 0.7).abs() < 1e-12, "{}", even.mean);
        let heavy = fit(0.9, 90.0, &ones(5, 10));
        assert!((heavy.mean - 0.86).abs() < 1e-12, "{}", heavy.mean);
    }

    #[test]
    fn the_grid_agrees_with_the_conjugate_update() {
        // A factor just under 1 goes by the grid; it must land where the
        // exact update does.
        let exact = fit(0.8, 10.0, &ones(30, 40));
        let g = fit(0.8, 10.0, &[group(1.0 - 1e-12, 30, 40)]);
        assert!((exact.mean - g.mean).abs() < 1e-3, "{} {}", exact.mean, g.mean);
        assert!((exact.interval.0 - g.interval.0).abs() < 2e-3);
        assert!((exact.interval.1 - g.interval.1).abs() < 2e-3);
    }

    #[test]
    fn a_known_factor_is_divided_out() {
        // Trials at half the chance: 400 of 1000 say the estimate is 0.8.
        let f = fit(0.5, 10.0, &[group(0.5, 400, 1000)]);
        assert!((f.mean - 0.8).abs() < 0.02, "{}", f.mean);
    }

    #[test]
    fn priors_at_the_ends_stay_proper() {
        let f = fit(1.0, 10.0, &ones(2, 4));
        assert!(f.mean < 1.0 && f.mean > 0.7, "{}", f.mean);
        let f = fit(0.0, 10.0, &ones(0, 4));
        assert!(f.mean < 1e-5, "{}", f.mean);
    }
}
