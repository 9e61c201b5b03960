//! # rae-fuzz: the fuzz harness
//!
//! This room is for hostile input: it mutates the inputs the program reads
//! (the shipped scenario files, the shipped decision file, logs of real
//! runs made here) one field at a time (NaN, ±infinity, negative, 10^300,
//! a value outside its set, an id out of range, a field deleted or written
//! twice) or byte by byte (a flipped bit, bytes inserted or deleted, a cut,
//! a byte-order mark), runs each case through the program's own readers,
//! validation and a short run, and counts the cases by the stage that
//! rejected them. A case fails the harness if it panics, hangs, is
//! accepted though it must not be, or is rejected without exit code 2 or
//! without naming its field (or line).
//!
//! Cases are drawn by a proptest strategy from a seeded, deterministic
//! runner: a seed gives the same cases. Every failure found is kept under
//! `regressions/` and replayed by a test.
//!
//! It must not fix what it finds: it reports. It knows the domain only
//! through the public API of the crates it tests, and Mobipick's field
//! meanings through [`schema`].

pub mod bases;
pub mod bytes;
pub mod case;
pub mod class;
pub mod context;
pub mod driver;
pub mod json_doc;
pub mod judge;
pub mod regress;
pub mod schema;
pub mod site;
pub mod summary;
pub mod target;
pub mod toml_doc;

pub use case::{Case, Generator};
pub use class::{Class, Kind, Stage};
pub use driver::{run, Config, Report};
pub use judge::Failure;

use anyhow::Result;
use std::collections::BTreeMap;
use std::path::Path;

/// The bases of the kinds in `kinds`, made from the workspace at `root`.
pub fn load_bases(root: &Path, kinds: &[Kind]) -> Result<BTreeMap<Kind, Vec<bases::Base>>> {
    kinds.iter().map(|&k| Ok((k, bases::of_kind(k, root)?))).collect()
}
