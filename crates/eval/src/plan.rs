//! The evaluation plan: which runs there are, in which order, with which
//! seeds, and which of them a shard runs.

use crate::error::EvalError;
use serde::{Deserialize, Serialize};
use std::cmp::Ordering;
use std::fmt;
use std::str::FromStr;
use upom::Ucb;

/// Most shards a plan may be split into.
pub const MAX_SHARDS: usize = 100_000;

/// How the actor chooses between applicable instances.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Mode {
    /// The first applicable instance: RAE alone.
    First,
    /// A random applicable instance.
    Random,
    /// UPOM chooses (the CLI's `planner`).
    #[serde(alias = "planner")]
    Upom,
    /// A learned policy chooses (`rae eval --policy MODEL`).
    Learned,
}

impl Mode {
    /// Its name in rows and summaries.
    pub fn name(self) -> &'static str {
        match self {
            Mode::First => "first",
            Mode::Random => "random",
            Mode::Upom => "upom",
            Mode::Learned => "learned",
        }
    }
}

impl fmt::Display for Mode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Mode {
    type Err = EvalError;

    fn from_str(s: &str) -> Result<Mode, EvalError> {
        match s {
            "first" => Ok(Mode::First),
            "random" => Ok(Mode::Random),
            "upom" | "planner" => Ok(Mode::Upom),
            "learned" => Ok(Mode::Learned),
            _ => Err(EvalError::Plan(format!(
                "unknown mode `{s}`: expected first, random, upom (or planner) or learned"
            ))),
        }
    }
}

/// The raw rule's exploration constant in evaluations: the shipped
/// scenario files' C = 15, on the scale of their utilities (tens). The
/// generator writes the planner's default C = 2 (the reference's) into
/// every scenario; an evaluation's arm sets its own rule and constant.
pub const RAW_EXPLORATION: f64 = 15.0;

/// Largest exploration constant an arm may name (as `planner.exploration`
/// in scenario files).
pub const MAX_EXPLORATION: f64 = 1e6;

/// How UPOM's UCB1 takes Q, and the constant C it is used with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rule {
    /// Q raw or normalised by the utility range seen.
    pub ucb: Ucb,
    /// C, on the rule's scale.
    pub exploration: f64,
}

impl Rule {
    /// The raw rule at the shipped files' C ([`RAW_EXPLORATION`]).
    pub const RAW: Rule = Rule { ucb: Ucb::Raw, exploration: RAW_EXPLORATION };
    /// The normalised rule at UCB1's own sqrt 2.
    pub const NORMALISED: Rule =
        Rule { ucb: Ucb::Normalised, exploration: upom::NORMALISED_EXPLORATION };

    /// `rule` at its evaluation constant: 15 for raw, sqrt 2 for normalised.
    pub fn of(ucb: Ucb) -> Rule {
        match ucb {
            Ucb::Raw => Rule::RAW,
            Ucb::Normalised => Rule::NORMALISED,
        }
    }
}

/// The name of a rule in rows, summaries and flags.
pub fn ucb_name(ucb: Ucb) -> &'static str {
    match ucb {
        Ucb::Raw => "raw",
        Ucb::Normalised => "normalised",
    }
}

/// A rule by its name (`raw`, `normalised`; `normalized` too).
pub fn parse_ucb(s: &str) -> Result<Ucb, EvalError> {
    match s {
        "raw" => Ok(Ucb::Raw),
        "normalised" | "normalized" => Ok(Ucb::Normalised),
        _ => Err(EvalError::Plan(format!("unknown UCB rule `{s}`: expected raw or normalised"))),
    }
}

impl FromStr for Rule {
    type Err = EvalError;

    /// `raw`, `normalised`, or either with its constant: `raw:2`.
    fn from_str(s: &str) -> Result<Rule, EvalError> {
        let (name, c) = match s.split_once(':') {
            Some((n, c)) => (n.trim(), Some(c.trim())),
            None => (s.trim(), None),
        };
        let mut rule = Rule::of(parse_ucb(name)?);
        if let Some(c) = c {
            rule.exploration =
                c.parse().ok().filter(|c: &f64| rule_constant_ok(*c)).ok_or_else(|| {
                    EvalError::Plan(format!(
                        "UCB rule `{s}`: the constant must be a number in [0, {MAX_EXPLORATION}]"
                    ))
                })?;
        }
        Ok(rule)
    }
}

impl fmt::Display for Rule {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} C={}", ucb_name(self.ucb), short(self.exploration))
    }
}

/// A constant in three significant digits at most (sqrt 2 as 1.41).
fn short(x: f64) -> String {
    let s = format!("{x:.2}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

fn rule_constant_ok(c: f64) -> bool {
    c.is_finite() && (0.0..=MAX_EXPLORATION).contains(&c)
}

/// One way of acting: a mode and, for UPOM, its budget per decision and
/// its UCB rule.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Arm {
    /// The mode.
    pub mode: Mode,
    /// Rollouts per decision (UPOM by rollouts only).
    pub rollouts: Option<u32>,
    /// Wall-clock planning deadline per decision, s (UPOM by deadline
    /// only: its results depend on the machine and are not reproducible).
    pub deadline_s: Option<f64>,
    /// UPOM's UCB rule (none without planning).
    #[serde(default)]
    pub ucb: Option<Ucb>,
    /// UPOM's exploration constant C, on the rule's scale.
    #[serde(default)]
    pub exploration: Option<f64>,
}

impl Arm {
    /// RAE alone.
    pub const FIRST: Arm =
        Arm { mode: Mode::First, rollouts: None, deadline_s: None, ucb: None, exploration: None };
    /// A random applicable instance.
    pub const RANDOM: Arm =
        Arm { mode: Mode::Random, rollouts: None, deadline_s: None, ucb: None, exploration: None };
    /// A learned policy (the model is the runner's, not the plan's).
    pub const LEARNED: Arm =
        Arm { mode: Mode::Learned, rollouts: None, deadline_s: None, ucb: None, exploration: None };

    /// UPOM at `n` rollouts per decision, raw UCB at [`RAW_EXPLORATION`].
    pub fn upom(n: u32) -> Arm {
        Arm { rollouts: Some(n), ..Arm::planned(Rule::RAW) }
    }

    /// UPOM until a deadline of `s` seconds per decision, raw UCB.
    pub fn upom_deadline(s: f64) -> Arm {
        Arm { deadline_s: Some(s), ..Arm::planned(Rule::RAW) }
    }

    fn planned(rule: Rule) -> Arm {
        Arm {
            mode: Mode::Upom,
            rollouts: None,
            deadline_s: None,
            ucb: Some(rule.ucb),
            exploration: Some(rule.exploration),
        }
    }

    /// This arm under `rule` (UPOM only: other modes do not plan).
    pub fn with_rule(self, rule: Rule) -> Arm {
        match self.mode {
            Mode::Upom => Arm { ucb: Some(rule.ucb), exploration: Some(rule.exploration), ..self },
            Mode::First | Mode::Random | Mode::Learned => self,
        }
    }

    /// Its UCB rule, if it plans.
    pub fn rule(&self) -> Option<Rule> {
        Some(Rule { ucb: self.ucb?, exploration: self.exploration? })
    }

    /// Whether its results hang on the wall clock.
    pub fn by_deadline(&self) -> bool {
        self.deadline_s.is_some()
    }

    /// Whether `other` plans with the same budget (rollouts or deadline).
    pub fn same_budget(&self, other: &Arm) -> bool {
        self.mode == other.mode
            && self.rollouts == other.rollouts
            && self.deadline_s == other.deadline_s
    }

    /// The total order of arms in rows and summaries: mode, then rollouts,
    /// then deadlines (positive floats order as their bits), then the rule
    /// (raw first) and its constant.
    fn key(&self) -> (Mode, bool, u32, u64, u8, u64) {
        (
            self.mode,
            self.deadline_s.is_some(),
            self.rollouts.unwrap_or(0),
            self.deadline_s.map_or(0, f64::to_bits),
            self.ucb.map_or(0, |u| match u {
                Ucb::Raw => 1,
                Ucb::Normalised => 2,
            }),
            self.exploration.map_or(0, f64::to_bits),
        )
    }

    fn check(&self) -> Result<(), EvalError> {
        let ok = match self.mode {
            Mode::First | Mode::Random | Mode::Learned => {
                self.rollouts.is_none()
                    && self.deadline_s.is_none()
                    && self.ucb.is_none()
                    && self.exploration.is_none()
            }
            Mode::Upom => {
                let budget = match (self.rollouts, self.deadline_s) {
                    (Some(n), None) => (1..=upom::MAX_ROLLOUTS).contains(&n),
                    (None, Some(d)) => d > 0.0 && d <= upom::MAX_DEADLINE_S,
                    _ => false,
                };
                budget && self.ucb.is_some() && self.exploration.is_some_and(rule_constant_ok)
            }
        };
        if ok {
            Ok(())
        } else {
            Err(EvalError::Plan(format!("{self}: not a valid mode, budget and UCB rule")))
        }
    }
}

impl Eq for Arm {}

impl PartialOrd for Arm {
    fn partial_cmp(&self, other: &Arm) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Arm {
    fn cmp(&self, other: &Arm) -> Ordering {
        self.key().cmp(&other.key())
    }
}

impl fmt::Display for Arm {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.rollouts, self.deadline_s) {
            (Some(n), _) => write!(f, "{} {n}", self.mode)?,
            (None, Some(d)) => write!(f, "{} {d}s", self.mode)?,
            (None, None) => write!(f, "{}", self.mode)?,
        }
        match (self.ucb, self.exploration) {
            (Some(u), Some(c)) => write!(f, " {}", Rule { ucb: u, exploration: c }),
            (Some(u), None) => write!(f, " {}", ucb_name(u)),
            _ => Ok(()),
        }
    }
}

/// Which share of a plan a process runs: number `index` (1-based) of `count`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub struct Shard {
    /// Which share, 1..=count.
    pub index: usize,
    /// How many shares.
    pub count: usize,
}

impl Shard {
    /// The whole plan.
    pub const ALL: Shard = Shard { index: 1, count: 1 };

    /// Shard `index` of `count`, checked.
    pub fn new(index: usize, count: usize) -> Result<Shard, EvalError> {
        if !(1..=MAX_SHARDS).contains(&count) {
            return Err(EvalError::Plan(format!(
                "--shard {index}/{count}: the count must be in 1..={MAX_SHARDS}"
            )));
        }
        if !(1..=count).contains(&index) {
            return Err(EvalError::Plan(format!(
                "--shard {index}/{count}: K must be in 1..={count} (shards count from 1)"
            )));
        }
        Ok(Shard { index, count })
    }

    /// Whether the pair unit `unit` (scenario * seeds + seed) is this shard's.
    pub fn holds(&self, unit: usize) -> bool {
        unit % self.count == self.index - 1
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = EvalError;

    fn from_str(s: &str) -> Result<Shard, EvalError> {
        let bad = || EvalError::Plan(format!("--shard `{s}`: expected K/N, e.g. 1/4"));
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let k = k.trim().parse().map_err(|_| bad())?;
        let n = n.trim().parse().map_err(|_| bad())?;
        Shard::new(k, n)
    }
}

/// Everything an evaluation runs: every arm on every (scenario, seed) pair.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Plan {
    /// The master seed every scenario and run seed derives from.
    pub seed: u64,
    /// Generated scenarios.
    pub scenarios: usize,
    /// Seeds per scenario.
    pub seeds: usize,
    /// The arms, sorted, without repeats.
    pub arms: Vec<Arm>,
    /// What the scenarios are made from, as the runner of the plan reads
    /// it (Mobipick's generator settings; `null` for a benchmark domain's
    /// problem files): kept with the plan so that shares and their merge
    /// agree on it, and never read here.
    pub generator: serde_json::Value,
}

/// Most runs one plan holds (scenarios x seeds x modes): the plan, its rows
/// and its summary are held in memory (about 200 bytes a run), and even
/// runs without planning take some 10 ms each, so a million is hours of work.
pub const MAX_RUNS: usize = 1_000_000;

/// One run of a plan.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunSpec {
    /// The scenario's index.
    pub scenario: usize,
    /// Its generator seed.
    pub scenario_seed: u64,
    /// The seed's index within the scenario.
    pub seed_index: usize,
    /// The run's seed (the same for every arm: runs pair up).
    pub seed: u64,
    /// How it acts.
    pub arm: Arm,
}

impl RunSpec {
    /// A short name for messages.
    pub fn what(&self) -> String {
        format!(
            "scenario {} (generator seed {}), seed {}, {}",
            self.scenario, self.scenario_seed, self.seed, self.arm
        )
    }
}

/// Domain-separation tags of the derived seeds.
mod tag {
    pub const SCENARIO: u64 = 1;
    pub const RUN: u64 = 2;
    pub const BOOTSTRAP: u64 = 3;
}

/// SplitMix64's finaliser: a bijection that scatters nearby inputs.
pub(crate) fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A seed derived from the master seed, a tag and two indices.
pub(crate) fn derive(master: u64, tag: u64, a: u64, b: u64) -> u64 {
    mix(mix(mix(master ^ mix(tag)) ^ a) ^ b.rotate_left(32))
}

impl Plan {
    /// A checked plan (arms sorted and deduplicated).
    pub fn new(
        seed: u64,
        scenarios: usize,
        seeds: usize,
        arms: &[Arm],
        generator: serde_json::Value,
    ) -> Result<Plan, EvalError> {
        if scenarios == 0 || seeds == 0 {
            return Err(EvalError::Plan("an evaluation needs a scenario and a seed".into()));
        }
        for a in arms {
            a.check()?;
        }
        let mut arms = arms.to_vec();
        arms.sort();
        arms.dedup();
        if arms.is_empty() {
            return Err(EvalError::Plan("an evaluation needs a mode".into()));
        }
        let runs = scenarios.checked_mul(seeds).and_then(|n| n.checked_mul(arms.len()));
        if runs.is_none_or(|n| n > MAX_RUNS) {
            return Err(EvalError::Plan(format!(
                "{scenarios} scenarios x {seeds} seeds x {} modes is more than {MAX_RUNS} runs, the most one evaluation holds (shard a larger one over several evaluations with --seed)",
                arms.len()
            )));
        }
        Ok(Plan { seed, scenarios, seeds, arms, generator })
    }

    /// How many runs the plan holds.
    pub fn len(&self) -> usize {
        self.scenarios * self.seeds * self.arms.len()
    }

    /// Whether it holds none (never, for a checked plan).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The generator seed of scenario `index`.
    pub fn scenario_seed(&self, index: usize) -> u64 {
        derive(self.seed, tag::SCENARIO, index as u64, 0)
    }

    /// The run seed of seed `k` of scenario `index`.
    pub fn run_seed(&self, index: usize, k: usize) -> u64 {
        derive(self.seed, tag::RUN, index as u64, k as u64)
    }

    /// The bootstrap seed of the summary entry `entry`.
    pub fn bootstrap_seed(&self, entry: usize) -> u64 {
        derive(self.seed, tag::BOOTSTRAP, entry as u64, 0)
    }

    /// Every run, in plan order: scenario, then seed, then arm.
    pub fn runs(&self) -> Vec<RunSpec> {
        self.share(Shard::ALL)
    }

    /// The runs of `shard`, in plan order: every arm of (scenario, seed)
    /// pair unit `u = scenario * seeds + seed` goes to shard `u mod N`, so
    /// that pairs stay together and each shard gets every arm.
    pub fn share(&self, shard: Shard) -> Vec<RunSpec> {
        let mut out = Vec::new();
        for scenario in 0..self.scenarios {
            let scenario_seed = self.scenario_seed(scenario);
            for seed_index in 0..self.seeds {
                if !shard.holds(scenario * self.seeds + seed_index) {
                    continue;
                }
                let seed = self.run_seed(scenario, seed_index);
                for &arm in &self.arms {
                    out.push(RunSpec { scenario, scenario_seed, seed_index, seed, arm });
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_plan_past_the_run_limit_is_refused_before_anything_is_held() {
        let arms = [Arm::FIRST, Arm::RANDOM];
        let g = serde_json::Value::Null;
        let e = Plan::new(1, 1_000_000, 1_000_000, &arms, g.clone()).expect_err("10^12 runs");
        assert!(e.to_string().contains("more than 1000000 runs"), "{e}");
        assert!(Plan::new(1, usize::MAX, 2, &arms, g.clone()).is_err(), "no overflow");
        Plan::new(1, 1_000, 500, &arms, g).expect("a million runs is the limit");
    }

    fn plan() -> Plan {
        let arms = [Arm::upom(100), Arm::FIRST, Arm::RANDOM, Arm::upom(10), Arm::FIRST];
        Plan::new(7, 5, 3, &arms, serde_json::Value::Null).expect("a valid plan")
    }

    #[test]
    fn arms_are_sorted_and_deduplicated() {
        let p = plan();
        assert_eq!(p.arms, vec![Arm::FIRST, Arm::RANDOM, Arm::upom(10), Arm::upom(100)]);
        assert_eq!(p.len(), 5 * 3 * 4);
    }

    #[test]
    fn shards_partition_the_plan_in_order() {
        let p = plan();
        let all = p.runs();
        let mut joined: Vec<RunSpec> = Vec::new();
        for k in 1..=4 {
            let share = p.share(Shard::new(k, 4).expect("shard"));
            assert!(!share.is_empty());
            joined.extend(share);
        }
        let key = |r: &RunSpec| (r.scenario, r.seed_index, r.arm);
        joined.sort_by_key(key);
        assert_eq!(joined, all, "the shards hold every run once");
    }

    #[test]
    fn seeds_are_fixed_by_the_master_seed() {
        let p = plan();
        assert_eq!(p.runs(), plan().runs());
        let q = Plan { seed: 8, ..plan() };
        assert_ne!(p.scenario_seed(0), q.scenario_seed(0));
        assert_ne!(p.run_seed(0, 0), p.run_seed(0, 1));
        assert_ne!(p.run_seed(0, 1), p.run_seed(1, 0));
    }

    #[test]
    fn rules_parse_order_and_check() {
        assert_eq!("raw".parse::<Rule>().expect("raw"), Rule::RAW);
        assert_eq!("normalised".parse::<Rule>().expect("n"), Rule::NORMALISED);
        assert_eq!("normalized".parse::<Rule>().expect("n").ucb, Ucb::Normalised);
        let r: Rule = "raw:2".parse().expect("raw:2");
        assert_eq!((r.ucb, r.exploration), (Ucb::Raw, 2.0));
        for bad in ["ucb1", "raw:", "raw:-1", "raw:inf", "normalised:x", "raw:2e6"] {
            assert!(bad.parse::<Rule>().is_err(), "{bad}");
        }
        assert_eq!(Rule::NORMALISED.to_string(), "normalised C=1.41");
        assert_eq!(Arm::upom(100).to_string(), "upom 100 raw C=15");
        // Within a budget raw comes first; budgets before rules.
        let n = |k| Arm::upom(k).with_rule(Rule::NORMALISED);
        let arms = [n(1000), Arm::upom(1000), n(100), Arm::upom(100), Arm::FIRST];
        let p = Plan::new(1, 1, 1, &arms, serde_json::Value::Null).expect("plan");
        assert_eq!(p.arms, vec![Arm::FIRST, Arm::upom(100), n(100), Arm::upom(1000), n(1000)]);
        assert!(n(100).same_budget(&Arm::upom(100)) && !n(100).same_budget(&n(1000)));
        // Rules are UPOM's: first keeps none, and UPOM needs one.
        assert_eq!(Arm::FIRST.with_rule(Rule::NORMALISED), Arm::FIRST);
        let ruleless = Arm { ucb: None, ..Arm::upom(10) };
        assert!(Plan::new(1, 1, 1, &[ruleless], serde_json::Value::Null).is_err());
        let first_with = Arm { ucb: Some(Ucb::Raw), ..Arm::FIRST };
        assert!(Plan::new(1, 1, 1, &[first_with], serde_json::Value::Null).is_err());
        // A plan written before rules existed reads with none (and is refused by check).
        let old: Arm =
            serde_json::from_str(r#"{"mode":"first","rollouts":null,"deadline_s":null}"#)
                .expect("an old arm");
        assert_eq!(old, Arm::FIRST);
    }

    #[test]
    fn bad_shards_and_modes_are_refused() {
        assert!("5/4".parse::<Shard>().is_err());
        assert!("0/4".parse::<Shard>().is_err());
        assert!("1/0".parse::<Shard>().is_err());
        assert!("x".parse::<Shard>().is_err());
        assert_eq!("2/4".parse::<Shard>().expect("2/4"), Shard { index: 2, count: 4 });
        assert!("best".parse::<Mode>().is_err());
        assert_eq!("planner".parse::<Mode>().expect("planner"), Mode::Upom);
        assert!(Plan::new(1, 1, 1, &[Arm::upom(0)], serde_json::Value::Null).is_err());
        assert!(Plan::new(1, 0, 1, &[Arm::FIRST], serde_json::Value::Null).is_err());
    }
}
