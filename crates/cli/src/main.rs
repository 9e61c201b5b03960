//! `rae`: run the paper's trials on the simulated Mobipick, or one scenario.

mod paper;
mod sweep;

use anyhow::{bail, Context, Result};
use clap::{Parser, Subcommand, ValueEnum};
use mobipick::Scenario;
use simrobot::{Chooser, RunOptions, TrialResult};
use std::path::{Path, PathBuf};

#[derive(Parser)]
#[command(
    name = "rae",
    version,
    about = "Acting and planning with hierarchical operational models (RAE + UPOM)"
)]
struct Cli {
    #[command(subcommand)]
    command: Cmd,
}

#[derive(Clone, Copy, ValueEnum)]
enum ModeArg {
    /// UPOM chooses.
    Planner,
    /// The first applicable instance (no planning).
    First,
    /// A random applicable instance (no planning).
    Random,
}

#[derive(Subcommand)]
enum Cmd {
    /// Run the six trials of the paper's Table II and print the table.
    Trials {
        /// Folder of scenario files.
        #[arg(long, default_value = "scenarios")]
        dir: PathBuf,
        /// Print a JSON array instead of the table.
        #[arg(long)]
        json: bool,
        /// Seed (overrides each file's).
        #[arg(long)]
        seed: Option<u64>,
        /// Rollouts per decision (overrides each file's).
        #[arg(long)]
        rollouts: Option<u32>,
        /// How the actor chooses.
        #[arg(long, value_enum, default_value = "planner")]
        mode: ModeArg,
    },
    /// Run every scenario over many seeds and print the rates of what the tests check.
    Sweep {
        /// Folder of scenario files.
        #[arg(long, default_value = "scenarios")]
        dir: PathBuf,
        /// Seeds 1..=N.
        #[arg(long, default_value_t = 200)]
        seeds: u64,
        /// Rollouts per decision (overrides each file's).
        #[arg(long)]
        rollouts: Option<u32>,
        /// How the actor chooses.
        #[arg(long, value_enum, default_value = "planner")]
        mode: ModeArg,
        /// Parallel runs (each run is deterministic on its own).
        #[arg(long, default_value_t = 2)]
        jobs: usize,
    },
    /// Run one scenario and print what the robot does.
    Run {
        /// The scenario file.
        file: PathBuf,
        /// Seed (overrides the file's).
        #[arg(long)]
        seed: Option<u64>,
        /// Rollouts per decision (overrides the file's).
        #[arg(long)]
        rollouts: Option<u32>,
        /// How the actor chooses.
        #[arg(long, value_enum, default_value = "planner")]
        mode: ModeArg,
        /// Print the result as JSON.
        #[arg(long)]
        json: bool,
    },
}

fn chooser(m: ModeArg) -> Chooser {
    match m {
        ModeArg::Planner => Chooser::Planner,
        ModeArg::First => Chooser::First,
        ModeArg::Random => Chooser::Random,
    }
}

fn scenario_files(dir: &Path) -> Result<Vec<PathBuf>> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .with_context(|| format!("reading scenario folder {}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    if files.is_empty() {
        bail!("no scenario files (*.toml) in {}", dir.display());
    }
    Ok(files)
}

fn main() -> std::process::ExitCode {
    match run(Cli::parse()) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("rae: {e:#}");
            std::process::ExitCode::FAILURE
        }
    }
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Cmd::Trials { dir, json, seed, rollouts, mode } => {
            let opts =
                RunOptions { chooser: chooser(mode), seed, rollouts, ..RunOptions::default() };
            let mut results = Vec::new();
            for f in scenario_files(&dir)? {
                let sc = Scenario::load(&f)?;
                let run = simrobot::run(&sc, &opts)
                    .with_context(|| format!("running {}", f.display()))?;
                results.push(run.result);
            }
            if json {
                println!("{}", serde_json::to_string_pretty(&results)?);
            } else {
                print_table(&results);
            }
        }
        Cmd::Sweep { dir, seeds, rollouts, mode, jobs } => {
            println!("{}", sweep::header());
            for f in scenario_files(&dir)? {
                let sc = Scenario::load(&f)?;
                let base = RunOptions { chooser: chooser(mode), rollouts, ..RunOptions::default() };
                let rows = sweep::run(&sc, &base, seeds, jobs.max(1))
                    .with_context(|| format!("sweeping {}", f.display()))?;
                println!("{}", sweep::line(&sc, &rows));
            }
        }
        Cmd::Run { file, seed, rollouts, mode, json } => {
            let sc = Scenario::load(&file)?;
            let opts =
                RunOptions { chooser: chooser(mode), seed, rollouts, ..RunOptions::default() };
            let run = simrobot::run(&sc, &opts)?;
            if json {
                println!("{}", serde_json::to_string_pretty(&run.result)?);
                return Ok(());
            }
            for h in &run.world.log {
                println!("{:>8}  {}", h.at, h.what);
            }
            println!();
            for d in &run.report.decisions {
                let c = &d.candidates[d.chosen];
                println!(
                    "{:>8}  decision {:?}: {} (Q {:.2}, {} of {} candidates, {:?})",
                    d.at,
                    d.task,
                    c.instance,
                    c.q,
                    d.chosen + 1,
                    d.candidates.len(),
                    d.by
                );
            }
            let domain = sc.domain();
            for root in &run.report.roots {
                if !root.event {
                    println!(
                        "\n{}",
                        opmodel::render_text(&domain, &opmodel::refinement_tree(&root.record))
                    );
                }
            }
            print_table(&[run.result]);
        }
    }
    Ok(())
}

fn print_table(results: &[TrialResult]) {
    println!(
        "{:<6} {:<32} {:>9} {:>7} {:>9} {:>8} {:>5}  | paper: {:>7} {:>5} {:>8} {:>7}",
        "trial",
        "description",
        "utility",
        "objs",
        "plan (s)",
        "act (s)",
        "box",
        "utility",
        "objs",
        "plan (s)",
        "act (s)"
    );
    for r in results {
        let p = paper::row(&r.trial);
        let (pu, po, pp, pa) = match p {
            Some(p) => (
                format!("{:.2}", p.utility),
                format!("{}/4", p.collected),
                p.planning_s.map_or("N/A".into(), |x| format!("{x:.2}")),
                format!("{:.0}", p.acting_s),
            ),
            None => ("-".into(), "-".into(), "-".into(), "-".into()),
        };
        println!(
            "{:<6} {:<32} {:>9.2} {:>7} {:>9.3} {:>8.0} {:>5}  | {:>14} {:>5} {:>8} {:>7}",
            r.trial,
            r.name,
            r.utility,
            format!("{}/{}", r.collected, r.total),
            r.planning_s,
            r.acting_s,
            if r.box_used { "yes" } else { "no" },
            pu,
            po,
            pp,
            pa
        );
    }
}
