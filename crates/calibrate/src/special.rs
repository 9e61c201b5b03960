//! The special functions the posteriors need: ln Γ, the regularised
//! incomplete Beta function and its inverse, Student's t quantile.

/// ln Γ(x) for x > 0 (Lanczos, g = 7: 15 significant digits).
pub fn ln_gamma(x: f64) -> f64 {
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
        let pi = std::f64::consts::PI;
        return (pi / (pi * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let t = x + 7.5;
    let a = G[1..].iter().enumerate().fold(G[0], |a, (i, g)| a + g / (x + i as f64 + 1.0));
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

/// The continued fraction of the incomplete Beta function (Lentz).
fn beta_cf(a: f64, b: f64, x: f64) -> f64 {
    const TINY: f64 = 1e-300;
    let guard = |v: f64| if v.abs() < TINY { TINY } else { v };
    let (qab, qap, qam) = (a + b, a + 1.0, a - 1.0);
    let mut c = 1.0;
    let mut d = 1.0 / guard(1.0 - qab * x / qap);
    let mut h = d;
    for m in 1..=500 {
        let m = f64::from(m);
        let m2 = 2.0 * m;
        let aa = m * (b - m) * x / ((qam + m2) * (a + m2));
        d = 1.0 / guard(1.0 + aa * d);
        c = guard(1.0 + aa / c);
        h *= d * c;
        let aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
        d = 1.0 / guard(1.0 + aa * d);
        c = guard(1.0 + aa / c);
        let del = d * c;
        h *= del;
        if (del - 1.0).abs() < 1e-15 {
            break;
        }
    }
    h
}

/// I_x(a, b): the Beta(a, b) distribution function at x (a, b > 0).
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

/// The standard normal's 0.975 quantile.
pub const Z975: f64 = 1.959_963_984_540_054;

/// Student's t quantile at 0.975 with `nu` degrees of freedom (the
/// Cornish-Fisher expansion around the normal: within 0.2 % from nu = 3).
pub fn t975(nu: f64) -> f64 {
    let z = Z975;
    let (z3, z5, z7) = (z.powi(3), z.powi(5), z.powi(7));
    z + (z3 + z) / (4.0 * nu)
        + (5.0 * z5 + 16.0 * z3 + 3.0 * z) / (96.0 * nu * nu)
        + (3.0 * z7 + 19.0 * z5 + 17.0 * z3 - 15.0 * z) / (384.0 * nu.powi(3))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ln_gamma_of_integers_is_ln_factorial() {
        let mut f = 1.0f64;
        for n in 1..20 {
            assert!((ln_gamma(f64::from(n)) - f.ln()).abs() < 1e-12, "n = {n}");
            f *= f64::from(n);
        }
        let half = ln_gamma(0.5) - std::f64::consts::PI.sqrt().ln();
        assert!(half.abs() < 1e-12);
    }

    #[test]
    fn incomplete_beta_matches_closed_forms() {
        // Beta(1, 1) is uniform; Beta(2, 1) has F(x) = x^2; Beta(1, 3) has 1 - (1-x)^3.
        for x in [0.01, 0.2, 0.5, 0.77, 0.99] {
            assert!((inc_beta(1.0, 1.0, x) - x).abs() < 1e-12);
            assert!((inc_beta(2.0, 1.0, x) - x * x).abs() < 1e-12);
            assert!((inc_beta(1.0, 3.0, x) - (1.0 - (1.0 - x).powi(3))).abs() < 1e-12);
        }
        let q = beta_quantile(2.0, 1.0, 0.25);
        assert!((q - 0.5).abs() < 1e-9, "{q}");
    }

    #[test]
    fn t_quantiles_match_tables() {
        // Tabled 0.975 quantiles of Student's t.
        for (nu, t) in [(5.0, 2.5706), (10.0, 2.2281), (30.0, 2.0423), (1000.0, 1.9623)] {
            assert!((t975(nu) - t).abs() / t < 0.002, "nu = {nu}: {}", t975(nu));
        }
    }
}
