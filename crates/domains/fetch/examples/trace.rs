//! The commands of one run, in the order they were sent, with their root,
//! outcome and booked cost: to compare a run with the reference's trace.
//!
//! `cargo run --release -p domain-fetch --example trace -- FILE SEED RULES MODE`
//! (RULES `ours` or `reference`; MODE `first`, `random` or `plan:N`).

use domain_fetch::{parse, run_problem};
use rae::Mode;
use std::sync::Arc;
use suite::{Rules, RunSpec};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.len() != 4 {
        eprintln!("usage: trace FILE SEED RULES MODE");
        std::process::exit(2);
    }
    let text = std::fs::read_to_string(&args[0]).expect("readable file");
    let problem = Arc::new(parse(&text, &args[0]).unwrap_or_else(|e| panic!("{e}")));
    let seed = args[1].parse().expect("SEED is a number");
    let rules = if args[2] == "reference" { Rules::reference() } else { Rules::ours() };
    let mode = match args[3].as_str() {
        "first" => Mode::First,
        "random" => Mode::Random,
        m => Mode::Plan(
            upom::Settings::default()
                .with_rollouts(m.trim_start_matches("plan:").parse().expect("plan:N")),
        ),
    };
    let report =
        run_problem(&problem, &RunSpec { mode, seed, rules }).unwrap_or_else(|e| panic!("{e}"));
    for (i, r) in report.roots.iter().enumerate() {
        let task = r.record.entries.iter().find_map(|e| match e {
            opmodel::Entry::Task(t) => Some(t.clone()),
            _ => None,
        });
        println!("root {i}: {task:?} -> {:?}", r.outcome);
        for c in r.record.commands() {
            println!("   {:?} ok={} cost={} t={}", c.command, c.ok, c.cost.0, c.time_after.0);
        }
    }
    println!("{:?}", suite::summarise(&report));
}
