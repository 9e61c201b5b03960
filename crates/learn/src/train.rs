//! Training a policy: runs held out by seed, inputs standardised on the
//! training share, seeded minibatch Adam on the softmax cross-entropy of
//! the planner's choice among each decision's candidates.
//!
//! Single-threaded and in a fixed order: the same data and settings give
//! the same parameters bit for bit.

use crate::dataset::{Dataset, Decision};
use crate::model::{argmax, cross_entropy, Dims, Mlp, Pass};
use opmodel::Rng;
use serde::Serialize;
use std::collections::BTreeSet;
use thiserror::Error;

/// How to train.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TrainSettings {
    /// Seed of the held-out draw, the initial weights and the batches' order.
    pub seed: u64,
    /// Passes over the training decisions.
    pub epochs: u32,
    /// Hidden units.
    pub hidden: usize,
    /// Adam's step size.
    pub learning_rate: f32,
    /// Decisions per step.
    pub batch: usize,
    /// Share of runs held out for evaluation, in [0, 1).
    pub holdout: f64,
}

impl Default for TrainSettings {
    fn default() -> Self {
        TrainSettings {
            seed: 1,
            epochs: 30,
            hidden: 64,
            learning_rate: 1e-3,
            batch: 32,
            holdout: 0.2,
        }
    }
}

/// Settings or data that cannot be trained on.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum TrainError {
    /// A setting out of its range.
    #[error("{name} = {value}: {range}")]
    Setting {
        /// The setting (as its flag).
        name: &'static str,
        /// Its value.
        value: String,
        /// The range it must be in.
        range: &'static str,
    },
    /// No decision left to train on.
    #[error("no decision to train on: {0}")]
    NoData(String),
}

/// How a model does on a set of decisions.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Metrics {
    /// Decisions.
    pub decisions: usize,
    /// Distinct runs they came from.
    pub runs: usize,
    /// Share where the top-scored candidate is the planner's choice.
    pub accuracy: f64,
    /// Mean cross-entropy of the planner's choice.
    pub loss: f64,
    /// Share where the planner chose the first candidate (what `first` gets right).
    pub first_rate: f64,
}

/// A trained model and how it did.
#[derive(Clone, Debug, PartialEq)]
pub struct Trained {
    /// The model.
    pub model: Mlp,
    /// On the decisions it was trained on.
    pub train: Metrics,
    /// On the held-out runs' decisions (none held out: `None`).
    pub heldout: Option<Metrics>,
}

impl TrainSettings {
    fn check(&self) -> Result<(), TrainError> {
        let bad = |name, value: String, range| Err(TrainError::Setting { name, value, range });
        if self.epochs == 0 || self.epochs > 100_000 {
            return bad("--epochs", self.epochs.to_string(), "must be in [1, 100000]");
        }
        if self.hidden == 0 || self.hidden > 4096 {
            return bad("--hidden", self.hidden.to_string(), "must be in [1, 4096]");
        }
        if !(self.learning_rate.is_finite()
            && self.learning_rate > 0.0
            && self.learning_rate <= 1.0)
        {
            return bad("--learning-rate", self.learning_rate.to_string(), "must be in (0, 1]");
        }
        if self.batch == 0 || self.batch > 1_000_000 {
            return bad("--batch", self.batch.to_string(), "must be in [1, 1000000]");
        }
        if !(0.0..1.0).contains(&self.holdout) {
            return bad("--holdout", self.holdout.to_string(), "must be in [0, 1)");
        }
        Ok(())
    }
}

/// The runs held out: a seeded draw of `share` of the distinct runs
/// (at least one when the share is not 0 and there are two runs or more;
/// never all of them).
pub fn heldout_runs(decisions: &[Decision], share: f64, seed: u64) -> BTreeSet<u64> {
    let mut runs: Vec<u64> =
        decisions.iter().map(|d| d.run).collect::<BTreeSet<_>>().into_iter().collect();
    if share == 0.0 || runs.len() < 2 {
        return BTreeSet::new();
    }
    let mut rng = Rng::stream(seed, 0x401D);
    for i in (1..runs.len()).rev() {
        runs.swap(i, rng.below(i + 1));
    }
    let n = ((runs.len() as f64 * share).round() as usize).clamp(1, runs.len() - 1);
    runs.into_iter().take(n).collect()
}

/// Train a policy on `data` with `s`.
pub fn train(data: &Dataset, s: &TrainSettings) -> Result<Trained, TrainError> {
    s.check()?;
    let held = heldout_runs(&data.decisions, s.holdout, s.seed);
    // One-candidate decisions teach nothing (the planner is not asked).
    let (test, train): (Vec<&Decision>, Vec<&Decision>) = data
        .decisions
        .iter()
        .filter(|d| d.candidates.len() > 1)
        .partition(|d| held.contains(&d.run));
    if train.is_empty() {
        return Err(TrainError::NoData(format!(
            "{} decisions read, none with two candidates or more outside the held-out runs",
            data.decisions.len()
        )));
    }
    let dims = Dims {
        context: data.schema.context.len(),
        candidate: data.schema.candidate.len(),
        hidden: s.hidden,
    };
    let (mean, scale) = standardisation(&train, dims);
    let mut rng = Rng::stream(s.seed, 0x1417);
    let mut model = Mlp::init(dims, mean, scale, &mut rng);
    let mut adam = Adam::new(model.theta.len(), s.learning_rate);
    let mut order: Vec<usize> = (0..train.len()).collect();
    let (mut pass, mut ds) = (Pass::default(), Vec::new());
    let mut grad = vec![0.0f32; model.theta.len()];
    for _ in 0..s.epochs {
        for i in (1..order.len()).rev() {
            order.swap(i, rng.below(i + 1));
        }
        for chunk in order.chunks(s.batch) {
            grad.iter_mut().for_each(|g| *g = 0.0);
            for &i in chunk {
                let d = train[i];
                model.forward(&d.context, &d.candidates, &mut pass);
                cross_entropy(&pass.scores, d.chosen, &mut ds);
                model.backward(&pass, &ds, &mut grad);
            }
            let n = chunk.len() as f32;
            grad.iter_mut().for_each(|g| *g /= n);
            adam.step(&mut model.theta, &grad);
        }
    }
    let train_metrics = metrics(&model, &train);
    let heldout = (!test.is_empty()).then(|| metrics(&model, &test));
    Ok(Trained { model, train: train_metrics, heldout })
}

/// Each input's mean and 1 / standard deviation over `train` (context
/// columns over decisions, candidate columns over candidates).
fn standardisation(train: &[&Decision], dims: Dims) -> (Vec<f32>, Vec<f32>) {
    let mut sum = vec![0.0f64; dims.inputs()];
    let mut sq = vec![0.0f64; dims.inputs()];
    let mut add = |offset: usize, xs: &[f32]| {
        for (k, x) in xs.iter().enumerate() {
            sum[offset + k] += f64::from(*x);
            sq[offset + k] += f64::from(*x) * f64::from(*x);
        }
    };
    let mut n_candidates = 0usize;
    for d in train {
        add(0, &d.context);
        for c in &d.candidates {
            add(dims.context, c);
            n_candidates += 1;
        }
    }
    let count = |k: usize| if k < dims.context { train.len() } else { n_candidates } as f64;
    let mean: Vec<f64> = (0..dims.inputs()).map(|k| sum[k] / count(k)).collect();
    let scale = (0..dims.inputs())
        .map(|k| {
            let var = (sq[k] / count(k) - mean[k] * mean[k]).max(0.0);
            if var.sqrt() > 1e-6 {
                (1.0 / var.sqrt()) as f32
            } else {
                1.0
            }
        })
        .collect();
    (mean.into_iter().map(|m| m as f32).collect(), scale)
}

/// How `model` does on `set`.
pub fn metrics(model: &Mlp, set: &[&Decision]) -> Metrics {
    let (mut right, mut loss, mut first) = (0usize, 0.0f64, 0usize);
    let (mut pass, mut ds) = (Pass::default(), Vec::new());
    for d in set {
        model.forward(&d.context, &d.candidates, &mut pass);
        loss += f64::from(cross_entropy(&pass.scores, d.chosen, &mut ds));
        right += usize::from(argmax(&pass.scores) == d.chosen);
        first += usize::from(d.chosen == 0);
    }
    let n = set.len().max(1) as f64;
    Metrics {
        decisions: set.len(),
        runs: set.iter().map(|d| d.run).collect::<BTreeSet<_>>().len(),
        accuracy: right as f64 / n,
        loss: loss / n,
        first_rate: first as f64 / n,
    }
}

/// Adam (Kingma and Ba), with PyTorch's default betas and epsilon.
struct Adam {
    m: Vec<f32>,
    v: Vec<f32>,
    t: i32,
    lr: f32,
}

impl Adam {
    const B1: f32 = 0.9;
    const B2: f32 = 0.999;
    const EPS: f32 = 1e-8;

    fn new(n: usize, lr: f32) -> Adam {
        Adam { m: vec![0.0; n], v: vec![0.0; n], t: 0, lr }
    }

    fn step(&mut self, theta: &mut [f32], grad: &[f32]) {
        self.t += 1;
        let (c1, c2) = (1.0 - Self::B1.powi(self.t), 1.0 - Self::B2.powi(self.t));
        for (((p, g), m), v) in theta.iter_mut().zip(grad).zip(&mut self.m).zip(&mut self.v) {
            *m = Self::B1 * *m + (1.0 - Self::B1) * g;
            *v = Self::B2 * *v + (1.0 - Self::B2) * g * g;
            *p -= self.lr * (*m / c1) / ((*v / c2).sqrt() + Self::EPS);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn decisions(runs: u64) -> Vec<Decision> {
        (0..runs)
            .map(|run| Decision {
                run,
                context: vec![],
                candidates: vec![vec![], vec![]],
                chosen: 0,
            })
            .collect()
    }

    #[test]
    fn the_held_out_runs_are_a_seeded_share_never_all_of_them() {
        let d = decisions(10);
        let a = heldout_runs(&d, 0.3, 7);
        assert_eq!(a.len(), 3);
        assert_eq!(a, heldout_runs(&d, 0.3, 7));
        assert_ne!(a, heldout_runs(&d, 0.3, 8), "another seed, another draw");
        assert_eq!(heldout_runs(&d, 0.99, 7).len(), 9);
        assert!(heldout_runs(&d, 0.0, 7).is_empty());
        assert!(heldout_runs(&decisions(1), 0.5, 7).is_empty());
    }

    #[test]
    fn adam_walks_a_parameter_down_its_gradient() {
        let mut adam = Adam::new(1, 0.1);
        let mut theta = [1.0f32];
        for _ in 0..100 {
            let g = [2.0 * theta[0]];
            adam.step(&mut theta, &g);
        }
        assert!(theta[0].abs() < 0.1, "{}", theta[0]);
    }
}
