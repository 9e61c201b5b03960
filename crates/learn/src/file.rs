//! One dataset file: the batch of a shard's decisions in the Arrow IPC
//! file format, with what it was made from in the schema's metadata.

use crate::columns::{batch, RunRows};
use arrow_ipc::reader::FileReader;
use arrow_ipc::writer::FileWriter;
use arrow_schema::ArrowError;
use opmodel::{FeatureError, FeatureSchema};
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// The format's name, in every file's metadata.
pub const FORMAT: &str = "rae-decisions";
/// Raised whenever a column is added, removed or changes meaning.
pub const FORMAT_VERSION: u32 = 1;
/// The schema metadata key holding [`Meta`] as JSON (one key: a file's
/// bytes then do not depend on a hash map's order).
pub const META_KEY: &str = "rae.dataset";

/// What a dataset file says about itself.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Meta {
    /// Always [`FORMAT`].
    pub format: String,
    /// The format's version ([`FORMAT_VERSION`] when written).
    pub format_version: u32,
    /// The domain's feature schema: names of the `context` and
    /// `candidate_features` columns' entries, and its version.
    pub features: FeatureSchema,
    /// How the data was made (the command's plan and settings).
    pub settings: serde_json::Value,
}

impl Meta {
    /// The metadata of a file of this format.
    pub fn new(features: FeatureSchema, settings: serde_json::Value) -> Meta {
        Meta { format: FORMAT.into(), format_version: FORMAT_VERSION, features, settings }
    }

    pub(crate) fn arrow_metadata(&self) -> Result<HashMap<String, String>, DataError> {
        let json = serde_json::to_string(self).map_err(|e| DataError::Meta(e.to_string()))?;
        Ok(HashMap::from([(META_KEY.to_string(), json)]))
    }
}

/// What went wrong making or reading a dataset.
#[derive(Debug, Error)]
pub enum DataError {
    /// A row's features break the schema.
    #[error("run {run}, decision {decision}: {source}")]
    Features {
        /// The run.
        run: u64,
        /// The decision.
        decision: usize,
        /// What broke.
        source: FeatureError,
    },
    /// A count too large for its column.
    #[error("{what} {value} does not fit the dataset's 32-bit column")]
    TooLarge {
        /// Which count.
        what: &'static str,
        /// Its value.
        value: usize,
    },
    /// The metadata cannot be written or read.
    #[error("dataset metadata: {0}")]
    Meta(String),
    /// Arrow refused a column or the file.
    #[error("arrow: {0}")]
    Arrow(#[from] ArrowError),
    /// A folder holds no dataset file.
    #[error("{}: no decisions-*.arrow dataset file (write one with `rae learn data --out DIR`)", dir.display())]
    Empty {
        /// The folder.
        dir: PathBuf,
    },
    /// A file of another domain or feature schema than the folder's first.
    #[error("{}: {why}", path.display())]
    Mixed {
        /// The file.
        path: PathBuf,
        /// How it differs.
        why: String,
    },
    /// A column is missing or not as documented.
    #[error("{}: column `{column}`: {why}", path.display())]
    Column {
        /// The file.
        path: PathBuf,
        /// The column.
        column: &'static str,
        /// What is wrong.
        why: String,
    },
    /// The file cannot be written or read.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> DataError + '_ {
    move |source| DataError::Io { path: path.to_path_buf(), source }
}

/// Write `runs` as one Arrow IPC file at `path` (through a temporary file
/// beside it, renamed when complete: a failed write leaves no half file
/// and an older file stays whole); how many rows it holds.
pub fn write_file(path: &Path, meta: &Meta, runs: &[RunRows]) -> Result<usize, DataError> {
    let batch = batch(meta, runs)?;
    let tmp = path.with_extension("arrow.partial");
    let file = std::fs::File::create(&tmp).map_err(io(&tmp))?;
    let written = (|| {
        let mut w = FileWriter::try_new(std::io::BufWriter::new(file), &batch.schema())?;
        w.write(&batch)?;
        w.finish()?;
        let mut inner = w.into_inner()?;
        std::io::Write::flush(&mut inner).map_err(ArrowError::from)
    })();
    if let Err(e) = written {
        // The partial file is of no use; a failure to remove it changes nothing.
        let _ = std::fs::remove_file(&tmp);
        return Err(e.into());
    }
    std::fs::rename(&tmp, path).map_err(io(path))?;
    Ok(batch.num_rows())
}

/// The metadata and the number of rows of a dataset file.
pub fn read_file(path: &Path) -> Result<(Meta, usize), DataError> {
    let file = std::fs::File::open(path).map_err(io(path))?;
    let reader = FileReader::try_new(std::io::BufReader::new(file), None)?;
    let json = reader.schema().metadata().get(META_KEY).cloned().ok_or_else(|| {
        DataError::Meta(format!("{}: no `{META_KEY}` metadata: not a rae dataset", path.display()))
    })?;
    let meta: Meta = serde_json::from_str(&json)
        .map_err(|e| DataError::Meta(format!("{}: {e}", path.display())))?;
    let mut rows = 0;
    for b in reader {
        rows += b?.num_rows();
    }
    Ok((meta, rows))
}
