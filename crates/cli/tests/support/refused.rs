//! Running `rae` from a test, and checking that bad input is refused.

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
