//! The search tree: an arena of nodes keyed by tree path (a trie over the
//! rollout's events). A node stands for the edge that leads to it: a method
//! instance chosen at a task, or an outcome label sampled at a command. Nodes
//! are created lazily, when a rollout first takes their edge, and stored in
//! fixed-size chunks so that memory grows smoothly and is easy to bound.

use opmodel::{Label, MethodInstance};
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hash, Hasher};

/// A small fast hasher for interning instances (FxHash's mixing step).
#[derive(Default, Clone, Copy)]
pub(crate) struct FxHasher {
    hash: u64,
}

impl FxHasher {
    fn add(&mut self, x: u64) {
        self.hash = (self.hash.rotate_left(5) ^ x).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
}

impl Hasher for FxHasher {
    fn write(&mut self, bytes: &[u8]) {
        for chunk in bytes.chunks(8) {
            let mut b = [0u8; 8];
            b[..chunk.len()].copy_from_slice(chunk);
            self.add(u64::from_le_bytes(b));
        }
    }
    fn write_u8(&mut self, x: u8) {
        self.add(x as u64);
    }
    fn write_u16(&mut self, x: u16) {
        self.add(x as u64);
    }
    fn write_u32(&mut self, x: u32) {
        self.add(x as u64);
    }
    fn write_u64(&mut self, x: u64) {
        self.add(x);
    }
    fn write_usize(&mut self, x: usize) {
        self.add(x as u64);
    }
    fn finish(&self) -> u64 {
        self.hash
    }
}

type FxBuild = BuildHasherDefault<FxHasher>;

/// "No node".
pub(crate) const NONE: u32 = u32::MAX;

/// Keys with this bit set are outcome labels; others index `instances`.
const LABEL_BIT: u32 = 1 << 31;

const CHUNK_BITS: u32 = 16;
const CHUNK: usize = 1 << CHUNK_BITS;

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
}

impl<P: Eq + Hash + Clone> Tree<P> {
    /// A tree with just its root (node 0), holding at most `max_nodes` nodes.
    pub fn new(max_nodes: u32) -> Self {
        let mut t = Tree {
            chunks: Vec::new(),
            len: 0,
            max: max_nodes.max(1),
            instances: HashMap::default(),
        };
        t.push(EMPTY);
        t
    }

    fn push(&mut self, node: Node) -> u32 {
        let id = self.len;
        if id as usize == self.chunks.len() * CHUNK {
            // Reserved, not filled: the pages are touched as nodes arrive.
            self.chunks.push(Vec::with_capacity(CHUNK));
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
        self.chunks.len() * CHUNK * std::mem::size_of::<Node>()
            + self.instances.capacity() * (std::mem::size_of::<MethodInstance<P>>() + 4)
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

    /// The key of an instance, if any node was ever keyed by it.
    pub fn key_of(&self, instance: &MethodInstance<P>) -> Option<u32> {
        self.instances.get(instance).copied()
    }

    /// The child of `node` whose edge has `key`.
    pub fn find_key(&self, node: u32, key: u32) -> Option<u32> {
        self.children(node).find(|&c| self.get(c).key == key)
    }

    /// The child of `node` reached by choosing `instance`, if there is one.
    pub fn find_instance(&self, node: u32, instance: &MethodInstance<P>) -> Option<u32> {
        self.find_key(node, self.key_of(instance)?)
    }

    /// The child of `node` reached by sampling `label`, if there is one.
    pub fn find_label(&self, node: u32, label: Label) -> Option<u32> {
        let key = LABEL_BIT | (label.0 & !LABEL_BIT);
        self.children(node).find(|&c| self.get(c).key == key)
    }

    /// The key of an instance, interned on first use.
    fn instance_key(&mut self, instance: &MethodInstance<P>) -> u32 {
        let next = self.instances.len() as u32;
        *self.instances.entry(instance.clone()).or_insert(next)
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

    /// Add the child of `node` for `instance` (`None` when the tree is full).
    pub fn add_instance(&mut self, node: u32, instance: &MethodInstance<P>) -> Option<u32> {
        if self.full() {
            return None;
        }
        let key = self.instance_key(instance);
        self.add(node, key)
    }

    /// Add the child of `node` for `label` (`None` when the tree is full).
    pub fn add_label(&mut self, node: u32, label: Label) -> Option<u32> {
        self.add(node, LABEL_BIT | (label.0 & !LABEL_BIT))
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
        let a = t.add_instance(0, &inst(0)).expect("room");
        let b = t.add_instance(0, &inst(1)).expect("room");
        assert_ne!(a, b);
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
    fn back_up_keeps_the_running_mean() {
        let mut t: Tree<()> = Tree::new(10);
        let a = t.add_instance(0, &inst(0)).expect("room");
        for u in [1.0, 2.0, 6.0] {
            t.back_up(a, u);
        }
        assert_eq!(t.get(a).n, 3);
        assert!((t.get(a).q - 3.0).abs() < 1e-12);
    }

    #[test]
    fn a_full_tree_adds_nothing_and_chunks_grow_smoothly() {
        let mut t: Tree<()> = Tree::new(3);
        assert!(t.add_instance(0, &inst(0)).is_some());
        assert!(t.add_label(0, Label::OK).is_some());
        assert!(t.full());
        assert_eq!(t.add_instance(0, &inst(1)), None);
        let mut big: Tree<()> = Tree::new(200_000);
        let mut node = 0;
        for _ in 0..(CHUNK + 10) {
            node = big.add_label(node, Label::OK).expect("room");
        }
        assert_eq!(big.node_count(), CHUNK + 11);
        assert_eq!(big.bytes(), 2 * CHUNK * std::mem::size_of::<Node>());
        assert_eq!(big.get(node).key, LABEL_BIT);
    }
}
