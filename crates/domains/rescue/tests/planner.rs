//! UPOM at 100 rollouts against RAE alone (the first instance), paired over
//! problems x seeds, with the 95 % interval of the mean difference.

mod common;

use domain_rescue::run_problem;
use rae::Mode;
use suite::{summarise, Rules, RunSpec};

/// Mean and half-width of the 95 % interval (normal approximation) of paired
/// differences.
fn interval(diffs: &[f64]) -> (f64, f64) {
    let n = diffs.len() as f64;
    let mean = diffs.iter().sum::<f64>() / n;
    let var = diffs.iter().map(|d| (d - mean) * (d - mean)).sum::<f64>() / (n - 1.0);
    (mean, 1.96 * (var / n).sqrt())
}

fn compare(rules: Rules) -> ((f64, f64), (f64, f64)) {
    let upom = Mode::Plan(upom::Settings::default().with_rollouts(100));
    let (mut d_eff, mut d_sr) = (vec![], vec![]);
    // Every third auto problem: all four weathers, both emergencies, both
    // medicine placements, the three obstacle kinds.
    for name in common::names("auto").into_iter().step_by(3) {
        let p = common::problem("auto", &name);
        for seed in 0..3 {
            let run = |mode: &Mode| {
                summarise(
                    &run_problem(&p, &RunSpec { mode: mode.clone(), seed, rules: rules.clone() })
                        .expect("runs"),
                )
            };
            let (planned, first) = (run(&upom), run(&Mode::First));
            d_eff.push(planned.efficiency - first.efficiency);
            d_sr.push(planned.success_ratio() - first.success_ratio());
        }
    }
    assert_eq!(d_eff.len(), 32 * 3);
    (interval(&d_eff), interval(&d_sr))
}

#[test]
fn upom_at_100_rollouts_beats_rae_alone_over_the_problems() {
    for rules in [Rules::ours(), Rules::reference()] {
        let ((eff, eff_hw), (sr, sr_hw)) = compare(rules.clone());
        eprintln!(
            "{rules:?}: efficiency +{eff:.4} ± {eff_hw:.4}, success ratio +{sr:.3} ± {sr_hw:.3}"
        );
        // RAE alone fails every injured and every rainy problem (its first
        // methods clear debris and use the front camera): the planner's
        // gain is large and its interval well above zero. Measured with each
        // problem's own world (`world_stream`): +0.49 +- 0.10 (ours), +0.52
        // +- 0.10 (the reference's rules); 0.57 and 0.59 before, when the
        // three seeds' worlds were shared by all 32 problems.
        assert!(eff - eff_hw > 0.005, "efficiency gain {eff} ± {eff_hw}");
        assert!(sr - sr_hw > 0.3, "success gain {sr} ± {sr_hw}");
    }
}
