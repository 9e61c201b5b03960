//! Shared by the behaviour tests: the converted problems on disk.
#![allow(dead_code)] // each test file uses a part

use domain_explore::Problem;
use std::path::PathBuf;

/// The converted problems' folder.
pub fn problems_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../problems/reference/explore")
}

/// The text and path of a converted problem, `set` one of auto, manual, training.
pub fn text(set: &str, name: &str) -> (String, String) {
    let path = problems_dir().join(set).join(format!("{name}.toml"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    (text, path.display().to_string())
}

/// A converted problem, parsed.
pub fn problem(set: &str, name: &str) -> Problem {
    let (t, origin) = text(set, name);
    Problem::parse(&t, &origin).unwrap_or_else(|e| panic!("{e}"))
}

/// Every converted file of a set, sorted by name.
pub fn files(set: &str) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(problems_dir().join(set))
        .expect("the set's folder exists")
        .map(|e| e.expect("a readable entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    v.sort();
    v
}
