//! MCAP export of a log, for viewers such as Foxglove: every line of the
//! JSON-lines log becomes one JSON message on a built-in channel, and every
//! state snapshot feeds the caller's extra channels.

use crate::collect::PRODUCER;
use crate::event::{Event, LogLine};
use crate::LogError;
use mcap::records::{MessageHeader, Metadata};
use opmodel::Domain;
use serde::Deserialize;
use serde_json::{json, Value};
use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufWriter, Seek, Write};
use std::path::Path;

/// `run`, `problem` and `run_ended` lines.
pub const TOPIC_RUN: &str = "/run";
/// `root_submitted`, `event` and `root_ended` lines.
pub const TOPIC_ROOTS: &str = "/roots";
/// `decision` lines.
pub const TOPIC_DECISIONS: &str = "/decisions";
/// `rollout` lines.
pub const TOPIC_ROLLOUTS: &str = "/rollouts";
/// `command_dispatched` and `command_ended` lines.
pub const TOPIC_COMMANDS: &str = "/commands";
/// `observation` lines (the state after each command).
pub const TOPIC_STATE: &str = "/state";
/// The built-in topics, in the order their channels are added.
pub const BUILTIN_TOPICS: [&str; 6] =
    [TOPIC_RUN, TOPIC_ROOTS, TOPIC_DECISIONS, TOPIC_ROLLOUTS, TOPIC_COMMANDS, TOPIC_STATE];

/// The built-in channel a line goes to.
pub fn topic(event: &Event) -> &'static str {
    match event {
        Event::Run { .. } | Event::Problem { .. } | Event::RunEnded { .. } => TOPIC_RUN,
        Event::RootSubmitted { .. } | Event::EventRoot { .. } | Event::RootEnded { .. } => {
            TOPIC_ROOTS
        }
        Event::Decision { .. } => TOPIC_DECISIONS,
        Event::Rollout { .. } => TOPIC_ROLLOUTS,
        Event::CommandDispatched { .. }
        | Event::CommandEnded { .. }
        | Event::EstimatesUpdated { .. } => TOPIC_COMMANDS,
        Event::Observation { .. } => TOPIC_STATE,
    }
}

type Extract<'a, D> = Box<dyn Fn(&<D as Domain>::State) -> Option<Value> + 'a>;

/// A channel fed from the states of a run (each root's start state and the
/// state after each command): the domain-specific part of an export, such
/// as a robot's pose. The closure returns `None` for a state that has
/// nothing to show; no message is written then.
pub struct StateChannel<'a, D: Domain> {
    topic: String,
    schema_name: String,
    schema: Value,
    extract: Extract<'a, D>,
}

impl<'a, D: Domain> StateChannel<'a, D> {
    /// A channel on `topic` whose messages `extract` makes from a state,
    /// described by the JSON Schema `schema` named `schema_name`.
    pub fn new(
        topic: impl Into<String>,
        schema_name: impl Into<String>,
        schema: Value,
        extract: impl Fn(&D::State) -> Option<Value> + 'a,
    ) -> Self {
        StateChannel {
            topic: topic.into(),
            schema_name: schema_name.into(),
            schema,
            extract: Box::new(extract),
        }
    }

    /// Its topic.
    pub fn topic(&self) -> &str {
        &self.topic
    }

    /// Its message for a state, if any.
    pub fn extract(&self, state: &D::State) -> Option<Value> {
        (self.extract)(state)
    }
}

/// A channel whose messages the caller encodes itself (any schema and
/// message encoding, such as a viewer's protobuf schemas), written with
/// [`McapWriter::write_raw`] between the log's lines.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RawChannel {
    /// Its topic.
    pub topic: String,
    /// The schema's name (`foxglove.SceneUpdate`).
    pub schema_name: String,
    /// The schema's encoding (`protobuf`, `jsonschema`).
    pub schema_encoding: String,
    /// The schema itself, as that encoding has it.
    pub schema: Vec<u8>,
    /// The messages' encoding (`protobuf`, `json`).
    pub message_encoding: String,
}

/// What an export wrote: messages per topic (every channel listed).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct McapSummary {
    /// Topic to message count.
    pub messages: BTreeMap<String, u64>,
}

/// Simulated seconds as MCAP log time (nanoseconds; times before zero or
/// not finite are written as 0).
pub fn log_time(t: f64) -> u64 {
    if t.is_finite() && t > 0.0 {
        (t * 1e9).round() as u64
    } else {
        0
    }
}

/// The MCAP writer's error; an I/O error is given as itself ("No space
/// left on device"), not as the writer's wrapper, whose message hides it.
fn mcap_err(e: mcap::McapError) -> LogError {
    match e {
        mcap::McapError::Io(cause) => LogError::Mcap(Box::new(cause)),
        e => LogError::Mcap(Box::new(e)),
    }
}

/// A chunk is closed (written whole, with its length) after this many
/// messages, so that a file cut short keeps all but the open chunk.
pub const CHUNK_MESSAGES: u32 = 1000;
/// ... or after this much wall-clock time.
pub const CHUNK_WALL: std::time::Duration = std::time::Duration::from_secs(1);

/// Writes a log as an MCAP file one line at a time: uncompressed chunks,
/// JSON messages on channels with `jsonschema` schemas, log time =
/// simulated time. The header's fields also go into a metadata record
/// named `run`. Only the current chunk is held in memory: it is written
/// whole, its length known, when it is closed (every [`CHUNK_MESSAGES`]
/// messages or [`CHUNK_WALL`], whichever comes first), so a file cut short
/// (a killed run, a full disk) is readable up to its last closed chunk;
/// the output is flushed then too.
pub struct McapWriter<'c, 'a, D: Domain, W: Write + Seek> {
    w: mcap::Writer<W>,
    extra: &'c [StateChannel<'a, D>],
    raw: Vec<RawChannel>,
    /// (topic, channel id, last sequence number); empty until the first line.
    channels: Vec<(String, u16, u32)>,
    buf: Vec<u8>,
    /// Messages in the open chunk, and when it was opened.
    in_chunk: u32,
    opened: std::time::Instant,
}

impl<'c, 'a, D: Domain, W: Write + Seek> McapWriter<'c, 'a, D, W> {
    /// A writer to `out`, with the built-in channels and `extra`.
    pub fn new(out: W, extra: &'c [StateChannel<'a, D>]) -> Result<Self, LogError> {
        McapWriter::with_raw(out, extra, Vec::new())
    }

    /// A writer with the built-in channels, `extra`, and `raw` channels
    /// (numbered in order for [`McapWriter::write_raw`]).
    pub fn with_raw(
        out: W,
        extra: &'c [StateChannel<'a, D>],
        raw: Vec<RawChannel>,
    ) -> Result<Self, LogError> {
        let topics: Vec<&str> = extra
            .iter()
            .map(|c| c.topic.as_str())
            .chain(raw.iter().map(|c| c.topic.as_str()))
            .collect();
        for (k, topic) in topics.iter().enumerate() {
            let taken = BUILTIN_TOPICS.contains(topic) || topics[..k].contains(topic);
            if taken || topic.is_empty() {
                let what = if taken { "the topic is taken" } else { "the topic is empty" };
                return Err(LogError::Channel { topic: topic.to_string(), what: what.into() });
            }
        }
        let options = mcap::WriteOptions::new()
            .compression(None)
            .profile("")
            // Chunks are buffered and written whole: no header with an
            // unknown length (2^64-1) is left in a file cut short.
            .disable_seeking(true)
            .library(format!("{PRODUCER} ({})", mcap::LIBRARY_IDENTIFIER));
        let w = options.create(out).map_err(mcap_err)?;
        Ok(McapWriter {
            w,
            extra,
            raw,
            channels: Vec::new(),
            buf: Vec::with_capacity(512),
            in_chunk: 0,
            opened: std::time::Instant::now(),
        })
    }

    /// The metadata (from the header, if the log opens with one) and the
    /// channels, before the first message.
    fn start(&mut self, first: Option<&LogLine>) -> Result<(), LogError> {
        if let Some(Event::Run { schema_version, producer, header }) = first.map(|l| &l.event) {
            let mut m = BTreeMap::new();
            m.insert("schema_version".to_string(), schema_version.to_string());
            m.insert("producer".to_string(), producer.clone());
            m.insert("trial".to_string(), header.trial.clone());
            m.insert("name".to_string(), header.name.clone());
            m.insert("seed".to_string(), header.seed.to_string());
            m.insert("domain".to_string(), header.domain.clone());
            m.insert("settings".to_string(), header.settings.to_string());
            self.w
                .write_metadata(&Metadata { name: "run".into(), metadata: m })
                .map_err(mcap_err)?;
        }
        for topic in BUILTIN_TOPICS {
            let schema = builtin_schema(topic);
            let id =
                add(&mut self.w, topic, &format!("runlog{}", topic.replace('/', ".")), &schema)?;
            self.channels.push((topic.to_string(), id, 0u32));
        }
        for c in self.extra {
            let id = add(&mut self.w, &c.topic, &c.schema_name, &c.schema)?;
            self.channels.push((c.topic.clone(), id, 0u32));
        }
        for c in &self.raw {
            let schema_id = self
                .w
                .add_schema(&c.schema_name, &c.schema_encoding, &c.schema)
                .map_err(mcap_err)?;
            let id = self
                .w
                .add_channel(schema_id, &c.topic, &c.message_encoding, &BTreeMap::new())
                .map_err(mcap_err)?;
            self.channels.push((c.topic.clone(), id, 0u32));
        }
        Ok(())
    }

    /// Write one message, already encoded, on raw channel `k` (in the order
    /// given to [`McapWriter::with_raw`]) at simulated time `t`. Messages
    /// go in the order written: write them in time order with the lines.
    pub fn write_raw(&mut self, k: usize, t: f64, data: &[u8]) -> Result<(), LogError> {
        if k >= self.raw.len() {
            let what = format!("no raw channel {k} (there are {})", self.raw.len());
            return Err(LogError::Channel { topic: String::new(), what });
        }
        if self.channels.is_empty() {
            self.start(None)?;
        }
        let k = BUILTIN_TOPICS.len() + self.extra.len() + k;
        self.buf.clear();
        self.buf.extend_from_slice(data);
        self.send(k, t)
    }

    fn send(&mut self, k: usize, t: f64) -> Result<(), LogError> {
        let (_, channel_id, seq) = &mut self.channels[k];
        *seq += 1;
        let time = log_time(t);
        let header = MessageHeader {
            channel_id: *channel_id,
            sequence: *seq,
            log_time: time,
            publish_time: time,
        };
        self.w.write_to_known_channel(&header, &self.buf).map_err(mcap_err)?;
        if self.in_chunk == 0 {
            self.opened = std::time::Instant::now();
        }
        self.in_chunk += 1;
        if self.in_chunk >= CHUNK_MESSAGES || self.opened.elapsed() >= CHUNK_WALL {
            self.flush()?;
        }
        Ok(())
    }

    /// Close the open chunk if it is older than [`CHUNK_WALL`] (for a
    /// writer fed in bursts: call it between them).
    pub fn flush_due(&mut self) -> Result<(), LogError> {
        if self.in_chunk > 0 && self.opened.elapsed() >= CHUNK_WALL {
            self.flush()?;
        }
        Ok(())
    }

    /// Close the open chunk (if any) and flush the output: everything
    /// written so far is readable from the file.
    pub fn flush(&mut self) -> Result<(), LogError> {
        self.in_chunk = 0;
        self.w.flush().map_err(mcap_err)
    }

    /// Write one line (lines in log order), and the extra channels' messages
    /// from the state it carries.
    pub fn write(&mut self, l: &LogLine) -> Result<(), LogError> {
        if self.channels.is_empty() {
            self.start(Some(l))?;
        }
        let k = BUILTIN_TOPICS.iter().position(|&t| t == topic(&l.event)).unwrap_or(0);
        self.buf.clear();
        serde_json::to_writer(&mut self.buf, l)
            .map_err(|cause| LogError::Encode { what: format!("log line {}", l.seq), cause })?;
        self.send(k, l.t)?;
        let Some(state) = l.event.state().filter(|_| !self.extra.is_empty()) else {
            return Ok(());
        };
        let state =
            D::State::deserialize(state).map_err(|cause| LogError::State { seq: l.seq, cause })?;
        for (j, c) in self.extra.iter().enumerate() {
            if let Some(v) = c.extract(&state) {
                self.buf.clear();
                serde_json::to_writer(&mut self.buf, &v).map_err(|cause| LogError::Encode {
                    what: format!("the {} message of log line {}", c.topic, l.seq),
                    cause,
                })?;
                self.send(BUILTIN_TOPICS.len() + j, l.t)?;
            }
        }
        Ok(())
    }

    /// Finish the file (summary, indexes) and return the message counts.
    pub fn finish(mut self) -> Result<McapSummary, LogError> {
        if self.channels.is_empty() {
            self.start(None)?; // an empty log still gets its channels
        }
        self.w.finish().map_err(mcap_err)?;
        let mut out = self.w.into_inner();
        out.flush().map_err(LogError::Write)?;
        Ok(McapSummary {
            messages: self
                .channels
                .into_iter()
                .map(|(topic, _, n)| (topic, u64::from(n)))
                .collect(),
        })
    }
}

/// Write `lines` (a log, in order) as an MCAP file to `out` (see
/// [`McapWriter`]). Returns the message counts.
pub fn write_mcap<D: Domain, W: Write + Seek>(
    out: W,
    lines: &[LogLine],
    extra: &[StateChannel<'_, D>],
) -> Result<McapSummary, LogError> {
    let mut w = McapWriter::new(out, extra)?;
    lines.iter().try_for_each(|l| w.write(l))?;
    w.finish()
}

/// Write `lines` as an MCAP file at `path` (see [`write_mcap`]).
pub fn save_mcap<D: Domain>(
    path: &Path,
    lines: &[LogLine],
    extra: &[StateChannel<'_, D>],
) -> Result<McapSummary, LogError> {
    let file = |cause| LogError::File { path: path.to_path_buf(), cause };
    let f = File::create(path).map_err(file)?;
    write_mcap(BufWriter::new(f), lines, extra).map_err(|e| match e {
        LogError::Write(cause) => file(cause),
        e => e,
    })
}

fn add<W: Write + Seek>(
    w: &mut mcap::Writer<W>,
    topic: &str,
    schema_name: &str,
    schema: &Value,
) -> Result<u16, LogError> {
    let data = serde_json::to_vec(schema)
        .map_err(|cause| LogError::Encode { what: format!("the schema of {topic}"), cause })?;
    let schema_id = w.add_schema(schema_name, "jsonschema", &data).map_err(mcap_err)?;
    w.add_channel(schema_id, topic, "json", &BTreeMap::new()).map_err(mcap_err)
}

/// A number as the log writes it: a JSON number, or "NaN", "inf", "-inf".
fn number() -> Value {
    json!({"type": ["number", "string"]})
}

/// The JSON Schema of a built-in channel's messages (log lines).
pub fn builtin_schema(topic: &str) -> Value {
    let (title, types, props): (&str, &[&str], Value) = match topic {
        TOPIC_RUN => (
            "Run header, problems and trailer",
            &["run", "problem", "run_ended"],
            json!({
                "schema_version": {"type": "integer"},
                "producer": {"type": "string"},
                "header": {"type": "object", "properties": {
                    "trial": {"type": "string"}, "name": {"type": "string"},
                    "seed": {"type": "integer"}, "domain": {"type": "string"},
                    "settings": {}}},
                "problem": {"type": "object", "properties": {"kind": {"type": "string"}}},
                "roots": {"type": "integer"}, "commands": {"type": "integer"},
                "decisions": {"type": "integer"}, "rollouts": {"type": "integer"},
                "problems": {"type": "integer"},
                "utility": number(), "finished_at": number()
            }),
        ),
        TOPIC_ROOTS => (
            "Root tasks and events: start and end",
            &["root_submitted", "event", "root_ended"],
            json!({
                "root": {"type": "integer"}, "task": {}, "label": {"type": "string"},
                "state": {}, "event": {"type": "boolean"}, "ok": {"type": "boolean"},
                "failure": {"type": ["object", "null"]},
                "utility": number(), "reward": number()
            }),
        ),
        TOPIC_DECISIONS => (
            "Decisions between method instances",
            &["decision"],
            json!({
                "decision": {"type": "integer"}, "root": {"type": "integer"}, "task": {},
                "label": {"type": "string"},
                "candidates": {"type": "array", "items": {"type": "object", "properties": {
                    "instance": {"type": "string"}, "q": number(),
                    "visits": {"type": "integer"}}}},
                "chosen": {"type": "integer"},
                "by": {"enum": ["planner", "fallback", "tie", "first", "random"]},
                "planning_s": number(), "rollouts": {"type": "integer"},
                "recorded": {"type": "integer"}
            }),
        ),
        TOPIC_ROLLOUTS => (
            "Planner rollouts, at their decision's time",
            &["rollout"],
            json!({
                "decision": {"type": "integer"}, "index": {"type": "integer"},
                "worker": {"type": "integer"}, "choice": {"type": "integer"},
                "signature": {"type": "string"}, "utility": number(),
                "end": {"enum": ["success", "failure", "depth_cut", "time_limit", "step_budget"]}
            }),
        ),
        TOPIC_COMMANDS => (
            "Commands: dispatch and end (and the estimates an end moved)",
            &["command_dispatched", "command_ended", "estimates_updated"],
            json!({
                "id": {"type": "integer"}, "root": {"type": "integer"}, "command": {},
                "label": {"type": "string"}, "ok": {"type": "boolean"},
                "timed_out": {"type": "boolean"}, "dispatched": number(),
                "values": {"type": "array"}
            }),
        ),
        _ => (
            "The actor's state after each command",
            &["observation"],
            json!({
                "root": {"type": "integer"}, "id": {"type": ["integer", "null"]},
                "index": {"type": "integer"}, "ok": {"type": "boolean"},
                "reward": number(), "state": {}
            }),
        ),
    };
    let mut properties = json!({
        "seq": {"type": "integer"},
        "t": number(),
        "type": {"enum": types},
    });
    if let (Some(all), Value::Object(more)) = (properties.as_object_mut(), props) {
        all.extend(more);
    }
    json!({
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": title,
        "description": "A line of a runlog JSON-lines log; see SCHEMA.md of the runlog crate",
        "type": "object",
        "properties": properties,
        "required": ["seq", "t", "type"],
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::toy::{self, Toy, ToyState};
    use std::io::Cursor;

    fn lines() -> Vec<LogLine> {
        crate::events(&toy::header(), &toy::report()).unwrap()
    }

    fn held() -> StateChannel<'static, Toy> {
        StateChannel::new(
            "/held",
            "toy.Held",
            json!({"type": "object", "properties": {"held": {"type": "integer"}}}),
            |s: &ToyState| (s.held > 0).then(|| json!({"held": s.held})),
        )
    }

    fn export(extra: &[StateChannel<'_, Toy>]) -> (Vec<u8>, McapSummary) {
        let mut out = Cursor::new(Vec::new());
        let summary = write_mcap(&mut out, &lines(), extra).unwrap();
        (out.into_inner(), summary)
    }

    #[test]
    fn every_line_is_one_message_and_reads_back() {
        let (bytes, summary) = export(&[held()]);
        let mut seen: Vec<LogLine> = Vec::new();
        let mut held_times = Vec::new();
        let mut last_seq: BTreeMap<String, u32> = BTreeMap::new();
        for m in mcap::MessageStream::new(&bytes).unwrap() {
            let m = m.unwrap();
            assert_eq!(m.channel.message_encoding, "json");
            let schema = m.channel.schema.as_ref().unwrap();
            assert_eq!(schema.encoding, "jsonschema");
            serde_json::from_slice::<Value>(&schema.data).unwrap();
            let prev = last_seq.insert(m.channel.topic.clone(), m.sequence).unwrap_or(0);
            assert_eq!(m.sequence, prev + 1);
            if m.channel.topic == "/held" {
                held_times.push(m.log_time);
                continue;
            }
            let l: LogLine = serde_json::from_slice(&m.data).unwrap();
            assert_eq!(m.channel.topic, topic(&l.event));
            assert_eq!(m.log_time, log_time(l.t));
            seen.push(l);
        }
        assert_eq!(seen, lines());
        // States with held > 0: root 1's start and the three after commands.
        assert_eq!(held_times, [1_000_000_000, 2_000_000_000, 2_000_000_000, 3_000_000_000]);
        let n = |t: &str| summary.messages[t];
        assert_eq!(
            (n(TOPIC_RUN), n(TOPIC_ROOTS), n(TOPIC_DECISIONS), n(TOPIC_ROLLOUTS)),
            (3, 4, 2, 2)
        );
        assert_eq!((n(TOPIC_COMMANDS), n(TOPIC_STATE), n("/held")), (6, 3, 4));
        let s = mcap::Summary::read(&bytes).unwrap().unwrap();
        let stats = s.stats.unwrap();
        assert_eq!(stats.message_count, summary.messages.values().sum::<u64>());
        assert_eq!(stats.channel_count, 7);
    }

    #[test]
    fn the_header_is_metadata() {
        let (bytes, _) = export(&[]);
        let s = mcap::Summary::read(&bytes).unwrap().unwrap();
        assert_eq!(s.metadata_indexes.len(), 1);
        let m = mcap::read::metadata(&bytes, &s.metadata_indexes[0]).unwrap();
        assert_eq!(m.name, "run");
        assert_eq!(m.metadata["trial"], "toy");
        assert_eq!(m.metadata["seed"], "7");
        assert_eq!(m.metadata["schema_version"], crate::SCHEMA_VERSION.to_string());
    }

    #[test]
    fn bad_channels_and_states_are_errors() {
        let mut out = Cursor::new(Vec::new());
        let clash = StateChannel::<Toy>::new(TOPIC_DECISIONS, "x", json!({}), |_: &ToyState| None);
        let e = write_mcap(&mut out, &lines(), &[clash]).unwrap_err();
        assert!(matches!(e, LogError::Channel { .. }), "{e}");
        let e = write_mcap(&mut out, &lines(), &[held(), held()]).unwrap_err();
        assert!(e.to_string().contains("/held"), "{e}");
        let mut bad = lines();
        if let Event::Observation { state, .. } = &mut bad[10].event {
            *state = json!({"held": "lots"});
        }
        let e = write_mcap(&mut out, &bad, &[held()]).unwrap_err();
        assert!(matches!(e, LogError::State { seq: 10, .. }), "{e}");
        // Without extra channels states are not decoded.
        write_mcap::<Toy, _>(&mut out, &bad, &[]).unwrap();
    }

    #[test]
    fn log_times_are_nanoseconds() {
        assert_eq!(log_time(1.5), 1_500_000_000);
        assert_eq!(log_time(0.0), 0);
        assert_eq!(log_time(-1.0), 0);
        assert_eq!(log_time(f64::NAN), 0);
        assert_eq!(log_time(f64::INFINITY), 0);
        assert_eq!(log_time(1e30), u64::MAX);
    }

    #[test]
    fn builtin_schemas_list_their_types() {
        for t in BUILTIN_TOPICS {
            let s = builtin_schema(t);
            let types = s["properties"]["type"]["enum"].as_array().unwrap();
            for ty in crate::EVENT_TYPES {
                let line_topic =
                    lines().iter().find(|l| l.event.kind() == ty).map(|l| topic(&l.event));
                if line_topic == Some(t) {
                    assert!(types.iter().any(|v| v == ty), "{t} lacks {ty}");
                }
            }
        }
    }
}
