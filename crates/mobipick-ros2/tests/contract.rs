//! The robot contract page (`docs/robot-contract.md`) against the types:
//! its generated blocks are what serialising real values gives today.

use mobipick_ros2::contract::{blocks, regenerate, REGENERATE};
use std::path::PathBuf;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn page() -> String {
    std::fs::read_to_string(repo().join("docs/robot-contract.md")).expect("the contract page")
}

#[test]
fn the_pages_generated_blocks_match_the_types() {
    let sc = mobipick::Scenario::load(&repo().join("scenarios/1.1-box-used.toml"))
        .expect("trial 1.1 loads");
    let domain = sc.domain();
    let config = mobipick_ros2::RobotConfig::load(&repo().join("ros2/robot.toml"))
        .expect("the shipped robot.toml loads")
        .resolve(&domain)
        .expect("it fits trial 1.1");
    let page = page();
    let want = regenerate(&page, &blocks(&domain, config).expect("the blocks render"))
        .expect("the page has every block's markers");
    if want != page {
        let (a, b): (Vec<&str>, Vec<&str>) = (page.lines().collect(), want.lines().collect());
        let first = a.iter().zip(&b).position(|(x, y)| x != y).unwrap_or(a.len().min(b.len()));
        panic!(
            "docs/robot-contract.md drifted from the types at line {}:\n  page: {:?}\n  types: {:?}\nrun `{REGENERATE}`",
            first + 1,
            a.get(first),
            b.get(first)
        );
    }
    assert!(page.contains(REGENERATE), "the page names the command that regenerates it");
}

/// Identifiers (dotted chains) right after each `prefix` in `text`.
fn after<'a>(text: &'a str, prefix: &str) -> Vec<&'a str> {
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(i) = rest.find(prefix) {
        let tail = &rest[i + prefix.len()..];
        let end = tail
            .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_' || c == '.'))
            .unwrap_or(tail.len());
        out.push(&tail[..end]);
        rest = &tail[end..];
    }
    out
}

/// The keyword arguments of each call `call(` in `text`.
fn kwargs<'a>(text: &'a str, call: &str) -> Vec<&'a str> {
    let mut out = Vec::new();
    for part in text.split(call).skip(1) {
        let args = &part[..part.find(')').unwrap_or(part.len())];
        out.extend(args.split(',').filter_map(|a| a.split_once('=')).map(|(k, _)| k.trim()));
    }
    out
}

#[test]
fn every_field_the_skeleton_robot_uses_is_on_the_page() {
    let robot =
        std::fs::read_to_string(repo().join("ros2/skeleton/robot.py")).expect("the skeleton robot");
    let page = page();
    let words: std::collections::BTreeSet<&str> =
        page.split(|c: char| !(c.is_ascii_alphanumeric() || c == '_')).collect();
    for line in robot.lines().filter(|l| l.starts_with("import ") || l.starts_with("from ")) {
        assert!(
            !line.contains("tests") && !line.contains("interop"),
            "the skeleton imports {line}"
        );
    }
    assert!(!robot.contains("sys.path"), "the skeleton changes its import path");
    let mut used: Vec<(&str, &str)> = Vec::new();
    for prefix in ["goal.", "fb.", "Result.", "request."] {
        for chain in after(&robot, prefix) {
            used.extend(chain.split('.').filter(|s| !s.is_empty()).map(|s| (prefix, s)));
        }
    }
    for call in ["Command.Result(", "Command.Feedback(", "NavigateToPose.Result("] {
        used.extend(kwargs(&robot, call).into_iter().map(|k| (call, k)));
    }
    for variant in after(&robot, "obs(\"") {
        used.push(("observation", variant));
    }
    assert!(used.len() > 15, "the scan found too little: {used:?}");
    let missing: Vec<_> = used.iter().filter(|(_, f)| !words.contains(f)).collect();
    assert!(
        missing.is_empty(),
        "the skeleton uses fields docs/robot-contract.md does not name: {missing:?}"
    );
}
