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
        println!("{label}: mean success ratio {:.3}, mean efficiency {:.5} over {n} runs", sr / n, eff / n);
    }
}
