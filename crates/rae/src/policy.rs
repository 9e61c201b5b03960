//! A learned method choice: something that scores a decision's candidates
//! from the domain's features, so the actor can choose without planning.
//!
//! The actor sees only feature vectors, never a model's insides: any
//! scorer (a trained network, a hand-written rule) that was made for the
//! domain's feature schema can stand in for the planner.

use opmodel::FeatureSchema;
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::sync::Arc;

/// Scores a decision's candidates (higher is better) from the domain's
/// features of the decision context and of each candidate.
pub trait Policy: Send + Sync {
    /// The feature schema it was made for (domain, version, columns): the
    /// actor refuses it for a domain whose schema differs.
    fn schema(&self) -> &FeatureSchema;

    /// One score per candidate into `out` (cleared first), in their order.
    fn scores(&self, context: &[f32], candidates: &[Vec<f32>], out: &mut Vec<f32>);

    /// A short name for logs and settings (its file, say).
    fn name(&self) -> &str;
}

/// A shared policy, as the actor's [`crate::Mode::Learned`] holds it.
///
/// Serialised as its name (settings are logged); it cannot be read back:
/// a policy is loaded from its model file.
#[derive(Clone)]
pub struct PolicyRef(pub Arc<dyn Policy>);

impl PolicyRef {
    /// Share `policy`.
    pub fn new(policy: impl Policy + 'static) -> PolicyRef {
        PolicyRef(Arc::new(policy))
    }

    /// The index of the highest-scoring candidate (the first of equals),
    /// or `None` when a score is not a number or there are none.
    pub fn best(
        &self,
        context: &[f32],
        candidates: &[Vec<f32>],
        scratch: &mut Vec<f32>,
    ) -> Option<usize> {
        self.0.scores(context, candidates, scratch);
        if scratch.len() != candidates.len() || scratch.iter().any(|s| s.is_nan()) {
            return None;
        }
        let mut best = 0;
        for (k, s) in scratch.iter().enumerate() {
            if *s > scratch[best] {
                best = k;
            }
        }
        (!scratch.is_empty()).then_some(best)
    }
}

impl std::fmt::Debug for PolicyRef {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Policy({})", self.0.name())
    }
}

impl PartialEq for PolicyRef {
    /// The same policy object (two loads of one file are two policies).
    fn eq(&self, other: &PolicyRef) -> bool {
        std::ptr::addr_eq(Arc::as_ptr(&self.0), Arc::as_ptr(&other.0))
    }
}

impl Serialize for PolicyRef {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.0.name())
    }
}

impl<'de> Deserialize<'de> for PolicyRef {
    fn deserialize<De: Deserializer<'de>>(d: De) -> Result<PolicyRef, De::Error> {
        let name = String::deserialize(d)?;
        Err(serde::de::Error::custom(format!(
            "policy `{name}`: a policy is loaded from its model file, not from settings"
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Fixed(FeatureSchema, Vec<f32>);

    impl Policy for Fixed {
        fn schema(&self) -> &FeatureSchema {
            &self.0
        }
        fn scores(&self, _: &[f32], _: &[Vec<f32>], out: &mut Vec<f32>) {
            out.clear();
            out.extend_from_slice(&self.1);
        }
        fn name(&self) -> &str {
            "fixed"
        }
    }

    fn fixed(scores: Vec<f32>) -> PolicyRef {
        let schema =
            FeatureSchema { domain: "toy".into(), version: 1, context: vec![], candidate: vec![] };
        PolicyRef::new(Fixed(schema, scores))
    }

    #[test]
    fn the_best_is_the_first_highest_and_a_nan_or_wrong_count_is_none() {
        let three = vec![vec![]; 3];
        let mut s = Vec::new();
        assert_eq!(fixed(vec![0.5, 2.0, 2.0]).best(&[], &three, &mut s), Some(1));
        assert_eq!(fixed(vec![0.5, f32::NAN, 2.0]).best(&[], &three, &mut s), None);
        assert_eq!(fixed(vec![0.5]).best(&[], &three, &mut s), None);
    }

    #[test]
    fn a_policy_is_written_as_its_name_and_never_read_back() {
        let p = fixed(vec![]);
        assert_eq!(serde_json::to_string(&p).expect("a string"), "\"fixed\"");
        let e = serde_json::from_str::<PolicyRef>("\"fixed\"").expect_err("refused");
        assert!(e.to_string().contains("loaded from its model file"), "{e}");
        assert_eq!(p, p.clone());
        assert_ne!(p, fixed(vec![]));
    }
}
