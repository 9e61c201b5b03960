//! # learn: decision datasets
//!
//! This room is for the data that learning takes from planning: the rows
//! of a run's planner decisions ([`rae::examples::DecisionRow`]: the
//! domain's context and candidate features, each candidate's Q and visits,
//! the choice, and the utility its root task then earned), with the
//! facts of the run they came from ([`RunInfo`]), written as one Arrow IPC
//! file ([`write_file`]) whose columns are documented in
//! `docs/learning-data.md` and which Python opens in one line
//! (`pyarrow.ipc.open_file(path).read_all()`).
//!
//! It must not know about any domain, command line or way of generating
//! problems: the `rae learn data` command runs the problems and hands the
//! rows here; training and models live elsewhere.

mod columns;
mod file;

pub use columns::{batch, RunInfo, RunRows};
pub use file::{read_file, write_file, DataError, Meta, FORMAT, FORMAT_VERSION, META_KEY};
