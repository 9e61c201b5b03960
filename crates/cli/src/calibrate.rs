//! `rae calibrate LOG... --scenario FILE --out NEW`: the scenario's
//! estimates fitted from run logs of it (the `calibrate` crate, with the
//! declaration `mobipick::Calibration`), written to a new scenario file
//! that differs from FILE only in the values that moved (and the fitted
//! spreads of the times the models sample from).

use crate::logs::DOMAIN;
use anyhow::{Context, Result};
use calibrate::{Calibrate, Estimate, Expect, Fit, Fitted, Key, Priors};
use clap::Args;
use mobipick::{Calibration, Scenario};
use rae_cli::exit::BadInput;
use rae_cli::outln;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The flags of `rae calibrate`.
#[derive(Args)]
pub struct CalibrateArgs {
    /// Run logs of the scenario (`rae run FILE --log LOG`, `rae trials
    /// --log`), any number.
    #[arg(required = true)]
    logs: Vec<PathBuf>,
    /// The scenario the logs are of: its values are the prior (never
    /// written to).
    #[arg(long)]
    scenario: PathBuf,
    /// The calibrated scenario to write; it must not exist yet.
    #[arg(long)]
    out: PathBuf,
    /// Pseudo-observations of a probability's Beta prior.
    #[arg(long, default_value_t = Priors::default().probability_weight)]
    probability_weight: f64,
    /// Pseudo-observations of a duration's or speed's prior.
    #[arg(long, default_value_t = Priors::default().duration_weight)]
    duration_weight: f64,
    /// Prior spread of a duration or speed (sigma of its logarithm).
    #[arg(long, default_value_t = Priors::default().duration_spread)]
    duration_spread: f64,
}

impl CalibrateArgs {
    fn priors(&self) -> Result<Priors> {
        for (flag, v, max) in [
            ("--probability-weight", self.probability_weight, 1e6),
            ("--duration-weight", self.duration_weight, 1e6),
            ("--duration-spread", self.duration_spread, 5.0),
        ] {
            if !(v.is_finite() && v > 0.0 && v <= max) {
                return Err(BadInput(format!("{flag} {v} is out of range (0, {max}]")).into());
            }
        }
        Ok(Priors {
            probability_weight: self.probability_weight,
            duration_weight: self.duration_weight,
            duration_spread: self.duration_spread,
        })
    }
}

/// Run `rae calibrate`.
pub fn run(args: &CalibrateArgs) -> Result<()> {
    let priors = args.priors()?;
    if args.out.exists() {
        return Err(BadInput(format!(
            "--out {}: the file exists; calibrate never overwrites a file (the scenario and the logs included): give a new path",
            args.out.display()
        ))
        .into());
    }
    if crate::suites::benchmark_file(&args.scenario)?.is_some() {
        return Err(BadInput(format!(
            "{}: calibrate reads Mobipick scenarios (`rae run --log` logs no benchmark domain)",
            args.scenario.display()
        ))
        .into());
    }
    let sc = Scenario::load(&args.scenario)?;
    let text = std::fs::read_to_string(&args.scenario)
        .with_context(|| format!("reading {}", args.scenario.display()))?;
    let cal = Calibration::new(&sc);
    let estimates = cal.estimates();
    let expect = Expect { trial: sc.trial.clone(), name: sc.name.clone(), domain: DOMAIN.into() };
    let mut evidence = Vec::new();
    let mut commands = 0;
    for log in &args.logs {
        commands += calibrate::read_log(&cal, log, &expect, &mut evidence)?.commands;
    }
    let fits = calibrate::fit(&estimates, &evidence, &priors)?;
    // What moved: the values, and the spreads the models sample from.
    let fitted: Vec<Fitted> = fits
        .iter()
        .map(Fit::fitted)
        .filter(|f| f.value != estimates[f.estimate.0].prior || f.spread.is_some())
        .collect();
    let mut writes: Vec<(&Key, f64)> = Vec::new();
    for f in &fitted {
        let e = &estimates[f.estimate.0];
        if f.value != e.prior {
            writes.push((&e.key, f.value));
        }
        if let (Some(key), Some(s)) = (&e.spread_key, f.spread) {
            writes.push((key, s));
        }
    }
    let new_text = calibrate::rewrite(&args.scenario, &text, &writes)?;
    check_written(&cal, &fitted, &args.out, &new_text)?;
    let mut f = std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;
    f.write_all(new_text.as_bytes()).with_context(|| format!("writing {}", args.out.display()))?;
    print_table(&estimates, &fits)?;
    outln!(
        "{} logs, {commands} commands, {} observations; wrote {} ({} values changed)",
        args.logs.len(),
        evidence.len(),
        args.out.display(),
        writes.len()
    )?;
    Ok(())
}

/// The new text must read back as the scenario with the fitted values
/// applied, and nothing else changed (a bug here, not the input's fault).
fn check_written(cal: &Calibration, fitted: &[Fitted], out: &Path, text: &str) -> Result<()> {
    let expected = cal.with_fitted(fitted).map_err(anyhow::Error::msg)?;
    let read = Scenario::parse(&out.display().to_string(), text)
        .context("the calibrated scenario does not read back (a bug of rae calibrate)")?;
    if read != expected {
        anyhow::bail!(
            "the calibrated scenario reads back other than fitted (a bug of rae calibrate)"
        );
    }
    Ok(())
}

fn print_table(estimates: &[Estimate], fits: &[Fit]) -> Result<()> {
    outln!(
        "{:<26} {:>9} {:>9} {:>21} {:>6} {:>7}",
        "estimate",
        "prior",
        "fitted",
        "95 % interval",
        "n",
        "spread"
    )?;
    let mut silent = Vec::new();
    for f in fits {
        let e = &estimates[f.estimate.0];
        if f.observations == 0 {
            silent.push(e.name.as_str());
            continue;
        }
        let unit = e.kind.unit();
        let interval = format!("[{:.4}, {:.4}]", f.interval.0, f.interval.1);
        let spread = f.spread.map_or(String::from("-"), |s| format!("{s:.3}"));
        let moved = if f.value != e.prior { "" } else { " (unchanged)" };
        outln!(
            "{:<26} {:>9.4} {:>9.4} {:>21} {:>6} {:>7} {unit}{moved}",
            e.name,
            e.prior,
            f.value,
            interval,
            f.observations,
            spread
        )?;
    }
    if !silent.is_empty() {
        outln!("no evidence (unchanged): {}", silent.join(", "))?;
    }
    Ok(())
}
