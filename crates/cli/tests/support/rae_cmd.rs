//! Running the `rae` binary from the workspace root, with a scratch folder
//! per test (shared by the calibration tests).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The workspace root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// An empty folder for `test` (`prefix-test-pid`), made afresh.
pub fn scratch(prefix: &str, test: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("{prefix}-{test}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

/// `rae ARGS` from the workspace root.
pub fn rae(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rae"))
        .current_dir(root())
        .args(args)
        .output()
        .expect("rae runs")
}

/// A path as an argument.
pub fn s(p: &Path) -> &str {
    p.to_str().expect("a UTF-8 path")
}
