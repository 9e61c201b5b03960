//! `rae`: run the paper's trials on the simulated Mobipick, or one scenario.

mod calibrate;
mod clash;
mod eval;
mod faults;
mod foxglove;
mod generate;
mod learn;
mod learn_runs;
mod learn_train;
mod live;
mod logs;
mod mobipick_eval;
mod paper;
mod policy_arg;
mod report;
mod ros2cmd;
mod suite_runs;
mod suites;
mod sweep;

use anyhow::{Context, Result};
use clap::{Args, Parser, Subcommand, ValueEnum};
use mobipick::Scenario;
use rae::Platform;
use rae_cli::exit::BadInput;
use rae_cli::{flags, outln};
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
    #[command(flatten)]
    planner: PlannerArgs,
    /// How the actor chooses.
    #[arg(long, value_enum, default_value = "planner")]
    mode: ModeArg,
}

impl RunArgs {
    fn options(&self, record_rollouts: bool) -> Result<RunOptions> {
        Ok(RunOptions {
            chooser: chooser(self.mode),
            seed: self.seed,
            record_rollouts,
            ..self.planner.options()?
        })
    }
}

/// Planner settings that override the scenario files'.
#[derive(Args)]
struct PlannerArgs {
    /// Rollouts per decision (overrides the files').
    #[arg(long)]
    rollouts: Option<u32>,
    /// Per-decision planning deadline in wall-clock seconds (overrides the
    /// files'): the planner answers with the best so far when it passes.
    /// A deadline-bound run is not byte-reproducible.
    #[arg(long, value_name = "SECONDS")]
    deadline: Option<f64>,
    /// Parallel planner workers (overrides the files').
    #[arg(long)]
    workers: Option<usize>,
}

impl PlannerArgs {
    /// The overrides, checked against their ranges.
    fn options(&self) -> Result<RunOptions> {
        flags::check_opt("--rollouts", self.rollouts.map(f64::from))?;
        flags::check_opt("--deadline", self.deadline)?;
        flags::check_opt("--workers", self.workers.map(|w| w as f64))?;
        Ok(RunOptions {
            rollouts: self.rollouts,
            deadline_s: self.deadline,
            workers: self.workers,
            ..RunOptions::default()
        })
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
    /// Mean utility against UPOM's rollouts, per UCB rule, from a `rae
    /// eval` summary.json (first and random as horizontal lines).
    EvalUtility,
    /// Success ratio and retries per root task per mode, from a `rae eval`
    /// summary.json.
    EvalRatios,
    /// Mean regret against rollouts (log-log), from regret JSON-lines files
    /// (`cargo run --release -p upom --example regret -- --json`), one
    /// series each; LABEL=FILE names a series (default: the file's stem).
    Regret,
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
        #[command(flatten)]
        planner: PlannerArgs,
        /// For benchmark domains' problem files: follow the reference's rules.
        #[arg(long)]
        reference_rules: bool,
    },
    /// Run every scenario over many seeds and print the rates of what the tests check.
    Sweep {
        /// Folder of scenario files.
        #[arg(long, default_value = "scenarios")]
        dir: PathBuf,
        /// Seeds 1..=N.
        #[arg(long, default_value_t = 200)]
        seeds: u64,
        #[command(flatten)]
        planner: PlannerArgs,
        /// How the actor chooses.
        #[arg(long, value_enum, default_value = "planner")]
        mode: ModeArg,
        /// Parallel runs (each run is deterministic on its own).
        #[arg(long, default_value_t = 2)]
        jobs: usize,
        /// For a folder of a benchmark domain's problem files: follow the
        /// reference's rules where ours differ.
        #[arg(long)]
        reference_rules: bool,
    },
    /// Measure the planner on a real decision (a short version of `cargo bench`).
    Bench {
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
        /// The decision to plan (saved by `rae save-decision`) [default:
        /// benches/data/decision-1.1.json, in the repository's root].
        #[arg(long)]
        decision: Option<PathBuf>,
        /// The scenario the decision comes from [default:
        /// scenarios/1.1-box-used.toml, in the repository's root].
        #[arg(long)]
        scenario: Option<PathBuf>,
    },
    /// Save the first collection decision of a scenario's seeded run, for benchmarks.
    SaveDecision {
        /// The scenario [default: scenarios/1.1-box-used.toml, in the
        /// repository's root].
        #[arg(long)]
        scenario: Option<PathBuf>,
        /// Where to write it.
        #[arg(long, default_value = "benches/data/decision-1.1.json")]
        out: PathBuf,
    },
    /// Check input files without running anything: scenarios (.toml),
    /// logs (.jsonl), saved decisions (.json, against `--scenario`).
    Check {
        /// The files.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// The scenario a decision file belongs to (needed for decision
        /// files); given, a log's tasks, commands and states are checked
        /// against its domain too.
        #[arg(long)]
        scenario: Option<PathBuf>,
        #[command(flatten)]
        planner: PlannerArgs,
    },
    /// Print the accepted range of every numeric scenario field and flag
    /// (the table of RELIABILITY.md), as Markdown.
    Ranges,
    /// Write a generated lab as a scenario file to stdout: exactly N tools
    /// and a box on M tables, drawn from a seed (the lab grows to fit).
    Generate(generate::GenerateArgs),
    /// Compare the acting modes (first, random, upom) over generated
    /// scenarios times seeds: mean utility with 95 % intervals, paired
    /// differences; one share of it with --shard, merged by `eval merge`.
    Eval(eval::EvalArgs),
    /// Learning from the planner: `rae learn data` writes planner decisions
    /// as a dataset (Arrow IPC; docs/learning-data.md).
    Learn(learn::LearnArgs),
    /// Fit a scenario's estimates from run logs of it (Bayesian, the
    /// scenario's values as the prior) and write them to a new scenario
    /// file; print what moved, with intervals and observations.
    Calibrate(calibrate::CalibrateArgs),
    /// Run one scenario and print what the robot does (with --ros2: on a
    /// robot already serving over ROS 2, e.g. `rae robot-sim --ros2`).
    Run {
        /// The scenario file.
        file: PathBuf,
        #[command(flatten)]
        run: RunArgs,
        /// Choose with this policy model (`rae learn train --kind policy`)
        /// instead of --mode: the candidate it scores highest, no planning.
        #[arg(long, value_name = "MODEL")]
        policy: Option<PathBuf>,
        /// Print the result as JSON.
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        logs: LogArgs,
        #[command(flatten)]
        ros: ros2cmd::RosArgs,
        /// With --ros2: how long to wait for the robot's servers at start,
        /// s (default: the configuration's, 10; 0: do not wait).
        #[arg(long, value_name = "SECONDS")]
        wait_robot: Option<f64>,
        #[command(flatten)]
        fox: foxglove::FoxgloveArgs,
        /// For a benchmark domain's problem file: follow the reference's
        /// rules where ours differ (see `rae eval --reference-rules`).
        #[arg(long)]
        reference_rules: bool,
        /// For a benchmark domain's problem file: our planner's and actor's
        /// rules on the reference's world and cost booking (its world's
        /// departures and a failed command booked 20), so that success and
        /// efficiency compare like for like with `--reference-rules`.
        #[arg(long, conflicts_with = "reference_rules")]
        reference_world: bool,
        /// For a benchmark domain's problem file: let the planner's rollouts
        /// see the other root tasks, `open` (the bare flag) or `scheduled`
        /// (also those to arrive later); see docs/shared-roots.md.
        #[arg(long, value_name = "WHICH", num_args = 0..=1, default_missing_value = "open")]
        shared_roots: Option<String>,
    },
    /// The simulated Mobipick as a ROS 2 node: serves every command of the
    /// scenario's domain (drives as nav2 NavigateToPose, the rest as
    /// rae_interfaces Command), publishes /clock and e-stop events.
    RobotSim {
        /// The scenario file (the lab, its objects and faults).
        file: PathBuf,
        #[command(flatten)]
        ros: ros2cmd::RosArgs,
        /// How much faster than the wall clock the robot runs.
        #[arg(long, default_value_t = 50.0)]
        speedup: f64,
        /// Seed of the world's outcomes (else the scenario's).
        #[arg(long)]
        seed: Option<u64>,
        /// Commands whose servers another process provides (comma-separated).
        #[arg(long, value_delimiter = ',')]
        without: Vec<String>,
    },
    /// The actor as a ROS 2 node: root tasks arrive as RunTask goals.
    Serve {
        /// The scenario file (the domain: layout, estimates, utility).
        file: PathBuf,
        #[command(flatten)]
        run: RunArgs,
        #[command(flatten)]
        ros: ros2cmd::RosArgs,
        /// How long to wait for the robot's servers at start, s (default:
        /// the configuration's, 10; 0: do not wait).
        #[arg(long, value_name = "SECONDS")]
        wait_robot: Option<f64>,
        /// Stop after this many goals have ended.
        #[arg(long)]
        max_goals: Option<usize>,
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
        .map_err(|e| BadInput(format!("scenario folder {}: {e}", dir.display())))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    if files.is_empty() {
        return Err(BadInput(format!("no scenario files (*.toml) in {}", dir.display())).into());
    }
    Ok(files)
}

/// The scenario `bench` and `save-decision` take when none is given.
const DEFAULT_SCENARIO: &str = "scenarios/1.1-box-used.toml";
/// The decision `bench` plans when none is given.
const DEFAULT_DECISION: &str = "benches/data/decision-1.1.json";

/// The input a flag names, or its default (a path in the repository, from
/// its root); a default that is not there is an error naming the flag.
fn default_input(given: Option<PathBuf>, default: &str, flag: &str) -> Result<PathBuf> {
    if let Some(path) = given {
        return Ok(path);
    }
    let path = PathBuf::from(default);
    if !path.exists() {
        return Err(BadInput(format!(
            "no {flag} given, and its default {default} (a file of the repository, from its root) is not in this folder: give {flag} FILE"
        ))
        .into());
    }
    Ok(path)
}

/// The run spec of a benchmark problem from `rae run`'s flags (seed 1
/// unless given; the planner at the reference's C = 2).
fn benchmark_spec(
    args: &RunArgs,
    rules: suite::Rules,
    shared_roots: Option<&str>,
) -> Result<suite::RunSpec> {
    benchmark_spec_of(&args.planner, args.mode, args.seed, rules, shared_roots)
}

/// The rules `--reference-rules` asks for (ours without it).
fn rules_of(reference_rules: bool) -> suite::Rules {
    if reference_rules {
        suite::Rules::reference()
    } else {
        suite::Rules::ours()
    }
}

/// [`benchmark_spec`] from its parts (for the commands without a `RunArgs`).
fn benchmark_spec_of(
    planner: &PlannerArgs,
    mode: ModeArg,
    seed: Option<u64>,
    mut rules: suite::Rules,
    shared_roots: Option<&str>,
) -> Result<suite::RunSpec> {
    let opts = planner.options()?;
    let mode = match mode {
        ModeArg::First => rae::Mode::First,
        ModeArg::Random => rae::Mode::Random,
        ModeArg::Planner => {
            let mut p = suites::planner(opts.rollouts.unwrap_or(100));
            p.deadline_s = opts.deadline_s;
            p.workers = opts.workers.unwrap_or(1);
            rae::Mode::Plan(p)
        }
    };
    if let Some(which) = shared_roots {
        rules.shared_roots = serde_json::from_value(serde_json::Value::String(which.into()))
            .map_err(|_| {
                BadInput(format!("--shared-roots: `{which}` is none of off, open, scheduled"))
            })?;
    }
    Ok(suite::RunSpec { mode, seed: seed.unwrap_or(1), rules })
}

/// What kind of input file a path names, by its extension.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum FileKind {
    Scenario,
    Log,
    Decision,
}

fn file_kind(path: &Path) -> Result<FileKind> {
    match path.extension().and_then(|e| e.to_str()) {
        Some("toml") => Ok(FileKind::Scenario),
        Some("jsonl") => Ok(FileKind::Log),
        Some("json") => Ok(FileKind::Decision),
        _ => Err(BadInput(format!(
            "{}: not a scenario (.toml), log (.jsonl) or decision (.json) file",
            path.display()
        ))
        .into()),
    }
}

/// Load a scenario and check the planner settings it gives with `opts`.
fn load_scenario(path: &Path, opts: &RunOptions) -> Result<Scenario> {
    let sc = Scenario::load(path)?;
    if let Some(problem) = simrobot::planner_settings(&sc, opts).problem() {
        return Err(BadInput(format!("{}: {problem}", path.display())).into());
    }
    Ok(sc)
}

fn main() -> std::process::ExitCode {
    let cli = Cli::parse();
    // No panic may end the program with a backtrace and 101: should one
    // escape (a bug), it is reported as a failure.
    let outcome = std::panic::catch_unwind(|| run(cli))
        .unwrap_or_else(|_| Err(anyhow::anyhow!("internal error (a bug): see the message above")));
    match outcome {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) if rae_cli::output::is_closed(&e) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("rae: {e:#}");
            std::process::ExitCode::from(rae_cli::exit::exit_code(&e))
        }
    }
}

fn run(cli: Cli) -> Result<()> {
    // A problem file of a benchmark domain (`domain = "fetch"`) runs and is
    // checked by its domain's suite.
    match &cli.command {
        Cmd::Run {
            file,
            run: args,
            json,
            ros,
            logs,
            fox,
            reference_rules,
            reference_world,
            shared_roots,
            policy,
            ..
        } => {
            if let Some((s, text)) = suites::benchmark_file(file)? {
                if ros.ros2 || logs.log.is_some() || logs.mcap.is_some() || fox.any() {
                    return Err(BadInput(format!(
                        "{}: --ros2, --log, --mcap and --foxglove run Mobipick scenarios only (this file's domain is {})",
                        file.display(),
                        s.name()
                    ))
                    .into());
                }
                let rules = if *reference_world {
                    suite::Rules::ours_in_reference_world()
                } else {
                    rules_of(*reference_rules)
                };
                let mut spec = benchmark_spec(args, rules, shared_roots.as_deref())?;
                if let Some(p) = policy {
                    spec.mode =
                        rae::Mode::Learned(policy_arg::load_for_domain(p, s.name().as_str())?);
                }
                return suites::run(s, &text, file, &spec, *json);
            }
            if shared_roots.is_some() {
                return Err(BadInput(format!(
                    "{}: --shared-roots is for benchmark domains' problem files only (a Mobipick scenario plans each root alone)",
                    file.display()
                ))
                .into());
            }
            if *reference_rules || *reference_world {
                return Err(BadInput(format!(
                    "{}: --reference-rules and --reference-world are for benchmark domains' problem files only (this is a Mobipick scenario)",
                    file.display()
                ))
                .into());
            }
        }
        Cmd::Check { files, .. } => {
            let mut rest = Vec::new();
            for f in files {
                match suites::benchmark_file(f)? {
                    Some((s, text)) => {
                        let p = suites::check(s, &text, f)?;
                        outln!(
                            "{}: valid ({} problem {}, {} root tasks)",
                            f.display(),
                            s.name(),
                            p.name,
                            p.roots
                        )?;
                    }
                    None => rest.push(f.clone()),
                }
            }
            if rest.is_empty() {
                return Ok(());
            }
            if rest.len() < files.len() {
                let Cmd::Check { scenario, planner, .. } = cli.command else {
                    unreachable!("matched as Check above")
                };
                return run(Cli { command: Cmd::Check { files: rest, scenario, planner } });
            }
        }
        _ => {}
    }
    match cli.command {
        Cmd::Trials { dir, json, run, report, logs: LogArgs { log, mcap } } => {
            let logfiles = logs::LogFiles { log, mcap };
            let opts = run.options(report.is_some() || logfiles.any())?;
            let mut results = Vec::new();
            let mut runs = Vec::new();
            let files = scenario_files(&dir)?;
            let scenarios: Vec<Scenario> =
                files.iter().map(|f| load_scenario(f, &opts)).collect::<Result<_>>()?;
            let trials: Vec<String> = scenarios.iter().map(|sc| sc.trial.clone()).collect();
            logfiles.refuse_clashes(&files, Some(&trials))?;
            let progress = !json && std::io::stderr().is_terminal();
            for (k, (f, sc)) in files.iter().zip(scenarios).enumerate() {
                if progress {
                    eprint!("\r[{}/{}] {:<40}", k + 1, files.len(), f.display());
                }
                let logs = logfiles.for_trial(&sc.trial);
                let run = if report.is_some() {
                    // The report's heatmap needs the rollouts in the report.
                    let mut truth = mobipick_foxglove::TruthLog::default();
                    let run = simrobot::run_observed(&sc, &opts, &mut |a| {
                        logs::note_truth(&mut truth, a)
                    })
                    .with_context(|| format!("running {}", f.display()))?;
                    logs.write(&sc, &opts, &run, Some(&truth))
                        .with_context(|| format!("logging {}", f.display()))?;
                    run
                } else {
                    logs.run(&sc, &opts, &mut |_| {})
                        .with_context(|| format!("running {}", f.display()))?
                };
                results.push(run.result.clone());
                if report.is_some() {
                    runs.push((sc, run));
                }
            }
            if progress {
                eprint!("\r{:<60}\r", "");
            }
            if json {
                outln!("{}", serde_json::to_string_pretty(&results)?)?;
            } else {
                print_table(&results)?;
            }
            if let Some(dir) = report {
                for path in report::write_report(&dir, &runs)? {
                    if !json {
                        outln!("wrote {}", path.display())?;
                    }
                }
            }
        }
        Cmd::Plot { figure, files, out, object, seed, planner, reference_rules } => {
            // The file name says the format: a bad one is bad input, found
            // before anything runs (a tree may also be written as .dot).
            let dot =
                matches!(figure, FigureArg::Tree) && out.extension().is_some_and(|e| e == "dot");
            if !dot {
                figures::Format::from_path(&out).map_err(|e| BadInput(e.to_string()))?;
            }
            // The evaluation's figures are drawn from its files, not from runs.
            let from_files = match figure {
                FigureArg::EvalUtility => Some(eval::Figure::Utility),
                FigureArg::EvalRatios => Some(eval::Figure::Ratios),
                FigureArg::Regret => Some(eval::Figure::Regret),
                FigureArg::Heatmap | FigureArg::Tree | FigureArg::Frustum => None,
            };
            if let Some(f) = from_files {
                eval::plot(f, &files, &out)?;
                outln!("wrote {}", out.display())?;
                return Ok(());
            }
            let mixed = matches!(figure, FigureArg::Heatmap);
            if let Some(found) = suite_runs::domain_of_files(&files, mixed)? {
                if matches!(figure, FigureArg::Frustum) {
                    return Err(BadInput(format!(
                        "{}: the frustum figure is Mobipick's (a camera over its tables); this \
                         file's domain is {}",
                        files[0].display(),
                        found[0].0.name()
                    ))
                    .into());
                }
                let spec = benchmark_spec_of(
                    &planner,
                    ModeArg::Planner,
                    seed,
                    rules_of(reference_rules),
                    None,
                )?;
                // A heatmap has a row per file; the tree is the first file's.
                let n = if matches!(figure, FigureArg::Heatmap) { files.len() } else { 1 };
                let runs = suite_runs::traces(&files[..n], &found[..n], &spec)?;
                if matches!(figure, FigureArg::Heatmap) {
                    suite_runs::heatmap(&runs)?.write(&out)?;
                } else {
                    let t = suite_runs::tree(&runs[0].0, &runs[0].1)?;
                    if dot {
                        std::fs::write(&out, t.dot())?;
                    } else {
                        t.write(&out)?;
                    }
                }
                outln!("wrote {}", out.display())?;
                return Ok(());
            } else if reference_rules {
                return Err(BadInput(
                    "--reference-rules is for the figures of benchmark domains' problem files"
                        .into(),
                )
                .into());
            }
            let opts = RunOptions { seed, record_rollouts: true, ..planner.options()? };
            let kinds: Vec<FileKind> = files.iter().map(|f| file_kind(f)).collect::<Result<_>>()?;
            let wanted = match figure {
                FigureArg::Heatmap if kinds[0] == FileKind::Log => FileKind::Log,
                _ => FileKind::Scenario,
            };
            if let Some(k) = kinds.iter().position(|&k| k != wanted) {
                return Err(BadInput(format!(
                    "{}: expected {} like {}, got a {:?} file (a figure is drawn from \
                     scenarios, or a heatmap from logs, not both)",
                    files[k].display(),
                    if wanted == FileKind::Log { "a log (.jsonl)" } else { "a scenario (.toml)" },
                    files[0].display(),
                    kinds[k]
                ))
                .into());
            }
            if wanted == FileKind::Log {
                report::heatmap_from_logs(&files)?.write(&out)?;
                outln!("wrote {}", out.display())?;
                return Ok(());
            }
            let mut runs = Vec::new();
            for f in &files {
                let sc = load_scenario(f, &opts)?;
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
                // Drawn above, from their files.
                FigureArg::EvalUtility | FigureArg::EvalRatios | FigureArg::Regret => {}
            }
            outln!("wrote {}", out.display())?;
        }
        Cmd::Sweep { dir, seeds, planner, mode, jobs, reference_rules } => {
            flags::check("--seeds", seeds as f64)?;
            flags::check("--jobs", jobs as f64)?;
            let files = scenario_files(&dir)?;
            if let Some(found) = suite_runs::domain_of_files(&files, false)? {
                // Problems in the reference's order (problem2 before problem10).
                let mut runs: Vec<_> = files.iter().zip(found).collect();
                runs.sort_by_key(|(f, _)| suites::problem_order(f));
                let spec =
                    benchmark_spec_of(&planner, mode, None, rules_of(reference_rules), None)?;
                outln!("{}", suite_runs::header())?;
                for (f, (s, text)) in &runs {
                    let rows = suite_runs::sweep(*s, text, f, &spec, seeds, jobs)?;
                    outln!("{}", suite_runs::line(f, &rows))?;
                }
                return Ok(());
            }
            if reference_rules {
                return Err(BadInput(format!(
                    "{}: --reference-rules is for benchmark domains' problem files (these are Mobipick scenarios)",
                    dir.display()
                ))
                .into());
            }
            let base = RunOptions { chooser: chooser(mode), ..planner.options()? };
            let scenarios: Vec<Scenario> =
                files.iter().map(|f| load_scenario(f, &base)).collect::<Result<_>>()?;
            outln!("{}", sweep::header())?;
            for (f, sc) in files.iter().zip(&scenarios) {
                let rows = sweep::run(sc, &base, seeds, jobs)
                    .with_context(|| format!("sweeping {}", f.display()))?;
                outln!("{}", sweep::line(sc, &rows))?;
            }
        }
        Cmd::Eval(args) => eval::run(args)?,
        Cmd::Learn(args) => learn::run(args)?,
        Cmd::Calibrate(args) => calibrate::run(&args)?,
        Cmd::Generate(args) => generate::run(&args)?,
        Cmd::Ranges => {
            rae_cli::output::write(format_args!("{}", flags::ranges_markdown()))?;
        }
        Cmd::Check { files, scenario, planner } => {
            let opts = planner.options()?;
            let scenario_given = scenario.clone();
            for f in &files {
                match file_kind(f)? {
                    FileKind::Scenario => {
                        load_scenario(f, &opts)?;
                    }
                    FileKind::Log => {
                        // The payloads are checked against the scenario's
                        // domain when one is named.
                        let sc = match &scenario_given {
                            Some(p) => Some(load_scenario(p, &opts)?),
                            None => None,
                        };
                        let domain = sc.as_ref().map(Scenario::domain);
                        let mut n = 0usize;
                        for line in runlog::open_jsonl(f)? {
                            let (k, l) = line.with_context(|| f.display().to_string())?;
                            if let Some(d) = &domain {
                                runlog::check_payloads(d, k, &l)
                                    .with_context(|| f.display().to_string())?;
                            }
                            n += 1;
                        }
                        outln!("{}: a valid log of {n} lines", f.display())?;
                        continue;
                    }
                    FileKind::Decision => {
                        // A decision means nothing without its scenario,
                        // and none is guessed from the working directory.
                        let Some(scenario) = &scenario_given else {
                            return Err(BadInput(format!(
                                "{}: a decision file is checked against the scenario it comes from: give --scenario FILE",
                                f.display()
                            ))
                            .into());
                        };
                        let sc = load_scenario(scenario, &opts)?;
                        upom::Decision::load_for(&sc.domain(), f)?;
                    }
                }
                outln!("{}: valid", f.display())?;
            }
        }
        Cmd::Bench { json, decision, scenario } => {
            let scenario = default_input(scenario, DEFAULT_SCENARIO, "--scenario")?;
            let decision = default_input(decision, DEFAULT_DECISION, "--decision")?;
            let sc = load_scenario(&scenario, &RunOptions::default())?;
            let dec = upom::Decision::load_for(&sc.domain(), &decision)?;
            let f = simrobot::bench::quick(&sc, &dec)?;
            if json {
                outln!("{}", serde_json::to_string(&f)?)?;
            } else {
                outln!("rollouts per second (1 thread, 10,000 rollouts): {:.0}", f.rollouts_per_s)?;
                outln!(
                    "100-rollout call, median:                        {:.3} ms",
                    f.call_ms_nro100
                )?;
                outln!(
                    "2 workers over 1 at 10,000 rollouts:             {:.2}x",
                    f.parallel_speedup
                )?;
                outln!(
                    "tree after 100,000 rollouts:                     {:.1} MB ({} nodes)",
                    f.tree_mb_100k,
                    f.tree_nodes_100k
                )?;
                outln!(
                    "50 ms deadline, error:                           {:+.1} %",
                    f.deadline_error_pct
                )?;
                outln!(
                    "trial 1.1 with 361 x 3 camera views, one run:    {:.2} s",
                    f.large_views_run_s
                )?;
                outln!("workers (medians of interleaved calls):")?;
                for r in &f.workers {
                    outln!(
                        "  {:>6} rollouts, {:>3} calls: 1 worker {:>8.3} ms, 2 workers {:>8.3} ms, {:.2}x",
                        r.rollouts,
                        r.calls,
                        r.one_ms,
                        r.two_ms,
                        r.speedup()
                    )?;
                }
            }
        }
        Cmd::SaveDecision { scenario, out } => {
            let scenario = default_input(scenario, DEFAULT_SCENARIO, "--scenario")?;
            let sc = load_scenario(&scenario, &RunOptions::default())?;
            let dec = simrobot::bench::first_collection_decision(&sc, sc.seed)
                .with_context(|| format!("{} made no collection decision", scenario.display()))?;
            if let Some(dir) = out.parent() {
                std::fs::create_dir_all(dir)?;
            }
            dec.save(&out)?;
            outln!("saved {} ({} record entries)", out.display(), dec.record.entries.len())?;
        }
        Cmd::RobotSim { file, ros, speedup, seed, without } => {
            let sc = ros2cmd::scenario(&file)?;
            ros2cmd::robot_sim(&sc, &ros, speedup, seed, &without)?;
        }
        Cmd::Serve { file, run: args, ros, wait_robot, max_goals } => {
            check_wait(wait_robot)?;
            let opts = args.options(false)?;
            let sc = load_scenario(&file, &opts)?;
            ros2cmd::serve(&sc, &opts, &ros, wait_robot, max_goals)?;
        }
        Cmd::Run {
            file,
            run: args,
            json,
            ros,
            wait_robot,
            fox,
            logs: LogArgs { log, mcap },
            policy,
            ..
        } if ros.ros2 => {
            check_wait(wait_robot)?;
            fox.check()?;
            let logfiles = logs::LogFiles { log, mcap };
            let opts = args.options(logfiles.any())?;
            let sc = load_scenario(&file, &opts)?;
            let opts = policy_arg::attach(policy.as_deref(), &sc, opts)?;
            logfiles.refuse_clashes(std::slice::from_ref(&file), None)?;
            // Created before the robot is reached: an unwritable path fails at once.
            let channels = logs::channels(&sc);
            let rec = match logfiles.any() {
                true => Some(logfiles.recorder(&sc, &opts, &channels)?),
                false => None,
            };
            let mut live = foxglove::Live::start(&fox, &sc)?;
            let stop = faults::Interrupt::install()?;
            let mut watch = faults::FaultWatch::default();
            // The robot's truth is in its own process: the scene shows the belief.
            let (result, report) = ros2cmd::run(
                &sc,
                &opts,
                &ros,
                wait_robot,
                rec,
                &stop,
                &mut |report, s, now, u| {
                    watch.update(report, true);
                    if let Some(l) = &mut live {
                        l.observe(report, s, now, u, None);
                    }
                },
            )?;
            if let Some(l) = live {
                l.stop();
            }
            let faults = faults::faults(&report, true);
            print_run(&result, faults, json, stop.seen(), &mut |_| Ok(()))?;
        }
        Cmd::Run { file, run: args, json, logs: LogArgs { log, mcap }, fox, policy, .. } => {
            fox.check()?;
            let logfiles = logs::LogFiles { log, mcap };
            let opts = args.options(logfiles.any())?;
            let sc = load_scenario(&file, &opts)?;
            let opts = policy_arg::attach(policy.as_deref(), &sc, opts)?;
            logfiles.refuse_clashes(std::slice::from_ref(&file), None)?;
            let domain = sc.domain();
            let live = !json && std::io::stdout().is_terminal();
            let mut view = live::LiveView::default();
            let mut closed = None;
            let mut fox = foxglove::Live::start(&fox, &sc)?;
            let stop = faults::Interrupt::install()?;
            let mut watch = faults::FaultWatch::default();
            let run = logfiles.run(&sc, &opts, &mut |actor| {
                watch.update(actor.report(), false);
                if stop.seen() {
                    // Every open root (events that start later too) is
                    // cancelled: the run ends, its files closed as usual.
                    let queue = actor.queue();
                    for r in (0..actor.report().roots.len()).filter(|&r| !actor.root_ended(r)) {
                        queue.cancel_root(r, faults::CANCELLED);
                    }
                }
                if live && closed.is_none() {
                    closed = view.update(actor, &domain).err();
                }
                if let Some(f) = &mut fox {
                    let truth = mobipick_foxglove::Truth::of(&actor.platform().world);
                    let roots = actor.report().roots.len();
                    let u = (0..roots).map(|r| actor.utility_so_far(r)).sum();
                    f.observe(
                        actor.report(),
                        actor.state(),
                        actor.platform().now().0,
                        u,
                        Some(&truth),
                    );
                }
            })?;
            if let Some(f) = fox {
                f.stop();
            }
            if let Some(e) = closed {
                return Err(e);
            }
            let faults = faults::faults(&run.report, false);
            print_run(&run.result, faults, json, stop.seen(), &mut |()| {
                for root in &run.report.roots {
                    if !root.event {
                        outln!(
                            "\n{}",
                            opmodel::render_text(&domain, &opmodel::refinement_tree(&root.record))
                        )?;
                    }
                }
                Ok(())
            })?;
        }
    }
    Ok(())
}

/// Print a run's result (JSON with `json`: the row, its faults and whether
/// a signal stopped it; else `trees` then the table); a signalled run then
/// ends with [`rae_cli::exit::Interrupted`].
fn print_run(
    result: &TrialResult,
    faults: Vec<faults::Fault>,
    json: bool,
    interrupted: bool,
    trees: &mut dyn FnMut(()) -> Result<()>,
) -> Result<()> {
    if json {
        let out = faults::RunOutput { result, faults, interrupted };
        outln!("{}", serde_json::to_string_pretty(&out)?)?;
    } else {
        trees(())?;
        print_table(std::slice::from_ref(result))?;
    }
    if interrupted {
        return Err(rae_cli::exit::Interrupted.into());
    }
    Ok(())
}

fn check_wait(wait: Option<f64>) -> Result<()> {
    match wait {
        Some(w) if !(w.is_finite() && (0.0..=3600.0).contains(&w)) => {
            Err(BadInput(format!("--wait-robot {w} is out of range 0..=3600")).into())
        }
        _ => Ok(()),
    }
}

fn print_table(results: &[TrialResult]) -> Result<()> {
    outln!(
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
    )?;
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
        outln!(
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
        )?;
    }
    // The utility above is the world's; say where the actor's record differs.
    for r in results.iter().filter(|r| (r.utility - r.actor_utility).abs() > 1e-9) {
        outln!(
            "{} seed {}: the actor's own record books {:.2} (the world holds less or more)",
            r.trial,
            r.seed,
            r.actor_utility
        )?;
    }
    Ok(())
}
