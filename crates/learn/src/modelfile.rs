//! The model file: safetensors (an 8-byte little-endian header length, a
//! JSON header naming each tensor's dtype, shape and byte range, then the
//! raw little-endian data), with what the model was trained for in the
//! header's `__metadata__` (string to string, as the format requires).
//!
//! Written here rather than by the `safetensors` crate: its writer keeps
//! `__metadata__` in a hash map, so the key order, and the file's bytes,
//! would change from run to run. The header's keys are written sorted.
//! Read here too (the format is small); the tests check that the crate
//! reads our files, so PyTorch's `safetensors.torch.load_file` does.

use crate::model::{Dims, Mlp};
use opmodel::FeatureSchema;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// `format` in every model's metadata.
pub const MODEL_FORMAT: &str = "rae-model";
/// Raised whenever a tensor or metadata key changes meaning.
pub const MODEL_FORMAT_VERSION: u32 = 1;
/// What a policy model is, in its metadata's `architecture`.
pub const ARCHITECTURE: &str = "score = 2(relu(0((x - input.mean) * input.scale))), x = context ++ candidate; softmax over a decision's candidates";

/// What a model is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Kind {
    /// Method choice: scores a decision's candidates.
    Policy,
}

/// What a model file says about itself.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelMeta {
    /// What the model is for.
    pub kind: Kind,
    /// The feature schema it was trained on.
    pub schema: FeatureSchema,
    /// Everything else: training settings, dataset files, figures (each a
    /// string; JSON where structured).
    pub extra: BTreeMap<String, String>,
}

/// A model and its metadata.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelFile {
    /// The model.
    pub model: Mlp,
    /// Its metadata.
    pub meta: ModelMeta,
}

/// What went wrong writing or reading a model file.
#[derive(Debug, Error)]
pub enum ModelError {
    /// The file cannot be written or read.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The file is not a model of this format, or is damaged.
    #[error("{}: {why}", path.display())]
    Format {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        why: String,
    },
    /// The model was made for other features than the domain's.
    #[error("{}: {why}", path.display())]
    Schema {
        /// The file.
        path: PathBuf,
        /// How the schemas differ.
        why: String,
    },
}

/// A 64-bit FNV-1a hash of the schema's domain, version and column names
/// (one per line), in hex: a quick check that two schemas are the same.
pub fn schema_hash(s: &FeatureSchema) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let text = std::iter::once(s.domain.clone())
        .chain(std::iter::once(s.version.to_string()))
        .chain(s.context.iter().cloned())
        .chain(s.candidate.iter().cloned())
        .collect::<Vec<_>>()
        .join("\n");
    for b in text.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// One tensor's entry in the header.
#[derive(Serialize, Deserialize)]
struct Entry {
    dtype: String,
    shape: Vec<usize>,
    data_offsets: [usize; 2],
}

fn tensors(m: &Mlp) -> Vec<(&'static str, Vec<usize>, &[f32])> {
    let Dims { hidden: h, .. } = m.dims;
    let n = m.dims.inputs();
    let (w1, rest) = m.theta.split_at(h * n);
    let (b1, rest) = rest.split_at(h);
    let (w2, b2) = rest.split_at(h);
    vec![
        ("0.weight", vec![h, n], w1),
        ("0.bias", vec![h], b1),
        ("2.weight", vec![1, h], w2),
        ("2.bias", vec![1], b2),
        ("input.mean", vec![n], &m.mean),
        ("input.scale", vec![n], &m.scale),
    ]
}

/// The file's bytes: header keys sorted, tensors in name order.
pub fn to_bytes(f: &ModelFile) -> Result<Vec<u8>, serde_json::Error> {
    let mut list = tensors(&f.model);
    list.sort_by_key(|t| t.0);
    let mut header = serde_json::Map::new();
    let mut meta = f.meta.extra.clone();
    let s = &f.meta.schema;
    meta.insert("format".into(), MODEL_FORMAT.into());
    meta.insert("format_version".into(), MODEL_FORMAT_VERSION.to_string());
    meta.insert("kind".into(), serde_json::to_value(f.meta.kind)?.as_str().unwrap_or("").into());
    meta.insert("architecture".into(), ARCHITECTURE.into());
    meta.insert("domain".into(), s.domain.clone());
    meta.insert("schema_version".into(), s.version.to_string());
    meta.insert("context_len".into(), s.context.len().to_string());
    meta.insert("candidate_len".into(), s.candidate.len().to_string());
    meta.insert("schema_hash".into(), schema_hash(s));
    meta.insert("features".into(), serde_json::to_string(s)?);
    meta.insert("hidden".into(), f.model.dims.hidden.to_string());
    header.insert("__metadata__".into(), serde_json::to_value(&meta)?);
    let mut data = Vec::new();
    for (name, shape, values) in &list {
        let start = data.len();
        for v in *values {
            data.extend_from_slice(&v.to_le_bytes());
        }
        let e =
            Entry { dtype: "F32".into(), shape: shape.clone(), data_offsets: [start, data.len()] };
        header.insert((*name).into(), serde_json::to_value(e)?);
    }
    // serde_json's map is sorted by key (no `preserve_order` feature).
    let mut text = serde_json::to_vec(&serde_json::Value::Object(header))?;
    // Padded with spaces to 8 bytes, as the crate does, so data is aligned.
    while text.len() % 8 != 0 {
        text.push(b' ');
    }
    let mut out = Vec::with_capacity(8 + text.len() + data.len());
    out.extend_from_slice(&(text.len() as u64).to_le_bytes());
    out.extend_from_slice(&text);
    out.extend_from_slice(&data);
    Ok(out)
}

/// Write `f` at `path` (through a temporary file, renamed when whole).
pub fn write_model(path: &Path, f: &ModelFile) -> Result<(), ModelError> {
    let bytes = to_bytes(f)
        .map_err(|e| ModelError::Format { path: path.to_path_buf(), why: e.to_string() })?;
    let tmp = path.with_extension("safetensors.partial");
    let io = |p: &Path| {
        let p = p.to_path_buf();
        move |source| ModelError::Io { path: p, source }
    };
    std::fs::write(&tmp, &bytes).map_err(io(&tmp))?;
    std::fs::rename(&tmp, path).map_err(io(path))
}

/// Read the model at `path`.
pub fn read_model(path: &Path) -> Result<ModelFile, ModelError> {
    let bytes = std::fs::read(path)
        .map_err(|source| ModelError::Io { path: path.to_path_buf(), source })?;
    from_bytes(&bytes).map_err(|why| ModelError::Format { path: path.to_path_buf(), why })
}

/// Read the model at `path` and check it was made for `schema` (the
/// domain's): another domain, schema version or set of columns is refused.
pub fn read_model_for(path: &Path, schema: &FeatureSchema) -> Result<ModelFile, ModelError> {
    let f = read_model(path)?;
    match opmodel::features::mismatch(&f.meta.schema, schema) {
        None => Ok(f),
        Some(why) => Err(ModelError::Schema {
            path: path.to_path_buf(),
            why: format!("the model was trained for other features: {why}"),
        }),
    }
}

/// A model from a file's bytes, or what is wrong with them.
pub fn from_bytes(bytes: &[u8]) -> Result<ModelFile, String> {
    let (len, rest) = bytes.split_first_chunk::<8>().ok_or("shorter than a safetensors header")?;
    let len = usize::try_from(u64::from_le_bytes(*len)).map_err(|_| "header length too large")?;
    if len > rest.len() {
        return Err(format!("header of {len} bytes, the file has {} after its length", rest.len()));
    }
    let (head, data) = rest.split_at(len);
    let mut header: BTreeMap<String, serde_json::Value> =
        serde_json::from_slice(head).map_err(|e| format!("header: {e}"))?;
    let meta: BTreeMap<String, String> = match header.remove("__metadata__") {
        Some(v) => serde_json::from_value(v).map_err(|e| format!("__metadata__: {e}"))?,
        None => return Err("no __metadata__: not a rae model".into()),
    };
    let get = |k: &str| meta.get(k).map(String::as_str).ok_or(format!("__metadata__ has no `{k}`"));
    if get("format")? != MODEL_FORMAT {
        return Err(format!("format `{}`, not {MODEL_FORMAT}", get("format")?));
    }
    let version: u32 =
        get("format_version")?.parse().map_err(|_| "format_version is not a number")?;
    if version != MODEL_FORMAT_VERSION {
        return Err(format!(
            "model format version {version}; this build reads {MODEL_FORMAT_VERSION}"
        ));
    }
    let kind_name = get("kind")?;
    let kind: Kind = serde_json::from_value(serde_json::Value::String(kind_name.into()))
        .map_err(|_| format!("kind `{kind_name}` is not a known model kind"))?;
    let schema: FeatureSchema =
        serde_json::from_str(get("features")?).map_err(|e| format!("features: {e}"))?;
    if get("schema_hash")? != schema_hash(&schema) {
        return Err(
            "schema_hash does not match the features' names: the metadata was edited or damaged"
                .into(),
        );
    }
    let hidden: usize = get("hidden")?.parse().map_err(|_| "hidden is not a number")?;
    let dims = Dims { context: schema.context.len(), candidate: schema.candidate.len(), hidden };
    let mut tensor = |name: &str, shape: &[usize]| -> Result<Vec<f32>, String> {
        let v = header.remove(name).ok_or(format!("no tensor `{name}`"))?;
        let e: Entry = serde_json::from_value(v).map_err(|e| format!("tensor `{name}`: {e}"))?;
        if e.dtype != "F32" || e.shape != shape {
            return Err(format!(
                "tensor `{name}`: {} {:?}, expected F32 {shape:?}",
                e.dtype, e.shape
            ));
        }
        let [a, b] = e.data_offsets;
        let raw = data.get(a..b).filter(|r| r.len() == 4 * shape.iter().product::<usize>());
        let raw = raw.ok_or(format!(
            "tensor `{name}`: bytes {a}..{b} out of the data or of the wrong size"
        ))?;
        Ok(raw.chunks_exact(4).map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]])).collect())
    };
    let (h, n) = (dims.hidden, dims.inputs());
    let mut theta = tensor("0.weight", &[h, n])?;
    theta.extend(tensor("0.bias", &[h])?);
    theta.extend(tensor("2.weight", &[1, h])?);
    theta.extend(tensor("2.bias", &[1])?);
    let mean = tensor("input.mean", &[n])?;
    let scale = tensor("input.scale", &[n])?;
    if let Some(extra) = header.keys().next() {
        return Err(format!("unexpected tensor `{extra}`"));
    }
    if let Some(x) = theta.iter().chain(&mean).chain(&scale).find(|x| !x.is_finite()) {
        return Err(format!("a parameter is {x}, not a finite number"));
    }
    let known = [
        "format",
        "format_version",
        "kind",
        "architecture",
        "domain",
        "schema_version",
        "context_len",
        "candidate_len",
        "schema_hash",
        "features",
        "hidden",
    ];
    let extra = meta.into_iter().filter(|(k, _)| !known.contains(&k.as_str())).collect();
    Ok(ModelFile {
        model: Mlp { dims, mean, scale, theta },
        meta: ModelMeta { kind, schema, extra },
    })
}
