//! `--log FILE` and `--mcap FILE`: the run's JSON-lines log and its MCAP
//! export, with Mobipick's pose and object-estimate channels.

use anyhow::{Context, Result};
use mobipick::{Mobipick, ObjectClass, Scenario, State};
use runlog::{RunHeader, StateChannel};
use serde_json::{json, Value};
use simrobot::{RunOptions, TrialRun};
use std::path::PathBuf;

/// Where to write a run's logs (both optional).
#[derive(Clone, Default)]
pub struct LogFiles {
    pub log: Option<PathBuf>,
    pub mcap: Option<PathBuf>,
}

impl LogFiles {
    /// Whether any is asked for (then rollouts must be recorded).
    pub fn any(&self) -> bool {
        self.log.is_some() || self.mcap.is_some()
    }

    /// The files of one of several trials: `run.jsonl` -> `run-1.1.jsonl`.
    pub fn for_trial(&self, trial: &str) -> LogFiles {
        LogFiles {
            log: self.log.as_deref().map(|p| runlog::tagged_path(p, trial)),
            mcap: self.mcap.as_deref().map(|p| runlog::tagged_path(p, trial)),
        }
    }

    /// Write the logs of a finished run.
    pub fn write(&self, sc: &Scenario, opts: &RunOptions, run: &TrialRun) -> Result<()> {
        if !self.any() {
            return Ok(());
        }
        let header = RunHeader {
            trial: sc.trial.clone(),
            name: sc.name.clone(),
            seed: run.result.seed,
            domain: "mobipick".into(),
            settings: json!({ "options": opts, "planner": sc.planner }),
        };
        let lines = runlog::events(&header, &run.report).context("logging the run")?;
        if let Some(p) = &self.log {
            runlog::save_jsonl(p, &lines)?;
        }
        if let Some(p) = &self.mcap {
            runlog::save_mcap(p, &lines, &channels(sc))?;
        }
        Ok(())
    }
}

/// `/robot/pose` (the believed base pose) and `/objects/estimates` (the
/// perceived objects; no message before the first is perceived).
pub fn channels(sc: &Scenario) -> Vec<StateChannel<'static, Mobipick>> {
    let names: Vec<String> = sc.layout.objects.iter().map(|o| o.name.clone()).collect();
    let pose_schema = json!({
        "type": "object",
        "properties": {"x": {"type": "number"}, "y": {"type": "number"},
                       "theta": {"type": "number"}, "at": {}},
        "required": ["x", "y", "theta"]
    });
    let objects_schema = json!({
        "type": "object",
        "properties": {"objects": {"type": "array", "items": {"type": "object"}}}
    });
    vec![
        StateChannel::new("/robot/pose", "mobipick.BasePose", pose_schema, |s: &State| {
            Some(json!({"x": s.base.x, "y": s.base.y, "theta": s.base.theta,
                        "at": serde_json::to_value(s.at).ok()}))
        }),
        StateChannel::new("/objects/estimates", "mobipick.ObjectEstimates", objects_schema, {
            move |s: &State| {
                let objects: Vec<Value> = s
                    .object_ids()
                    .filter_map(|o| {
                        let b = s.obj(o);
                        let p = b.pose?;
                        Some(json!({
                            "id": o.0, "name": names.get(o.0 as usize),
                            "box": b.class == ObjectClass::Box,
                            "x": p.x, "y": p.y, "theta": p.theta, "fine": b.fine,
                            "on": b.on.map(|t| t.0), "inside": b.inside.map(|x| x.0),
                            "delivered": b.delivered,
                        }))
                    })
                    .collect();
                (!objects.is_empty()).then(|| json!({ "objects": objects }))
            }
        }),
    ]
}
