//! `rae learn data`: UPOM over generated problems (Mobipick) or a
//! benchmark domain's training problems and seeds, every planner decision
//! a training example, one share of the plan (`--shard K/N`, as `rae
//! eval`) written as one Arrow IPC file (columns: docs/learning-data.md).

use crate::learn_runs::{Collect, RunData};
use anyhow::{Context, Result};
use clap::{Args, Subcommand};
use learn::{Meta, RunRows};
use rae_cli::exit::BadInput;
use rae_cli::{flags, outln};
use rae_eval::{Arm, EvalError, Plan, Rule, Shard};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// `rae learn` and its subcommands.
#[derive(Args)]
pub struct LearnArgs {
    #[command(subcommand)]
    command: LearnCmd,
}

#[derive(Subcommand)]
enum LearnCmd {
    /// Run UPOM over problems x seeds and write every planner decision as
    /// a training example (domain features, candidates' Q and visits, the
    /// choice, the utility earned) into DIR/decisions-K-of-N.arrow.
    Data(DataArgs),
    /// Train a model on every decisions-*.arrow of DIR (some runs held out,
    /// their accuracy printed) and write it as safetensors.
    Train(crate::learn_train::TrainArgs),
}

#[derive(Args)]
struct DataArgs {
    /// The domain: mobipick (generated labs, the default) or a benchmark
    /// domain (fetch, nav, explore, rescue, deliver) over its problems.
    #[arg(long, value_name = "NAME")]
    domain: Option<String>,
    /// The folder the dataset file goes into (created if missing).
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// A small set: 10 problems x 2 seeds at 100 rollouts (seconds).
    #[arg(long, conflicts_with_all = ["scenarios", "seeds", "rollouts"])]
    quick: bool,
    /// Run only share K of N (1-based, as `rae eval --shard`): one file each.
    #[arg(long, value_name = "K/N")]
    shard: Option<String>,
    /// Problems: generated labs, or the first N problem files [default:
    /// 100 labs; every problem file].
    #[arg(long)]
    scenarios: Option<usize>,
    /// Seeds per problem [default: 3].
    #[arg(long)]
    seeds: Option<u64>,
    /// UPOM's rollouts per decision [default: 100].
    #[arg(long)]
    rollouts: Option<u32>,
    /// Master seed: every problem and run seed derives from it.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Parallel runs [default: the cores].
    #[arg(long)]
    jobs: Option<usize>,
    /// A benchmark domain's problem folder [default:
    /// problems/reference/NAME/training].
    #[arg(long, value_name = "DIR", requires = "domain")]
    problems: Option<PathBuf>,
    /// Print what was written as one JSON object.
    #[arg(long)]
    json: bool,
}

const QUICK_PROBLEMS: usize = 10;
const QUICK_SEEDS: u64 = 2;
const QUICK_ROLLOUTS: u32 = 100;
const SCENARIOS: usize = 100;
const SEEDS: u64 = 3;
const ROLLOUTS: u32 = 100;

/// Run `rae learn`.
pub fn run(args: LearnArgs) -> Result<()> {
    match args.command {
        LearnCmd::Data(a) => data(&a),
        LearnCmd::Train(a) => crate::learn_train::run(&a),
    }
}

fn bad(e: EvalError) -> anyhow::Error {
    if e.is_bad_input() {
        BadInput(e.to_string()).into()
    } else {
        e.into()
    }
}

/// The dataset file of a share.
pub fn file_name(shard: Shard) -> String {
    format!("decisions-{}-of-{}.arrow", shard.index, shard.count)
}

fn data(a: &DataArgs) -> Result<()> {
    let domain = match &a.domain {
        None => suite::DomainName::Mobipick,
        Some(n) => n.parse().map_err(|e| BadInput(format!("--domain: {e}")))?,
    };
    let shard = match &a.shard {
        Some(s) => s.parse::<Shard>().map_err(bad)?,
        None => Shard::ALL,
    };
    let seeds = if a.quick { QUICK_SEEDS } else { a.seeds.unwrap_or(SEEDS) };
    flags::check("--seeds", seeds as f64)?;
    let rollouts = if a.quick { QUICK_ROLLOUTS } else { a.rollouts.unwrap_or(ROLLOUTS) };
    flags::check("--rollouts", f64::from(rollouts))?;
    let jobs =
        a.jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    flags::check("--jobs", jobs as f64)?;
    let limit = if a.quick { Some(QUICK_PROBLEMS) } else { a.scenarios };
    if let Some(n) = limit {
        flags::check("--scenarios", n as f64)?;
    }
    let started = Instant::now();
    let (collected, plan, source) = match crate::suites::suite_of(domain) {
        None => {
            let scenarios = limit.unwrap_or(SCENARIOS);
            let generator = mobipick::generate::GeneratorSettings::default();
            let value = crate::mobipick_eval::generator_value(&generator).map_err(bad)?;
            // The arm of `rae eval --modes upom` (raw UCB): a dataset holds
            // the decisions of that evaluation's runs of the same plan.
            let arm = Arm::upom(rollouts).with_rule(Rule::RAW);
            let plan = Plan::new(a.seed, scenarios, seeds as usize, &[arm], value).map_err(bad)?;
            let runs = crate::mobipick_eval::GeneratedRuns::new(&plan, shard).map_err(bad)?;
            let collect =
                Collect::new(crate::learn_runs::MobipickRuns { runs: &runs, plan: &plan });
            let out = collect.run(&plan, shard, jobs).map_err(bad)?;
            (out, plan, serde_json::json!({ "generator": generator }))
        }
        Some(s) => {
            let dir = match &a.problems {
                Some(d) => d.clone(),
                None => PathBuf::from(format!("problems/reference/{}/training", s.name())),
            };
            if !dir.is_dir() {
                return Err(BadInput(format!(
                    "{}: no such problem folder (the {} domain has no training problems there; \
                     name one with --problems DIR)",
                    dir.display(),
                    s.name()
                ))
                .into());
            }
            let mut files = crate::suites::problem_files(&dir)?;
            if let Some(n) = limit {
                files.truncate(n);
            }
            let texts = files
                .iter()
                .map(|f| {
                    std::fs::read_to_string(f).with_context(|| format!("reading {}", f.display()))
                })
                .collect::<Result<Vec<_>>>()?;
            let arm = crate::suites::upom_arm(rollouts);
            let plan =
                Plan::new(a.seed, files.len(), seeds as usize, &[arm], serde_json::Value::Null)
                    .map_err(bad)?;
            let runner = crate::learn_runs::ProblemRuns::new(s, &files, &texts, &plan, arm);
            let out = Collect::new(runner).run(&plan, shard, jobs).map_err(bad)?;
            (out, plan, serde_json::json!({ "problems": dir.display().to_string() }))
        }
    };
    let meta_settings = serde_json::json!({
        "domain": domain.as_str(),
        "seed": plan.seed,
        "problems": plan.scenarios,
        "seeds": plan.seeds,
        "rollouts": rollouts,
        "shard": shard.to_string(),
        "source": source,
    });
    write(a, shard, collected, meta_settings, started.elapsed().as_secs_f64(), jobs)
}

fn write(
    a: &DataArgs,
    shard: Shard,
    collected: Vec<RunData>,
    settings: serde_json::Value,
    wall_s: f64,
    jobs: usize,
) -> Result<()> {
    let Some(first) = collected.first() else {
        return Err(BadInput(format!("--shard {shard}: this share holds no runs")).into());
    };
    let schema = first.schema.clone();
    if let Some(other) = collected.iter().find(|r| r.schema != schema) {
        anyhow::bail!(
            "run {} has another feature schema than run {} (a mix of domain settings)",
            other.rows.info.run,
            first.rows.info.run
        );
    }
    let decisions: usize = collected.iter().map(|r| r.decisions).sum();
    let runs: Vec<RunRows> = collected.into_iter().map(|r| r.rows).collect();
    std::fs::create_dir_all(&a.out).with_context(|| format!("creating {}", a.out.display()))?;
    let path = a.out.join(file_name(shard));
    let meta = Meta::new(schema, settings);
    let rows = learn::write_file(&path, &meta, &runs)?;
    report(a, &path, runs.len(), rows, decisions, wall_s, jobs)
}

fn report(
    a: &DataArgs,
    path: &Path,
    runs: usize,
    rows: usize,
    decisions: usize,
    wall_s: f64,
    jobs: usize,
) -> Result<()> {
    if a.json {
        let v = serde_json::json!({
            "file": path.display().to_string(),
            "runs": runs,
            "rows": rows,
            "planner_decisions": decisions,
            "wall_s": wall_s,
            "jobs": jobs,
        });
        outln!("{v}")?;
    } else {
        outln!(
            "wrote {rows} decisions of {runs} runs ({decisions} planner decisions) into {} in {wall_s:.1} s",
            path.display()
        )?;
    }
    Ok(())
}
