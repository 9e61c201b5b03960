//! The replay contract (`opmodel::testkit::check_domain`) on a dozen varied
//! problems, and the simulated world against the model (`rae::check_world`).

mod common;

use domain_rescue::{Rescue, RescueWorld};
use opmodel::{Rng, Utility};

/// Four weathers x debris or injured x medicine at the base or on w1, and
/// the manual problems' other roots (moveTo, rescue, helpPerson, getSupplies).
const SAMPLE: [(&str, &str); 12] = [
    ("auto", "problem19"),   // clear, base, debris
    ("auto", "problem22"),   // clear, both, injured
    ("auto", "problem43"),   // rainy
    ("auto", "problem50"),   // rainy, injured
    ("auto", "problem67"),   // dust storm
    ("auto", "problem72"),   // dust storm
    ("auto", "problem91"),   // foggy
    ("auto", "problem104"),  // foggy, injured
    ("manual", "problem1"),  // moveTo
    ("manual", "problem5"),  // helpPerson, person without a location
    ("manual", "problem10"), // rescue by a robot outside WHEELEDROBOTS
    ("manual", "problem18"), // survey in a dust storm
];

#[test]
fn a_dozen_problems_keep_the_replay_contract() {
    let utility = Utility::efficiency();
    let (mut entries, mut tasks, mut runs) = (0, 0, 0);
    for (set, name) in SAMPLE {
        let p = common::problem(set, name);
        let domain = Rescue::new(p.map.clone());
        let roots: Vec<_> = p.tasks.iter().map(|(_, t)| (t.clone(), p.initial.clone())).collect();
        let checked = opmodel::testkit::check_domain(&domain, &utility, &roots, 60, 7)
            .unwrap_or_else(|broken| panic!("{set}/{name}: {broken}"));
        assert!(checked.entries > 60, "{set}/{name}: runs go past their first step ({checked:?})");
        entries += checked.entries;
        tasks += checked.tasks;
        runs += checked.runs;
    }
    assert_eq!(runs, 12 * 60);
    assert!(entries > 10_000, "{entries} entries replayed");
    // Surveys reach all seven tasks: survey, adjustAltitude, rescue, getRobot,
    // getSupplies, helpPerson and several moveTo targets.
    assert!(tasks >= 8 * 7, "{tasks} distinct tasks");
}

#[test]
fn the_world_reports_every_change_the_model_makes() {
    for (set, name) in SAMPLE {
        let p = common::problem(set, name);
        let domain = Rescue::new(p.map.clone());
        let roots: Vec<_> = p.tasks.iter().map(|(_, t)| t.clone()).collect();
        for seed in 0..4 {
            for reference in [false, true] {
                let mut world =
                    RescueWorld::new(p.map.clone(), p.initial.clone(), Rng::seed(seed), reference);
                let check = rae::WorldCheck { seed, ..rae::WorldCheck::default() };
                let report =
                    rae::check_world(&domain, &mut world, &roots, p.initial.clone(), &check)
                        .unwrap_or_else(|e| panic!("{set}/{name} seed {seed}: {e}"));
                assert!(report.gaps.is_empty(), "{set}/{name}: {:?}", report.gaps);
                assert!(report.compared * 10 >= report.commands * 9, "{set}/{name}: {report:?}");
            }
        }
    }
}
