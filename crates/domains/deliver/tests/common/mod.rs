//! Helpers the behaviour tests share: the converted problems and runs.

#![allow(dead_code)] // each test file uses a part

use std::path::PathBuf;

use domain_deliver::{Deliver, Problem};
use suite::{Rules, RunResult, RunSpec, Suite};

/// The converted problems' folder.
pub fn problems_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../problems/reference/deliver")
}

/// Every converted problem: (set/name, text), sorted.
pub fn all_problems() -> Vec<(String, String)> {
    let mut out = Vec::new();
    for set in ["auto", "manual"] {
        let dir = problems_dir().join(set);
        let mut files: Vec<_> = std::fs::read_dir(&dir)
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
            .map(|e| e.expect("a readable entry").path())
            .filter(|p| p.extension().is_some_and(|x| x == "toml"))
            .collect();
        files.sort();
        for f in files {
            let text = std::fs::read_to_string(&f).expect("a readable problem");
            let stem = f.file_stem().expect("a file name").to_string_lossy().to_string();
            out.push((format!("{set}/{stem}"), text));
        }
    }
    out
}

/// One problem's text by `set/name`.
pub fn text(name: &str) -> String {
    let path = problems_dir().join(format!("{name}.toml"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// One problem's domain.
pub fn domain(name: &str) -> Deliver {
    Deliver::new(Problem::parse(&text(name), name).unwrap_or_else(|e| panic!("{e}")))
}

/// Run a problem through the suite.
pub fn run(name: &str, mode: rae::Mode, seed: u64, rules: Rules) -> RunResult {
    let spec = RunSpec { mode, seed, rules };
    domain_deliver::DomainSuite
        .run(&text(name), name, &spec)
        .unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// UPOM with `rollouts` rollouts, the reference's depth and exploration.
pub fn plan(rollouts: u32) -> rae::Mode {
    rae::Mode::Plan(upom::Settings { rollouts: Some(rollouts), ..upom::Settings::default() })
}
