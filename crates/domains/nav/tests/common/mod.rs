//! Shared helpers of the behaviour tests: the converted problems on disk.
#![allow(dead_code)] // each test file uses a part

use std::path::PathBuf;

use domain_nav::Problem;

/// problems/reference/nav at the workspace root.
pub fn problems_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../problems/reference/nav")
}

/// Every converted file of a set (auto, manual, training), sorted by number.
pub fn files(set: &str) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(problems_dir().join(set))
        .expect("the converted problems are committed")
        .map(|e| e.expect("a readable directory entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    v.sort_by_key(|p| number(p));
    v
}

fn number(p: &std::path::Path) -> u32 {
    let stem = p.file_stem().and_then(|s| s.to_str()).unwrap_or("");
    stem.trim_start_matches("problem").parse().unwrap_or(u32::MAX)
}

/// The text of `set/name.toml`.
pub fn text(set: &str, name: &str) -> String {
    let p = problems_dir().join(set).join(format!("{name}.toml"));
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// The parsed problem `set/name`.
pub fn problem(set: &str, name: &str) -> Problem {
    let origin = format!("{set}/{name}.toml");
    Problem::parse(&text(set, name), &origin).unwrap_or_else(|e| panic!("{e}"))
}
