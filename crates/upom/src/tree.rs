//! The search tree: an arena of nodes keyed by tree path (a trie over the
//! rollout's events). A node stands for the edge that leads to it: a method
//! instance chosen at a task, or an outcome label sampled at a command. Nodes
//! are created lazily, when a rollout first takes their edge, and stored in
//! fixed-size chunks so that memory grows smoothly and is easy to bound.

use opmodel::fxhash::FxBuild;
use opmodel::{Label, MethodInstance};
use std::collections::HashMap;
use std::hash::Hash;

/// "No node".
pub(crate) const NONE: u32 = u32::MAX;

/// Keys with this bit set are outcome labels. Others hold an interned
/// instance id (low `ID_BITS`) and, above it, the index the instance had
/// among the candidates when its node was made: at the next visit the
/// candidates are nearly always the same list, so one comparison finds the
/// child's candidate instead of a hash look-up per candidate.
const LABEL_BIT: u32 = 1 << 31;
const ID_BITS: u32 = 20;
const ID_MASK: u32 = (1 << ID_BITS) - 1;
/// Distinct instances one tree can intern.
pub(crate) const MAX_INSTANCES: usize = 1 << ID_BITS;
const HINT_NONE: u32 = (LABEL_BIT >> ID_BITS) - 1;

const CHUNK_BITS: u32 = 16;
const CHUNK: usize = 1 << CHUNK_BITS;
/// The first chunk's first capacity: it doubles up to [`CHUNK`] as nodes
/// arrive, so a small search (1,000 rollouts make about a thousand nodes)
/// allocates kilobytes, not a whole chunk per planner call.
const FIRST_CAPACITY: usize = 1 << 10;

/// One node: its first child, its next sibling, the key of the edge into it,
/// and that edge's statistics (meaningful for instance edges).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Node {
    pub first: u32,
    pub next: u32,
    pub key: u32,
    pub n: u32,
    pub q: f64,
}

const EMPTY: Node = Node { first: NONE, next: NONE, key: 0, n: 0, q: 0.0 };

/// The arena, with the method instances its keys refer to.
#[derive(Debug)]
pub(crate) struct Tree<P> {
    chunks: Vec<Vec<Node>>,
    len: u32,
    max: u32,
    instances: HashMap<MethodInstance<P>, u32, FxBuild>,
    /// The interned instances by id.
    by_id: Vec<MethodInstance<P>>,
}

impl<P: Eq + Hash + Clone> Tree<P> {
    /// A tree with just its root (node 0), holding at most `max_nodes` nodes.
    pub fn new(max_nodes: u32) -> Self {
        let mut t = Tree {
            chunks: Vec::new(),
            len: 0,
            max: max_nodes.max(1),
            instances: HashMap::default(),
            by_id: Vec::new(),
        };
        t.push(EMPTY);
        t
    }

    fn push(&mut self, node: Node) -> u32 {
        let id = self.len;
        if id as usize == self.chunks.len() * CHUNK {
            // Later chunks are reserved whole, not filled: the pages are
            // touched as nodes arrive. Each holds exactly CHUNK nodes.
            let capacity =
                if self.chunks.is_empty() { FIRST_CAPACITY.min(self.max as usize) } else { CHUNK };
            self.chunks.push(Vec::with_capacity(capacity));
        }
        self.len += 1;
        self.chunks.last_mut().expect("a chunk was just ensured").push(node);
        id
    }

    /// A node.
    pub fn get(&self, id: u32) -> &Node {
        &self.chunks[(id >> CHUNK_BITS) as usize][id as usize & (CHUNK - 1)]
    }

    fn get_mut(&mut self, id: u32) -> &mut Node {
        &mut self.chunks[(id >> CHUNK_BITS) as usize][id as usize & (CHUNK - 1)]
    }

    /// Bytes held by the arena (allocated, not just used).
    pub fn bytes(&self) -> usize {
        self.chunks.iter().map(Vec::capacity).sum::<usize>() * std::mem::size_of::<Node>()
            + self.instances.capacity() * (std::mem::size_of::<MethodInstance<P>>() + 4)
            + self.by_id.capacity() * std::mem::size_of::<MethodInstance<P>>()
    }

    /// Number of nodes.
    pub fn node_count(&self) -> usize {
        self.len as usize
    }

    /// Whether no more nodes can be added.
    pub fn full(&self) -> bool {
        self.len >= self.max
    }

    /// The children of `node`, newest first.
    pub fn children(&self, node: u32) -> impl Iterator<Item = u32> + '_ {
        let mut c = self.get(node).first;
        std::iter::from_fn(move || {
            (c != NONE).then(|| {
                let here = c;
                c = self.get(here).next;
                here
            })
        })
    }

    /// How many instances are interned (their ids are `0..count`).
    pub fn instance_count(&self) -> usize {
        self.by_id.len()
    }

    /// The id of an instance, if any node was ever keyed by it.
    pub fn id_of(&self, instance: &MethodInstance<P>) -> Option<u32> {
        self.instances.get(instance).copied()
    }

    /// The instance id a node's key holds (`None` for an outcome label).
    pub fn instance_id(key: u32) -> Option<u32> {
        (key & LABEL_BIT == 0).then_some(key & ID_MASK)
    }

    /// The candidate index recorded in `key`, if `candidates` still holds
    /// the key's instance there.
    pub fn hinted(&self, key: u32, candidates: &[MethodInstance<P>]) -> Option<usize> {
        if key & LABEL_BIT != 0 {
            return None;
        }
        let hint = (key >> ID_BITS) as usize;
        let inst = self.by_id.get((key & ID_MASK) as usize)?;
        (candidates.get(hint) == Some(inst)).then_some(hint)
    }

    #[cfg(test)]
    /// The child of `node` reached by choosing `instance`, if there is one.
    pub fn find_instance(&self, node: u32, instance: &MethodInstance<P>) -> Option<u32> {
        let id = self.id_of(instance)?;
        self.children(node).find(|&c| Tree::<P>::instance_id(self.get(c).key) == Some(id))
    }

    /// The child of `node` keyed by `instance` (`NONE` if there is none):
    /// there is at most one, since a choice adds a child for an instance
    /// only when it matched none.
    pub fn child_of(&self, node: u32, instance: &MethodInstance<P>) -> u32 {
        let mut c = self.get(node).first;
        while c != NONE {
            let child = self.get(c);
            if child.key & LABEL_BIT == 0
                && self.by_id.get((child.key & ID_MASK) as usize) == Some(instance)
            {
                return c;
            }
            c = child.next;
        }
        NONE
    }

    /// The child of `node` reached by sampling `label`, if there is one.
    pub fn find_label(&self, node: u32, label: Label) -> Option<u32> {
        let key = LABEL_BIT | (label.0 & !LABEL_BIT);
        // One look-up per child (every command of a rollout comes here).
        let mut c = self.get(node).first;
        while c != NONE {
            let child = self.get(c);
            if child.key == key {
                return Some(c);
            }
            c = child.next;
        }
        None
    }

    /// The id of an instance, interned on first use (`None` past
    /// [`MAX_INSTANCES`]).
    fn intern(&mut self, instance: &MethodInstance<P>) -> Option<u32> {
        if let Some(&id) = self.instances.get(instance) {
            return Some(id);
        }
        if self.by_id.len() >= MAX_INSTANCES {
            return None;
        }
        let id = self.by_id.len() as u32;
        self.instances.insert(instance.clone(), id);
        self.by_id.push(instance.clone());
        Some(id)
    }

    fn add(&mut self, node: u32, key: u32) -> Option<u32> {
        if self.full() {
            return None;
        }
        let first = self.get(node).first;
        let id = self.push(Node { first: NONE, next: first, key, n: 0, q: 0.0 });
        self.get_mut(node).first = id;
        Some(id)
    }

    /// Add the child of `node` for `instance`, candidate `index` of the
    /// current choice (`None` when the tree is full).
    pub fn add_instance(
        &mut self,
        node: u32,
        instance: &MethodInstance<P>,
        index: usize,
    ) -> Option<u32> {
        if self.full() {
            return None;
        }
        let id = self.intern(instance)?;
        let hint = u32::try_from(index).map_or(HINT_NONE, |i| i.min(HINT_NONE));
        self.add(node, (hint << ID_BITS) | id)
    }

    /// Add the child of `node` for `label` (`None` when the tree is full).
    pub fn add_label(&mut self, node: u32, label: Label) -> Option<u32> {
        self.add(node, LABEL_BIT | (label.0 & !LABEL_BIT))
    }

    #[cfg(test)]
    /// Set the statistics of the edge into `node` (for tests of the rules
    /// that read them).
    pub fn set_stats(&mut self, node: u32, q: f64, n: u32) {
        let e = self.get_mut(node);
        e.q = q;
        e.n = n;
    }

    /// Average `utility` into the edge into `node` (a running mean).
    pub fn back_up(&mut self, node: u32, utility: f64) {
        let e = self.get_mut(node);
        e.q = (utility + e.n as f64 * e.q) / (e.n as f64 + 1.0);
        e.n += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use opmodel::MethodId;

    fn inst(m: u16) -> MethodInstance<()> {
        MethodInstance { method: MethodId(m), params: () }
    }

    #[test]
    fn children_are_found_again_by_key() {
        let mut t: Tree<()> = Tree::new(100);
        let a = t.add_instance(0, &inst(0), 0).expect("room");
        let b = t.add_instance(0, &inst(1), 1).expect("room");
        assert_ne!(a, b);
        let cands = [inst(0), inst(1)];
        assert_eq!(t.hinted(t.get(a).key, &cands), Some(0));
        assert_eq!(t.hinted(t.get(b).key, &cands), Some(1));
        assert_eq!(t.hinted(t.get(b).key, &[inst(1), inst(0)]), None, "moved: no hint");
        assert_eq!(t.hinted(t.get(b).key, &cands[..1]), None, "gone: no hint");
        assert_eq!(t.find_instance(0, &inst(0)), Some(a));
        assert_eq!(t.find_instance(0, &inst(1)), Some(b));
        assert_eq!(t.find_instance(0, &inst(2)), None);
        assert_eq!(t.children(0).collect::<Vec<_>>(), vec![b, a]);
        let l = t.add_label(a, Label::OK).expect("room");
        assert_eq!(t.find_label(a, Label::OK), Some(l));
        assert_eq!(t.find_label(a, Label::FAILED), None);
        assert_eq!(t.find_instance(a, &inst(0)), None, "labels and instances do not mix");
        assert_eq!(t.node_count(), 4);
    }

    #[test]
    fn interning_stops_at_its_limit_and_the_tree_goes_on_without_it() {
        let mut t: Tree<u32> = Tree::new(u32::MAX);
        let at = |p: u32| MethodInstance { method: MethodId(0), params: p };
        for p in 0..MAX_INSTANCES as u32 {
            assert!(t.add_instance(0, &at(p), 0).is_some());
        }
        assert_eq!(t.add_instance(0, &at(u32::MAX), 0), None, "past the limit");
        assert!(t.add_instance(0, &at(7), 3).is_some(), "known instances still key nodes");
        let last = t.children(0).next().expect("just added");
        assert_eq!(Tree::<u32>::instance_id(t.get(last).key), Some(7));
        assert!(t.add_label(0, Label::OK).is_some());
    }

    #[test]
    fn back_up_keeps_the_running_mean() {
        let mut t: Tree<()> = Tree::new(10);
        let a = t.add_instance(0, &inst(0), 0).expect("room");
        for u in [1.0, 2.0, 6.0] {
            t.back_up(a, u);
        }
        assert_eq!(t.get(a).n, 3);
        assert!((t.get(a).q - 3.0).abs() < 1e-12);
    }

    #[test]
    fn a_full_tree_adds_nothing_and_chunks_grow_smoothly() {
        let mut t: Tree<()> = Tree::new(3);
        assert!(t.add_instance(0, &inst(0), 0).is_some());
        assert!(t.add_label(0, Label::OK).is_some());
        assert!(t.full());
        assert_eq!(t.add_instance(0, &inst(1), 1), None);
        let mut big: Tree<()> = Tree::new(200_000);
        let node_bytes = std::mem::size_of::<Node>();
        assert!(big.bytes() <= FIRST_CAPACITY * node_bytes, "a new tree holds kilobytes");
        let mut node = 0;
        for _ in 0..2000 {
            node = big.add_label(node, Label::OK).expect("room");
        }
        assert_eq!(big.bytes(), 2 * FIRST_CAPACITY * node_bytes, "the first chunk doubles");
        for _ in 2000..(CHUNK + 10) {
            node = big.add_label(node, Label::OK).expect("room");
        }
        assert_eq!(big.node_count(), CHUNK + 11);
        assert_eq!(big.bytes(), 2 * CHUNK * std::mem::size_of::<Node>());
        assert_eq!(big.get(node).key, LABEL_BIT);
    }
}
