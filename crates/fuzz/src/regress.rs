//! Regression cases: every input that ever failed the harness, kept as a
//! file under `crates/fuzz/regressions/` with an entry in its `index.toml`
//! (what it is, what it must do), and replayed by a test.

use crate::case::Case;
use crate::class::{Class, Kind};
use crate::driver::{run_case, GroupKey, Report};
use crate::judge::{judge, Failure};
use anyhow::{anyhow, Context as _, Result};
use mobipick::Scenario;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::sync::mpsc::channel;
use std::sync::Arc;
use std::time::Duration;

/// One kept case.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Entry {
    /// The input, a file beside the index.
    pub file: String,
    /// Its kind (`scenario`, `decision`, `log`).
    pub kind: String,
    /// The mutation that made it.
    pub class: String,
    /// The mutated field (none for raw byte mutations).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub field: Option<String>,
    /// Other texts that count as naming the field.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub aliases: Vec<String>,
    /// Whether it must be rejected.
    pub must_reject: bool,
    /// The scenario whose domain checks it (decisions), relative to the
    /// workspace.
    pub scenario: String,
    /// How it failed when it was found.
    pub found: String,
    /// What it is.
    pub what: String,
}

/// The index file.
#[derive(Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Index {
    /// The cases.
    #[serde(default)]
    pub case: Vec<Entry>,
}

/// The regression folder of this crate.
pub fn folder() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("regressions")
}

/// Read the index of `dir` (empty if there is none).
pub fn load(dir: &Path) -> Result<Index> {
    let path = dir.join("index.toml");
    if !path.exists() {
        return Ok(Index::default());
    }
    let text = std::fs::read_to_string(&path).with_context(|| path.display().to_string())?;
    toml::from_str(&text).map_err(|e| anyhow!("{}: {e}", path.display()))
}

/// The scenario a case of `base` belongs to (decisions: the one saved
/// with the decision file; logs: the run's).
fn scenario_of(base: &str) -> String {
    match base {
        b if b.starts_with("scenarios/") => b.split(' ').next().unwrap_or(b).to_string(),
        b if b.starts_with("log of scenarios/") => {
            b.trim_start_matches("log of ").split(' ').next().unwrap_or(b).to_string()
        }
        _ => "scenarios/1.1-box-used.toml".to_string(),
    }
}

fn slug(s: &str) -> String {
    let mut out = String::new();
    for c in s.chars() {
        if c.is_ascii_alphanumeric() {
            out.push(c.to_ascii_lowercase());
        } else if !out.ends_with('-') {
            out.push('-');
        }
    }
    out.trim_matches('-').chars().take(60).collect()
}

/// The name a failure group is kept under: one file per cause, not per
/// field (a log's fields share their reader), so that the folder stays
/// small.
fn stem(key: &GroupKey) -> String {
    let (kind, class, failure, pattern, error) = key;
    let top = pattern.split(['.', '[']).next().unwrap_or("");
    let field = match (kind, failure) {
        (Kind::Scenario, _) => pattern.as_str(),
        (Kind::Log, Failure::FieldNotNamed) if error == "LogError::Parse" => "",
        _ if pattern.ends_with("(payload)") => pattern.as_str(),
        _ => top,
    };
    slug(&format!("{kind}-{class:?}-{failure}-{field}-{error}"))
}

/// A log cut short after the mutated line (and the rollouts of its
/// decision), closed by a trailer whose counts agree with the lines kept.
fn cut_log(case: &Case) -> Option<Vec<u8>> {
    let text = std::str::from_utf8(&case.input).ok()?;
    let lines: Vec<&str> = text.split_inclusive('\n').collect();
    let rollout = |l: &str| l.contains(r#""type":"rollout""#);
    let mut end = case.line?;
    // The heatmap needs a planner call: keep the first one's rollouts.
    if !lines[..end.min(lines.len())].iter().any(|l| rollout(l)) {
        end = lines.iter().position(|l| rollout(l))?.max(end);
    }
    while end < lines.len() && rollout(lines[end]) {
        end += 1;
    }
    if end + 1 >= lines.len() {
        return None;
    }
    let kept = &lines[..end];
    let count = |ty: &str| kept.iter().filter(|l| l.contains(&format!(r#""type":"{ty}""#))).count();
    let t = kept
        .iter()
        .rev()
        .find_map(|l| serde_json::from_str::<serde_json::Value>(l).ok()?.get("t")?.as_f64())
        .unwrap_or(0.0);
    let t = serde_json::to_string(&t).ok()?;
    let trailer = format!(
        r#"{{"seq":{},"t":{t},"type":"run_ended","roots":{},"commands":{},"decisions":{},"rollouts":{},"problems":{},"utility":0.0,"finished_at":{t}}}"#,
        kept.len(),
        count("root_submitted") + count("event"),
        count("command_dispatched"),
        count("decision"),
        count("rollout"),
        count("problem"),
    );
    Some(format!("{}{trailer}\n", kept.concat()).into_bytes())
}

/// Keep the representative case of every failure group of `report` in
/// `dir` (one file per cause; a cause already kept is left alone), a log
/// cut short after its mutated line where it fails the same way so.
/// Returns the files written.
pub fn save(dir: &Path, root: &Path, report: &Report) -> Result<Vec<String>> {
    let mut index = load(dir)?;
    let mut written = Vec::new();
    let scratch = std::env::temp_dir().join(format!("rae-fuzz-save-{}", std::process::id()));
    for (key, g) in &report.failures {
        let (kind, class, failure, _, _) = key;
        let file = format!("{}.{}", stem(key), kind.extension());
        if index.case.iter().any(|e| e.file == file) {
            continue;
        }
        let scenario = scenario_of(&g.case.base);
        let mut input = g.case.input.clone();
        if let Some(cut) = cut_log(&g.case) {
            let sc = Scenario::load(&root.join(&scenario))?;
            let shorter = Case { input: cut, ..g.case.clone() };
            let same = crate::driver::quietly(|| run_case(&shorter, &sc, &scratch))
                .is_ok_and(|out| judge(&shorter, &out).iter().any(|(f, _)| f == failure));
            if same {
                input = shorter.input;
            }
        }
        std::fs::create_dir_all(dir)?;
        std::fs::write(dir.join(&file), &input)?;
        index.case.push(Entry {
            file: file.clone(),
            kind: kind.name().into(),
            class: class.name().into(),
            field: g.case.field.clone(),
            aliases: g.case.aliases.clone(),
            must_reject: g.case.must_reject,
            scenario,
            found: format!("{failure}: {}", g.detail.chars().take(300).collect::<String>()),
            what: format!("{} ({})", g.case.what, g.case.base),
        });
        written.push(file);
    }
    let _ = std::fs::remove_dir_all(&scratch);
    let text = toml::to_string(&index).map_err(|e| anyhow!("writing the index: {e}"))?;
    std::fs::write(dir.join("index.toml"), text)?;
    Ok(written)
}

/// A kept case as a [`Case`], with its scenario.
pub fn case_of(dir: &Path, root: &Path, e: &Entry) -> Result<(Case, Scenario)> {
    let kind =
        Kind::from_name(&e.kind).ok_or_else(|| anyhow!("{}: no kind `{}`", e.file, e.kind))?;
    let class =
        Class::from_name(&e.class).ok_or_else(|| anyhow!("{}: no class `{}`", e.file, e.class))?;
    let input = std::fs::read(dir.join(&e.file)).with_context(|| e.file.clone())?;
    let scenario = Scenario::load(&root.join(&e.scenario))?;
    let case = Case {
        kind,
        base: format!("regressions/{}", e.file),
        class,
        field: e.field.clone(),
        line: None,
        aliases: e.aliases.clone(),
        what: e.what.clone(),
        must_reject: e.must_reject,
        payload: false,
        input,
    };
    Ok((case, scenario))
}

/// The failures of one replayed case (none when it passes).
pub type Verdict = Vec<(Failure, String)>;

/// Replay every kept case of `dir`: the failures of each (none when it
/// passes), a hang after `hang_after`.
pub fn replay(dir: &Path, root: &Path, hang_after: Duration) -> Result<Vec<(Entry, Verdict)>> {
    let index = load(dir)?;
    let scratch = std::env::temp_dir().join(format!("rae-fuzz-replay-{}", std::process::id()));
    let mut out = Vec::new();
    for e in index.case {
        let (case, scenario) = case_of(dir, root, &e)?;
        let (tx, rx) = channel();
        let (case, scenario) = (Arc::new(case), Arc::new(scenario));
        let (c, s, dir) = (case.clone(), scenario.clone(), scratch.clone());
        std::thread::spawn(move || {
            let _ = tx.send(crate::driver::quietly(|| run_case(&c, &s, &dir)));
        });
        let failures = match rx.recv_timeout(hang_after) {
            Ok(Ok(outcome)) => judge(&case, &outcome),
            Ok(Err(panic)) => vec![(Failure::Panic, panic)],
            Err(_) => vec![(Failure::Hang, format!("still running after {hang_after:?}"))],
        };
        out.push((e, failures));
    }
    let _ = std::fs::remove_dir_all(&scratch);
    Ok(out)
}
