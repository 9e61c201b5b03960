//! `--policy MODEL` of `rae run` and `rae eval`: the modes it adds and the
//! model loaded for the domain's features.

use anyhow::Result;
use opmodel::FeatureSchema;
use rae::PolicyRef;
use rae_cli::exit::BadInput;
use rae_eval::Mode;
use simrobot::{Chooser, RunOptions};
use std::path::Path;

/// The modes `--modes` names (default: first, random, upom, and learned
/// with a policy); `learned` and `--policy` go together.
pub fn modes(named: &[String], policy: bool) -> Result<Vec<Mode>> {
    let modes: Vec<Mode> = if named.is_empty() {
        let mut all = vec![Mode::First, Mode::Random, Mode::Upom];
        if policy {
            all.push(Mode::Learned);
        }
        all
    } else {
        named
            .iter()
            .map(|m| m.trim().parse::<Mode>().map_err(|e| BadInput(format!("--modes: {e}"))))
            .collect::<Result<_, _>>()?
    };
    match (modes.contains(&Mode::Learned), policy) {
        (true, false) => Err(BadInput("--modes learned needs --policy MODEL".into()).into()),
        (false, true) => {
            Err(BadInput("--policy is the learned mode's: add learned to --modes".into()).into())
        }
        _ => Ok(modes),
    }
}

/// The policy model at `path`, checked against the domain's `schema`
/// (another domain, schema version or set of columns: bad input).
pub fn load(path: &Path, schema: &FeatureSchema) -> Result<PolicyRef> {
    learn::load_policy(path, schema).map_err(|e| BadInput(format!("--policy: {e}")).into())
}

/// The policy model at `path` for the benchmark domain `domain`, whose
/// runs check the whole schema (its actor refuses another one).
pub fn load_for_domain(path: &Path, domain: &str) -> Result<PolicyRef> {
    let f = learn::read_model(path).map_err(|e| BadInput(format!("--policy: {e}")))?;
    if f.meta.schema.domain != domain {
        return Err(BadInput(format!(
            "--policy: {}: the model was trained for domain {}, not {domain}",
            path.display(),
            f.meta.schema.domain
        ))
        .into());
    }
    load(path, &f.meta.schema)
}

/// `opts` choosing with the policy at `path` (if given), loaded for the
/// scenario's features.
pub fn attach(
    path: Option<&Path>,
    sc: &mobipick::Scenario,
    opts: RunOptions,
) -> Result<RunOptions> {
    let Some(path) = path else { return Ok(opts) };
    let domain = sc.domain();
    let schema = opmodel::Domain::features(&domain)
        .map(|f| f.schema())
        .ok_or_else(|| BadInput("--policy: this scenario's domain has no features".into()))?;
    let policy = load(path, &schema)?;
    Ok(RunOptions { chooser: Chooser::Learned, policy: Some(policy), ..opts })
}
