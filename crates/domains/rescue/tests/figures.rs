//! Figures for the report (not assertions): `cargo test -p domain-rescue
//! --test figures -- --ignored --nocapture`. Success ratio and efficiency by
//! mode over the auto problems, by weather.

mod common;

use domain_rescue::run_problem;
use rae::Mode;
use suite::{summarise, Rules, RunSpec};

fn table(label: &str, mode: Mode, rules: Rules, seeds: u64, limit: usize) {
    let mut by_weather: std::collections::BTreeMap<String, (f64, f64, usize)> = Default::default();
    let (mut sr, mut eff, mut n) = (0.0, 0.0, 0usize);
    let names: Vec<String> = match std::env::var("PROBLEMS") {
        Ok(list) => list.split(',').map(|n| format!("problem{n}")).collect(),
        Err(_) => common::names("auto").into_iter().take(limit).collect(),
    };
    for name in names {
        let p = common::problem("auto", &name);
        let (mut psr, mut peff) = (0.0, 0.0);
        for seed in 0..seeds {
            let spec = RunSpec { mode: mode.clone(), seed, rules: rules.clone() };
            let r = summarise(&run_problem(&p, &spec).expect("runs"));
            let e = by_weather.entry(common::weather(&p)).or_default();
            e.0 += r.success_ratio();
            e.1 += r.efficiency;
            e.2 += 1;
            sr += r.success_ratio();
            eff += r.efficiency;
            psr += r.success_ratio();
            peff += r.efficiency;
            n += 1;
        }
        if std::env::var("PER_PROBLEM").is_ok() {
            println!(
                "  {name:11} {:8} success {:.2} efficiency {:.5}",
                common::weather(&p),
                psr / seeds as f64,
                peff / seeds as f64
            );
        }
    }
    println!(
        "{label}: success {:.3} efficiency {:.4} over {n} runs",
        sr / n as f64,
        eff / n as f64
    );
    for (w, (s, e, k)) in by_weather {
        println!("    {w:10} success {:.3} efficiency {:.4} ({k})", s / k as f64, e / k as f64);
    }
}

#[test]
#[ignore]
fn print_figures() {
    let limit: usize = std::env::var("LIMIT").ok().and_then(|s| s.parse().ok()).unwrap_or(96);
    let seeds: u64 = std::env::var("SEEDS").ok().and_then(|s| s.parse().ok()).unwrap_or(5);
    table("first, reference rules", Mode::First, Rules::reference(), seeds, limit);
    table("first, our rules", Mode::First, Rules::ours(), seeds, limit);
    if let Ok(r) = std::env::var("ROLLOUTS") {
        let s = upom::Settings::default().with_rollouts(r.parse().expect("a number"));
        table(
            &format!("UPOM {r}, reference rules"),
            Mode::Plan(s.clone()),
            Rules::reference(),
            seeds,
            limit,
        );
        table(&format!("UPOM {r}, our rules"), Mode::Plan(s), Rules::ours(), seeds, limit);
    }
}

/// One run's commands, for comparing with the reference's trace:
/// `PROBLEM=problem19 SEED=1 cargo test ... trace -- --ignored --nocapture`.
#[test]
#[ignore]
fn trace() {
    let name = std::env::var("PROBLEM").unwrap_or_else(|_| "problem19".into());
    let seed: u64 = std::env::var("SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(1);
    let p = common::problem("auto", &name);
    let mode = match std::env::var("ROLLOUTS") {
        Ok(r) => Mode::Plan(upom::Settings::default().with_rollouts(r.parse().expect("a number"))),
        Err(_) => Mode::First,
    };
    let report = run_problem(&p, &RunSpec { mode, seed, rules: Rules::reference() }).expect("runs");
    for c in &report.commands {
        println!("{:?} ok={:?}", c.command, c.ok);
    }
    for d in &report.decisions {
        let names: Vec<_> = d
            .candidates
            .iter()
            .map(|c| format!("{}={:.4}/{}", c.instance, c.q, c.visits))
            .collect();
        println!("decision: chose {} of {:?} by {:?}", d.chosen, names, d.by);
    }
    let r = summarise(&report);
    println!(
        "success {} efficiency {:.6} (1/{:.3})",
        r.success_ratio(),
        r.efficiency,
        1.0 / r.efficiency
    );
}
