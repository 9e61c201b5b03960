//! The wire layout of a Rust type, read by serializing a sample value with a
//! recording [`serde::Serializer`], and its comparison with the parts of
//! ROS 2 interface files ([`crate::idl`]): CDR encodes fields by position,
//! so names, types and order must agree.

use std::collections::BTreeSet;
use std::fmt;

use serde::ser::{self, Impossible, Serialize};
use thiserror::Error;

use crate::idl::{Array, BaseType, FieldType, Interface, Kind, Primitive, Resolver, Value};

/// The ROS 2 type a Rust value serializes as.
#[derive(Clone, Debug, PartialEq)]
pub enum TypeLayout {
    /// `bool`, `int8`..`uint64`, `float32`, `float64`.
    Primitive(Primitive),
    /// `string`.
    String,
    /// A nested message.
    Struct(StructLayout),
    /// `Vec<T>` (and byte buffers): `T[]`.
    Sequence(Box<TypeLayout>),
    /// `[T; N]`: `T[N]`.
    Array(Box<TypeLayout>, usize),
}

/// A struct's name and fields in serialization order.
#[derive(Clone, Debug, PartialEq)]
pub struct StructLayout {
    /// The struct's (serde) name.
    pub name: &'static str,
    /// Its fields, in order.
    pub fields: Vec<(&'static str, TypeLayout)>,
}

impl TypeLayout {
    /// How an interface file writes it (`float64`, `PoseStamped`, `string[]`).
    pub fn ros_name(&self) -> String {
        match self {
            TypeLayout::Primitive(p) => p.name().to_string(),
            TypeLayout::String => "string".to_string(),
            TypeLayout::Struct(s) => s.name.to_string(),
            TypeLayout::Sequence(e) => format!("{}[]", e.ros_name()),
            TypeLayout::Array(e, n) => format!("{}[{n}]", e.ros_name()),
        }
    }

    /// How Rust writes it (`f64`, `PoseStamped`, `Vec<String>`).
    pub fn rust_name(&self) -> String {
        match self {
            TypeLayout::Primitive(p) => p.rust_name().to_string(),
            TypeLayout::String => "String".to_string(),
            TypeLayout::Struct(s) => s.name.to_string(),
            TypeLayout::Sequence(e) => format!("Vec<{}>", e.rust_name()),
            TypeLayout::Array(e, n) => format!("[{}; {n}]", e.rust_name()),
        }
    }
}

/// Why a sample has no ROS 2 layout; `path` names the field (`Type.field`).
#[derive(Clone, Debug, Error, PartialEq)]
pub enum LayoutError {
    /// A Rust type with no ROS 2 equivalent.
    #[error("{path}: {what} has no ROS 2 equivalent")]
    Unsupported {
        /// The field.
        path: String,
        /// The Rust construct.
        what: &'static str,
    },
    /// An empty `Vec` or array: its element type cannot be seen.
    #[error("{path}: empty sequence in the sample; give it one element so its type is seen")]
    Empty {
        /// The field.
        path: String,
    },
    /// Elements of one sequence with different layouts.
    #[error("{path}: elements have different layouts ({first} and {other})")]
    Mixed {
        /// The field.
        path: String,
        /// The first element's ROS type.
        first: String,
        /// The differing element's ROS type.
        other: String,
    },
    /// A field left out by `skip_serializing_if`: CDR is positional.
    #[error("{path}: field skipped when serializing (CDR fields are positional)")]
    Skipped {
        /// The field.
        path: String,
    },
    /// The sample is not a struct.
    #[error("{path}: a {found}, not a struct")]
    NotAStruct {
        /// The type.
        path: String,
        /// What it is.
        found: String,
    },
    /// A `Serialize` impl's own error.
    #[error("{0}")]
    Custom(String),
}

impl ser::Error for LayoutError {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        LayoutError::Custom(msg.to_string())
    }
}

/// The layout of the struct `sample` (its `Vec`s need one element each).
pub fn layout_of<T: Serialize>(sample: &T) -> Result<StructLayout, LayoutError> {
    let path = short_type_name::<T>();
    match type_of(sample)? {
        TypeLayout::Struct(s) => Ok(s),
        other => Err(LayoutError::NotAStruct { path, found: other.ros_name() }),
    }
}

/// The ROS type `value` serializes as.
pub fn type_of<T: Serialize>(value: &T) -> Result<TypeLayout, LayoutError> {
    value.serialize(Recorder { path: short_type_name::<T>() })
}

fn short_type_name<T>() -> String {
    let full = std::any::type_name::<T>();
    let head = full.split('<').next().unwrap_or(full);
    head.rsplit("::").next().unwrap_or(head).to_string()
}

/// The recording serializer; `path` names what is being serialized.
struct Recorder {
    path: String,
}

impl Recorder {
    fn unsupported(self, what: &'static str) -> LayoutError {
        LayoutError::Unsupported { path: self.path, what }
    }
}

/// Collects the elements of a `Vec` (`fixed: None`) or an array.
struct SeqRecorder {
    path: String,
    fixed: Option<usize>,
    elem: Option<TypeLayout>,
    count: usize,
}

/// Collects a struct's fields.
struct StructRecorder {
    path: String,
    layout: StructLayout,
}

/// Serializer methods recording a primitive.
macro_rules! primitives {
    ($($m:ident($t:ty) => $p:ident),* $(,)?) => {
        $(fn $m(self, _: $t) -> Result<TypeLayout, LayoutError> {
            Ok(TypeLayout::Primitive(Primitive::$p))
        })*
    };
}

/// Serializer methods refusing a type with no ROS 2 equivalent.
macro_rules! unsupported {
    ($($m:ident($t:ty) => $what:literal),* $(,)?) => {
        $(fn $m(self, _: $t) -> Result<TypeLayout, LayoutError> {
            Err(self.unsupported($what))
        })*
    };
}

impl ser::Serializer for Recorder {
    type Ok = TypeLayout;
    type Error = LayoutError;
    type SerializeSeq = SeqRecorder;
    type SerializeTuple = SeqRecorder;
    type SerializeTupleStruct = Impossible<TypeLayout, LayoutError>;
    type SerializeTupleVariant = Impossible<TypeLayout, LayoutError>;
    type SerializeMap = Impossible<TypeLayout, LayoutError>;
    type SerializeStruct = StructRecorder;
    type SerializeStructVariant = Impossible<TypeLayout, LayoutError>;

    primitives! {
        serialize_bool(bool) => Bool, serialize_i8(i8) => Int8, serialize_i16(i16) => Int16,
        serialize_i32(i32) => Int32, serialize_i64(i64) => Int64, serialize_u8(u8) => UInt8,
        serialize_u16(u16) => UInt16, serialize_u32(u32) => UInt32, serialize_u64(u64) => UInt64,
        serialize_f32(f32) => Float32, serialize_f64(f64) => Float64,
    }
    // ROS 2's `char` is 8 bits; Rust's is a 32-bit code point.
    unsupported! { serialize_i128(i128) => "i128", serialize_u128(u128) => "u128",
    serialize_char(char) => "char" }
    fn serialize_str(self, _: &str) -> Result<TypeLayout, LayoutError> {
        Ok(TypeLayout::String)
    }
    fn serialize_bytes(self, _: &[u8]) -> Result<TypeLayout, LayoutError> {
        Ok(TypeLayout::Sequence(Box::new(TypeLayout::Primitive(Primitive::UInt8))))
    }
    fn serialize_none(self) -> Result<TypeLayout, LayoutError> {
        Err(self.unsupported("Option"))
    }
    fn serialize_some<T: ?Sized + Serialize>(self, _: &T) -> Result<TypeLayout, LayoutError> {
        Err(self.unsupported("Option"))
    }
    fn serialize_unit(self) -> Result<TypeLayout, LayoutError> {
        Err(self.unsupported("()"))
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<TypeLayout, LayoutError> {
        Err(self.unsupported("a unit struct"))
    }
    fn serialize_unit_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
    ) -> Result<TypeLayout, LayoutError> {
        Err(self.unsupported("an enum"))
    }
    fn serialize_newtype_struct<T: ?Sized + Serialize>(
        self,
        _: &'static str,
        value: &T,
    ) -> Result<TypeLayout, LayoutError> {
        // CDR writes a newtype as its content.
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: ?Sized + Serialize>(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: &T,
    ) -> Result<TypeLayout, LayoutError> {
        Err(self.unsupported("an enum"))
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<SeqRecorder, LayoutError> {
        Ok(SeqRecorder { path: self.path, fixed: None, elem: None, count: 0 })
    }
    fn serialize_tuple(self, len: usize) -> Result<SeqRecorder, LayoutError> {
        Ok(SeqRecorder { path: self.path, fixed: Some(len), elem: None, count: 0 })
    }
    fn serialize_tuple_struct(
        self,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleStruct, LayoutError> {
        Err(self.unsupported("a tuple struct (unnamed fields)"))
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleVariant, LayoutError> {
        Err(self.unsupported("an enum"))
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Self::SerializeMap, LayoutError> {
        Err(self.unsupported("a map"))
    }
    fn serialize_struct(
        self,
        name: &'static str,
        len: usize,
    ) -> Result<StructRecorder, LayoutError> {
        let layout = StructLayout { name, fields: Vec::with_capacity(len) };
        Ok(StructRecorder { path: self.path, layout })
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeStructVariant, LayoutError> {
        Err(self.unsupported("an enum"))
    }
}

impl SeqRecorder {
    fn element<T: ?Sized + Serialize>(&mut self, value: &T) -> Result<(), LayoutError> {
        let t = value.serialize(Recorder { path: format!("{}[{}]", self.path, self.count) })?;
        self.count += 1;
        match &self.elem {
            Some(first) if *first != t => Err(LayoutError::Mixed {
                path: self.path.clone(),
                first: first.ros_name(),
                other: t.ros_name(),
            }),
            Some(_) => Ok(()),
            None => {
                self.elem = Some(t);
                Ok(())
            }
        }
    }
    fn finish(self) -> Result<TypeLayout, LayoutError> {
        let elem = Box::new(self.elem.ok_or(LayoutError::Empty { path: self.path })?);
        Ok(match self.fixed {
            Some(n) => TypeLayout::Array(elem, n),
            None => TypeLayout::Sequence(elem),
        })
    }
}

impl ser::SerializeSeq for SeqRecorder {
    type Ok = TypeLayout;
    type Error = LayoutError;
    fn serialize_element<T: ?Sized + Serialize>(&mut self, value: &T) -> Result<(), LayoutError> {
        self.element(value)
    }
    fn end(self) -> Result<TypeLayout, LayoutError> {
        self.finish()
    }
}

impl ser::SerializeTuple for SeqRecorder {
    type Ok = TypeLayout;
    type Error = LayoutError;
    fn serialize_element<T: ?Sized + Serialize>(&mut self, value: &T) -> Result<(), LayoutError> {
        self.element(value)
    }
    fn end(self) -> Result<TypeLayout, LayoutError> {
        self.finish()
    }
}

impl ser::SerializeStruct for StructRecorder {
    type Ok = TypeLayout;
    type Error = LayoutError;
    fn serialize_field<T: ?Sized + Serialize>(
        &mut self,
        key: &'static str,
        value: &T,
    ) -> Result<(), LayoutError> {
        let t = value.serialize(Recorder { path: format!("{}.{key}", self.path) })?;
        self.layout.fields.push((key, t));
        Ok(())
    }
    fn skip_field(&mut self, key: &'static str) -> Result<(), LayoutError> {
        Err(LayoutError::Skipped { path: format!("{}.{key}", self.path) })
    }
    fn end(self) -> Result<TypeLayout, LayoutError> {
        Ok(TypeLayout::Struct(self.layout))
    }
}

/// How a Rust type meets a field's type.
enum Match<'a> {
    /// Different on the wire.
    No,
    /// The same.
    Yes,
    /// The same message name: compare `layout` with `package/name` in turn.
    Nested { package: String, name: &'a str, layout: &'a StructLayout },
}

/// Whether `rt` encodes as `fty` (a field of a file of package `pkg`): bounds
/// (`string<=N`, `T[<=N]`) are not on the wire, `byte`/`char` are `uint8`.
fn wire_match<'a>(pkg: &str, fty: &'a FieldType, rt: &'a TypeLayout) -> Match<'a> {
    let elem = match (fty.array, rt) {
        (Array::Single, t) => t,
        (Array::Unbounded | Array::Bounded(_), TypeLayout::Sequence(e)) => e,
        (Array::Fixed(n), TypeLayout::Array(e, m)) if n == *m => e,
        _ => return Match::No,
    };
    match (&fty.base, elem) {
        (BaseType::Primitive(p), TypeLayout::Primitive(q)) if p.wire() == *q => Match::Yes,
        (BaseType::String { wide: false, .. }, TypeLayout::String) => Match::Yes,
        (BaseType::Named { package, name }, TypeLayout::Struct(s)) if s.name == name => {
            let package = package.clone().unwrap_or_else(|| pkg.to_string());
            Match::Nested { package, name, layout: s }
        }
        _ => Match::No,
    }
}

impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Bool(b) => write!(f, "{b}"),
            Value::Int(i) => write!(f, "{i}"),
            Value::Float(x) => write!(f, "{x:?}"),
            Value::Str(s) => write!(f, "{s:?}"),
        }
    }
}

/// Compares interface parts with Rust layouts, into the message types their
/// fields name (found through a [`Resolver`]), and collects every mismatch.
pub struct Checker<'r> {
    resolver: &'r dyn Resolver,
    /// Nested messages compared already (`package/name`).
    nested_done: BTreeSet<String>,
    structs: BTreeSet<&'static str>,
    mismatches: Vec<String>,
}

impl<'r> Checker<'r> {
    /// A checker finding nested message types with `resolver`.
    pub fn new(resolver: &'r dyn Resolver) -> Checker<'r> {
        Checker {
            resolver,
            nested_done: BTreeSet::new(),
            structs: BTreeSet::new(),
            mismatches: vec![],
        }
    }

    /// The mismatches found so far, one sentence each.
    pub fn mismatches(&self) -> &[String] {
        &self.mismatches
    }

    /// The Rust structs compared so far, nested ones included.
    pub fn structs(&self) -> &BTreeSet<&'static str> {
        &self.structs
    }

    /// Compares part `part` of `iface` (0 for a .msg) with `rust`.
    pub fn check(&mut self, iface: &Interface, part: usize, rust: &StructLayout) {
        let label = iface.part_label(part);
        match iface.parts.get(part) {
            Some(p) => self.compare(&label, (&label, ""), &iface.package, &p.fields, rust),
            None => self.mismatches.push(format!("{label}: the file has no such part")),
        }
    }

    /// Compares the file's constant named after `rust_name`'s last segment
    /// (`ObjectSighting::SEEN`: `SEEN`) in part `part` with the Rust constant
    /// of type `ty` and value `value`.
    pub fn check_constant(
        &mut self,
        iface: &Interface,
        part: usize,
        rust_name: &str,
        ty: &TypeLayout,
        value: &Value,
    ) {
        let label = iface.part_label(part);
        let name = rust_name.rsplit("::").next().unwrap_or(rust_name);
        let rust = format!("Rust {rust_name} is `{}` = {value}", ty.rust_name());
        let Some(c) = iface.parts.get(part).and_then(|p| p.constant(name)) else {
            self.mismatches.push(format!("{label} constant {name}: file has none, {rust}"));
            return;
        };
        let same_type = matches!(wire_match(&iface.package, &c.ty, ty), Match::Yes);
        if !same_type || c.value != *value {
            let file = format!("`{} {}={}`", c.ty, c.name, c.value);
            self.mismatches.push(format!("{label} constant {name}: file says {file}, {rust}"));
        }
    }

    /// Compares `fields` (of a file of package `pkg`, reached from the part
    /// `via.0` through the fields `via.1`) with `rust`, then nested types.
    fn compare(
        &mut self,
        label: &str,
        via: (&str, &str),
        pkg: &str,
        fields: &[crate::idl::Field],
        rust: &StructLayout,
    ) {
        self.structs.insert(rust.name);
        let r = rust.name;
        if fields.len() != rust.fields.len() {
            let (f, n) = (fields.len(), rust.fields.len());
            self.mismatches.push(format!("{label}: file has {f} fields, Rust {r} has {n}"));
        }
        let mut nested = vec![];
        for k in 0..fields.len().max(rust.fields.len()) {
            let at = format!("{label} field {}", k + 1);
            match (fields.get(k), rust.fields.get(k)) {
                (Some(f), Some((rn, rt))) => {
                    let m = wire_match(pkg, &f.ty, rt);
                    let same_type = !matches!(m, Match::No);
                    // Same message type: compare it too, even under another name.
                    if let Match::Nested { package, name, layout } = m {
                        let path = match via.1 {
                            "" => rn.to_string(),
                            p => format!("{p}.{rn}"),
                        };
                        nested.push((package, name, layout, path));
                    }
                    if f.name == *rn && same_type {
                        continue;
                    }
                    let hint = match rust.fields.iter().position(|(n, _)| *n == f.name) {
                        Some(j) if j != k => format!(" (Rust has `{}` as field {})", f.name, j + 1),
                        _ => String::new(),
                    };
                    let (rty, ros) = (rt.rust_name(), rt.ros_name());
                    self.mismatches.push(format!(
                        "{at}: file says `{} {}`, Rust {r} has `{rn}: {rty}` ({ros}){hint}",
                        f.ty, f.name
                    ));
                }
                (Some(f), None) => self.mismatches.push(format!(
                    "{at}: file says `{} {}`, Rust {r} has no such field",
                    f.ty, f.name
                )),
                (None, Some((rn, rt))) => self.mismatches.push(format!(
                    "{at}: file has none, Rust {r} has `{rn}: {}` ({})",
                    rt.rust_name(),
                    rt.ros_name()
                )),
                (None, None) => {}
            }
        }
        for (package, name, layout, path) in nested {
            if !self.nested_done.insert(format!("{package}/{name}")) {
                continue;
            }
            let label = format!("{package}/msg/{name}.msg (via {} {path})", via.0);
            match self.resolver.interface(&package, Kind::Msg, name) {
                Ok(i) => match i.parts.first() {
                    Some(p) => self.compare(&label, (via.0, &path), &i.package, &p.fields, layout),
                    None => self.mismatches.push(format!("{label}: no fields")),
                },
                Err(e) => self.mismatches.push(format!("{label}: cannot read: {e}")),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeMap;
    use std::path::Path;

    use serde::Serialize;

    use super::*;
    use crate::idl::{parse_str, IdlError};

    #[derive(Serialize)]
    struct Inner {
        a: i16,
        b: [f32; 3],
    }

    #[derive(Serialize)]
    struct Local {
        kind: u8,
        utility: f64,
        names: Vec<String>,
        inner: Inner,
    }

    fn local() -> Local {
        Local {
            kind: 0,
            utility: 0.0,
            names: vec![String::new()],
            inner: Inner { a: 0, b: [0.0; 3] },
        }
    }

    const INNER: &str = "int16 a\nfloat32[3] b\n";

    /// The in-memory package `pkg` with `Inner.msg` = `inner`.
    fn check(msg: &str, inner: &'static str) -> Vec<String> {
        let resolver = move |package: &str, kind: Kind, name: &str| {
            let file = format!("{name}.{}", kind.extension());
            match (package, name) {
                ("pkg", "Inner") => parse_str(Path::new(&file), package, inner),
                _ => Err(IdlError::NotFound {
                    package: package.into(),
                    sub: kind.extension(),
                    name: name.into(),
                    looked: "memory".into(),
                }),
            }
        };
        let iface = parse_str(Path::new("Local.msg"), "pkg", msg).expect("the snippet parses");
        let mut checker = Checker::new(&resolver);
        checker.check(&iface, 0, &layout_of(&local()).expect("Local has a layout"));
        checker.mismatches().to_vec()
    }

    const GOOD: &str =
        "uint8 K=0\nuint8 kind\nfloat64 utility\nstring<=9[<=2] names\nInner inner\n";

    #[test]
    fn records_names_types_and_order() {
        let l = layout_of(&local()).expect("Local has a layout");
        let got: Vec<_> = l.fields.iter().map(|(n, t)| format!("{} {n}", t.ros_name())).collect();
        assert_eq!(got, ["uint8 kind", "float64 utility", "string[] names", "Inner inner"]);
        let TypeLayout::Struct(inner) = &l.fields[3].1 else { panic!("inner is a struct") };
        assert_eq!(inner.fields[1].1.rust_name(), "[f32; 3]");
        assert_eq!(type_of(&9000u16), Ok(TypeLayout::Primitive(Primitive::UInt16)));
    }

    #[test]
    fn rust_types_without_ros_equivalent_are_errors_naming_the_field() {
        #[derive(Serialize)]
        struct Bad<T> {
            ok: bool,
            bad: T,
        }
        let err = |v: &dyn Fn() -> Result<StructLayout, LayoutError>| v().expect_err("no layout");
        let e = err(&|| layout_of(&Bad { ok: true, bad: Some(1u8) }));
        assert_eq!(e.to_string(), "Bad.bad: Option has no ROS 2 equivalent");
        let e = err(&|| layout_of(&Bad { ok: true, bad: Vec::<u8>::new() }));
        assert_eq!(e, LayoutError::Empty { path: "Bad.bad".into() });
        let e = err(&|| layout_of(&Bad { ok: true, bad: BTreeMap::from([(1, 2)]) }));
        assert!(matches!(e, LayoutError::Unsupported { what: "a map", .. }), "{e}");
        let e = err(&|| layout_of(&Bad { ok: true, bad: vec![vec![1u8], vec![]] }));
        assert_eq!(e, LayoutError::Empty { path: "Bad.bad[1]".into() });
        let e = err(&|| layout_of(&Bad { ok: true, bad: 'x' }));
        assert!(matches!(e, LayoutError::Unsupported { what: "char", .. }), "{e}");
        assert!(matches!(layout_of(&3u8), Err(LayoutError::NotAStruct { .. })));
    }

    #[test]
    fn matching_layouts_pass() {
        assert_eq!(check(GOOD, INNER), Vec::<String>::new());
    }

    #[test]
    fn reordered_field_is_detected() {
        let msg = "uint8 kind\nstring[] names\nfloat64 utility\nInner inner\n";
        let m = check(msg, INNER);
        assert_eq!(m.len(), 2, "{m:#?}");
        assert_eq!(
            m[0],
            "Local.msg field 2: file says `string[] names`, Rust Local has `utility: f64` \
             (float64) (Rust has `names` as field 3)"
        );
    }

    #[test]
    fn renamed_field_is_detected() {
        let m = check(&GOOD.replace("utility", "value"), INNER);
        let want =
            "Local.msg field 2: file says `float64 value`, Rust Local has `utility: f64` (float64)";
        assert_eq!(m, [want]);
    }

    #[test]
    fn changed_type_is_detected() {
        for (from, to) in [
            ("float64 utility", "float32 utility"),
            ("uint8 kind", "int8 kind"),
            ("string<=9[<=2]", "string"),
            ("string<=9[<=2]", "wstring[]"),
            ("string<=9[<=2]", "string[2]"),
            ("Inner inner", "Other inner"),
        ] {
            assert_eq!(check(&GOOD.replace(from, to), INNER).len(), 1, "{from} -> {to}");
        }
        let m = check(&GOOD.replace("float64 utility", "int64 utility"), INNER);
        assert_eq!(
            m[0],
            "Local.msg field 2: file says `int64 utility`, Rust Local has `utility: f64` (float64)"
        );
    }

    #[test]
    fn nested_and_count_mismatches_are_detected() {
        let m = check(GOOD, "int16 a\nfloat32[4] b\n");
        let want = "pkg/msg/Inner.msg (via Local.msg inner) field 2: file says \
                    `float32[4] b`, Rust Inner has `b: [f32; 3]` (float32[3])";
        assert_eq!(m, [want]);
        let m = check(GOOD, "int16 a\nfloat32[3] b\nbool c\n");
        assert_eq!(m.len(), 2, "{m:#?}");
        assert!(
            m[1].ends_with("field 3: file says `bool c`, Rust Inner has no such field"),
            "{m:#?}"
        );
        let m = check(&GOOD.replace("Inner inner", "Inner inner\nbool extra"), INNER);
        assert_eq!(m[0], "Local.msg: file has 5 fields, Rust Local has 4");
        let m = check(&GOOD.replace("Inner inner", "other/Inner inner"), INNER);
        assert!(
            m[0].starts_with("other/msg/Inner.msg (via Local.msg inner): cannot read: "),
            "{m:#?}"
        );
    }

    #[test]
    fn constants_are_compared() {
        let iface = parse_str(Path::new("Local.msg"), "pkg", GOOD).expect("the snippet parses");
        let resolver = |_: &str, _: Kind, _: &str| -> Result<Interface, IdlError> {
            unreachable!("constants name no types")
        };
        let mut c = Checker::new(&resolver);
        let u8_ty = TypeLayout::Primitive(Primitive::UInt8);
        c.check_constant(&iface, 0, "Local::K", &u8_ty, &Value::Int(0));
        assert!(c.mismatches().is_empty(), "{:?}", c.mismatches());
        c.check_constant(&iface, 0, "Local::K", &u8_ty, &Value::Int(1));
        c.check_constant(
            &iface,
            0,
            "Local::K",
            &TypeLayout::Primitive(Primitive::UInt16),
            &Value::Int(0),
        );
        c.check_constant(&iface, 0, "Local::J", &u8_ty, &Value::Int(0));
        let want = [
            "Local.msg constant K: file says `uint8 K=0`, Rust Local::K is `u8` = 1",
            "Local.msg constant K: file says `uint8 K=0`, Rust Local::K is `u16` = 0",
            "Local.msg constant J: file has none, Rust Local::J is `u8` = 0",
        ];
        assert_eq!(c.mismatches(), want);
    }
}
