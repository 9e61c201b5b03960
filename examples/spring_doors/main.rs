//! Spring doors, acted with and without the planner:
//! `cargo run --release --example spring_doors [-- SEEDS]`.
//!
//! For each problem (see `problems.rs`) and each seed, the RAE actor runs
//! the root tasks in a simulated building with its own truth
//! ([`domain::Building`]): once planning every choice with UPOM
//! (`rae::Mode::Plan`, 200 rollouts), once taking the first applicable
//! instance (`rae::Mode::First`). It prints, per problem, the share of runs
//! whose root tasks all succeeded and the mean utility.

mod domain;

use domain::{planner, problems, run, Problem, SpringDoors};
use rae::Mode;

/// Success rate and mean utility over `seeds`.
fn score(problem: &Problem, domain: &SpringDoors, plan: bool, seeds: u64) -> (f64, f64, usize) {
    let (mut ok, mut u, mut problems) = (0, 0.0, 0);
    for seed in 0..seeds {
        let mode = if plan { Mode::Plan(planner()) } else { Mode::First };
        let r = run(problem, domain, mode, seed);
        if r.roots.iter().all(|x| x.outcome == Some(Ok(()))) {
            ok += 1;
        }
        u += r.utility();
        problems += r.problems.len();
    }
    (ok as f64 / seeds as f64, u / seeds as f64, problems)
}

fn main() {
    let seeds = match std::env::args().nth(1).map(|a| a.parse::<u64>()) {
        None => 20,
        Some(Ok(n)) if n > 0 => n,
        _ => {
            eprintln!("usage: spring_doors [SEEDS]");
            std::process::exit(2);
        }
    };
    println!(
        "Spring doors, {seeds} seeds per problem and mode (utility: decayed reward, 10 per object)"
    );
    println!(
        "{:<10} {:>12} {:>10} {:>12} {:>10}   source",
        "problem", "plan: ok", "utility", "first: ok", "utility"
    );
    let (mut sum_plan, mut sum_first, mut trouble) = (0.0, 0.0, 0);
    for p in problems() {
        // The published problems pass the checks a problem file must pass.
        if let Err(e) = p.check() {
            eprintln!("problem {}: {e}", p.name);
            std::process::exit(1);
        }
        let d = p.domain();
        let (okp, up, np) = score(&p, &d, true, seeds);
        let (okf, uf, nf) = score(&p, &d, false, seeds);
        sum_plan += up;
        sum_first += uf;
        trouble += np + nf;
        println!(
            "{:<10} {:>11.0}% {:>10.3} {:>11.0}% {:>10.3}   {}",
            p.name,
            okp * 100.0,
            up,
            okf * 100.0,
            uf,
            p.source
        );
    }
    println!("{:<10} {:>12} {:>10.3} {:>12} {:>10.3}", "sum", "", sum_plan, "", sum_first);
    if trouble > 0 {
        println!("the actor reported {trouble} problems (a domain bug)");
        std::process::exit(1);
    }
}
