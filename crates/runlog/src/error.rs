//! What can go wrong writing or reading a log.
//!
//! Every message is whole on its own line: an I/O error's cause is part of
//! the message, not a separate `source`, so that printing the error chain
//! (`{:#}`) does not say it twice.

use std::path::PathBuf;

/// An error of this crate.
#[derive(Debug, thiserror::Error)]
pub enum LogError {
    /// A log file could not be opened for reading.
    #[error("{}: {cause}", path.display())]
    Open {
        /// The file.
        path: PathBuf,
        /// Why.
        cause: std::io::Error,
    },
    /// A file could not be created or written.
    #[error("{}: {cause}", path.display())]
    File {
        /// The file.
        path: PathBuf,
        /// Why.
        cause: std::io::Error,
    },
    /// Writing to the output failed.
    #[error("writing the log: {0}")]
    Write(std::io::Error),
    /// The temporary file holding a run's rollouts failed.
    #[error("the temporary rollout file: {0}")]
    Spill(std::io::Error),
    /// Reading a line failed.
    #[error("line {line}: reading failed: {cause}")]
    Read {
        /// The line number (1-based).
        line: usize,
        /// Why.
        cause: std::io::Error,
    },
    /// A line is longer than [`crate::MAX_LINE_BYTES`]; it was not parsed.
    #[error("line {line}: longer than {limit} bytes (not parsed)")]
    TooLong {
        /// The line number (1-based).
        line: usize,
        /// The limit, bytes.
        limit: usize,
    },
    /// A line is not UTF-8 text.
    #[error("line {line}: not UTF-8 (byte {byte} of the line)")]
    NotUtf8 {
        /// The line number (1-based).
        line: usize,
        /// Offset of the first bad byte in the line (0-based).
        byte: usize,
    },
    /// A line is not a valid log line.
    #[error("line {line}, field `{field}`: {}", crate::limits::shorten(&cause.to_string()))]
    Parse {
        /// The line number (1-based).
        line: usize,
        /// The JSON path of the value at fault (`candidates[2].q`; the
        /// line's `type` when the whole line is).
        field: String,
        /// What the parser said.
        cause: serde_json::Error,
    },
    /// A line breaks a rule of the schema (see `SCHEMA.md`, "Rules").
    #[error("line {line}, field `{field}`: {what}")]
    Rule {
        /// The line number (1-based).
        line: usize,
        /// The field at fault (`seq`, `t`, `recorded`, `candidates[3].instance`, ...).
        field: String,
        /// What is wrong.
        what: String,
    },
    /// The log holds no line at all.
    #[error("the log is empty: it has no `run` header")]
    Empty,
    /// The log ends without its `run_ended` trailer: it was cut short.
    #[error("the log ends at line {line} without its `run_ended` trailer: it was cut short")]
    Truncated {
        /// The last line read (1-based).
        line: usize,
    },
    /// The first line is not the `run` header, or a second header came.
    #[error("line {line}: {what}")]
    Header {
        /// The line number (1-based).
        line: usize,
        /// What is wrong.
        what: String,
    },
    /// The log was written under a schema version this reader does not read.
    #[error(
        "line {line}: schema version {found}; this reader accepts version {}",
        crate::ACCEPTED_VERSIONS.map(|v| v.to_string()).join(", ")
    )]
    Version {
        /// The line number (1-based) of the header.
        line: usize,
        /// The log's version.
        found: u32,
    },
    /// A header field given to the writer is longer than its cap.
    #[error("the run header's `{field}` is {len} bytes long; at most {cap} are allowed")]
    HeaderName {
        /// Which field (`header.trial`, ...).
        field: &'static str,
        /// Its length, bytes.
        len: usize,
        /// The cap, bytes.
        cap: usize,
    },
    /// A line the writer made would be longer than [`crate::MAX_LINE_BYTES`].
    #[error("log line {seq} (`{kind}`) would be {len} bytes long; at most {limit} are allowed")]
    LineTooLong {
        /// The line's `seq`.
        seq: u64,
        /// Its `type`.
        kind: &'static str,
        /// Its length, bytes.
        len: usize,
        /// The limit, bytes.
        limit: usize,
    },
    /// Domain data could not be turned into JSON.
    #[error("cannot encode {what} as JSON: {cause}")]
    Encode {
        /// Which value.
        what: String,
        /// Why.
        cause: serde_json::Error,
    },
    /// A state in the log is not a state of the domain asked for.
    #[error("log line {seq}: the state is not a state of this domain: {cause}")]
    State {
        /// The line's `seq`.
        seq: u64,
        /// Why.
        cause: serde_json::Error,
    },
    /// The run report contradicts itself (e.g. a command of a root that
    /// does not exist, a time that is not a finite number of seconds).
    #[error("the run report is inconsistent: {0}")]
    Report(String),
    /// An MCAP channel cannot be added as asked.
    #[error("MCAP channel {topic}: {what}")]
    Channel {
        /// The channel's topic.
        topic: String,
        /// What is wrong.
        what: String,
    },
    /// The MCAP writer failed.
    #[error("writing MCAP: {0}")]
    Mcap(Box<dyn std::error::Error + Send + Sync>),
}

impl LogError {
    /// Whether the error is the input's fault (a malformed or missing log,
    /// a header value over its cap), not a failure to write or of the run.
    pub fn is_bad_input(&self) -> bool {
        match self {
            LogError::Open { .. }
            | LogError::Read { .. }
            | LogError::TooLong { .. }
            | LogError::NotUtf8 { .. }
            | LogError::Parse { .. }
            | LogError::Rule { .. }
            | LogError::Empty
            | LogError::Truncated { .. }
            | LogError::Header { .. }
            | LogError::Version { .. }
            | LogError::HeaderName { .. }
            | LogError::State { .. } => true,
            LogError::File { .. }
            | LogError::Write(_)
            | LogError::Spill(_)
            | LogError::LineTooLong { .. }
            | LogError::Encode { .. }
            | LogError::Report(_)
            | LogError::Channel { .. }
            | LogError::Mcap(_) => false,
        }
    }
}
