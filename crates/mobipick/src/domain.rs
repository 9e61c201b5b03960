//! The domain: tasks, commands, parameters, observations, and the
//! planner's command models (the expert's estimates).

use crate::belief;
use crate::config::{Estimates, Exploration, Layout, Methods, Perception};
use crate::memo::KeyHash;
use crate::sight::Sight;
use crate::state::{Pose, State};
use crate::types::{ArmPose, ObjId, ObjSet, ObjectClass, Place, Robot, Surface, TableId, TableSet};
use crate::view::Viewer;
use opmodel::{Decay, Domain, Invalid, Label, Method, MethodId, Rng, Sampled, Seconds, Utility};
use serde::{Deserialize, Serialize};
use std::cell::OnceCell;

/// The ten tasks of the paper's Table I, plus the e-stop events.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Task {
    /// Collect every object worth collecting onto the target table (the root).
    CollectAllObjs(Robot),
    /// Visit every source table and scan it wide from a distance.
    Explore(Robot),
    /// Collect from one (planner-chosen) unvisited source table.
    CollectObjsFromTable(Robot),
    /// Collect one object from table tb (with or without the box).
    CollectObj(Robot, TableId),
    /// Refine an object's pose estimate (planner chooses pan and lift).
    Perceive(Robot, ObjId),
    /// Drive the base to a place.
    Drive(Robot, Place),
    /// Perceive and grasp an object on a table.
    GetObject(Robot, ObjId, TableId),
    /// Put the held object on a table.
    PutObject(Robot, ObjId, TableId),
    /// Carry an object from one table to another.
    MoveObject(Robot, ObjId, TableId, TableId),
    /// Put the held object into a box standing on a table.
    InsertObject(Robot, TableId, ObjId, ObjId),
    /// At a table being collected, do the next thing: collect an object,
    /// look again, or leave (the learning methods).
    AtTable(Robot, TableId),
    /// A loaded box on a table goes on: to the target, or to another source
    /// table to be filled further (the learning methods).
    DeliverBox(Robot, ObjId, TableId),
    /// Whatever the gripper holds, when the step that was to use it could
    /// not: deliver it or put it down on a table (the learning methods).
    Holding(Robot, ObjId),
    /// Event: the emergency stop was engaged.
    EStopEngaged(Robot),
    /// Event: the operator released the emergency stop.
    EStopReleased(Robot),
}

impl Task {
    /// The table a task works at, for those that work at one table.
    pub fn table(&self) -> Option<TableId> {
        match *self {
            Task::CollectObj(_, tb)
            | Task::AtTable(_, tb)
            | Task::GetObject(_, _, tb)
            | Task::DeliverBox(_, _, tb) => Some(tb),
            _ => None,
        }
    }
}

/// The eight commands of the paper's Table I, plus a wait used during an e-stop.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Command {
    /// move(r, l1, l2): drive the base.
    Move(Robot, Place, Place),
    /// read_current_pose(r, o, pan, lift): fine pose estimate of one object.
    ReadCurrentPose(Robot, ObjId, i16, i16),
    /// grasp(r, o, from_what).
    Grasp(Robot, ObjId, Surface),
    /// perceive_table(r, tb, pan, lift): detect every visible object.
    PerceiveTable(Robot, TableId, i16, i16),
    /// move_arm_to_pose(r, arm_pose).
    MoveArmToPose(Robot, ArmPose),
    /// set_arm_joints(r, pan, lift).
    SetArmJoints(Robot, i16, i16),
    /// place(r, o, on_what).
    Place(Robot, ObjId, TableId),
    /// store_object(r, tb, o, box).
    StoreObject(Robot, TableId, ObjId, ObjId),
    /// Wait this many seconds (an extension: waiting out an e-stop).
    Wait(Robot, u16),
}

impl Command {
    /// Whether the command moves the arm (and so fails during an e-stop).
    pub fn uses_arm(&self) -> bool {
        matches!(
            self,
            Command::Grasp(..)
                | Command::MoveArmToPose(..)
                | Command::SetArmJoints(..)
                | Command::Place(..)
                | Command::StoreObject(..)
        )
    }
}

/// The method arguments a task does not bind.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Params {
    /// None.
    #[default]
    None,
    /// A table (collect_objs_from_table).
    Table(TableId),
    /// An object (collect_obj).
    Obj(ObjId),
    /// The box to put objects in (collect_obj with the box).
    Box(ObjId),
    /// A camera pose: shoulder pan and lift, degrees (perceive).
    View(i16, i16),
    /// A base pose of the task's table to work from (get_object, learning).
    At(Place),
    /// A base pose of the task's table and a camera pose to perceive the
    /// table from (look_again, learning).
    Look(Place, i16, i16),
}

/// A state change the robot reports.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Observation {
    /// The base's localised pose, and the place reached (if it was reached).
    Base(Pose, Option<Place>),
    /// An object was detected at this pose (fine: by read_current_pose).
    Object(ObjId, Pose, bool),
    /// An object is now in a box.
    Inside(ObjId, ObjId),
    /// The held object was put on a table.
    Placed(ObjId, TableId),
    /// What the gripper holds.
    Holding(Option<ObjId>),
    /// The arm's joints (pan, lift) and posture.
    Arm(i16, i16, ArmPose),
    /// The e-stop's state.
    EStop(bool),
    /// read_current_pose found no object at the view (pan, lift).
    NotDetected(ObjId, i16, i16),
    /// An object seen in passing (in the view of a read of another one),
    /// at this coarse pose.
    Glimpsed(ObjId, Pose),
    /// perceive_table of a table from (pan, lift) ended; these objects
    /// were reported (each also by an `Object` observation), the others not.
    TablePerceived(TableId, i16, i16, ObjSet),
    /// read_current_pose of an object at a table from (pan, lift) ended;
    /// these other objects were glimpsed in its view (each also by a
    /// `Glimpsed` observation), the others not.
    ReadEnded(ObjId, TableId, i16, i16, ObjSet),
    /// The robot was restarted: where the objects not delivered stand may
    /// be wrong now. It is forgotten (back to what was known before the
    /// first look; what is held or in a box is kept), every table is to be
    /// visited again, and the belief is stale until the lab is explored
    /// again: roots other than the exploration are held until then.
    Restarted,
}

/// The box the model's cell coverage checks stands for an object not
/// located yet (x, y, z), metres: a typical tool of the paper's lab.
const CELL_PROBE: [f64; 3] = [0.1, 0.1, 0.15];

/// One perception of a table as the learning belief sees it.
struct Look {
    /// The camera view (pan, lift).
    view: (i16, i16),
    /// The cells of the table top its frustum covers (see [`belief::CELLS`]).
    cover: u8,
    /// The side of the table it looks from.
    side: usize,
    /// Its chance to find an object not located yet, if it stands there
    /// (worked out when first asked).
    unlocated: OnceCell<f32>,
}

/// The object-collection domain with its layout, estimates and methods.
pub struct Mobipick {
    /// Tables, objects, target, start.
    pub layout: Layout,
    /// The expert's estimates.
    pub estimates: Estimates,
    /// Camera and viewing poses.
    pub perception: Perception,
    /// LIMIT of the collection loop: no new collection starts after it, s.
    pub limit: Seconds,
    /// The robot.
    pub robot: Robot,
    /// The paper's methods and belief, or the learning ones.
    pub methods_kind: Methods,
    /// How the learning methods explore (the paper's always tour).
    pub exploration: Exploration,
    /// The frustum check and its memo, shared by the planner's workers
    /// and the methods.
    sight: Sight,
    methods: Vec<Method<Mobipick>>,
}

impl Mobipick {
    /// The domain for a layout.
    pub fn new(
        layout: Layout,
        estimates: Estimates,
        perception: Perception,
        limit: Seconds,
    ) -> Mobipick {
        let sight = Sight::new(Viewer::new(&perception));
        let (kind, exploration) = (Methods::default(), Exploration::default());
        let methods =
            crate::methods::all(&layout, &perception, &estimates, &sight, kind, exploration);
        Mobipick {
            layout,
            estimates,
            perception,
            limit,
            robot: Robot(1),
            methods_kind: kind,
            exploration,
            sight,
            methods,
        }
    }

    /// The same domain with the paper's or the learning methods and belief.
    pub fn with_methods(mut self, kind: Methods) -> Mobipick {
        self.methods = crate::methods::all(
            &self.layout,
            &self.perception,
            &self.estimates,
            &self.sight,
            kind,
            self.exploration,
        );
        self.methods_kind = kind;
        self
    }

    /// The same domain exploring as `exploration` says (learning methods).
    pub fn with_exploration(mut self, exploration: Exploration) -> Mobipick {
        self.methods = crate::methods::all(
            &self.layout,
            &self.perception,
            &self.estimates,
            &self.sight,
            self.methods_kind,
            exploration,
        );
        self.exploration = exploration;
        self
    }

    /// Whether the belief learns (the learning methods).
    pub fn learns(&self) -> bool {
        self.methods_kind == Methods::Learning
    }

    /// The state before anything is perceived.
    pub fn initial_state(&self) -> State {
        let classes: Vec<ObjectClass> = self.layout.objects.iter().map(|o| o.class).collect();
        let mut s = State::initial(
            self.layout.start,
            self.layout.tables.len(),
            &classes,
            self.layout.target,
        );
        if self.learns() {
            belief::prior(&mut s, &self.estimates);
        }
        s
    }

    /// The camera geometry.
    pub fn viewer(&self) -> &Viewer {
        &self.sight.viewer
    }

    /// The world pose of a place.
    pub fn place_pose(&self, p: Place) -> Pose {
        self.layout.place(p, &self.perception)
    }

    /// The class of an object.
    pub fn class(&self, o: ObjId) -> ObjectClass {
        self.layout.objects[o.0 as usize].class
    }

    /// The paper's utility with these constants.
    pub fn utility(decay: Decay) -> Result<Utility, opmodel::UtilityError> {
        Utility::decayed(decay)
    }

    /// Whether the planner's frustum check passes: `o`'s estimated box fully
    /// inside the camera frustum at (pan, lift) from the believed base pose.
    pub fn sees(&self, state: &State, o: ObjId, pan: i16, lift: i16) -> bool {
        let b = state.obj(o);
        let Some(pose) = b.pose else { return false };
        let size = self.layout.objects[o.0 as usize].size;
        // `on` is the table under `pose` whenever it is set (see `place_belief`).
        let height = b.on.map_or_else(|| self.table_height(pose), |t| self.layout.table(t).height);
        self.sight.sees(state, o, pose, size, height, pan, lift)
    }

    /// Height of the table under a planar pose (0 on the floor).
    pub fn table_height(&self, pose: Pose) -> f64 {
        self.layout.table_at(pose.x, pose.y).map_or(0.0, |t| self.layout.table(t).height)
    }

    /// A drive's time: at the estimated speed, or at one drawn around it
    /// when its spread is given.
    fn drive_time(&self, from: Pose, to: Pose, rng: &mut Rng) -> f64 {
        let speed = time(self.estimates.speed, self.estimates.speed_spread, rng);
        from.distance(&to) / speed + self.estimates.drive_overhead
    }

    /// Set `on` from the pose estimate (the symbolic fact derived from poses).
    pub fn place_belief(&self, state: &mut State, o: ObjId, pose: Pose, fine: bool) {
        let on = self.layout.table_at(pose.x, pose.y);
        let side = 1 << state.side();
        let b = state.obj_mut(o);
        let again = b.on == on && on.is_some();
        b.pose = Some(pose);
        b.fine = fine;
        b.on = on;
        if b.origin.is_none() {
            b.origin = on;
        }
        if self.learns() {
            // Seen again on the same table: one more side it shows itself to.
            let b = state.obj_mut(o);
            b.seen_from = if again { b.seen_from | side } else { side };
            if fine {
                belief::certain(state, o);
            } else {
                belief::seen(state, o, on, &self.estimates);
            }
            // Seen on a table the robot had left: that table changed.
            if let Some(tb) = on {
                state.left.remove(tb);
            }
        }
    }

    /// The look a perception of `tb` from (pan, lift) makes from the
    /// believed base and posture: the cells of the top it covers, the side
    /// it looks from, and its chance to find an object not located yet.
    fn look(&self, s: &State, tb: TableId, pan: i16, lift: i16) -> Look {
        let table = self.layout.table(tb);
        let scan = u64::from(s.arm == ArmPose::Scan);
        let view = (u64::from(pan as u16) << 16) | u64::from(lift as u16);
        // Tagged apart from the keys of `sees` by the all-ones last word.
        // The table's pose names its cells, so their centres (a sine and a
        // cosine each) are worked out on a miss only; the eight answers
        // share one word of the memo.
        let key = KeyHash::of(&[
            s.base.x.to_bits(),
            s.base.y.to_bits(),
            s.base.theta.to_bits(),
            table.center.x.to_bits(),
            table.center.y.to_bits(),
            table.height.to_bits(),
            scan,
            view,
            u64::from(tb.0),
            table.center.theta.to_bits(),
            u64::MAX,
        ]);
        let cover = self.sight.memo.get_or_bits::<{ belief::CELLS as u32 }>(key.finish(), || {
            let Some(f) = self.sight.viewer.frustum(s.base, s.arm, pan, lift) else { return 0 };
            let mut cover = 0;
            for c in 0..belief::CELLS {
                let obb = Viewer::obb(belief::cell_centre(table, c), CELL_PROBE, table.height);
                if f.contains_box(&obb) {
                    cover |= 1 << c;
                }
            }
            cover
        }) as u8;
        Look { view: (pan, lift), cover, side: s.side(), unlocated: OnceCell::new() }
    }

    /// The probability the model gives a detection of `o` on `tb` by a
    /// perception making `look`, if it stands there.
    fn table_detect(&self, s: &State, o: ObjId, tb: TableId, look: &Look) -> f32 {
        let b = s.obj(o);
        if b.on == Some(tb) && b.pose.is_some() {
            // Located here: the frustum check on its estimate decides.
            if self.sees(s, o, look.view.0, look.view.1) {
                self.estimates.table_detect as f32 * self.side_factor(s, o)
            } else {
                0.0
            }
        } else {
            // Believed elsewhere or unseen: no pose here to check, only the
            // cells the look covers and what earlier looks missed; the same
            // for every such object (the counts are the table's).
            *look.unlocated.get_or_init(|| {
                belief::find_unlocated(s, tb, look.cover, look.side, &self.estimates)
            })
        }
    }

    /// The factor on a detection of a located object from the side the
    /// base is at: 1 from a side it was seen from (or when none is known),
    /// `side_visible` from another.
    pub(crate) fn side_factor(&self, s: &State, o: ObjId) -> f32 {
        let seen_from = s.obj(o).seen_from;
        let side = s.side();
        if seen_from == 0 || seen_from & (1 << side) != 0 {
            1.0
        } else {
            self.estimates.side_visible as f32
        }
    }

    /// The probability the model gives read_current_pose of `o` from (pan,
    /// lift) a detection, if `o` stands where it is believed.
    fn read_detect(&self, s: &State, o: ObjId, pan: i16, lift: i16) -> f32 {
        if self.within_reach(s, o) && self.sees(s, o, pan, lift) {
            self.estimates.read_detect as f32 * self.side_factor(s, o)
        } else {
            0.0
        }
    }

    /// Whether `o`'s estimated pose is within `d_max` of the believed base
    /// (where read_current_pose can refine it).
    pub fn within_reach(&self, s: &State, o: ObjId) -> bool {
        s.obj(o).pose.is_some_and(|p| p.distance(&s.base) <= self.perception.d_max)
    }

    /// Objects a perception of a table could find (not held, boxed or delivered).
    fn loose(s: &State) -> impl Iterator<Item = ObjId> + '_ {
        s.object_ids().filter(move |&o| {
            let b = s.obj(o);
            s.holding != Some(o) && b.inside.is_none() && !b.delivered
        })
    }

    /// The learning model of a look at `tb` from (pan, lift), by
    /// perceive_table or by the view of a `read` of another object: each
    /// object is found with the belief's chance that it stands there times
    /// the detection estimate. Returns whether it found any.
    fn sample_look(
        &self,
        s: &mut State,
        tb: TableId,
        (pan, lift): (i16, i16),
        read: Option<ObjId>,
        rng: &mut Rng,
    ) -> bool {
        let mut found = false;
        let look = self.look(s, tb, pan, lift);
        for o in Self::loose(s).filter(|&o| Some(o) != read).collect::<ObjSet>().iter() {
            // Nothing to find or learn where the belief puts no chance.
            let chance = belief::chance_on(s, o, tb);
            if chance <= 0.0 {
                continue;
            }
            let pd = self.table_detect(s, o, tb, &look);
            let p = chance * pd;
            if p <= 0.0 {
                continue;
            }
            if rng.chance(f64::from(p)) {
                found = true;
                let b = s.obj(o);
                // Found where it was not believed: the model knows no pose
                // but a cell's, drawn by how likely it is there.
                let pose = match b.pose {
                    Some(pose) if b.on == Some(tb) => pose,
                    _ => {
                        let u = rng.uniform(0.0, 1.0);
                        let c =
                            belief::found_cell(s, tb, look.cover, look.side, &self.estimates, u);
                        belief::cell_centre(self.layout.table(tb), c)
                    }
                };
                if read.is_some() {
                    self.glimpsed(s, o, pose);
                } else {
                    self.place_belief(s, o, pose, false);
                }
            } else {
                belief::missed(s, o, tb, pd, false);
            }
        }
        belief::add_look(s, tb, look.cover, look.side);
        found
    }

    /// `o` seen in passing at `pose` by a read of another object.
    fn glimpsed(&self, s: &mut State, o: ObjId, pose: Pose) {
        let on = self.layout.table_at(pose.x, pose.y);
        if s.obj(o).on == on && on.is_some() {
            // Where it was believed: keep the (maybe fine) estimate, and
            // a belief surer than a sighting's.
            if s.obj(o).here < self.estimates.stays as f32 {
                belief::seen(s, o, on, &self.estimates);
            }
            s.obj_mut(o).seen_from |= 1 << s.side();
        } else {
            self.place_belief(s, o, pose, false);
        }
    }

    /// Bayes on every loose object outside `found` after a look at `tb`
    /// from `view` (a table perception or a read's view) that did not
    /// report it, and the look counted for objects not located yet.
    fn not_seen(&self, s: &mut State, tb: TableId, view: (i16, i16), found: ObjSet) {
        let look = self.look(s, tb, view.0, view.1);
        let missed: Vec<ObjId> = Self::loose(s).filter(|&o| !found.has(o)).collect();
        for o in missed {
            let pd = self.table_detect(s, o, tb, &look);
            belief::missed(s, o, tb, pd, false);
        }
        belief::add_look(s, tb, look.cover, look.side);
    }

    /// A restarted robot: forget what may be wrong now (see
    /// [`Observation::Restarted`]). Deliveries the robot saw stand, what it
    /// holds it still knows, and what it stored in a box stays in it (a
    /// restart empties no box; a bridge whose restart is a fresh world may
    /// find the box empty, and its delivery then books what is not there).
    fn forget(&self, s: &mut State) {
        let fresh = self.initial_state();
        let held = s.holding;
        for o in s.object_ids() {
            let b = s.obj(o);
            let kept = b.delivered || held == Some(o) || b.inside.is_some();
            if !kept {
                *s.obj_mut(o) = *fresh.obj(o);
                s.elsewhere_mut(o).copy_from_slice(fresh.elsewhere(o));
            }
        }
        s.not_visited = fresh.not_visited;
        s.left = TableSet::default();
        s.looked = fresh.looked;
        s.scanned = TableSet::default();
        s.stale = true;
    }

    /// Book the effects of a place on the believed state.
    fn placed(&self, state: &mut State, o: ObjId, tb: TableId) {
        let spot = self.layout.table(tb).local(0.0, 0.0, 0.0);
        state.holding = None;
        self.place_belief(state, o, spot, false);
        if self.learns() {
            belief::certain(state, o);
            // Put there by the robot: no side it shows itself to is known.
            state.obj_mut(o).seen_from = 0;
        }
        let b = state.obj_mut(o);
        b.inside = None;
        if tb == self.layout.target {
            // The object and whatever is inside it.
            for x in state.object_ids() {
                if x != o && state.obj(x).inside != Some(o) {
                    continue;
                }
                state.obj_mut(x).delivered = true;
                if let Some(origin) = state.obj(x).origin {
                    state.collected[origin.0 as usize].insert(x);
                }
            }
        }
    }
}

/// A perception's outcome labelled by whether it found anything (beyond,
/// for a read, its own object: that is its success), so that under label
/// keys a look that found a tool does not share a node with one that did
/// not: [`Label::OK`] or [`Label::FAILED`] when it found nothing, else
/// [`FOUND`] or [`FOUND_FAILED`]. Which objects it found stays out of the
/// label: a tree that branches on every found set learns too little below
/// each (EVALUATION.md, "Outcome keys and depth").
fn found_label(sampled: Sampled, found: bool) -> Sampled {
    match (found, sampled.ok) {
        (false, _) => sampled,
        (true, true) => sampled.labelled(FOUND),
        (true, false) => sampled.labelled(FOUND_FAILED),
    }
}

/// A command's time (or the speed): the estimate, or with a spread (σ of
/// the log) a log-normal draw whose median it is. Without a spread nothing
/// is drawn, so the rollouts' chance stays as it was.
fn time(median: f64, spread: Option<f64>, rng: &mut Rng) -> f64 {
    match spread {
        Some(s) if s > 0.0 => median * rng.normal(0.0, s).exp(),
        _ => median,
    }
}

/// A perception that found something and succeeded.
const FOUND: Label = Label(2);
/// A read that failed on its own object but found others in its view.
const FOUND_FAILED: Label = Label(3);

impl Domain for Mobipick {
    type State = State;
    type Task = Task;
    type Command = Command;
    type Params = Params;
    type Observation = Observation;

    fn methods(&self) -> &[Method<Self>] {
        &self.methods
    }

    fn task_class(&self, task: &Task) -> Option<u16> {
        // The variant: every method here refines whole variants.
        Some(task.variant())
    }

    fn model(&self, command: &Command, s: &mut State, rng: &mut Rng) -> Sampled {
        let e = &self.estimates;
        if s.estop && command.uses_arm() {
            return Sampled::failure(1.0);
        }
        match *command {
            Command::Move(_, _, to) => {
                let goal = self.place_pose(to);
                let t = self.drive_time(s.base, goal, rng);
                if rng.chance(e.nav_success) {
                    s.base = goal;
                    s.at = Some(to);
                    for b in &mut s.objects {
                        b.fine = false;
                    }
                    Sampled::success(t)
                } else {
                    s.at = None;
                    Sampled::failure(t * 0.5)
                }
            }
            Command::SetArmJoints(_, pan, lift) => {
                s.pan = pan;
                s.lift = lift;
                s.arm = ArmPose::Observe;
                Sampled::success(time(e.arm_time, e.arm_time_spread, rng))
            }
            Command::MoveArmToPose(_, pose) => {
                s.arm = pose;
                Sampled::success(time(e.arm_time, e.arm_time_spread, rng))
            }
            Command::PerceiveTable(_, tb, pan, lift) if self.learns() => {
                let found = self.sample_look(s, tb, (pan, lift), None, rng);
                found_label(
                    Sampled::success(time(e.perceive_time, e.perceive_time_spread, rng)),
                    found,
                )
            }
            // The paper's model cannot know what the scan will find: it finds nothing new.
            Command::PerceiveTable(..) => {
                Sampled::success(time(e.perceive_time, e.perceive_time_spread, rng))
            }
            Command::ReadCurrentPose(_, o, pan, lift) if self.learns() => {
                let pd = self.read_detect(s, o, pan, lift);
                let here = s.obj(o).on.map_or(0.0, |tb| belief::chance_on(s, o, tb));
                let ok = here * pd > 0.0 && rng.chance(f64::from(here * pd));
                if ok {
                    s.obj_mut(o).fine = true;
                    belief::certain(s, o);
                } else if let Some(tb) = s.obj(o).on {
                    belief::missed(s, o, tb, pd, true);
                }
                // The view also shows the others on the table in front, as
                // the robot's `ReadEnded` report does.
                let seen = match s.at.and_then(Place::beside) {
                    Some(tb) => self.sample_look(s, tb, (pan, lift), Some(o), rng),
                    None => false,
                };
                let t = time(e.read_time, e.read_time_spread, rng);
                let read = if ok { Sampled::success(t) } else { Sampled::failure(t) };
                found_label(read, seen)
            }
            Command::ReadCurrentPose(_, o, pan, lift) => {
                let t = time(e.read_time, e.read_time_spread, rng);
                if self.within_reach(s, o) && self.sees(s, o, pan, lift) {
                    s.obj_mut(o).fine = true;
                    Sampled::success(t)
                } else {
                    Sampled::failure(t)
                }
            }
            Command::Grasp(_, o, from) => {
                let b = *s.obj(o);
                let reachable = match from {
                    Surface::Table(tb) => {
                        b.on == Some(tb) && s.at.and_then(Place::beside) == Some(tb)
                    }
                    Surface::Box(bx) => b.inside == Some(bx),
                };
                if s.holding.is_some() || !reachable {
                    return Sampled::failure(2.0);
                }
                let mut p = self.layout.objects[o.0 as usize].success;
                if s.contents(o).next().is_some() {
                    p *= e.loaded_box_grasp;
                }
                // From a box the gripper needs no pose estimate (the world's
                // grasp error is the table's only).
                if !b.fine && matches!(from, Surface::Table(_)) {
                    p *= 0.5;
                }
                let t = time(e.grasp_time, e.grasp_time_spread, rng);
                if rng.chance(p) {
                    s.holding = Some(o);
                    s.obj_mut(o).on = None;
                    s.obj_mut(o).inside = None;
                    if self.learns() {
                        belief::certain(s, o);
                    }
                    Sampled::success(t)
                } else {
                    Sampled::failure(t)
                }
            }
            Command::Place(_, o, tb) => {
                if s.holding != Some(o) || s.at.and_then(Place::beside) != Some(tb) {
                    return Sampled::failure(2.0);
                }
                let t = time(e.place_time, e.place_time_spread, rng);
                if rng.chance(e.place_success) {
                    self.placed(s, o, tb);
                    Sampled::success(t)
                } else {
                    Sampled::failure(t)
                }
            }
            Command::StoreObject(_, tb, o, bx) => {
                let box_here = s.obj(bx).on == Some(tb) && s.at.and_then(Place::beside) == Some(tb);
                if s.holding != Some(o) || !box_here {
                    return Sampled::failure(2.0);
                }
                // A box looked for in vain (failed stores into it: see
                // `insert_or_doubt`) may not be there: the store finds it
                // with the belief's chance. Only then: a box a glimpse
                // missed is still filled as before (measured: doubting it
                // then sent the tools of 3.2 turned singly).
                let doubted = self.learns() && s.obj(bx).missed;
                let there = f64::from(belief::chance_on(s, bx, tb));
                let p = if doubted { e.place_success * there } else { e.place_success };
                let t = time(e.store_time, e.store_time_spread, rng);
                if rng.chance(p) {
                    s.holding = None;
                    let b = s.obj_mut(o);
                    b.inside = Some(bx);
                    b.on = None;
                    if self.learns() {
                        // It was just put in: the box is where it is believed.
                        belief::certain(s, bx);
                    }
                    Sampled::success(t)
                } else {
                    Sampled::failure(t)
                }
            }
            Command::Wait(_, secs) => {
                if s.estop && rng.chance(e.resume_per_wait) {
                    s.estop = false;
                    return Sampled::success(f64::from(secs)).labelled(Label(2));
                }
                Sampled::success(f64::from(secs))
            }
        }
    }

    fn reward(&self, command: &Command, ok: bool, after: &State) -> f64 {
        match *command {
            Command::Place(_, o, tb) if ok && tb == self.layout.target => {
                let contents: f64 =
                    after.contents(o).map(|x| self.layout.objects[x.0 as usize].reward).sum();
                self.layout.objects[o.0 as usize].reward + contents
            }
            _ => 0.0,
        }
    }

    fn observe(&self, s: &mut State, obs: &Observation) {
        match *obs {
            Observation::Base(pose, at) => {
                if pose.distance(&s.base) > 1e-9 {
                    for b in &mut s.objects {
                        b.fine = false;
                    }
                }
                s.base = pose;
                s.at = at;
            }
            Observation::Object(o, pose, fine) => {
                if s.is_object(o) {
                    self.place_belief(s, o, pose, fine);
                }
            }
            // The paper's belief learns nothing from a miss or a glimpse.
            Observation::NotDetected(..)
            | Observation::TablePerceived(..)
            | Observation::ReadEnded(..)
            | Observation::Glimpsed(..)
                if !self.learns() => {}
            Observation::Glimpsed(o, pose) => {
                if !s.is_object(o) || s.holding == Some(o) || s.obj(o).inside.is_some() {
                    return;
                }
                self.glimpsed(s, o, pose);
            }
            Observation::NotDetected(o, pan, lift) => {
                if let Some(tb) = s.is_object(o).then(|| s.obj(o).on).flatten() {
                    let pd = self.read_detect(s, o, pan, lift);
                    belief::missed(s, o, tb, pd, true);
                }
            }
            Observation::TablePerceived(tb, pan, lift, found) => {
                if s.is_table(tb) {
                    self.not_seen(s, tb, (pan, lift), found);
                }
            }
            Observation::ReadEnded(o, tb, pan, lift, glimpsed) => {
                // The read's own object learnt from its `NotDetected`.
                if s.is_table(tb) && s.is_object(o) {
                    let mut found = glimpsed;
                    found.insert(o);
                    self.not_seen(s, tb, (pan, lift), found);
                }
            }
            Observation::Inside(o, bx) => {
                if s.is_object(o) && s.is_object(bx) {
                    let b = s.obj_mut(o);
                    b.inside = Some(bx);
                    b.on = None;
                    if self.learns() {
                        belief::certain(s, bx);
                    }
                }
            }
            Observation::Placed(o, tb) => {
                if s.is_object(o) && s.is_table(tb) {
                    self.placed(s, o, tb);
                }
            }
            Observation::Holding(h) => {
                if h.is_some_and(|o| !s.is_object(o)) {
                    return;
                }
                s.holding = h;
                if let Some(o) = h {
                    s.obj_mut(o).on = None;
                    s.obj_mut(o).inside = None;
                    if self.learns() {
                        belief::certain(s, o);
                    }
                }
            }
            Observation::Arm(pan, lift, pose) => {
                s.pan = pan;
                s.lift = lift;
                s.arm = pose;
            }
            Observation::EStop(on) => s.estop = on,
            Observation::Restarted => self.forget(s),
        }
    }

    fn holds_root(&self, root: &Task, state: &State) -> bool {
        // A restarted robot's collection waits for the exploration that
        // replaces what its belief forgot (the restart's event root).
        state.stale && !matches!(root, Task::Explore(_))
    }

    fn heuristic(&self, _root: &Task, _task: &Task, s: &State) -> f64 {
        // An optimistic share of what is still known and not yet delivered:
        // half of each reward, weighted by the expert's success estimate.
        // The learning belief weighs each by the chance it is still there.
        let learns = self.learns();
        s.object_ids()
            .filter(|&o| !s.obj(o).delivered && (learns || s.obj(o).pose.is_some()))
            .map(|o| {
                let spec = &self.layout.objects[o.0 as usize];
                let p = if learns { f64::from(belief::chance_somewhere(s, o)) } else { 1.0 };
                0.5 * spec.reward * spec.success * p
            })
            .sum()
    }

    fn features(&self) -> Option<&dyn opmodel::Features<Self>> {
        Some(self)
    }

    fn check_state(&self, state: &State) -> Result<(), Invalid> {
        crate::check::state(self, state)
    }

    fn check_task(&self, task: &Task) -> Result<(), Invalid> {
        crate::check::task(self, task)
    }

    fn check_command(&self, command: &Command) -> Result<(), Invalid> {
        crate::check::command(self, command)
    }

    fn check_params(&self, task: &Task, method: MethodId, params: &Params) -> Result<(), Invalid> {
        crate::check::params(self, task, method, params)
    }

    fn check_observation(&self, observation: &Observation) -> Result<(), Invalid> {
        crate::check::observation(self, observation)
    }

    fn timeout(&self, command: &Command) -> Seconds {
        match command {
            Command::Move(..) => Seconds(240.0),
            Command::Wait(_, s) => Seconds(f64::from(*s) + 30.0),
            _ => Seconds(90.0),
        }
    }
}

impl Task {
    /// The task's variant (the e-stop events tenth and eleventh, where they
    /// were declared first): the planner's task class and the features'
    /// one-hot column.
    pub fn variant(&self) -> u16 {
        match self {
            Task::CollectAllObjs(_) => 0,
            Task::Explore(_) => 1,
            Task::CollectObjsFromTable(_) => 2,
            Task::CollectObj(..) => 3,
            Task::Perceive(..) => 4,
            Task::Drive(..) => 5,
            Task::GetObject(..) => 6,
            Task::PutObject(..) => 7,
            Task::MoveObject(..) => 8,
            Task::InsertObject(..) => 9,
            Task::EStopEngaged(_) => 10,
            Task::EStopReleased(_) => 11,
            Task::AtTable(..) => 12,
            Task::DeliverBox(..) => 13,
            Task::Holding(..) => 14,
        }
    }
}
