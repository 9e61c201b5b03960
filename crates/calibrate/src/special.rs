//! The quantiles the posteriors need, from the special functions of the
//! evaluation's statistics (`rae_eval::stats`: one implementation).

pub use rae_eval::stats::inc_beta;

/// The `q` quantile of Beta(a, b), by bisection (to 1e-12).
pub fn beta_quantile(a: f64, b: f64, q: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if inc_beta(a, b, mid) < q {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Student's t quantile at 0.975 with `nu` degrees of freedom.
pub fn t975(nu: f64) -> f64 {
    rae_eval::stats::t_critical(nu, 0.95)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn beta_quantiles_invert_closed_forms() {
        // Beta(2, 1) has F(x) = x^2; Beta(1, 3) has 1 - (1-x)^3.
        assert!((beta_quantile(2.0, 1.0, 0.25) - 0.5).abs() < 1e-9);
        let q = beta_quantile(1.0, 3.0, 0.875);
        assert!((q - 0.5).abs() < 1e-9, "{q}");
    }

    #[test]
    fn t_quantiles_match_tables() {
        for (nu, t) in [(5.0, 2.5706), (10.0, 2.2281), (30.0, 2.0423), (1000.0, 1.9623)] {
            assert!((t975(nu) - t).abs() < 1e-3, "nu = {nu}: {}", t975(nu));
        }
    }
}
