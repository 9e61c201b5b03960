//! `--log FILE` and `--mcap FILE`: the run's JSON-lines log and its MCAP
//! export, with Mobipick's pose and object-estimate channels and the
//! Foxglove scene, frames, log and utility (with the simulator's truth).

use anyhow::{Context, Result};
use mobipick::{Mobipick, ObjectClass, Scenario, State};
use mobipick_foxglove::{LineFeed, Truth, TruthLog};
use rae::Platform;
use runlog::{JsonlFile, LogError, McapWriter, RunHeader, Spill, StateChannel};
use serde_json::{json, Value};
use simrobot::{RunOptions, SimActor, TrialRun};
use std::fs::File;
use std::io::BufWriter;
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

    /// Run a scenario and write its logs without holding the run's
    /// rollouts: they go through the actor's rollout sink into a temporary
    /// spill file, not the report (whose decisions then hold none), and the
    /// files are written one line at a time. The files are created before
    /// the run, so that a path that cannot be written fails at once.
    /// Without logs asked for, a plain observed run.
    pub fn run(
        &self,
        sc: &Scenario,
        opts: &RunOptions,
        observe: &mut dyn FnMut(&SimActor<'_>),
    ) -> Result<TrialRun> {
        if !self.any() {
            return Ok(simrobot::run_observed(sc, opts, observe)?);
        }
        let channels = channels(sc);
        let out = self.open(&channels)?;
        let mut spill = Spill::new().context("logging the run")?;
        let mut truth = TruthLog::default();
        let mut observe = |actor: &SimActor<'_>| {
            note_truth(&mut truth, actor);
            observe(actor);
        };
        let run =
            TrialRun::streamed(sc, opts, &mut observe, &mut |k, records| spill.push(k, &records))?;
        out.write(sc, opts, &run, Some(&mut spill), Some(&truth))?;
        Ok(run)
    }

    /// Write the logs of a finished run whose report holds its rollouts,
    /// with the truth noted during it.
    pub fn write(
        &self,
        sc: &Scenario,
        opts: &RunOptions,
        run: &TrialRun,
        truth: Option<&TruthLog>,
    ) -> Result<()> {
        if !self.any() {
            return Ok(());
        }
        let channels = channels(sc);
        self.open(&channels)?.write(sc, opts, run, None, truth)
    }

    /// Create the files asked for.
    fn open<'c>(&self, channels: &'c [StateChannel<'static, Mobipick>]) -> Result<Outputs<'c>> {
        let jsonl = self.log.as_deref().map(JsonlFile::create).transpose()?;
        let mcap = match &self.mcap {
            Some(path) => {
                let file = File::create(path)
                    .map_err(|cause| LogError::File { path: path.clone(), cause })?;
                let raw = mobipick_foxglove::raw_channels();
                Some((path.clone(), McapWriter::with_raw(BufWriter::new(file), channels, raw)?))
            }
            None => None,
        };
        Ok(Outputs { jsonl, mcap })
    }
}

/// The open log files of a run.
struct Outputs<'c> {
    jsonl: Option<JsonlFile>,
    mcap: Option<(PathBuf, McapWriter<'c, 'static, Mobipick, BufWriter<File>>)>,
}

impl Outputs<'_> {
    /// Write the logs line by line, rollouts from the report or the spill.
    fn write(
        mut self,
        sc: &Scenario,
        opts: &RunOptions,
        run: &TrialRun,
        spill: Option<&mut Spill>,
        truth: Option<&TruthLog>,
    ) -> Result<()> {
        let header = RunHeader {
            trial: sc.trial.clone(),
            name: sc.name.clone(),
            seed: run.result.seed,
            domain: "mobipick".into(),
            settings: json!({ "options": opts, "planner": sc.planner }),
        };
        // Whether a failure was the MCAP writer's, so that the message names its file.
        let mut writing_mcap = false;
        let mut feed = LineFeed::new(sc, truth);
        let mut scratch = Vec::new();
        // The scene's own errors (a payload that is not Mobipick's) stop the
        // stream with the first, kept here: the stream's error type is the log's.
        let mut scene_error = None;
        let streamed = runlog::for_each_line(&header, &run.report, spill, &mut |line| {
            if let Some(f) = &mut self.jsonl {
                f.write(&line)?;
            }
            if let Some((_, m)) = &mut self.mcap {
                writing_mcap = true;
                match mobipick_foxglove::write_line(m, &mut feed, &line, &mut scratch) {
                    Ok(()) => {}
                    Err(mobipick_foxglove::ViewError::Log(e)) => return Err(e),
                    Err(e) => {
                        scene_error = Some(e);
                        return Err(LogError::Report("the Foxglove scene".into()));
                    }
                }
                writing_mcap = false;
            }
            Ok(())
        });
        if let Some(e) = scene_error {
            let path = self.mcap.as_ref().map(|(p, _)| p.display().to_string());
            return Err(
                anyhow::Error::new(e).context(format!("writing {}", path.unwrap_or_default()))
            );
        }
        let mcap_path = self.mcap.as_ref().map(|(p, _)| p.display().to_string());
        let mcap_context = || format!("writing {}", mcap_path.as_deref().unwrap_or_default());
        match streamed {
            Err(e) if writing_mcap => return Err(anyhow::Error::new(e).context(mcap_context())),
            other => other.context("logging the run")?,
        }
        if let Some(f) = self.jsonl {
            f.finish()?;
        }
        if let Some((_, m)) = self.mcap {
            m.finish().with_context(mcap_context)?;
        }
        Ok(())
    }
}

/// Note the simulator's truth after an actor step.
pub fn note_truth(log: &mut TruthLog, actor: &SimActor<'_>) {
    log.note(actor.platform().now().0, Truth::of(&actor.platform().world));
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
