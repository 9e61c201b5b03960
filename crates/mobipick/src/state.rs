//! The state variables of the paper's Table I, sized by the scenario, in
//! a layout whose copies refill vectors in place (the planner copies a
//! state once per rollout).

use crate::types::{
    ArmPose, ObjId, ObjSet, ObjectClass, Place, TableId, TableSet, MAX_OBJECTS, MAX_TABLES,
};
use serde::{Deserialize, Serialize};

mod file;
use file::StateFile;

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

/// What the robot believes about one object (its probabilities on other
/// tables are the state's [`State::elsewhere`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Belief {
    /// C_O: the object's class.
    pub class: ObjectClass,
    /// Estimated pose (P_O); `None` until perceived.
    pub pose: Option<Pose>,
    /// Whether the estimate was refined by fine perception (read_current_pose).
    pub fine: bool,
    /// on(o, tb), derived from the estimated pose.
    pub on: Option<TableId>,
    /// in(o, box).
    pub inside: Option<ObjId>,
    /// The table it was first seen on (for collected(tb)).
    pub origin: Option<TableId>,
    /// Whether it stands on the target table.
    pub delivered: bool,
    /// Probability that it is where `on` says (a table); 1 in the paper's
    /// belief. Meaningless while `on` is `None`.
    pub here: f32,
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
            missed: false,
            seen_from: 0,
        }
    }
}

/// The state variables. Sized by the scenario: one belief per object, one
/// entry per table, in vectors a planner's state copy refills in place
/// (`clone_from`); sets of tables and objects are fixed 32-byte bit sets.
#[derive(Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "StateFile", into = "StateFile")]
pub struct State {
    /// P_B: the robot's believed base pose.
    pub base: Pose,
    /// The named place the base was last sent to and reached.
    pub at: Option<Place>,
    /// Beliefs about objects, one per object of the scenario.
    pub objects: Vec<Belief>,
    /// Per object, the probability that it stands on each table (pose
    /// unknown) other than where `on` says: row `o` of `n_tables` entries.
    /// What `here` and these leave is "on no table" (taken away). All zero
    /// in the paper's belief.
    elsewhere: Vec<f32>,
    /// The target table.
    pub target: TableId,
    /// What the gripper holds.
    pub holding: Option<ObjId>,
    /// not_visited(tb).
    pub not_visited: TableSet,
    /// collected(tb): objects from tb now on the target table, one per table.
    pub collected: Vec<ObjSet>,
    /// Shoulder pan joint, degrees.
    pub pan: i16,
    /// Shoulder lift joint, degrees.
    pub lift: i16,
    /// The arm's named posture.
    pub arm: ArmPose,
    /// Whether the emergency stop is engaged.
    pub estop: bool,
    /// Tables the robot chose to leave during their collection (the
    /// learning methods' `leave_table`).
    pub left: TableSet,
    /// Per table, how often each part of its top was perceived from each
    /// side without finding what was not located yet: 2-bit counts (at most
    /// 3) for 8 cells by 4 sides (the learning belief; see `belief`).
    pub looked: Vec<u64>,
    /// Tables scanned (or tried) during exploration.
    pub scanned: TableSet,
    /// The robot was restarted and has not explored the lab again since:
    /// what it believed of the objects was forgotten, and the collection
    /// is held until the look that replaces it.
    pub stale: bool,
}

opmodel::clone_reusing!(State {
    base,
    at,
    objects,
    elsewhere,
    target,
    holding,
    not_visited,
    collected,
    pan,
    lift,
    arm,
    estop,
    left,
    looked,
    scanned,
    stale
});

impl State {
    /// A state with nothing perceived, every table unvisited, the robot at
    /// `start`; `classes` are the objects' classes (at most [`MAX_OBJECTS`];
    /// tables at most [`MAX_TABLES`], as scenario validation ensures).
    pub fn initial(
        start: Pose,
        n_tables: usize,
        classes: &[ObjectClass],
        target: TableId,
    ) -> State {
        let n_tables = n_tables.min(MAX_TABLES);
        let classes = &classes[..classes.len().min(MAX_OBJECTS)];
        State {
            base: start,
            at: Some(Place::Start),
            objects: classes.iter().map(|&c| Belief::unknown(c)).collect(),
            elsewhere: vec![0.0; classes.len() * n_tables],
            target,
            holding: None,
            not_visited: TableSet::below(n_tables),
            collected: vec![ObjSet::default(); n_tables],
            pan: 0,
            lift: 0,
            arm: ArmPose::Transport,
            estop: false,
            left: TableSet::default(),
            looked: vec![0; n_tables],
            scanned: TableSet::default(),
            stale: false,
        }
    }

    /// Number of objects in the scenario.
    pub fn n_objects(&self) -> usize {
        self.objects.len()
    }

    /// Number of tables in the scenario.
    pub fn n_tables(&self) -> usize {
        self.collected.len()
    }

    /// The bytes one copy of the state holds (its own and its vectors'
    /// contents): what a planner's state copy moves.
    pub fn bytes(&self) -> usize {
        std::mem::size_of::<State>()
            + std::mem::size_of_val(&self.objects[..])
            + std::mem::size_of_val(&self.elsewhere[..])
            + std::mem::size_of_val(&self.collected[..])
            + std::mem::size_of_val(&self.looked[..])
    }

    /// Whether `o` is one of the scenario's objects.
    pub fn is_object(&self, o: ObjId) -> bool {
        usize::from(o.0) < self.objects.len()
    }

    /// Whether `tb` is one of the scenario's tables.
    pub fn is_table(&self, tb: TableId) -> bool {
        usize::from(tb.0) < self.n_tables()
    }

    /// The probabilities that `o` stands on each table other than where
    /// `on` says, pose unknown (indexed by table).
    pub fn elsewhere(&self, o: ObjId) -> &[f32] {
        let n = self.n_tables();
        &self.elsewhere[usize::from(o.0) * n..][..n]
    }

    /// The probability that `o` stands on `tb` (pose unknown), when `on`
    /// says elsewhere: [`State::elsewhere`] at `tb`, with one index.
    #[inline]
    pub fn elsewhere_on(&self, o: ObjId, tb: TableId) -> f32 {
        let n = self.n_tables();
        debug_assert!(usize::from(tb.0) < n, "table ids are checked on input");
        self.elsewhere[usize::from(o.0) * n + usize::from(tb.0)]
    }

    /// [`State::elsewhere`], to assign.
    pub fn elsewhere_mut(&mut self, o: ObjId) -> &mut [f32] {
        self.belief_mut(o).1
    }

    /// The belief about `o` and its probabilities elsewhere, to assign
    /// together.
    pub fn belief_mut(&mut self, o: ObjId) -> (&mut Belief, &mut [f32]) {
        let n = self.n_tables();
        let i = usize::from(o.0);
        (&mut self.objects[i], &mut self.elsewhere[i * n..][..n])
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
        (0..self.objects.len()).map(|i| ObjId(i as u8))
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
        (0..self.n_tables()).map(|i| TableId(i as u8))
    }

    /// not_visited(tb).
    pub fn is_unvisited(&self, tb: TableId) -> bool {
        self.not_visited.has(tb)
    }

    /// Mark tb visited.
    pub fn visit(&mut self, tb: TableId) {
        self.not_visited.remove(tb);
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
            self.is_object(b) && self.obj(b).class == ObjectClass::Box && self.stands_on(b, tb)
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
