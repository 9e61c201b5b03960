//! Exit codes: 0 success, 1 a failure of the run, 2 bad input (an invalid
//! file or flag, a missing named file), 130 a run stopped by SIGINT or
//! SIGTERM (its partial result printed, its log files closed). Never 101:
//! no panic reaches `main`.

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
/// Exit code of a run stopped by SIGINT or SIGTERM (128 + SIGINT, as a
/// shell reports an interrupted command; SIGTERM too, as the handler
/// cannot tell them apart).
pub const INTERRUPTED: u8 = 130;

/// A run stopped by SIGINT or SIGTERM, after its partial result was out.
#[derive(Debug)]
pub struct Interrupted;

impl fmt::Display for Interrupted {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("stopped by SIGINT or SIGTERM: the result printed is partial")
    }
}

impl std::error::Error for Interrupted {}

/// Whether an error (anywhere in its chain) says the input was bad.
pub fn is_bad_input(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.is::<BadInput>()
            || c.is::<mobipick::ScenarioError>()
            || c.downcast_ref::<runlog::LogError>().is_some_and(runlog::LogError::is_bad_input)
            || c.downcast_ref::<upom::PlanError>().is_some_and(upom::PlanError::is_bad_input)
            || c.downcast_ref::<calibrate::CalibrateError>()
                .is_some_and(calibrate::CalibrateError::is_bad_input)
    })
}

/// The exit code for an error.
pub fn exit_code(e: &anyhow::Error) -> u8 {
    if e.chain().any(|c| c.is::<Interrupted>()) {
        INTERRUPTED
    } else if is_bad_input(e) {
        BAD_INPUT
    } else {
        FAILURE
    }
}
