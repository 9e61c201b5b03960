//! Checks or rewrites the generated blocks of `docs/robot-contract.md`
//! (trial 1.1 with the shipped `ros2/robot.toml`).
//!
//! `cargo run -p mobipick-ros2 --example contract -- --write` rewrites the
//! page; without `--write` it exits 1 when the page is out of date.

use mobipick_ros2::contract::{blocks, regenerate};
use std::path::PathBuf;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let sc = mobipick::Scenario::load(&root.join("scenarios/1.1-box-used.toml"))?;
    let domain = sc.domain();
    let config =
        mobipick_ros2::RobotConfig::load(&root.join("ros2/robot.toml"))?.resolve(&domain)?;
    let path = root.join("docs/robot-contract.md");
    let page = std::fs::read_to_string(&path)?;
    let new = regenerate(&page, &blocks(&domain, config)?)?;
    let write = std::env::args().any(|a| a == "--write");
    if new == page {
        println!("{}: up to date", path.display());
    } else if write {
        std::fs::write(&path, new)?;
        println!("{}: rewritten", path.display());
    } else {
        eprintln!("{}: out of date (run with --write)", path.display());
        std::process::exit(1);
    }
    Ok(())
}
