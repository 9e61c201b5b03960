//! `rae`: run the paper's trials on the simulated Mobipick, or one scenario.

mod live;
mod logs;
mod paper;
mod report;
mod sweep;

use anyhow::{bail, Context, Result};
use clap::{Args, Parser, Subcommand, ValueEnum};
use mobipick::Scenario;
use simrobot::{Chooser, RunOptions, TrialResult};
use std::io::IsTerminal;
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

/// How a run is set up, overriding the scenario files.
#[derive(Args)]
struct RunArgs {
    /// Seed (overrides the files').
    #[arg(long)]
    seed: Option<u64>,
    /// Rollouts per decision (overrides the files').
    #[arg(long)]
    rollouts: Option<u32>,
    /// How the actor chooses.
    #[arg(long, value_enum, default_value = "planner")]
    mode: ModeArg,
}

impl RunArgs {
    fn options(&self, record_rollouts: bool) -> RunOptions {
        RunOptions {
            chooser: chooser(self.mode),
            seed: self.seed,
            rollouts: self.rollouts,
            record_rollouts,
            ..RunOptions::default()
        }
    }
}

/// Where to write a run's logs.
#[derive(Args)]
struct LogArgs {
    /// Write the run's JSON-lines log (schema: crates/runlog/SCHEMA.md); for
    /// trials, one file per trial (run.jsonl -> run-1.1.jsonl).
    #[arg(long, value_name = "FILE")]
    log: Option<PathBuf>,
    /// Write the run as an MCAP file (Foxglove etc.); for trials, one file per trial.
    #[arg(long, value_name = "FILE")]
    mcap: Option<PathBuf>,
}

#[derive(Clone, Copy, ValueEnum)]
enum FigureArg {
    /// The rollout heatmap (one row per scenario, one column per planner call).
    Heatmap,
    /// The refinement tree of the run.
    Tree,
    /// The frustum visibility check, visible and not.
    Frustum,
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
        #[command(flatten)]
        run: RunArgs,
        /// Write Table II (Markdown, CSV) and the figures into this folder.
        #[arg(long)]
        report: Option<PathBuf>,
        #[command(flatten)]
        logs: LogArgs,
    },
    /// Draw one figure from scenario runs: heatmap, tree or frustum.
    Plot {
        /// Which figure.
        #[arg(value_enum)]
        figure: FigureArg,
        /// Scenario files (heatmap: one row each; tree, frustum: the first),
        /// or, for the heatmap, JSON-lines logs written with `--log`.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Output file (.svg, .png, or .dot for the tree).
        #[arg(long)]
        out: PathBuf,
        /// The object of the frustum figure.
        #[arg(long, default_value = "mustard")]
        object: String,
        /// Seed (overrides the files').
        #[arg(long)]
        seed: Option<u64>,
        /// Rollouts per decision (overrides the files').
        #[arg(long)]
        rollouts: Option<u32>,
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
    /// Measure the planner on a real decision (a short version of `cargo bench`).
    Bench {
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
        /// The decision to plan (saved by `rae save-decision`).
        #[arg(long, default_value = "benches/data/decision-1.1.json")]
        decision: PathBuf,
        /// The scenario the decision comes from.
        #[arg(long, default_value = "scenarios/1.1-box-used.toml")]
        scenario: PathBuf,
    },
    /// Save the first collection decision of a scenario's seeded run, for benchmarks.
    SaveDecision {
        /// The scenario.
        #[arg(long, default_value = "scenarios/1.1-box-used.toml")]
        scenario: PathBuf,
        /// Where to write it.
        #[arg(long, default_value = "benches/data/decision-1.1.json")]
        out: PathBuf,
    },
    /// Run one scenario and print what the robot does.
    Run {
        /// The scenario file.
        file: PathBuf,
        #[command(flatten)]
        run: RunArgs,
        /// Print the result as JSON.
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        logs: LogArgs,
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
            std::process::ExitCode::from(rae_cli::exit::exit_code(&e))
        }
    }
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Cmd::Trials { dir, json, run, report, logs: LogArgs { log, mcap } } => {
            let logfiles = logs::LogFiles { log, mcap };
            let opts = run.options(report.is_some() || logfiles.any());
            let mut results = Vec::new();
            let mut runs = Vec::new();
            let files = scenario_files(&dir)?;
            let progress = !json && std::io::stderr().is_terminal();
            for (k, f) in files.iter().enumerate() {
                if progress {
                    eprint!("\r[{}/{}] {:<40}", k + 1, files.len(), f.display());
                }
                let sc = Scenario::load(f)?;
                let run = simrobot::run(&sc, &opts)
                    .with_context(|| format!("running {}", f.display()))?;
                logfiles
                    .for_trial(&sc.trial)
                    .write(&sc, &opts, &run)
                    .with_context(|| format!("logging {}", f.display()))?;
                results.push(run.result.clone());
                if report.is_some() {
                    runs.push((sc, run));
                }
            }
            if progress {
                eprint!("\r{:<60}\r", "");
            }
            if json {
                println!("{}", serde_json::to_string_pretty(&results)?);
            } else {
                print_table(&results);
            }
            if let Some(dir) = report {
                for path in report::write_report(&dir, &runs)? {
                    if !json {
                        println!("wrote {}", path.display());
                    }
                }
            }
        }
        Cmd::Plot { figure, files, out, object, seed, rollouts } => {
            let opts =
                RunOptions { seed, rollouts, record_rollouts: true, ..RunOptions::default() };
            let is_log = |f: &PathBuf| f.extension().is_some_and(|e| e == "jsonl");
            if matches!(figure, FigureArg::Heatmap) && files.iter().all(is_log) {
                let rows: Vec<figures::HeatmapRow> =
                    files.iter().map(|f| report::heatmap_row_from_log(f)).collect::<Result<_>>()?;
                figures::Heatmap::new(&rows, figures::HeatmapOptions::default())?.write(&out)?;
                println!("wrote {}", out.display());
                return Ok(());
            }
            let mut runs = Vec::new();
            for f in &files {
                let sc = Scenario::load(f)?;
                let run = match figure {
                    FigureArg::Frustum => None,
                    _ => Some(
                        simrobot::run(&sc, &opts)
                            .with_context(|| format!("running {}", f.display()))?,
                    ),
                };
                runs.push((sc, run));
            }
            let (sc, run) = &runs[0];
            match figure {
                FigureArg::Heatmap => {
                    let labelled: Vec<(String, &simrobot::TrialRun)> = runs
                        .iter()
                        .filter_map(|(sc, r)| {
                            r.as_ref().map(|r| (format!("Trial {} ({})", sc.trial, sc.name), r))
                        })
                        .collect();
                    report::heatmap(&labelled)?.write(&out)?;
                }
                FigureArg::Tree => {
                    let t = report::tree(sc, run.as_ref().context("the run is missing")?)?;
                    if out.extension().is_some_and(|e| e == "dot") {
                        std::fs::write(&out, t.dot())?;
                    } else {
                        t.write(&out)?;
                    }
                }
                FigureArg::Frustum => {
                    report::frustum(sc, &object)?.write(&out)?;
                }
            }
            println!("wrote {}", out.display());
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
        Cmd::Bench { json, decision, scenario } => {
            let sc = Scenario::load(&scenario)?;
            let dec = upom::Decision::load(&decision)?;
            let f = simrobot::bench::quick(&sc, &dec)?;
            if json {
                println!("{}", serde_json::to_string(&f)?);
            } else {
                println!(
                    "rollouts per second (1 thread, 10,000 rollouts): {:.0}",
                    f.rollouts_per_s
                );
                println!(
                    "100-rollout call, median:                        {:.3} ms",
                    f.call_ms_nro100
                );
                println!(
                    "2 workers over 1 at 10,000 rollouts:             {:.2}x",
                    f.parallel_speedup
                );
                println!(
                    "tree after 100,000 rollouts:                     {:.1} MB ({} nodes)",
                    f.tree_mb_100k, f.tree_nodes_100k
                );
                println!(
                    "50 ms deadline, error:                           {:+.1} %",
                    f.deadline_error_pct
                );
            }
        }
        Cmd::SaveDecision { scenario, out } => {
            let sc = Scenario::load(&scenario)?;
            let dec = simrobot::bench::first_collection_decision(&sc, sc.seed)
                .with_context(|| format!("{} made no collection decision", scenario.display()))?;
            if let Some(dir) = out.parent() {
                std::fs::create_dir_all(dir)?;
            }
            dec.save(&out)?;
            println!("saved {} ({} record entries)", out.display(), dec.record.entries.len());
        }
        Cmd::Run { file, run: args, json, logs: LogArgs { log, mcap } } => {
            let sc = Scenario::load(&file)?;
            let logfiles = logs::LogFiles { log, mcap };
            let opts = args.options(logfiles.any());
            let domain = sc.domain();
            let live = !json && std::io::stdout().is_terminal();
            let mut view = live::LiveView::default();
            let run = simrobot::run_observed(&sc, &opts, &mut |actor| {
                if live {
                    view.update(actor, &domain);
                }
            })?;
            logfiles.write(&sc, &opts, &run)?;
            if json {
                println!("{}", serde_json::to_string_pretty(&run.result)?);
                return Ok(());
            }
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
