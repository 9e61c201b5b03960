//! # rae-eval: how the acting modes compare over many scenarios
//!
//! This room is for evaluations: a [`Plan`] (modes and their planning
//! budgets, times scenarios, times seeds, all drawn from one master seed),
//! running one deterministic share of it ([`Shard`], in parallel over
//! threads with a domain's [`Runner`], results in plan order), the
//! [`Row`] of every run (CSV and JSON lines), and the [`Summary`]: paired
//! differences against RAE alone, mean utility, collection, success and
//! retry ratios, every interval over the scenarios ([`cluster`]), and its
//! [`markdown`] tables. Shares written by separate processes (a batch
//! cluster's array tasks) [`merge`] into the summary of one unsharded run: rows are sorted before anything is summed, and
//! wall-clock figures stand apart in [`Timing`].
//!
//! It must not know about terminals, command lines, exit codes or batch
//! schedulers, nor about any domain: the `rae` binary turns flags into a
//! plan, runs its runs (Mobipick's generated scenarios, a benchmark
//! domain's problem files), draws progress and prints; Slurm (or anything
//! else) only starts the shares.

pub mod cluster;
mod error;
pub mod markdown;
mod merge;
mod plan;
mod row;
mod run;
pub mod stats;
mod summarise;
mod summary;

pub use error::EvalError;
pub use merge::{merge, read_shares, write_share, ShardMeta, Shares};
pub use plan::{
    parse_ucb, ucb_name, Arm, Mode, Plan, Rule, RunSpec, Shard, MAX_EXPLORATION, MAX_RUNS,
    MAX_SHARDS, RAW_EXPLORATION,
};
pub use row::{read_csv, read_jsonl, write_csv, write_jsonl, Row, CSV_HEADER};
pub use run::{run_share, Runner};
pub use summarise::summarise;
pub use summary::{
    IntervalOver, ModeSummary, ModeTiming, Paired, PlanInfo, ShardTiming, Summary, Timing,
};
pub use upom::Ucb;
