//! The refinement tree flattened into a graph: node kinds and statuses,
//! the preorder flattening of a root task and the structure check for
//! graphs built by hand.

use crate::error::FigureError;
use opmodel::{labelled, Domain, LabelStep, LabelTree, TaskNode};

/// What a node of the tree is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NodeKind {
    /// A task (or event).
    Task,
    /// One attempt of a task with one method instance.
    Attempt,
    /// A command.
    Command,
}

/// How a node ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    /// Succeeded.
    Done,
    /// Failed.
    Failed,
    /// Still running when the record ends.
    Running,
}

impl Status {
    fn of(ok: Option<bool>) -> Status {
        match ok {
            Some(true) => Status::Done,
            Some(false) => Status::Failed,
            None => Status::Running,
        }
    }

    fn word(self) -> &'static str {
        match self {
            Status::Done => "ok",
            Status::Failed => "FAILED",
            Status::Running => "running",
        }
    }
}

/// One node of a flattened refinement tree.
#[derive(Clone, Debug, PartialEq)]
pub struct TreeNode {
    /// Task, attempt or command.
    pub kind: NodeKind,
    /// How it ended.
    pub status: Status,
    /// The task or command (`Debug`), or the instance (`opmodel::describe`).
    pub label: String,
    /// A second line: "attempt k" for retries, the end time for commands.
    pub note: Option<String>,
    /// Its parent (`None` for the root).
    pub parent: Option<usize>,
    /// Its children, in order.
    pub children: Vec<usize>,
    /// Depth (the root is 0).
    pub depth: usize,
}

/// A refinement tree flattened in preorder (the root is node 0; children
/// come after their parent).
#[derive(Clone, Debug, PartialEq)]
pub struct RefinementGraph {
    /// The nodes.
    pub nodes: Vec<TreeNode>,
}

impl RefinementGraph {
    /// Flatten `tree`, naming instances with `domain`.
    pub fn new<D: Domain>(domain: &D, tree: &TaskNode<D>) -> RefinementGraph {
        RefinementGraph::from_labels(&labelled(domain, tree))
    }

    /// Flatten a tree already written as text (any domain's).
    pub fn from_labels(tree: &LabelTree) -> RefinementGraph {
        let mut g = RefinementGraph { nodes: Vec::new() };
        g.task(tree, None, 0);
        g
    }

    fn push(&mut self, mut node: TreeNode) -> usize {
        let id = self.nodes.len();
        if let Some(p) = node.parent {
            self.nodes[p].children.push(id);
        }
        node.children.clear();
        self.nodes.push(node);
        id
    }

    fn task(&mut self, t: &LabelTree, parent: Option<usize>, depth: usize) {
        let id = self.push(TreeNode {
            kind: NodeKind::Task,
            status: Status::of(t.ok),
            label: t.task.clone(),
            note: None,
            parent,
            children: Vec::new(),
            depth,
        });
        for (k, a) in t.attempts.iter().enumerate() {
            let aid = self.push(TreeNode {
                kind: NodeKind::Attempt,
                status: Status::of(a.ok),
                label: a.instance.clone(),
                note: (k > 0).then(|| format!("attempt {}", k + 1)),
                parent: Some(id),
                children: Vec::new(),
                depth: depth + 1,
            });
            for s in &a.steps {
                match s {
                    LabelStep::Task(sub) => self.task(sub, Some(aid), depth + 2),
                    LabelStep::Command { command, ok, at } => {
                        let status = Status::of(Some(*ok));
                        self.push(TreeNode {
                            kind: NodeKind::Command,
                            status,
                            label: command.clone(),
                            note: Some(format!("{} at {at}", status.word())),
                            parent: Some(aid),
                            children: Vec::new(),
                            depth: depth + 2,
                        });
                    }
                }
            }
        }
    }

    /// Number of nodes (equals `TaskNode::size` of the tree it came from).
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether there are no nodes (never, for a flattened tree).
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// Check the structure (for graphs built by hand): node 0 is the only
    /// root; every child comes after its parent, names it as parent and is
    /// one level deeper; every other node is some node's child.
    pub fn validate(&self) -> Result<(), FigureError> {
        let bad = |m: String| Err(FigureError::Invalid(format!("refinement graph: {m}")));
        let mut claimed = vec![false; self.nodes.len()];
        for (i, n) in self.nodes.iter().enumerate() {
            if (i == 0) != n.parent.is_none() {
                return bad(format!("node {i}: only node 0 is without a parent"));
            }
            if i == 0 && n.depth != 0 {
                return bad("the root's depth is not 0".into());
            }
            for &c in &n.children {
                let Some(child) = self.nodes.get(c).filter(|_| c > i) else {
                    return bad(format!("node {i}: child {c} is not a later node"));
                };
                if child.parent != Some(i) || child.depth != n.depth + 1 || claimed[c] {
                    return bad(format!("node {c}: parent or depth does not match node {i}"));
                }
                claimed[c] = true;
            }
        }
        match claimed.iter().skip(1).position(|&c| !c) {
            Some(k) => bad(format!("node {} is nobody's child", k + 1)),
            None => Ok(()),
        }
    }
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;
    use crate::tree::{TreeLayout, TreeOptions};

    fn node(kind: NodeKind, parent: Option<usize>, depth: usize, label: &str) -> TreeNode {
        TreeNode {
            kind,
            status: Status::Done,
            label: label.into(),
            note: None,
            parent,
            children: vec![],
            depth,
        }
    }

    /// root -> a1 -> {c1, t -> a2 -> {c2, c3}, c4}
    pub(crate) fn sample() -> RefinementGraph {
        let mut g = RefinementGraph { nodes: vec![] };
        g.push(node(NodeKind::Task, None, 0, "Root"));
        g.push(node(NodeKind::Attempt, Some(0), 1, "m1"));
        g.push(node(NodeKind::Command, Some(1), 2, "c1"));
        g.push(node(NodeKind::Task, Some(1), 2, "Sub \"quoted\" \\ task"));
        let mut a2 = node(NodeKind::Attempt, Some(3), 3, "m2");
        a2.status = Status::Failed;
        a2.note = Some("attempt 2".into());
        g.push(a2);
        g.push(node(NodeKind::Command, Some(4), 4, "c2"));
        g.push(node(NodeKind::Command, Some(4), 4, "c3"));
        g.push(node(NodeKind::Command, Some(1), 2, "c4"));
        g
    }

    #[test]
    fn hand_made_graphs_are_checked() {
        assert!(sample().validate().is_ok());
        let broken = |f: &dyn Fn(&mut RefinementGraph)| {
            let mut g = sample();
            f(&mut g);
            assert!(matches!(g.validate(), Err(FigureError::Invalid(_))), "{g:?}");
            assert!(TreeLayout::new(&g, &TreeOptions::default()).is_err());
            let _ = g.dot(); // never panics
        };
        broken(&|g| g.nodes[1].children.push(99));
        broken(&|g| g.nodes[4].children.push(1));
        broken(&|g| g.nodes[5].depth = 7);
        broken(&|g| g.nodes[0].parent = Some(0));
        broken(&|g| {
            g.nodes[1].children.retain(|&c| c != 7);
        });
        broken(&|g| g.nodes[3].children.push(5));
    }
}
