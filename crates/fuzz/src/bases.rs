//! The inputs mutations start from: the shipped scenarios, the shipped
//! decision file, and logs of real runs made here; each with its sites,
//! grouped by the classes that apply to them.

use crate::class::{Class, Kind};
use crate::context::Context;
use crate::json_doc::{self, JsonLoc, Seg};
use crate::schema;
use crate::site::Site;
use crate::toml_doc::{self, TomlLoc};
use anyhow::{anyhow, Context as _, Result};
use mobipick::Scenario;
use serde_json::{json, Value};
use std::collections::BTreeMap;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The sites of a base, in its format.
#[derive(Debug)]
pub enum Sites {
    /// A scenario's TOML sites.
    Toml(Vec<Site<TomlLoc>>),
    /// A decision's or a log's JSON sites.
    Json(Vec<Site<JsonLoc>>),
}

impl Sites {
    fn len(&self) -> usize {
        match self {
            Sites::Toml(s) => s.len(),
            Sites::Json(s) => s.len(),
        }
    }

    fn admits(&self, i: usize, class: Class) -> bool {
        match self {
            Sites::Toml(s) => s[i].admits(class),
            Sites::Json(s) => s[i].admits(class),
        }
    }

    fn group(&self, i: usize) -> &str {
        match self {
            Sites::Toml(s) => &s[i].group,
            Sites::Json(s) => &s[i].group,
        }
    }

    fn stratum(&self, i: usize, class: Class) -> String {
        match self {
            Sites::Toml(s) => s[i].stratum(class),
            Sites::Json(s) => s[i].stratum(class),
        }
    }
}

/// One input to mutate.
#[derive(Debug)]
pub struct Base {
    /// Which kind of input.
    pub kind: Kind,
    /// Its name (a path, or what made it).
    pub name: String,
    /// Its text.
    pub text: String,
    /// The scenario it belongs to (itself, for a scenario): its domain
    /// checks decisions and decides what is out of range.
    pub scenario: Arc<Scenario>,
    /// Sizes and sets of its domain.
    pub ctx: Context,
    /// Its mutable fields.
    pub sites: Sites,
    /// For a log: each line's byte range (without its `\n`) and value.
    pub lines: Vec<(Range<usize>, Value)>,
    /// For each class, the sites it applies to, by stratum (what kind of
    /// field: a coordinate, a time, an id, a tag, a camera view...) and
    /// group: drawn stratum first, then group, then site, so that every
    /// kind of field gets its share.
    pub by_class: BTreeMap<Class, Vec<Vec<Vec<usize>>>>,
}

impl Base {
    fn new(kind: Kind, name: String, text: String, scenario: Arc<Scenario>, sites: Sites) -> Base {
        let mut by_class = BTreeMap::new();
        for class in kind.classes().into_iter().filter(|c| !c.is_raw()) {
            let mut strata: BTreeMap<String, BTreeMap<&str, Vec<usize>>> = BTreeMap::new();
            for i in (0..sites.len()).filter(|&i| sites.admits(i, class)) {
                let groups = strata.entry(sites.stratum(i, class)).or_default();
                groups.entry(sites.group(i)).or_default().push(i);
            }
            let strata = strata.into_values().map(|g| g.into_values().collect()).collect();
            by_class.insert(class, strata);
        }
        let ctx = Context::of(&scenario);
        Base { kind, name, text, scenario, ctx, sites, lines: Vec::new(), by_class }
    }

    /// Whether some site of this base admits `class`.
    pub fn has(&self, class: Class) -> bool {
        class.is_raw() || self.by_class.get(&class).is_some_and(|g| !g.is_empty())
    }
}

/// The workspace's root (the shipped scenarios and data are under it).
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn read(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))
}

/// The shipped scenario files, sorted by name.
pub fn scenario_files(root: &Path) -> Result<Vec<PathBuf>> {
    let dir = root.join("scenarios");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .with_context(|| format!("listing {}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    Ok(files)
}

/// `text` with every settings section written out whole (the defaults
/// made explicit), so that every field of them can be mutated; the
/// scenario it describes is the same.
pub fn explicit_settings(text: &str, sc: &Scenario) -> Result<String> {
    let sections = ["planner", "estimates", "perception", "truth"];
    let mut out = String::new();
    let mut skipping = false;
    for line in text.lines() {
        let t = line.trim_start();
        if t.starts_with('[') {
            skipping = sections.iter().any(|s| t.starts_with(&format!("[{s}]")));
        }
        if !skipping {
            out.push_str(line);
            out.push('\n');
        }
    }
    let tables = [
        ("planner", toml::to_string(&sc.planner)),
        ("estimates", toml::to_string(&sc.estimates)),
        ("perception", toml::to_string(&sc.perception)),
        ("truth", toml::to_string(&sc.truth)),
    ];
    for (name, body) in tables {
        out.push_str(&format!("\n[{name}]\n{}", body.map_err(|e| anyhow!("{name}: {e}"))?));
    }
    Ok(out)
}

fn scenario_base(name: String, text: String) -> Result<Base> {
    let sc = Scenario::parse(&name, &text).with_context(|| format!("the base {name} must load"))?;
    let sites = toml_doc::sites(&text).map_err(|e| anyhow!("{name}: {e}"))?;
    Ok(Base::new(Kind::Scenario, name, text, Arc::new(sc), Sites::Toml(sites)))
}

/// Every shipped scenario, and the first with its settings written out.
pub fn scenarios(root: &Path) -> Result<Vec<Base>> {
    let mut out = Vec::new();
    for f in scenario_files(root)? {
        let name = format!("scenarios/{}", f.file_name().unwrap_or_default().to_string_lossy());
        out.push(scenario_base(name, read(&f)?)?);
    }
    let first = out.first().ok_or_else(|| anyhow!("no scenario under {}", root.display()))?;
    let text = explicit_settings(&first.text, &first.scenario)?;
    let name = format!("{} (settings explicit)", first.name);
    let explicit = scenario_base(name, text)?;
    anyhow::ensure!(
        *explicit.scenario == *first.scenario,
        "writing out the settings of {} changed the scenario",
        first.name
    );
    out.push(explicit);
    Ok(out)
}

/// The shipped decision file, with the scenario it was saved from.
pub fn decisions(root: &Path) -> Result<Vec<Base>> {
    let sc = Scenario::load(&root.join("scenarios/1.1-box-used.toml"))?;
    let name = "benches/data/decision-1.1.json".to_string();
    let text = read(&root.join(&name))?;
    let value: Value = serde_json::from_str(&text)?;
    let sites = json_doc::sites(&value, 0, &schema::decision, &schema::decision_lowercase_tags, 4);
    let mut base = Base::new(Kind::Decision, name, text, Arc::new(sc), Sites::Json(sites));
    base.lines = vec![(0..base.text.len(), value)];
    let domain = base.scenario.domain();
    upom::Decision::parse_for(&domain, &base.name, &base.text)
        .with_context(|| format!("the base {} must load", base.name))?;
    Ok(vec![base])
}

/// The scenarios whose runs give the base logs: e-stop events, a
/// navigation fault, a perception failure.
pub const LOG_SCENARIOS: [&str; 2] = ["3.1-arm-failed.toml", "3.2-navigation-failed.toml"];

/// Planner rollouts per decision in the base logs (each is a line).
pub const LOG_ROLLOUTS: u32 = 50;

/// A real log: the scenario run with every rollout recorded, written by
/// `runlog` as `rae run --log` does. The planner's wall time (which
/// differs from run to run) is set to a fixed 0.001 s so that a seed
/// always gives the same log, byte for byte.
pub fn log_text(sc: &Scenario) -> Result<String> {
    let opts = simrobot::RunOptions {
        record_rollouts: true,
        rollouts: Some(LOG_ROLLOUTS),
        ..Default::default()
    };
    let run = simrobot::run(sc, &opts).map_err(|e| anyhow!("running {}: {e}", sc.trial))?;
    let header = runlog::RunHeader {
        trial: sc.trial.clone(),
        name: sc.name.clone(),
        seed: run.result.seed,
        domain: "mobipick".into(),
        settings: json!({ "options": opts, "planner": sc.planner }),
    };
    let mut lines = runlog::events(&header, &run.report)?;
    for l in &mut lines {
        if let runlog::Event::Decision { wall, .. } = &mut l.event {
            *wall = Some(runlog::Wall { planning_s: 0.001 });
        }
    }
    let mut out = Vec::new();
    runlog::write_jsonl(&mut out, &lines)?;
    Ok(String::from_utf8(out)?)
}

/// Logs of real runs of [`LOG_SCENARIOS`].
pub fn logs(root: &Path) -> Result<Vec<Base>> {
    let mut out = Vec::new();
    for file in LOG_SCENARIOS {
        let sc = Scenario::load(&root.join("scenarios").join(file))?;
        let text = log_text(&sc)?;
        let mut lines = Vec::new();
        let mut sites = Vec::new();
        let mut start = 0;
        for (i, line) in text.split_inclusive('\n').enumerate() {
            let body = line.trim_end_matches('\n');
            let value: Value = serde_json::from_str(body)?;
            let kind = value["type"].as_str().unwrap_or("").to_string();
            let meta = |segs: &[Seg], is_key: bool| schema::log_line(&kind, segs, is_key);
            let mut line_sites = json_doc::sites(&value, i, &meta, &|_| false, 3);
            for s in &mut line_sites {
                s.group = format!("{kind}:{}", s.group);
            }
            sites.extend(line_sites);
            lines.push((start..start + body.len(), value));
            start += line.len();
        }
        let name = format!("log of scenarios/{file} ({LOG_ROLLOUTS} rollouts per decision)");
        let mut base = Base::new(Kind::Log, name, text, Arc::new(sc), Sites::Json(sites));
        base.lines = lines;
        out.push(base);
    }
    Ok(out)
}

/// The bases of one kind.
pub fn of_kind(kind: Kind, root: &Path) -> Result<Vec<Base>> {
    match kind {
        Kind::Scenario => scenarios(root),
        Kind::Decision => decisions(root),
        Kind::Log => logs(root),
    }
}
