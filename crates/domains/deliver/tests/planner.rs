//! UPOM at 100 rollouts against the first-instance actor (RAE alone), paired
//! over problems and seeds, and every mode on a sample of problems.

mod common;

use suite::Rules;

/// Mean and 95 % half-width (normal quantile) of paired differences.
fn mean_ci(d: &[f64]) -> (f64, f64) {
    let n = d.len() as f64;
    let mean = d.iter().sum::<f64>() / n;
    let var = d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, 1.96 * (var / n).sqrt())
}

/// A sample of the auto problems: one and two orders, one to five
/// machines, with and without pallets.
const SAMPLE: [&str; 12] = [
    "auto/problem11",
    "auto/problem12",
    "auto/problem15",
    "auto/problem16",
    "auto/problem18",
    "auto/problem20",
    "auto/problem25",
    "auto/problem33",
    "auto/problem41",
    "auto/problem57",
    "auto/problem70",
    "auto/problem88",
];

/// Efficiency (the utility both maximise) is what UPOM must raise. Its
/// success ratio is not asserted: under our rules it is lower (0.90 against
/// 0.96 on this sample), since the planner plans one root task and does not
/// simulate the others: in auto/problem12 it sends the only robot to the
/// machine beside the dock (more efficient for its order), the robot stays
/// busy longer, and the second order's five waits for it run out.
#[test]
fn upom_at_100_rollouts_beats_the_first_instance_on_efficiency() {
    for (label, rules) in [("ours", Rules::ours()), ("reference", Rules::reference())] {
        let mut diffs = Vec::new();
        let mut success = (0.0, 0.0);
        for name in SAMPLE {
            for seed in 0..3 {
                let first = common::run(name, rae::Mode::First, seed, rules.clone());
                let plan = common::run(name, common::plan(100), seed, rules.clone());
                diffs.push(plan.efficiency - first.efficiency);
                success.0 += first.success_ratio();
                success.1 += plan.success_ratio();
            }
        }
        let (mean, half) = mean_ci(&diffs);
        let n = diffs.len() as f64;
        println!(
            "{label}: UPOM - First efficiency {mean:.5} +- {half:.5} (95 %), success {:.3} vs {:.3}, n = {n}",
            success.1 / n,
            success.0 / n
        );
        assert!(mean - half > 0.0, "{label}: UPOM does not beat First: {mean} +- {half}");
    }
}
