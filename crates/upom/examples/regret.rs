//! UPOM's regret against the exact optimum, by rollout budget, on small
//! random domains (`upom::exact::random`; `shallow`: two levels of tasks,
//! the default, `deep`: three): for each instance the exact
//! value of every candidate of its first decision, then planner calls over
//! seeds at each budget, and the mean regret (best exact value minus the
//! exact value of the chosen candidate) with its standard error.
//!
//! ```text
//! cargo run --release -p upom --example regret -- [--json] [--instances 40]
//!     [--seeds 20] [--rollouts 10,100,1000,10000] [--family shallow|deep]
//!     [--ucb raw|normalised] [--exploration C]
//! ```
//!
//! Prints a table, or with `--json` one JSON object per line:
//! `{"rollouts", "mean_regret", "se", "instances", "samples"}`.

use std::process::ExitCode;
use upom::exact::{self, random::RandomTree, ExactSettings, RegretRow};
use upom::{Settings, Ucb};

/// What the command line asks for.
struct Args {
    json: bool,
    instances: u64,
    seeds: u64,
    rollouts: Vec<u32>,
    deep: bool,
    ucb: Ucb,
    exploration: Option<f64>,
}

fn parse() -> Result<Args, String> {
    let mut a = Args {
        json: false,
        instances: 40,
        seeds: 20,
        rollouts: vec![10, 100, 1_000, 10_000],
        deep: false,
        ucb: Ucb::Raw,
        exploration: None,
    };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        if flag == "--json" {
            a.json = true;
            continue;
        }
        let value = it.next().ok_or_else(|| format!("{flag} needs a value"))?;
        let bad = |e: &dyn std::fmt::Display| format!("{flag} {value}: {e}");
        match flag.as_str() {
            "--instances" => a.instances = value.parse().map_err(|e| bad(&e))?,
            "--seeds" => a.seeds = value.parse().map_err(|e| bad(&e))?,
            "--rollouts" => {
                a.rollouts = value
                    .split(',')
                    .map(|n| n.trim().parse::<u32>())
                    .collect::<Result<_, _>>()
                    .map_err(|e| bad(&e))?
            }
            "--family" => {
                a.deep = match value.as_str() {
                    "shallow" => false,
                    "deep" => true,
                    _ => return Err(bad(&"expected shallow or deep")),
                }
            }
            "--ucb" => {
                a.ucb = match value.as_str() {
                    "raw" => Ucb::Raw,
                    "normalised" => Ucb::Normalised,
                    _ => return Err(bad(&"expected raw or normalised")),
                }
            }
            "--exploration" => a.exploration = Some(value.parse().map_err(|e| bad(&e))?),
            _ => return Err(format!("unknown flag {flag}")),
        }
    }
    Ok(a)
}

fn run(a: &Args) -> Result<Vec<RegretRow>, exact::ExactError> {
    let utility = RandomTree::utility();
    let mut base = Settings::default().with_ucb(a.ucb);
    if let Some(c) = a.exploration {
        base.exploration = c;
    }
    let seeds: Vec<u64> = (0..a.seeds).collect();
    let mut samples: Vec<Vec<f64>> = vec![Vec::new(); a.rollouts.len()];
    for instance in 0..a.instances {
        let domain =
            if a.deep { RandomTree::generate(instance) } else { RandomTree::shallow(instance) };
        let decision = domain.decision();
        let optimum = exact::best(&domain, &utility, &decision, &ExactSettings::matching(&base))?;
        if !a.json {
            eprintln!(
                "instance {instance}: values {:?}, {} configurations, {} shared",
                optimum.values(),
                optimum.nodes,
                optimum.memo_hits
            );
        }
        for (row, &n) in samples.iter_mut().zip(&a.rollouts) {
            let settings = base.clone().with_rollouts(n);
            row.extend(exact::regret_samples(
                &domain, &utility, &decision, &optimum, &settings, &seeds,
            )?);
        }
    }
    let instances = a.instances as usize;
    Ok(a.rollouts.iter().zip(&samples).map(|(&n, s)| RegretRow::new(n, instances, s)).collect())
}

fn main() -> ExitCode {
    let args = match parse() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("regret: {e}");
            return ExitCode::from(2);
        }
    };
    let rows = match run(&args) {
        Ok(rows) => rows,
        Err(e) => {
            eprintln!("regret: {e}");
            return ExitCode::FAILURE;
        }
    };
    if args.json {
        for row in &rows {
            match serde_json::to_string(row) {
                Ok(line) => println!("{line}"),
                Err(e) => {
                    eprintln!("regret: {e}");
                    return ExitCode::FAILURE;
                }
            }
        }
    } else {
        println!(
            "{:>9}  {:>12}  {:>10}  {:>9}  {:>7}",
            "rollouts", "mean regret", "se", "instances", "calls"
        );
        for r in &rows {
            println!(
                "{:>9}  {:>12.6}  {:>10.6}  {:>9}  {:>7}",
                r.rollouts, r.mean_regret, r.se, r.instances, r.samples
            );
        }
    }
    ExitCode::SUCCESS
}
