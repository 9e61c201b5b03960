//! A policy's cost per call: the scores of one decision's candidates at
//! Mobipick's feature sizes (77 context, 49 candidate columns), 4
//! candidates, by hidden size. The values do not change the cost.
//!
//! Run with `cargo bench -p rae-learn --bench policy`.

use learn::model::{Dims, Mlp};
use learn::LearnedPolicy;
use opmodel::{FeatureSchema, Rng};
use rae::Policy;

fn main() {
    divan::main();
}

fn policy(hidden: usize) -> (LearnedPolicy, Vec<f32>, Vec<Vec<f32>>) {
    let dims = Dims { context: 77, candidate: 49, hidden };
    let mut rng = Rng::seed(1);
    let n = dims.inputs();
    let model = Mlp::init(dims, vec![0.0; n], vec![1.0; n], &mut rng);
    let schema = FeatureSchema {
        domain: "mobipick".into(),
        version: 1,
        context: (0..77).map(|k| format!("c{k}")).collect(),
        candidate: (0..49).map(|k| format!("k{k}")).collect(),
    };
    let context = (0..77).map(|_| rng.unit() as f32).collect();
    let candidates = (0..4).map(|_| (0..49).map(|_| rng.unit() as f32).collect()).collect();
    (LearnedPolicy::new(model, schema, "bench".into()), context, candidates)
}

/// One call of `Policy::scores` on a decision of 4 candidates.
#[divan::bench(args = [16, 64, 256])]
fn scores(bencher: divan::Bencher, hidden: usize) {
    let (p, context, candidates) = policy(hidden);
    let mut out = Vec::new();
    bencher.bench_local(|| {
        p.scores(divan::black_box(&context), divan::black_box(&candidates), &mut out);
        out.len()
    });
}
