//! The guide's example of setting the actor up is the crate's doctest
//! (which `cargo test --doc` runs), line for line: the two cannot drift.

use std::path::Path;

/// The lines of the first ```` ``` ```` block of the crate docs.
fn doctest() -> Vec<String> {
    let lib = include_str!("../src/lib.rs");
    let lines: Vec<&str> = lib.lines().take_while(|l| l.starts_with("//!")).collect();
    let fences: Vec<usize> =
        lines.iter().enumerate().filter(|(_, l)| l.trim() == "//! ```").map(|(i, _)| i).collect();
    assert!(fences.len() >= 2, "the crate docs hold a code block");
    lines[fences[0] + 1..fences[1]]
        .iter()
        .map(|l| l.strip_prefix("//! ").or_else(|| l.strip_prefix("//!")).unwrap_or(l).to_string())
        .collect()
}

/// The lines of the guide's example between its markers, without fences.
fn guide() -> Vec<String> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/writing-a-domain.md");
    let text = std::fs::read_to_string(path).expect("docs/writing-a-domain.md");
    let (_, rest) = text.split_once("<!-- actor-example:begin -->").expect("the begin marker");
    let (block, _) = rest.split_once("<!-- actor-example:end -->").expect("the end marker");
    let block = block.trim().strip_prefix("```rust").expect("a rust block");
    let block = block.strip_suffix("```").expect("a closed block");
    block.trim_matches('\n').lines().map(str::to_string).collect()
}

#[test]
fn the_guides_actor_example_is_the_crate_doctest() {
    let (doc, guide) = (doctest(), guide());
    assert!(doc.len() > 50, "the doctest is a whole program");
    for (k, (d, g)) in doc.iter().zip(&guide).enumerate() {
        assert_eq!(d, g, "line {} of the example differs", k + 1);
    }
    assert_eq!(doc.len(), guide.len(), "the two examples differ in length");
}
