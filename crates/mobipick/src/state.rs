//! The state variables of the paper's Table I, in a fixed-size layout so
//! that the planner's state copies are a plain memory copy.

use crate::types::{ArmPose, ObjId, ObjSet, ObjectClass, Place, TableId, MAX_OBJECTS, MAX_TABLES};
use serde::{Deserialize, Deserializer, Serialize};

/// An `Option` field read from a file must be written out (`null` when
/// absent): with this, a field left out is an error, not a silent `None`.
fn required<'de, D: Deserializer<'de>, T: Deserialize<'de>>(d: D) -> Result<Option<T>, D::Error> {
    Option::deserialize(d)
}

/// A planar pose (x, y in metres, theta in radians), the paper's P_B and P_O.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pose {
    /// x (m).
    pub x: f64,
    /// y (m).
    pub y: f64,
    /// Heading (rad).
    pub theta: f64,
}

impl Pose {
    /// A pose.
    pub const fn new(x: f64, y: f64, theta: f64) -> Pose {
        Pose { x, y, theta }
    }

    /// Planar distance to another pose (a plain square root: `hypot`'s
    /// overflow care costs a tenth of a rollout and poses are metres).
    pub fn distance(&self, other: &Pose) -> f64 {
        let (dx, dy) = (self.x - other.x, self.y - other.y);
        (dx * dx + dy * dy).sqrt()
    }

    /// As the geometry crate's planar pose.
    pub fn to_geometry(self) -> geometry::Pose2 {
        geometry::Pose2::new(self.x, self.y, self.theta)
    }
}

/// What the robot believes about one object.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Belief {
    /// C_O: the object's class.
    pub class: ObjectClass,
    /// Estimated pose (P_O); `None` until perceived.
    #[serde(deserialize_with = "required")]
    pub pose: Option<Pose>,
    /// Whether the estimate was refined by fine perception (read_current_pose).
    pub fine: bool,
    /// on(o, tb), derived from the estimated pose.
    #[serde(deserialize_with = "required")]
    pub on: Option<TableId>,
    /// in(o, box).
    #[serde(deserialize_with = "required")]
    pub inside: Option<ObjId>,
    /// The table it was first seen on (for collected(tb)).
    #[serde(deserialize_with = "required")]
    pub origin: Option<TableId>,
    /// Whether it stands on the target table.
    pub delivered: bool,
    /// Probability that it is where `on` says (a table); 1 in the paper's
    /// belief. Meaningless while `on` is `None`.
    pub here: f32,
    /// Probability that it stands on each other table, pose unknown; what
    /// `here` and these leave is "on no table" (taken away). All zero in
    /// the paper's belief.
    pub elsewhere: [f32; MAX_TABLES],
    /// Whether a look for it where it is believed failed since it was last
    /// seen (the learning belief).
    pub missed: bool,
    /// The sides of its table it was detected from since it was last
    /// located there (bit 0 the front, then [`crate::Side`]'s order); 0 when
    /// none is known (the learning belief).
    pub seen_from: u8,
}

impl Belief {
    /// Nothing known yet about an object of this class.
    pub const fn unknown(class: ObjectClass) -> Belief {
        Belief {
            class,
            pose: None,
            fine: false,
            on: None,
            inside: None,
            origin: None,
            delivered: false,
            here: 1.0,
            elsewhere: [0.0; MAX_TABLES],
            missed: false,
            seen_from: 0,
        }
    }
}

/// The state variables.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct State {
    /// P_B: the robot's believed base pose.
    pub base: Pose,
    /// The named place the base was last sent to and reached.
    #[serde(deserialize_with = "required")]
    pub at: Option<Place>,
    /// Beliefs about objects (first `n_objects` used).
    pub objects: [Belief; MAX_OBJECTS],
    /// Number of objects in the scenario.
    pub n_objects: u8,
    /// The target table.
    pub target: TableId,
    /// Number of tables in the scenario.
    pub n_tables: u8,
    /// What the gripper holds.
    #[serde(deserialize_with = "required")]
    pub holding: Option<ObjId>,
    /// not_visited(tb), one bit per table.
    pub not_visited: u8,
    /// collected(tb): objects from tb now on the target table.
    pub collected: [ObjSet; MAX_TABLES],
    /// Shoulder pan joint, degrees.
    pub pan: i16,
    /// Shoulder lift joint, degrees.
    pub lift: i16,
    /// The arm's named posture.
    pub arm: ArmPose,
    /// Whether the emergency stop is engaged.
    pub estop: bool,
    /// Tables the robot chose to leave during their collection (one bit per
    /// table; the learning methods' `leave_table`).
    pub left: u8,
    /// Per table, how often each part of its top was perceived from each
    /// side without finding what was not located yet: 2-bit counts (at most
    /// 3) for 8 cells by 4 sides (the learning belief; see `belief`).
    pub looked: [u64; MAX_TABLES],
    /// Tables scanned (or tried) during exploration, one bit per table.
    pub scanned: u8,
    /// The robot was restarted and has not explored the lab again since:
    /// what it believed of the objects was forgotten, and the collection
    /// is held until the look that replaces it. Absent from a file (and
    /// left out when false, so logs of runs without a restart are as
    /// before): false.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub stale: bool,
}

impl State {
    /// A state with nothing perceived, every table unvisited, the robot at
    /// `start`; `classes` are the objects' classes (at most [`MAX_OBJECTS`]).
    pub fn initial(
        start: Pose,
        n_tables: usize,
        classes: &[ObjectClass],
        target: TableId,
    ) -> State {
        let mut objects = [Belief::unknown(ObjectClass::Tool); MAX_OBJECTS];
        for (b, c) in objects.iter_mut().zip(classes) {
            b.class = *c;
        }
        let n_tables = n_tables.min(MAX_TABLES);
        State {
            base: start,
            at: Some(Place::Start),
            objects,
            n_objects: classes.len().min(MAX_OBJECTS) as u8,
            target,
            n_tables: n_tables as u8,
            holding: None,
            not_visited: if n_tables >= 8 { u8::MAX } else { (1u8 << n_tables) - 1 },
            collected: [ObjSet::default(); MAX_TABLES],
            pan: 0,
            lift: 0,
            arm: ArmPose::Transport,
            estop: false,
            left: 0,
            looked: [0; MAX_TABLES],
            scanned: 0,
            stale: false,
        }
    }

    /// The side of its table the base looks from (see [`Place::approach`]).
    pub fn side(&self) -> usize {
        self.at.map_or(0, Place::approach)
    }

    /// The belief about `o`.
    pub fn obj(&self, o: ObjId) -> &Belief {
        &self.objects[o.0 as usize]
    }

    /// The belief about `o`, to assign.
    pub fn obj_mut(&mut self, o: ObjId) -> &mut Belief {
        &mut self.objects[o.0 as usize]
    }

    /// All object ids.
    pub fn object_ids(&self) -> impl Iterator<Item = ObjId> {
        (0..self.n_objects).map(ObjId)
    }

    /// The tools (not the box) believed delivered: on the target table,
    /// alone or in a box that is.
    pub fn delivered_tools(&self) -> impl Iterator<Item = ObjId> + '_ {
        self.object_ids().filter(|&o| {
            let b = self.obj(o);
            let boxed = b.inside.is_some_and(|bx| self.obj(bx).delivered);
            b.class == ObjectClass::Tool && (b.delivered || boxed)
        })
    }

    /// All table ids.
    pub fn table_ids(&self) -> impl Iterator<Item = TableId> {
        (0..self.n_tables).map(TableId)
    }

    /// not_visited(tb).
    pub fn is_unvisited(&self, tb: TableId) -> bool {
        self.not_visited & (1 << tb.0) != 0
    }

    /// Mark tb visited.
    pub fn visit(&mut self, tb: TableId) {
        self.not_visited &= !(1 << tb.0);
    }

    /// Objects believed on `tb` (not held, not in a box).
    pub fn on_table(&self, tb: TableId) -> impl Iterator<Item = ObjId> + '_ {
        self.object_ids().filter(move |&o| self.stands_on(o, tb))
    }

    /// Whether `o` is believed on `tb` (not held, not in a box).
    fn stands_on(&self, o: ObjId, tb: TableId) -> bool {
        let b = self.obj(o);
        b.on == Some(tb) && b.inside.is_none() && self.holding != Some(o)
    }

    /// Tools believed on `tb`, known, not delivered and not in a box: what
    /// is left to collect there.
    pub fn collectable(&self, tb: TableId) -> impl Iterator<Item = ObjId> + '_ {
        self.on_table(tb).filter(move |&o| {
            let b = self.obj(o);
            b.class == ObjectClass::Tool && !b.delivered
        })
    }

    /// Boxes believed on `tb`.
    pub fn boxes_on(&self, tb: TableId) -> impl Iterator<Item = ObjId> + '_ {
        self.on_table(tb).filter(move |&o| self.obj(o).class == ObjectClass::Box)
    }

    /// The first box (in id order) on `tb` that holds something: one pass
    /// over the objects instead of one per box.
    pub fn loaded_box_on(&self, tb: TableId) -> Option<ObjId> {
        let is_box_here = |b: ObjId| {
            b.0 < self.n_objects && self.obj(b).class == ObjectClass::Box && self.stands_on(b, tb)
        };
        self.object_ids().filter_map(|o| self.obj(o).inside.filter(|&b| is_box_here(b))).min()
    }

    /// Source tables still unvisited with something known to collect.
    pub fn tables_left(&self) -> impl Iterator<Item = TableId> + '_ {
        self.table_ids().filter(move |&tb| {
            tb != self.target && self.is_unvisited(tb) && self.collectable(tb).next().is_some()
        })
    }

    /// Objects believed inside box `b`.
    pub fn contents(&self, b: ObjId) -> impl Iterator<Item = ObjId> + '_ {
        self.object_ids().filter(move |&o| self.obj(o).inside == Some(b))
    }
}
