//! A benchmark run's planner decisions as training examples, for any
//! domain that declares features (`opmodel::Domain::features`).

use crate::result::{summarise, RunResult};
use crate::SuiteError;
use opmodel::{Domain, FeatureSchema};
use rae::examples::DecisionRow;
use rae::RunReport;

/// A run recorded for a dataset: its decisions and its measures.
#[derive(Clone, Debug, PartialEq)]
pub struct Recorded {
    /// The domain's feature schema.
    pub schema: FeatureSchema,
    /// Every planner decision, in order.
    pub rows: Vec<DecisionRow>,
    /// The run's measures (the same as [`crate::Suite::run`]'s).
    pub result: RunResult,
}

/// The examples of a run made with `record_examples` on, for `domain`
/// (refused when it declares no features).
pub fn recorded<D: Domain>(
    domain: &D,
    name: crate::DomainName,
    report: &RunReport<D>,
) -> Result<Recorded, SuiteError> {
    let schema = domain.features().ok_or(SuiteError::NoFeatures(name))?.schema();
    let rows = rae::examples::rows(report).map_err(|e| SuiteError::Run(e.to_string()))?;
    Ok(Recorded { schema, rows, result: summarise(report) })
}
