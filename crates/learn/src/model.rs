//! The policy model: a per-candidate scorer, one hidden layer of ReLU
//! units over the standardised [context ++ candidate] features; a
//! decision's candidates compete through a softmax over their scores.
//!
//! In PyTorch terms it is `nn.Sequential(nn.Linear(n, H), nn.ReLU(),
//! nn.Linear(H, 1))` applied to `(x - mean) * scale`; the model file
//! stores it under those names (see `crate::modelfile`).

use opmodel::Rng;

/// The model's sizes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Dims {
    /// Context features.
    pub context: usize,
    /// Candidate features.
    pub candidate: usize,
    /// Hidden units.
    pub hidden: usize,
}

impl Dims {
    /// Inputs of the first layer: context then candidate.
    pub fn inputs(&self) -> usize {
        self.context + self.candidate
    }

    /// Parameters: the first layer's weights and biases, the second's.
    pub fn params(&self) -> usize {
        self.hidden * self.inputs() + 2 * self.hidden + 1
    }
}

/// A scorer's parameters and its input standardisation.
#[derive(Clone, Debug, PartialEq)]
pub struct Mlp {
    /// Its sizes.
    pub dims: Dims,
    /// Subtracted from each input (the training set's mean).
    pub mean: Vec<f32>,
    /// Multiplies each centred input (1 / the training set's standard
    /// deviation; 1 for a constant column).
    pub scale: Vec<f32>,
    /// Every parameter, flat: first layer's weights (hidden x inputs, row
    /// by row), its biases, the second layer's weights, its bias.
    pub theta: Vec<f32>,
}

/// One decision's forward pass, kept for the backward pass.
#[derive(Clone, Debug, Default)]
pub struct Pass {
    /// The standardised context.
    context: Vec<f32>,
    /// Each candidate's standardised features, flat.
    candidates: Vec<f32>,
    /// Each candidate's hidden pre-activations, flat.
    pre: Vec<f32>,
    /// Each candidate's score.
    pub scores: Vec<f32>,
}

impl Mlp {
    /// A model of `dims` with uniform weights in +-1/sqrt(fan-in) (as
    /// PyTorch's `nn.Linear` draws them), zero biases.
    pub fn init(dims: Dims, mean: Vec<f32>, scale: Vec<f32>, rng: &mut Rng) -> Mlp {
        let mut theta = vec![0.0; dims.params()];
        let (n, h) = (dims.inputs(), dims.hidden);
        let a = 1.0 / (n as f64).sqrt();
        for w in &mut theta[..h * n] {
            *w = rng.uniform(-a, a) as f32;
        }
        let b = 1.0 / (h as f64).sqrt();
        for w in &mut theta[h * n + h..h * n + 2 * h] {
            *w = rng.uniform(-b, b) as f32;
        }
        Mlp { dims, mean, scale, theta }
    }

    fn split(&self) -> (&[f32], &[f32], &[f32]) {
        let (n, h) = (self.dims.inputs(), self.dims.hidden);
        let (w1, rest) = self.theta.split_at(h * n);
        let (b1, rest) = rest.split_at(h);
        (w1, b1, &rest[..h])
    }

    /// The scores of a decision's candidates into `pass.scores`. The
    /// context's share of the first layer is computed once per decision.
    pub fn forward(&self, context: &[f32], candidates: &[Vec<f32>], pass: &mut Pass) {
        let Dims { context: nc, candidate: nk, hidden: h } = self.dims;
        let n = nc + nk;
        let (w1, b1, w2) = self.split();
        let b2 = self.theta[self.theta.len() - 1];
        pass.context.clear();
        pass.context
            .extend(context.iter().zip(&self.mean).zip(&self.scale).map(|((x, m), s)| (x - m) * s));
        let shared: Vec<f32> =
            (0..h).map(|u| b1[u] + dot(&w1[u * n..u * n + nc], &pass.context)).collect();
        pass.candidates.clear();
        pass.pre.clear();
        pass.scores.clear();
        for c in candidates {
            let start = pass.candidates.len();
            pass.candidates.extend(
                c.iter()
                    .zip(&self.mean[nc..])
                    .zip(&self.scale[nc..])
                    .map(|((x, m), s)| (x - m) * s),
            );
            let k = &pass.candidates[start..];
            let mut score = b2;
            for u in 0..h {
                let pre = shared[u] + dot(&w1[u * n + nc..(u + 1) * n], k);
                pass.pre.push(pre);
                score += w2[u] * pre.max(0.0);
            }
            pass.scores.push(score);
        }
    }

    /// Add to `grad` (laid out as `theta`) the gradient of the loss whose
    /// derivative by each candidate's score is `dscores`, after `pass`.
    pub fn backward(&self, pass: &Pass, dscores: &[f32], grad: &mut [f32]) {
        let Dims { context: nc, candidate: nk, hidden: h } = self.dims;
        let n = nc + nk;
        let (_, _, w2) = self.split();
        let (gw1, rest) = grad.split_at_mut(h * n);
        let (gb1, rest) = rest.split_at_mut(h);
        let (gw2, gb2) = rest.split_at_mut(h);
        let mut dshared = vec![0.0f32; h];
        for (j, &ds) in dscores.iter().enumerate() {
            gb2[0] += ds;
            let k = &pass.candidates[j * nk..(j + 1) * nk];
            for u in 0..h {
                let pre = pass.pre[j * h + u];
                if pre <= 0.0 {
                    continue;
                }
                gw2[u] += ds * pre;
                let dpre = ds * w2[u];
                dshared[u] += dpre;
                for (g, x) in gw1[u * n + nc..(u + 1) * n].iter_mut().zip(k) {
                    *g += dpre * x;
                }
            }
        }
        for u in 0..h {
            gb1[u] += dshared[u];
            for (g, x) in gw1[u * n..u * n + nc].iter_mut().zip(&pass.context) {
                *g += dshared[u] * x;
            }
        }
    }
}

fn dot(a: &[f32], b: &[f32]) -> f32 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// The softmax cross-entropy of `scores` with `chosen` the right one,
/// and its derivative by each score into `dscores`.
pub fn cross_entropy(scores: &[f32], chosen: usize, dscores: &mut Vec<f32>) -> f32 {
    let top = scores.iter().copied().fold(f32::NEG_INFINITY, f32::max);
    dscores.clear();
    dscores.extend(scores.iter().map(|s| (s - top).exp()));
    let sum: f32 = dscores.iter().sum();
    for d in dscores.iter_mut() {
        *d /= sum;
    }
    let loss = -(dscores[chosen].max(f32::MIN_POSITIVE)).ln();
    dscores[chosen] -= 1.0;
    loss
}

/// The index of the highest score (the first of equals).
pub fn argmax(scores: &[f32]) -> usize {
    let mut best = 0;
    for (k, s) in scores.iter().enumerate() {
        if *s > scores[best] {
            best = k;
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model() -> Mlp {
        let dims = Dims { context: 2, candidate: 3, hidden: 4 };
        let mut rng = Rng::seed(5);
        Mlp::init(dims, vec![0.1; 5], vec![1.5; 5], &mut rng)
    }

    fn decision() -> (Vec<f32>, Vec<Vec<f32>>) {
        (vec![0.3, -1.0], vec![vec![1.0, 0.0, 2.0], vec![-0.5, 1.0, 0.25], vec![0.0, 0.0, 0.0]])
    }

    fn loss(m: &Mlp) -> f32 {
        let (c, k) = decision();
        let mut pass = Pass::default();
        m.forward(&c, &k, &mut pass);
        cross_entropy(&pass.scores, 1, &mut Vec::new())
    }

    #[test]
    fn the_backward_pass_matches_finite_differences() {
        let m = model();
        let (c, k) = decision();
        let mut pass = Pass::default();
        m.forward(&c, &k, &mut pass);
        let mut ds = Vec::new();
        cross_entropy(&pass.scores, 1, &mut ds);
        let mut grad = vec![0.0; m.theta.len()];
        m.backward(&pass, &ds, &mut grad);
        let eps = 1e-2;
        for (p, &g) in grad.iter().enumerate() {
            let (mut up, mut down) = (m.clone(), m.clone());
            up.theta[p] += eps;
            down.theta[p] -= eps;
            let numeric = (loss(&up) - loss(&down)) / (2.0 * eps);
            assert!((numeric - g).abs() < 2e-3, "parameter {p}: {numeric} vs {g}");
        }
    }

    #[test]
    fn cross_entropy_of_equal_scores_is_log_n_and_argmax_takes_the_first() {
        let mut ds = Vec::new();
        let l = cross_entropy(&[1.0, 1.0, 1.0, 1.0], 2, &mut ds);
        assert!((l - 4f32.ln()).abs() < 1e-6);
        assert_eq!(ds, [0.25, 0.25, -0.75, 0.25]);
        assert_eq!(argmax(&[0.0, 3.0, 3.0]), 1);
    }
}
