//! A share's files, and merging shares into one summary.
//!
//! A share writes into its folder `runs-K-of-N.jsonl` (the rows),
//! `runs-K-of-N.csv` (the same rows for spreadsheets) and, last,
//! `shard-K-of-N.json` (the plan, the shard, how many rows and how long it
//! took): a share without its `shard-*.json` did not finish. Array tasks
//! may share one folder: the names differ.

use crate::error::EvalError;
use crate::plan::{Plan, Shard};
use crate::row::{read_jsonl, write_atomically, write_csv, write_jsonl, Row};
use crate::summarise::summarise;
use crate::summary::{ShardTiming, Summary};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// What a share's `shard-K-of-N.json` says.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShardMeta {
    /// The whole plan.
    pub plan: Plan,
    /// Which share.
    pub shard: Shard,
    /// Rows it wrote.
    pub runs: usize,
    /// Threads it ran on.
    pub jobs: usize,
    /// Its wall time, s.
    pub wall_s: f64,
    /// Its rows file, beside this one.
    pub rows: String,
}

impl ShardMeta {
    /// Its line of the timing section.
    pub fn timing(&self) -> ShardTiming {
        ShardTiming {
            shard: self.shard.to_string(),
            runs: self.runs,
            jobs: self.jobs,
            wall_s: self.wall_s,
        }
    }
}

/// Write a share's rows and, last, its meta file into `dir`; the paths written.
pub fn write_share(
    dir: &Path,
    plan: &Plan,
    shard: Shard,
    rows: &[Row],
    jobs: usize,
    wall_s: f64,
) -> Result<Vec<PathBuf>, EvalError> {
    std::fs::create_dir_all(dir).map_err(|e| EvalError::io(dir, e))?;
    let stem = format!("{}-of-{}", shard.index, shard.count);
    let jsonl = dir.join(format!("runs-{stem}.jsonl"));
    let csv = dir.join(format!("runs-{stem}.csv"));
    let meta_path = dir.join(format!("shard-{stem}.json"));
    write_jsonl(&jsonl, rows)?;
    write_csv(&csv, rows)?;
    let meta = ShardMeta {
        plan: plan.clone(),
        shard,
        runs: rows.len(),
        jobs,
        wall_s,
        rows: format!("runs-{stem}.jsonl"),
    };
    let text = serde_json::to_string_pretty(&meta).map_err(|e| EvalError::Parse {
        path: meta_path.clone(),
        line: 0,
        message: e.to_string(),
    })?;
    write_atomically(&meta_path, format!("{text}\n").as_bytes())?;
    Ok(vec![jsonl, csv, meta_path])
}

/// Shares read back: the plan, every row, and each share's timing.
#[derive(Clone, Debug, PartialEq)]
pub struct Shares {
    /// The plan they all belong to.
    pub plan: Plan,
    /// Every row of every share.
    pub rows: Vec<Row>,
    /// Per share.
    pub timing: Vec<ShardTiming>,
}

/// The meta files a path names: itself, or a folder's `shard-*.json`.
fn meta_files(path: &Path) -> Result<Vec<PathBuf>, EvalError> {
    if !path.is_dir() {
        if !path.exists() {
            return Err(EvalError::io(
                path,
                std::io::Error::new(std::io::ErrorKind::NotFound, "no such file or folder"),
            ));
        }
        return Ok(vec![path.to_path_buf()]);
    }
    let mut out: Vec<PathBuf> = std::fs::read_dir(path)
        .map_err(|e| EvalError::io(path, e))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_name().and_then(|n| n.to_str()).is_some_and(|n| {
                n.starts_with("shard-") && n.ends_with(".json") && n.contains("-of-")
            })
        })
        .collect();
    out.sort();
    if out.is_empty() {
        return Err(EvalError::Merge(format!(
            "{}: no shard-K-of-N.json here (did the shares finish?)",
            path.display()
        )));
    }
    Ok(out)
}

/// Read the shares in `paths` (folders or `shard-*.json` files), checking
/// that they are every share of one plan, each once, with all their rows.
pub fn read_shares(paths: &[PathBuf]) -> Result<Shares, EvalError> {
    let mut metas: Vec<(PathBuf, ShardMeta)> = Vec::new();
    for p in paths {
        for f in meta_files(p)? {
            let text = std::fs::read_to_string(&f).map_err(|e| EvalError::io(&f, e))?;
            let meta: ShardMeta = serde_json::from_str(&text).map_err(|e| EvalError::Parse {
                path: f.clone(),
                line: e.line(),
                message: e.to_string(),
            })?;
            metas.push((f, meta));
        }
    }
    let Some((first_path, first)) = metas.first().cloned() else {
        return Err(EvalError::Merge("no shares given".into()));
    };
    metas.sort_by_key(|(_, m)| m.shard);
    for (f, m) in &metas {
        if m.plan != first.plan {
            return Err(EvalError::Merge(format!(
                "{} belongs to another plan than {} (other flags or master seed)",
                f.display(),
                first_path.display()
            )));
        }
        if m.shard.count != first.shard.count {
            return Err(EvalError::Merge(format!(
                "{} is shard {} but {} is shard {}: one evaluation has one shard count",
                f.display(),
                m.shard,
                first_path.display(),
                first.shard
            )));
        }
    }
    for w in metas.windows(2) {
        if w[0].1.shard == w[1].1.shard {
            return Err(EvalError::Merge(format!(
                "shard {} is there twice: {} and {}",
                w[0].1.shard,
                w[0].0.display(),
                w[1].0.display()
            )));
        }
    }
    let count = first.shard.count;
    let missing: Vec<String> = (1..=count)
        .filter(|k| !metas.iter().any(|(_, m)| m.shard.index == *k))
        .map(|k| format!("{k}/{count}"))
        .collect();
    if !missing.is_empty() {
        return Err(EvalError::Merge(format!("shard(s) missing: {}", missing.join(", "))));
    }
    let mut rows = Vec::new();
    let mut timing = Vec::new();
    for (f, m) in &metas {
        let rows_path = f.parent().unwrap_or(Path::new(".")).join(&m.rows);
        let share = read_jsonl(&rows_path)?;
        if share.len() != m.runs {
            return Err(EvalError::Merge(format!(
                "{}: {} rows, but {} says {}",
                rows_path.display(),
                share.len(),
                f.display(),
                m.runs
            )));
        }
        if let Some(r) =
            share.iter().find(|r| !m.shard.holds(r.scenario * m.plan.seeds + r.seed_index))
        {
            return Err(EvalError::Merge(format!(
                "{}: scenario {} seed {} is not shard {}'s",
                rows_path.display(),
                r.scenario,
                r.seed_index,
                m.shard
            )));
        }
        rows.extend(share);
        timing.push(m.timing());
    }
    Ok(Shares { plan: first.plan, rows, timing })
}

/// The summary of the shares in `paths`: the one an unsharded run of the
/// plan gives, but for the timing section.
pub fn merge(paths: &[PathBuf]) -> Result<Summary, EvalError> {
    let s = read_shares(paths)?;
    summarise(&s.plan, &s.rows, s.timing)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::summarise::tests::{plan, rows};

    fn temp(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("rae-eval-merge-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        dir
    }

    fn without_timing(s: &Summary) -> String {
        let mut v = serde_json::to_value(s).expect("json");
        v.as_object_mut().expect("an object").remove("timing");
        serde_json::to_string_pretty(&v).expect("text")
    }

    #[test]
    fn four_shards_merge_into_the_unsharded_summary() {
        let p = plan();
        let all = rows(&p);
        let whole = temp("whole");
        write_share(&whole, &p, Shard::ALL, &all, 2, 1.5).expect("write whole");
        let unsharded = summarise(&p, &all, vec![]).expect("summary");
        let split = temp("split");
        for k in 1..=4 {
            let shard = Shard::new(k, 4).expect("shard");
            let share: Vec<Row> = p
                .share(shard)
                .iter()
                .map(|s| {
                    all.iter()
                        .find(|r| r.key() == (s.scenario, s.seed_index, s.arm))
                        .cloned()
                        .expect("a row per run")
                })
                .collect();
            write_share(&split, &p, shard, &share, 1, k as f64).expect("write share");
        }
        let merged = merge(std::slice::from_ref(&split)).expect("merge");
        assert_eq!(without_timing(&merged), without_timing(&unsharded));
        assert_eq!(
            without_timing(&merge(std::slice::from_ref(&whole)).expect("one")),
            without_timing(&unsharded)
        );
        assert_eq!(merged.timing.shards.len(), 4);
        assert_eq!(merged.comparable(), unsharded.comparable());
        assert!(merged.comparable().modes.iter().all(|m| m.deadline_s.is_none()));

        // A share missing, or one of another plan, is refused.
        std::fs::remove_file(split.join("shard-3-of-4.json")).expect("rm");
        let e = merge(std::slice::from_ref(&split)).expect_err("missing");
        assert!(e.to_string().contains("3/4"), "{e}");
        let e = merge(&[split.clone(), whole.clone()]).expect_err("mixed counts");
        assert!(e.is_bad_input(), "{e}");
        let other = Plan { seed: 10, ..p.clone() };
        write_share(&split, &other, Shard::new(3, 4).expect("3/4"), &[], 1, 0.0).expect("other");
        let e = merge(std::slice::from_ref(&split)).expect_err("another plan");
        assert!(e.to_string().contains("another plan"), "{e}");
        std::fs::remove_dir_all(&split).expect("rm");
        std::fs::remove_dir_all(&whole).expect("rm");
    }
}
