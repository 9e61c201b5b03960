//! The refinement tree as Graphviz DOT text: tasks as boxes, attempts as
//! ellipses, commands as rounded boxes; failures red, running nodes dashed.

use super::{fill_of, NodeKind, RefinementGraph, Status};
use opmodel::{Domain, TaskNode};
use plotters::style::RGBColor;
use std::fmt::Write;

impl RefinementGraph {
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

/// The refinement tree of `tree` as Graphviz DOT text.
pub fn tree_dot<D: Domain>(domain: &D, tree: &TaskNode<D>) -> String {
    RefinementGraph::new(domain, tree).dot()
}

#[cfg(test)]
mod tests {
    use crate::tree::graph::tests::sample;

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
