//! The domain's vocabulary: robots, tables, objects, places, arm postures,
//! and the small fixed-size sets the state is built from.

use serde::{Deserialize, Serialize};
use std::fmt;

/// Most tables a scenario may have.
pub const MAX_TABLES: usize = 8;
/// Most objects a scenario may have.
pub const MAX_OBJECTS: usize = 16;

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

/// A set of objects, as a bit set (no allocation in state copies).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(transparent)]
pub struct ObjSet(pub u16);

impl ObjSet {
    /// Whether `o` is in the set.
    pub fn has(self, o: ObjId) -> bool {
        self.0 & (1 << o.0) != 0
    }

    /// The set with `o` added.
    pub fn insert(&mut self, o: ObjId) {
        self.0 |= 1 << o.0;
    }

    /// The set with `o` removed.
    pub fn remove(&mut self, o: ObjId) {
        self.0 &= !(1 << o.0);
    }

    /// How many objects.
    pub fn len(self) -> u32 {
        self.0.count_ones()
    }

    /// Whether it is empty.
    pub fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// The members, in id order.
    pub fn iter(self) -> impl Iterator<Item = ObjId> {
        (0..MAX_OBJECTS as u8).filter(move |&i| self.0 & (1 << i) != 0).map(ObjId)
    }
}

impl FromIterator<ObjId> for ObjSet {
    fn from_iter<I: IntoIterator<Item = ObjId>>(iter: I) -> Self {
        let mut set = ObjSet::default();
        for o in iter {
            set.insert(o);
        }
        set
    }
}
