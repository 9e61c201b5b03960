//! The tidy top-down layout of a refinement tree: drawing options, label
//! wrapping and each node's box.

use super::RefinementGraph;
use crate::error::FigureError;
use crate::render::text_size;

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
pub(super) const PAD_Y: f64 = 4.0;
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tree::graph::tests::sample;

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
}
