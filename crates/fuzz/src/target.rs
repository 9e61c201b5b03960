//! Running one input through the program's own readers, checks and runs,
//! and saying how far it got: a scenario is loaded and run on the
//! simulated robot, a decision is loaded against its scenario's domain and
//! planned, a log is read line by line and clustered into a heatmap.

use crate::class::{Kind, Stage};
use mobipick::{Scenario, ScenarioError};
use rae_cli::heatmap_log::RowError;
use runlog::LogError;
use std::path::Path;
use upom::PlanError;

/// Rollouts per decision when a scenario that passed validation is run.
pub const RUN_ROLLOUTS: u32 = 10;
/// Planning deadline per decision of such a run, seconds.
pub const RUN_DEADLINE_S: f64 = 0.05;
/// Rollouts when a decision that passed validation is planned.
pub const PLAN_ROLLOUTS: u32 = 20;
/// Planning deadline of that call, seconds.
pub const PLAN_DEADLINE_S: f64 = 1.0;

/// How far an input got.
#[derive(Debug)]
pub struct Outcome {
    /// The stage that rejected it, or [`Stage::Accepted`].
    pub stage: Stage,
    /// The rejection.
    pub error: Option<anyhow::Error>,
    /// The rejection's type and variant (`LogError::Rule`).
    pub error_kind: String,
    /// The line the rejection names, if it names one.
    pub error_line: Option<usize>,
    /// Panics (and domain bugs) the program caught itself and went on:
    /// in planner rollouts, in the actor's bodies.
    pub caught: Vec<String>,
}

impl Outcome {
    fn accepted(caught: Vec<String>) -> Outcome {
        Outcome {
            stage: Stage::Accepted,
            error: None,
            error_kind: String::new(),
            error_line: None,
            caught,
        }
    }

    fn rejected<E>(stage: Stage, kind: String, line: Option<usize>, e: E) -> Outcome
    where
        E: Into<anyhow::Error>,
    {
        Outcome {
            stage,
            error: Some(e.into()),
            error_kind: kind,
            error_line: line,
            caught: Vec::new(),
        }
    }
}

/// The variant's name of an error's `Debug` text (`Rule` of `Rule { .. }`).
fn variant(debug: &str) -> &str {
    debug.split(|c: char| !c.is_alphanumeric() && c != '_').next().unwrap_or("")
}

/// Run `input` (of `kind`, called `name`; decisions are checked against
/// `scenario`'s domain) through every stage. Inputs that are not UTF-8 go
/// through a file under `scratch`, as the program reads them.
pub fn check(kind: Kind, scenario: &Scenario, name: &str, input: &[u8], scratch: &Path) -> Outcome {
    match kind {
        Kind::Scenario => check_scenario(name, input, scratch),
        Kind::Decision => check_decision(scenario, name, input, scratch),
        Kind::Log => check_log(input),
    }
}

fn scratch_file(scratch: &Path, ext: &str, input: &[u8]) -> std::path::PathBuf {
    let id = format!("{:?}", std::thread::current().id());
    let digits: String = id.chars().filter(char::is_ascii_digit).collect();
    let path = scratch.join(format!("case-{digits}.{ext}"));
    // A failed write shows as the reader's own error on the path.
    let _ = std::fs::create_dir_all(scratch).and_then(|()| std::fs::write(&path, input));
    path
}

fn check_scenario(name: &str, input: &[u8], scratch: &Path) -> Outcome {
    let loaded = match std::str::from_utf8(input) {
        Ok(text) => Scenario::parse(name, text),
        Err(_) => Scenario::load(&scratch_file(scratch, "toml", input)),
    };
    let sc = match loaded {
        Ok(sc) => sc,
        Err(e) => {
            let (stage, line) = match &e {
                ScenarioError::Io { .. } => (Stage::Parse, None),
                ScenarioError::Parse { line, .. } => (Stage::Parse, Some(*line)),
                ScenarioError::Invalid { line, .. } => (Stage::Validation, Some(*line)),
            };
            let kind = format!("ScenarioError::{}", variant(&format!("{e:?}")));
            return Outcome::rejected(stage, kind, line, e);
        }
    };
    let opts = simrobot::RunOptions {
        rollouts: Some(RUN_ROLLOUTS),
        deadline_s: Some(RUN_DEADLINE_S),
        ..Default::default()
    };
    match simrobot::run(&sc, &opts) {
        Err(e) => {
            let kind = format!("ActorError::{}", variant(&format!("{e:?}")));
            Outcome::rejected(Stage::Run, kind, None, e)
        }
        Ok(run) => {
            let caught = run
                .report
                .problems
                .iter()
                .filter(|p| {
                    matches!(
                        p,
                        rae::Problem::Panic { .. }
                            | rae::Problem::ObservePanic { .. }
                            | rae::Problem::Divergence { .. }
                    )
                })
                .map(|p| format!("{p:?}"))
                .collect();
            Outcome::accepted(caught)
        }
    }
}

fn check_decision(sc: &Scenario, name: &str, input: &[u8], scratch: &Path) -> Outcome {
    let domain = sc.domain();
    let loaded = match std::str::from_utf8(input) {
        Ok(text) => upom::Decision::parse_for(&domain, name, text),
        Err(_) => upom::Decision::load_for(&domain, &scratch_file(scratch, "json", input)),
    };
    let decision = match loaded {
        Ok(d) => d,
        Err(e) => {
            let (stage, line) = match &e {
                PlanError::Parse { line, .. } => (Stage::Parse, Some(*line)),
                PlanError::Io { .. } | PlanError::Json { .. } => (Stage::Parse, None),
                PlanError::Invalid { line, .. } => (Stage::Validation, Some(*line)),
                _ => (Stage::Validation, None),
            };
            let kind = format!("PlanError::{}", variant(&format!("{e:?}")));
            return Outcome::rejected(stage, kind, line, e);
        }
    };
    let opts = simrobot::RunOptions {
        rollouts: Some(PLAN_ROLLOUTS),
        deadline_s: Some(PLAN_DEADLINE_S),
        ..Default::default()
    };
    let settings = simrobot::planner_settings(sc, &opts);
    match upom::plan(&domain, &sc.utility(), &decision, &settings) {
        Err(e) => {
            let kind = format!("PlanError::{}", variant(&format!("{e:?}")));
            Outcome::rejected(Stage::Run, kind, None, e)
        }
        Ok(answer) => Outcome::accepted(
            answer.panics.iter().map(|p| format!("{}: {}", p.method, p.message)).collect(),
        ),
    }
}

fn log_error(e: LogError) -> Outcome {
    let line = match &e {
        LogError::Read { line, .. }
        | LogError::TooLong { line, .. }
        | LogError::NotUtf8 { line, .. }
        | LogError::Parse { line, .. }
        | LogError::Rule { line, .. }
        | LogError::Truncated { line }
        | LogError::Header { line, .. }
        | LogError::Version { line, .. } => Some(*line),
        _ => None,
    };
    let stage = match &e {
        LogError::Read { .. }
        | LogError::TooLong { .. }
        | LogError::NotUtf8 { .. }
        | LogError::Parse { .. } => Stage::Parse,
        _ => Stage::Validation,
    };
    let kind = format!("LogError::{}", variant(&format!("{e:?}")));
    Outcome::rejected(stage, kind, line, e)
}

/// Read the log line by line through `rae plot heatmap`'s own reader
/// (`rae_cli::heatmap_log`), checking its payloads against the domain of
/// the shipped scenario its header names, then check the heatmap's input.
fn check_log(input: &[u8]) -> Outcome {
    let mut domain: Option<mobipick::Mobipick> = None;
    let mut payloads = |k: usize, line: &runlog::LogLine| -> Result<(), LogError> {
        if let runlog::Event::Run { header, .. } = &line.event {
            domain = shipped_domain(&header.trial);
        }
        domain.as_ref().map_or(Ok(()), |d| runlog::check_payloads(d, k, line))
    };
    let lines = runlog::LineReader::new(input);
    let row = match rae_cli::heatmap_log::row_from_lines(lines, String::new(), &mut payloads) {
        Ok(row) => row,
        Err(RowError::Log(e)) => return log_error(e),
        Err(RowError::NoRollouts) => {
            let e = rae_cli::exit::BadInput("the log holds no rollouts".into());
            return Outcome::rejected(Stage::Run, "BadInput".into(), None, e);
        }
    };
    match figures::Heatmap::from_summaries(vec![row], figures::HeatmapOptions::default()) {
        Ok(_) => Outcome::accepted(Vec::new()),
        Err(e) => {
            let kind = format!("FigureError::{}", variant(&format!("{e:?}")));
            Outcome::rejected(Stage::Run, kind, None, e)
        }
    }
}

/// The domain of the shipped scenario of trial `trial`, if there is one.
fn shipped_domain(trial: &str) -> Option<mobipick::Mobipick> {
    let root = crate::bases::workspace_root();
    let files = crate::bases::scenario_files(&root).ok()?;
    files
        .iter()
        .filter_map(|f| Scenario::load(f).ok())
        .find(|sc| sc.trial == trial)
        .map(|sc| sc.domain())
}
