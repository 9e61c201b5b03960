//! Shared by the behaviour tests: the converted problems on disk.

#![allow(dead_code)] // each test file uses a part of it

use domain_rescue::Problem;
use std::path::PathBuf;

/// The converted problems' folder.
pub fn problems_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../problems/reference/rescue")
}

/// The text and origin of `set/name.toml`.
pub fn text(set: &str, name: &str) -> (String, String) {
    let path = problems_dir().join(set).join(format!("{name}.toml"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    (text, format!("{set}/{name}.toml"))
}

/// A converted problem, parsed.
pub fn problem(set: &str, name: &str) -> Problem {
    let (text, origin) = text(set, name);
    Problem::parse(&text, &origin).unwrap_or_else(|e| panic!("{e}"))
}

/// Every problem file of a set, by name, sorted by problem number.
pub fn names(set: &str) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(problems_dir().join(set))
        .expect("the converted problems are committed")
        .map(|e| e.expect("a readable folder").file_name().to_string_lossy().into_owned())
        .filter_map(|f| f.strip_suffix(".toml").map(str::to_string))
        .collect();
    names.sort_by_key(|n| n.trim_start_matches("problem").parse::<u32>().unwrap_or(u32::MAX));
    names
}

/// The weather over the surveyed location of an auto problem.
pub fn weather(p: &Problem) -> String {
    p.map.weather.first().map(|w| format!("{:?}", w.1)).unwrap_or_default()
}
