//! UPOM at 100 rollouts against the first-instance actor (RAE alone), paired
//! over problems and seeds.

mod common;

use suite::Rules;

/// Mean and 95 % half-width (normal quantile) of paired differences.
fn mean_ci(d: &[f64]) -> (f64, f64) {
    let n = d.len() as f64;
    let mean = d.iter().sum::<f64>() / n;
    let var = d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, 1.96 * (var / n).sqrt())
}

/// Efficiency (the utility both maximise) is what UPOM must raise, over
/// every auto problem x 3 seeds, paired. The success ratio is printed, not
/// asserted: the planner plans one root task and does not simulate the
/// others, so where two orders share one robot it may raise one order's
/// efficiency at the other's expense (auto/problem12: it sends the only
/// robot to the machine beside the dock, the robot stays busy longer, and
/// the second order's five waits for it run out); over all problems it is
/// about even (0.950 against 0.942 under our rules).
#[test]
fn upom_at_100_rollouts_beats_the_first_instance_on_efficiency() {
    let names: Vec<String> = common::all_problems()
        .into_iter()
        .map(|(n, _)| n)
        .filter(|n| n.starts_with("auto/"))
        .collect();
    let names: Vec<&str> = names.iter().map(String::as_str).collect();
    assert_eq!(names.len(), 101);
    compare(&names, 3);
}

/// Per problem, the mean over seeds of UPOM's efficiency minus First's (the
/// same seeds, so the same worlds); the interval is over problems.
fn compare(names: &[&str], seeds: u64) {
    for (label, rules) in [("ours", Rules::ours()), ("reference", Rules::reference())] {
        let mut diffs = Vec::new();
        let mut success = (0.0, 0.0);
        for name in names {
            let mut d = 0.0;
            for seed in 0..seeds {
                let first = common::run(name, rae::Mode::First, seed, rules.clone());
                let plan = common::run(name, common::plan(100), seed, rules.clone());
                d += plan.efficiency - first.efficiency;
                success.0 += first.success_ratio();
                success.1 += plan.success_ratio();
            }
            diffs.push(d / seeds as f64);
        }
        let (mean, half) = mean_ci(&diffs);
        let runs = (names.len() as u64 * seeds) as f64;
        println!(
            "{label}: UPOM - First efficiency {mean:.5} +- {half:.5} (95 %, over {} problems), success {:.3} vs {:.3}",
            names.len(),
            success.1 / runs,
            success.0 / runs
        );
        assert!(mean - half > 0.0, "{label}: UPOM does not beat First: {mean} +- {half}");
    }
}
