//! What can go wrong in an evaluation.

use std::path::PathBuf;

/// Why an evaluation, a share or a merge did not complete.
#[derive(Debug, thiserror::Error)]
pub enum EvalError {
    /// The plan or a shard makes no sense (no scenarios, shard 5 of 4, ...).
    #[error("{0}")]
    Plan(String),
    /// A scenario could not be made (a generator bug).
    #[error("scenario {index} (generator seed {seed}): {message}")]
    Generate {
        /// Its index in the plan.
        index: usize,
        /// The generator seed.
        seed: u64,
        /// The generator's error.
        message: String,
    },
    /// A run ended in an actor error, or its thread panicked.
    #[error("run {what}: {message}")]
    Run {
        /// Which run (scenario, seed, mode).
        what: String,
        /// What happened.
        message: String,
    },
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The error.
        #[source]
        source: std::io::Error,
    },
    /// A rows or shard file is not what was written.
    #[error("{}:{line}: {message}", path.display())]
    Parse {
        /// The file.
        path: PathBuf,
        /// Its line (1-based; 0 for the whole file).
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// The shares given do not make one evaluation.
    #[error("merge: {0}")]
    Merge(String),
    /// A document has no place for the generated tables (its markers).
    #[error("document: {0}")]
    Document(String),
}

impl EvalError {
    /// Whether the input was at fault (a flag, a file), not the run.
    pub fn is_bad_input(&self) -> bool {
        match self {
            EvalError::Plan(_)
            | EvalError::Parse { .. }
            | EvalError::Merge(_)
            | EvalError::Document(_) => true,
            EvalError::Io { source, .. } => source.kind() == std::io::ErrorKind::NotFound,
            EvalError::Generate { .. } | EvalError::Run { .. } => false,
        }
    }

    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> EvalError {
        EvalError::Io { path: path.into(), source }
    }
}
