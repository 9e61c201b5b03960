//! Runs on the simulated world: every mode, both rule sets, the planner
//! against the first instance, determinism, and the world against the model.

mod common;

use domain_fetch::{run_problem, Clock, DomainSuite, Fetch, FetchWorld};
use rae::{Mode, Problem};
use suite::{Rules, RunResult, RunSpec, Suite};

fn plan(rollouts: u32) -> Mode {
    Mode::Plan(upom::Settings::default().with_rollouts(rollouts))
}

fn spec(mode: Mode, seed: u64, rules: &Rules) -> RunSpec {
    RunSpec { mode, seed, rules: rules.clone() }
}

#[test]
fn every_mode_runs_on_a_sample_under_both_rule_sets_without_domain_problems() {
    for rules in [Rules::ours(), Rules::reference()] {
        for mode in [Mode::First, Mode::Random, plan(10)] {
            for id in common::SAMPLE {
                let p = common::problem(id);
                for seed in 0..2 {
                    let report = run_problem(&p, &spec(mode.clone(), seed, &rules))
                        .unwrap_or_else(|e| panic!("{e}"));
                    assert_eq!(report.roots.len(), p.tasks.len(), "{id}");
                    assert!(
                        report.roots.iter().all(|r| r.outcome.is_some()),
                        "{id}: a root never ended"
                    );
                    for problem in &report.problems {
                        assert!(
                            !matches!(
                                problem,
                                Problem::Panic { .. }
                                    | Problem::Divergence { .. }
                                    | Problem::StepBudget { .. }
                            ),
                            "{id} {mode:?}: {problem:?}"
                        );
                    }
                    if matches!(mode, Mode::Plan(_))
                        && report.decisions.iter().any(|d| d.rollouts > 0)
                    {
                        assert!(report.decisions.iter().all(|d| d.rollouts <= 10));
                    }
                }
            }
        }
    }
}

#[test]
fn problem1_runs_as_the_reference_traces_it() {
    // The reference (RAE alone, problem1): "v2 1 1 0 0 26 0.0666 ... move
    // perceive take": o1 is at the robot's location 1, the first it views.
    let p = common::problem("auto/problem1");
    for rules in [Rules::ours(), Rules::reference()] {
        // Seed 0 draws a take that succeeds (9 seeds in 10 do).
        let report = run_problem(&p, &spec(Mode::First, 0, &rules)).expect("runs");
        let kinds: Vec<String> = report
            .commands
            .iter()
            .map(|c| format!("{:?}", c.command))
            .filter(|c| c != "Step")
            .map(|c| c.split([' ', '{', '(']).next().unwrap_or_default().to_string())
            .collect();
        assert_eq!(kinds, ["Move", "Perceive", "Take"], "{rules:?}");
        let r = suite::summarise(&report);
        assert_eq!((r.roots, r.succeeded), (1, 1));
        assert!(
            (r.efficiency - 1.0 / 15.0).abs() < 1e-12,
            "move 10 + perceive 3 + take 2: {}",
            r.efficiency
        );
    }
}

/// Mean and 95 % half-width of a sample.
fn interval(xs: &[f64]) -> (f64, f64) {
    let n = xs.len() as f64;
    let mean = xs.iter().sum::<f64>() / n;
    let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, 1.96 * (var / n).sqrt())
}

#[test]
fn upom_at_100_rollouts_beats_the_first_instance_over_the_auto_problems() {
    // Paired by problem: the mean over seeds of UPOM's figure minus First's,
    // then the mean over problems with its 95 % interval.
    let seeds = 3;
    for rules in [Rules::ours(), Rules::reference()] {
        let (mut d_eff, mut d_sr) = (Vec::new(), Vec::new());
        for (id, text) in common::all_files().iter().filter(|(id, _)| id.starts_with("auto/")) {
            let (mut e, mut s) = (0.0, 0.0);
            for seed in 0..seeds {
                let run = |mode| -> RunResult {
                    DomainSuite.run(text, id, &spec(mode, seed, &rules)).expect("runs")
                };
                let (u, f) = (run(plan(100)), run(Mode::First));
                e += u.efficiency - f.efficiency;
                s += u.success_ratio() - f.success_ratio();
            }
            d_eff.push(e / seeds as f64);
            d_sr.push(s / seeds as f64);
        }
        let (eff, eff_hw) = interval(&d_eff);
        let (sr, sr_hw) = interval(&d_sr);
        eprintln!("{rules:?}: UPOM - First over {} problems: efficiency {eff:.4} ± {eff_hw:.4}, success {sr:.3} ± {sr_hw:.3}", d_eff.len());
        assert_eq!(d_eff.len(), 123);
        assert!(eff - eff_hw > 0.0, "efficiency: {eff} ± {eff_hw}");
        assert!(sr - sr_hw > 0.0, "success ratio: {sr} ± {sr_hw}");
    }
}

#[test]
fn the_same_seed_gives_the_same_run_and_another_seed_another() {
    let p = common::problem("auto/problem33");
    for rules in [Rules::ours(), Rules::reference()] {
        let once = |seed| {
            let report = run_problem(&p, &spec(plan(30), seed, &rules)).expect("runs");
            let commands: Vec<String> =
                report.commands.iter().map(|c| format!("{:?} {:?}", c.command, c.ok)).collect();
            let mut r = suite::summarise(&report);
            r.planning_s = 0.0; // wall clock
            (commands, format!("{r:?}"))
        };
        assert_eq!(once(7), once(7));
        let differ = (8..20).any(|s| once(s) != once(7));
        assert!(differ, "twelve other seeds all gave seed 7's run");
    }
}

#[test]
fn the_world_reports_every_change_the_model_makes() {
    // rae::check_world: the world's reports against the model on the same
    // belief. The world knows the truth of containers, so perceive's
    // findings may be outcomes no model draw made: those are unmatched.
    for id in common::SAMPLE {
        let p = common::problem(id);
        for clock in [Clock::Seconds, Clock::Steps] {
            let d = Fetch::with_clock(p.clone(), clock);
            let mut world = FetchWorld::new(p.clone(), clock, 3);
            let roots: Vec<_> = p.tasks.iter().map(|a| a.task.clone()).collect();
            let r = rae::check_world(
                &d,
                &mut world,
                &roots,
                p.initial.clone(),
                &rae::WorldCheck::default(),
            )
            .unwrap_or_else(|e| panic!("{id}: {e}"));
            assert!(r.gaps.is_empty(), "{id}: {:?}", r.gaps);
            assert!(
                r.compared * 2 >= r.commands,
                "{id}: compared {} of {}",
                r.compared,
                r.commands
            );
        }
    }
}

/// The command kinds a run sent for each root, Steps left out.
fn kinds_by_root(report: &rae::RunReport<domain_fetch::Fetch>) -> Vec<Vec<String>> {
    report
        .roots
        .iter()
        .map(|r| {
            r.record
                .commands()
                .map(|c| format!("{:?}", c.command))
                .filter(|c| c != "Step")
                .map(|c| c.split([' ', '{', '(']).next().unwrap_or_default().to_string())
                .collect()
        })
        .collect()
}

#[test]
fn on_the_reference_clock_an_emergency_interleaves_with_a_fetch_as_in_the_reference() {
    // The reference, RAE alone, 10 runs each (shared/reference-code, see
    // the crate README): on problem33 (o1 unseen, emergency two rounds after
    // the fetch) the emergency moves the robot before the fetch's first
    // move, the fetch waits for it, then searches from the new place with
    // 8 commands: efficiency 1/4 and 1/16 in 9 runs of 10. On problem110
    // (o1's place known) the fetch's first move comes first and the
    // emergency starts from where it took the robot: emergency 1/15, the
    // fetch fails after 3 retries, in 9 runs of 10.
    let reference = Rules::reference();
    let p33 = common::problem("auto/problem33");
    let mut as_traced = 0;
    for seed in 0..20 {
        let report = run_problem(&p33, &spec(Mode::First, seed, &reference)).expect("runs");
        let k = kinds_by_root(&report);
        let fetch = ["Wait", "Move", "Perceive", "Move", "Perceive", "Move", "Perceive", "Take"];
        // As traced: those commands, every one of them succeeding (a Take
        // that fails and is retried sends the same kinds).
        let all_ok = report.roots.iter().all(|r| r.record.commands().all(|c| c.ok));
        if k[0] == fetch && k[1] == ["MoveToEmergency", "AddressEmergency"] && all_ok {
            as_traced += 1;
            let r = suite::summarise(&report);
            assert!((r.efficiency - (0.25 + 1.0 / 16.0) / 2.0).abs() < 1e-12, "seed {seed}: {r:?}");
        }
    }
    assert!(as_traced >= 12, "problem33 as the reference traces it in {as_traced} of 20 seeds");
    let p110 = common::problem("auto/problem110");
    let mut as_traced = 0;
    for seed in 0..20 {
        let report = run_problem(&p110, &spec(Mode::First, seed, &reference)).expect("runs");
        let r = suite::summarise(&report);
        let em = &report.roots[1];
        if matches!(em.outcome, Some(Ok(())))
            && matches!(report.roots[0].outcome, Some(Err(_)))
            && r.retries == 3
        {
            as_traced += 1;
            assert!((r.efficiency - 1.0 / 30.0).abs() < 1e-12, "{}", r.efficiency);
        }
    }
    assert!(as_traced >= 12, "problem110 as the reference traces it in {as_traced} of 20 seeds");
}
