//! Generated scenarios run (issue 13): the thousand default seeds with the
//! first applicable instance (RAE alone), fifty with the planner at 20
//! rollouts, and samples of the largest and the most deceiving settings;
//! every run ends without an actor error and with a finite utility.

use mobipick::generate::{generate, GeneratorSettings, MAX_ESTIMATE_GAP};
use simrobot::{run, Chooser, RunOptions};

/// Run the scenarios of `seeds` under `settings`, checking each run;
/// the tools collected and there were to collect, over all runs.
fn runs(
    settings: &GeneratorSettings,
    seeds: std::ops::Range<u64>,
    opts: &RunOptions,
) -> (usize, usize) {
    let (mut collected, mut total) = (0, 0);
    for seed in seeds {
        let g = match generate(settings, seed) {
            Ok(g) => g,
            Err(e) => panic!("seed {seed}: {e}"),
        };
        let r = match run(&g.scenario, opts) {
            Ok(r) => r,
            Err(e) => panic!("seed {seed} ({:?}): actor error {e}\n{}", opts.chooser, g.text),
        };
        let row = &r.result;
        assert!(row.utility.is_finite(), "seed {seed}: utility {}", row.utility);
        assert!(row.collected <= row.total, "seed {seed}: {} of {}", row.collected, row.total);
        assert!(row.acting_s.is_finite() && row.acting_s >= 0.0, "seed {seed}: {}", row.acting_s);
        collected += row.collected;
        total += row.total;
    }
    (collected, total)
}

fn first() -> RunOptions {
    RunOptions { chooser: Chooser::First, ..RunOptions::default() }
}

fn planner() -> RunOptions {
    RunOptions { chooser: Chooser::Planner, rollouts: Some(20), ..RunOptions::default() }
}

#[test]
fn a_thousand_generated_scenarios_run_with_the_first_applicable_instance() {
    let (collected, total) = runs(&GeneratorSettings::default(), 0..1000, &first());
    // Not degenerate: the labs can be worked (about 60 % were collected when written).
    assert!(collected * 4 > total, "{collected} of {total} tools collected");
}

#[test]
fn fifty_generated_scenarios_run_with_the_planner() {
    let (collected, total) = runs(&GeneratorSettings::default(), 0..50, &planner());
    assert!(collected * 4 > total, "{collected} of {total} tools collected");
}

#[test]
fn crowded_and_most_deceiving_settings_run_too() {
    let wide = GeneratorSettings { estimate_gap: MAX_ESTIMATE_GAP, ..GeneratorSettings::crowded() };
    runs(&GeneratorSettings::crowded(), 0..100, &first());
    runs(&wide, 100..200, &first());
    runs(&wide, 200..210, &planner());
}
