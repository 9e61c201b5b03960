//! The accepted range of every numeric command-line flag, checked before
//! anything runs; with the scenario fields' ranges they make the one table
//! of `RELIABILITY.md`.

use crate::exit::BadInput;
use mobipick::ranges::{Bound, FieldRange, Kind, FIELD_RANGES};

/// Most seeds one sweep may run.
pub const MAX_SEEDS: u64 = 1_000_000;
/// Most parallel runs of a sweep.
pub const MAX_JOBS: usize = 64;

/// Every numeric flag and its accepted range (`--seed` takes any 64-bit
/// unsigned integer and is not listed).
pub const FLAG_RANGES: &[FieldRange] = &[
    FieldRange {
        field: "--rollouts",
        kind: Kind::Integer,
        min: Bound::Closed(1.0),
        max: Bound::Closed(upom::MAX_ROLLOUTS as f64),
        unit: "rollouts",
    },
    FieldRange {
        field: "--deadline",
        kind: Kind::Real,
        min: Bound::Open(0.0),
        max: Bound::Closed(upom::MAX_DEADLINE_S),
        unit: "s",
    },
    FieldRange {
        field: "--workers",
        kind: Kind::Integer,
        min: Bound::Closed(1.0),
        max: Bound::Closed(upom::MAX_WORKERS as f64),
        unit: "threads",
    },
    FieldRange {
        field: "--seeds",
        kind: Kind::Integer,
        min: Bound::Closed(1.0),
        max: Bound::Closed(MAX_SEEDS as f64),
        unit: "seeds",
    },
    FieldRange {
        field: "--scenarios",
        kind: Kind::Integer,
        min: Bound::Closed(1.0),
        max: Bound::Closed(1_000_000.0),
        unit: "scenarios",
    },
    FieldRange {
        field: "--jobs",
        kind: Kind::Integer,
        min: Bound::Closed(1.0),
        max: Bound::Closed(MAX_JOBS as f64),
        unit: "runs",
    },
    FieldRange {
        field: "--speed",
        kind: Kind::Real,
        min: Bound::Closed(0.01),
        max: Bound::Closed(MAX_SPEED),
        unit: "simulated s per s",
    },
];

/// The fastest live view: beyond it pacing makes no difference.
pub const MAX_SPEED: f64 = 1e6;

/// Check a flag's value against its listed range.
pub fn check(flag: &str, value: f64) -> Result<(), BadInput> {
    let Some(r) = FLAG_RANGES.iter().find(|r| r.field == flag) else {
        return Err(BadInput(format!("`{flag}`: no accepted range is listed (a bug)")));
    };
    if r.contains(value) {
        Ok(())
    } else {
        Err(BadInput(format!("`{flag}`: must be in {} {}, got {value}", r.interval(), r.unit)))
    }
}

/// Check an optional flag.
pub fn check_opt(flag: &str, value: Option<f64>) -> Result<(), BadInput> {
    value.map_or(Ok(()), |v| check(flag, v))
}

/// The one table of accepted ranges, scenario fields then flags, as
/// Markdown (what `RELIABILITY.md` holds between its markers).
pub fn ranges_markdown() -> String {
    let mut s = String::from("| field | kind | accepted | unit |\n|---|---|---|---|\n");
    for r in FIELD_RANGES.iter().chain(FLAG_RANGES) {
        let kind = match r.kind {
            Kind::Real => "real",
            Kind::Integer => "integer",
        };
        s.push_str(&format!("| `{}` | {kind} | {} | {} |\n", r.field, r.interval(), r.unit));
    }
    // How many tables and objects a lab may have: an id is one byte.
    for (what, most) in [("tables", mobipick::MAX_TABLES), ("objects", mobipick::MAX_OBJECTS)] {
        s.push_str(&format!("| `{what}` (how many) | integer | [1, {most}] | {what} |\n"));
    }
    s
}
