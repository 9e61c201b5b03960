//! A site: one field of a parsed input that a structured mutation can
//! change, with what the harness knows of its meaning (so that it can pick
//! the sites a class applies to, and say whether the change must be
//! rejected).

use crate::class::Class;

/// What a field holds, as far as the mutations care.
#[derive(Clone, Debug, PartialEq)]
pub enum Leaf {
    /// A number (`integer`: written without a fraction or exponent).
    Number {
        /// Its value.
        value: f64,
        /// Whether it is written as an integer.
        integer: bool,
    },
    /// A string.
    Text(String),
    /// Anything else (a boolean, null, an array or a table as a whole).
    Other,
}

/// A field whose values come from a set: the outside-set mutation applies.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SetKind {
    /// An enum tag: a string value or a variant's key.
    Tag,
    /// A reference to a table by name.
    Reference,
    /// A camera pan that must be in the pan set.
    Pan,
    /// A camera lift that must be in the lift set.
    Lift,
}

/// A field holding an id: the out-of-range mutation applies.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum IdKind {
    /// Mobipick's robot.
    Robot,
    /// A table of the layout.
    Table,
    /// An object of the layout.
    Object,
    /// A refinement method of the domain.
    Method,
    /// A root task of a run (logs).
    Root,
    /// A decision of a run (logs).
    Decision,
    /// A command of a run (logs).
    Command,
    /// A candidate of a decision (`chosen`, `choice`; logs).
    Candidate,
    /// A rollout's index among its decision's rollouts (logs).
    Rollout,
}

/// What a number means, where the harness must decide whether a negative
/// value or 10^300 can be meant.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Meaning {
    /// A position or heading: negative values are fine, 10^300 is not.
    Coordinate,
    /// A time, cost or duration (seconds), a probability or a size: never
    /// negative, never 10^300.
    Magnitude,
    /// A utility, reward or Q: negative is possible; 10^300 is not a
    /// coordinate, size, time or probability, so the harness accepts either.
    Value,
    /// A count, an id, a joint angle or a bit set (an integer): never
    /// negative (unsigned), never 10^300 (not an integer).
    Integer,
    /// A scenario field: `mobipick::ranges::FIELD_RANGES` decides.
    Ranged,
}

/// One mutable field of a parsed input; `L` says where it is.
#[derive(Clone, Debug)]
pub struct Site<L> {
    /// The field as a path (`objects[2].reward`, `record.entries[6].cost`,
    /// `candidates[1].q`).
    pub path: String,
    /// Where it is in the input.
    pub loc: L,
    /// What it holds.
    pub leaf: Leaf,
    /// Its set, if its values come from one.
    pub set: Option<SetKind>,
    /// Its id kind, if it is an id.
    pub id: Option<IdKind>,
    /// What a number in it means.
    pub meaning: Meaning,
    /// Whether it can be deleted or duplicated (a key, or an element of an
    /// array).
    pub removable: bool,
    /// Whether it is inside a log's domain payload (`task`, `command`,
    /// `state`), which the domain-free log reader does not decode.
    pub payload: bool,
    /// Sites are drawn by group first (so that a few big groups, like the
    /// sixteen object beliefs of a state, do not drown the others).
    pub group: String,
}

impl<L> Site<L> {
    /// Whether `class` can be applied here.
    pub fn admits(&self, class: Class) -> bool {
        match class {
            c if c.is_numeric() => matches!(self.leaf, Leaf::Number { .. }),
            Class::OutsideSet => self.set.is_some(),
            Class::OutOfRangeId => self.id.is_some(),
            Class::Deleted | Class::Duplicated => self.removable,
            _ => false,
        }
    }

    /// The stratum of this site for `class`: for a number, its meaning;
    /// for a value outside its set, the set's kind; for an id, the id's
    /// kind; else one for all.
    pub fn stratum(&self, class: Class) -> String {
        match class {
            c if c.is_numeric() => format!("{:?}", self.meaning),
            Class::OutsideSet => format!("{:?}", self.set),
            Class::OutOfRangeId => format!("{:?}", self.id),
            _ => String::new(),
        }
    }

    /// The last segment of the path without its index (`reward` of
    /// `objects[2].reward`, `size` of `objects[0].size[1]`).
    pub fn leaf_name(&self) -> &str {
        leaf_name(&self.path)
    }

    /// The path of the field that holds this one (`objects[2]` of
    /// `objects[2].reward`), empty at the top.
    pub fn parent(&self) -> &str {
        parent(&self.path)
    }
}

/// The last named segment of a path, indices dropped.
pub fn leaf_name(path: &str) -> &str {
    let mut p = path;
    while let Some(stripped) = p.strip_suffix(']') {
        match stripped.rfind('[') {
            Some(i) => p = &stripped[..i],
            None => break,
        }
    }
    p.rsplit('.').next().unwrap_or(p)
}

/// The path of the enclosing field: up to the last `.` or `[`.
pub fn parent(path: &str) -> &str {
    match path.rfind(['.', '[']) {
        Some(i) => &path[..i],
        None => "",
    }
}

/// The number a numeric class puts in place of `value`.
pub fn replacement(class: Class, value: f64) -> f64 {
    match class {
        Class::Nan => f64::NAN,
        Class::PosInf => f64::INFINITY,
        Class::NegInf => f64::NEG_INFINITY,
        Class::Huge => 1e300,
        Class::Negative if value > 0.0 => -value,
        Class::Negative => value - 1.0,
        _ => value,
    }
}

/// Whether replacing a number of this meaning by `class` must be rejected
/// (the harness's policy; `RELIABILITY.md`, "Fuzzing", explains it): NaN and the
/// infinities always; 10^300 unless the number is a utility; a negative
/// value for magnitudes and integers.
pub fn number_must_be_rejected(meaning: Meaning, class: Class) -> bool {
    match class {
        Class::Nan | Class::PosInf | Class::NegInf => true,
        Class::Huge => meaning != Meaning::Value,
        Class::Negative => matches!(meaning, Meaning::Magnitude | Meaning::Integer),
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn leaf_names_and_parents() {
        assert_eq!(leaf_name("objects[2].reward"), "reward");
        assert_eq!(leaf_name("objects[0].size[1]"), "size");
        assert_eq!(leaf_name("record.entries[4].task.Drive[1]"), "Drive");
        assert_eq!(leaf_name("t"), "t");
        assert_eq!(parent("objects[2].reward"), "objects[2]");
        assert_eq!(parent("objects[2]"), "objects");
        assert_eq!(parent("t"), "");
    }

    #[test]
    fn replacements() {
        assert!(replacement(Class::Nan, 1.0).is_nan());
        assert_eq!(replacement(Class::Negative, 2.5), -2.5);
        assert_eq!(replacement(Class::Negative, 0.0), -1.0);
        assert_eq!(replacement(Class::Negative, -3.0), -4.0);
        assert_eq!(replacement(Class::Huge, 3.0), 1e300);
        assert!(number_must_be_rejected(Meaning::Coordinate, Class::Huge));
        assert!(!number_must_be_rejected(Meaning::Coordinate, Class::Negative));
        assert!(!number_must_be_rejected(Meaning::Value, Class::Huge));
    }
}
