//! Our figures for a few converted nav problems, for a comparison with the
//! reference by hand (crates/domains/nav/README.md, "Against the
//! reference"):
//!
//! `cargo run --release -p domain-nav --example nav_runs -- MODE RULES SEEDS FILE...`
//!
//! MODE is `first`, `random` or `upom:N` (N rollouts); RULES `ours` or
//! `reference`; SEEDS how many seeds (0..SEEDS). Prints one line per
//! problem (mean success ratio and efficiency over the seeds, per root as
//! the reference reports them) and the mean over all.

use domain_nav::DomainSuite;
use suite::{Rules, RunSpec, Suite};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.len() < 4 {
        eprintln!("usage: nav_runs first|random|upom:N ours|reference SEEDS FILE...");
        std::process::exit(2);
    }
    let mode = match args[0].as_str() {
        "first" => rae::Mode::First,
        "random" => rae::Mode::Random,
        m => match m.strip_prefix("upom:").and_then(|n| n.parse::<u32>().ok()) {
            Some(n) => rae::Mode::Plan(upom::Settings::default().with_rollouts(n)),
            None => {
                eprintln!("nav_runs: unknown mode {m}");
                std::process::exit(2);
            }
        },
    };
    let rules = match args[1].as_str() {
        "ours" => Rules::ours(),
        "reference" => Rules::reference(),
        r => {
            eprintln!("nav_runs: unknown rules {r}");
            std::process::exit(2);
        }
    };
    let Ok(seeds) = args[2].parse::<u64>() else {
        eprintln!("nav_runs: SEEDS must be a number");
        std::process::exit(2);
    };
    let (mut all_sr, mut all_eff, mut n) = (0.0, 0.0, 0.0);
    for file in &args[3..] {
        let text = match std::fs::read_to_string(file) {
            Ok(t) => t,
            Err(e) => {
                eprintln!("nav_runs: {file}: {e}");
                std::process::exit(1);
            }
        };
        let (mut sr, mut eff) = (0.0, 0.0);
        for seed in 0..seeds {
            let spec = RunSpec { mode: mode.clone(), seed, rules: rules.clone() };
            match DomainSuite.run(&text, file, &spec) {
                Ok(r) => {
                    sr += r.success_ratio();
                    eff += r.efficiency;
                }
                Err(e) => {
                    eprintln!("nav_runs: {e}");
                    std::process::exit(1);
                }
            }
        }
        let k = seeds.max(1) as f64;
        println!("{file} success {:.3} efficiency {:.5}", sr / k, eff / k);
        all_sr += sr / k;
        all_eff += eff / k;
        n += 1.0;
    }
    if n > 0.0 {
        println!("mean success {:.3} efficiency {:.5} over {n} problems", all_sr / n, all_eff / n);
    }
}
