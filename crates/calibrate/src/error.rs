//! What can go wrong calibrating.

use std::path::PathBuf;

/// An error of this crate; those about a file name it (and the line).
#[derive(Debug, thiserror::Error)]
pub enum CalibrateError {
    /// A log could not be read, or breaks the log schema (truncated, ...).
    #[cfg(feature = "logs")]
    #[error("{}: {source}", path.display())]
    Log {
        /// The log.
        path: PathBuf,
        /// Why.
        source: runlog::LogError,
    },
    /// A log is of another scenario or domain than the one calibrated.
    #[error("{}, line 1, field `header.{field}`: the log is of {field} {found:?}, not {expected:?} (the scenario calibrated)", path.display())]
    OtherRun {
        /// The log.
        path: PathBuf,
        /// `trial`, `name` or `domain`.
        field: &'static str,
        /// What the log says.
        found: String,
        /// What the scenario says.
        expected: String,
    },
    /// A payload of a log is not a value of the domain.
    #[error("{}, line {line}, field `{field}`: not a value of the domain: {message}", path.display())]
    Payload {
        /// The log.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// `command` or `state`.
        field: &'static str,
        /// What the decoder said.
        message: String,
    },
    /// The settings file could not be edited as asked.
    #[error("{}: {what}", path.display())]
    Settings {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        what: String,
    },
    /// The domain's declaration contradicts its evidence (a bug of the domain).
    #[error("the domain's estimates: {0}")]
    Declaration(String),
}

impl CalibrateError {
    /// Whether the input is at fault (a log or settings file), not the domain.
    pub fn is_bad_input(&self) -> bool {
        match self {
            #[cfg(feature = "logs")]
            CalibrateError::Log { source, .. } => source.is_bad_input(),
            CalibrateError::OtherRun { .. }
            | CalibrateError::Payload { .. }
            | CalibrateError::Settings { .. } => true,
            CalibrateError::Declaration(_) => false,
        }
    }
}
