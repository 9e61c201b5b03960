//! The summary of an evaluation: per arm, per pair of arms, and apart the
//! wall-clock figures.

use crate::error::EvalError;
use crate::plan::{Arm, Mode, Plan};
use crate::row::Row;
use crate::stats::{self, Estimate};
use serde::{Deserialize, Serialize};
use upom::Ucb;

/// What an evaluation found.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// What was run.
    pub plan: PlanInfo,
    /// One entry per arm, in arm order.
    pub modes: Vec<ModeSummary>,
    /// Every other arm against RAE alone, run for run.
    pub paired: Vec<Paired>,
    /// Normalised UCB against raw UCB at the same budget, run for run (one
    /// entry per normalised arm and raw arm of a budget).
    #[serde(default)]
    pub paired_ucb: Vec<Paired>,
    /// Wall-clock figures: they differ from run to run, and between a
    /// sharded and an unsharded evaluation.
    pub timing: Timing,
}

/// The plan behind a summary.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlanInfo {
    /// The master seed.
    pub seed: u64,
    /// Generated scenarios.
    pub scenarios: usize,
    /// Seeds per scenario.
    pub seeds: usize,
    /// Runs in all.
    pub runs: usize,
    /// How `ci95` is computed.
    pub interval: String,
    /// Resamples of `bootstrap95`.
    pub bootstrap_resamples: usize,
}

/// One arm over every (scenario, seed) pair.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModeSummary {
    /// `first`, `random` or `upom`.
    pub mode: Mode,
    /// Rollouts per decision (none without planning or by deadline).
    pub rollouts: Option<u32>,
    /// Deadline per decision, s (its figures hang on the machine).
    pub deadline_s: Option<f64>,
    /// UPOM's UCB rule, `raw` or `normalised` (none without planning).
    pub ucb: Option<Ucb>,
    /// UPOM's exploration constant, on the rule's scale.
    pub exploration: Option<f64>,
    /// Runs.
    pub runs: usize,
    /// Mean utility.
    pub mean_utility: f64,
    /// Half-width of the 95 % t interval of the mean utility.
    pub ci95: Option<f64>,
    /// The t interval's lower end.
    pub ci95_low: Option<f64>,
    /// The t interval's upper end.
    pub ci95_high: Option<f64>,
    /// The seeded percentile bootstrap interval of the mean utility.
    pub bootstrap95: Option<[f64; 2]>,
    /// Tools collected over tools there were to collect, all runs pooled.
    pub collected_share: f64,
    /// Share of runs whose root task ended in success.
    pub success_ratio: f64,
    /// The 95 % Wilson score interval of `success_ratio`.
    pub success_interval95: Option<[f64; 2]>,
    /// Retries per root task.
    pub retry_ratio: f64,
    /// The 95 % t interval of `retry_ratio` (a ratio of sums over runs:
    /// delta method), its lower end clamped at 0.
    pub retry_interval95: Option<[f64; 2]>,
    /// Mean acting time (simulated), s.
    pub mean_acting_s: f64,
    /// Mean decisions between several instances per run.
    pub mean_decisions: f64,
}

/// One arm minus RAE alone on the same scenario and seed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Paired {
    /// The arm's mode.
    pub mode: Mode,
    /// Its rollouts.
    pub rollouts: Option<u32>,
    /// Its deadline, s.
    pub deadline_s: Option<f64>,
    /// Its UCB rule.
    pub ucb: Option<Ucb>,
    /// Its exploration constant.
    pub exploration: Option<f64>,
    /// The mode of the arm it is compared with (`first`, or `upom` at the
    /// same budget under another rule).
    pub versus: Mode,
    /// That arm's UCB rule (none for `first`).
    pub versus_ucb: Option<Ucb>,
    /// That arm's exploration constant.
    pub versus_exploration: Option<f64>,
    /// Pairs.
    pub pairs: usize,
    /// Mean utility difference (this arm minus `versus`).
    pub mean_difference: f64,
    /// Half-width of its 95 % t interval.
    pub ci95: Option<f64>,
    /// The interval's lower end.
    pub ci95_low: Option<f64>,
    /// The interval's upper end.
    pub ci95_high: Option<f64>,
    /// The seeded percentile bootstrap interval of the difference.
    pub bootstrap95: Option<[f64; 2]>,
    /// Pairs where this arm did better.
    pub better: usize,
    /// Pairs where it did worse.
    pub worse: usize,
    /// Pairs with the same utility.
    pub same: usize,
}

/// The wall-clock figures.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Timing {
    /// The shares the rows came from.
    pub shards: Vec<ShardTiming>,
    /// Per arm.
    pub modes: Vec<ModeTiming>,
}

/// One share as it ran.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ShardTiming {
    /// `K/N`.
    pub shard: String,
    /// Runs in it.
    pub runs: usize,
    /// Threads it ran on.
    pub jobs: usize,
    /// Its wall time, s.
    pub wall_s: f64,
}

/// One arm's wall-clock figures.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModeTiming {
    /// The mode.
    pub mode: Mode,
    /// Its rollouts.
    pub rollouts: Option<u32>,
    /// Its deadline, s.
    pub deadline_s: Option<f64>,
    /// Its UCB rule.
    pub ucb: Option<Ucb>,
    /// Its exploration constant.
    pub exploration: Option<f64>,
    /// Planner wall time per decision, s (none without decisions).
    pub planning_s_per_decision: Option<f64>,
    /// Mean planner wall time per run, s.
    pub planning_s_per_run: f64,
    /// Mean wall time per run, s.
    pub wall_s_per_run: f64,
}

impl Summary {
    /// What must agree between any two evaluations of one plan (sharded
    /// or not, on any machine): everything but the timing and the arms by
    /// deadline, whose results hang on the wall clock.
    pub fn comparable(&self) -> Summary {
        Summary {
            plan: self.plan.clone(),
            modes: self.modes.iter().filter(|m| m.deadline_s.is_none()).cloned().collect(),
            paired: self.paired.iter().filter(|p| p.deadline_s.is_none()).cloned().collect(),
            paired_ucb: self
                .paired_ucb
                .iter()
                .filter(|p| p.deadline_s.is_none())
                .cloned()
                .collect(),
            timing: Timing { shards: Vec::new(), modes: Vec::new() },
        }
    }

    /// The entry of an arm, if it was run.
    pub fn mode(&self, arm: Arm) -> Option<&ModeSummary> {
        self.modes.iter().find(|m| m.arm() == arm)
    }
}

impl ModeSummary {
    /// The arm it summarises.
    pub fn arm(&self) -> Arm {
        Arm {
            mode: self.mode,
            rollouts: self.rollouts,
            deadline_s: self.deadline_s,
            ucb: self.ucb,
            exploration: self.exploration,
        }
    }
}

impl Paired {
    /// The arm compared.
    pub fn arm(&self) -> Arm {
        Arm {
            mode: self.mode,
            rollouts: self.rollouts,
            deadline_s: self.deadline_s,
            ucb: self.ucb,
            exploration: self.exploration,
        }
    }

    /// The arm it is compared with.
    pub fn versus_arm(&self) -> Arm {
        match self.versus {
            Mode::Upom => {
                Arm { ucb: self.versus_ucb, exploration: self.versus_exploration, ..self.arm() }
            }
            Mode::First => Arm::FIRST,
            Mode::Random => Arm::RANDOM,
        }
    }
}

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
        let u: Vec<f64> = rs.iter().map(|r| r.utility).collect();
        let e = stats::estimate(&u, plan.bootstrap_seed(k));
        let n = rs.len() as f64;
        let sum = |f: fn(&Row) -> f64| rs.iter().map(|r| f(r)).sum::<f64>();
        let (collected, total) = (sum(|r| r.collected as f64), sum(|r| r.total as f64));
        let roots = sum(|r| r.roots as f64);
        modes.push(ModeSummary {
            mode: arm.mode,
            rollouts: arm.rollouts,
            deadline_s: arm.deadline_s,
            ucb: arm.ucb,
            exploration: arm.exploration,
            runs: rs.len(),
            mean_utility: e.mean,
            ci95: e.ci95,
            ci95_low: e.low,
            ci95_high: e.high,
            bootstrap95: e.bootstrap95,
            collected_share: ratio(collected, total),
            success_ratio: ratio(sum(|r| f64::from(u8::from(r.success))), n),
            success_interval95: stats::wilson(rs.iter().filter(|r| r.success).count(), rs.len()),
            retry_ratio: ratio(sum(|r| r.retries as f64), roots),
            retry_interval95: stats::ratio_interval(
                &rs.iter().map(|r| (r.retries as f64, r.roots as f64)).collect::<Vec<_>>(),
            ),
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
        let d: Vec<f64> =
            of(arm).iter().zip(&of(versus)).map(|(a, b)| a.utility - b.utility).collect();
        let e: Estimate = stats::estimate(&d, plan.bootstrap_seed(entry));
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
            interval: "student-t".into(),
            bootstrap_resamples: stats::RESAMPLES,
        },
        modes,
        paired,
        paired_ucb,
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
    use crate::row::tests::row;
    use mobipick::generate::GeneratorSettings;

    pub(crate) fn plan() -> Plan {
        Plan::new(
            9,
            4,
            3,
            &[Arm::FIRST, Arm::upom(100), Arm::upom_deadline(0.01)],
            GeneratorSettings::default(),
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
        // s = 0.5222 over 12 pairs, t(11) = 2.2010: half-width 0.3318.
        assert!((h - 0.331_8).abs() < 1e-3, "{h}");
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
        let p = Plan::new(9, 4, 3, &arms, GeneratorSettings::default()).expect("plan");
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
            GeneratorSettings::default(),
        )
        .expect("plan");
        let r = summarise(&raw_only, &rows(&raw_only), Vec::new()).expect("raw only");
        assert!(r.paired_ucb.is_empty());
        assert_eq!(r.modes[1].mean_utility, s.modes[1].mean_utility);
        let f = &s.modes[0];
        let [lo, hi] = f.success_interval95.expect("twelve runs");
        assert!(lo < f.success_ratio && f.success_ratio < hi && lo > 0.3 && hi < 0.95);
        // Retries are scenario % 3 over one root a run: 0, 1, 2, 0.
        assert!((f.retry_ratio - 0.75).abs() < 1e-12);
        let [lo, hi] = f.retry_interval95.expect("twelve runs");
        assert!(lo < 0.75 && 0.75 < hi && lo >= 0.0, "{lo} {hi}");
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
