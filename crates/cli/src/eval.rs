//! `rae eval`: the acting modes compared over generated scenarios times
//! seeds, on every core, optionally as one share of a batch job; `rae
//! eval merge`, the shares' summary; and the evaluation's figures of `rae
//! plot` (eval-utility, eval-ratios, regret).

use anyhow::{Context, Result};
use clap::{Args, Subcommand};
use figures::eval::{RatiosFigure, RegretFigure, RegretSeries, UtilityFigure};
use figures::FigureError;
use rae_cli::exit::BadInput;
use rae_cli::{flags, outln};
use rae_eval::{Arm, EvalError, Mode, Plan, Rule, Shard, ShardTiming, Summary};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// `rae eval` and its `merge`.
#[derive(Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct EvalArgs {
    #[command(subcommand)]
    command: Option<EvalCmd>,
    #[command(flatten)]
    run: RunFlags,
}

#[derive(Subcommand)]
enum EvalCmd {
    /// Merge the files of an evaluation's shares (folders or
    /// shard-K-of-N.json files) into the summary of one unsharded run.
    Merge {
        /// Folders (or shard files) of the shares.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// Print the summary as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Print the Markdown tables of a summary.json (what EVALUATION.md
    /// holds between its `rae eval report` markers).
    Report {
        /// The summary.json of `rae eval` or `rae eval merge`.
        summary: PathBuf,
        /// Rewrite the tables between the markers of these documents in place.
        #[arg(long, value_name = "FILE")]
        write: Vec<PathBuf>,
    },
}

/// The quick preset's sizes: at least 30 scenarios x 2 seeds, at most
/// 1,000 rollouts, under two minutes on two cores (release build); raw UCB
/// at every budget, normalised at the largest.
const QUICK_SCENARIOS: usize = 30;
const QUICK_SEEDS: u64 = 2;
const QUICK_ROLLOUTS: [u32; 2] = [100, 1000];
const QUICK_NORMALISED: [u32; 1] = [1000];

/// The full evaluation's defaults.
const SCENARIOS: usize = 100;
const SEEDS: u64 = 3;
const ROLLOUTS: [u32; 4] = [10, 100, 1000, 10_000];

#[derive(Args)]
struct RunFlags {
    /// The quick preset: 30 generated scenarios x 2 seeds; first, random,
    /// upom at 100 and 1,000 rollouts (raw UCB), and normalised UCB at 1,000.
    #[arg(
        long,
        conflicts_with_all = ["scenarios", "seeds", "rollouts", "deadline", "ucb"]
    )]
    quick: bool,
    /// Print the summary as JSON (a share: what it wrote).
    #[arg(long)]
    json: bool,
    /// Generated scenarios [default: 100].
    #[arg(long)]
    scenarios: Option<usize>,
    /// Seeds per scenario [default: 3].
    #[arg(long)]
    seeds: Option<u64>,
    /// Modes: first (RAE alone), random, upom (or planner), learned (needs
    /// --policy) [default: all of them; learned only with --policy].
    #[arg(long, value_delimiter = ',')]
    modes: Vec<String>,
    /// The policy model of the `learned` mode (`rae learn train --kind
    /// policy`), trained for this domain's features.
    #[arg(long, value_name = "MODEL")]
    policy: Option<PathBuf>,
    /// UPOM's rollouts per decision, one arm each [default: 10,100,1000,10000,
    /// unless --deadline is given].
    #[arg(long, value_delimiter = ',')]
    rollouts: Vec<u32>,
    /// UPOM by per-decision deadline, s, one arm each (not reproducible:
    /// left out of comparisons between runs).
    #[arg(long, value_delimiter = ',', value_name = "SECONDS")]
    deadline: Vec<f64>,
    /// UCB rules of the upom arms, each arm run under each: raw (Q in
    /// utility units, C = 15 as in the shipped scenario files) and
    /// normalised (Q scaled by the utility range seen, C = sqrt 2); RULE:C
    /// sets another constant, e.g. raw:2,raw:15 [default: raw].
    #[arg(long, value_delimiter = ',', value_name = "RULE[:C]")]
    ucb: Vec<String>,
    /// What keys a command's outcomes in UPOM's tree, for every generated
    /// scenario: label (the model's outcome label) or state (the label and
    /// the resulting state, as the reference) [default: the planner's].
    #[arg(long, value_name = "KEYS")]
    outcome_keys: Option<String>,
    /// Where UPOM's depth limit cuts, for every generated scenario:
    /// any_step or task_entry (the reference) [default: the planner's].
    #[arg(long, value_name = "CUT")]
    depth_cut: Option<String>,
    /// Parallel runs [default: the cores].
    #[arg(long)]
    jobs: Option<usize>,
    /// Master seed: every scenario and run seed derives from it.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Write the rows (runs-K-of-N.jsonl and .csv), the share's
    /// shard-K-of-N.json and, unsharded, summary.json into this folder.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Run only share K of N (1-based; run u = scenario * seeds + seed of
    /// the plan goes to share u mod N + 1); needs --out.
    #[arg(long, value_name = "K/N")]
    shard: Option<String>,
    /// The domain: mobipick (generated scenarios, the default) or one of the
    /// reference's benchmark domains (fetch, nav, explore, rescue, deliver),
    /// run over its converted problems.
    #[arg(long, value_name = "NAME")]
    domain: Option<String>,
    /// A benchmark domain's problem folder [default:
    /// problems/reference/NAME/auto, from the repository's root].
    #[arg(long, value_name = "DIR", requires = "domain")]
    problems: Option<PathBuf>,
    /// Benchmark domains: follow the reference's rules where ours differ
    /// (failure cost 20, outcomes keyed by state, depth cut on entering a
    /// task, last of tied UCB scores, no retry budget, the domain's own
    /// world quirks).
    #[arg(long, requires = "domain")]
    reference_rules: bool,
    /// Benchmark domains: let the planner's rollouts see the other root
    /// tasks, advancing their stacks as the actor interleaves them and
    /// scoring the utility over all of them: `open` (the default of the
    /// bare flag) the started ones, `scheduled` also those to arrive later
    /// (docs/shared-roots.md).
    #[arg(long, value_name = "WHICH", requires = "domain", num_args = 0..=1, default_missing_value = "open")]
    shared_roots: Option<String>,
    /// Benchmark domains: also write every run's row into FILE, one JSON
    /// object a line (for pairing the runs of two invocations).
    #[arg(long, value_name = "FILE", requires = "domain")]
    rows: Option<PathBuf>,
}

/// A benchmark domain's quick preset: its first 8 problems x 2 seeds;
/// first, random, upom at 10 and 100 rollouts (raw UCB, the reference's C = 2).
const QUICK_PROBLEMS: usize = 8;
const QUICK_DOMAIN_ROLLOUTS: [u32; 2] = [10, 100];
/// A benchmark domain's full evaluation: every problem x 5 seeds, upom at
/// 10, 100 and 1,000 rollouts.
const DOMAIN_SEEDS: u64 = 5;
const DOMAIN_ROLLOUTS: [u32; 3] = [10, 100, 1000];

/// Bad input stays bad input (exit 2); anything else is a failure.
fn classify(e: EvalError) -> anyhow::Error {
    if e.is_bad_input() {
        BadInput(e.to_string()).into()
    } else {
        e.into()
    }
}

/// Run `rae eval`.
pub fn run(args: EvalArgs) -> Result<()> {
    match args.command {
        Some(EvalCmd::Merge { dirs, json }) => {
            let summary = rae_eval::merge(&dirs).map_err(classify)?;
            print(&summary, json)
        }
        Some(EvalCmd::Report { summary, write }) => report(&summary, &write),
        None => {
            let domain = match &args.run.domain {
                None => suite::DomainName::Mobipick,
                Some(n) => n.parse().map_err(|e| BadInput(format!("--domain: {e}")))?,
            };
            match crate::suites::suite_of(domain) {
                None => evaluate(&args.run),
                Some(s) => evaluate_domain(&args.run, s),
            }
        }
    }
}

/// `rae eval --domain NAME` for a benchmark domain: the modes over its
/// converted problems (the problems take the generated scenarios' place in
/// the plan and the summary: every interval is over problems).
fn evaluate_domain(f: &RunFlags, s: &'static dyn suite::Suite) -> Result<()> {
    if !f.deadline.is_empty() || !f.ucb.is_empty() {
        return Err(BadInput(
            "--deadline and --ucb are not available with a benchmark --domain yet".into(),
        )
        .into());
    }
    let shard = shard_of(f)?;
    let dir = match &f.problems {
        Some(d) => d.clone(),
        None => PathBuf::from(format!("problems/reference/{}/auto", s.name())),
    };
    let mut files = crate::suites::problem_files(&dir)?;
    let limit = if f.quick { Some(QUICK_PROBLEMS) } else { f.scenarios };
    if let Some(n) = limit {
        flags::check("--scenarios", n as f64)?;
        files.truncate(n);
    }
    let seeds = if f.quick { QUICK_SEEDS } else { f.seeds.unwrap_or(DOMAIN_SEEDS) };
    flags::check("--seeds", seeds as f64)?;
    let modes = crate::policy_arg::modes(&f.modes, f.policy.is_some())?;
    let rollouts: Vec<u32> = if f.quick {
        QUICK_DOMAIN_ROLLOUTS.to_vec()
    } else if f.rollouts.is_empty() {
        DOMAIN_ROLLOUTS.to_vec()
    } else {
        for &n in &f.rollouts {
            flags::check("--rollouts", f64::from(n))?;
        }
        f.rollouts.clone()
    };
    let mut arms = Vec::new();
    for m in modes {
        match m {
            Mode::First => arms.push(Arm::FIRST),
            Mode::Random => arms.push(Arm::RANDOM),
            Mode::Upom => arms.extend(rollouts.iter().map(|&n| crate::suites::upom_arm(n))),
            Mode::Learned => arms.push(Arm::LEARNED),
        }
    }
    let plan = Plan::new(
        f.seed,
        files.len(),
        seeds as usize,
        &arms,
        // The problems are files: nothing is generated.
        serde_json::Value::Null,
    )
    .map_err(classify)?;
    let jobs =
        f.jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    flags::check("--jobs", jobs as f64)?;
    let mut rules =
        if f.reference_rules { suite::Rules::reference() } else { suite::Rules::ours() };
    if let Some(keys) = &f.outcome_keys {
        rules.outcome_keys = named("--outcome-keys", keys)?;
    }
    if let Some(cut) = &f.depth_cut {
        rules.depth_cut = named("--depth-cut", cut)?;
    }
    if let Some(which) = &f.shared_roots {
        rules.shared_roots = named("--shared-roots", which)?;
    }
    let policy = match &f.policy {
        Some(p) => Some(crate::policy_arg::load_for_domain(p, s.name().as_str())?),
        None => None,
    };
    let eval = crate::suites::DomainEval { suite: s, files, plan, rules, jobs, shard, policy };
    let bar = std::io::stderr().is_terminal();
    let started = Instant::now();
    let rows = eval.run(&|done, total| {
        if bar {
            eprint!(
                "\rrae eval --domain {} {done}/{total} runs, {:.0} s",
                s.name(),
                started.elapsed().as_secs_f64()
            );
        }
    })?;
    if bar {
        eprint!("\r{:<79}\r", "");
    }
    let wall_s = started.elapsed().as_secs_f64();
    if let Some(path) = &f.rows {
        let mut text = String::new();
        for r in &rows {
            text.push_str(&serde_json::to_string(r)?);
            text.push('\n');
        }
        std::fs::write(path, text).with_context(|| format!("writing {}", path.display()))?;
    }
    let Some(summary) = share_written(f, &eval.plan, shard, &rows, jobs, wall_s)? else {
        return Ok(());
    };
    if !f.json {
        outln!(
            "{} problems of {} from {} x {} seeds; utility: the reference's efficiency (1 / cost of a root task that succeeded, 0 otherwise), mean over root tasks",
            eval.files.len(),
            s.name(),
            dir.display(),
            seeds
        )?;
    }
    print(&summary, f.json)
}

/// The share `--shard` names (all of the plan without it); a share of
/// several needs `--out`.
fn shard_of(f: &RunFlags) -> Result<Shard> {
    let shard = match &f.shard {
        Some(s) => s.parse::<Shard>().map_err(classify)?,
        None => Shard::ALL,
    };
    if shard.count > 1 && f.out.is_none() {
        return Err(BadInput(format!(
            "--shard {shard} needs --out DIR: the shares' files are what `rae eval merge` reads"
        ))
        .into());
    }
    Ok(shard)
}

/// The rows of a share written into `--out` (if given). A share of several
/// is said and ends there (`rae eval merge` makes the summary of all of
/// them): `None`. Otherwise the summary, also written as summary.json.
fn share_written(
    f: &RunFlags,
    plan: &Plan,
    shard: Shard,
    rows: &[rae_eval::Row],
    jobs: usize,
    wall_s: f64,
) -> Result<Option<Summary>> {
    let mut written = Vec::new();
    if let Some(dir) = &f.out {
        written = rae_eval::write_share(dir, plan, shard, rows, jobs, wall_s)
            .map_err(classify)
            .with_context(|| format!("writing into {}", dir.display()))?;
    }
    if shard.count > 1 {
        let files: Vec<String> = written.iter().map(|p| p.display().to_string()).collect();
        if f.json {
            let v = serde_json::json!({ "shard": shard.to_string(), "runs": rows.len(), "files": files });
            outln!("{v}")?;
        } else {
            outln!(
                "shard {shard}: {} runs in {wall_s:.1} s; wrote {}",
                rows.len(),
                files.join(", ")
            )?;
        }
        return Ok(None);
    }
    let timing = ShardTiming { shard: shard.to_string(), runs: rows.len(), jobs, wall_s };
    let summary = rae_eval::summarise(plan, rows, vec![timing]).map_err(classify)?;
    if let Some(dir) = &f.out {
        let path = dir.join("summary.json");
        std::fs::write(&path, format!("{}\n", serde_json::to_string_pretty(&summary)?))
            .with_context(|| format!("writing {}", path.display()))?;
    }
    Ok(Some(summary))
}

/// `rae eval report`: the tables of a summary, printed or written into
/// documents between their markers.
fn report(summary: &Path, write: &[PathBuf]) -> Result<()> {
    let text = read_input(summary)?;
    let s: Summary = serde_json::from_str(&text).map_err(|e| {
        BadInput(format!("{}: not the summary.json of `rae eval`: {e}", summary.display()))
    })?;
    let tables = rae_eval::markdown::tables(&s);
    if write.is_empty() {
        outln!("{}", tables.trim_end())?;
        return Ok(());
    }
    for doc in write {
        let old = read_input(doc)?;
        let new = rae_eval::markdown::rewrite(&old, &tables)
            .map_err(|e| BadInput(format!("{}: {e}", doc.display())))?;
        if new != old {
            std::fs::write(doc, new).with_context(|| format!("writing {}", doc.display()))?;
        }
    }
    Ok(())
}

/// The plan the flags ask for, checked.
fn plan(f: &RunFlags) -> Result<Plan> {
    let scenarios = if f.quick { QUICK_SCENARIOS } else { f.scenarios.unwrap_or(SCENARIOS) };
    let seeds = if f.quick { QUICK_SEEDS } else { f.seeds.unwrap_or(SEEDS) };
    flags::check("--scenarios", scenarios as f64)?;
    flags::check("--seeds", seeds as f64)?;
    for &n in &f.rollouts {
        flags::check("--rollouts", f64::from(n))?;
    }
    for &d in &f.deadline {
        flags::check("--deadline", d)?;
    }
    let modes = crate::policy_arg::modes(&f.modes, f.policy.is_some())?;
    let budgets_given = !f.rollouts.is_empty() || !f.deadline.is_empty();
    let rollouts: Vec<u32> = if f.quick {
        QUICK_ROLLOUTS.to_vec()
    } else if !budgets_given {
        ROLLOUTS.to_vec()
    } else {
        f.rollouts.clone()
    };
    if (budgets_given || !f.ucb.is_empty()) && !modes.contains(&Mode::Upom) {
        return Err(BadInput(
            "--rollouts, --deadline and --ucb are upom's: add upom to --modes".into(),
        )
        .into());
    }
    let rules: Vec<Rule> = if f.ucb.is_empty() {
        vec![Rule::RAW]
    } else {
        f.ucb
            .iter()
            .map(|r| r.parse::<Rule>().map_err(|e| BadInput(format!("--ucb: {e}"))))
            .collect::<Result<_, _>>()?
    };
    let mut arms = Vec::new();
    for m in modes {
        match m {
            Mode::First => arms.push(Arm::FIRST),
            Mode::Random => arms.push(Arm::RANDOM),
            Mode::Upom => {
                let budgets = rollouts
                    .iter()
                    .map(|&n| Arm::upom(n))
                    .chain(f.deadline.iter().map(|&d| Arm::upom_deadline(d)));
                for arm in budgets {
                    arms.extend(rules.iter().map(|&r| arm.with_rule(r)));
                }
                if f.quick {
                    arms.extend(
                        QUICK_NORMALISED.iter().map(|&n| Arm::upom(n).with_rule(Rule::NORMALISED)),
                    );
                }
            }
            Mode::Learned => arms.push(Arm::LEARNED),
        }
    }
    let mut generator = mobipick::generate::GeneratorSettings::default();
    if let Some(keys) = &f.outcome_keys {
        generator.planner.outcome_keys = named("--outcome-keys", keys)?;
    }
    if let Some(cut) = &f.depth_cut {
        generator.planner.depth_cut = named("--depth-cut", cut)?;
    }
    let generator = crate::mobipick_eval::generator_value(&generator).map_err(classify)?;
    Plan::new(f.seed, scenarios, seeds as usize, &arms, generator).map_err(classify)
}

/// A planner setting named as in scenario files (`state`, `task_entry`).
fn named<T: serde::de::DeserializeOwned>(flag: &str, name: &str) -> Result<T> {
    serde_json::from_value(serde_json::Value::String(name.to_string()))
        .map_err(|e| BadInput(format!("{flag}: {e}")).into())
}

fn evaluate(f: &RunFlags) -> Result<()> {
    let shard = shard_of(f)?;
    let jobs =
        f.jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    flags::check("--jobs", jobs as f64)?;
    let plan = plan(f)?;
    let bar = std::io::stderr().is_terminal();
    let label = if shard.count > 1 { format!("rae eval {shard}") } else { "rae eval".into() };
    let started = Instant::now();
    let runner = crate::mobipick_eval::GeneratedRuns::new(&plan, shard).map_err(classify)?;
    let policy = match (&f.policy, runner.schema()) {
        (Some(p), Some(schema)) => Some(crate::policy_arg::load(p, &schema)?),
        _ => None,
    };
    let runner = runner.with_policy(policy);
    let rows = rae_eval::run_share(&plan, shard, jobs, &runner, &|done, total| {
        if bar {
            let width = 30;
            let filled = done * width / total.max(1);
            eprint!(
                "\r{label} [{}{}] {done}/{total} runs, {:.0} s",
                "#".repeat(filled),
                " ".repeat(width - filled),
                started.elapsed().as_secs_f64()
            );
        }
    })
    .map_err(classify)?;
    if bar {
        eprint!("\r{:<79}\r", "");
    }
    let wall_s = started.elapsed().as_secs_f64();
    match share_written(f, &plan, shard, &rows, jobs, wall_s)? {
        Some(summary) => print(&summary, f.json),
        None => Ok(()),
    }
}

fn print(s: &Summary, json: bool) -> Result<()> {
    if json {
        outln!("{}", serde_json::to_string_pretty(s)?)?;
        return Ok(());
    }
    let opt = |v: Option<f64>, f: &dyn Fn(f64) -> String| v.map_or("-".into(), f);
    // The arm without its rule, which has a column of its own.
    let budget = |a: Arm| Arm { ucb: None, exploration: None, ..a }.to_string();
    let rule = |a: Arm| a.rule().map_or("-".into(), |r| r.to_string());
    outln!(
        "{} generated scenarios x {} seeds, master seed {}; ±: 95 % t interval over the {} \
         scenarios' seed means",
        s.plan.scenarios,
        s.plan.seeds,
        s.plan.seed,
        s.plan.n_scenarios
    )?;
    let pairs = |title: &str, list: &[rae_eval::Paired]| -> Result<()> {
        if list.is_empty() {
            return Ok(());
        }
        outln!("\n{title} (same scenario and seed): mean difference ± 95 %")?;
        for p in list {
            let versus = match p.versus {
                Mode::Upom => format!(" (vs {})", rule(p.versus_arm())),
                _ => String::new(),
            };
            outln!(
                "{:<12} {:<17} {:>+9.2} ± {:<7} better {}, worse {}, same {}{versus}",
                budget(p.arm()),
                rule(p.arm()),
                p.mean_difference,
                opt(p.ci95, &|h| format!("{h:.2}")),
                p.better,
                p.worse,
                p.same
            )?;
        }
        Ok(())
    };
    pairs("paired with first", &s.paired)?;
    pairs("normalised UCB paired with raw UCB at the same budget", &s.paired_ucb)?;
    outln!()?;
    outln!(
        "{:<12} {:<17} {:>5} {:>9} {:>8} {:>10} {:>8} {:>9} {:>8} {:>12}",
        "mode",
        "ucb",
        "runs",
        "mean U",
        "± 95%",
        "collected",
        "success",
        "retries",
        "act s",
        "plan ms/dec"
    )?;
    for (m, t) in s.modes.iter().zip(&s.timing.modes) {
        outln!(
            "{:<12} {:<17} {:>5} {:>9.2} {:>8} {:>9.0}% {:>7.0}% {:>9.2} {:>8.0} {:>12}",
            budget(m.arm()),
            rule(m.arm()),
            m.runs,
            m.mean_utility,
            opt(m.ci95, &|h| format!("{h:.2}")),
            100.0 * m.collected_share,
            100.0 * m.success_ratio,
            m.retry_ratio,
            m.mean_acting_s,
            opt(t.planning_s_per_decision, &|p| format!("{:.3}", 1000.0 * p))
        )?;
    }
    Ok(())
}

/// The evaluation's figures of `rae plot`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Figure {
    /// Mean utility against rollouts, from a summary.
    Utility,
    /// Success and retry ratios, from a summary.
    Ratios,
    /// Regret against rollouts, from regret rows.
    Regret,
}

/// A figure's input is bad input naming its file; the drawing or writing
/// failing is not.
fn figure_error(path: &Path, e: FigureError) -> anyhow::Error {
    match e {
        FigureError::Invalid(_) | FigureError::Empty(_) | FigureError::Format(_) => {
            BadInput(format!("{}: {e}", path.display())).into()
        }
        e => anyhow::Error::new(e).context(format!("drawing from {}", path.display())),
    }
}

/// Read an input file: a missing or unreadable one is bad input, named.
fn read_input(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|e| BadInput(format!("{}: {e}", path.display())).into())
}

/// `LABEL=FILE` (split at the last `=`: labels may hold one), or a file
/// whose stem is its label.
fn labelled(arg: &Path) -> (String, PathBuf) {
    let text = arg.to_string_lossy();
    if !arg.exists() {
        if let Some((label, file)) = text.rsplit_once('=') {
            if !label.is_empty() && !file.is_empty() {
                return (label.to_string(), PathBuf::from(file));
            }
        }
    }
    let stem = arg.file_stem().map_or_else(|| text.to_string(), |s| s.to_string_lossy().into());
    (stem, arg.to_path_buf())
}

/// Draw an evaluation figure from `files` into `out` (.svg or .png).
pub fn plot(figure: Figure, files: &[PathBuf], out: &Path) -> Result<()> {
    figures::Format::from_path(out).map_err(|e| figure_error(out, e))?;
    let written = match figure {
        Figure::Utility | Figure::Ratios => {
            let [summary] = files else {
                return Err(BadInput(format!(
                    "this figure is drawn from one summary.json of `rae eval`, got {} files",
                    files.len()
                ))
                .into());
            };
            let text = read_input(summary)?;
            let bad = |e| figure_error(summary, e);
            if figure == Figure::Utility {
                UtilityFigure::from_json(&text).map_err(bad)?.write(out)
            } else {
                RatiosFigure::from_json(&text).map_err(bad)?.write(out)
            }
        }
        Figure::Regret => {
            let mut series = Vec::new();
            for arg in files {
                let (label, path) = labelled(arg);
                let text = read_input(&path)?;
                series.push(
                    RegretSeries::from_jsonl(label, &text).map_err(|e| figure_error(&path, e))?,
                );
            }
            let what = files.first().map_or_else(PathBuf::new, PathBuf::clone);
            RegretFigure::new(series).map_err(|e| figure_error(&what, e))?.write(out)
        }
    };
    written.map(|_| ()).map_err(|e| figure_error(out, e))
}
