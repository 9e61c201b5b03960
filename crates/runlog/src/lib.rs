//! # runlog: structured logs of a run
//!
//! This room is for what a finished run leaves behind for people and tools:
//! the planning logs of the paper's section V, from which its figures are
//! drawn, and files to watch a run in a viewer. From an actor's
//! [`rae::RunReport`] and a small [`RunHeader`] it makes
//!
//! * a JSON-lines log: one typed [`Event`] per line (root tasks submitted
//!   and ended, platform events, every decision with its candidates' Q and
//!   visits, every recorded planner rollout, every command's dispatch and
//!   end, the actor's state after each command), ordered by simulated time,
//!   under a versioned schema ([`SCHEMA_VERSION`], documented in `SCHEMA.md`
//!   beside this crate's manifest), with a reader that parses it back; and
//! * an MCAP export of the same lines, with JSON-schema channels, plus extra
//!   channels a caller derives from the domain's state through closures.
//!
//! Both are written and read as streams: [`for_each_line`] makes the lines
//! one at a time (a run's rollouts can wait in a [`Spill`], a temporary
//! file fed by the actor's rollout sink, instead of the report), the
//! writers ([`JsonlFile`], [`McapWriter`]) take one line at a time, and
//! [`LineReader`] reads one at a time, checking the schema's rules (line
//! order, counts, the trailer, caps on names: `SCHEMA.md`, "Rules").
//! [`LogLine::deterministic`] drops a line's wall-clock figures, so that
//! logs of the same seed compare equal.
//!
//! It must not know about any concrete domain, robot, simulator, viewer or
//! command line: it is generic over [`opmodel::Domain`] and needs only that
//! the domain's data serialise with serde. Domain-specific channels (a
//! robot's pose, object estimates) come in as [`StateChannel`] closures from
//! the caller. It does not look inside the planner or the actor either: it
//! reads their public report.
//!
//! ```
//! # fn demo<D: opmodel::Domain>(report: &rae::RunReport<D>) -> Result<(), runlog::LogError> {
//! let header = runlog::RunHeader { trial: "1.1".into(), seed: 11, ..Default::default() };
//! let lines = runlog::events(&header, report)?;
//! let mut text = Vec::new();
//! runlog::write_jsonl(&mut text, &lines)?;
//! assert_eq!(runlog::read_jsonl(&text[..])?, lines);
//! let mut mcap = std::io::Cursor::new(Vec::new());
//! runlog::write_mcap::<D, _>(&mut mcap, &lines, &[])?;
//! # Ok(()) }
//! ```

mod check;
mod collect;
mod error;
mod event;
mod export;
mod guess;
mod jsonl;
mod limits;
mod payload;
mod spill;
#[cfg(test)]
mod toy;

pub use collect::{events, for_each_line, LiveLog, PRODUCER};
pub use error::LogError;
pub use event::{Candidate, Event, LogLine, RunHeader, Signature, Wall, EVENT_TYPES};
pub use export::{
    builtin_schema, log_time, save_mcap, topic, write_mcap, McapSummary, McapWriter, RawChannel,
    StateChannel, BUILTIN_TOPICS, CHUNK_MESSAGES, CHUNK_WALL, TOPIC_COMMANDS, TOPIC_DECISIONS,
    TOPIC_ROLLOUTS, TOPIC_ROOTS, TOPIC_RUN, TOPIC_STATE,
};
pub use jsonl::{
    load_jsonl, open_jsonl, read_jsonl, save_jsonl, write_jsonl, JsonlFile, JsonlWriter, LineReader,
};
pub use limits::{LABEL_CAP, MAX_LINE_BYTES, MESSAGE_CAP, NAME_CAP};
pub use payload::check_payloads;
pub use spill::Spill;

use std::path::{Path, PathBuf};

/// The version of the log schema this crate writes. It changes when a line
/// type is added, or a line's meaning changes, or a field is removed,
/// renamed or retyped; fields may be added without a change (readers
/// ignore fields they do not know).
pub const SCHEMA_VERSION: u32 = 2;

/// The schema versions this crate reads (version 1 kept the planner's wall
/// time in the decision line; such logs are refused, see `SCHEMA.md`).
pub const ACCEPTED_VERSIONS: [u32; 1] = [SCHEMA_VERSION];

/// The file for one of several runs written under one name: the tag goes
/// before the extension (`logs/run.jsonl` and `1.1` give
/// `logs/run-1.1.jsonl`). Characters of the tag other than ASCII letters,
/// digits, `.`, `_` and `-` become `_`.
pub fn tagged_path(base: &Path, tag: &str) -> PathBuf {
    let tag: String = tag
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() || "._-".contains(c) { c } else { '_' })
        .collect();
    let stem = base.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let name = match base.extension() {
        Some(ext) => format!("{stem}-{tag}.{}", ext.to_string_lossy()),
        None => format!("{stem}-{tag}"),
    };
    base.with_file_name(name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tagged_paths() {
        let p = |base: &str, tag: &str| tagged_path(Path::new(base), tag);
        assert_eq!(p("logs/run.jsonl", "1.1"), Path::new("logs/run-1.1.jsonl"));
        assert_eq!(p("run.mcap", "3.2"), Path::new("run-3.2.mcap"));
        assert_eq!(p("run", "2.1"), Path::new("run-2.1"));
        assert_eq!(p("a/b.tar.gz", "x/y z"), Path::new("a/b.tar-x_y_z.gz"));
        assert_eq!(p("", "1.1"), Path::new("-1.1"));
    }
}
