//! UPOM at 100 rollouts against RAE alone (the first applicable instance)
//! on each benchmark domain, paired per problem over its `auto/` problems
//! (seeds 1..=3, our rules), with a 95 % t interval over problems of the
//! mean difference in efficiency (the reference's utility). Where the
//! planner beats RAE alone the interval lies above zero (fetch, nav, rescue,
//! deliver); where it does not (explore), the test states why and holds what
//! is true instead, so that a change either way is seen. Every problem of
//! each set runs (some 8 s in all). Run with `--nocapture` for the figures.

use std::path::PathBuf;
use suite::{RunSpec, Suite};

/// The reference's UCB constant, as `rae eval --domain` plans.
const EXPLORATION: f64 = 2.0;
const SEEDS: u64 = 3;

fn problems(domain: &str, every: usize) -> Vec<(String, String)> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../problems/reference")
        .join(domain)
        .join("auto");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.expect("a folder entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
        .into_iter()
        .step_by(every)
        .map(|p| {
            let text = std::fs::read_to_string(&p).expect("a problem file reads");
            (p.display().to_string(), text)
        })
        .collect()
}

fn planner() -> upom::Settings {
    upom::Settings { exploration: EXPLORATION, workers: 1, ..upom::Settings::default() }
        .with_rollouts(100)
}

/// Per problem: the mean over seeds of UPOM's efficiency less RAE alone's.
fn differences(s: &dyn Suite, files: &[(String, String)]) -> Vec<f64> {
    files
        .iter()
        .map(|(origin, text)| {
            let eff = |mode: &rae::Mode| -> f64 {
                (1..=SEEDS)
                    .map(|seed| {
                        let spec = RunSpec::new(mode.clone(), seed);
                        s.run(text, origin, &spec).unwrap_or_else(|e| panic!("{e}")).efficiency
                    })
                    .sum::<f64>()
                    / SEEDS as f64
            };
            eff(&rae::Mode::Plan(planner())) - eff(&rae::Mode::First)
        })
        .collect()
}

/// Mean and the half-width of its 95 % t interval.
fn interval(xs: &[f64]) -> (f64, f64) {
    let n = xs.len() as f64;
    let mean = xs.iter().sum::<f64>() / n;
    let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    // t(0.975) for n - 1 degrees of freedom >= 7: at most 2.365.
    let t = if xs.len() >= 30 { 2.045 } else { 2.365 };
    (mean, t * (var / n).sqrt())
}

fn measure(name: &str, s: &dyn Suite, every: usize) -> (f64, f64) {
    let files = problems(name, every);
    assert!(files.len() >= 8, "{name}: only {} problems", files.len());
    let (mean, half) = interval(&differences(s, &files));
    eprintln!(
        "{name}: UPOM 100 - RAE alone, efficiency {mean:+.4} +- {half:.4} ({mean:+.2e}) over {} problems x {SEEDS} seeds",
        files.len()
    );
    (mean, half)
}

#[test]
fn upom_at_100_rollouts_beats_rae_alone_on_fetch_nav_rescue_and_deliver() {
    let domains: [(&str, &dyn Suite, usize); 4] = [
        ("fetch", &domain_fetch::DomainSuite, 1),
        ("nav", &domain_nav::DomainSuite, 1),
        ("rescue", &domain_rescue::DomainSuite, 1),
        ("deliver", &domain_deliver::DomainSuite, 1),
    ];
    for (name, s, every) in domains {
        let (mean, half) = measure(name, s, every);
        assert!(mean - half > 0.0, "{name}: {mean:+.4} +- {half:.4}: UPOM does not beat RAE alone");
    }
}

#[test]
fn on_explore_upom_at_100_rollouts_loses_at_most_a_hair_to_rae_alone() {
    // Why it does not beat RAE alone there, as in the reference: explore's
    // equipment methods fail once the first survey has used the equipment
    // (every instance then fails alike), and what is left to choose rarely
    // changes a run. Since each problem's world draws its own stream
    // (2026-12-25; before, every problem with seed s drew the same world and
    // the difference was 3.8e-5 +- 1.0e-4), UPOM with our rules is *below*
    // RAE alone by 4.3e-5 +- 3.9e-5 over 192 problems x 3 seeds (-4.0e-5 +-
    // 2.4e-5 over 5 seeds in docs/side-by-side.md; with the reference's
    // rules, or ours on the reference's world, no difference): a loss of
    // 0.3 % of RAE alone's 0.0157, not examined yet (issue 27). What holds:
    // the whole interval lies above -1e-4 (0.6 % of RAE alone's efficiency).
    let (mean, half) = measure("explore", &domain_explore::DomainSuite, 1);
    assert!(
        mean - half > -1e-4,
        "explore: {mean:+.3e} +- {half:.3e}: UPOM loses more than 1e-4 to RAE alone"
    );
}
