//! Decisions as training examples: what the actor encodes at each planner
//! decision when asked to ([`crate::ActorSettings::record_examples`]), and
//! the rows a run's report gives once the run has ended and the utility
//! each root task earned is known.

use crate::report::{ChoiceBy, RunReport};
use opmodel::features::{encode, Encoded};
use opmodel::{Domain, FeatureError, FeatureSchema, Instance, MethodId};
use thiserror::Error;

/// One planner decision as the actor encoded it (the rest of the row is in
/// the decision log it points to).
#[derive(Clone, Debug, PartialEq)]
pub struct Example {
    /// Index into [`RunReport::decisions`].
    pub decision: usize,
    /// The root task's index.
    pub root: usize,
    /// The domain's features of the decision and its candidates, or what
    /// broke the domain's schema.
    pub features: Result<Encoded, FeatureError>,
    /// Each candidate's method.
    pub methods: Vec<MethodId>,
}

impl Example {
    /// Encode a decision with the domain's features (`None` when it has none).
    pub(crate) fn encoded<D: Domain>(
        domain: &D,
        schema: &FeatureSchema,
        at: (usize, usize),
        root: &D::Task,
        task: &D::Task,
        candidates: &[Instance<D>],
        state: &D::State,
    ) -> Option<Example> {
        let f = domain.features()?;
        Some(Example {
            decision: at.0,
            root: at.1,
            features: encode(f, schema, root, task, candidates, state),
            methods: candidates.iter().map(|c| c.method).collect(),
        })
    }
}

/// One candidate of a decision row.
#[derive(Clone, Debug, PartialEq)]
pub struct CandidateRow {
    /// Its method's id (index into the domain's methods).
    pub method: MethodId,
    /// `method(params)`, as the decision log writes it.
    pub instance: String,
    /// The domain's candidate features.
    pub features: Vec<f32>,
    /// The planner's Q.
    pub q: f64,
    /// The planner's visits.
    pub visits: u32,
}

/// One planner decision, whole: a training example.
#[derive(Clone, Debug, PartialEq)]
pub struct DecisionRow {
    /// Index into the run's decision log.
    pub decision: usize,
    /// The root task's index.
    pub root: usize,
    /// The root task, as the log writes it.
    pub root_task: String,
    /// The task decided on.
    pub task: String,
    /// The domain's context features.
    pub context: Vec<f32>,
    /// The candidates, in enumeration order.
    pub candidates: Vec<CandidateRow>,
    /// The chosen candidate's index.
    pub chosen: usize,
    /// How it was chosen (planner, tie, fallback).
    pub by: ChoiceBy,
    /// The utility its root task earned in the end.
    pub root_utility: f64,
    /// Whether its root task succeeded.
    pub root_ok: bool,
}

/// Why a run's examples cannot be rows.
#[derive(Debug, Error)]
pub enum ExampleError {
    /// The domain's features broke its schema at a decision.
    #[error("decision {decision}: {source}")]
    Features {
        /// The decision's index.
        decision: usize,
        /// What broke.
        source: FeatureError,
    },
    /// An example points past the decision log or the roots (a bug).
    #[error("example of decision {decision} (root {root}) has no such decision or root")]
    Dangling {
        /// The decision's index.
        decision: usize,
        /// The root's index.
        root: usize,
    },
}

/// The rows of a finished run's examples, in decision order.
pub fn rows<D: Domain>(report: &RunReport<D>) -> Result<Vec<DecisionRow>, ExampleError> {
    report
        .examples
        .iter()
        .map(|e| {
            let (Some(d), Some(r)) = (report.decisions.get(e.decision), report.roots.get(e.root))
            else {
                return Err(ExampleError::Dangling { decision: e.decision, root: e.root });
            };
            let enc = e
                .features
                .as_ref()
                .map_err(|s| ExampleError::Features { decision: e.decision, source: s.clone() })?;
            if enc.candidates.len() != d.candidates.len() || e.methods.len() != d.candidates.len() {
                return Err(ExampleError::Dangling { decision: e.decision, root: e.root });
            }
            let candidates = d
                .candidates
                .iter()
                .zip(&enc.candidates)
                .zip(&e.methods)
                .map(|((c, f), &m)| CandidateRow {
                    method: m,
                    instance: c.instance.clone(),
                    features: f.clone(),
                    q: c.q,
                    visits: c.visits,
                })
                .collect();
            Ok(DecisionRow {
                decision: e.decision,
                root: e.root,
                root_task: format!("{:?}", r.record.root),
                task: format!("{:?}", d.task),
                context: enc.context.clone(),
                candidates,
                chosen: d.chosen,
                by: d.by,
                root_utility: r.utility,
                root_ok: matches!(r.outcome, Some(Ok(()))),
            })
        })
        .collect()
}
