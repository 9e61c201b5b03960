//! Intervals over scenarios: the population an evaluation samples.
//!
//! The seeds of one generated scenario are not independent draws: the
//! scenario decides most of a run's utility (within-scenario correlation
//! about 0.9), so an interval that counts every run as independent is far
//! too narrow. Every interval here is over the scenarios: the t interval
//! of the scenarios' means (n_scenarios - 1 degrees of freedom) and, beside
//! it, a cluster bootstrap that resamples whole scenarios. Ratios (success,
//! retries per root, tools collected) have the cluster bootstrap only: a
//! Wilson interval would assume independent runs.

use crate::plan::mix;
use crate::stats::{self, Estimate, LEVEL};

/// The runs of one scenario, reduced to the sums a ratio needs.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Cluster {
    /// Sum of the numerator over the scenario's runs.
    pub y: f64,
    /// Sum of the denominator (runs, roots, tools) over them.
    pub x: f64,
}

/// Values grouped by scenario, in the order given: `key(i)` names the
/// scenario of value `i` (values of one scenario must be adjacent, as they
/// are in rows sorted by scenario).
pub fn groups<T>(items: &[T], scenario: impl Fn(&T) -> usize) -> Vec<&[T]> {
    let mut out = Vec::new();
    let mut start = 0;
    for i in 1..=items.len() {
        if i == items.len() || scenario(&items[i]) != scenario(&items[start]) {
            if i > start {
                out.push(&items[start..i]);
            }
            start = i;
        }
    }
    out
}

/// The mean of each group.
pub fn means(groups: &[Vec<f64>]) -> Vec<f64> {
    groups.iter().map(|g| stats::mean(g)).collect()
}

/// The mean over scenarios of per-scenario values, with the t interval of
/// the scenarios' means and beside it the bootstrap of those means, which
/// is the cluster bootstrap: a resample draws whole scenarios. With equal
/// seeds per scenario (as every plan has) the mean is the mean of all runs.
pub fn estimate(groups: &[Vec<f64>], seed: u64) -> Estimate {
    stats::estimate(&means(groups), seed)
}

/// The percentile cluster bootstrap of `Σy / Σx`: scenarios are drawn with
/// replacement, `resamples` times, from `seed` (none for no scenarios). A
/// resample whose denominators sum to 0 counts as ratio 0.
pub fn bootstrap(clusters: &[Cluster], seed: u64, resamples: usize) -> Option<[f64; 2]> {
    if clusters.is_empty() || resamples == 0 {
        return None;
    }
    let n = clusters.len();
    let mut state = mix(seed ^ 0xC1A5_7E55);
    let mut below = || {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        ((u128::from(mix(state)) * n as u128) >> 64) as usize
    };
    let mut ratios: Vec<f64> = (0..resamples)
        .map(|_| {
            let (mut y, mut x) = (0.0, 0.0);
            for _ in 0..n {
                let c = clusters[below()];
                y += c.y;
                x += c.x;
            }
            if x > 0.0 {
                y / x
            } else {
                0.0
            }
        })
        .collect();
    ratios.sort_by(f64::total_cmp);
    let at = |q: f64| ratios[((q * resamples as f64).floor() as usize).min(resamples - 1)];
    let tail = (1.0 - LEVEL) / 2.0;
    Some([at(tail), at(1.0 - tail)])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn groups_split_where_the_scenario_changes() {
        let xs = [(0, 1.0), (0, 2.0), (1, 3.0), (3, 4.0), (3, 5.0)];
        let g = groups(&xs, |x| x.0);
        assert_eq!(g.len(), 3);
        assert_eq!(g[0], &xs[0..2]);
        assert_eq!(g[2], &xs[3..5]);
        assert!(groups(&[] as &[(usize, f64)], |x| x.0).is_empty());
    }

    #[test]
    fn the_cluster_bootstrap_resamples_whole_scenarios() {
        // Two scenarios, each all successes or all failures: a resample
        // holds 0, 1 or 2 of the good one, so the ratio is 0, 1/2 or 1 only.
        let c = [Cluster { y: 3.0, x: 3.0 }, Cluster { y: 0.0, x: 3.0 }];
        let [lo, hi] = bootstrap(&c, 7, 2_000).expect("two scenarios");
        assert_eq!((lo, hi), (0.0, 1.0));
        assert_eq!(bootstrap(&c, 7, 2_000), bootstrap(&c, 7, 2_000), "seeded");
        assert_eq!(bootstrap(&[], 7, 2_000), None);
        // One scenario: nothing to resample but itself.
        assert_eq!(bootstrap(&c[..1], 7, 100), Some([1.0, 1.0]));
    }

    #[test]
    fn the_estimate_is_the_t_interval_of_the_scenario_means() {
        let g = vec![vec![1.0, 1.2, 0.8], vec![5.0, 5.0, 5.0], vec![3.0, 2.0, 4.0]];
        let e = estimate(&g, 3);
        // Means 1, 5, 3: mean 3, s = 2, t(2) = 4.302653: half-width 4.968.
        assert!((e.mean - 3.0).abs() < 1e-12);
        let h = e.ci95.expect("three scenarios");
        assert!((h - 4.302_653 * 2.0 / 3f64.sqrt()).abs() < 1e-5, "{h}");
        let [lo, hi] = e.bootstrap95.expect("bootstrap");
        assert!((1.0..=3.0).contains(&lo) && (3.0..=5.0).contains(&hi), "{lo} {hi}");
    }
}
