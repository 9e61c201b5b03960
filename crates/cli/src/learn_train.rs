//! `rae learn train DIR --kind policy --out MODEL`: a policy trained on
//! every dataset file of DIR, some runs held out, written as safetensors.

use anyhow::Result;
use clap::{Args, ValueEnum};
use learn::{Kind, ModelFile, ModelMeta, TrainSettings};
use rae_cli::exit::BadInput;
use rae_cli::outln;
use std::collections::BTreeMap;
use std::path::PathBuf;

/// What to learn.
#[derive(Clone, Copy, ValueEnum)]
pub enum KindArg {
    /// Method choice: which candidate the planner would take.
    Policy,
    /// The utility still to come from a state (UPOM's depth cut): not yet.
    Heuristic,
}

/// `rae learn train`'s flags.
#[derive(Args)]
pub struct TrainArgs {
    /// The folder of `decisions-*.arrow` files (`rae learn data --out DIR`).
    dir: PathBuf,
    /// What to learn.
    #[arg(long, value_enum)]
    kind: KindArg,
    /// The model file to write (safetensors).
    #[arg(long, value_name = "MODEL")]
    out: PathBuf,
    /// Seed of the held-out draw, the initial weights and the batches.
    #[arg(long, default_value_t = TrainSettings::default().seed)]
    seed: u64,
    /// Passes over the training decisions.
    #[arg(long, default_value_t = TrainSettings::default().epochs)]
    epochs: u32,
    /// Hidden units.
    #[arg(long, default_value_t = TrainSettings::default().hidden)]
    hidden: usize,
    /// Share of runs held out for evaluation, in [0, 1).
    #[arg(long, default_value_t = TrainSettings::default().holdout)]
    holdout: f64,
    /// Adam's step size.
    #[arg(long, default_value_t = TrainSettings::default().learning_rate)]
    learning_rate: f32,
    /// Decisions per step.
    #[arg(long, default_value_t = TrainSettings::default().batch)]
    batch: usize,
    /// Print what was trained as one JSON object.
    #[arg(long)]
    json: bool,
}

/// Run `rae learn train`.
pub fn run(a: &TrainArgs) -> Result<()> {
    if matches!(a.kind, KindArg::Heuristic) {
        return Err(
            BadInput("--kind heuristic: not yet (only --kind policy is trained)".into()).into()
        );
    }
    let s = TrainSettings {
        seed: a.seed,
        epochs: a.epochs,
        hidden: a.hidden,
        learning_rate: a.learning_rate,
        batch: a.batch,
        holdout: a.holdout,
    };
    let data = learn::read_dir(&a.dir).map_err(|e| BadInput(e.to_string()))?;
    let trained = learn::train(&data, &s).map_err(|e| BadInput(e.to_string()))?;
    let mut extra = BTreeMap::new();
    let mut put = |k: &str, v: serde_json::Value| {
        let text = match v {
            serde_json::Value::String(s) => s,
            other => other.to_string(),
        };
        extra.insert(k.to_string(), text);
    };
    put("training", serde_json::to_value(&s)?);
    put("datasets", serde_json::to_value(&data.files)?);
    put("train", serde_json::to_value(&trained.train)?);
    put("heldout", serde_json::to_value(&trained.heldout)?);
    let file = ModelFile {
        model: trained.model.clone(),
        meta: ModelMeta { kind: Kind::Policy, schema: data.schema.clone(), extra },
    };
    learn::write_model(&a.out, &file)?;
    if a.json {
        let v = serde_json::json!({
            "model": a.out.display().to_string(),
            "domain": data.schema.domain,
            "datasets": data.files,
            "training": s,
            "train": trained.train,
            "heldout": trained.heldout,
        });
        outln!("{v}")?;
        return Ok(());
    }
    let rows: usize = data.files.iter().map(|f| f.rows).sum();
    outln!(
        "read {rows} decisions ({} used) from {} files in {}; domain {}",
        data.decisions.len(),
        data.files.len(),
        a.dir.display(),
        data.schema.domain
    )?;
    let line = |name: &str, m: &learn::Metrics| {
        format!(
            "{name:<9} {:>6} decisions of {:>4} runs: accuracy {:.3} (first instance {:.3}), loss {:.4}",
            m.decisions, m.runs, m.accuracy, m.first_rate, m.loss
        )
    };
    outln!("{}", line("train", &trained.train))?;
    match &trained.heldout {
        Some(m) => outln!("{}", line("held out", m))?,
        None => outln!("held out: none (--holdout 0 or a single run)")?,
    }
    outln!("wrote {}", a.out.display())?;
    Ok(())
}
