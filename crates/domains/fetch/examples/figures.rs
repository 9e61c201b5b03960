//! Success ratio and efficiency of converted problems, per problem, over
//! seeds: the figures the sanity comparison with the reference reads.
//!
//! `cargo run --release -p domain-fetch --example figures -- MODE SEEDS RULES FILE...`
//! with MODE `first`, `random` or `plan:N` (UPOM, N rollouts), SEEDS a count
//! and RULES `ours` or `reference` (`suite::Rules`).
//! Prints one line per problem: name, roots, success ratio, mean efficiency.

use domain_fetch::DomainSuite;
use rae::Mode;
use suite::{Rules, RunSpec, Suite};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.len() < 4 {
        eprintln!("usage: figures MODE SEEDS RULES FILE...");
        std::process::exit(2);
    }
    let mode = match args[0].as_str() {
        "first" => Mode::First,
        "random" => Mode::Random,
        m => match m.strip_prefix("plan:").and_then(|n| n.parse().ok()) {
            Some(n) => Mode::Plan(upom::Settings::default().with_rollouts(n)),
            None => {
                eprintln!("unknown mode {m}");
                std::process::exit(2);
            }
        },
    };
    let seeds: u64 = args[1].parse().expect("SEEDS is a number");
    let rules = match args[2].as_str() {
        "ours" => Rules::ours(),
        "reference" => Rules::reference(),
        r => {
            eprintln!("unknown rules {r}: ours or reference");
            std::process::exit(2);
        }
    };
    for file in &args[3..] {
        let text = std::fs::read_to_string(file).expect("readable file");
        let (mut ok, mut roots, mut eff) = (0, 0, 0.0);
        for seed in 0..seeds {
            let r = DomainSuite
                .run(&text, file, &RunSpec { mode: mode.clone(), seed, rules: rules.clone() })
                .expect("run");
            ok += r.succeeded;
            roots += r.roots;
            eff += r.efficiency;
        }
        let name = std::path::Path::new(file).file_stem().unwrap().to_string_lossy().to_string();
        println!(
            "{name} {} {:.3} {:.4}",
            roots / seeds as usize,
            ok as f64 / roots as f64,
            eff / seeds as f64
        );
    }
}
