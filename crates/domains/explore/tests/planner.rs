//! UPOM at 100 rollouts against the first instance (RAE alone), paired over
//! the auto problems and seeds, and why it gains so little on this domain.

mod common;

use domain_explore::{measures, run_problem, Task};
use rae::{ChoiceBy, Mode};
use suite::{Rules, RunSpec};

/// Mean and half-width of the 95 % interval of paired differences.
fn interval(d: &[f64]) -> (f64, f64) {
    let n = d.len() as f64;
    let m = d.iter().sum::<f64>() / n;
    let var = d.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0);
    (m, 1.96 * (var / n).sqrt())
}

struct Paired {
    first_eff: f64,
    eff: (f64, f64),
    sr: (f64, f64),
}

/// Per problem, the mean over seeds of UPOM's measure minus First's.
fn paired(rules: Rules, simulate_retries: bool, seeds: u64) -> Paired {
    let (mut de, mut ds, mut first) = (Vec::new(), Vec::new(), 0.0);
    for k in 1..=192 {
        let p = common::problem("auto", &format!("problem{k}"));
        let (mut e, mut s) = (0.0, 0.0);
        for seed in 0..seeds {
            let f = measures(
                run_problem(&p, &RunSpec { mode: Mode::First, seed, rules: rules.clone() })
                    .expect("runs"),
            );
            let mut planner = upom::Settings::default().with_rollouts(100);
            planner.simulate_retries = simulate_retries;
            let spec = RunSpec { mode: Mode::Plan(planner), seed, rules: rules.clone() };
            let u = measures(run_problem(&p, &spec).expect("runs"));
            e += u.efficiency - f.efficiency;
            s += u.success_ratio() - f.success_ratio();
            first += f.efficiency;
        }
        de.push(e / seeds as f64);
        ds.push(s / seeds as f64);
    }
    Paired { first_eff: first / (192 * seeds) as f64, eff: interval(&de), sr: interval(&ds) }
}

#[test]
fn upom_at_100_rollouts_matches_first_under_the_references_rules_and_gains_a_little_with_retries() {
    // The reference's rules (20 per failure, state keys, cut on task entry,
    // rollouts that do not retry, the world paced by rounds): UPOM and
    // First are within a few percent of First's mean efficiency of each
    // other (measured: -0.00012 +- 0.00012 of 0.0145 over 192 problems x 3
    // seeds), as in the reference's own runs (README).
    let r = paired(Rules::reference(), false, 2);
    eprintln!(
        "reference rules: first {:.4}, d_eff {:.5} +- {:.5}, d_sr {:.4} +- {:.4}",
        r.first_eff, r.eff.0, r.eff.1, r.sr.0, r.sr.1
    );
    assert!(r.eff.0.abs() < 0.05 * r.first_eff, "{:.5}", r.eff.0);
    assert!(r.eff.0 - r.eff.1 > -0.1 * r.first_eff && r.eff.0 + r.eff.1 < 0.1 * r.first_eff);
    // Our rules, with rollouts that retry as the actor does: UPOM finds the
    // rovers' method chains more often (a recharge after each activity, a
    // deposit in between) and succeeds more.
    let o = paired(Rules::ours(), true, 2);
    eprintln!(
        "our rules, simulated retries: first {:.4}, d_eff {:.5} +- {:.5}, d_sr {:.4} +- {:.4}",
        o.first_eff, o.eff.0, o.eff.1, o.sr.0, o.sr.1
    );
    assert!(o.sr.0 - o.sr.1 > 0.0, "success ratio gain {:.4} +- {:.4}", o.sr.0, o.sr.1);
    assert!(o.eff.0 > 0.0);
}

#[test]
fn the_uavs_surveys_fail_by_every_method_and_leave_the_planner_nothing_to_choose() {
    // Every auto problem gives the UAV two or three surveys. After the first
    // the UAV holds the survey equipment, and every getEquipment method
    // starts by failing when the robot already holds it: no choice of
    // methods succeeds (only another root taking the equipment away can).
    for k in [7, 19, 31, 43] {
        let p = common::problem("auto", &format!("problem{k}"));
        assert_eq!(p.tasks.len(), 1, "a problem with the UAV's task alone");
        for seed in 0..10 {
            let r = measures(run_problem(&p, &RunSpec::new(Mode::Random, seed)).expect("runs"));
            assert_eq!(r.succeeded, 0, "problem{k} seed {seed}");
        }
        // So no rollout earns anything: the planner falls back to the first.
        let spec = RunSpec {
            mode: Mode::Plan(upom::Settings::default().with_rollouts(100)),
            seed: 0,
            rules: Rules::reference(),
        };
        let report = run_problem(&p, &spec).expect("runs");
        let top = report.decisions.iter().filter(|d| matches!(d.task, Task::DoActivities { .. }));
        for d in top {
            assert_eq!(d.by, ChoiceBy::Fallback, "problem{k}");
            assert!(d.candidates.iter().all(|c| c.q == 0.0));
        }
    }
}
