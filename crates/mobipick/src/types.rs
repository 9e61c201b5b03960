//! The domain's vocabulary: robots, tables, objects, places, arm postures,
//! and the fixed-size id sets the state is built from.

use serde::{Deserialize, Serialize};
use std::fmt;

/// Most tables a scenario may have: a table id is one byte, so a table set
/// is 32 bytes and a state copy stays a few plain copies.
pub const MAX_TABLES: usize = 256;
/// Most objects (the box included) a scenario may have: an object id is
/// one byte.
pub const MAX_OBJECTS: usize = 256;

/// A robot (the paper's `r`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Robot(pub u8);

/// A table, by index into the scenario's tables.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct TableId(pub u8);

/// An object (the box included), by index into the scenario's objects.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct ObjId(pub u8);

impl fmt::Display for TableId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "table#{}", self.0)
    }
}

impl fmt::Display for ObjId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "obj#{}", self.0)
    }
}

/// Where the base can be sent.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Place {
    /// Where the robot started.
    Start,
    /// The base pose in front of a table, for fine perception and grasping.
    Base(TableId),
    /// A pose further back, for the wide scan of exploration.
    Scan(TableId),
    /// A base pose at another side of a table (one the layout declares
    /// reachable), for perceiving and grasping from there.
    Side(TableId, Side),
}

impl Place {
    /// The table this is a base pose of (its front or another side); the
    /// scan pose and the start are none: nothing is grasped from them.
    pub fn beside(self) -> Option<TableId> {
        match self {
            Place::Base(tb) | Place::Side(tb, _) => Some(tb),
            Place::Start | Place::Scan(_) => None,
        }
    }

    /// The side of its table a place looks from: 0 the front (the base
    /// and scan poses, and anything not at a table), then [`Side`]'s order.
    pub fn approach(self) -> usize {
        match self {
            Place::Side(_, side) => side as usize + 1,
            _ => 0,
        }
    }
}

/// A side of a table other than the front (where the base and scan poses
/// are), as seen from the front facing the table.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    /// The table's +y end: on the left of a robot facing it from the front.
    Left,
    /// The table's -y end.
    Right,
    /// Opposite the front.
    Back,
}

impl Side {
    /// Every side, in order.
    pub const ALL: [Side; 3] = [Side::Left, Side::Right, Side::Back];

    /// Its name in scenario and robot files.
    pub fn name(self) -> &'static str {
        match self {
            Side::Left => "left",
            Side::Right => "right",
            Side::Back => "back",
        }
    }
}

/// The paper's C_O: what kind of thing an object is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ObjectClass {
    /// Something worth collecting.
    Tool,
    /// A container that carries other objects (no reward of its own).
    Box,
}

/// Named arm postures (`move_arm_to_pose`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ArmPose {
    /// Folded for driving.
    Transport,
    /// The wide-angle scan posture of exploration.
    Scan,
    /// Reaching over a table to place.
    Place,
    /// The observation family (pan and lift set by `set_arm_joints`).
    Observe,
}

/// What a grasp takes an object from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Surface {
    /// A table top.
    Table(TableId),
    /// The inside of a box.
    Box(ObjId),
}

/// The words of an id set: one bit per possible one-byte id.
const WORDS: usize = 4;

/// A set of one-byte ids as a fixed bit set (no allocation in state copies).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
struct Bits([u64; WORDS]);

impl Bits {
    fn has(&self, i: u8) -> bool {
        self.0[usize::from(i) / 64] & (1 << (i % 64)) != 0
    }

    fn insert(&mut self, i: u8) {
        self.0[usize::from(i) / 64] |= 1 << (i % 64);
    }

    fn remove(&mut self, i: u8) {
        self.0[usize::from(i) / 64] &= !(1 << (i % 64));
    }

    fn len(&self) -> u32 {
        self.0.iter().map(|w| w.count_ones()).sum()
    }

    fn is_empty(&self) -> bool {
        self.0.iter().all(|&w| w == 0)
    }

    /// The members in increasing order, one step per member.
    fn iter(self) -> impl Iterator<Item = u8> {
        self.0.into_iter().enumerate().flat_map(|(k, mut w)| {
            std::iter::from_fn(move || {
                (w != 0).then(|| {
                    let b = w.trailing_zeros();
                    w &= w - 1;
                    (k * 64) as u8 + b as u8
                })
            })
        })
    }

    /// The ids below `n`.
    fn below(n: usize) -> Bits {
        let mut b = Bits::default();
        for (k, w) in b.0.iter_mut().enumerate() {
            let bits = n.saturating_sub(k * 64).min(64);
            *w = if bits == 64 { u64::MAX } else { (1u64 << bits) - 1 };
        }
        b
    }
}

impl Serialize for Bits {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(self.iter())
    }
}

/// Reads a set as its ids in a list, or (as files before the list form
/// wrote them) a bit set in one integer, bit `i` for id `i`.
struct BitsVisitor;

impl<'de> serde::de::Visitor<'de> for BitsVisitor {
    type Value = Bits;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a list of ids from 0 to 255 (or a bit set integer)")
    }

    fn visit_u64<E: serde::de::Error>(self, mask: u64) -> Result<Bits, E> {
        Ok(Bits([mask, 0, 0, 0]))
    }

    fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<Bits, A::Error> {
        let mut b = Bits::default();
        while let Some(i) = seq.next_element::<u8>()? {
            b.insert(i);
        }
        Ok(b)
    }
}

impl<'de> Deserialize<'de> for Bits {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(BitsVisitor)
    }
}

/// A set of ids of one kind, over [`Bits`].
macro_rules! id_set {
    ($(#[$doc:meta])* $set:ident of $id:ident) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
        #[serde(transparent)]
        pub struct $set(Bits);

        impl $set {
            /// Whether `x` is in the set.
            pub fn has(self, x: $id) -> bool {
                self.0.has(x.0)
            }

            /// Add `x`.
            pub fn insert(&mut self, x: $id) {
                self.0.insert(x.0);
            }

            /// Remove `x`.
            pub fn remove(&mut self, x: $id) {
                self.0.remove(x.0);
            }

            /// How many members.
            pub fn len(self) -> u32 {
                self.0.len()
            }

            /// Whether it is empty.
            pub fn is_empty(self) -> bool {
                self.0.is_empty()
            }

            /// The members, in id order.
            pub fn iter(self) -> impl Iterator<Item = $id> {
                self.0.iter().map($id)
            }

            /// The ids below `n` (every one of `n` things).
            pub fn below(n: usize) -> $set {
                $set(Bits::below(n))
            }
        }

        impl FromIterator<$id> for $set {
            fn from_iter<I: IntoIterator<Item = $id>>(iter: I) -> Self {
                let mut set = $set::default();
                for x in iter {
                    set.insert(x);
                }
                set
            }
        }
    };
}

id_set!(
    /// A set of objects (written as a list of object ids).
    ObjSet of ObjId
);
id_set!(
    /// A set of tables (written as a list of table ids).
    TableSet of TableId
);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sets_hold_every_one_byte_id() {
        let ids = [0u8, 1, 63, 64, 127, 128, 200, 255];
        let s: ObjSet = ids.iter().map(|&i| ObjId(i)).collect();
        assert_eq!(s.len(), ids.len() as u32);
        assert_eq!(s.iter().map(|o| o.0).collect::<Vec<_>>(), ids);
        let mut t = s;
        t.remove(ObjId(64));
        assert!(!t.has(ObjId(64)) && t.has(ObjId(63)) && t.has(ObjId(255)));
        assert!(ObjSet::default().is_empty());
    }

    #[test]
    fn below_counts_across_words() {
        for n in [0, 1, 63, 64, 65, 128, 200, 256] {
            let s = TableSet::below(n);
            assert_eq!(s.len() as usize, n, "{n}");
            assert_eq!(s.iter().last().map(|t| t.0 as usize + 1).unwrap_or(0), n, "{n}");
        }
    }

    #[test]
    fn sets_read_lists_and_old_bit_sets_and_write_lists() {
        let s: ObjSet = serde_json::from_str("[0, 2, 70]").expect("a list of ids");
        assert_eq!(serde_json::to_string(&s).expect("serialises"), "[0,2,70]");
        let old: ObjSet = serde_json::from_str("5").expect("an old bit set");
        assert_eq!(old.iter().map(|o| o.0).collect::<Vec<_>>(), [0, 2]);
        serde_json::from_str::<ObjSet>("[256]").expect_err("an id past one byte");
        let e = serde_json::from_str::<ObjSet>("-1").expect_err("not a set");
        assert!(e.to_string().contains("list of ids"), "{e}");
    }
}
