//! Durations and speeds: log-normal, with a conjugate Normal-inverse-χ²
//! prior on (μ, σ²) of the logarithm: `weight` pseudo-observations at the
//! declared value, whose spread (σ of the log) is the declared prior
//! spread. The fitted median is e^μ; the interval is that of the median
//! (Student's t on μ); the fitted spread is the posterior σ.

use crate::special::t975;

/// A fitted duration or speed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LogNormalFit {
    /// Posterior median, e^μ.
    pub median: f64,
    /// Posterior mean of one draw, e^(μ + σ²/2).
    pub mean: f64,
    /// σ of the logarithm.
    pub spread: f64,
    /// 95 % credible interval of the median.
    pub interval: (f64, f64),
    /// Observations behind it.
    pub observations: usize,
    /// What they count for (their weights summed).
    pub weight: f64,
}

/// The posterior of a positive quantity with prior median `prior`, prior
/// spread `spread` and `weight` pseudo-observations, after `values` (those
/// not finite and positive are skipped).
#[cfg(test)]
pub fn fit(prior: f64, spread: f64, weight: f64, values: &[f64]) -> LogNormalFit {
    let weighed: Vec<(f64, f64)> = values.iter().map(|&v| (v, 1.0)).collect();
    fit_weighed(prior, spread, weight, &weighed)
}

/// [`fit`] with each value counted with its weight, `(value, weight)`: a
/// weight of 1 is one observation (a sum of weights 1 is the same
/// arithmetic, bit for bit, as a count).
pub fn fit_weighed(prior: f64, spread: f64, weight: f64, values: &[(f64, f64)]) -> LogNormalFit {
    let logs: Vec<(f64, f64)> = values
        .iter()
        .filter(|(v, w)| v.is_finite() && *v > 0.0 && *w > 0.0)
        .map(|&(v, w)| (v.ln(), w))
        .collect();
    let n: f64 = logs.iter().map(|(_, w)| w).sum();
    let mu0 = prior.ln();
    let (kappa0, nu0) = (weight, weight);
    let mean = if logs.is_empty() { mu0 } else { logs.iter().map(|(y, w)| w * y).sum::<f64>() / n };
    let ss: f64 = logs.iter().map(|(y, w)| w * (y - mean).powi(2)).sum();
    let kappa = kappa0 + n;
    let mu = (kappa0 * mu0 + n * mean) / kappa;
    let nu = nu0 + n;
    let var = (nu0 * spread * spread + ss + kappa0 * n * (mean - mu0).powi(2) / kappa) / nu;
    let sigma = var.sqrt();
    let half = t975(nu) * sigma / kappa.sqrt();
    LogNormalFit {
        median: mu.exp(),
        mean: (mu + var / 2.0).exp(),
        spread: sigma,
        interval: ((mu - half).exp(), (mu + half).exp()),
        observations: logs.len(),
        weight: n,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn without_data_the_prior_stands() {
        let f = fit(14.0, 0.2, 10.0, &[]);
        assert!((f.median - 14.0).abs() < 1e-12);
        assert!((f.spread - 0.2).abs() < 1e-12);
        assert!(f.interval.0 < 14.0 && 14.0 < f.interval.1);
    }

    #[test]
    fn one_observation_weighs_one_eleventh_against_ten() {
        let f = fit(10.0, 0.2, 10.0, &[20.0]);
        let expect = (10f64.ln() * 10.0 + 20f64.ln()) / 11.0;
        assert!((f.median.ln() - expect).abs() < 1e-12);
        assert!(f.median < 11.0);
    }

    #[test]
    fn many_observations_move_to_the_data_and_the_interval_shrinks() {
        // The truth: 20 s with a spread of about 5 %; the expert said 14.
        let data: Vec<f64> =
            (0..1000).map(|i| 20.0 * (0.05 * ((i % 21) as f64 - 10.0) / 6.0).exp()).collect();
        let few = fit(14.0, 0.2, 10.0, &data[..3]);
        let many = fit(14.0, 0.2, 10.0, &data);
        assert!((many.median - 20.0).abs() < 0.3, "{}", many.median);
        assert!(few.median < 16.5, "{}", few.median);
        assert!(many.spread < 0.1, "{}", many.spread);
        let width = |f: LogNormalFit| f.interval.1 - f.interval.0;
        assert!(width(many) < width(few) / 5.0);
        assert!(many.interval.0 < many.median && many.median < many.interval.1);
        assert_eq!(many.observations, 1000);
    }

    #[test]
    fn nonsense_values_are_skipped() {
        let f = fit(5.0, 0.2, 10.0, &[0.0, -1.0, f64::NAN, f64::INFINITY]);
        assert_eq!(f.observations, 0);
        assert!((f.median - 5.0).abs() < 1e-12);
    }

    #[test]
    fn the_mean_exceeds_the_median_by_the_spread() {
        let f = fit(5.0, 0.3, 10.0, &[]);
        assert!((f.mean / f.median - (0.045f64).exp()).abs() < 1e-12);
    }
}
