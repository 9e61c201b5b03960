//! Why keying perception outcomes apart plans differently (issue 22): run
//! the far-table lab (trial 3.2 mirrored with a far table, exploration
//! planned, as `tests/far_table.rs` builds it) under label keys, then plan
//! each of its decisions again under label and state keys and print those
//! where the two choose apart: each candidate's Q and visits, and the
//! shape of both trees (`upom::profile`).
//!
//! ```sh
//! cargo run --release -p simrobot --example keys_apart -- SEED [label|state] [one|all]
//! ```
//!
//! The third argument plans the decisions again with that tree expansion
//! (else the scenario's).

use mobipick::Exploration;
use simrobot::{planner_settings, run, RunOptions};
use std::error::Error;
use upom::OutcomeKeys;

#[path = "../tests/support/mod.rs"]
mod support;

fn keys(arg: Option<String>) -> Result<OutcomeKeys, Box<dyn Error>> {
    match arg.as_deref() {
        None | Some("label") => Ok(OutcomeKeys::Label),
        Some("state") => Ok(OutcomeKeys::State),
        Some(other) => Err(format!("keys `{other}`: say label or state").into()),
    }
}

fn main() -> Result<(), Box<dyn Error>> {
    let mut args = std::env::args().skip(1);
    let seed: u64 = args.next().unwrap_or_else(|| "1".into()).parse()?;
    let run_keys = keys(args.next())?;
    let expansion = match args.next().as_deref() {
        None => None,
        Some("one") => Some(upom::Expansion::One),
        Some("all") => Some(upom::Expansion::All),
        Some(other) => return Err(format!("expansion `{other}`: say one or all").into()),
    };
    let mut sc = support::mirrored(support::with_far_table(
        "3.2-navigation-failed.toml",
        Exploration::Planned,
    ));
    sc.planner.outcome_keys = run_keys;
    let opts = RunOptions { seed: Some(seed), keep_decisions: true, ..RunOptions::default() };
    let r = run(&sc, &opts)?;
    println!(
        "seed {seed}, run under {run_keys:?} keys: utility {:.2}, {} tools",
        r.result.utility, r.result.collected
    );
    for (i, d) in r.report.decisions.iter().enumerate() {
        let Some(input) = &d.input else { continue };
        let names: Vec<&str> = d.candidates.iter().map(|c| c.instance.as_str()).collect();
        let mut picks = Vec::new();
        let mut lines = Vec::new();
        for k in [OutcomeKeys::Label, OutcomeKeys::State] {
            let mut settings = planner_settings(&sc, &opts);
            settings.outcome_keys = k;
            settings.workers = 1;
            settings.expansion = expansion.unwrap_or(settings.expansion);
            let mut chosen = Vec::new();
            for s in 0..5 {
                settings.seed = s;
                let a = upom::plan(&sc.domain(), &sc.utility(), input, &settings)?;
                chosen.push(a.chosen_index);
                if s == 0 {
                    let qv: Vec<String> =
                        a.candidates.iter().map(|c| format!("{:.2}/{}", c.q, c.visits)).collect();
                    let p = upom::profile(&sc.domain(), &sc.utility(), input, &settings)?;
                    let deep = p.path_lengths.len().saturating_sub(1);
                    let mean_path = p
                        .path_lengths
                        .iter()
                        .enumerate()
                        .map(|(d, &n)| d as f64 * f64::from(n))
                        .sum::<f64>()
                        / f64::from(p.rollouts.max(1));
                    lines.push(format!(
                        "  {k:?}: Q/visits {qv:?}; nodes {}, choices by depth {:?}; command nodes \
                         by outcome children {:?}; split outcome visits (top 12) {:?}; path \
                         mean {mean_path:.1}, longest {deep}; expanded at an outcome {}",
                        p.nodes,
                        p.choices_by_depth,
                        p.outcome_children,
                        &p.split_visits[..p.split_visits.len().min(12)],
                        p.expanded_at_outcome,
                    ));
                }
            }
            picks.push(chosen);
        }
        if picks[0] != picks[1] {
            println!(
                "decision {i} at {:.1} s, {:?}: {names:?}; actor chose {}; picks over planner \
                 seeds 0..5 label {:?} state {:?}",
                d.at.0, d.task, d.chosen, picks[0], picks[1]
            );
            for l in lines {
                println!("{l}");
            }
        }
    }
    Ok(())
}
