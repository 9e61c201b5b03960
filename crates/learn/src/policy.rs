//! A trained model as the actor's policy ([`rae::Policy`]): it sees the
//! domain's feature vectors and scores each candidate.

use crate::model::{Mlp, Pass};
use crate::modelfile::{read_model_for, Kind, ModelError};
use opmodel::FeatureSchema;
use rae::{Policy, PolicyRef};
use std::path::Path;

/// A policy model loaded for a domain.
pub struct LearnedPolicy {
    model: Mlp,
    schema: FeatureSchema,
    name: String,
}

impl LearnedPolicy {
    /// `model`, trained on `schema`, named `name` in logs.
    pub fn new(model: Mlp, schema: FeatureSchema, name: String) -> LearnedPolicy {
        LearnedPolicy { model, schema, name }
    }
}

impl Policy for LearnedPolicy {
    fn schema(&self) -> &FeatureSchema {
        &self.schema
    }

    fn scores(&self, context: &[f32], candidates: &[Vec<f32>], out: &mut Vec<f32>) {
        let mut pass = Pass::default();
        self.model.forward(context, candidates, &mut pass);
        out.clear();
        out.extend_from_slice(&pass.scores);
    }

    fn name(&self) -> &str {
        &self.name
    }
}

/// Load the policy model at `path` for a domain whose features are
/// `schema`: a model of another kind, domain, schema version or set of
/// columns is refused, naming the file and the difference.
pub fn load_policy(path: &Path, schema: &FeatureSchema) -> Result<PolicyRef, ModelError> {
    let f = read_model_for(path, schema)?;
    match f.meta.kind {
        Kind::Policy => {}
    }
    let name = path.display().to_string();
    Ok(PolicyRef::new(LearnedPolicy::new(f.model, f.meta.schema, name)))
}
