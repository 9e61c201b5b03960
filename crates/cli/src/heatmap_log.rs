//! A heatmap row from a run log read as a stream: each planner call's
//! rollouts are clustered as they come, so memory grows with the clusters
//! of one call, not with the log. `rae plot heatmap` and the fuzz harness
//! both read logs through this.

use figures::heatmap::{CallSummary, ClusterBuilder, RowSummary};
use runlog::{LogError, LogLine};
use std::io::BufRead;

/// Why a log gives no heatmap row.
#[derive(Debug, thiserror::Error)]
pub enum RowError {
    /// The log itself is bad (or a line failed the caller's check).
    #[error(transparent)]
    Log(#[from] LogError),
    /// The log holds no planner call with recorded rollouts.
    #[error("the log holds no rollouts (was it written with --log from a planner run?)")]
    NoRollouts,
}

/// The row of the log `lines`, labelled by its header (`fallback` if it
/// has none); `check` sees every line (with its number) before it counts.
/// A log cut short (a run killed midway: no trailer, perhaps half a last
/// line) gives the row of what is there; cut before its first rollout,
/// the cut is the error (it names the line).
pub fn row_from_lines<R: BufRead>(
    lines: runlog::LineReader<R>,
    fallback: String,
    check: &mut dyn FnMut(usize, &LogLine) -> Result<(), LogError>,
) -> Result<RowSummary, RowError> {
    let mut label = fallback;
    let mut calls: Vec<CallSummary> = Vec::new();
    let mut current: Option<ClusterBuilder> = None;
    let mut cut = None;
    for item in lines {
        let (k, line) = match item {
            Err(e @ LogError::Truncated { .. }) => {
                cut = Some(e);
                break;
            }
            item => item?,
        };
        check(k, &line)?;
        match line.event {
            runlog::Event::Run { header, .. } => {
                label = format!("Trial {} ({})", header.trial, header.name)
            }
            runlog::Event::Decision { recorded, .. } if recorded > 0 => calls.extend(
                current.replace(ClusterBuilder::default()).map(|b| CallSummary::new(b.finish())),
            ),
            // The reader checked that rollouts follow their decision.
            runlog::Event::Rollout { worker, choice, signature, utility, end, .. } => {
                let r =
                    upom::RolloutRecord { worker, choice, signature: signature.0, utility, end };
                current.get_or_insert_with(ClusterBuilder::default).push(&r);
            }
            _ => {}
        }
    }
    calls.extend(current.map(|b| CallSummary::new(b.finish())));
    if calls.is_empty() {
        // Cut before its first rollout: say where it was cut.
        return Err(cut.map_or(RowError::NoRollouts, RowError::Log));
    }
    Ok(RowSummary::new(label, calls))
}
