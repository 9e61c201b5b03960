//! One row per run, and its files: JSON lines (what merges read) and CSV
//! (for spreadsheets; it reads back exactly too).

use crate::error::EvalError;
use crate::plan::{parse_ucb, ucb_name, Arm, Mode, RunSpec};
use serde::{Deserialize, Serialize};
use std::io::Write;
use std::path::Path;

/// What one run gave.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Row {
    /// The scenario's index in the plan.
    pub scenario: usize,
    /// Its generator seed.
    pub scenario_seed: u64,
    /// The seed's index within the scenario.
    pub seed_index: usize,
    /// The run's seed.
    pub seed: u64,
    /// How the actor chose.
    pub mode: Mode,
    /// UPOM's rollouts per decision (none without planning, or by deadline).
    pub rollouts: Option<u32>,
    /// UPOM's deadline per decision, s.
    pub deadline_s: Option<f64>,
    /// UPOM's UCB rule (none without planning).
    pub ucb: Option<upom::Ucb>,
    /// UPOM's exploration constant, on the rule's scale.
    pub exploration: Option<f64>,
    /// The run's utility: the world's (Eq. 1 over the tools on the target
    /// table at the end, at the time each last arrived there).
    pub utility: f64,
    /// The actor's own view: Eq. 1 over what its record booked.
    #[serde(default)]
    pub actor_utility: f64,
    /// Tools on the target table at the end.
    pub collected: usize,
    /// Tools there were to collect.
    pub total: usize,
    /// Whether every root task ended in success.
    pub success: bool,
    /// Root tasks (events excluded).
    pub roots: usize,
    /// Retries over the root tasks.
    pub retries: usize,
    /// Decisions between several instances.
    pub decisions: usize,
    /// Acting time on the simulated clock, s.
    pub acting_s: f64,
    /// Planner wall time over the run, s (wall clock).
    pub planning_s: f64,
    /// Wall time of the whole run, s (wall clock).
    pub wall_s: f64,
}

impl Row {
    /// The row of run `spec` before its measures (all zero, no success):
    /// what a runner fills in, `Row { utility, .., ..Row::of_spec(spec) }`.
    pub fn of_spec(spec: &RunSpec) -> Row {
        Row {
            scenario: spec.scenario,
            scenario_seed: spec.scenario_seed,
            seed_index: spec.seed_index,
            seed: spec.seed,
            mode: spec.arm.mode,
            rollouts: spec.arm.rollouts,
            deadline_s: spec.arm.deadline_s,
            ucb: spec.arm.ucb,
            exploration: spec.arm.exploration,
            utility: 0.0,
            actor_utility: 0.0,
            collected: 0,
            total: 0,
            success: false,
            roots: 0,
            retries: 0,
            decisions: 0,
            acting_s: 0.0,
            planning_s: 0.0,
            wall_s: 0.0,
        }
    }

    /// Its arm.
    pub fn arm(&self) -> Arm {
        Arm {
            mode: self.mode,
            rollouts: self.rollouts,
            deadline_s: self.deadline_s,
            ucb: self.ucb,
            exploration: self.exploration,
        }
    }

    /// The order rows are summed in: scenario, seed, mode (arm).
    pub fn key(&self) -> (usize, usize, Arm) {
        (self.scenario, self.seed_index, self.arm())
    }
}

/// The CSV columns, in order.
pub const CSV_HEADER: &str = "scenario,scenario_seed,seed_index,seed,mode,rollouts,deadline_s,\
ucb,exploration,utility,collected,total,success,roots,retries,decisions,acting_s,planning_s,wall_s,\
actor_utility";

/// Columns of [`CSV_HEADER`].
const FIELDS: usize = 20;

/// Write rows as JSON lines.
pub fn write_jsonl(path: &Path, rows: &[Row]) -> Result<(), EvalError> {
    let mut text = String::new();
    for r in rows {
        // A row of numbers and fixed names always serialises.
        let line = serde_json::to_string(r).map_err(|e| EvalError::Parse {
            path: path.to_path_buf(),
            line: 0,
            message: e.to_string(),
        })?;
        text.push_str(&line);
        text.push('\n');
    }
    write_atomically(path, text.as_bytes())
}

/// Read rows written by [`write_jsonl`].
pub fn read_jsonl(path: &Path) -> Result<Vec<Row>, EvalError> {
    let text = std::fs::read_to_string(path).map_err(|e| EvalError::io(path, e))?;
    text.lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(i, l)| {
            serde_json::from_str(l).map_err(|e| EvalError::Parse {
                path: path.to_path_buf(),
                line: i + 1,
                message: e.to_string(),
            })
        })
        .collect()
}

fn opt<T: ToString>(v: Option<T>) -> String {
    v.map_or(String::new(), |v| v.to_string())
}

/// Write rows as CSV ([`CSV_HEADER`]; an empty field is none). Floats are
/// written in Rust's shortest round-trip form, so they read back exactly.
pub fn write_csv(path: &Path, rows: &[Row]) -> Result<(), EvalError> {
    let mut text = String::from(CSV_HEADER);
    text.push('\n');
    for r in rows {
        let fields = [
            r.scenario.to_string(),
            r.scenario_seed.to_string(),
            r.seed_index.to_string(),
            r.seed.to_string(),
            r.mode.to_string(),
            opt(r.rollouts),
            opt(r.deadline_s),
            opt(r.ucb.map(ucb_name)),
            opt(r.exploration),
            r.utility.to_string(),
            r.collected.to_string(),
            r.total.to_string(),
            r.success.to_string(),
            r.roots.to_string(),
            r.retries.to_string(),
            r.decisions.to_string(),
            r.acting_s.to_string(),
            r.planning_s.to_string(),
            r.wall_s.to_string(),
            r.actor_utility.to_string(),
        ];
        text.push_str(&fields.join(","));
        text.push('\n');
    }
    write_atomically(path, text.as_bytes())
}

/// Read rows written by [`write_csv`].
pub fn read_csv(path: &Path) -> Result<Vec<Row>, EvalError> {
    let text = std::fs::read_to_string(path).map_err(|e| EvalError::io(path, e))?;
    let bad =
        |line: usize, message: String| EvalError::Parse { path: path.to_path_buf(), line, message };
    let mut lines = text.lines().enumerate();
    match lines.next() {
        Some((_, h)) if h.trim() == CSV_HEADER => {}
        _ => return Err(bad(1, format!("expected the header `{CSV_HEADER}`"))),
    }
    let mut rows = Vec::new();
    for (i, line) in lines.filter(|(_, l)| !l.trim().is_empty()) {
        let n = i + 1;
        let f: Vec<&str> = line.trim().split(',').collect();
        if f.len() != FIELDS {
            return Err(bad(n, format!("expected {FIELDS} fields, got {}", f.len())));
        }
        fn num<T: std::str::FromStr>(s: &str, col: &str) -> Result<T, String> {
            s.parse().map_err(|_| format!("`{col}`: not a number: `{s}`"))
        }
        fn maybe<T: std::str::FromStr>(s: &str, col: &str) -> Result<Option<T>, String> {
            if s.is_empty() {
                Ok(None)
            } else {
                num(s, col).map(Some)
            }
        }
        let parse = || -> Result<Row, String> {
            Ok(Row {
                scenario: num(f[0], "scenario")?,
                scenario_seed: num(f[1], "scenario_seed")?,
                seed_index: num(f[2], "seed_index")?,
                seed: num(f[3], "seed")?,
                mode: f[4].parse().map_err(|e: EvalError| e.to_string())?,
                rollouts: maybe(f[5], "rollouts")?,
                deadline_s: maybe(f[6], "deadline_s")?,
                ucb: match f[7] {
                    "" => None,
                    u => Some(parse_ucb(u).map_err(|e| format!("`ucb`: {e}"))?),
                },
                exploration: maybe(f[8], "exploration")?,
                utility: num(f[9], "utility")?,
                collected: num(f[10], "collected")?,
                total: num(f[11], "total")?,
                success: f[12].parse().map_err(|_| format!("`success`: `{}`", f[12]))?,
                roots: num(f[13], "roots")?,
                retries: num(f[14], "retries")?,
                decisions: num(f[15], "decisions")?,
                acting_s: num(f[16], "acting_s")?,
                planning_s: num(f[17], "planning_s")?,
                wall_s: num(f[18], "wall_s")?,
                actor_utility: num(f[19], "actor_utility")?,
            })
        };
        rows.push(parse().map_err(|m| bad(n, m))?);
    }
    Ok(rows)
}

/// Write a file whole or not at all (beside it, then renamed): a task
/// killed mid-write leaves no half file for a merge to read.
pub(crate) fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), EvalError> {
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(format!(".tmp{}", std::process::id()));
    let tmp = std::path::PathBuf::from(tmp);
    let write = || -> std::io::Result<()> {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    };
    write().map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        EvalError::io(path, e)
    })
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A row with awkward numbers (a float needing all its digits).
    pub(crate) fn row(scenario: usize, seed_index: usize, arm: Arm, utility: f64) -> Row {
        Row {
            scenario,
            scenario_seed: 1000 + scenario as u64,
            seed_index,
            seed: u64::MAX - seed_index as u64,
            mode: arm.mode,
            rollouts: arm.rollouts,
            deadline_s: arm.deadline_s,
            ucb: arm.ucb,
            exploration: arm.exploration,
            utility,
            actor_utility: utility + 0.5,
            collected: 2,
            total: 3,
            success: seed_index.is_multiple_of(2),
            roots: 1,
            retries: scenario % 3,
            decisions: 4,
            acting_s: 123.456_789_012_345_67,
            planning_s: 0.1 + 0.2,
            wall_s: 1e-7,
        }
    }

    fn temp(name: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("rae-eval-row-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        dir.join(name)
    }

    fn sample() -> Vec<Row> {
        vec![
            row(0, 0, Arm::FIRST, 12.345_678_901_234_567),
            row(0, 1, Arm::upom(100), -0.0),
            row(3, 0, Arm::upom_deadline(0.05), 1.0 / 3.0),
            row(4, 1, Arm::upom(10).with_rule(crate::plan::Rule::NORMALISED), 2.5),
        ]
    }

    #[test]
    fn csv_round_trips_exactly() {
        let p = temp("rows.csv");
        write_csv(&p, &sample()).expect("write");
        assert_eq!(read_csv(&p).expect("read"), sample());
        let text = std::fs::read_to_string(&p).expect("text");
        assert!(text.starts_with(CSV_HEADER));
        assert!(text.contains(",first,,,,,"), "{text}");
        assert!(text.contains(",upom,10,,normalised,1.4142135623730951,"), "{text}");
        std::fs::remove_file(&p).expect("rm");
    }

    #[test]
    fn jsonl_round_trips_exactly() {
        let p = temp("rows.jsonl");
        write_jsonl(&p, &sample()).expect("write");
        assert_eq!(read_jsonl(&p).expect("read"), sample());
        std::fs::remove_file(&p).expect("rm");
    }

    #[test]
    fn broken_files_name_their_line() {
        let p = temp("bad.csv");
        std::fs::write(&p, format!("{CSV_HEADER}\n1,2,3\n")).expect("write");
        let e = read_csv(&p).expect_err("short line");
        assert!(matches!(e, EvalError::Parse { line: 2, .. }), "{e}");
        std::fs::write(&p, "nope\n").expect("write");
        assert!(read_csv(&p).is_err());
        std::fs::remove_file(&p).expect("rm");
    }
}
