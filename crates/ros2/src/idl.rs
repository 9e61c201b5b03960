//! A small parser of ROS 2 interface files (`.msg`, `.srv`, `.action`), after
//! `rosidl_adapter`'s rules: the fields and constants of each part, so that
//! tests can compare them with the Rust wire types (see [`crate::layout`]).

use std::fmt;
use std::path::{Path, PathBuf};

use thiserror::Error;

/// The kind of an interface file, from its extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A `.msg`: one part.
    Msg,
    /// A `.srv`: request, response.
    Srv,
    /// An `.action`: goal, result, feedback.
    Action,
}

impl Kind {
    /// The kind of `path` by its extension.
    pub fn of(path: &Path) -> Option<Kind> {
        match path.extension()?.to_str()? {
            "msg" => Some(Kind::Msg),
            "srv" => Some(Kind::Srv),
            "action" => Some(Kind::Action),
            _ => None,
        }
    }

    /// The file extension (and the package subfolder) of this kind.
    pub fn extension(self) -> &'static str {
        match self {
            Kind::Msg => "msg",
            Kind::Srv => "srv",
            Kind::Action => "action",
        }
    }

    /// The names of the parts, in file order.
    pub fn part_names(self) -> &'static [&'static str] {
        match self {
            Kind::Msg => &["message"],
            Kind::Srv => &["request", "response"],
            Kind::Action => &["goal", "result", "feedback"],
        }
    }
}

/// Defines [`Primitive`] from `Variant "ros name" "rust type"` rows.
macro_rules! primitives {
    ($($v:ident $n:literal $rust:literal,)*) => {
        /// A primitive (non-string) ROS 2 type.
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub enum Primitive {
            $(#[doc = concat!("`", $n, "` (Rust `", $rust, "`).")] $v,)*
        }

        impl Primitive {
            /// The primitive named `s` in an interface file.
            pub fn parse(s: &str) -> Option<Primitive> {
                match s {
                    $($n => Some(Primitive::$v),)*
                    _ => None,
                }
            }

            /// Its name in interface files.
            pub fn name(self) -> &'static str {
                match self {
                    $(Primitive::$v => $n,)*
                }
            }

            /// The Rust type that serializes as it.
            pub fn rust_name(self) -> &'static str {
                match self {
                    $(Primitive::$v => $rust,)*
                }
            }
        }
    };
}

// `byte` (an octet) and `char` (8 bits in ROS 2) are one byte on the wire.
primitives! {
    Bool "bool" "bool",
    Byte "byte" "u8",
    Char "char" "u8",
    Int8 "int8" "i8",
    UInt8 "uint8" "u8",
    Int16 "int16" "i16",
    UInt16 "uint16" "u16",
    Int32 "int32" "i32",
    UInt32 "uint32" "u32",
    Int64 "int64" "i64",
    UInt64 "uint64" "u64",
    Float32 "float32" "f32",
    Float64 "float64" "f64",
}

impl Primitive {
    /// The type CDR encodes it as: `byte` and `char` are `uint8` on the wire.
    pub fn wire(self) -> Primitive {
        match self {
            Primitive::Byte | Primitive::Char => Primitive::UInt8,
            p => p,
        }
    }

    /// The range of an integer type (`byte`/`char` as `uint8`), else `None`.
    fn int_range(self) -> Option<(i128, i128)> {
        let bits = match self.wire() {
            Primitive::Int8 | Primitive::UInt8 => 8,
            Primitive::Int16 | Primitive::UInt16 => 16,
            Primitive::Int32 | Primitive::UInt32 => 32,
            Primitive::Int64 | Primitive::UInt64 => 64,
            _ => return None,
        };
        let signed = matches!(
            self,
            Primitive::Int8 | Primitive::Int16 | Primitive::Int32 | Primitive::Int64
        );
        Some(if signed {
            (-(1i128 << (bits - 1)), (1i128 << (bits - 1)) - 1)
        } else {
            (0, (1i128 << bits) - 1)
        })
    }
}

/// The element type of a field, without its array suffix.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum BaseType {
    /// A primitive.
    Primitive(Primitive),
    /// `string`, `wstring`, optionally bounded (`string<=N`).
    String {
        /// `wstring` rather than `string`.
        wide: bool,
        /// The `<=N` bound.
        bound: Option<usize>,
    },
    /// A message type: `pkg/Type`, or `Type` of the file's own package.
    Named {
        /// The package as written (`None`: the file's own package).
        package: Option<String>,
        /// The type name.
        name: String,
    },
}

/// The array suffix of a field's type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Array {
    /// No suffix.
    Single,
    /// `T[]`.
    Unbounded,
    /// `T[N]`.
    Fixed(usize),
    /// `T[<=N]`.
    Bounded(usize),
}

/// A field's or constant's type as written.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FieldType {
    /// The element type.
    pub base: BaseType,
    /// The array suffix.
    pub array: Array,
}

impl fmt::Display for BaseType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BaseType::Primitive(p) => f.write_str(p.name()),
            BaseType::String { wide, bound } => {
                f.write_str(if *wide { "wstring" } else { "string" })?;
                bound.map_or(Ok(()), |n| write!(f, "<={n}"))
            }
            BaseType::Named { package: Some(p), name } => write!(f, "{p}/{name}"),
            BaseType::Named { package: None, name } => f.write_str(name),
        }
    }
}

impl fmt::Display for FieldType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.base)?;
        match self.array {
            Array::Single => Ok(()),
            Array::Unbounded => f.write_str("[]"),
            Array::Fixed(n) => write!(f, "[{n}]"),
            Array::Bounded(n) => write!(f, "[<={n}]"),
        }
    }
}

/// A field: `TYPE NAME [DEFAULT]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Field {
    /// Its type.
    pub ty: FieldType,
    /// Its name.
    pub name: String,
    /// The default value as written, if any.
    pub default: Option<String>,
    /// The 1-based line it is on.
    pub line: usize,
}

/// A constant's value.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// A `bool`.
    Bool(bool),
    /// Any integer type.
    Int(i128),
    /// `float32`/`float64`.
    Float(f64),
    /// `string`/`wstring`, quotes removed.
    Str(String),
}

/// A constant: `TYPE NAME=VALUE`.
#[derive(Clone, Debug, PartialEq)]
pub struct Constant {
    /// Its type (never an array, never a message).
    pub ty: FieldType,
    /// Its name.
    pub name: String,
    /// Its value.
    pub value: Value,
    /// The 1-based line it is on.
    pub line: usize,
}

/// One part of an interface (between `---` separators).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Part {
    /// The fields, in order (the wire layout).
    pub fields: Vec<Field>,
    /// The constants (not on the wire).
    pub constants: Vec<Constant>,
}

impl Part {
    /// The constant called `name`.
    pub fn constant(&self, name: &str) -> Option<&Constant> {
        self.constants.iter().find(|c| c.name == name)
    }
}

/// A parsed interface file.
#[derive(Clone, Debug, PartialEq)]
pub struct Interface {
    /// Where it was read from (or the name it was parsed under).
    pub file: PathBuf,
    /// Its package (for same-package type names).
    pub package: String,
    /// Its type name (the file stem).
    pub name: String,
    /// Its kind.
    pub kind: Kind,
    /// Its parts: 1, 2 or 3 by kind.
    pub parts: Vec<Part>,
}

impl Interface {
    /// How messages name part `i`: `RunTask.action result`, or `EStop.msg`.
    pub fn part_label(&self, i: usize) -> String {
        let file = format!("{}.{}", self.name, self.kind.extension());
        match self.kind {
            Kind::Msg => file,
            k => format!("{file} {}", k.part_names().get(i).copied().unwrap_or("part")),
        }
    }
}

/// What is wrong with a line.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum Problem {
    /// Not `TYPE NAME`, `TYPE NAME DEFAULT` or `TYPE NAME=VALUE`.
    #[error("expected `TYPE NAME [DEFAULT]` or `TYPE NAME=VALUE`, found `{0}`")]
    Shape(String),
    /// An unknown or malformed type.
    #[error("bad type `{0}`")]
    Type(String),
    /// A field name that is not lower snake_case.
    #[error("bad field name `{0}` (lower snake_case, no `__`, no trailing `_`)")]
    FieldName(String),
    /// A constant name that is not UPPER_CASE.
    #[error("bad constant name `{0}` (UPPER_CASE)")]
    ConstantName(String),
    /// A constant of an array, bounded-string or message type.
    #[error(
        "constant `{name}` has type `{ty}`: constants must be non-array primitives or strings"
    )]
    ConstantType {
        /// The constant.
        name: String,
        /// Its type as written.
        ty: String,
    },
    /// A value that does not parse as or fit its type.
    #[error("value `{value}` is not a valid {ty}")]
    Value {
        /// The type as written.
        ty: String,
        /// The value as written.
        value: String,
    },
    /// A name used twice in one part.
    #[error("`{0}` is defined twice in this part")]
    Duplicate(String),
    /// A `---` beyond the kind's parts.
    #[error("too many `---` separators: a .{ext} has {parts} part(s)")]
    TooManyParts {
        /// The file's extension.
        ext: &'static str,
        /// The parts it has.
        parts: usize,
    },
    /// Fewer `---` than the kind's parts need.
    #[error("file ends after {found} part(s): a .{ext} has {parts}")]
    TooFewParts {
        /// The file's extension.
        ext: &'static str,
        /// The parts it has.
        parts: usize,
        /// The parts found.
        found: usize,
    },
}

/// An error reading or parsing an interface file.
#[derive(Debug, Error)]
pub enum IdlError {
    /// The file could not be read.
    #[error("{}: cannot read: {source}", file.display())]
    Read {
        /// The file.
        file: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// Not a `.msg`, `.srv` or `.action`, or no usable file stem.
    #[error("{}: not an interface file (.msg, .srv or .action)", file.display())]
    NotInterface {
        /// The file.
        file: PathBuf,
    },
    /// A package's interface file is not where the resolver looks.
    #[error("{package}/{sub}/{name}.{sub} not found (looked in: {looked})")]
    NotFound {
        /// The package.
        package: String,
        /// `msg`, `srv` or `action`.
        sub: &'static str,
        /// The type name.
        name: String,
        /// Where it looked.
        looked: String,
    },
    /// A line does not parse.
    #[error("{}:{line}: {problem}", file.display())]
    Syntax {
        /// The file.
        file: PathBuf,
        /// The 1-based line.
        line: usize,
        /// What is wrong.
        problem: Problem,
    },
}

/// Finds and parses the interface files of packages (for the message types
/// that fields name).
pub trait Resolver {
    /// The interface `package/kind/name`, parsed.
    fn interface(&self, package: &str, kind: Kind, name: &str) -> Result<Interface, IdlError>;
}

/// A closure is a resolver (handy for texts held in memory).
impl<F: Fn(&str, Kind, &str) -> Result<Interface, IdlError>> Resolver for F {
    fn interface(&self, package: &str, kind: Kind, name: &str) -> Result<Interface, IdlError> {
        self(package, kind, name)
    }
}

/// Finds packages in folders: named package folders first (such as a
/// source tree's `rae_interfaces`), then `PREFIX/share/PKG` for each
/// install prefix (as `AMENT_PREFIX_PATH` lists them).
#[derive(Clone, Debug, Default)]
pub struct PackageDirs {
    /// `(package, folder holding its msg/srv/action folders)`.
    pub packages: Vec<(String, PathBuf)>,
    /// Install prefixes, searched in order.
    pub prefixes: Vec<PathBuf>,
}

impl PackageDirs {
    /// The folder of `package`, if one is known and exists.
    pub fn dir(&self, package: &str) -> Option<PathBuf> {
        let named = self.packages.iter().filter(|(p, _)| p == package).map(|(_, d)| d.clone());
        let shared = self.prefixes.iter().map(|p| p.join("share").join(package));
        named.chain(shared).find(|d| d.is_dir())
    }
}

impl Resolver for PackageDirs {
    fn interface(&self, package: &str, kind: Kind, name: &str) -> Result<Interface, IdlError> {
        let sub = kind.extension();
        match self.dir(package) {
            Some(d) => parse_file(&d.join(sub).join(format!("{name}.{sub}"))),
            None => {
                let named = self.packages.iter().map(|(p, d)| format!("{p}: {}", d.display()));
                let shared = self.prefixes.iter().map(|p| format!("{}/share", p.display()));
                let looked = named.chain(shared).collect::<Vec<_>>().join(", ");
                let name = name.to_string();
                Err(IdlError::NotFound { package: package.to_string(), sub, name, looked })
            }
        }
    }
}

/// Reads and parses `file`; its package is the name of the folder above
/// its `msg`/`srv`/`action` folder (as in `share/PKG/msg/Name.msg`).
pub fn parse_file(file: &Path) -> Result<Interface, IdlError> {
    let text = std::fs::read_to_string(file)
        .map_err(|source| IdlError::Read { file: file.to_path_buf(), source })?;
    let package = file
        .parent()
        .and_then(Path::parent)
        .and_then(Path::file_name)
        .and_then(|s| s.to_str())
        .ok_or_else(|| IdlError::NotInterface { file: file.to_path_buf() })?;
    parse_str(file, package, &text)
}

/// Parses `text` as the interface file `file` (its extension gives the
/// kind, its stem the name) of `package`.
pub fn parse_str(file: &Path, package: &str, text: &str) -> Result<Interface, IdlError> {
    let not_interface = || IdlError::NotInterface { file: file.to_path_buf() };
    let kind = Kind::of(file).ok_or_else(not_interface)?;
    let name = file.file_stem().and_then(|s| s.to_str()).ok_or_else(not_interface)?;
    let expected = kind.part_names().len();
    let err = |line: usize, problem: Problem| IdlError::Syntax {
        file: file.to_path_buf(),
        line,
        problem,
    };
    let mut parts = vec![Part::default()];
    let mut last_line = 0;
    for (i, raw) in text.lines().enumerate() {
        let line_no = i + 1;
        last_line = line_no;
        // As rosidl: tabs are spaces, and the first `#` starts a comment.
        let line = raw.replace('\t', " ");
        let line = line.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        if line == "---" {
            if parts.len() == expected {
                let problem = Problem::TooManyParts { ext: kind.extension(), parts: expected };
                return Err(err(line_no, problem));
            }
            parts.push(Part::default());
            continue;
        }
        let part = parts.last_mut().unwrap_or_else(|| unreachable!("parts starts non-empty"));
        parse_line(line, line_no, part).map_err(|p| err(line_no, p))?;
    }
    if parts.len() < expected {
        let problem =
            Problem::TooFewParts { ext: kind.extension(), parts: expected, found: parts.len() };
        return Err(err(last_line, problem));
    }
    Ok(Interface {
        file: file.to_path_buf(),
        package: package.to_string(),
        name: name.to_string(),
        kind,
        parts,
    })
}

/// Parses one non-empty, comment-free line into `part`.
fn parse_line(line: &str, line_no: usize, part: &mut Part) -> Result<(), Problem> {
    let (ty_str, rest) = line.split_once(' ').ok_or_else(|| Problem::Shape(line.to_string()))?;
    let rest = rest.trim_start();
    let ty = parse_type(ty_str)?;
    let taken = |n: &str| {
        part.fields.iter().any(|f| f.name == n) || part.constants.iter().any(|c| c.name == n)
    };
    // As rosidl: any `=` after the type makes the line a constant.
    if let Some((name, value)) = rest.split_once('=') {
        let (name, value) = (name.trim_end(), value.trim_start());
        if !valid_constant_name(name) {
            return Err(Problem::ConstantName(name.to_string()));
        }
        let scalar = ty.array == Array::Single
            && matches!(ty.base, BaseType::Primitive(_) | BaseType::String { bound: None, .. });
        if !scalar {
            return Err(Problem::ConstantType { name: name.to_string(), ty: ty.to_string() });
        }
        if taken(name) {
            return Err(Problem::Duplicate(name.to_string()));
        }
        let value = parse_value(&ty.base, value)?;
        part.constants.push(Constant { ty, name: name.to_string(), value, line: line_no });
        return Ok(());
    }
    let (name, default) = match rest.split_once(' ') {
        Some((n, d)) => (n, Some(d.trim_start().to_string())),
        None => (rest, None),
    };
    if !valid_snake(name) {
        return Err(Problem::FieldName(name.to_string()));
    }
    if taken(name) {
        return Err(Problem::Duplicate(name.to_string()));
    }
    if let (Some(d), Array::Single) = (&default, ty.array) {
        if !matches!(ty.base, BaseType::Named { .. }) {
            parse_value(&ty.base, d)?;
        }
    }
    part.fields.push(Field { ty, name: name.to_string(), default, line: line_no });
    Ok(())
}

/// Parses a type with its array suffix.
fn parse_type(s: &str) -> Result<FieldType, Problem> {
    let bad = || Problem::Type(s.to_string());
    let (base, array) = match s.strip_suffix(']') {
        None => (s, Array::Single),
        Some(head) => {
            let (base, size) = head.rsplit_once('[').ok_or_else(bad)?;
            let array = match size {
                "" => Array::Unbounded,
                _ => match size.strip_prefix("<=") {
                    Some(n) => Array::Bounded(positive(n).ok_or_else(bad)?),
                    None => Array::Fixed(positive(size).ok_or_else(bad)?),
                },
            };
            (base, array)
        }
    };
    let base = if let Some(p) = Primitive::parse(base) {
        BaseType::Primitive(p)
    } else if base == "string" || base == "wstring" {
        BaseType::String { wide: base == "wstring", bound: None }
    } else if let Some((kind, n)) = base.split_once("<=") {
        if kind != "string" && kind != "wstring" {
            return Err(bad());
        }
        BaseType::String { wide: kind == "wstring", bound: Some(positive(n).ok_or_else(bad)?) }
    } else {
        let (package, name) = match base.split_once('/') {
            Some((p, n)) if valid_snake(p) => (Some(p.to_string()), n),
            Some(_) => return Err(bad()),
            None => (None, base),
        };
        let mut chars = name.chars();
        let camel = chars.next().is_some_and(|c| c.is_ascii_uppercase())
            && chars.all(|c| c.is_ascii_alphanumeric());
        if !camel {
            return Err(bad());
        }
        BaseType::Named { package, name: name.to_string() }
    };
    Ok(FieldType { base, array })
}

/// A decimal integer > 0.
fn positive(s: &str) -> Option<usize> {
    s.parse().ok().filter(|&n| n > 0 && s.bytes().all(|b| b.is_ascii_digit()))
}

/// rosidl's package and field name rule: `[a-z][a-z0-9_]*`, no `__`, no trailing `_`.
fn valid_snake(s: &str) -> bool {
    s.starts_with(|c: char| c.is_ascii_lowercase())
        && s.bytes().all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'_')
        && !s.contains("__")
        && !s.ends_with('_')
}

/// rosidl's constant name rule: `[A-Z]([A-Z0-9_]?[A-Z0-9]+)*`.
fn valid_constant_name(s: &str) -> bool {
    s.starts_with(|c: char| c.is_ascii_uppercase())
        && s.bytes().all(|b| b.is_ascii_uppercase() || b.is_ascii_digit() || b == b'_')
        && !s.contains("__")
        && !s.ends_with('_')
}

/// Parses a scalar value of `base` as rosidl does.
fn parse_value(base: &BaseType, s: &str) -> Result<Value, Problem> {
    let bad = || Problem::Value { ty: base.to_string(), value: s.to_string() };
    match base {
        BaseType::Primitive(Primitive::Bool) => match s.to_ascii_lowercase().as_str() {
            "true" | "1" => Ok(Value::Bool(true)),
            "false" | "0" => Ok(Value::Bool(false)),
            _ => Err(bad()),
        },
        BaseType::Primitive(Primitive::Float32 | Primitive::Float64) => {
            s.parse().map(Value::Float).map_err(|_| bad())
        }
        BaseType::Primitive(p) => {
            let (lo, hi) = p.int_range().ok_or_else(bad)?;
            let v = parse_int(s).filter(|v| (lo..=hi).contains(v)).ok_or_else(bad)?;
            Ok(Value::Int(v))
        }
        BaseType::String { bound, .. } => {
            let inner = ['"', '\'']
                .iter()
                .find_map(|&q| s.strip_prefix(q).and_then(|t| t.strip_suffix(q)).map(|t| (q, t)));
            let text = match inner {
                Some((q, t)) => {
                    let unescaped_quote =
                        t.char_indices().any(|(i, c)| c == q && !t[..i].ends_with('\\'));
                    if unescaped_quote {
                        return Err(bad());
                    }
                    t.replace(&format!("\\{q}"), &q.to_string())
                }
                None => s.to_string(),
            };
            match bound {
                Some(n) if text.chars().count() > *n => Err(bad()),
                _ => Ok(Value::Str(text)),
            }
        }
        BaseType::Named { .. } => Err(bad()),
    }
}

/// An integer as Python's `int(s)` or `int(s, 0)` reads it.
fn parse_int(s: &str) -> Option<i128> {
    let (neg, digits) = match s.strip_prefix('-') {
        Some(d) => (true, d),
        None => (false, s.strip_prefix('+').unwrap_or(s)),
    };
    let lower = digits.to_ascii_lowercase();
    let (radix, body) = [("0x", 16), ("0o", 8), ("0b", 2)]
        .iter()
        .find_map(|&(p, r)| lower.strip_prefix(p).map(|b| (r, b.to_string())))
        .unwrap_or((10, lower.clone()));
    let body = body.replace('_', "");
    if body.is_empty() || !body.bytes().all(|b| b.is_ascii_alphanumeric()) {
        return None;
    }
    let v = i128::from_str_radix(&body, radix).ok()?;
    Some(if neg { -v } else { v })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(file: &str, text: &str) -> Result<Interface, IdlError> {
        parse_str(Path::new(file), "pkg", text)
    }

    fn problem(file: &str, text: &str) -> (usize, Problem) {
        match parse(file, text) {
            Err(IdlError::Syntax { line, problem, .. }) => (line, problem),
            other => panic!("expected a syntax error, got {other:?}"),
        }
    }

    #[test]
    fn parses_fields_constants_arrays_and_parts() {
        let text = "# header comment\n\
            uint8 SEEN=0   # trailing\n\
            string NAME='a b'\n\
            \n\
            geometry_msgs/PoseStamped pose\n\
            Local here\n\
            int32[] xs\n\
            float64[3] v\n\
            string<=8[<=4] tags\n\
            bool flag true\n\
            ---\n\
            ---\n\
            \twstring w\n";
        let i = parse("A.action", text).expect("valid action");
        assert_eq!((i.kind, i.name.as_str(), i.parts.len()), (Kind::Action, "A", 3));
        let g = &i.parts[0];
        let names: Vec<_> = g.fields.iter().map(|f| f.name.as_str()).collect();
        assert_eq!(names, ["pose", "here", "xs", "v", "tags", "flag"]);
        let types: Vec<_> = g.fields.iter().map(|f| f.ty.to_string()).collect();
        let want = [
            "geometry_msgs/PoseStamped",
            "Local",
            "int32[]",
            "float64[3]",
            "string<=8[<=4]",
            "bool",
        ];
        assert_eq!(types, want);
        assert_eq!(g.fields[1].ty.base, BaseType::Named { package: None, name: "Local".into() });
        assert_eq!((g.fields[5].default.as_deref(), g.fields[5].line), (Some("true"), 10));
        assert_eq!(g.constant("SEEN").map(|c| (&c.value, c.line)), Some((&Value::Int(0), 2)));
        assert_eq!(g.constant("NAME").map(|c| &c.value), Some(&Value::Str("a b".into())));
        assert!(i.parts[1].fields.is_empty() && i.parts[1].constants.is_empty());
        assert_eq!(i.parts[2].fields[0].ty.base, BaseType::String { wide: true, bound: None });
        assert_eq!(i.part_label(1), "A.action result");
    }

    #[test]
    fn part_counts_follow_the_kind() {
        assert_eq!(parse("S.srv", "bool a\n---\nbool b\n").map(|i| i.parts.len()).ok(), Some(2));
        let (line, p) = problem("S.srv", "bool a\n---\nbool b\n---\n");
        assert_eq!((line, p), (4, Problem::TooManyParts { ext: "srv", parts: 2 }));
        let (line, p) = problem("M.msg", "bool a\n---\n");
        assert_eq!((line, p), (2, Problem::TooManyParts { ext: "msg", parts: 1 }));
        let (line, p) = problem("A.action", "bool a\n---\nbool b\n# end\n");
        assert_eq!((line, p), (4, Problem::TooFewParts { ext: "action", parts: 3, found: 2 }));
        assert!(matches!(parse("X.txt", "bool a"), Err(IdlError::NotInterface { .. })));
    }

    #[test]
    fn errors_name_file_and_line() {
        let e = parse("Foo.msg", "bool ok\n\nfloat65 x\n").expect_err("float65 is no type");
        assert_eq!(e.to_string(), "Foo.msg:3: bad type `float65`");
        let cases: [(&str, Problem); 10] = [
            ("bool", Problem::Shape("bool".into())),
            ("bool Ok", Problem::FieldName("Ok".into())),
            ("bool a__b", Problem::FieldName("a__b".into())),
            ("int32[0] a", Problem::Type("int32[0]".into())),
            ("string<=x a", Problem::Type("string<=x".into())),
            ("Pkg/Type a", Problem::Type("Pkg/Type".into())),
            ("uint8 big=1", Problem::ConstantName("big".into())),
            ("uint8[] A=1", Problem::ConstantType { name: "A".into(), ty: "uint8[]".into() }),
            ("uint8 A=256", Problem::Value { ty: "uint8".into(), value: "256".into() }),
            ("bool b maybe", Problem::Value { ty: "bool".into(), value: "maybe".into() }),
        ];
        for (line, want) in cases {
            assert_eq!(problem("M.msg", &format!("# c\n{line}\n")), (2, want), "{line}");
        }
        let (line, p) = problem("M.msg", "bool a\nint8 a\n");
        assert_eq!((line, p), (2, Problem::Duplicate("a".into())));
    }

    #[test]
    fn constant_values_as_rosidl_reads_them() {
        let text = "int8 LO=-128\nuint16 HEX=0x2329\nbool T=1\nfloat32 F=0.5\nstring S=\"q\\\"x\"";
        let i = parse("C.msg", text).expect("valid constants");
        let v = |n: &str| i.parts[0].constant(n).map(|c| c.value.clone());
        assert_eq!(v("LO"), Some(Value::Int(-128)));
        assert_eq!(v("HEX"), Some(Value::Int(9001)));
        assert_eq!(v("T"), Some(Value::Bool(true)));
        assert_eq!(v("F"), Some(Value::Float(0.5)));
        assert_eq!(v("S"), Some(Value::Str("q\"x".into())));
        assert!(parse("C.msg", "int8 LO=-129").is_err());
    }
}
