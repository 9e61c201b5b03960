//! The refinement tree of a root task: tasks, the method instances tried on
//! them (retries marked "attempt k") and the commands they ran, as Graphviz
//! DOT text, and as SVG/PNG laid out by this crate (a top-down tidy tree:
//! leaves evenly spaced, parents centred over their children), so no
//! Graphviz is needed. Generic over any [`Domain`].
//!
//! [`Domain`]: opmodel::Domain

mod dot;
mod figure;
mod graph;
mod layout;

pub use dot::tree_dot;
pub use figure::TreeFigure;
pub use graph::{NodeKind, RefinementGraph, Status, TreeNode};
pub use layout::{wrap, NodeBox, TreeLayout, TreeOptions};

use plotters::style::RGBColor;

// Node colours, shared by the DOT text and the drawing.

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
