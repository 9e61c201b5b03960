//! `--log FILE` and `--mcap FILE`: the run's JSON-lines log and its MCAP
//! export, with Mobipick's pose and object-estimate channels and the
//! Foxglove scene, frames, log and utility (with the simulator's truth).

use crate::clash;
use anyhow::{Context, Result};
use mobipick::{Mobipick, ObjectClass, Scenario, State};
use mobipick_foxglove::{LineFeed, Truth, TruthLog};
use rae::Platform;
use rae::RunReport;
use runlog::{JsonlFile, LogError, LogLine, McapWriter, RunHeader, StateChannel};
use serde_json::{json, Value};
use simrobot::{RunOptions, SimActor, TrialRun};
use std::fs::File;
use std::io::BufWriter;
use std::path::PathBuf;
use upom::RolloutRecord;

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

    /// Refuse (exit 2) outputs that are one of the `inputs` (scenario
    /// files) or one another, for the runs of `trials` (`None`: one run
    /// with these files as given; `Some`: each trial's tagged files).
    pub fn refuse_clashes(&self, inputs: &[PathBuf], trials: Option<&[String]>) -> Result<()> {
        let ins: Vec<clash::Role<'_>> =
            inputs.iter().map(|p| clash::Role { path: p, flag: "scenario", trial: None }).collect();
        let single = [None];
        let tags: Vec<Option<&str>> = match trials {
            Some(ts) => ts.iter().map(|t| Some(t.as_str())).collect(),
            None => single.to_vec(),
        };
        let files: Vec<(Option<&str>, LogFiles)> = tags
            .iter()
            .map(|&t| (t, t.map_or_else(|| self.clone(), |t| self.for_trial(t))))
            .collect();
        let mut outs = Vec::new();
        for (trial, f) in &files {
            if let Some(p) = &f.log {
                outs.push(clash::Role { path: p, flag: "--log", trial: *trial });
            }
            if let Some(p) = &f.mcap {
                outs.push(clash::Role { path: p, flag: "--mcap", trial: *trial });
            }
        }
        Ok(clash::check(&ins, &outs)?)
    }

    /// Run a scenario and write its logs as it goes: after every step of
    /// the actor, the lines that can no longer change (those before the
    /// simulated time now) go to the files, flushed, the MCAP's chunks
    /// closed every [`runlog::CHUNK_MESSAGES`] messages or
    /// [`runlog::CHUNK_WALL`]; the trailer once the run has ended. A run
    /// killed midway leaves both files readable up to the last flush. The
    /// rollouts go through the actor's rollout sink and are held only
    /// until their decision is written. The files are created before the
    /// run, so that a path that cannot be written fails at once; an output
    /// that fails later stops, the run and the other output go on, and the
    /// failure is the command's error at the end. Without logs asked for,
    /// a plain observed run.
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
        let mut rec = self.recorder(sc, opts, &channels)?;
        let mut sink = rec.sink();
        let mut truth = TruthLog::default();
        let mut observe = |actor: &SimActor<'_>| {
            note_truth(&mut truth, actor);
            observe(actor);
            rec.observe(
                actor.report(),
                &|root| actor.record(root),
                actor.platform().now().0,
                Some(&truth),
            );
        };
        let run = TrialRun::streamed(sc, opts, &mut observe, &mut sink)?;
        rec.finish(&run.report, Some(&truth))?;
        Ok(run)
    }

    /// The files of a run, created now (a path that cannot be written
    /// fails before the run), their `run` header line written; feed it
    /// with [`Recorder::observe`] after every actor step and the rollouts
    /// through [`Recorder::sink`].
    pub fn recorder<'c>(
        &self,
        sc: &Scenario,
        opts: &RunOptions,
        channels: &'c [StateChannel<'static, Mobipick>],
    ) -> Result<Recorder<'c>> {
        let mut out = self.open(channels)?;
        let header = header(sc, opts, opts.seed.unwrap_or(sc.seed));
        let mut feed = LineFeed::new(sc, None);
        let live = runlog::LiveLog::new(&header, &mut |l| {
            out.line(&l, &mut feed, None);
            Ok(())
        })?;
        out.flush();
        Ok(Recorder { out, live, feed, failed: None, pending: Default::default() })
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
        let mut out = self.open(&channels)?;
        let header = header(sc, opts, run.result.seed);
        let mut feed = LineFeed::new(sc, None);
        runlog::for_each_line(&header, &run.report, None, &mut |l| {
            out.line(&l, &mut feed, truth);
            Ok(())
        })
        .context("logging the run")?;
        out.finish()
    }

    /// Create the files asked for.
    fn open<'c>(&self, channels: &'c [StateChannel<'static, Mobipick>]) -> Result<Outputs<'c>> {
        let jsonl = self.log.as_deref().map(JsonlFile::create).transpose()?;
        let mcap = match &self.mcap {
            Some(path) => {
                let file = File::create(path)
                    .map_err(|cause| LogError::File { path: path.clone(), cause })?;
                let raw = mobipick_foxglove::raw_channels();
                Some(McapWriter::with_raw(BufWriter::new(file), channels, raw)?)
            }
            None => None,
        };
        Ok(Outputs {
            jsonl: jsonl.map(Ok),
            mcap: mcap.map(Ok),
            mcap_path: self.mcap.clone().unwrap_or_default(),
            scratch: Vec::new(),
        })
    }
}

/// Rollouts handed over by the actor's sink, not yet given to the log.
type Pending = std::rc::Rc<std::cell::RefCell<Vec<(usize, Vec<RolloutRecord>)>>>;

/// A run's log and MCAP written as the run goes (see [`LogFiles::run`]).
pub struct Recorder<'c> {
    out: Outputs<'c>,
    live: runlog::LiveLog,
    feed: LineFeed<'static>,
    failed: Option<LogError>,
    pending: Pending,
}

impl<'c> Recorder<'c> {
    /// The actor's rollout sink (`rae::Actor::with_rollout_sink`).
    pub fn sink(&self) -> impl FnMut(usize, Vec<RolloutRecord>) + 'static {
        let pending = self.pending.clone();
        move |k, records| pending.borrow_mut().push((k, records))
    }

    fn take_rollouts(&mut self) {
        for (k, records) in self.pending.borrow_mut().drain(..) {
            self.live.rollouts(k, records);
        }
    }

    /// After an actor step: write the lines before `now` (simulated or
    /// robot time) not written yet, and flush; `record` gives a root's
    /// record (`rae::Actor::record`), `truth` what the simulator noted.
    pub fn observe<'r>(
        &mut self,
        report: &'r RunReport<Mobipick>,
        record: &dyn Fn(usize) -> Option<&'r opmodel::Record<Mobipick>>,
        now: f64,
        truth: Option<&TruthLog>,
    ) {
        self.take_rollouts();
        if self.failed.is_some() {
            return;
        }
        let (out, feed) = (&mut self.out, &mut self.feed);
        let mut written = false;
        let wrote = self.live.advance(report, record, now, &mut |l| {
            out.line(&l, feed, truth);
            written = true;
            Ok(())
        });
        match wrote {
            Err(e) => self.failed = Some(e),
            Ok(()) if written => out.flush(),
            Ok(()) => out.flush_due(),
        }
    }

    /// After the run: the rest of the lines and the trailer; the first
    /// failure of either file (or of the log's lines) is the error.
    pub fn finish(mut self, report: &RunReport<Mobipick>, truth: Option<&TruthLog>) -> Result<()> {
        self.take_rollouts();
        if let Some(e) = self.failed {
            return Err(anyhow::Error::new(e).context("logging the run"));
        }
        let (out, feed) = (&mut self.out, &mut self.feed);
        self.live
            .finish(report, &mut |l| {
                out.line(&l, feed, truth);
                Ok(())
            })
            .context("logging the run")?;
        self.out.finish()
    }
}

/// The domain a Mobipick run's log header names.
pub const DOMAIN: &str = "mobipick";

/// The run header of a log.
fn header(sc: &Scenario, opts: &RunOptions, seed: u64) -> RunHeader {
    RunHeader {
        trial: sc.trial.clone(),
        name: sc.name.clone(),
        seed,
        domain: DOMAIN.into(),
        settings: json!({ "options": opts, "planner": sc.planner }),
    }
}

/// An output that is being written, or the error that stopped it.
type Output<T> = Option<std::result::Result<T, anyhow::Error>>;

/// The open log files of a run; each stops at its first failure (the
/// other goes on), kept for the end.
struct Outputs<'c> {
    jsonl: Output<JsonlFile>,
    mcap: Output<McapWriter<'c, 'static, Mobipick, BufWriter<File>>>,
    mcap_path: PathBuf,
    scratch: Vec<mobipick_foxglove::Message>,
}

impl Outputs<'_> {
    /// Write one line to each output still going.
    fn line(&mut self, l: &LogLine, feed: &mut LineFeed<'_>, truth: Option<&TruthLog>) {
        if let Some(Ok(f)) = &mut self.jsonl {
            if let Err(e) = f.write(l) {
                self.jsonl = Some(Err(e.into()));
            }
        }
        if let Some(Ok(m)) = &mut self.mcap {
            let wrote = mobipick_foxglove::write_line_with(m, feed, l, truth, &mut self.scratch);
            if let Err(e) = wrote {
                self.mcap = Some(Err(self.mcap_error(e.into())));
            }
        }
    }

    fn mcap_error(&self, e: anyhow::Error) -> anyhow::Error {
        e.context(format!("writing {}", self.mcap_path.display()))
    }

    /// Flush both (the MCAP: close its open chunk).
    fn flush(&mut self) {
        if let Some(Ok(f)) = &mut self.jsonl {
            if let Err(e) = f.flush() {
                self.jsonl = Some(Err(e.into()));
            }
        }
        if let Some(Ok(m)) = &mut self.mcap {
            if let Err(e) = m.flush() {
                self.mcap = Some(Err(self.mcap_error(e.into())));
            }
        }
    }

    /// Close the MCAP's chunk if it is due (see [`McapWriter::flush_due`]).
    fn flush_due(&mut self) {
        if let Some(Ok(m)) = &mut self.mcap {
            if let Err(e) = m.flush_due() {
                self.mcap = Some(Err(self.mcap_error(e.into())));
            }
        }
    }

    /// Finish both; the first failure of either is the error.
    fn finish(self) -> Result<()> {
        let jsonl = self.jsonl.map(|f| f.and_then(|f| Ok(f.finish()?)));
        let path = self.mcap_path;
        let mcap = self.mcap.map(|m| {
            m.and_then(|m| {
                m.finish().map(drop).map_err(|e| {
                    anyhow::Error::new(e).context(format!("writing {}", path.display()))
                })
            })
        });
        jsonl.transpose()?;
        mcap.transpose()?;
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
