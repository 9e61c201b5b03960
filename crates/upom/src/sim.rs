//! The planner's live driver: past the record, choices follow the tree
//! (untried first, then UCB1) and commands are sampled from their models.

use crate::tree::{Key, Tree, NONE};
use opmodel::{AbortKind, Domain, Executed, Instance, Live, MethodInstance, Rng, Seconds};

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
    exploration: f64,
    retries: bool,
    limit: Option<Seconds>,
    path: Vec<u32>,
    map: Vec<u32>,
    untried: Vec<usize>,
}

const SIG_START: u64 = 0xCBF2_9CE4_8422_2325;

fn mix(sig: u64, word: u64) -> u64 {
    (sig ^ word).wrapping_mul(0x0000_0100_0000_01B3).rotate_left(5)
}

impl<P: PartialEq + Clone> Sim<P> {
    pub fn new(
        rng: Rng,
        max_depth: u32,
        exploration: f64,
        retries: bool,
        limit: Option<Seconds>,
    ) -> Self {
        Sim {
            tree: Tree::new(),
            rng,
            root: None,
            first: None,
            signature: SIG_START,
            root_pick: None,
            cursor: 0,
            depth: 0,
            max_depth,
            exploration,
            retries,
            limit,
            path: Vec::new(),
            map: Vec::new(),
            untried: Vec::new(),
        }
    }

    /// End a rollout: average its utility into every choice on its path.
    pub fn finish(&mut self, utility: f64) {
        for &e in &self.path {
            self.tree.back_up(e, utility);
        }
        self.path.clear();
        self.cursor = 0;
        self.depth = 0;
        self.signature = SIG_START;
        self.root_pick = None;
    }

    /// Q and visits of the root's edge for `instance`.
    pub fn root_stats(&self, instance: &MethodInstance<P>) -> (f64, u32) {
        match self.tree.find_instance(0, instance, NONE) {
            Some(e) => (self.tree.edges[e as usize].q, self.tree.edges[e as usize].n),
            None => (0.0, 0),
        }
    }

    fn deeper(&mut self) -> Result<(), AbortKind> {
        self.depth += 1;
        if self.depth > self.max_depth {
            Err(AbortKind::Depth)
        } else {
            Ok(())
        }
    }
}

/// UCB1 as in the reference: `Q_i + C * sqrt(ln N / n_i)`, Q not normalised.
pub fn ucb(q: f64, n: u32, total: u64, c: f64) -> f64 {
    q + c * ((total as f64).ln() / n as f64).sqrt()
}

impl<D: Domain> Live<D> for Sim<D::Params> {
    fn retries_failures(&self) -> bool {
        self.retries
    }

    fn time_limit(&self) -> Option<Seconds> {
        self.limit
    }

    fn choose(
        &mut self,
        _task: &D::Task,
        candidates: &[Instance<D>],
        _state: &D::State,
    ) -> Result<usize, AbortKind> {
        self.first.get_or_insert(First::Choice);
        self.deeper()?;
        let node = self.cursor;
        if node == 0 && self.root.is_none() {
            self.root = Some(candidates.to_vec());
        }
        self.map.clear();
        self.untried.clear();
        let mut hint = self.tree.head(node);
        let mut total = 0u64;
        for (i, c) in candidates.iter().enumerate() {
            let e = match self.tree.find_instance(node, c, hint) {
                Some(e) => e,
                None => self.tree.add(node, Key::Instance(c.clone())),
            };
            let edge = &self.tree.edges[e as usize];
            hint = edge.next;
            total += edge.n as u64;
            if edge.n == 0 {
                self.untried.push(i);
            }
            self.map.push(e);
        }
        let pick = if !self.untried.is_empty() {
            self.untried[self.rng.below(self.untried.len())]
        } else {
            let mut best = (0, f64::NEG_INFINITY);
            for (i, &e) in self.map.iter().enumerate() {
                let edge = &self.tree.edges[e as usize];
                let v = ucb(edge.q, edge.n, total, self.exploration);
                if v > best.1 {
                    best = (i, v);
                }
            }
            best.0
        };
        let e = self.map[pick];
        if node == 0 {
            self.root_pick = Some(pick);
        }
        self.path.push(e);
        self.cursor = self.tree.child(e);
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
        self.deeper()?;
        let s = domain.model(command, state, &mut self.rng);
        let node = self.cursor;
        let e = match self.tree.find_label(node, s.label) {
            Some(e) => e,
            None => self.tree.add(node, Key::Label(s.label)),
        };
        self.tree.edges[e as usize].n += 1;
        self.cursor = self.tree.child(e);
        self.signature = mix(self.signature, 0x8000_0000 | s.label.0 as u64);
        Ok(Executed { ok: s.ok, cost: s.cost, label: s.label })
    }
}
