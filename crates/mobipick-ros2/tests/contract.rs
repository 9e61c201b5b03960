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
