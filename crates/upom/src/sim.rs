//! The planner's live driver: past the record, choices follow the tree
//! (untried first, then UCB1) and commands are sampled from their models.

use crate::settings::{DepthCut, Expansion, OutcomeKeys, Ties, Ucb};
use crate::tree::{Tree, NONE};
use opmodel::{
    AbortKind, Cost, CostRule, Domain, Executed, Instance, Label, Live, MethodInstance, Rng,
    Seconds,
};
use std::hash::Hasher;

/// What the first event past the record was.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum First {
    Choice,
    Command,
}

/// The state of one worker's search, driven rollout by rollout.
pub(crate) struct Sim<P> {
    pub tree: Tree<P>,
    pub rng: Rng,
    /// The root decision's candidates, as first seen.
    pub root: Option<Vec<MethodInstance<P>>>,
    pub first: Option<First>,
    /// A hash of this rollout's path (choices and outcomes).
    pub signature: u64,
    /// The root candidate this rollout chose.
    pub root_pick: Option<usize>,
    cursor: u32,
    depth: u32,
    max_depth: u32,
    depth_cut: DepthCut,
    exploration: f64,
    retries: bool,
    limit: Option<Seconds>,
    path: Vec<u32>,
    expansion: Expansion,
    outcome_keys: OutcomeKeys,
    ucb: Ucb,
    ties: Ties,
    cost: CostRule,
    /// Lowest and highest rollout utility so far (`+inf`, `-inf` before
    /// the first): the range [`Ucb::Normalised`] maps Q by.
    lo: f64,
    hi: f64,
    expanded: bool,
    /// Whether this rollout's new node (under one-node expansion) was an
    /// outcome's, and the last finished rollout's: for [`crate::profile`].
    expanded_outcome: bool,
    pub last_expanded_outcome: bool,
    /// Choices the last finished rollout made on the tree.
    pub last_path: u32,
    /// The candidate index of each interned instance id at this choice
    /// (`NONE` for the others), filled and emptied by `match_by_id`.
    slot: Vec<u32>,
    keys: Vec<u32>,
    map: Vec<u32>,
    untried: Vec<usize>,
    /// `ln k` for `k` below [`LN_TABLE`], as far as needed so far.
    ln: Vec<f64>,
}

const SIG_START: u64 = 0xCBF2_9CE4_8422_2325;

/// Visit totals below this take `ln` from [`Sim`]'s table (32 KB at most):
/// a choice's `ln N` costs a libm call otherwise, a sizeable share of a
/// short rollout.
const LN_TABLE: usize = 4096;

/// The tree key of an outcome under [`OutcomeKeys::State`]: its label and
/// a hash of the state it left, in the 31 bits a label key holds.
fn state_key<S: serde::Serialize>(label: Label, state: &S) -> Label {
    let mut h = opmodel::fxhash::FxHasher::default();
    h.write_u32(label.0);
    // A state that cannot be serialised keys by its label alone.
    let mut whole = h;
    if crate::statehash::hash_of(state, &mut whole).is_some() {
        h = whole;
    }
    let x = h.finish();
    Label(((x ^ (x >> 32)) as u32) & 0x7FFF_FFFF)
}

fn mix(sig: u64, word: u64) -> u64 {
    (sig ^ word).wrapping_mul(0x0000_0100_0000_01B3).rotate_left(5)
}

impl<P: Eq + std::hash::Hash + Clone> Sim<P> {
    pub fn new(
        rng: Rng,
        max_depth: u32,
        exploration: f64,
        retries: bool,
        limit: Option<Seconds>,
        max_nodes: u32,
        expansion: Expansion,
    ) -> Self {
        Sim {
            tree: Tree::new(max_nodes),
            rng,
            root: None,
            first: None,
            signature: SIG_START,
            root_pick: None,
            cursor: 0,
            depth: 0,
            max_depth,
            depth_cut: DepthCut::AnyStep,
            exploration,
            retries,
            limit,
            path: Vec::new(),
            expansion,
            outcome_keys: OutcomeKeys::Label,
            ucb: Ucb::Raw,
            ties: Ties::First,
            cost: CostRule::default(),
            lo: f64::INFINITY,
            hi: f64::NEG_INFINITY,
            expanded: false,
            expanded_outcome: false,
            last_expanded_outcome: false,
            last_path: 0,
            slot: Vec::new(),
            keys: Vec::new(),
            map: Vec::new(),
            untried: Vec::new(),
            ln: Vec::new(),
        }
    }

    /// End a rollout: average its utility into every choice on its path.
    pub fn finish(&mut self, utility: f64) {
        // A NaN compares false both ways and leaves the range as it was.
        if utility < self.lo {
            self.lo = utility;
        }
        if utility > self.hi {
            self.hi = utility;
        }
        for &e in &self.path {
            self.tree.back_up(e, utility);
        }
        self.last_path = self.path.len() as u32;
        self.last_expanded_outcome = std::mem::take(&mut self.expanded_outcome);
        self.path.clear();
        self.cursor = 0;
        self.depth = 0;
        self.signature = SIG_START;
        self.root_pick = None;
        self.expanded = false;
    }

    /// Q and visits of the root's edge for each of `candidates`, in one
    /// pass over the root's children (linear in the candidates).
    pub fn root_stats(&self, candidates: &[MethodInstance<P>]) -> Vec<(f64, u32)> {
        let mut by_id: std::collections::HashMap<u32, (f64, u32), opmodel::fxhash::FxBuild> =
            std::collections::HashMap::default();
        for c in self.tree.children(0) {
            let node = self.tree.get(c);
            if let Some(id) = Tree::<P>::instance_id(node.key) {
                by_id.insert(id, (node.q, node.n));
            }
        }
        candidates
            .iter()
            .map(|i| self.tree.id_of(i).and_then(|id| by_id.get(&id).copied()).unwrap_or((0.0, 0)))
            .collect()
    }

    /// The same search, keying command outcomes by `keys`.
    pub fn with_outcome_keys(mut self, keys: OutcomeKeys) -> Self {
        self.outcome_keys = keys;
        self
    }

    /// The same search, cutting at the depth limit where `cut` says.
    pub fn with_depth_cut(mut self, cut: DepthCut) -> Self {
        self.depth_cut = cut;
        self
    }

    /// The same search, with UCB rule `ucb`.
    pub fn with_ucb(mut self, ucb: Ucb) -> Self {
        self.ucb = ucb;
        self
    }

    /// The same search, breaking UCB1 ties as `ties` says.
    pub fn with_ties(mut self, ties: Ties) -> Self {
        self.ties = ties;
        self
    }

    /// The same search, booking command costs by `rule`.
    pub fn with_cost_rule(mut self, rule: CostRule) -> Self {
        self.cost = rule;
        self
    }

    /// The constant raw UCB1 uses now. Normalised UCB1,
    /// `(Q - lo) / (hi - lo) + C sqrt(ln N / n)`, is raw UCB1 with
    /// `C (hi - lo)` scaled by `1 / (hi - lo)` and shifted by `lo`, which
    /// keeps its argmax: so the hot loop stays the raw one and the rule
    /// costs one multiplication per choice. An empty or zero range (every
    /// utility so far the same, so every Q is too) leaves C as it is, as
    /// does an infinite one.
    fn exploration_now(&self) -> f64 {
        match self.ucb {
            Ucb::Raw => self.exploration,
            Ucb::Normalised => {
                let span = self.hi - self.lo;
                if span > 0.0 && span.is_finite() {
                    self.exploration * span
                } else {
                    self.exploration
                }
            }
        }
    }

    /// The UCB1 pick among the children in `map` (all tried, `total`
    /// visits between them) with constant `c`; of equals, the first or the
    /// last wins as [`Ties`] says.
    fn ucb_pick(&mut self, c: f64, total: u64) -> usize {
        let mut best = (0, f64::NEG_INFINITY);
        let ln_total = self.ln_of(total);
        let last = self.ties == Ties::Last;
        for (i, &e) in self.map.iter().enumerate() {
            let edge = self.tree.get(e);
            let v = ucb_ln(edge.q, edge.n, ln_total, c);
            if v > best.1 || (last && v == best.1) {
                best = (i, v);
            }
        }
        best.0
    }

    /// `ln(total)`: from a table for small totals (filled as they come, by
    /// the same `ln`, so the value is the same to the bit), computed past it.
    fn ln_of(&mut self, total: u64) -> f64 {
        let Ok(t) = usize::try_from(total) else { return (total as f64).ln() };
        if t >= LN_TABLE {
            return (total as f64).ln();
        }
        while self.ln.len() <= t {
            let k = self.ln.len();
            self.ln.push((k as f64).ln());
        }
        self.ln[t]
    }

    /// Whether this rollout may add a node: always when expanding every
    /// node a rollout visits (the reference); once per rollout otherwise.
    fn may_expand(&mut self) -> bool {
        match self.expansion {
            Expansion::All => true,
            Expansion::One => !std::mem::replace(&mut self.expanded, true),
        }
    }

    /// Map each child of `node` to its candidate by the index it was made
    /// at; `false` (and `map` unusable) when some child's candidate moved.
    fn match_by_hint(&mut self, node: u32, candidates: &[MethodInstance<P>]) -> bool {
        let mut c = self.tree.get(node).first;
        while c != NONE {
            let child = self.tree.get(c);
            match self.tree.hinted(child.key, candidates) {
                Some(i) if self.map[i] == NONE => self.map[i] = c,
                _ => return false,
            }
            c = child.next;
        }
        true
    }

    /// Map each child of `node` to its candidate by interned id (one pass
    /// over the candidates, one over the children, which are scattered in
    /// the arena). A value listed twice maps to its first copy.
    fn match_by_id(&mut self, node: u32, candidates: &[MethodInstance<P>]) {
        self.map.iter_mut().for_each(|m| *m = NONE);
        self.slot.resize(self.tree.instance_count(), NONE);
        self.keys.clear();
        self.keys.extend(candidates.iter().map(|c| self.tree.id_of(c).unwrap_or(NONE)));
        for (i, &id) in self.keys.iter().enumerate().rev() {
            if id != NONE {
                self.slot[id as usize] = i as u32;
            }
        }
        let mut c = self.tree.get(node).first;
        while c != NONE {
            let child = self.tree.get(c);
            if let Some(id) = Tree::<P>::instance_id(child.key) {
                match self.slot.get(id as usize) {
                    Some(&i) if i != NONE => self.map[i as usize] = c,
                    _ => {}
                }
            }
            c = child.next;
        }
        for &id in self.keys.iter().filter(|&&id| id != NONE) {
            self.slot[id as usize] = NONE;
        }
    }

    /// Count a step (a choice when `choice`) and cut past the limit where
    /// [`DepthCut`] says.
    fn deeper(&mut self, choice: bool) -> Result<(), AbortKind> {
        self.depth += 1;
        depth_check(self.depth, self.max_depth, self.depth_cut, choice)
    }
}

/// Whether a step at `depth` (a choice when `choice`) is cut under `cut`
/// with limit `max` (shared by the rollouts and the exact search).
pub(crate) fn depth_check(
    depth: u32,
    max: u32,
    cut: DepthCut,
    choice: bool,
) -> Result<(), AbortKind> {
    let checks = choice || cut == DepthCut::AnyStep;
    if checks && depth > max {
        Err(AbortKind::Depth)
    } else {
        Ok(())
    }
}

/// UCB1 as in the reference: `Q_i + C * sqrt(ln N / n_i)`, Q not normalised.
pub fn ucb(q: f64, n: u32, total: u64, c: f64) -> f64 {
    ucb_ln(q, n, (total as f64).ln(), c)
}

/// Normalised UCB1: Q mapped into [0, 1] by the utility range `[lo, hi]`,
/// `(Q_i - lo) / (hi - lo) + C * sqrt(ln N / n_i)`; with `hi <= lo` every
/// Q counts as 0. The planner makes the same choices without computing it
/// (see [`crate::Ucb::Normalised`]).
pub fn ucb_normalised(q: f64, n: u32, total: u64, c: f64, lo: f64, hi: f64) -> f64 {
    let span = hi - lo;
    let q01 = if span > 0.0 { (q - lo) / span } else { 0.0 };
    ucb(q01, n, total, c)
}

/// [`ucb`] with `ln N` computed once per choice.
fn ucb_ln(q: f64, n: u32, ln_total: f64, c: f64) -> f64 {
    q + c * (ln_total / n as f64).sqrt()
}

impl<D: Domain> Live<D> for Sim<D::Params> {
    fn retries_failures(&self) -> bool {
        self.retries
    }

    fn time_limit(&self) -> Option<Seconds> {
        self.limit
    }

    fn booked_cost(&self, domain: &D, command: &D::Command, ok: bool, took: Cost) -> Cost {
        self.cost.book(domain, command, ok, took)
    }

    fn choose(
        &mut self,
        _task: &D::Task,
        candidates: &[Instance<D>],
        _state: &D::State,
    ) -> Result<usize, AbortKind> {
        self.first.get_or_insert(First::Choice);
        self.deeper(true)?;
        let node = self.cursor;
        if node == 0 && self.root.is_none() {
            self.root = Some(candidates.to_vec());
        }
        if candidates.len() == 1 {
            return Ok(self.choose_only(node, &candidates[0]));
        }
        self.map.clear();
        self.untried.clear();
        let mut total = 0u64;
        if node != NONE && self.tree.get(node).first == NONE {
            // A fresh node: every candidate is untried.
            self.untried.extend(0..candidates.len());
            self.map.resize(candidates.len(), NONE);
        } else if node != NONE {
            self.map.resize(candidates.len(), NONE);
            if !self.match_by_hint(node, candidates) {
                self.match_by_id(node, candidates);
            }
            for (i, &e) in self.map.iter().enumerate() {
                let n = if e == NONE { 0 } else { self.tree.get(e).n };
                total += n as u64;
                if n == 0 {
                    self.untried.push(i);
                }
            }
        }
        let pick = if node == NONE {
            // Off the tree (it is full): choose as at a fresh node.
            self.rng.below(candidates.len())
        } else if !self.untried.is_empty() {
            self.untried[self.rng.below(self.untried.len())]
        } else {
            self.ucb_pick(self.exploration_now(), total)
        };
        if node == 0 {
            self.root_pick = Some(pick);
        }
        self.cursor = match self.map.get(pick).copied() {
            Some(e) if e != NONE => e,
            Some(_) if self.may_expand() => {
                self.tree.add_instance(node, &candidates[pick], pick).unwrap_or(NONE)
            }
            Some(_) => NONE,
            None => NONE,
        };
        if self.cursor != NONE {
            self.path.push(self.cursor);
        }
        self.signature =
            mix(mix(self.signature, 1 + candidates[pick].method.0 as u64), pick as u64);
        Ok(pick)
    }

    fn command(
        &mut self,
        domain: &D,
        command: &D::Command,
        state: &mut D::State,
    ) -> Result<Executed, AbortKind> {
        self.first.get_or_insert(First::Command);
        self.deeper(false)?;
        let s = domain.model(command, state, &mut self.rng);
        self.descend(s.label, state);
        Ok(Executed { ok: s.ok, cost: s.cost, label: s.label })
    }
}

impl<P: Eq + std::hash::Hash + Clone> Sim<P> {
    /// [`Live::choose`] with one candidate, `only`, at `node`: the same
    /// draw, tree, path and signature as the general rule makes, without
    /// its buffers or UCB1 (tasks with one method are most choices in
    /// many domains). The general rule draws an index among the untried
    /// (here: off the tree, at a fresh node, or while the one child is
    /// unvisited), else takes the UCB1 argmax of one, index 0.
    fn choose_only(&mut self, node: u32, only: &MethodInstance<P>) -> usize {
        let child = if node == NONE { NONE } else { self.tree.child_of(node, only) };
        if node == NONE || child == NONE || self.tree.get(child).n == 0 {
            // Drawn for the generator's sake: it moves as the general rule's does.
            let _ = self.rng.below(1);
        }
        if node == 0 {
            self.root_pick = Some(0);
        }
        self.cursor = if node == NONE {
            NONE
        } else if child != NONE {
            child
        } else if self.may_expand() {
            self.tree.add_instance(node, only, 0).unwrap_or(NONE)
        } else {
            NONE
        };
        if self.cursor != NONE {
            self.path.push(self.cursor);
        }
        self.signature = mix(mix(self.signature, 1 + only.method.0 as u64), 0);
        0
    }

    /// A command of the decision's root that ended without its model
    /// (a wait that the other root tasks ended): counted and keyed in the
    /// tree as a sampled outcome labelled `label` would be.
    pub(crate) fn note_outcome<S: serde::Serialize>(
        &mut self,
        label: Label,
        state: &S,
    ) -> Result<(), AbortKind> {
        self.first.get_or_insert(First::Command);
        self.deeper(false)?;
        self.descend(label, state);
        Ok(())
    }

    /// Go down to the child of an outcome labelled `label` that left
    /// `state` (adding it if this rollout may), and sign the path with it.
    fn descend<S: serde::Serialize>(&mut self, label: Label, state: &S) {
        let key = match self.outcome_keys {
            OutcomeKeys::Label => label,
            OutcomeKeys::State => state_key(label, state),
        };
        let node = self.cursor;
        if node != NONE {
            self.cursor = match self.tree.find_label(node, key) {
                Some(e) => e,
                None if self.may_expand() => {
                    self.expanded_outcome = self.expansion == Expansion::One;
                    self.tree.add_label(node, key).unwrap_or(NONE)
                }
                None => NONE,
            };
        }
        self.signature = mix(self.signature, 0x8000_0000 | key.0 as u64);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::settings::NORMALISED_EXPLORATION as NORMALISED;
    use opmodel::MethodId;

    fn inst(p: u8) -> MethodInstance<u8> {
        MethodInstance { method: MethodId(0), params: p }
    }

    /// A root with one child per `(q, n)`, every child tried, the search
    /// having seen utilities in `[lo, hi]`; the rule's pick among them.
    fn pick(stats: &[(f64, u32)], ucb: Ucb, c: f64, lo: f64, hi: f64) -> usize {
        let mut sim =
            Sim::<u8>::new(Rng::seed(1), 10, c, false, None, 100, Expansion::All).with_ucb(ucb);
        for (i, &(q, n)) in stats.iter().enumerate() {
            let e = sim.tree.add_instance(0, &inst(i as u8), i).expect("room");
            sim.tree.set_stats(e, q, n);
            sim.map.push(e);
        }
        sim.finish(lo);
        sim.finish(hi);
        let total = stats.iter().map(|&(_, n)| n as u64).sum();
        sim.ucb_pick(sim.exploration_now(), total)
    }

    #[test]
    fn equal_ucb_scores_go_to_the_first_or_to_the_last_as_the_tie_rule_says() {
        let pick_with = |ties: Ties, stats: &[(f64, u32)]| {
            let mut sim = Sim::<u8>::new(Rng::seed(1), 10, 2.0, false, None, 100, Expansion::All)
                .with_ties(ties);
            for (i, &(q, n)) in stats.iter().enumerate() {
                let e = sim.tree.add_instance(0, &inst(i as u8), i).expect("room");
                sim.tree.set_stats(e, q, n);
                sim.map.push(e);
            }
            let total = stats.iter().map(|&(_, n)| n as u64).sum();
            sim.ucb_pick(2.0, total)
        };
        let equal = [(0.5, 4), (0.5, 4), (0.5, 4)];
        assert_eq!(pick_with(Ties::First, &equal), 0);
        assert_eq!(pick_with(Ties::Last, &equal), 2);
        // A better score wins under either rule.
        let one_better = [(0.5, 4), (0.9, 4), (0.5, 4)];
        assert_eq!(pick_with(Ties::First, &one_better), 1);
        assert_eq!(pick_with(Ties::Last, &one_better), 1);
    }

    /// Random choices: 2 to 6 children, Q within `[lo, hi]`, 1 to 40 visits.
    fn cases(seed: u64, lo: f64, hi: f64) -> Vec<Vec<(f64, u32)>> {
        let mut rng = Rng::seed(seed);
        (0..2000)
            .map(|_| {
                let k = 2 + rng.below(5);
                (0..k).map(|_| (rng.uniform(lo, hi), 1 + rng.below(40) as u32)).collect()
            })
            .collect()
    }

    fn scaled(stats: &[(f64, u32)], by: f64) -> Vec<(f64, u32)> {
        stats.iter().map(|&(q, n)| (q * by, n)).collect()
    }

    #[test]
    fn normalised_on_a_unit_range_picks_as_raw_and_on_any_range_as_raw_with_c_scaled() {
        for stats in cases(3, 0.0, 1.0) {
            let raw = pick(&stats, Ucb::Raw, 0.7, 0.0, 1.0);
            assert_eq!(pick(&stats, Ucb::Normalised, 0.7, 0.0, 1.0), raw, "{stats:?}");
        }
        // Utilities in [-50, 250]: normalised C is raw C times the range.
        for stats in cases(4, -50.0, 250.0) {
            let raw = pick(&stats, Ucb::Raw, 0.7 * 300.0, -50.0, 250.0);
            assert_eq!(pick(&stats, Ucb::Normalised, 0.7, -50.0, 250.0), raw, "{stats:?}");
        }
    }

    #[test]
    fn the_pick_is_the_argmax_of_ucb_normalised() {
        for (lo, hi) in [(0.0, 1.0), (3.0, 47.5), (-1e4, -2.0)] {
            for stats in cases(5, lo, hi) {
                let total: u64 = stats.iter().map(|&(_, n)| n as u64).sum();
                let v: Vec<f64> = stats
                    .iter()
                    .map(|&(q, n)| ucb_normalised(q, n, total, NORMALISED, lo, hi))
                    .collect();
                let got = pick(&stats, Ucb::Normalised, NORMALISED, lo, hi);
                let best = v.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
                // Up to rounding: the two forms may order near-ties apart.
                assert!(best - v[got] <= 1e-12, "{stats:?}: picked {got}, values {v:?}");
            }
        }
    }

    #[test]
    fn scaling_every_utility_by_1000_leaves_normalised_choices_and_changes_raw_ones() {
        let mut raw_changed = 0;
        for stats in cases(6, 0.0, 1.0) {
            let big = scaled(&stats, 1000.0);
            assert_eq!(
                pick(&big, Ucb::Normalised, NORMALISED, 0.0, 1000.0),
                pick(&stats, Ucb::Normalised, NORMALISED, 0.0, 1.0),
                "{stats:?}"
            );
            if pick(&big, Ucb::Raw, NORMALISED, 0.0, 1000.0)
                != pick(&stats, Ucb::Raw, NORMALISED, 0.0, 1.0)
            {
                raw_changed += 1;
            }
        }
        // At Q's scale raw UCB1 explores; 1000 times larger Q, it is greedy.
        assert!(raw_changed > 200, "raw changed {raw_changed} of 2000 choices");
    }

    #[test]
    fn a_zero_range_explores_the_least_visited_child() {
        let stats = [(7.0, 5), (7.0, 2), (7.0, 9)];
        assert_eq!(pick(&stats, Ucb::Normalised, NORMALISED, 7.0, 7.0), 1);
        assert_eq!(pick(&stats, Ucb::Raw, 2.0, 7.0, 7.0), 1);
    }

    #[test]
    fn raw_is_the_reference_rule_whatever_the_utilities_seen() {
        // Q 0.5 visited 10 times beats Q 0.6 visited 40 times at C = 2.
        let stats = [(0.6, 40), (0.5, 10)];
        assert!(ucb(0.5, 10, 50, 2.0) > ucb(0.6, 40, 50, 2.0));
        assert_eq!(pick(&stats, Ucb::Raw, 2.0, 0.0, 1.0), 1);
        assert_eq!(pick(&stats, Ucb::Raw, 2.0, 0.0, 1e6), 1, "the range is not read");
        assert_eq!(pick(&stats, Ucb::Raw, 0.0, 0.0, 1.0), 0, "C = 0 is greedy");
    }

    #[test]
    fn children_are_matched_by_id_when_the_candidates_moved() {
        let mut sim = Sim::<u8>::new(Rng::seed(1), 10, 1.0, false, None, 100, Expansion::All);
        let a = sim.tree.add_instance(0, &inst(1), 0).expect("room");
        let b = sim.tree.add_instance(0, &inst(2), 1).expect("room");
        sim.tree.add_instance(0, &inst(9), 2).expect("room"); // not a candidate now
                                                              // inst(1) moved from index 0; a value listed twice maps to its first copy.
        let cands = [inst(5), inst(2), inst(1), inst(1)];
        sim.map.resize(cands.len(), NONE);
        assert!(!sim.match_by_hint(0, &cands));
        sim.match_by_id(0, &cands);
        assert_eq!(sim.map, vec![NONE, b, a, NONE]);
        assert!(sim.slot.iter().all(|&s| s == NONE), "the slots are left empty");
        let again = [inst(1)];
        sim.map.clear();
        sim.map.resize(1, NONE);
        sim.match_by_id(0, &again);
        assert_eq!(sim.map, vec![a]);
    }
}
