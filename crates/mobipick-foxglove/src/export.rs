//! The well-known channels in a run's MCAP export: a [`LineFeed`] reads
//! the log's lines one at a time (with the truth the simulator noted, when
//! there is one) and its messages go between the lines, in time order.

use crate::feed::{Feed, Level, Message, Topic};
use crate::truth::TruthLog;
use crate::ViewError;
use mobipick::{Command, Scenario, State};
use opmodel::{Cost, Earned, Seconds, Utility};
use runlog::{Event, LogError, LogLine, McapSummary, McapWriter, RawChannel, StateChannel};
use serde::Deserialize;
use std::collections::HashMap;
use std::fs::File;
use std::io::{BufWriter, Seek, Write};
use std::path::Path;

/// The four well-known channels, for [`McapWriter::with_raw`], in
/// [`Topic::ALL`] order.
pub fn raw_channels() -> Vec<RawChannel> {
    Topic::ALL
        .iter()
        .map(|&t| {
            let (schema, encoding) = t.schema();
            RawChannel {
                topic: t.name().to_string(),
                schema_name: schema.name,
                schema_encoding: schema.encoding,
                schema: schema.data.into_owned(),
                message_encoding: encoding,
            }
        })
        .collect()
}

/// Turns a run's log lines into Foxglove messages.
pub struct LineFeed<'t> {
    feed: Feed,
    truth: Option<&'t TruthLog>,
    utility: Utility,
    /// What each root task earned so far, and its utility once it ended.
    roots: Vec<(Earned, Option<f64>)>,
    /// The commands in flight, by id (for their end's log line).
    sent: HashMap<u64, Command>,
}

fn payload<T: for<'de> Deserialize<'de>>(
    l: &LogLine,
    what: &'static str,
    v: &serde_json::Value,
) -> Result<T, ViewError> {
    T::deserialize(v).map_err(|cause| ViewError::Payload { seq: l.seq, what, cause })
}

impl<'t> LineFeed<'t> {
    /// A feed for a run of `sc`; `truth` is what the simulator noted (none
    /// for a robot the actor cannot see into).
    pub fn new(sc: &Scenario, truth: Option<&'t TruthLog>) -> LineFeed<'t> {
        LineFeed {
            feed: Feed::new(sc),
            truth,
            utility: sc.utility(),
            roots: Vec::new(),
            sent: HashMap::new(),
        }
    }

    fn root(&mut self, root: usize) -> &mut (Earned, Option<f64>) {
        if self.roots.len() <= root {
            self.roots.resize(root + 1, (Earned::default(), None));
        }
        &mut self.roots[root]
    }

    fn utility_so_far(&self) -> f64 {
        self.roots
            .iter()
            .map(|(earned, ended)| ended.unwrap_or_else(|| self.utility.value(earned, true)))
            .sum()
    }

    /// The messages of one line (lines in log order).
    pub fn line(&mut self, l: &LogLine, out: &mut Vec<Message>) -> Result<(), ViewError> {
        self.line_with(l, self.truth, out)
    }

    /// [`LineFeed::line`] with the truth noted so far (a feed made with no
    /// truth, fed while the run goes on and its truth grows).
    pub fn line_with(
        &mut self,
        l: &LogLine,
        truth: Option<&TruthLog>,
        out: &mut Vec<Message>,
    ) -> Result<(), ViewError> {
        let t = l.t;
        let truth = truth.and_then(|tl| tl.at(t));
        match &l.event {
            Event::RootSubmitted { root, label, state, .. }
            | Event::EventRoot { root, label, state, .. } => {
                self.root(*root);
                let s: State = payload(l, "state", state)?;
                self.feed.log(t, Level::Info, format!("root {root} submitted: {label}"), out);
                self.feed.state(t, s, truth, out);
                let u = self.utility_so_far();
                self.feed.utility(t, u, out);
            }
            Event::Decision { label, candidates, chosen, by, .. } => {
                let c = candidates.get(*chosen);
                let text = match c {
                    Some(c) => format!("decide {label}: {} (Q {:.2}, {by:?})", c.instance, c.q),
                    None => format!("decide {label}: nothing chosen"),
                };
                self.feed.log(t, Level::Info, text, out);
            }
            Event::CommandDispatched { id, command, .. } => {
                let cmd: Command = payload(l, "command", command)?;
                self.feed.sent(t, &cmd, truth, out);
                self.sent.insert(*id, cmd);
            }
            Event::CommandEnded { id, ok, timed_out, refused, .. } => {
                let cmd = self.sent.remove(id);
                if !ok {
                    let why = match (refused, timed_out) {
                        (Some(r), _) => format!(" (refused: {r})"),
                        (None, true) => " (timed out)".to_string(),
                        (None, false) => String::new(),
                    };
                    let what = cmd.map_or_else(|| format!("command {id}"), |c| format!("{c:?}"));
                    self.feed.log(t, Level::Warning, format!("failed: {what}{why}"), out);
                }
            }
            Event::Observation { root, reward, state, .. } => {
                let s: State = payload(l, "state", state)?;
                self.root(*root);
                self.utility.book(&mut self.roots[*root].0, Cost::ZERO, *reward, Seconds(t));
                self.feed.state(t, s, truth, out);
                let u = self.utility_so_far();
                self.feed.utility(t, u, out);
            }
            Event::RootEnded { root, ok, failure, utility, .. } => {
                self.root(*root).1 = Some(*utility);
                let (level, text) = match (ok, failure) {
                    (true, _) => (Level::Info, format!("root {root} done, utility {utility:.2}")),
                    (false, Some(f)) => (Level::Error, format!("root {root} failed: {f:?}")),
                    (false, None) => (Level::Error, format!("root {root} failed")),
                };
                self.feed.log(t, level, text, out);
                let u = self.utility_so_far();
                self.feed.utility(t, u, out);
            }
            Event::Run { .. }
            | Event::Problem { .. }
            | Event::RunEnded { .. }
            | Event::Rollout { .. }
            | Event::EstimatesUpdated { .. } => {}
        }
        Ok(())
    }
}

/// Write one line to an MCAP writer made with [`raw_channels`] (first
/// among its raw channels), then the Foxglove messages it makes.
pub fn write_line<W: Write + Seek>(
    w: &mut McapWriter<'_, '_, mobipick::Mobipick, W>,
    feed: &mut LineFeed<'_>,
    l: &LogLine,
    scratch: &mut Vec<Message>,
) -> Result<(), ViewError> {
    let truth = feed.truth;
    write_line_with(w, feed, l, truth, scratch)
}

/// [`write_line`] with the truth noted so far (see [`LineFeed::line_with`]).
pub fn write_line_with<W: Write + Seek>(
    w: &mut McapWriter<'_, '_, mobipick::Mobipick, W>,
    feed: &mut LineFeed<'_>,
    l: &LogLine,
    truth: Option<&TruthLog>,
    scratch: &mut Vec<Message>,
) -> Result<(), ViewError> {
    w.write(l)?;
    scratch.clear();
    feed.line_with(l, truth, scratch)?;
    for m in scratch.iter() {
        w.write_raw(m.topic.index(), m.t, &m.data)?;
    }
    Ok(())
}

/// Write a run's log (its lines, in order) as an MCAP file at `path`: the
/// log's own channels, `extra`, and the Foxglove channels, with the truth
/// the simulator noted (if any).
pub fn save_mcap(
    path: &Path,
    sc: &Scenario,
    lines: &[LogLine],
    extra: &[StateChannel<'_, mobipick::Mobipick>],
    truth: Option<&TruthLog>,
) -> Result<McapSummary, ViewError> {
    let file =
        File::create(path).map_err(|cause| LogError::File { path: path.to_path_buf(), cause })?;
    let mut w = McapWriter::with_raw(BufWriter::new(file), extra, raw_channels())?;
    let mut feed = LineFeed::new(sc, truth);
    let mut scratch = Vec::new();
    for l in lines {
        write_line(&mut w, &mut feed, l, &mut scratch)?;
    }
    Ok(w.finish()?)
}
