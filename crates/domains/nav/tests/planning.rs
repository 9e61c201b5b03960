//! UPOM at 100 rollouts against the first-instance actor (RAE alone),
//! paired by problem and seed, with a 95 % interval over problems.

mod common;

use domain_nav::{run_problem, Problem};
use rae::Mode;
use suite::{Rules, RunSpec};

/// Mean and half-width of a 95 % interval (normal approximation) of `xs`.
fn interval(xs: &[f64]) -> (f64, f64) {
    let n = xs.len() as f64;
    let mean = xs.iter().sum::<f64>() / n;
    let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, 1.96 * (var / n).sqrt())
}

/// Per problem, the mean over seeds of UPOM's minus First's measure.
struct Paired {
    efficiency: Vec<f64>,
    success: Vec<f64>,
    first_efficiency: f64,
    upom_efficiency: f64,
}

fn paired(problems: &[Problem], seeds: u64, rules: &Rules) -> Paired {
    let upom = Mode::Plan(upom::Settings::default().with_rollouts(100));
    let mut out =
        Paired { efficiency: vec![], success: vec![], first_efficiency: 0.0, upom_efficiency: 0.0 };
    for p in problems {
        let (mut de, mut ds) = (0.0, 0.0);
        for seed in 0..seeds {
            let run = |mode: &Mode| {
                let spec = RunSpec { mode: mode.clone(), seed, rules: rules.clone() };
                suite::summarise(&run_problem(p, &spec).expect("runs").0)
            };
            let (f, u) = (run(&Mode::First), run(&upom));
            de += u.efficiency - f.efficiency;
            ds += u.success_ratio() - f.success_ratio();
            out.first_efficiency += f.efficiency;
            out.upom_efficiency += u.efficiency;
        }
        out.efficiency.push(de / seeds as f64);
        out.success.push(ds / seeds as f64);
    }
    let runs = (problems.len() as u64 * seeds) as f64;
    out.first_efficiency /= runs;
    out.upom_efficiency /= runs;
    out
}

/// Every second auto problem numbered from 1000: the generator's fetch
/// problems (a fetch, most with a collision). The older auto problems
/// 1 to 100 are mostly `moveTo` roots of one robot that race each other
/// (a second root that finds its robot already there succeeds without a
/// command and counts 1 in efficiency), so they measure timing more than
/// choices (README, "UPOM against RAE alone").
fn sample() -> Vec<Problem> {
    common::files("auto")
        .iter()
        .filter(|f| {
            let stem = f.file_stem().and_then(|s| s.to_str()).unwrap_or("");
            stem.trim_start_matches("problem").parse::<u32>().is_ok_and(|n| n >= 1000)
        })
        .step_by(2)
        .map(|f| {
            let text = std::fs::read_to_string(f).expect("readable");
            Problem::parse(&text, &f.display().to_string()).expect("valid")
        })
        .collect()
}

#[test]
fn upom_at_100_rollouts_against_rae_alone() {
    let problems = sample();
    for rules in [Rules::reference(), Rules::ours()] {
        let r = paired(&problems, 5, &rules);
        let (e, eh) = interval(&r.efficiency);
        let (s, sh) = interval(&r.success);
        println!(
            "{} problems, reference rules {}: efficiency first {:.4} upom {:.4}, paired {e:.4} +- {eh:.4}; success ratio paired {s:.3} +- {sh:.3}",
            problems.len(),
            rules.reference_world,
            r.first_efficiency,
            r.upom_efficiency
        );
        // Measured (64 problems x 5 seeds): UPOM's efficiency is higher, the
        // interval clear of 0, under both rule sets; the success ratio moves
        // by less than its interval.
        assert_eq!(problems.len(), 64);
        assert!(e - eh > 0.0, "UPOM does not beat RAE alone in efficiency: {e} +- {eh}");
        assert!(s + sh > 0.0, "UPOM succeeds clearly less often than RAE alone: {s} +- {sh}");
    }
}
