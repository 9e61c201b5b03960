//! Exit codes: 0 success, 1 a failure of the run, 2 bad input (an invalid
//! file or flag, a missing named file). Never 101: no panic reaches `main`.

use std::fmt;

/// Bad input found by the command itself (a flag that makes no sense,
/// files of mixed kinds): exit code 2.
#[derive(Debug)]
pub struct BadInput(pub String);

impl fmt::Display for BadInput {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for BadInput {}

/// Exit code for bad input.
pub const BAD_INPUT: u8 = 2;
/// Exit code for any other failure.
pub const FAILURE: u8 = 1;

/// Whether an error (anywhere in its chain) says the input was bad.
pub fn is_bad_input(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.is::<BadInput>()
            || c.is::<mobipick::ScenarioError>()
            || c.downcast_ref::<runlog::LogError>().is_some_and(runlog::LogError::is_bad_input)
            || c.downcast_ref::<upom::PlanError>().is_some_and(upom::PlanError::is_bad_input)
    })
}

/// The exit code for an error.
pub fn exit_code(e: &anyhow::Error) -> u8 {
    if is_bad_input(e) {
        BAD_INPUT
    } else {
        FAILURE
    }
}
