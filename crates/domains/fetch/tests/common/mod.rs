//! Shared by the behaviour tests: the converted problems and a run helper.

#![allow(dead_code)] // each test file uses a part

use domain_fetch::{parse, Problem};
use std::path::PathBuf;
use std::sync::Arc;

/// problems/reference/fetch, from this crate.
pub fn problems_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../problems/reference/fetch")
}

/// Every converted problem file: (set/name, text), sorted.
pub fn all_files() -> Vec<(String, String)> {
    let mut out = Vec::new();
    for set in ["auto", "manual", "training", "auto_AIJ"] {
        let dir = problems_dir().join(set);
        let mut names: Vec<_> = std::fs::read_dir(&dir)
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
            .map(|e| e.expect("a directory entry").path())
            .filter(|p| p.extension().is_some_and(|x| x == "toml"))
            .collect();
        names.sort();
        for p in names {
            let text = std::fs::read_to_string(&p).expect("readable problem");
            let stem = p.file_stem().expect("a file name").to_string_lossy().to_string();
            out.push((format!("{set}/{stem}"), text));
        }
    }
    out
}

/// The text of one converted problem, `set/name`.
pub fn text(id: &str) -> String {
    let path = problems_dir().join(format!("{id}.toml"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// One converted problem, parsed.
pub fn problem(id: &str) -> Arc<Problem> {
    Arc::new(parse(&text(id), id).unwrap_or_else(|e| panic!("{e}")))
}

/// Auto problems of both kinds (fetch alone, fetch then an emergency), on
/// maps of 4 to 10 locations, some with the charger on a second robot.
pub const SAMPLE: [&str; 12] = [
    "auto/problem3",
    "auto/problem10",
    "auto/problem17",
    "auto/problem52",
    "auto/problem66",
    "auto/problem80",
    "auto/problem100",
    "auto/problem26",
    "auto/problem33",
    "auto/problem40",
    "auto/problem110",
    "auto/problem118",
];
