//! The refinement tree of a root task: tasks, the method instances tried on
//! them (retries marked "attempt k") and the commands they ran, as Graphviz
//! DOT text, and as SVG/PNG laid out by this crate (a top-down tidy tree:
//! leaves evenly spaced, parents centred over their children), so no
//! Graphviz is needed. Generic over any [`Domain`].

use crate::error::FigureError;
use crate::render::{label, outputs, text_size, Draw, Target};
use opmodel::{describe, Domain, Step, TaskNode};
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};
use std::fmt::Write;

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
        let mut g = RefinementGraph { nodes: Vec::new() };
        g.task(domain, tree, None, 0);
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

    fn task<D: Domain>(
        &mut self,
        domain: &D,
        t: &TaskNode<D>,
        parent: Option<usize>,
        depth: usize,
    ) {
        let id = self.push(TreeNode {
            kind: NodeKind::Task,
            status: Status::of(t.ok),
            label: format!("{:?}", t.task),
            note: None,
            parent,
            children: Vec::new(),
            depth,
        });
        for (k, a) in t.attempts.iter().enumerate() {
            let aid = self.push(TreeNode {
                kind: NodeKind::Attempt,
                status: Status::of(a.ok),
                label: describe(domain, &a.instance),
                note: (k > 0).then(|| format!("attempt {}", k + 1)),
                parent: Some(id),
                children: Vec::new(),
                depth: depth + 1,
            });
            for s in &a.steps {
                match s {
                    Step::Task(sub) => self.task(domain, sub, Some(aid), depth + 2),
                    Step::Command { command, ok, at } => {
                        let status = Status::of(Some(*ok));
                        self.push(TreeNode {
                            kind: NodeKind::Command,
                            status,
                            label: format!("{command:?}"),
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

    /// The tree as Graphviz DOT text: tasks as boxes, attempts as ellipses,
    /// commands as rounded boxes; failures red, running nodes dashed.
    pub fn dot(&self) -> String {
        let mut out = String::from("digraph refinement {\n");
        out.push_str("  graph [rankdir=TB, ordering=out, nodesep=0.25, ranksep=0.4];\n");
        out.push_str("  node [fontname=\"DejaVu Sans\", fontsize=10, style=filled];\n");
        out.push_str("  edge [arrowsize=0.6];\n");
        for (i, n) in self.nodes.iter().enumerate() {
            let mut label = dot_escape(&n.label);
            if let Some(note) = &n.note {
                label.push_str("\\n");
                label.push_str(&dot_escape(note));
            }
            let shape = match n.kind {
                NodeKind::Task => "box",
                NodeKind::Attempt => "ellipse",
                NodeKind::Command => "box",
            };
            let fill = hex(fill_of(n.kind));
            let mut style = String::from("filled");
            if n.kind == NodeKind::Command {
                style.push_str(",rounded");
            }
            let (color, extra) = match n.status {
                Status::Done => ("black", ""),
                Status::Failed => ("red", ", fontcolor=red, penwidth=2"),
                Status::Running => ("gray50", ", fontcolor=gray40"),
            };
            if n.status == Status::Running {
                style.push_str(",dashed");
            }
            let _ = writeln!(
                out,
                "  n{i} [label=\"{label}\", shape={shape}, style=\"{style}\", \
                 fillcolor=\"{fill}\", color={color}{extra}];"
            );
        }
        for (i, n) in self.nodes.iter().enumerate() {
            for c in &n.children {
                let failed = self.nodes.get(*c).is_some_and(|n| n.status == Status::Failed);
                let red = if failed { " [color=red]" } else { "" };
                let _ = writeln!(out, "  n{i} -> n{c}{red};");
            }
        }
        out.push_str("}\n");
        out
    }
}

fn dot_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => {}
            c => out.push(c),
        }
    }
    out
}

fn hex(c: RGBColor) -> String {
    format!("#{:02x}{:02x}{:02x}", c.0, c.1, c.2)
}

fn fill_of(kind: NodeKind) -> RGBColor {
    match kind {
        NodeKind::Task => RGBColor(222, 235, 247),
        NodeKind::Attempt => RGBColor(255, 244, 214),
        NodeKind::Command => RGBColor(240, 240, 240),
    }
}

fn stroke_of(status: Status) -> RGBColor {
    match status {
        Status::Done => RGBColor(60, 60, 60),
        Status::Failed => RGBColor(220, 0, 0),
        Status::Running => RGBColor(150, 150, 150),
    }
}

/// The refinement tree of `tree` as Graphviz DOT text.
pub fn tree_dot<D: Domain>(domain: &D, tree: &TaskNode<D>) -> String {
    RefinementGraph::new(domain, tree).dot()
}

/// How the laid-out tree looks.
#[derive(Clone, Debug, PartialEq)]
pub struct TreeOptions {
    /// A title above the tree.
    pub title: Option<String>,
    /// Font size of node labels, pixels.
    pub font_size: f64,
    /// Labels are wrapped to lines of at most this many characters.
    pub wrap: usize,
    /// Horizontal gap between neighbouring leaves, pixels.
    pub gap: u32,
    /// Vertical gap between levels, pixels.
    pub level_gap: u32,
}

impl Default for TreeOptions {
    fn default() -> Self {
        TreeOptions { title: None, font_size: 11.0, wrap: 22, gap: 10, level_gap: 28 }
    }
}

/// Where one node is drawn (pixels; `x` is the centre, `y` the top).
#[derive(Clone, Debug, PartialEq)]
pub struct NodeBox {
    /// Horizontal centre.
    pub x: f64,
    /// Top edge.
    pub y: f64,
    /// Width.
    pub w: f64,
    /// Height.
    pub h: f64,
    /// The label's lines.
    pub lines: Vec<String>,
}

/// A top-down tidy layout of a [`RefinementGraph`]: every leaf gets a slot
/// of the same width (the widest node's), in preorder, so leaves are evenly
/// spaced; a parent is centred over its first and last child; each depth
/// is one level, as tall as its tallest node.
#[derive(Clone, Debug, PartialEq)]
pub struct TreeLayout {
    /// One box per node, by node index.
    pub boxes: Vec<NodeBox>,
    /// Width of the drawing, pixels.
    pub width: f64,
    /// Height of the drawing, pixels.
    pub height: f64,
    /// The slot width (distance between neighbouring leaves).
    pub slot: f64,
}

const PAD_X: f64 = 6.0;
const PAD_Y: f64 = 4.0;
const MARGIN: f64 = 16.0;

/// Wrap `s` into lines of at most `width` characters, breaking after a
/// space or comma where it can, else after a `(` that opens a nested name,
/// else after any `(`, else after `_`, else anywhere.
pub fn wrap(s: &str, width: usize) -> Vec<String> {
    let width = width.max(4);
    let mut lines = Vec::new();
    for para in s.lines() {
        let chars: Vec<char> = para.chars().collect();
        let mut start = 0;
        while chars.len() - start > width {
            let window = &chars[start..start + width];
            let after = |pred: &dyn Fn(char) -> bool| {
                window.iter().rposition(|&c| pred(c)).map(|i| i + 1).filter(|&i| i > width / 3)
            };
            // After an opening parenthesis that starts a nested name.
            let nested = || {
                window
                    .windows(2)
                    .rposition(|w| w[0] == '(' && w[1].is_alphabetic())
                    .map(|i| i + 1)
                    .filter(|&i| i > 1)
            };
            let cut = after(&|c| c == ' ' || c == ',')
                .or_else(nested)
                .or_else(|| after(&|c| c == '('))
                .or_else(|| after(&|c| c == '_'))
                .unwrap_or(width);
            lines.push(chars[start..start + cut].iter().collect::<String>().trim_end().to_string());
            start += cut;
            while start < chars.len() && chars[start] == ' ' {
                start += 1;
            }
        }
        lines.push(chars[start..].iter().collect());
    }
    if lines.is_empty() {
        lines.push(String::new());
    }
    lines
}

impl TreeLayout {
    /// Lay out `graph`.
    pub fn new(graph: &RefinementGraph, opts: &TreeOptions) -> Result<TreeLayout, FigureError> {
        if graph.is_empty() {
            return Err(FigureError::Empty("a tree needs at least one node".into()));
        }
        graph.validate()?;
        if !(opts.font_size.is_finite() && (4.0..=72.0).contains(&opts.font_size)) {
            return Err(FigureError::Invalid(format!("font size {}", opts.font_size)));
        }
        let fs = opts.font_size;
        let line_h = (fs * 1.3).ceil();
        let mut boxes: Vec<NodeBox> = graph
            .nodes
            .iter()
            .map(|n| {
                let mut lines = wrap(&n.label, opts.wrap);
                if let Some(note) = &n.note {
                    lines.extend(wrap(note, opts.wrap));
                }
                let w = lines.iter().map(|l| text_size(l, fs).0).max().unwrap_or(0);
                let h = lines.len() as f64 * line_h;
                NodeBox { x: 0.0, y: 0.0, w: f64::from(w) + 2.0 * PAD_X, h: h + 2.0 * PAD_Y, lines }
            })
            .collect();
        let slot = boxes.iter().map(|b| b.w).fold(0.0, f64::max) + f64::from(opts.gap);
        // Leaves in preorder get consecutive slots.
        let mut leaf = 0usize;
        for (i, n) in graph.nodes.iter().enumerate() {
            if n.children.is_empty() {
                boxes[i].x = MARGIN + slot * (leaf as f64 + 0.5);
                leaf += 1;
            }
        }
        // Children come after their parent: centre parents, last to first.
        for i in (0..graph.nodes.len()).rev() {
            let ch = &graph.nodes[i].children;
            if let (Some(&first), Some(&last)) = (ch.first(), ch.last()) {
                boxes[i].x = (boxes[first].x + boxes[last].x) / 2.0;
            }
        }
        let depth = graph.nodes.iter().map(|n| n.depth).max().unwrap_or(0);
        let mut level_h = vec![0.0f64; depth + 1];
        for (n, b) in graph.nodes.iter().zip(&boxes) {
            level_h[n.depth] = level_h[n.depth].max(b.h);
        }
        let mut level_y = vec![MARGIN; depth + 1];
        for d in 1..=depth {
            level_y[d] = level_y[d - 1] + level_h[d - 1] + f64::from(opts.level_gap);
        }
        for (n, b) in graph.nodes.iter().zip(boxes.iter_mut()) {
            b.y = level_y[n.depth];
        }
        let width = 2.0 * MARGIN + slot * leaf as f64;
        let height = level_y[depth] + level_h[depth] + MARGIN;
        Ok(TreeLayout { boxes, width, height, slot })
    }
}

/// A refinement tree ready to draw as SVG or PNG.
#[derive(Clone, Debug)]
pub struct TreeFigure {
    graph: RefinementGraph,
    layout: TreeLayout,
    opts: TreeOptions,
}

const TITLE_H: f64 = 56.0;

impl TreeFigure {
    /// Flatten and lay out `tree`.
    pub fn new<D: Domain>(
        domain: &D,
        tree: &TaskNode<D>,
        opts: TreeOptions,
    ) -> Result<TreeFigure, FigureError> {
        TreeFigure::from_graph(RefinementGraph::new(domain, tree), opts)
    }

    /// Lay out an already flattened tree.
    pub fn from_graph(
        graph: RefinementGraph,
        opts: TreeOptions,
    ) -> Result<TreeFigure, FigureError> {
        let layout = TreeLayout::new(&graph, &opts)?;
        Ok(TreeFigure { graph, layout, opts })
    }

    /// The nodes.
    pub fn graph(&self) -> &RefinementGraph {
        &self.graph
    }

    /// Where they are drawn.
    pub fn layout(&self) -> &TreeLayout {
        &self.layout
    }

    /// The tree as Graphviz DOT text.
    pub fn dot(&self) -> String {
        self.graph.dot()
    }
}

impl Draw for TreeFigure {
    fn size(&self) -> (u32, u32) {
        let w = self.layout.width.max(560.0);
        let h = self.layout.height + TITLE_H;
        (w.ceil().min(f64::from(u32::MAX)) as u32, h.ceil().min(f64::from(u32::MAX)) as u32)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        target: Target,
    ) -> Result<(), FigureError> {
        let fs = self.opts.font_size;
        let line_h = (fs * 1.3).ceil();
        let left = |s: &str, at: (i32, i32), c: RGBColor, size: f64| {
            label(target, s, at, size, c, (HPos::Left, VPos::Center))
        };
        // Title and a key in coloured text (no shapes, so the node count stays countable).
        let title = self.opts.title.as_deref().unwrap_or("Refinement tree");
        root.draw(&left(title, (16, 16), BLACK, 18.0))?;
        let key: [(&str, RGBColor); 5] = [
            ("task", RGBColor(33, 113, 181)),
            ("method instance (attempt)", RGBColor(190, 140, 0)),
            ("command", RGBColor(100, 100, 100)),
            ("failed", stroke_of(Status::Failed)),
            ("running (dashed)", stroke_of(Status::Running)),
        ];
        let mut x = 16;
        for (word, c) in key {
            root.draw(&left(word, (x, 40), c, 13.0))?;
            x += text_size(word, 13.0).0 as i32 + 20;
        }
        let area = root.margin(TITLE_H as u32, 0, 0, 0);
        let b = &self.layout.boxes;
        // Edges: down from the parent, across, down to the child.
        let mut edges = Vec::new();
        for (i, n) in self.graph.nodes.iter().enumerate() {
            for &c in &n.children {
                let (p, q) = (&b[i], &b[c]);
                let (x0, y0) = (p.x, p.y + p.h);
                let (x1, y1) = (q.x, q.y);
                let ym = y0 + (y1 - y0) / 2.0;
                let pts = vec![
                    (x0 as i32, y0 as i32),
                    (x0 as i32, ym as i32),
                    (x1 as i32, ym as i32),
                    (x1 as i32, y1 as i32),
                ];
                let failed = self.graph.nodes[c].status == Status::Failed;
                let colour = if failed { RGBColor(230, 120, 120) } else { RGBColor(150, 150, 150) };
                edges.push(PathElement::new(pts, colour.stroke_width(1)));
            }
        }
        for e in edges {
            area.draw(&e)?;
        }
        for (n, bx) in self.graph.nodes.iter().zip(b) {
            let (x0, y0) = ((bx.x - bx.w / 2.0) as i32, bx.y as i32);
            let (x1, y1) = ((bx.x + bx.w / 2.0) as i32, (bx.y + bx.h) as i32);
            area.draw(&Rectangle::new([(x0, y0), (x1, y1)], fill_of(n.kind).filled()))?;
            let stroke = stroke_of(n.status);
            let width = if n.status == Status::Failed { 2 } else { 1 };
            let outline = vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0)];
            if n.status == Status::Running {
                area.draw(&DashedPathElement::new(outline, 4, 3, stroke.stroke_width(1)))?;
            } else {
                area.draw(&PathElement::new(outline, stroke.stroke_width(width)))?;
            }
            let text_c = match n.status {
                Status::Done => BLACK,
                s => stroke_of(s),
            };
            for (k, line) in bx.lines.iter().enumerate() {
                let y = bx.y + PAD_Y + line_h * (k as f64 + 0.5);
                let at = (bx.x as i32, y as i32);
                let centre = (HPos::Center, VPos::Center);
                area.draw(&label(target, line.clone(), at, fs, text_c, centre))?;
            }
        }
        Ok(())
    }
}

outputs!(TreeFigure);

#[cfg(test)]
mod tests {
    use super::*;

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
    fn wrapping() {
        assert_eq!(wrap("short", 22), vec!["short"]);
        let w = wrap("ReadCurrentPose(Robot(1), ObjId(2), 0, -85)", 22);
        assert!(w.iter().all(|l| l.chars().count() <= 22), "{w:?}");
        assert_eq!(w.concat().replace(' ', ""), "ReadCurrentPose(Robot(1),ObjId(2),0,-85)");
        let w = wrap("xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx", 10);
        assert_eq!(w.len(), 5);
        assert_eq!(wrap("", 10), vec![String::new()]);
        assert_eq!(wrap("a\nb", 10), vec!["a", "b"]);
    }

    #[test]
    fn layout_is_tidy() {
        let g = sample();
        let l = TreeLayout::new(&g, &TreeOptions::default()).unwrap();
        let b = &l.boxes;
        // Leaves evenly spaced in preorder: c1, c2, c3, c4.
        let leaves = [2usize, 5, 6, 7];
        for w in leaves.windows(2) {
            assert!((b[w[1]].x - b[w[0]].x - l.slot).abs() < 1e-9);
        }
        // Parents centred over their first and last child.
        assert!((b[4].x - (b[5].x + b[6].x) / 2.0).abs() < 1e-9);
        assert!((b[3].x - b[4].x).abs() < 1e-9);
        assert!((b[1].x - (b[2].x + b[7].x) / 2.0).abs() < 1e-9);
        assert!((b[0].x - b[1].x).abs() < 1e-9);
        // Deeper levels lower; same-depth boxes do not overlap.
        for (n, bx) in g.nodes.iter().zip(b) {
            if let Some(p) = n.parent {
                assert!(bx.y > b[p].y + b[p].h);
            }
            assert!(bx.w <= l.slot);
        }
        for i in 0..b.len() {
            for j in i + 1..b.len() {
                if g.nodes[i].depth == g.nodes[j].depth {
                    assert!((b[i].x - b[j].x).abs() >= l.slot - 1e-9, "{i} {j}");
                }
            }
        }
        assert!(l.width >= b.iter().map(|x| x.x + x.w / 2.0).fold(0.0, f64::max));
        let bad = TreeOptions { font_size: f64::NAN, ..TreeOptions::default() };
        assert!(TreeLayout::new(&g, &bad).is_err());
        assert!(
            TreeLayout::new(&RefinementGraph { nodes: vec![] }, &TreeOptions::default()).is_err()
        );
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

    #[test]
    fn dot_text() {
        let g = sample();
        let dot = g.dot();
        assert!(dot.starts_with("digraph refinement {") && dot.trim_end().ends_with('}'));
        let nodes = dot
            .lines()
            .filter(|l| l.trim_start().starts_with('n') && l.contains("[label="))
            .count();
        assert_eq!(nodes, g.len());
        assert_eq!(dot.matches(" -> ").count(), g.len() - 1);
        assert!(dot.contains(r#"Sub \"quoted\" \\ task"#));
        assert!(dot.contains(r"m2\nattempt 2"));
        assert!(dot.contains("color=red, fontcolor=red"));
    }
}
