//! # rae-cli: the `rae` command's shared pieces
//!
//! This room is for what the `rae` binary and the tools that test it share:
//! how an error becomes an exit code (2 for bad input, 1 for other
//! failures), so that a fuzz harness can check the classification without
//! starting a process for every case; standard output that a closed pipe
//! ends quietly; the command-line flags' accepted ranges. It must not know how a command runs:
//! that stays in the binary.

pub mod exit;
pub mod flags;
pub mod heatmap_log;
pub mod output;
