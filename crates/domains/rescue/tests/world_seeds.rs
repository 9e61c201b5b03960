//! Each problem draws its own world: runs of different problems with one
//! seed do not share their luck (`world_stream`).

mod common;

use domain_rescue::{run_problem, Command, Problem};
use rae::Mode;
use suite::{Rules, RunSpec};

/// The outcome of a RAE-alone run's first `changeAltitude`, if it made one.
fn first_altitude_change(p: &Problem, seed: u64) -> Option<bool> {
    let spec = RunSpec { mode: Mode::First, seed, rules: Rules::reference() };
    let report = run_problem(p, &spec).expect("runs");
    report
        .commands
        .iter()
        .find(|c| matches!(c.command, Command::ChangeAltitude { .. }))
        .and_then(|c| c.ok)
}

/// The side-by-side runs ours at seeds 1..5 on every problem. The drone's
/// `changeAltitude` (0.8) is the first draw of most runs; when every problem
/// drew the seed's one stream, seeds 1..5 made it succeed in every problem,
/// and a survey never met the failure that sinks it in the reference 1 run
/// in 5. Now, over the auto problems, each of those seeds fails it in some
/// problems and not in others, and the failures come near the chance's 0.2.
#[test]
fn one_seed_gives_different_problems_independent_worlds() {
    let problems: Vec<Problem> =
        common::names("auto").iter().map(|n| common::problem("auto", n)).collect();
    let (mut runs, mut failed) = (0u32, 0u32);
    for seed in 1..=5 {
        let outcomes: Vec<bool> =
            problems.iter().filter_map(|p| first_altitude_change(p, seed)).collect();
        assert!(outcomes.len() >= 40, "seed {seed}: {} runs change altitude", outcomes.len());
        assert!(
            outcomes.contains(&true) && outcomes.contains(&false),
            "seed {seed}: every problem drew the same first outcome"
        );
        runs += outcomes.len() as u32;
        failed += outcomes.iter().filter(|ok| !**ok).count() as u32;
    }
    // Binomial(runs, 0.2): about 0.2 +- 0.02 at these counts; 4 standard
    // deviations either side.
    let rate = f64::from(failed) / f64::from(runs);
    let sd = (0.2 * 0.8 / f64::from(runs)).sqrt();
    assert!((rate - 0.2).abs() < 4.0 * sd, "{failed} of {runs} failed: {rate:.3}");
}

/// A problem and a seed still give one run, byte for byte.
#[test]
fn a_problem_and_a_seed_give_the_same_world() {
    let p = common::problem("auto", "problem43");
    for seed in 1..=20 {
        assert_eq!(first_altitude_change(&p, seed), first_altitude_change(&p, seed));
    }
}
