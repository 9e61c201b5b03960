//! What `rae run` says about a robot's faults and about a signal: every
//! fault (a command the robot failed with a reason, one that timed out or
//! was refused, a result it could not read, a retry budget used up) on
//! stderr as it is booked, naming its command, and in the printed result;
//! SIGINT and SIGTERM cancel the open root tasks so that the run ends with
//! the partial result it has and its log files closed.

use mobipick::Mobipick;
use rae::{Problem, RunReport};
use serde::Serialize;
use simrobot::TrialResult;
use std::collections::BTreeSet;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// One fault, as the result lists it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Fault {
    /// The root task it belongs to (none for a fault of the link).
    pub root: Option<usize>,
    /// The command, in its debug form (none when none is known).
    pub command: Option<String>,
    /// What happened: failed, timed_out, refused, unreadable, gave_up,
    /// stalled, unknown_status, disconnected.
    pub how: &'static str,
    /// In words.
    pub why: String,
}

impl Fault {
    /// One stderr line.
    pub fn line(&self) -> String {
        match &self.command {
            Some(c) => format!("rae: command {c} {}: {}", self.how.replace('_', " "), self.why),
            None => format!("rae: {}: {}", self.how.replace('_', " "), self.why),
        }
    }
}

/// The fault a problem is, if it is one of the robot's (or of the budget).
fn of_problem(p: &Problem) -> Option<Fault> {
    let f = |root, command: &String, how, why: String| Fault {
        root: Some(root),
        command: Some(command.clone()),
        how,
        why,
    };
    Some(match p {
        Problem::Failed { root, command, why } => f(*root, command, "failed", why.clone()),
        Problem::TimedOut { root, command, after, on_belief } => {
            let what = if *on_belief { "its condition did not hold" } else { "no answer" };
            f(*root, command, "timed_out", format!("{what} within {:.1} s", after.0))
        }
        Problem::Refused { root, command, why } => f(*root, command, "refused", why.clone()),
        Problem::GaveUp { root, command, command_kind, budget, failures } => {
            let why = match budget {
                rae::Budget::Kind => format!("{command_kind} failed {failures} times in a row"),
                rae::Budget::Root => format!("{failures} commands of root {root} failed"),
            };
            f(*root, command, "gave_up", format!("{why}; the root task ends failed"))
        }
        Problem::Stalled { root, command } => {
            f(*root, command, "stalled", "nothing can answer it".into())
        }
        Problem::InvalidObservation { observation, why } => Fault {
            root: None,
            command: None,
            how: "unreadable",
            why: format!("observation {observation} skipped: {why}"),
        },
        Problem::UnknownStatus { id } => Fault {
            root: None,
            command: None,
            how: "unknown_status",
            why: format!("the robot reported command #{id}, which nobody waits for"),
        },
        Problem::Disconnected { message } => {
            Fault { root: None, command: None, how: "disconnected", why: message.clone() }
        }
        _ => return None,
    })
}

/// Every fault of a run: its problems that are faults and, on a robot,
/// each failed command no problem explains (a robot that said only
/// `ok=false`).
pub fn faults(report: &RunReport<Mobipick>, robot: bool) -> Vec<Fault> {
    let mut out: Vec<Fault> = report.problems.iter().filter_map(of_problem).collect();
    if robot {
        let explained = explained(report);
        for (k, c) in report.commands.iter().enumerate() {
            if c.ok == Some(false) && !explained.contains(&k) && c.refused.is_none() {
                out.push(Fault {
                    root: Some(c.root),
                    command: Some(format!("{:?}", c.command)),
                    how: "failed",
                    why: "the robot answered ok=false".into(),
                });
            }
        }
    }
    out
}

/// The commands (indices) a failed or timed-out problem names, matched in
/// order per root and command.
fn explained(report: &RunReport<Mobipick>) -> BTreeSet<usize> {
    let mut used = BTreeSet::new();
    for p in &report.problems {
        let (root, command) = match p {
            Problem::Failed { root, command, .. } | Problem::TimedOut { root, command, .. } => {
                (*root, command)
            }
            _ => continue,
        };
        let k = report.commands.iter().enumerate().position(|(k, c)| {
            c.root == root
                && c.ok == Some(false)
                && !used.contains(&k)
                && format!("{:?}", c.command) == *command
        });
        if let Some(k) = k {
            used.insert(k);
        }
    }
    used
}

/// Prints each fault on stderr once, as the run books it.
#[derive(Default)]
pub struct FaultWatch {
    problems: usize,
    printed_commands: BTreeSet<usize>,
}

impl FaultWatch {
    /// Print what is new in `report`; on a robot (`robot`) every fault, in
    /// simulation only the budgets used up (a simulated command fails by
    /// design, and a simulated run's stderr stays quiet).
    pub fn update(&mut self, report: &RunReport<Mobipick>, robot: bool) {
        for p in &report.problems[self.problems..] {
            let shown = robot || matches!(p, Problem::GaveUp { .. });
            if let Some(f) = of_problem(p).filter(|_| shown) {
                eprintln!("{}", f.line());
            }
        }
        self.problems = report.problems.len();
        if !robot {
            return;
        }
        let explained = explained(report);
        for (k, c) in report.commands.iter().enumerate() {
            let unexplained = c.ok == Some(false) && c.refused.is_none() && !explained.contains(&k);
            // Its problem (if any) comes with its end: wait for the end.
            if unexplained && c.ended.is_some() && self.printed_commands.insert(k) {
                eprintln!("rae: command {:?} failed: the robot answered ok=false", c.command);
            }
        }
    }
}

/// What `rae run --json` prints: the row and what went wrong.
#[derive(Serialize)]
pub struct RunOutput<'a> {
    #[serde(flatten)]
    pub result: &'a TrialResult,
    /// Every fault (see [`faults`]).
    pub faults: Vec<Fault>,
    /// Whether SIGINT or SIGTERM ended the run early.
    pub interrupted: bool,
}

/// SIGINT or SIGTERM seen.
#[derive(Clone)]
pub struct Interrupt(Arc<AtomicBool>);

impl Interrupt {
    /// Catch SIGINT and SIGTERM from now on.
    pub fn install() -> anyhow::Result<Interrupt> {
        let flag = Arc::new(AtomicBool::new(false));
        let f = flag.clone();
        ctrlc::set_handler(move || f.store(true, Ordering::Release))
            .map_err(|e| anyhow::anyhow!("installing the signal handler: {e}"))?;
        Ok(Interrupt(flag))
    }

    /// Whether a signal came.
    pub fn seen(&self) -> bool {
        self.0.load(Ordering::Acquire)
    }
}

/// Why an interrupted run's roots are cancelled.
pub const CANCELLED: &str = "interrupted by SIGINT or SIGTERM";
