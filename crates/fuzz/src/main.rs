//! `rae-fuzz`: a long run of the fuzz harness, with its figures; `--save`
//! keeps every new failure under `crates/fuzz/regressions/`.

use anyhow::Result;
use clap::Parser;
use rae_fuzz::{bases, driver, regress, summary, Kind};
use std::time::{Duration, Instant};

/// Mutate scenario files, decision files and logs, and count how the program takes them.
#[derive(Parser)]
#[command(name = "rae-fuzz")]
struct Args {
    /// Cases in all (split evenly over the kinds).
    #[arg(long, default_value_t = 10_000)]
    cases: usize,
    /// Seed of the cases.
    #[arg(long, default_value_t = 7)]
    seed: u64,
    /// Worker threads.
    #[arg(long, default_value_t = 2)]
    jobs: usize,
    /// Seconds after which a case is a hang.
    #[arg(long, default_value_t = 5.0)]
    hang: f64,
    /// Only these kinds (scenario, decision, log); all if none.
    #[arg(long)]
    kind: Vec<String>,
    /// Keep the first case of every failure group under crates/fuzz/regressions/.
    #[arg(long)]
    save: bool,
}

fn main() -> Result<()> {
    let args = Args::parse();
    let kinds = if args.kind.is_empty() {
        Kind::ALL.to_vec()
    } else {
        args.kind
            .iter()
            .map(|k| Kind::from_name(k).ok_or_else(|| anyhow::anyhow!("no kind `{k}`")))
            .collect::<Result<_>>()?
    };
    anyhow::ensure!(
        args.hang > 0.0 && args.hang.is_finite(),
        "--hang must be a positive number of seconds"
    );
    let start = Instant::now();
    let bases = rae_fuzz::load_bases(&bases::workspace_root(), &kinds)?;
    println!("bases ready in {:.1} s", start.elapsed().as_secs_f64());
    let config = driver::Config {
        cases: args.cases,
        seed: args.seed,
        jobs: args.jobs,
        hang_after: Duration::from_secs_f64(args.hang),
        kinds,
    };
    let report = driver::run(&bases, &config);
    println!("{}", summary::full(&report));
    if args.save {
        for f in regress::save(&regress::folder(), &bases::workspace_root(), &report)? {
            println!("kept regressions/{f}");
        }
    }
    Ok(())
}
