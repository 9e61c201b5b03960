//! Sine and cosine for the planner's hot path (the frustum check runs tens
//! of thousands of times per planning call): a quadrant reduction and two
//! short polynomials, about a fifth of the instructions of the C library's
//! `sincos` at the angles a robot's yaw takes, and the same bits on every
//! platform.

use std::f64::consts::FRAC_2_PI;

const ROUNDER: f64 = 6_755_399_441_055_744.0;

/// π/2 as its first 33 bits, whose product with a quadrant count below
/// 2^20 is exact, plus the rest (Cody and Waite's reduction).
const PIO2_HI: f64 = f64::from_bits(0x3FF9_21FB_5440_0000);
const PIO2_LO: f64 = f64::from_bits(0x3DD0_B461_1A62_6331);

/// Past this the two-part reduction loses digits: use the C library.
const REDUCE_MAX: f64 = 1.0e5;

/// Taylor coefficients 1/n! with alternating signs, for |r| <= π/4 where
/// the first neglected term is below 1e-19.
const SIN: [f64; 8] = [
    -1.0 / 6.0,
    1.0 / 120.0,
    -1.0 / 5_040.0,
    1.0 / 362_880.0,
    -1.0 / 39_916_800.0,
    1.0 / 6_227_020_800.0,
    -1.0 / 1_307_674_368_000.0,
    1.0 / 355_687_428_096_000.0,
];
const COS: [f64; 8] = [
    -1.0 / 2.0,
    1.0 / 24.0,
    -1.0 / 720.0,
    1.0 / 40_320.0,
    -1.0 / 3_628_800.0,
    1.0 / 479_001_600.0,
    -1.0 / 87_178_291_200.0,
    1.0 / 20_922_789_888_000.0,
];

/// `c[0] + c[1] z + ... + c[7] z^7` in Estrin's scheme (a shallow
/// dependency chain: the products of each level run in parallel).
fn poly(z: f64, c: &[f64; 8]) -> f64 {
    let (z2, z4) = (z * z, z * z * (z * z));
    let a = (c[0] + c[1] * z) + z2 * (c[2] + c[3] * z);
    let b = (c[4] + c[5] * z) + z2 * (c[6] + c[7] * z);
    a + z4 * b
}

/// `(sin x, cos x)`, within a couple of ulps of the exact values.
pub fn sin_cos(x: f64) -> (f64, f64) {
    if x.is_nan() || x.abs() > REDUCE_MAX {
        return x.sin_cos();
    }
    // Round to the nearest quadrant by adding and removing 1.5 * 2^52 (no
    // libm call; exact while |x| * 2/π < 2^51).
    let k = (x * FRAC_2_PI + ROUNDER) - ROUNDER;
    let r = (x - k * PIO2_HI) - k * PIO2_LO;
    let z = r * r;
    let s = r + r * z * poly(z, &SIN);
    let c = 1.0 + z * poly(z, &COS);
    // k is at most 2e5 / π in magnitude: the cast is exact.
    match (k as i64) & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn agrees_with_the_c_library() {
        let mut worst: f64 = 0.0;
        for i in -200_000..=200_000 {
            let x = i as f64 * 1.3e-4; // -26 .. 26 rad
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            worst = worst.max((s - s0).abs()).max((c - c0).abs());
        }
        assert!(worst < 4e-16, "worst error {worst:e}");
    }

    #[test]
    fn quadrants_and_special_values() {
        use std::f64::consts::{FRAC_PI_2, PI};
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        let (s, c) = sin_cos(PI);
        assert!(s.abs() < 1e-15 && (c + 1.0).abs() < 1e-15);
        let (s, c) = sin_cos(-FRAC_PI_2);
        assert!((s + 1.0).abs() < 1e-15 && c.abs() < 1e-15);
        assert!(sin_cos(f64::NAN).0.is_nan());
        assert!(sin_cos(f64::INFINITY).1.is_nan());
        let big = 3.0e7;
        assert_eq!(sin_cos(big), big.sin_cos(), "large angles go to the C library");
    }
}
