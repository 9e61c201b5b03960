//! What can go wrong writing or reading a log.

use std::path::PathBuf;

/// An error of this crate.
#[derive(Debug, thiserror::Error)]
pub enum LogError {
    /// A file could not be created, opened or written.
    #[error("{}: {source}", path.display())]
    File {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// Writing to the output failed.
    #[error("writing the log: {0}")]
    Write(#[source] std::io::Error),
    /// Reading a line failed.
    #[error("line {line}: reading failed: {source}")]
    Read {
        /// The line number (1-based).
        line: usize,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// A line is not a valid log line.
    #[error("line {line}: {source}")]
    Parse {
        /// The line number (1-based).
        line: usize,
        /// What the parser said.
        #[source]
        source: serde_json::Error,
    },
    /// The log holds no line at all.
    #[error("the log is empty: it has no `run` header")]
    Empty,
    /// The first line is not the `run` header, or a second header came.
    #[error("line {line}: {what}")]
    Header {
        /// The line number (1-based).
        line: usize,
        /// What is wrong.
        what: String,
    },
    /// The log was written under another schema version.
    #[error("line {line}: schema version {found}; this reader reads version {supported}")]
    Version {
        /// The line number (1-based) of the header.
        line: usize,
        /// The log's version.
        found: u32,
        /// The version this crate reads and writes.
        supported: u32,
    },
    /// Domain data could not be turned into JSON.
    #[error("cannot encode {what} as JSON: {source}")]
    Encode {
        /// Which value.
        what: String,
        /// Why.
        #[source]
        source: serde_json::Error,
    },
    /// A state in the log is not a state of the domain asked for.
    #[error("log line {seq}: the state is not a state of this domain: {source}")]
    State {
        /// The line's `seq`.
        seq: u64,
        /// Why.
        #[source]
        source: serde_json::Error,
    },
    /// The run report contradicts itself (e.g. a command of a root that
    /// does not exist).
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
    Mcap(#[source] Box<dyn std::error::Error + Send + Sync>),
}

impl LogError {
    /// Whether the error is the input's fault (a malformed or missing log),
    /// not a failure to write or of the run.
    pub fn is_bad_input(&self) -> bool {
        matches!(
            self,
            LogError::Read { .. }
                | LogError::Parse { .. }
                | LogError::Empty
                | LogError::Header { .. }
                | LogError::Version { .. }
                | LogError::State { .. }
        )
    }
}
