//! A Python virtual environment with pinned PyPI packages, for the tests
//! that check our files with other people's code: made once under the
//! cargo target dir, in a temporary folder renamed into place, and reused
//! while every package imports at its pinned version. No skipping: if it
//! cannot be made, the test fails. Included with `#[path]` by each test
//! that needs it (tests of different packages cannot share a module).

#![allow(dead_code)] // each including test uses a part

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

/// The packages of the Foxglove checks (the MCAP reader, Foxglove's
/// published protobuf schemas, the WebSocket client).
pub const FOXGLOVE: [(&str, &str); 4] = [
    ("mcap", "1.6.0"),
    ("foxglove-schemas-protobuf", "0.4.0"),
    ("protobuf", "7.37.1"),
    ("websockets", "17.4"),
];

/// The modules the Foxglove checks import.
pub const FOXGLOVE_IMPORTS: &str =
    "mcap.reader, websockets.asyncio.client, foxglove_schemas_protobuf.SceneUpdate_pb2";

/// Run a command; its standard output, or a failed test naming `what`.
pub fn sh(cmd: &mut Command, what: &str) -> String {
    let out = cmd.output().unwrap_or_else(|e| panic!("{what}: cannot start {cmd:?}: {e}"));
    assert!(
        out.status.success(),
        "{what} failed ({}):\n{}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("utf-8 output")
}

fn venv_python(venv: &Path) -> PathBuf {
    if cfg!(windows) {
        venv.join("Scripts").join("python.exe")
    } else {
        venv.join("bin").join("python")
    }
}

/// Whether `python` has every package at its pinned version and imports
/// `imports` (comma-separated modules).
fn ready(python: &Path, packages: &[(&str, &str)], imports: &str) -> bool {
    let versions: Vec<String> =
        packages.iter().map(|(p, v)| format!("m.version('{p}') == '{v}'")).collect();
    let check =
        format!("import importlib.metadata as m, {imports}; assert {}", versions.join(" and "));
    python.exists()
        && Command::new(python).args(["-c", &check]).output().is_ok_and(|o| o.status.success())
}

/// The Python of the venv `name` under `root` (the test's
/// `CARGO_TARGET_TMPDIR`) with `packages` installed, made if missing.
pub fn python_with(root: &Path, name: &str, packages: &[(&str, &str)], imports: &str) -> PathBuf {
    let venv = root.join(name);
    let python = venv_python(&venv);
    if ready(&python, packages, imports) {
        return python;
    }
    let tmp = root.join(format!("{name}.tmp-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&tmp);
    sh(Command::new("python3").args(["-m", "venv"]).arg(&tmp), "python3 -m venv");
    let pins: Vec<String> = packages.iter().map(|(p, v)| format!("{p}=={v}")).collect();
    sh(
        Command::new(venv_python(&tmp))
            .args(["-m", "pip", "install", "--quiet", "--disable-pip-version-check"])
            .args(["--no-input", "--timeout", "60"])
            .args(&pins),
        "pip install",
    );
    assert!(ready(&venv_python(&tmp), packages, imports), "{pins:?} do not import after install");
    // Publish it; a concurrent test run may have won the race.
    if venv.exists() && !ready(&python, packages, imports) {
        let _ = std::fs::remove_dir_all(&venv);
    }
    if std::fs::rename(&tmp, &venv).is_err() {
        let _ = std::fs::remove_dir_all(&tmp);
    }
    assert!(ready(&python, packages, imports), "no usable venv at {}", venv.display());
    python
}

/// The Python of the Foxglove checks, made once per test process (the
/// same venv for every test that checks Foxglove's side).
pub fn foxglove_python() -> PathBuf {
    static PYTHON: OnceLock<PathBuf> = OnceLock::new();
    PYTHON
        .get_or_init(|| {
            let root = Path::new(env!("CARGO_TARGET_TMPDIR"));
            python_with(root, "mobipick-foxglove-py-venv", &FOXGLOVE, FOXGLOVE_IMPORTS)
        })
        .clone()
}
