//! The harness's vocabulary: which input, which mutation, which stage.

use std::fmt;

/// The three inputs the harness mutates.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Kind {
    /// A scenario file (TOML), read by `mobipick::Scenario`.
    Scenario,
    /// A saved decision (JSON), read by `upom::Decision::parse_for`.
    Decision,
    /// A run log (JSON lines), read by `runlog::LineReader`.
    Log,
}

impl Kind {
    /// Every kind, in report order.
    pub const ALL: [Kind; 3] = [Kind::Scenario, Kind::Decision, Kind::Log];

    /// Its name in reports and regression files.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Scenario => "scenario",
            Kind::Decision => "decision",
            Kind::Log => "log",
        }
    }

    /// The kind named `name`.
    pub fn from_name(name: &str) -> Option<Kind> {
        Kind::ALL.into_iter().find(|k| k.name() == name)
    }

    /// The file extension of its inputs.
    pub fn extension(self) -> &'static str {
        match self {
            Kind::Scenario => "toml",
            Kind::Decision => "json",
            Kind::Log => "jsonl",
        }
    }

    /// The mutation classes that apply to this kind (a scenario names its
    /// tables and objects, so it has no ids to put out of range).
    pub fn classes(self) -> Vec<Class> {
        Class::ALL
            .into_iter()
            .filter(|c| self != Kind::Scenario || *c != Class::OutOfRangeId)
            .collect()
    }
}

impl fmt::Display for Kind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// One way of changing an input: one field, or raw bytes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Class {
    /// A number becomes NaN.
    Nan,
    /// A number becomes +infinity.
    PosInf,
    /// A number becomes -infinity.
    NegInf,
    /// A number becomes negative (`-|v|`, or -1 for 0).
    Negative,
    /// A number becomes 10^300.
    Huge,
    /// An enum tag, a reference by name or a camera view takes a value
    /// outside its set.
    OutsideSet,
    /// A table, object, robot, method, root, decision or command id goes
    /// out of range.
    OutOfRangeId,
    /// A field (or an element of a set or tuple) is deleted.
    Deleted,
    /// A field (or an element) is written twice.
    Duplicated,
    /// One bit of one byte flips.
    ByteFlip,
    /// A few bytes are inserted.
    ByteInsert,
    /// A few bytes are deleted.
    ByteDelete,
    /// The input is cut short.
    Truncate,
    /// A UTF-8 byte-order mark is inserted (at the start or a line's start).
    Bom,
}

impl Class {
    /// Every class, in report order.
    pub const ALL: [Class; 14] = [
        Class::Nan,
        Class::PosInf,
        Class::NegInf,
        Class::Negative,
        Class::Huge,
        Class::OutsideSet,
        Class::OutOfRangeId,
        Class::Deleted,
        Class::Duplicated,
        Class::ByteFlip,
        Class::ByteInsert,
        Class::ByteDelete,
        Class::Truncate,
        Class::Bom,
    ];

    /// Its name in reports and regression files.
    pub fn name(self) -> &'static str {
        match self {
            Class::Nan => "nan",
            Class::PosInf => "+inf",
            Class::NegInf => "-inf",
            Class::Negative => "negative",
            Class::Huge => "1e300",
            Class::OutsideSet => "outside_set",
            Class::OutOfRangeId => "out_of_range_id",
            Class::Deleted => "deleted",
            Class::Duplicated => "duplicated",
            Class::ByteFlip => "byte_flip",
            Class::ByteInsert => "byte_insert",
            Class::ByteDelete => "byte_delete",
            Class::Truncate => "truncate",
            Class::Bom => "bom",
        }
    }

    /// The class named `name`.
    pub fn from_name(name: &str) -> Option<Class> {
        Class::ALL.into_iter().find(|c| c.name() == name)
    }

    /// Whether it changes raw bytes (no field: its errors must give a line).
    pub fn is_raw(self) -> bool {
        matches!(
            self,
            Class::ByteFlip | Class::ByteInsert | Class::ByteDelete | Class::Truncate | Class::Bom
        )
    }

    /// Whether it replaces a number.
    pub fn is_numeric(self) -> bool {
        matches!(self, Class::Nan | Class::PosInf | Class::NegInf | Class::Negative | Class::Huge)
    }
}

impl fmt::Display for Class {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// How far a case got: the stage that rejected it, or accepted.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Stage {
    /// Syntax or types: not a document of the input's shape.
    Parse,
    /// The domain's validation (or the log schema's rules).
    Validation,
    /// It passed validation and was run (a scenario run, a decision
    /// planned, a log's heatmap built), and the run failed.
    Run,
    /// It passed everything.
    Accepted,
}

impl Stage {
    /// Every stage, in order.
    pub const ALL: [Stage; 4] = [Stage::Parse, Stage::Validation, Stage::Run, Stage::Accepted];

    /// Its name in reports.
    pub fn name(self) -> &'static str {
        match self {
            Stage::Parse => "parse",
            Stage::Validation => "validation",
            Stage::Run => "run",
            Stage::Accepted => "accepted",
        }
    }
}

impl fmt::Display for Stage {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}
