//! The laid-out refinement tree drawn as SVG or PNG: title, colour key,
//! elbow edges and the node boxes with their wrapped labels.

use super::layout::PAD_Y;
use super::{fill_of, stroke_of, RefinementGraph, Status, TreeLayout, TreeOptions};
use crate::error::FigureError;
use crate::render::{label, outputs, text_size, Draw, Target};
use opmodel::{Domain, TaskNode};
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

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
