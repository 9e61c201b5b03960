//! A hash of any serialisable value, fed straight from serde into a
//! hasher: what [`crate::OutcomeKeys::State`] keys an outcome by. Writing
//! the state out as JSON first cost some ten times the rollout itself on
//! Mobipick's states (float formatting and an allocation per command);
//! this writes each field's bits and allocates nothing.
//!
//! Two values that serialise alike hash alike. Every string and sequence
//! writes its length, and every enum variant its index, so that values
//! that differ in shape differ in what is hashed.

use serde::ser::{self, Serialize};
use std::fmt;
use std::hash::Hasher;

/// The hash of `value`'s serialised form, or `None` when it cannot be
/// serialised (a `Serialize` implementation that fails).
pub(crate) fn hash_of<T: Serialize + ?Sized>(value: &T, h: &mut impl Hasher) -> Option<()> {
    value.serialize(Feed(h)).ok()
}

/// A `Serialize` implementation's own failure (the only error possible).
#[derive(Debug)]
pub(crate) struct Failed;

impl fmt::Display for Failed {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("the value could not be serialised")
    }
}

impl std::error::Error for Failed {}

impl ser::Error for Failed {
    fn custom<T: fmt::Display>(_msg: T) -> Self {
        Failed
    }
}

/// The serializer: every value goes into the hasher.
struct Feed<'h, H: Hasher>(&'h mut H);

/// A sequence, map or struct being written: its element count ends it.
struct Compound<'h, H: Hasher> {
    h: &'h mut H,
    n: u64,
}

impl<H: Hasher> Compound<'_, H> {
    fn element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Failed> {
        self.n += 1;
        value.serialize(Feed(&mut *self.h))
    }

    fn end(self) -> Result<(), Failed> {
        self.h.write_u64(self.n);
        Ok(())
    }
}

impl<'h, H: Hasher> Feed<'h, H> {
    fn compound(self, tag: u8) -> Compound<'h, H> {
        self.0.write_u8(tag);
        Compound { h: self.0, n: 0 }
    }
}

// Tags of the shapes, so that `None` and `0u8`, or a unit and an empty
// sequence, are told apart.
const NONE: u8 = 0;
const SOME: u8 = 1;
const UNIT: u8 = 2;
const SEQ: u8 = 3;
const MAP: u8 = 4;
const VARIANT: u8 = 5;

/// Integers go into the hasher as they are.
macro_rules! numbers {
    ($($method:ident($t:ty) $write:ident),*) => {$(
        fn $method(self, v: $t) -> Result<(), Failed> {
            self.0.$write(v);
            Ok(())
        }
    )*};
}

impl<'h, H: Hasher> ser::Serializer for Feed<'h, H> {
    type Ok = ();
    type Error = Failed;
    type SerializeSeq = Compound<'h, H>;
    type SerializeTuple = Compound<'h, H>;
    type SerializeTupleStruct = Compound<'h, H>;
    type SerializeTupleVariant = Compound<'h, H>;
    type SerializeMap = Compound<'h, H>;
    type SerializeStruct = Compound<'h, H>;
    type SerializeStructVariant = Compound<'h, H>;

    fn serialize_bool(self, v: bool) -> Result<(), Failed> {
        self.0.write_u8(v as u8);
        Ok(())
    }
    numbers!(
        serialize_i8(i8) write_i8,
        serialize_i16(i16) write_i16,
        serialize_i32(i32) write_i32,
        serialize_i64(i64) write_i64,
        serialize_u8(u8) write_u8,
        serialize_u16(u16) write_u16,
        serialize_u32(u32) write_u32,
        serialize_u64(u64) write_u64
    );
    fn serialize_f32(self, v: f32) -> Result<(), Failed> {
        self.0.write_u32(v.to_bits());
        Ok(())
    }
    fn serialize_f64(self, v: f64) -> Result<(), Failed> {
        self.0.write_u64(v.to_bits());
        Ok(())
    }
    fn serialize_char(self, v: char) -> Result<(), Failed> {
        self.0.write_u32(v as u32);
        Ok(())
    }
    fn serialize_str(self, v: &str) -> Result<(), Failed> {
        self.serialize_bytes(v.as_bytes())
    }
    fn serialize_bytes(self, v: &[u8]) -> Result<(), Failed> {
        self.0.write_u64(v.len() as u64);
        self.0.write(v);
        Ok(())
    }
    fn serialize_none(self) -> Result<(), Failed> {
        self.0.write_u8(NONE);
        Ok(())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> Result<(), Failed> {
        self.0.write_u8(SOME);
        value.serialize(self)
    }
    fn serialize_unit(self) -> Result<(), Failed> {
        self.0.write_u8(UNIT);
        Ok(())
    }
    fn serialize_unit_struct(self, _name: &'static str) -> Result<(), Failed> {
        self.serialize_unit()
    }
    fn serialize_unit_variant(
        self,
        _name: &'static str,
        index: u32,
        _variant: &'static str,
    ) -> Result<(), Failed> {
        self.0.write_u8(VARIANT);
        self.0.write_u32(index);
        Ok(())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _name: &'static str,
        value: &T,
    ) -> Result<(), Failed> {
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _name: &'static str,
        index: u32,
        _variant: &'static str,
        value: &T,
    ) -> Result<(), Failed> {
        self.0.write_u8(VARIANT);
        self.0.write_u32(index);
        value.serialize(self)
    }
    fn serialize_seq(self, _len: Option<usize>) -> Result<Compound<'h, H>, Failed> {
        Ok(self.compound(SEQ))
    }
    fn serialize_tuple(self, _len: usize) -> Result<Compound<'h, H>, Failed> {
        Ok(self.compound(SEQ))
    }
    fn serialize_tuple_struct(
        self,
        _name: &'static str,
        _len: usize,
    ) -> Result<Compound<'h, H>, Failed> {
        Ok(self.compound(SEQ))
    }
    fn serialize_tuple_variant(
        self,
        _name: &'static str,
        index: u32,
        _variant: &'static str,
        _len: usize,
    ) -> Result<Compound<'h, H>, Failed> {
        self.0.write_u8(VARIANT);
        self.0.write_u32(index);
        Ok(self.compound(SEQ))
    }
    fn serialize_map(self, _len: Option<usize>) -> Result<Compound<'h, H>, Failed> {
        Ok(self.compound(MAP))
    }
    fn serialize_struct(self, _name: &'static str, _len: usize) -> Result<Compound<'h, H>, Failed> {
        Ok(self.compound(MAP))
    }
    fn serialize_struct_variant(
        self,
        _name: &'static str,
        index: u32,
        _variant: &'static str,
        _len: usize,
    ) -> Result<Compound<'h, H>, Failed> {
        self.0.write_u8(VARIANT);
        self.0.write_u32(index);
        Ok(self.compound(MAP))
    }
}

/// The compounds written element by element, each under its trait's name
/// for the element call.
macro_rules! elements {
    ($($tr:ident :: $method:ident),*) => {$(
        impl<H: Hasher> ser::$tr for Compound<'_, H> {
            type Ok = ();
            type Error = Failed;
            fn $method<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Failed> {
                self.element(value)
            }
            fn end(self) -> Result<(), Failed> {
                Compound::end(self)
            }
        }
    )*};
}

elements!(
    SerializeSeq::serialize_element,
    SerializeTuple::serialize_element,
    SerializeTupleStruct::serialize_field,
    SerializeTupleVariant::serialize_field
);

/// The compounds of named fields: the names are the type's, not the value's.
macro_rules! fields {
    ($($tr:ident),*) => {$(
        impl<H: Hasher> ser::$tr for Compound<'_, H> {
            type Ok = ();
            type Error = Failed;
            fn serialize_field<T: Serialize + ?Sized>(
                &mut self,
                _key: &'static str,
                value: &T,
            ) -> Result<(), Failed> {
                self.element(value)
            }
            fn skip_field(&mut self, _key: &'static str) -> Result<(), Failed> {
                // A skipped field counts as a field written as nothing.
                self.n += 1;
                self.h.write_u8(NONE);
                Ok(())
            }
            fn end(self) -> Result<(), Failed> {
                Compound::end(self)
            }
        }
    )*};
}

fields!(SerializeStruct, SerializeStructVariant);

impl<H: Hasher> ser::SerializeMap for Compound<'_, H> {
    type Ok = ();
    type Error = Failed;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, key: &T) -> Result<(), Failed> {
        self.element(key)
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Failed> {
        value.serialize(Feed(&mut *self.h))
    }
    fn end(self) -> Result<(), Failed> {
        Compound::end(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use opmodel::fxhash::FxHasher;
    use serde::Serialize;

    fn key<T: Serialize>(v: &T) -> u64 {
        let mut h = FxHasher::default();
        hash_of(v, &mut h).expect("serialisable");
        h.finish()
    }

    #[derive(Serialize)]
    enum Shape {
        A,
        B(u8),
        C { x: f32 },
    }

    #[derive(Serialize)]
    struct S {
        name: String,
        xs: Vec<f64>,
        maybe: Option<u8>,
        shape: Shape,
    }

    fn s(name: &str, xs: &[f64], maybe: Option<u8>, shape: Shape) -> S {
        S { name: name.into(), xs: xs.to_vec(), maybe, shape }
    }

    #[test]
    fn equal_values_hash_alike_and_every_difference_shows() {
        let base = key(&s("a", &[1.0, 2.0], None, Shape::A));
        assert_eq!(key(&s("a", &[1.0, 2.0], None, Shape::A)), base);
        let others = [
            s("b", &[1.0, 2.0], None, Shape::A),
            s("a", &[1.0, 2.5], None, Shape::A),
            s("a", &[1.0], None, Shape::A),
            s("a", &[1.0, 2.0], Some(0), Shape::A),
            s("a", &[1.0, 2.0], None, Shape::B(0)),
            s("a", &[1.0, 2.0], None, Shape::C { x: 0.0 }),
        ];
        let keys: Vec<u64> = others.iter().map(key).collect();
        for (i, k) in keys.iter().enumerate() {
            assert_ne!(*k, base, "case {i}");
            assert!(keys[..i].iter().all(|o| o != k), "case {i} collides");
        }
        // Lengths keep the boundaries: ("ab", "") is not ("a", "b").
        assert_ne!(key(&("ab", "")), key(&("a", "b")));
        assert_ne!(key(&(vec![1u8, 2], vec![3u8])), key(&(vec![1u8], vec![2u8, 3])));
    }
}
