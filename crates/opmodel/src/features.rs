//! A domain's features for learning: fixed-length numeric encodings of a
//! decision context (root task, task, believed state) and of a candidate
//! method instance, with a schema that names every column.
//!
//! A learned model is only as good as the promise that column `k` means
//! the same thing in every row: the schema's names and version are what a
//! dataset and a model carry so that a mismatch is refused, not guessed.

use crate::domain::{Domain, Instance};
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// The names of a domain's feature columns and the version of their meaning.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct FeatureSchema {
    /// The domain's name (`mobipick`, `fetch`, ...).
    pub domain: String,
    /// Raised whenever a column is added, removed or changes meaning.
    pub version: u32,
    /// The decision context's columns, in order.
    pub context: Vec<String>,
    /// A candidate's columns, in order.
    pub candidate: Vec<String>,
}

/// Which of the two encodings a feature vector is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FeaturePart {
    /// The decision context.
    Context,
    /// One candidate.
    Candidate,
}

impl std::fmt::Display for FeaturePart {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            FeaturePart::Context => "context",
            FeaturePart::Candidate => "candidate",
        })
    }
}

/// A domain's encoding broke its own schema (a bug of the domain's code).
#[derive(Clone, Debug, PartialEq, Error)]
pub enum FeatureError {
    /// The encoding has another length than the schema declares.
    #[error("{domain} {part} features: {got} values, the schema (version {version}) declares {expected}")]
    Length {
        /// The domain.
        domain: String,
        /// The schema's version.
        version: u32,
        /// Which encoding.
        part: FeaturePart,
        /// The schema's length.
        expected: usize,
        /// The encoding's.
        got: usize,
    },
    /// A value is NaN or infinite.
    #[error("{domain} {part} feature `{column}` is {value}, not a finite number")]
    NotFinite {
        /// The domain.
        domain: String,
        /// Which encoding.
        part: FeaturePart,
        /// The column's name.
        column: String,
        /// The value.
        value: f32,
    },
}

/// How a domain encodes decisions for learning (see [`Domain::features`]).
///
/// Both encodings must have exactly the schema's lengths whatever the size
/// of the problem (a lab of 4 tables or of 200): pool, count or take the
/// top k, and say which in the domain's guide. Every value must be finite.
pub trait Features<D: Domain>: Send + Sync {
    /// The columns' names and version.
    fn schema(&self) -> FeatureSchema;

    /// Append the features of a decision at `task` (inside the root task
    /// `root`) in the believed `state`.
    fn context(&self, root: &D::Task, task: &D::Task, state: &D::State, out: &mut Vec<f32>);

    /// Append the features of one candidate instance for `task` in `state`.
    fn candidate(
        &self,
        task: &D::Task,
        candidate: &Instance<D>,
        state: &D::State,
        out: &mut Vec<f32>,
    );
}

/// One decision encoded and checked against the schema.
#[derive(Clone, Debug, PartialEq)]
pub struct Encoded {
    /// The context's features.
    pub context: Vec<f32>,
    /// Each candidate's features, in the candidates' order.
    pub candidates: Vec<Vec<f32>>,
}

/// Encode a decision with `features`, checking every vector against
/// `schema` (the domain's own: pass `features.schema()`, asked once).
pub fn encode<D: Domain>(
    features: &dyn Features<D>,
    schema: &FeatureSchema,
    root: &D::Task,
    task: &D::Task,
    candidates: &[Instance<D>],
    state: &D::State,
) -> Result<Encoded, FeatureError> {
    let mut context = Vec::with_capacity(schema.context.len());
    features.context(root, task, state, &mut context);
    checked(schema, FeaturePart::Context, &context)?;
    let mut out = Vec::with_capacity(candidates.len());
    for c in candidates {
        let mut v = Vec::with_capacity(schema.candidate.len());
        features.candidate(task, c, state, &mut v);
        checked(schema, FeaturePart::Candidate, &v)?;
        out.push(v);
    }
    Ok(Encoded { context, candidates: out })
}

/// Whether `values` has the schema's length for `part` and only finite values.
pub fn checked(
    schema: &FeatureSchema,
    part: FeaturePart,
    values: &[f32],
) -> Result<(), FeatureError> {
    let names = match part {
        FeaturePart::Context => &schema.context,
        FeaturePart::Candidate => &schema.candidate,
    };
    if values.len() != names.len() {
        return Err(FeatureError::Length {
            domain: schema.domain.clone(),
            version: schema.version,
            part,
            expected: names.len(),
            got: values.len(),
        });
    }
    match values.iter().zip(names).find(|(v, _)| !v.is_finite()) {
        Some((&value, column)) => Err(FeatureError::NotFinite {
            domain: schema.domain.clone(),
            part,
            column: column.clone(),
            value,
        }),
        None => Ok(()),
    }
}

/// How `made_for` (a model's or a dataset's schema) differs from `have`
/// (the domain's), as a sentence; `None` when they are the same.
pub fn mismatch(made_for: &FeatureSchema, have: &FeatureSchema) -> Option<String> {
    if made_for == have {
        return None;
    }
    Some(if made_for.domain != have.domain {
        format!("it is for domain {}, not {}", made_for.domain, have.domain)
    } else if made_for.version != have.version {
        format!(
            "it is for {} feature schema version {}, the domain's is version {}",
            made_for.domain, made_for.version, have.version
        )
    } else {
        format!(
            "its {} feature columns ({} context, {} candidate) differ from the domain's ({} context, {} candidate) at the same version {}",
            made_for.domain,
            made_for.context.len(),
            made_for.candidate.len(),
            have.context.len(),
            have.candidate.len(),
            have.version
        )
    })
}

/// Append a one-hot encoding of `index` among `n` (all zeros when out of range).
pub fn one_hot(index: usize, n: usize, out: &mut Vec<f32>) {
    out.extend((0..n).map(|k| if k == index { 1.0 } else { 0.0 }));
}

/// A yes-or-no column: 1 or 0.
pub fn flag(b: bool) -> f32 {
    if b {
        1.0
    } else {
        0.0
    }
}

/// Append `prefix` + each name, for one-hot columns.
pub fn names(prefix: &str, labels: &[&str], out: &mut Vec<String>) {
    out.extend(labels.iter().map(|l| format!("{prefix}{l}")));
}

#[cfg(test)]
mod tests {
    use super::*;

    fn schema() -> FeatureSchema {
        FeatureSchema {
            domain: "toy".into(),
            version: 3,
            context: vec!["a".into(), "b".into()],
            candidate: vec!["c".into()],
        }
    }

    #[test]
    fn a_wrong_length_or_a_nan_is_refused_naming_the_part_and_column() {
        let s = schema();
        assert!(checked(&s, FeaturePart::Context, &[1.0, 2.0]).is_ok());
        let e = checked(&s, FeaturePart::Context, &[1.0]).expect_err("too short");
        assert_eq!(
            e.to_string(),
            "toy context features: 1 values, the schema (version 3) declares 2"
        );
        let e = checked(&s, FeaturePart::Candidate, &[f32::NAN]).expect_err("not finite");
        assert_eq!(e.to_string(), "toy candidate feature `c` is NaN, not a finite number");
    }

    #[test]
    fn a_mismatch_names_the_domain_then_the_version_then_the_columns() {
        let s = schema();
        assert_eq!(mismatch(&s, &s), None);
        let other = FeatureSchema { domain: "fetch".into(), ..schema() };
        assert_eq!(mismatch(&other, &s).as_deref(), Some("it is for domain fetch, not toy"));
        let old = FeatureSchema { version: 2, ..schema() };
        assert_eq!(
            mismatch(&old, &s).as_deref(),
            Some("it is for toy feature schema version 2, the domain's is version 3")
        );
        let short = FeatureSchema { candidate: vec![], ..schema() };
        assert!(mismatch(&short, &s).is_some_and(|m| m.contains("(2 context, 0 candidate)")));
    }

    #[test]
    fn one_hot_marks_one_column_or_none() {
        let mut v = Vec::new();
        one_hot(1, 3, &mut v);
        one_hot(5, 2, &mut v);
        assert_eq!(v, [0.0, 1.0, 0.0, 0.0, 0.0]);
    }
}
