//! Computing a summary from an evaluation's rows: every interval over
//! the generated scenarios (see [`crate::cluster`]).

use crate::cluster::{self, Cluster};
use crate::error::EvalError;
use crate::plan::{Arm, Plan};
use crate::row::Row;
use crate::stats::{self, Estimate};
use crate::summary::{
    IntervalOver, ModeSummary, ModeTiming, Paired, PlanInfo, ShardTiming, Summary, Timing,
};
use upom::Ucb;

/// The summary of `plan` from its rows (in any order: they are sorted by
/// scenario, seed and arm before anything is summed, so that any split into
/// shares gives the same numbers); every run of the plan must be there once.
pub fn summarise(
    plan: &Plan,
    rows: &[Row],
    shards: Vec<ShardTiming>,
) -> Result<Summary, EvalError> {
    let mut rows: Vec<&Row> = rows.iter().collect();
    rows.sort_by_key(|r| r.key());
    check_coverage(plan, &rows)?;
    let of = |arm: Arm| -> Vec<&Row> { rows.iter().copied().filter(|r| r.arm() == arm).collect() };
    let mut modes = Vec::new();
    let mut timings = Vec::new();
    for (k, &arm) in plan.arms.iter().enumerate() {
        let rs = of(arm);
        let by_scenario = cluster::groups(&rs, |r| r.scenario);
        let utilities: Vec<Vec<f64>> =
            by_scenario.iter().map(|g| g.iter().map(|r| r.utility).collect()).collect();
        let seed = plan.bootstrap_seed(k);
        let e = cluster::estimate(&utilities, seed);
        let n = rs.len() as f64;
        let sum = |f: fn(&Row) -> f64| rs.iter().map(|r| f(r)).sum::<f64>();
        // Each ratio's cluster bootstrap from its own stream of the arm's seed.
        let share = |tag: u64, y: fn(&Row) -> f64, x: fn(&Row) -> f64| -> Option<[f64; 2]> {
            let c: Vec<Cluster> = by_scenario
                .iter()
                .map(|g| Cluster {
                    y: g.iter().map(|r| y(r)).sum(),
                    x: g.iter().map(|r| x(r)).sum(),
                })
                .collect();
            cluster::bootstrap(&c, seed ^ tag, stats::RESAMPLES)
        };
        let (collected, total) = (sum(|r| r.collected as f64), sum(|r| r.total as f64));
        let roots = sum(|r| r.roots as f64);
        modes.push(ModeSummary {
            mode: arm.mode,
            rollouts: arm.rollouts,
            deadline_s: arm.deadline_s,
            ucb: arm.ucb,
            exploration: arm.exploration,
            runs: rs.len(),
            n_scenarios: by_scenario.len(),
            mean_utility: e.mean,
            ci95: e.ci95,
            ci95_low: e.low,
            ci95_high: e.high,
            bootstrap95: e.bootstrap95,
            mean_actor_utility: ratio(sum(|r| r.actor_utility), n),
            collected_share: ratio(collected, total),
            collected_interval95: share(1, |r| r.collected as f64, |r| r.total as f64),
            success_ratio: ratio(sum(|r| f64::from(u8::from(r.success))), n),
            success_interval95: share(2, |r| f64::from(u8::from(r.success)), |_| 1.0),
            retry_ratio: ratio(sum(|r| r.retries as f64), roots),
            retry_interval95: share(3, |r| r.retries as f64, |r| r.roots as f64),
            mean_acting_s: ratio(sum(|r| r.acting_s), n),
            mean_decisions: ratio(sum(|r| r.decisions as f64), n),
        });
        let decisions = sum(|r| r.decisions as f64);
        timings.push(ModeTiming {
            mode: arm.mode,
            rollouts: arm.rollouts,
            deadline_s: arm.deadline_s,
            ucb: arm.ucb,
            exploration: arm.exploration,
            planning_s_per_decision: (decisions > 0.0).then(|| sum(|r| r.planning_s) / decisions),
            planning_s_per_run: ratio(sum(|r| r.planning_s), n),
            wall_s_per_run: ratio(sum(|r| r.wall_s), n),
        });
    }
    // Coverage is complete and every arm's rows are sorted by (scenario,
    // seed): element i of any two arms' lists is the same pair.
    let pair = |arm: Arm, versus: Arm, entry: usize| -> Paired {
        let pairs: Vec<(&Row, &Row)> = of(arm).into_iter().zip(of(versus)).collect();
        let d: Vec<f64> = pairs.iter().map(|(a, b)| a.utility - b.utility).collect();
        let by_scenario: Vec<Vec<f64>> = cluster::groups(&pairs, |p| p.0.scenario)
            .iter()
            .map(|g| g.iter().map(|(a, b)| a.utility - b.utility).collect())
            .collect();
        let e: Estimate = cluster::estimate(&by_scenario, plan.bootstrap_seed(entry));
        Paired {
            mode: arm.mode,
            rollouts: arm.rollouts,
            deadline_s: arm.deadline_s,
            ucb: arm.ucb,
            exploration: arm.exploration,
            versus: versus.mode,
            versus_ucb: versus.ucb,
            versus_exploration: versus.exploration,
            pairs: d.len(),
            n_scenarios: by_scenario.len(),
            mean_difference: e.mean,
            ci95: e.ci95,
            ci95_low: e.low,
            ci95_high: e.high,
            bootstrap95: e.bootstrap95,
            better: d.iter().filter(|&&x| x > 0.0).count(),
            worse: d.iter().filter(|&&x| x < 0.0).count(),
            same: d.iter().filter(|&&x| x == 0.0).count(),
        }
    };
    let n_arms = plan.arms.len();
    let mut paired = Vec::new();
    if plan.arms.contains(&Arm::FIRST) {
        for (k, &arm) in plan.arms.iter().enumerate().filter(|(_, a)| **a != Arm::FIRST) {
            paired.push(pair(arm, Arm::FIRST, n_arms + k));
        }
    }
    // Bootstrap seeds past those of the modes and of the pairs with first,
    // so that adding rules moves none of theirs.
    let mut paired_ucb = Vec::new();
    for (k, &arm) in plan.arms.iter().enumerate() {
        if arm.ucb != Some(Ucb::Normalised) {
            continue;
        }
        for (j, &raw) in plan.arms.iter().enumerate() {
            if raw.ucb == Some(Ucb::Raw) && raw.same_budget(&arm) {
                paired_ucb.push(pair(arm, raw, 2 * n_arms + k * n_arms + j));
            }
        }
    }
    let mut shards = shards;
    shards.sort_by(|a, b| a.shard.cmp(&b.shard));
    Ok(Summary {
        plan: PlanInfo {
            seed: plan.seed,
            scenarios: plan.scenarios,
            seeds: plan.seeds,
            runs: plan.len(),
            interval: "student-t over the scenarios' seed means".into(),
            interval_over: IntervalOver::Scenarios,
            n_scenarios: plan.scenarios,
            bootstrap_resamples: stats::RESAMPLES,
        },
        paired,
        paired_ucb,
        modes,
        timing: Timing { shards, modes: timings },
    })
}

fn ratio(a: f64, b: f64) -> f64 {
    if b > 0.0 {
        a / b
    } else {
        0.0
    }
}

/// Every run of the plan, once, and nothing else (the rows sorted).
fn check_coverage(plan: &Plan, rows: &[&Row]) -> Result<(), EvalError> {
    let want = plan.runs();
    for w in rows.windows(2) {
        if w[0].key() == w[1].key() {
            let (s, k, a) = w[0].key();
            return Err(EvalError::Merge(format!(
                "the run of scenario {s}, seed {k}, {a} is there twice"
            )));
        }
    }
    // Plan order is the rows' sort order: compare one to one.
    for (i, spec) in want.iter().enumerate() {
        let found = rows.get(i).map(|r| r.key());
        let key = (spec.scenario, spec.seed_index, spec.arm);
        if found != Some(key) {
            return Err(EvalError::Merge(format!(
                "{} runs of the plan's {} are there; the first missing is {}",
                rows.len(),
                want.len(),
                spec.what()
            )));
        }
        let r = rows[i];
        if r.scenario_seed != spec.scenario_seed || r.seed != spec.seed {
            return Err(EvalError::Merge(format!(
                "the row of {} has other seeds than the plan's (another master seed?)",
                spec.what()
            )));
        }
    }
    if rows.len() > want.len() {
        let (s, k, a) = rows[want.len()].key();
        return Err(EvalError::Merge(format!(
            "a run outside the plan: scenario {s}, seed {k}, {a}"
        )));
    }
    Ok(())
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::plan::Mode;
    use crate::row::tests::row;

    pub(crate) fn plan() -> Plan {
        Plan::new(
            9,
            4,
            3,
            &[Arm::FIRST, Arm::upom(100), Arm::upom_deadline(0.01)],
            serde_json::Value::Null,
        )
        .expect("plan")
    }

    /// Made-up rows of the whole plan: UPOM a little better than `first`.
    pub(crate) fn rows(plan: &Plan) -> Vec<Row> {
        plan.runs()
            .iter()
            .map(|s| {
                let base = (s.scenario * 7 + s.seed_index * 3) as f64 / 3.0;
                let plus = match s.arm.mode {
                    Mode::First => 0.0,
                    _ => 1.0 + (s.scenario % 2) as f64,
                };
                Row {
                    scenario_seed: s.scenario_seed,
                    seed: s.seed,
                    ..row(s.scenario, s.seed_index, s.arm, base + plus)
                }
            })
            .collect()
    }

    #[test]
    fn paired_differences_are_run_for_run() {
        let p = plan();
        let s = summarise(&p, &rows(&p), Vec::new()).expect("summary");
        assert_eq!(s.modes.len(), 3);
        assert_eq!(s.paired.len(), 2);
        let d = &s.paired[0];
        assert_eq!((d.mode, d.rollouts, d.pairs), (Mode::Upom, Some(100), 12));
        // Differences are 1 (even scenarios) and 2 (odd): mean 1.5.
        assert!((d.mean_difference - 1.5).abs() < 1e-12);
        assert_eq!((d.better, d.worse, d.same), (12, 0, 0));
        let h = d.ci95.expect("12 pairs");
        // Over the 4 scenarios (means 1, 2, 1, 2): s = 0.57735, t(3) =
        // 3.182446, half-width 0.9187 (0.3318 if the 12 runs were independent).
        assert!((h - 0.918_69).abs() < 1e-4, "{h}");
        // Unpaired, the intervals overlap: the scenarios differ far more.
        let (f, u) = (&s.modes[0], &s.modes[1]);
        assert!(u.ci95_low.expect("low") < f.ci95_high.expect("high"));
        // Seeds 0 and 2 of three succeed in the made-up rows.
        assert!((f.success_ratio - 2.0 / 3.0).abs() < 1e-12);
        assert!((f.collected_share - 2.0 / 3.0).abs() < 1e-12);
    }

    #[test]
    fn rules_pair_with_first_and_with_each_other_at_one_budget() {
        use crate::plan::Rule;
        let norm = |n| Arm::upom(n).with_rule(Rule::NORMALISED);
        let arms = [Arm::FIRST, Arm::upom(10), norm(10), Arm::upom(100), norm(100)];
        let p = Plan::new(9, 4, 3, &arms, serde_json::Value::Null).expect("plan");
        // Normalised 0.5 above raw on every pair, raw as in `rows`.
        let rs: Vec<Row> = rows(&p)
            .into_iter()
            .map(|r| match r.ucb {
                Some(Ucb::Normalised) => Row { utility: r.utility + 0.5, ..r },
                _ => r,
            })
            .collect();
        let s = summarise(&p, &rs, Vec::new()).expect("summary");
        let rules: Vec<_> = s.modes.iter().map(|m| (m.rollouts, m.ucb)).collect();
        assert_eq!(
            rules,
            [
                (None, None),
                (Some(10), Some(Ucb::Raw)),
                (Some(10), Some(Ucb::Normalised)),
                (Some(100), Some(Ucb::Raw)),
                (Some(100), Some(Ucb::Normalised))
            ]
        );
        assert_eq!(s.modes[2].exploration, Some(upom::NORMALISED_EXPLORATION));
        assert_eq!(s.paired.len(), 4, "every UPOM arm against first");
        assert!(s.paired.iter().all(|d| d.versus == Mode::First && d.versus_ucb.is_none()));
        assert_eq!(s.paired_ucb.len(), 2, "normalised against raw, once per budget");
        for (d, n) in s.paired_ucb.iter().zip([10, 100]) {
            assert_eq!(
                (d.rollouts, d.ucb, d.versus_ucb),
                (Some(n), Some(Ucb::Normalised), Some(Ucb::Raw))
            );
            assert_eq!(d.versus_arm(), Arm::upom(n));
            assert_eq!(d.arm(), norm(n));
            assert!((d.mean_difference - 0.5).abs() < 1e-12);
            assert_eq!((d.better, d.worse, d.same, d.pairs), (12, 0, 0, 12));
            assert!(d.ci95.is_some_and(|h| h < 1e-9), "a constant difference");
        }
        // The entries of the raw arms do not move when normalised arms join.
        let raw_only = Plan::new(
            9,
            4,
            3,
            &[Arm::FIRST, Arm::upom(10), Arm::upom(100)],
            serde_json::Value::Null,
        )
        .expect("plan");
        let r = summarise(&raw_only, &rows(&raw_only), Vec::new()).expect("raw only");
        assert!(r.paired_ucb.is_empty());
        assert_eq!(r.modes[1].mean_utility, s.modes[1].mean_utility);
        let f = &s.modes[0];
        // Every scenario succeeds in 2 of its 3 seeds: resampling whole
        // scenarios cannot move the ratio (Wilson over 12 runs: [0.39, 0.86]).
        let [lo, hi] = f.success_interval95.expect("twelve runs");
        assert!((lo - 2.0 / 3.0).abs() < 1e-12 && (hi - 2.0 / 3.0).abs() < 1e-12, "{lo} {hi}");
        // Retries are scenario % 3 over one root a run: 0, 1, 2, 0.
        assert!((f.retry_ratio - 0.75).abs() < 1e-12);
        let [lo, hi] = f.retry_interval95.expect("twelve runs");
        assert!(lo < 0.75 && 0.75 < hi && lo >= 0.0, "{lo} {hi}");
    }

    /// Rows whose scenario decides most of the utility (seeds differ by a
    /// little noise), UPOM 1 + scenario % 3 above first.
    fn correlated(plan: &Plan) -> Vec<Row> {
        plan.runs()
            .iter()
            .map(|s| {
                let base = [12.0, 40.0, 3.0, 25.0, 31.0, 8.0][s.scenario];
                let noise = [0.7, -0.4, 0.2, -0.5][s.seed_index] * (1.0 + s.scenario as f64 / 5.0);
                let plus = match s.arm.mode {
                    Mode::First => 0.0,
                    _ => 1.0 + (s.scenario % 3) as f64 + 0.3 * noise,
                };
                Row {
                    scenario_seed: s.scenario_seed,
                    seed: s.seed,
                    ..row(s.scenario, s.seed_index, s.arm, base + noise + plus)
                }
            })
            .collect()
    }

    #[test]
    fn intervals_are_over_scenarios_not_runs() {
        let p = Plan::new(9, 6, 4, &[Arm::FIRST, Arm::upom(100)], serde_json::Value::Null)
            .expect("plan");
        let rs = correlated(&p);
        let s = summarise(&p, &rs, Vec::new()).expect("summary");
        // By hand: the t interval of the six scenarios' means, t(5) = 2.570582.
        let t_of_means = |arm: Arm| -> (f64, f64, f64) {
            let means: Vec<f64> = (0..6)
                .map(|k| {
                    let u: Vec<f64> = rs
                        .iter()
                        .filter(|r| r.scenario == k && r.arm() == arm)
                        .map(|r| r.utility)
                        .collect();
                    u.iter().sum::<f64>() / u.len() as f64
                })
                .collect();
            let m = means.iter().sum::<f64>() / 6.0;
            let sd = (means.iter().map(|x| (x - m).powi(2)).sum::<f64>() / 5.0).sqrt();
            let per_run: Vec<f64> =
                rs.iter().filter(|r| r.arm() == arm).map(|r| r.utility).collect();
            (m, 2.570_582 * sd / 6f64.sqrt(), stats::t_half_width(&per_run).expect("24 runs"))
        };
        for (k, arm) in [Arm::FIRST, Arm::upom(100)].into_iter().enumerate() {
            let (m, h, per_run) = t_of_means(arm);
            let e = &s.modes[k];
            assert!((e.mean_utility - m).abs() < 1e-9, "{arm}: mean {} vs {m}", e.mean_utility);
            let got = e.ci95.expect("six scenarios");
            assert!((got - h).abs() < 1e-5, "{arm}: half-width {got}, over scenarios {h}");
            assert!(got > 1.5 * per_run, "{arm}: {got} is not wider than per run {per_run}");
            assert!((e.ci95_low.expect("low") - (m - h)).abs() < 1e-5);
        }
        // Paired: the t interval of the scenarios' mean differences.
        let diffs: Vec<f64> = (0..6)
            .map(|k| {
                let of = |arm: Arm| -> f64 {
                    rs.iter()
                        .filter(|r| r.scenario == k && r.arm() == arm)
                        .map(|r| r.utility)
                        .sum::<f64>()
                        / 4.0
                };
                of(Arm::upom(100)) - of(Arm::FIRST)
            })
            .collect();
        let m = diffs.iter().sum::<f64>() / 6.0;
        let sd = (diffs.iter().map(|x| (x - m).powi(2)).sum::<f64>() / 5.0).sqrt();
        let d = &s.paired[0];
        assert!((d.mean_difference - m).abs() < 1e-9);
        let got = d.ci95.expect("six scenarios");
        assert!((got - 2.570_582 * sd / 6f64.sqrt()).abs() < 1e-5, "paired half-width {got}");
        let [lo, hi] = d.bootstrap95.expect("bootstrap");
        assert!(lo < m && m < hi && lo > 0.5 && hi < 3.5, "cluster bootstrap [{lo}, {hi}]");
    }

    #[test]
    fn missing_and_doubled_runs_are_refused() {
        let p = plan();
        let mut r = rows(&p);
        r.pop();
        assert!(summarise(&p, &r, Vec::new()).is_err());
        let mut r = rows(&p);
        r.push(r[0].clone());
        assert!(summarise(&p, &r, Vec::new()).is_err());
        let mut r = rows(&p);
        r[5].seed ^= 1;
        assert!(summarise(&p, &r, Vec::new()).is_err());
    }

    #[test]
    fn row_order_does_not_move_a_bit() {
        let p = plan();
        let mut r = rows(&p);
        let a = serde_json::to_string(&summarise(&p, &r, Vec::new()).expect("a")).expect("json");
        r.reverse();
        r.swap(1, 7);
        let b = serde_json::to_string(&summarise(&p, &r, Vec::new()).expect("b")).expect("json");
        assert_eq!(a, b);
    }
}
