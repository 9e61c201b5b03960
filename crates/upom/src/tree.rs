//! The search tree: an arena of nodes keyed by tree path. A task node's
//! children are keyed by method instance, a command node's by outcome label.

use opmodel::{Label, MethodInstance};

/// "No node / no edge".
pub(crate) const NONE: u32 = u32::MAX;

/// What an edge stands for.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Key<P> {
    /// A method instance chosen at a task node.
    Instance(MethodInstance<P>),
    /// An outcome class sampled at a command node.
    Label(Label),
}

/// An edge with its statistics (Q and visits; Q is meaningful on instance edges).
#[derive(Clone, Debug)]
pub(crate) struct Edge<P> {
    pub key: Key<P>,
    pub child: u32,
    pub next: u32,
    pub n: u32,
    pub q: f64,
}

#[derive(Clone, Copy, Debug)]
struct Node {
    head: u32,
    tail: u32,
}

/// The arena.
#[derive(Clone, Debug)]
pub(crate) struct Tree<P> {
    nodes: Vec<Node>,
    pub edges: Vec<Edge<P>>,
}

impl<P: PartialEq + Clone> Tree<P> {
    /// A tree with just its root (node 0).
    pub fn new() -> Self {
        Tree { nodes: vec![Node { head: NONE, tail: NONE }], edges: Vec::new() }
    }

    /// Bytes held by the arena (capacity, not length).
    pub fn bytes(&self) -> usize {
        self.nodes.capacity() * std::mem::size_of::<Node>()
            + self.edges.capacity() * std::mem::size_of::<Edge<P>>()
    }

    /// Number of nodes.
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// The edges leaving `node`, in creation order.
    pub fn children(&self, node: u32) -> impl Iterator<Item = u32> + '_ {
        let mut e = self.nodes[node as usize].head;
        std::iter::from_fn(move || {
            (e != NONE).then(|| {
                let here = e;
                e = self.edges[here as usize].next;
                here
            })
        })
    }

    /// The instance edge of `node` for `instance`, if there is one. `hint`
    /// is where to look first (the edge after the last one matched).
    pub fn find_instance(&self, node: u32, instance: &MethodInstance<P>, hint: u32) -> Option<u32> {
        let is = |e: u32| matches!(&self.edges[e as usize].key, Key::Instance(i) if i == instance);
        if hint != NONE && is(hint) {
            return Some(hint);
        }
        self.children(node).find(|&e| is(e))
    }

    /// The label edge of `node` for `label`, if there is one.
    pub fn find_label(&self, node: u32, label: Label) -> Option<u32> {
        self.children(node)
            .find(|&e| matches!(self.edges[e as usize].key, Key::Label(l) if l == label))
    }

    /// Add an edge (without a child node yet) at the end of `node`'s list.
    pub fn add(&mut self, node: u32, key: Key<P>) -> u32 {
        let id = self.edges.len() as u32;
        self.edges.push(Edge { key, child: NONE, next: NONE, n: 0, q: 0.0 });
        let n = &mut self.nodes[node as usize];
        if n.tail == NONE {
            n.head = id;
        } else {
            self.edges[n.tail as usize].next = id;
        }
        n.tail = id;
        id
    }

    /// The first edge of `node`.
    pub fn head(&self, node: u32) -> u32 {
        self.nodes[node as usize].head
    }

    /// The node an edge leads to, created on first use.
    pub fn child(&mut self, edge: u32) -> u32 {
        let c = self.edges[edge as usize].child;
        if c != NONE {
            return c;
        }
        let id = self.nodes.len() as u32;
        self.nodes.push(Node { head: NONE, tail: NONE });
        self.edges[edge as usize].child = id;
        id
    }

    /// Average `utility` into an edge's Q (a running mean).
    pub fn back_up(&mut self, edge: u32, utility: f64) {
        let e = &mut self.edges[edge as usize];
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
    fn edges_are_found_again_by_key_and_kept_in_order() {
        let mut t: Tree<()> = Tree::new();
        let a = t.add(0, Key::Instance(inst(0)));
        let b = t.add(0, Key::Instance(inst(1)));
        assert_ne!(a, b);
        assert_eq!(t.find_instance(0, &inst(0), NONE), Some(a));
        assert_eq!(t.find_instance(0, &inst(1), a), Some(b), "a wrong hint still finds the edge");
        assert_eq!(t.find_instance(0, &inst(2), NONE), None);
        assert_eq!(t.children(0).collect::<Vec<_>>(), vec![a, b]);
        let c = t.child(a);
        assert_eq!(t.child(a), c);
        assert_eq!(t.node_count(), 2);
        let l = t.add(c, Key::Label(Label::OK));
        assert_eq!(t.find_label(c, Label::OK), Some(l));
        assert_eq!(t.find_label(c, Label::FAILED), None);
    }

    #[test]
    fn back_up_keeps_the_running_mean() {
        let mut t: Tree<()> = Tree::new();
        let a = t.add(0, Key::Instance(inst(0)));
        for u in [1.0, 2.0, 6.0] {
            t.back_up(a, u);
        }
        assert_eq!(t.edges[a as usize].n, 3);
        assert!((t.edges[a as usize].q - 3.0).abs() < 1e-12);
    }
}
