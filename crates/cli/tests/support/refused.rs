//! Running `rae` from a test, and checking that bad input is refused.

use std::path::PathBuf;
use std::process::Command;

/// Run `rae` with `args`: exit code, stdout, stderr.
pub fn rae(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_rae")).args(args).output().expect("rae runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Every case exits 2 with a message saying what its wrong input is.
pub fn all_refused(cases: Vec<(Vec<&str>, &str)>) {
    let mut wrong = Vec::new();
    for (args, says) in cases {
        let (code, _, err) = rae(&args);
        if code != 2 || !err.contains(says) {
            wrong.push(format!(
                "rae {}: exit {code}, wanted 2 saying `{says}`: {err}",
                args.join(" ")
            ));
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

/// Run `rae` with `args`, which must succeed: its standard output.
#[allow(dead_code)] // Not every test binary that includes this uses it.
pub fn ok(args: &[&str]) -> String {
    let (code, out, err) = rae(args);
    assert_eq!(code, 0, "rae {}: {err}", args.join(" "));
    out
}

/// A fresh folder `group/name` of this test binary's.
pub fn temp_in(group: &str, name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(group).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}
