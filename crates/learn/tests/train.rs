//! Training a policy on dataset files (issue 29, items 2 and 6): the same
//! data and settings give the same model bytes; a folder without files or
//! with files of two schemas is refused naming the file; the model file is
//! safetensors that the reference crate reads; a model for another domain
//! or schema version is refused.

use learn::{
    from_bytes, load_policy, read_dir, to_bytes, train, write_file, write_model, Kind, Meta,
    ModelFile, ModelMeta, RunInfo, RunRows, TrainSettings,
};
use opmodel::{FeatureSchema, MethodId, Rng};
use rae::examples::{CandidateRow, DecisionRow};
use rae::ChoiceBy;
use std::collections::BTreeMap;
use std::path::PathBuf;

fn schema(domain: &str, version: u32) -> FeatureSchema {
    FeatureSchema {
        domain: domain.into(),
        version,
        context: vec!["noise".into(), "bias".into()],
        candidate: vec!["value".into(), "decoy".into()],
    }
}

fn dir(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("learn-train").join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

/// Runs of decisions between 2 to 4 candidates where the planner took the
/// one of highest `value`, at a random position (the first one 1 time in
/// about 3): a rule a scorer can learn and `first` cannot.
fn runs(seed: u64, n_runs: u64, per_run: usize) -> Vec<RunRows> {
    let mut rng = Rng::seed(seed);
    (0..n_runs)
        .map(|run| {
            let rows = (0..per_run)
                .map(|decision| {
                    let n = 2 + rng.below(3);
                    let values: Vec<f32> = (0..n).map(|_| rng.unit() as f32).collect();
                    let chosen = (0..n)
                        .max_by(|&a, &b| values[a].total_cmp(&values[b]))
                        .expect("two candidates or more");
                    let candidates = values
                        .iter()
                        .enumerate()
                        .map(|(k, &v)| CandidateRow {
                            method: MethodId(k as u16),
                            instance: format!("m{k}()"),
                            features: vec![v, rng.unit() as f32],
                            q: f64::from(v),
                            visits: 1,
                        })
                        .collect();
                    DecisionRow {
                        decision,
                        root: 0,
                        root_task: "Root".into(),
                        task: "Task".into(),
                        context: vec![rng.unit() as f32, 1.0],
                        candidates,
                        chosen,
                        by: ChoiceBy::Planner,
                        root_utility: 1.0,
                        root_ok: true,
                    }
                })
                .collect();
            let info = RunInfo {
                run,
                problem: run as u32,
                problem_name: format!("p{run}"),
                problem_seed: run,
                seed: 1,
                rollouts: 10,
                run_utility: 1.0,
            };
            RunRows { info, rows }
        })
        .collect()
}

fn settings() -> TrainSettings {
    TrainSettings { epochs: 20, hidden: 8, learning_rate: 0.01, ..TrainSettings::default() }
}

fn model_of(d: &std::path::Path) -> ModelFile {
    let data = read_dir(d).expect("a dataset");
    let t = train(&data, &settings()).expect("trained");
    let meta = ModelMeta { kind: Kind::Policy, schema: data.schema, extra: BTreeMap::new() };
    ModelFile { model: t.model, meta }
}

#[test]
fn training_is_reproducible_and_learns_what_first_cannot() {
    let d = dir("learns");
    let meta = Meta::new(schema("toy", 1), serde_json::json!({}));
    let all = runs(3, 20, 30);
    // Two shares of one plan, as `--shard` writes them.
    write_file(&d.join("decisions-1-of-2.arrow"), &meta, &all[..10]).expect("share 1");
    write_file(&d.join("decisions-2-of-2.arrow"), &meta, &all[10..]).expect("share 2");
    let data = read_dir(&d).expect("a dataset");
    assert_eq!(data.decisions.len(), 600);
    assert_eq!(data.files.iter().map(|f| f.rows).collect::<Vec<_>>(), [300, 300]);
    let a = train(&data, &settings()).expect("trained");
    let b = train(&data, &settings()).expect("trained again");
    assert_eq!(a, b, "the same data and settings, the same model");
    let held = a.heldout.expect("runs held out");
    assert_eq!(held.runs, 4, "20 % of 20 runs");
    assert!(
        held.accuracy > held.first_rate + 0.3,
        "held-out accuracy {} against first's {}",
        held.accuracy,
        held.first_rate
    );
    let (x, y) = (model_of(&d), model_of(&d));
    assert_eq!(to_bytes(&x).expect("bytes"), to_bytes(&y).expect("bytes"));
    let other = train(&data, &TrainSettings { seed: 2, ..settings() }).expect("trained");
    assert_ne!(other.model, a.model, "another seed, other weights");
}

#[test]
fn a_folder_without_files_or_with_two_schemas_is_refused_naming_the_file() {
    let empty = dir("empty");
    let e = read_dir(&empty).expect_err("no file");
    assert!(e.to_string().contains("no decisions-*.arrow"), "{e}");
    let mixed = dir("mixed");
    let rows = runs(1, 2, 3);
    let toy = Meta::new(schema("toy", 1), serde_json::json!({}));
    let newer = Meta::new(schema("toy", 2), serde_json::json!({}));
    write_file(&mixed.join("decisions-1-of-2.arrow"), &toy, &rows).expect("share 1");
    write_file(&mixed.join("decisions-2-of-2.arrow"), &newer, &rows).expect("share 2");
    let e = read_dir(&mixed).expect_err("two schemas").to_string();
    assert!(e.contains("decisions-2-of-2.arrow"), "{e}");
    assert!(e.contains("version 2, the domain's is version 1"), "{e}");
}

#[test]
fn the_model_file_is_safetensors_with_its_metadata_and_refused_for_other_features() {
    let d = dir("file");
    let meta = Meta::new(schema("toy", 1), serde_json::json!({}));
    write_file(&d.join("decisions-1-of-1.arrow"), &meta, &runs(5, 6, 10)).expect("data");
    let mut f = model_of(&d);
    f.meta.extra.insert("seed".into(), "1".into());
    let path = d.join("policy.safetensors");
    write_model(&path, &f).expect("written");
    let bytes = std::fs::read(&path).expect("read");
    assert_eq!(from_bytes(&bytes).expect("ours reads it"), f);

    // The reference implementation reads it: tensors by PyTorch's names.
    let st = safetensors::SafeTensors::deserialize(&bytes).expect("safetensors reads it");
    let w = st.tensor("0.weight").expect("first layer");
    assert_eq!(w.shape(), [8, 4]);
    assert_eq!(w.dtype(), safetensors::Dtype::F32);
    let (_, header) = safetensors::SafeTensors::read_metadata(&bytes).expect("header");
    let m = header.metadata().as_ref().expect("__metadata__");
    assert_eq!(m.get("domain").map(String::as_str), Some("toy"));
    assert_eq!(m.get("kind").map(String::as_str), Some("policy"));
    assert_eq!(m.get("schema_version").map(String::as_str), Some("1"));
    assert_eq!(m.get("seed").map(String::as_str), Some("1"));

    assert!(load_policy(&path, &schema("toy", 1)).is_ok());
    let e = load_policy(&path, &schema("fetch", 1)).expect_err("another domain").to_string();
    assert!(
        e.contains("policy.safetensors") && e.contains("it is for domain toy, not fetch"),
        "{e}"
    );
    let e = load_policy(&path, &schema("toy", 2)).expect_err("another version").to_string();
    assert!(e.contains("version 1, the domain's is version 2"), "{e}");

    let mut damaged = bytes.clone();
    damaged.truncate(bytes.len() - 4);
    assert!(from_bytes(&damaged).is_err(), "a cut file is refused");
}
