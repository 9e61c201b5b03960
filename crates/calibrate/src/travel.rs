//! Drives: a time of `distance / speed + overhead` separated into what the
//! speed and the overhead each took.
//!
//! A straight line `t = o + d s` (s = 1/speed, the pace) is fitted to the
//! drives by least squares with the prior as `weight` pseudo-drives: half
//! at distance 0 taking the prior overhead, half at the drives' mean
//! distance taking the prior overhead plus that distance at the prior
//! speed. So a few drives of one length leave the split where the prior
//! puts it, and drives of many lengths tell slope from intercept. Each
//! drive then gives one speed observation `d / (t - ô)` and one overhead
//! observation `t - d ŝ`, which the log-normal fits take as they take any
//! other. Drives shorter than [`MIN_METRES`], or whose distance took less
//! time than the overhead, give no speed observation: their time is mostly
//! overhead, and a small error in `ô` would make a large one in the speed.

/// Shorter drives say nothing about the speed (their time is overhead).
pub const MIN_METRES: f64 = 0.5;

/// One drive.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Drive {
    /// Distance, m.
    pub metres: f64,
    /// Seconds, overhead included.
    pub seconds: f64,
    /// What it counts for (1 offline; less for older drives online).
    pub weight: f64,
}

/// The drives split: speed observations (m/s) and overhead observations
/// (s), each `(value, the drive's weight)`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Split {
    /// One per drive of at least [`MIN_METRES`] whose distance took at
    /// least as long as the overhead.
    pub speeds: Vec<(f64, f64)>,
    /// One per drive that took longer than its distance at the speed.
    pub overheads: Vec<(f64, f64)>,
}

/// Split `drives` with prior `speed` (m/s) and `overhead` (s; 0 for none)
/// weighing `weight` pseudo-drives; `with_overhead` false fits no
/// intercept (every second is the distance's).
pub fn split(
    drives: &[Drive],
    speed: f64,
    overhead: f64,
    weight: f64,
    with_overhead: bool,
) -> Split {
    let drives: Vec<Drive> = drives
        .iter()
        .copied()
        .filter(|d| {
            d.metres.is_finite()
                && d.seconds.is_finite()
                && d.metres >= 0.0
                && d.seconds > 0.0
                && d.weight > 0.0
        })
        .collect();
    if drives.is_empty() {
        return Split::default();
    }
    let pace0 = 1.0 / speed;
    let (o, pace) =
        if with_overhead { line(&drives, pace0, overhead, weight) } else { (0.0, pace0) };
    let speeds = drives
        .iter()
        .filter(|d| d.metres >= MIN_METRES && d.seconds - o >= o.max(f64::MIN_POSITIVE))
        .map(|d| (d.metres / (d.seconds - o), d.weight))
        .collect();
    let overheads = if with_overhead {
        drives
            .iter()
            .map(|d| (d.seconds - d.metres * pace, d.weight))
            .filter(|(v, _)| *v > 0.0)
            .collect()
    } else {
        Vec::new()
    };
    Split { speeds, overheads }
}

/// The weighted least-squares line (intercept, slope) through the drives
/// (each of its weight) and the prior's pseudo-drives; the prior's where
/// the fit is degenerate.
fn line(drives: &[Drive], pace0: f64, o0: f64, weight: f64) -> (f64, f64) {
    let total: f64 = drives.iter().map(|d| d.weight).sum();
    let mean_d = drives.iter().map(|d| d.weight * d.metres).sum::<f64>() / total;
    let half = weight / 2.0;
    let mut points: Vec<(f64, f64, f64)> =
        drives.iter().map(|d| (d.weight, d.metres, d.seconds)).collect();
    points.push((half, 0.0, o0));
    points.push((half, mean_d, o0 + mean_d * pace0));
    let (mut w, mut sd, mut st, mut sdd, mut sdt) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (wi, d, t) in points {
        w += wi;
        sd += wi * d;
        st += wi * t;
        sdd += wi * d * d;
        sdt += wi * d * t;
    }
    let det = w * sdd - sd * sd;
    if det <= 1e-12 * w * sdd.max(1.0) {
        return (o0, pace0);
    }
    let pace = (w * sdt - sd * st) / det;
    let o = (st - pace * sd) / w;
    if pace <= 0.0 || o < 0.0 {
        return (o0, pace0);
    }
    (o, pace)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn drives(speed: f64, overhead: f64, lengths: &[f64]) -> Vec<Drive> {
        lengths
            .iter()
            .map(|&m| Drive { metres: m, seconds: m / speed + overhead, weight: 1.0 })
            .collect()
    }

    #[test]
    fn many_lengths_tell_speed_from_overhead() {
        // The truth: 0.5 m/s and 4 s; the prior: 0.4 m/s and 6 s.
        let lengths: Vec<f64> = (0..200).map(|i| 1.0 + (i % 10) as f64).collect();
        let s = split(&drives(0.5, 4.0, &lengths), 0.4, 6.0, 10.0, true);
        let mean = |v: &[(f64, f64)]| v.iter().map(|x| x.0).sum::<f64>() / v.len() as f64;
        assert!((mean(&s.speeds) - 0.5).abs() < 0.015, "{}", mean(&s.speeds));
        // The prior's pseudo-drives at 0 m hold the intercept a little.
        assert!((mean(&s.overheads) - 4.0).abs() < 0.2, "{}", mean(&s.overheads));
        // The 1 and 2 m drives (2 and 4 s of distance against about 4 of
        // overhead) give no speed.
        assert_eq!(s.speeds.len(), 160);
        assert_eq!(s.overheads.len(), 200);
    }

    #[test]
    fn one_length_leaves_the_split_to_the_prior() {
        // Every drive 5 m in 14 s: the prior's overhead (6 s) keeps its
        // share, the rest is the speed's: 5 / 8.
        let s = split(&drives(0.5, 4.0, &[5.0; 20]), 0.4, 6.0, 10.0, true);
        assert!(s.speeds.iter().all(|v| (v.0 - 0.625).abs() < 1e-9), "{:?}", s.speeds);
    }

    #[test]
    fn without_an_overhead_every_second_is_the_distance() {
        let s = split(&drives(2.0, 0.0, &[4.0, 0.2]), 1.0, 0.0, 10.0, false);
        assert_eq!(s.speeds, vec![(2.0, 1.0)]);
        assert!(s.overheads.is_empty());
    }
}
