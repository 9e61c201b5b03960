//! Reading decisions back for training: every `decisions-*.arrow` of a
//! folder, checked to share one domain and feature schema, as plain
//! vectors.

use crate::file::{DataError, Meta, META_KEY};
use arrow_array::cast::AsArray;
use arrow_array::types::{Float32Type, UInt32Type, UInt64Type};
use arrow_array::RecordBatch;
use arrow_ipc::reader::FileReader;
use opmodel::FeatureSchema;
use serde::Serialize;
use std::path::{Path, PathBuf};

/// One planner decision, as training sees it.
#[derive(Clone, Debug, PartialEq)]
pub struct Decision {
    /// The run it came from (what held-out sets are drawn by).
    pub run: u64,
    /// The context's features.
    pub context: Vec<f32>,
    /// Each candidate's features.
    pub candidates: Vec<Vec<f32>>,
    /// The index of the candidate the planner chose.
    pub chosen: usize,
}

/// One file read, as a model's metadata names it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SourceFile {
    /// The file's name (without its folder: a model does not depend on
    /// where the data lay).
    pub file: String,
    /// Its rows.
    pub rows: usize,
    /// Rows kept for training (the planner's choices; fallbacks dropped).
    pub used: usize,
}

/// The decisions of a folder of dataset files.
#[derive(Clone, Debug, PartialEq)]
pub struct Dataset {
    /// The feature schema every file shares.
    pub schema: FeatureSchema,
    /// The files, in name order.
    pub files: Vec<SourceFile>,
    /// Every kept decision, file by file in row order.
    pub decisions: Vec<Decision>,
}

/// The dataset files of `dir` (`decisions-*.arrow`), in name order.
pub fn dataset_files(dir: &Path) -> Result<Vec<PathBuf>, DataError> {
    let io = |source| DataError::Io { path: dir.to_path_buf(), source };
    let mut files = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(io)? {
        let path = entry.map_err(io)?.path();
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
        if name.starts_with("decisions-") && name.ends_with(".arrow") && path.is_file() {
            files.push(path);
        }
    }
    files.sort();
    if files.is_empty() {
        return Err(DataError::Empty { dir: dir.to_path_buf() });
    }
    Ok(files)
}

/// Read every dataset file of `dir`; a file of another domain or feature
/// schema than the first is refused, naming it. Rows the planner did not
/// choose (`by` = `fallback`: no utility found, the first was taken) are
/// dropped: they say nothing about which candidate is better.
pub fn read_dir(dir: &Path) -> Result<Dataset, DataError> {
    let mut schema: Option<(FeatureSchema, PathBuf)> = None;
    let mut files = Vec::new();
    let mut decisions = Vec::new();
    for path in dataset_files(dir)? {
        let (meta, batches) = read_batches(&path)?;
        match &schema {
            None => schema = Some((meta.features.clone(), path.clone())),
            Some((first, first_path)) => {
                if let Some(why) = opmodel::features::mismatch(&meta.features, first) {
                    return Err(DataError::Mixed {
                        path,
                        why: format!("{why} (as {} is)", first_path.display()),
                    });
                }
            }
        }
        let (mut rows, before) = (0, decisions.len());
        for b in &batches {
            rows += b.num_rows();
            decisions_of(&path, b, &meta.features, &mut decisions)?;
        }
        let file = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        files.push(SourceFile { file, rows, used: decisions.len() - before });
    }
    // `dataset_files` refuses a folder without files: the schema is set.
    let Some((schema, _)) = schema else { return Err(DataError::Empty { dir: dir.to_path_buf() }) };
    Ok(Dataset { schema, files, decisions })
}

fn read_batches(path: &Path) -> Result<(Meta, Vec<RecordBatch>), DataError> {
    let at = |e: arrow_schema::ArrowError| DataError::Column {
        path: path.to_path_buf(),
        column: "(file)",
        why: e.to_string(),
    };
    let file = std::fs::File::open(path)
        .map_err(|source| DataError::Io { path: path.to_path_buf(), source })?;
    let reader = FileReader::try_new(std::io::BufReader::new(file), None).map_err(at)?;
    let json = reader.schema().metadata().get(META_KEY).cloned().ok_or_else(|| {
        DataError::Meta(format!("{}: no `{META_KEY}` metadata: not a rae dataset", path.display()))
    })?;
    let meta: Meta = serde_json::from_str(&json)
        .map_err(|e| DataError::Meta(format!("{}: {e}", path.display())))?;
    let batches = reader.collect::<Result<Vec<_>, _>>().map_err(at)?;
    Ok((meta, batches))
}

/// Append the kept rows of `b` to `out`, every length checked.
fn decisions_of(
    path: &Path,
    b: &RecordBatch,
    schema: &FeatureSchema,
    out: &mut Vec<Decision>,
) -> Result<(), DataError> {
    let bad = |column: &'static str, why: String| DataError::Column {
        path: path.to_path_buf(),
        column,
        why,
    };
    let col =
        |name: &'static str| b.column_by_name(name).ok_or_else(|| bad(name, "missing".into()));
    let wrong = |name: &'static str| bad(name, "not of the documented type".into());
    let run = col("run")?.as_primitive_opt::<UInt64Type>().ok_or_else(|| wrong("run"))?;
    let chosen = col("chosen")?.as_primitive_opt::<UInt32Type>().ok_or_else(|| wrong("chosen"))?;
    let by = col("by")?.as_string_opt::<i32>().ok_or_else(|| wrong("by"))?;
    let context = col("context")?.as_fixed_size_list_opt().ok_or_else(|| wrong("context"))?;
    let context_values =
        context.values().as_primitive_opt::<Float32Type>().ok_or_else(|| wrong("context"))?;
    let cands = col("candidate_features")?
        .as_list_opt::<i32>()
        .ok_or_else(|| wrong("candidate_features"))?;
    let cand_rows =
        cands.values().as_fixed_size_list_opt().ok_or_else(|| wrong("candidate_features"))?;
    let cand_values = cand_rows
        .values()
        .as_primitive_opt::<Float32Type>()
        .ok_or_else(|| wrong("candidate_features"))?;
    let (nc, nk) = (schema.context.len(), schema.candidate.len());
    if context.value_length() as usize != nc || cand_rows.value_length() as usize != nk {
        return Err(bad(
            "context",
            format!(
                "{} context and {} candidate values per row, the schema names {nc} and {nk}",
                context.value_length(),
                cand_rows.value_length()
            ),
        ));
    }
    let offsets = cands.value_offsets();
    for i in 0..b.num_rows() {
        if by.value(i) == "fallback" {
            continue;
        }
        let (lo, hi) = (offsets[i] as usize, offsets[i + 1] as usize);
        let c = chosen.value(i) as usize;
        if c >= hi - lo {
            return Err(bad(
                "chosen",
                format!("row {i}: {c} is not one of its {} candidates", hi - lo),
            ));
        }
        let values = cand_values.values();
        out.push(Decision {
            run: run.value(i),
            context: slice(context_values.values(), context.value_offset(i), nc),
            candidates: (lo..hi).map(|k| slice(values, cand_rows.value_offset(k), nk)).collect(),
            chosen: c,
        });
    }
    Ok(())
}

/// `n` values from `start` (a fixed-size list's entry).
fn slice(values: &[f32], start: i32, n: usize) -> Vec<f32> {
    let start = start as usize;
    values[start..start + n].to_vec()
}
