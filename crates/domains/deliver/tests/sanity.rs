//! Figures for the side-by-side sanity comparison with the reference (not
//! an assertion: `cargo test -p domain-deliver --test sanity -- --ignored --nocapture`).

mod common;

use suite::Rules;

#[test]
#[ignore = "prints figures; run by hand"]
fn first_instance_figures() {
    let names: Vec<String> = std::env::var("DELIVER_PROBLEMS")
        .unwrap_or_else(|_| "auto/problem11 auto/problem12 auto/problem13 auto/problem14 auto/problem15 auto/problem16 auto/problem17 auto/problem18 auto/problem19 auto/problem20".into())
        .split_whitespace()
        .map(String::from)
        .collect();
    let mode = match std::env::var("DELIVER_MODE").as_deref() {
        Ok("plan") => common::plan(100),
        _ => rae::Mode::First,
    };
    for (label, rules) in [("ours", Rules::ours()), ("reference", Rules::reference())] {
        let (mut sr, mut eff, mut n) = (0.0, 0.0, 0.0);
        for name in &names {
            for seed in 0..5 {
                let r = common::run(name, mode.clone(), seed, rules.clone());
                println!("{label} {name} seed {seed}: success {}/{} efficiency {:.5} commands {} retries {}", r.succeeded, r.roots, r.efficiency, r.commands, r.retries);
                sr += r.success_ratio();
                eff += r.efficiency;
                n += 1.0;
            }
        }
        println!(
            "{label}: mean success ratio {:.3}, mean efficiency {:.5} over {n} runs",
            sr / n,
            eff / n
        );
    }
}

/// The commands of one run, to see how it went (`DELIVER_PROBLEMS` names
/// one problem, `DELIVER_SEED` the seed, `DELIVER_REFERENCE=1` its rules).
#[test]
#[ignore = "prints a trace; run by hand"]
fn trace() {
    let name = std::env::var("DELIVER_PROBLEMS").unwrap_or_else(|_| "auto/problem12".into());
    let seed: u64 = std::env::var("DELIVER_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(0);
    let rules =
        if std::env::var("DELIVER_REFERENCE").is_ok() { Rules::reference() } else { Rules::ours() };
    let d = common::domain(&name);
    let mode = match std::env::var("DELIVER_MODE").as_deref() {
        Ok("plan") => common::plan(100),
        _ => rae::Mode::First,
    };
    let spec = suite::RunSpec { mode, seed, rules };
    let report =
        domain_deliver::run(&d, &domain_deliver::RunOptions::from_spec(&spec)).expect("a run");
    for c in &report.commands {
        println!(
            "root {} at {:.1}-{:?}: {:?} ok {:?}",
            c.root,
            c.dispatched.0,
            c.ended.map(|e| e.0),
            c.command,
            c.ok
        );
    }
    for r in &report.roots {
        println!("root {:?}: {:?}", r.record.root, r.outcome);
    }
    println!("problems: {:?}", report.problems);
}
