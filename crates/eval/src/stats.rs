//! Means and their 95 % intervals (of whatever values are given: the
//! summary gives the scenarios' means, see [`crate::cluster`]).
//!
//! The interval reported as `ci95` is Student's t: mean ± t(0.975, n-1) ·
//! s/√n. It needs no seed and is symmetric, so one half-width describes it;
//! over the scenarios of an evaluation the mean is close to normal even
//! though single utilities are skewed. Beside it a seeded percentile
//! bootstrap (2,000 resamples) is given as a check that does not lean on
//! normality; it is deterministic for its seed.

use crate::plan::mix;
use serde::{Deserialize, Serialize};

/// Confidence level of every interval.
pub const LEVEL: f64 = 0.95;

/// Resamples of the bootstrap.
pub const RESAMPLES: usize = 2_000;

/// A mean and its 95 % intervals.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Estimate {
    /// The sample mean.
    pub mean: f64,
    /// Half-width of Student's t interval (none below two values).
    pub ci95: Option<f64>,
    /// The t interval's ends.
    pub low: Option<f64>,
    /// The t interval's upper end.
    pub high: Option<f64>,
    /// The seeded percentile bootstrap interval.
    pub bootstrap95: Option<[f64; 2]>,
}

/// Sum in the order given (callers sort first: float sums depend on order).
pub fn mean(xs: &[f64]) -> f64 {
    if xs.is_empty() {
        return 0.0;
    }
    xs.iter().sum::<f64>() / xs.len() as f64
}

/// The sample standard deviation (n - 1 in the denominator).
pub fn std_dev(xs: &[f64]) -> f64 {
    if xs.len() < 2 {
        return 0.0;
    }
    let m = mean(xs);
    (xs.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (xs.len() - 1) as f64).sqrt()
}

/// `ln Γ(x)` for `x > 0` (Lanczos, g = 7, nine terms: about 15 digits).
fn ln_gamma(x: f64) -> f64 {
    const G: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // Reflection keeps the series in its accurate range.
        let pi = std::f64::consts::PI;
        return (pi / (pi * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = G[0];
    let t = x + 7.5;
    for (i, g) in G.iter().enumerate().skip(1) {
        a += g / (x + i as f64);
    }
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

/// The continued fraction of the incomplete beta function (modified Lentz).
fn beta_cf(a: f64, b: f64, x: f64) -> f64 {
    const TINY: f64 = 1e-300;
    let (qab, qap, qam) = (a + b, a + 1.0, a - 1.0);
    let fix = |v: f64| if v.abs() < TINY { TINY } else { v };
    let mut c = 1.0;
    let mut d = 1.0 / fix(1.0 - qab * x / qap);
    let mut h = d;
    for m in 1..=500 {
        let m = f64::from(m);
        let m2 = 2.0 * m;
        let aa = m * (b - m) * x / ((qam + m2) * (a + m2));
        d = 1.0 / fix(1.0 + aa * d);
        c = fix(1.0 + aa / c);
        h *= d * c;
        let aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
        d = 1.0 / fix(1.0 + aa * d);
        c = fix(1.0 + aa / c);
        let step = d * c;
        h *= step;
        if (step - 1.0).abs() < 1e-15 {
            break;
        }
    }
    h
}

/// The regularised incomplete beta function `I_x(a, b)` (the calibrate
/// crate's Beta posteriors use it too).
pub fn inc_beta(a: f64, b: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let front =
        (ln_gamma(a + b) - ln_gamma(a) - ln_gamma(b) + a * x.ln() + b * (1.0 - x).ln()).exp();
    if x < (a + 1.0) / (a + b + 2.0) {
        front * beta_cf(a, b, x) / a
    } else {
        1.0 - front * beta_cf(b, a, 1.0 - x) / b
    }
}

/// `P(|T| > t)` for Student's t with `df` degrees of freedom.
fn two_sided_tail(t: f64, df: f64) -> f64 {
    inc_beta(df / 2.0, 0.5, df / (df + t * t))
}

/// The two-sided critical value: `P(|T| > t) = 1 - level` (bisection).
pub fn t_critical(df: f64, level: f64) -> f64 {
    let alpha = 1.0 - level;
    let (mut lo, mut hi) = (0.0_f64, 1e4_f64);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if two_sided_tail(mid, df) > alpha {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Half-width of the t interval of the mean of `xs` (none below two values).
pub fn t_half_width(xs: &[f64]) -> Option<f64> {
    if xs.len() < 2 {
        return None;
    }
    let n = xs.len() as f64;
    Some(t_critical(n - 1.0, LEVEL) * std_dev(xs) / n.sqrt())
}

/// A small generator for the bootstrap (SplitMix64: fast, and fixed here
/// so that the numbers do not move with another crate's generator).
struct SplitMix(u64);

impl SplitMix {
    fn below(&mut self, n: usize) -> usize {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        // Multiply-shift: unbiased enough for n far below 2^32.
        ((u128::from(mix(self.0)) * n as u128) >> 64) as usize
    }
}

/// The percentile bootstrap interval of the mean of `xs`, from `resamples`
/// resamples drawn with `seed` (none for no values).
pub fn bootstrap(xs: &[f64], seed: u64, resamples: usize) -> Option<[f64; 2]> {
    if xs.is_empty() || resamples == 0 {
        return None;
    }
    let mut rng = SplitMix(seed);
    let mut means: Vec<f64> = (0..resamples)
        .map(|_| {
            let s: f64 = (0..xs.len()).map(|_| xs[rng.below(xs.len())]).sum();
            s / xs.len() as f64
        })
        .collect();
    means.sort_by(f64::total_cmp);
    let at = |q: f64| means[((q * resamples as f64).floor() as usize).min(resamples - 1)];
    let tail = (1.0 - LEVEL) / 2.0;
    Some([at(tail), at(1.0 - tail)])
}

/// The mean of `xs` with both intervals.
pub fn estimate(xs: &[f64], seed: u64) -> Estimate {
    let m = mean(xs);
    let h = t_half_width(xs);
    Estimate {
        mean: m,
        ci95: h,
        low: h.map(|h| m - h),
        high: h.map(|h| m + h),
        bootstrap95: bootstrap(xs, seed, RESAMPLES),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn critical_values_match_the_tables() {
        for (df, want) in [
            (1.0, 12.706_204_736),
            (2.0, 4.302_652_730),
            (10.0, 2.228_138_852),
            (29.0, 2.045_229_642),
            (59.0, 2.000_995_378),
            (1e6, 1.959_966_),
        ] {
            let t = t_critical(df, 0.95);
            assert!((t - want).abs() < 1e-5, "df {df}: {t} vs {want}");
        }
    }

    #[test]
    fn the_interval_of_a_known_sample() {
        // 1..=10: mean 5.5, s = 3.02765, t(9) = 2.262157: half-width 2.165851.
        let xs: Vec<f64> = (1..=10).map(f64::from).collect();
        let e = estimate(&xs, 1);
        assert_eq!(e.mean, 5.5);
        let h = e.ci95.expect("ten values");
        assert!((h - 2.165_851).abs() < 1e-5, "{h}");
        assert!((e.low.expect("low") - (5.5 - h)).abs() < 1e-12);
        let [lo, hi] = e.bootstrap95.expect("bootstrap");
        assert!(lo < 5.5 && 5.5 < hi && lo > 3.0 && hi < 8.0, "{lo} {hi}");
        assert_eq!(t_half_width(&[1.0]), None);
        assert_eq!(t_half_width(&[2.0, 2.0, 2.0]), Some(0.0));
    }

    #[test]
    fn the_bootstrap_is_deterministic_per_seed() {
        let xs: Vec<f64> = (0..50).map(|i| f64::from(i * i % 17) - 3.5).collect();
        let a = bootstrap(&xs, 42, RESAMPLES);
        assert_eq!(a, bootstrap(&xs, 42, RESAMPLES), "the same seed, the same interval");
        assert_ne!(a, bootstrap(&xs, 43, RESAMPLES), "another seed, other resamples");
        assert_eq!(bootstrap(&[], 42, RESAMPLES), None);
        assert_eq!(bootstrap(&[3.0], 42, RESAMPLES), Some([3.0, 3.0]));
    }
}
