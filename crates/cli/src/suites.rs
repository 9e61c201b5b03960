//! The benchmark domains from the CLI: `rae run FILE` and `rae check FILE`
//! for a problem file that names its domain (`domain = "fetch"`), and `rae
//! eval --domain NAME`, the acting modes over a domain's converted
//! problems with the same summary as the Mobipick evaluation.

use anyhow::{Context, Result};
use rae_cli::exit::BadInput;
use rae_cli::outln;
use rae_eval::{Arm, EvalError, Mode, Plan, Row, Rule};
use std::path::{Path, PathBuf};
use suite::{DomainName, ProblemSummary, Rules, RunResult, RunSpec, Suite, SuiteError};

/// The reference's UCB constant (raw Q, C = 2): the benchmark domains'
/// utilities are efficiencies well below 1, so Mobipick's C = 15 would make
/// every rollout explore.
pub const REFERENCE_EXPLORATION: f64 = 2.0;

/// The suite of a benchmark domain; `None` for Mobipick, which has its own
/// commands.
pub fn suite_of(name: DomainName) -> Option<&'static dyn Suite> {
    match name {
        DomainName::Mobipick => None,
        DomainName::Fetch => Some(&domain_fetch::DomainSuite),
        DomainName::Nav => Some(&domain_nav::DomainSuite),
        DomainName::Explore => Some(&domain_explore::DomainSuite),
        DomainName::Rescue => Some(&domain_rescue::DomainSuite),
        DomainName::Deliver => Some(&domain_deliver::DomainSuite),
    }
}

/// A TOML file's text and the domain it names, or `None` for a file that is
/// not TOML by its extension (logs, decisions) or names Mobipick.
pub fn benchmark_file(path: &Path) -> Result<Option<(&'static dyn Suite, String)>> {
    if path.extension().and_then(|e| e.to_str()) != Some("toml") {
        return Ok(None);
    }
    // A file that cannot be read is left to the scenario loader, whose
    // error names the path and its cause once and counts as bad input.
    let Ok(text) = std::fs::read_to_string(path) else { return Ok(None) };
    let name = suite::domain_of(&text).map_err(|e| BadInput(format!("{}: {e}", path.display())))?;
    Ok(suite_of(name).map(|s| (s, text)))
}

/// How the planner plans for a benchmark domain at `rollouts`.
pub fn planner(rollouts: u32) -> upom::Settings {
    upom::Settings {
        exploration: REFERENCE_EXPLORATION,
        // One thread per run: evaluations run in parallel over runs.
        workers: 1,
        ..upom::Settings::default().with_rollouts(rollouts)
    }
}

/// Check one benchmark problem file.
pub fn check(s: &dyn Suite, text: &str, path: &Path) -> Result<ProblemSummary> {
    // The suite's errors name the file (its `origin`) themselves.
    s.check(text, &path.display().to_string()).map_err(|e| BadInput(e.to_string()).into())
}

/// Run one benchmark problem file and print what it gave.
pub fn run(s: &dyn Suite, text: &str, path: &Path, spec: &RunSpec, json: bool) -> Result<()> {
    let r = s.run(text, &path.display().to_string(), spec).map_err(|e| BadInput(e.to_string()))?;
    if json {
        outln!("{}", serde_json::to_string(&r)?)?;
    } else {
        outln!(
            "{} ({}): {} of {} root tasks succeeded (success ratio {:.3}), efficiency {:.4}, \
             {} retries, {} commands, {} decisions, {} rollouts, acting {:.1} s, planning {:.3} s",
            path.display(),
            s.name(),
            r.succeeded,
            r.roots,
            r.success_ratio(),
            r.efficiency,
            r.retries,
            r.commands,
            r.decisions,
            r.rollouts,
            r.acting_s,
            r.planning_s
        )?;
    }
    Ok(())
}

/// The problem files of a folder, sorted by the reference's problem number
/// (`problem2` before `problem10`), then by name.
pub fn problem_files(dir: &Path) -> Result<Vec<PathBuf>> {
    let entries =
        std::fs::read_dir(dir).with_context(|| format!("cannot read folder {}", dir.display()))?;
    let mut files: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().and_then(|e| e.to_str()) == Some("toml"))
        .collect();
    files.sort_by_key(|p| problem_order(p));
    if files.is_empty() {
        return Err(BadInput(format!("{}: no problem files (*.toml)", dir.display())).into());
    }
    Ok(files)
}

/// The reference's order of problem files: by the number in the name
/// (`problem2` before `problem10`), then by name.
pub fn problem_order(p: &Path) -> (u64, String) {
    let stem = p.file_stem().and_then(|s| s.to_str()).unwrap_or("").to_string();
    let digits: String = stem.chars().filter(|c| c.is_ascii_digit()).collect();
    (digits.parse().unwrap_or(u64::MAX), stem)
}

/// What `rae eval --domain NAME` runs.
pub struct DomainEval {
    /// The domain.
    pub suite: &'static dyn Suite,
    /// The problem files, in order (problem index = position).
    pub files: Vec<PathBuf>,
    /// The plan: problems as its scenarios, seeds, arms.
    pub plan: Plan,
    /// Ours or the reference's rules.
    pub rules: Rules,
    /// Parallel runs.
    pub jobs: usize,
    /// The share of the plan this process runs.
    pub shard: rae_eval::Shard,
    /// The policy of the `learned` arms.
    pub policy: Option<rae::PolicyRef>,
}

/// The arm's run spec with `seed` (a `learned` arm's with `policy`).
pub fn spec_of(
    arm: &Arm,
    seed: u64,
    rules: &Rules,
    policy: Option<&rae::PolicyRef>,
) -> Result<RunSpec, EvalError> {
    let mode = match arm.mode {
        Mode::First => rae::Mode::First,
        Mode::Random => rae::Mode::Random,
        Mode::Learned => rae::Mode::Learned(
            policy
                .cloned()
                .ok_or_else(|| EvalError::Plan("the learned mode needs --policy MODEL".into()))?,
        ),
        Mode::Upom => {
            let mut p = planner(arm.rollouts.unwrap_or(upom::MAX_ROLLOUTS));
            p.deadline_s = arm.deadline_s;
            if let Some(rule) = arm.rule() {
                p.ucb = rule.ucb;
                p.exploration = rule.exploration;
            }
            rae::Mode::Plan(p)
        }
    };
    Ok(RunSpec { mode, seed, rules: rules.clone() })
}

/// The arm of UPOM at `n` rollouts under the reference's UCB rule.
pub fn upom_arm(n: u32) -> Arm {
    Arm::upom(n).with_rule(Rule { ucb: upom::Ucb::Raw, exploration: REFERENCE_EXPLORATION })
}

/// An evaluation row of a benchmark run: the reference's efficiency as the
/// utility, succeeded root tasks as "collected" of "total".
pub fn row_of(spec: &rae_eval::RunSpec, r: &RunResult, wall_s: f64) -> Row {
    Row {
        utility: r.efficiency,
        actor_utility: r.utility,
        collected: r.succeeded,
        total: r.roots,
        success: r.roots > 0 && r.succeeded == r.roots,
        roots: r.roots,
        retries: r.retries as usize,
        decisions: r.decisions,
        acting_s: r.acting_s,
        planning_s: r.planning_s,
        wall_s,
        ..Row::of_spec(spec)
    }
}

impl DomainEval {
    /// Run every (problem, seed, arm) of the plan's share on `jobs` threads,
    /// calling `progress` with (done, all); the rows in plan order.
    pub fn run(&self, progress: &(dyn Fn(usize, usize) + Sync)) -> Result<Vec<Row>> {
        let texts: Vec<String> = self
            .files
            .iter()
            .map(|f| {
                std::fs::read_to_string(f).with_context(|| format!("cannot read {}", f.display()))
            })
            .collect::<Result<_>>()?;
        let runner = ProblemRuns { eval: self, texts };
        rae_eval::run_share(&self.plan, self.shard, self.jobs, &runner, progress).map_err(|e| {
            if e.is_bad_input() {
                BadInput(e.to_string()).into()
            } else {
                e.into()
            }
        })
    }
}

/// The runs of a benchmark domain's evaluation: problem `i` of the plan is
/// its `i`-th file.
struct ProblemRuns<'a> {
    eval: &'a DomainEval,
    texts: Vec<String>,
}

impl rae_eval::Runner for ProblemRuns<'_> {
    fn run(&self, spec: &rae_eval::RunSpec) -> Result<Row, EvalError> {
        let e = &self.eval;
        let file = e.files[spec.scenario].display().to_string();
        let started = std::time::Instant::now();
        let run_spec = spec_of(&spec.arm, spec.seed, &e.rules, e.policy.as_ref())?;
        match e.suite.run(&self.texts[spec.scenario], &file, &run_spec) {
            Ok(r) => Ok(row_of(spec, &r, started.elapsed().as_secs_f64())),
            // A problem file the domain refuses is bad input.
            Err(SuiteError::Problem(m)) => Err(EvalError::Plan(m)),
            Err(e @ SuiteError::NoFeatures(_)) => Err(EvalError::Plan(e.to_string())),
            Err(SuiteError::Run(m)) => Err(EvalError::Run {
                what: format!("{file} (seed {}, {})", spec.seed, spec.arm),
                message: m,
            }),
        }
    }
}
