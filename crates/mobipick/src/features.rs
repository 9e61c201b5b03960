//! Mobipick's features for learning: a decision context and a candidate
//! in fixed lengths whatever the lab's size.
//!
//! A lab of any number of tables and tools is pooled: counts, sums and
//! extremes over the tools (how many are left, located, boxed; the reward
//! left and its expected share) and over the tables (unvisited, scanned,
//! left; the nearest and mean distance to an unvisited one). The one
//! table and the one object a task or a candidate names get a block of
//! their own (the same columns for either), zero with `has_*` = 0 when it
//! names none. Distances are metres, angles degrees / 90, rewards as the
//! scenario gives them; nothing else is scaled (docs/learning-data.md).

use crate::belief::{chance_on, chance_somewhere};
use crate::domain::{Mobipick, Params, Task};
use crate::state::State;
use crate::types::{ArmPose, ObjId, ObjectClass, Place, TableId};
use opmodel::features::{flag, names, one_hot};
use opmodel::{Domain, FeatureSchema, Features, Instance};

/// Raised whenever a column is added, removed or changes meaning.
pub const FEATURE_VERSION: u32 = 1;

/// The tasks' names, in the order of their one-hot columns ([`Task::variant`]).
const TASKS: [&str; 15] = [
    "collect_all_objs",
    "explore",
    "collect_objs_from_table",
    "collect_obj",
    "perceive",
    "drive",
    "get_object",
    "put_object",
    "move_object",
    "insert_object",
    "estop_engaged",
    "estop_released",
    "at_table",
    "deliver_box",
    "holding",
];

/// The parameter kinds' names, in the order of their one-hot columns.
const PARAMS: [&str; 7] = ["none", "table", "obj", "box", "view", "at", "look"];

const ARM: [&str; 4] = ["transport", "scan", "place", "observe"];
const AT: [&str; 5] = ["unknown", "start", "base", "scan", "side"];

const ROBOT: [&str; 6] = ["holding_tool", "holding_box", "estop", "stale", "pan", "lift"];
const TOOLS: [&str; 8] = [
    "tools_delivered",
    "tools_left",
    "tools_located",
    "tools_boxed",
    "reward_left",
    "reward_expected",
    "reward_max_left",
    "chance_mean_left",
];
const TABLES: [&str; 7] = [
    "tables_unvisited",
    "tables_scanned",
    "tables_left",
    "tables_with_located_tools",
    "dist_unvisited_min",
    "dist_unvisited_mean",
    "dist_target",
];
const TABLE_BLOCK: [&str; 7] =
    ["has", "is_target", "unvisited", "left", "tools_located", "reward_expected", "dist"];
const OBJ_BLOCK: [&str; 8] =
    ["has", "is_box", "located", "fine", "delivered", "chance", "reward", "dist"];
const PLACE: [&str; 4] = ["view_pan", "view_lift", "place_side", "place_dist"];

fn task_index(t: &Task) -> usize {
    usize::from(t.variant())
}

/// The object a task is about, if one.
fn task_object(t: &Task) -> Option<ObjId> {
    match *t {
        Task::Perceive(_, o)
        | Task::GetObject(_, o, _)
        | Task::PutObject(_, o, _)
        | Task::MoveObject(_, o, _, _)
        | Task::InsertObject(_, _, o, _)
        | Task::DeliverBox(_, o, _)
        | Task::Holding(_, o) => Some(o),
        _ => None,
    }
}

/// The table a task is about, if one (a drive's goal's table too).
fn task_table(t: &Task) -> Option<TableId> {
    match *t {
        Task::PutObject(_, _, tb) | Task::InsertObject(_, tb, _, _) => Some(tb),
        Task::MoveObject(_, _, _, to) => Some(to),
        Task::Drive(_, p) => place_table(p),
        _ => t.table(),
    }
}

fn place_table(p: Place) -> Option<TableId> {
    match p {
        Place::Base(tb) | Place::Scan(tb) | Place::Side(tb, _) => Some(tb),
        Place::Start => None,
    }
}

fn params_index(p: &Params) -> usize {
    match p {
        Params::None => 0,
        Params::Table(_) => 1,
        Params::Obj(_) => 2,
        Params::Box(_) => 3,
        Params::View(..) => 4,
        Params::At(_) => 5,
        Params::Look(..) => 6,
    }
}

impl Mobipick {
    /// The expected reward of tool `o`: its reward, the expert's success
    /// estimate and the belief's chance that it is still to be found.
    fn expected(&self, s: &State, o: ObjId) -> f32 {
        let spec = &self.layout.objects[o.0 as usize];
        (spec.reward * spec.success) as f32 * chance_somewhere(s, o)
    }

    fn distance_to(&self, s: &State, p: Place) -> f32 {
        s.base.distance(&self.place_pose(p)) as f32
    }

    fn table_block(&self, s: &State, tb: Option<TableId>, out: &mut Vec<f32>) {
        let Some(tb) = tb.filter(|&tb| s.is_table(tb)) else {
            out.extend([0.0; TABLE_BLOCK.len()]);
            return;
        };
        let (mut located, mut expected) = (0.0f32, 0.0f32);
        for o in s.object_ids().filter(|&o| s.obj(o).class == ObjectClass::Tool) {
            let spec = &self.layout.objects[o.0 as usize];
            if s.obj(o).on == Some(tb) && s.obj(o).pose.is_some() && !s.obj(o).delivered {
                located += 1.0;
            }
            expected += (spec.reward * spec.success) as f32 * chance_on(s, o, tb);
        }
        out.extend([
            1.0,
            flag(tb == s.target),
            flag(s.is_unvisited(tb)),
            flag(s.left.has(tb)),
            located,
            expected,
            self.distance_to(s, Place::Base(tb)),
        ]);
    }

    fn object_block(&self, s: &State, o: Option<ObjId>, out: &mut Vec<f32>) {
        let Some(o) = o.filter(|&o| s.is_object(o)) else {
            out.extend([0.0; OBJ_BLOCK.len()]);
            return;
        };
        let b = s.obj(o);
        let dist = b.pose.map_or(0.0, |p| s.base.distance(&p) as f32);
        out.extend([
            1.0,
            flag(b.class == ObjectClass::Box),
            flag(b.pose.is_some()),
            flag(b.fine),
            flag(b.delivered),
            chance_somewhere(s, o),
            self.layout.objects[o.0 as usize].reward as f32,
            dist,
        ]);
    }

    fn robot_block(&self, s: &State, out: &mut Vec<f32>) {
        let held = s.holding.filter(|&o| s.is_object(o)).map(|o| s.obj(o).class);
        out.extend([
            flag(held == Some(ObjectClass::Tool)),
            flag(held == Some(ObjectClass::Box)),
            flag(s.estop),
            flag(s.stale),
            f32::from(s.pan) / 90.0,
            f32::from(s.lift) / 90.0,
        ]);
        let arm = match s.arm {
            ArmPose::Transport => 0,
            ArmPose::Scan => 1,
            ArmPose::Place => 2,
            ArmPose::Observe => 3,
        };
        one_hot(arm, ARM.len(), out);
        let at = match s.at {
            None => 0,
            Some(Place::Start) => 1,
            Some(Place::Base(_)) => 2,
            Some(Place::Scan(_)) => 3,
            Some(Place::Side(..)) => 4,
        };
        one_hot(at, AT.len(), out);
    }

    fn tools_block(&self, s: &State, out: &mut Vec<f32>) {
        let (mut delivered, mut left, mut located, mut boxed) = (0.0f32, 0.0, 0.0, 0.0);
        let (mut reward, mut expected, mut max, mut chance) = (0.0f32, 0.0, 0.0f32, 0.0);
        for o in s.object_ids().filter(|&o| s.obj(o).class == ObjectClass::Tool) {
            let b = s.obj(o);
            if b.delivered {
                delivered += 1.0;
                continue;
            }
            let r = self.layout.objects[o.0 as usize].reward as f32;
            left += 1.0;
            located += flag(b.pose.is_some());
            boxed += flag(b.inside.is_some());
            reward += r;
            max = max.max(r);
            expected += self.expected(s, o);
            chance += chance_somewhere(s, o);
        }
        let mean = if left > 0.0 { chance / left } else { 0.0 };
        out.extend([delivered, left, located, boxed, reward, expected, max, mean]);
    }

    fn tables_block(&self, s: &State, out: &mut Vec<f32>) {
        let (mut unvisited, mut scanned, mut left, mut with_tools) = (0.0f32, 0.0, 0.0, 0.0);
        let (mut min, mut sum) = (f32::INFINITY, 0.0f32);
        for tb in s.table_ids().filter(|&tb| tb != s.target) {
            scanned += flag(s.scanned.has(tb));
            left += flag(s.left.has(tb));
            let located = s.object_ids().any(|o| {
                let b = s.obj(o);
                b.class == ObjectClass::Tool && !b.delivered && b.on == Some(tb)
            });
            with_tools += flag(located);
            if s.is_unvisited(tb) {
                unvisited += 1.0;
                let d = self.distance_to(s, Place::Base(tb));
                min = min.min(d);
                sum += d;
            }
        }
        let (min, mean) = if unvisited > 0.0 { (min, sum / unvisited) } else { (0.0, 0.0) };
        let target = self.distance_to(s, Place::Base(s.target));
        out.extend([unvisited, scanned, left, with_tools, min, mean, target]);
    }
}

impl Features<Mobipick> for Mobipick {
    fn schema(&self) -> FeatureSchema {
        let mut context = Vec::new();
        names("root_", &TASKS, &mut context);
        names("task_", &TASKS, &mut context);
        names("", &["n_tables", "n_tools"], &mut context);
        names("", &ROBOT, &mut context);
        names("arm_", &ARM, &mut context);
        names("at_", &AT, &mut context);
        names("", &TOOLS, &mut context);
        names("", &TABLES, &mut context);
        names("task_table_", &TABLE_BLOCK, &mut context);
        names("task_obj_", &OBJ_BLOCK, &mut context);
        let mut candidate = Vec::new();
        let methods: Vec<&str> = self.methods().iter().map(|m| m.name()).collect();
        names("method_", &methods, &mut candidate);
        names("params_", &PARAMS, &mut candidate);
        names("table_", &TABLE_BLOCK, &mut candidate);
        names("obj_", &OBJ_BLOCK, &mut candidate);
        names("", &PLACE, &mut candidate);
        FeatureSchema { domain: "mobipick".into(), version: FEATURE_VERSION, context, candidate }
    }

    fn context(&self, root: &Task, task: &Task, s: &State, out: &mut Vec<f32>) {
        one_hot(task_index(root), TASKS.len(), out);
        one_hot(task_index(task), TASKS.len(), out);
        let tools = s.object_ids().filter(|&o| s.obj(o).class == ObjectClass::Tool).count();
        out.extend([s.n_tables() as f32, tools as f32]);
        self.robot_block(s, out);
        self.tools_block(s, out);
        self.tables_block(s, out);
        self.table_block(s, task_table(task), out);
        self.object_block(s, task_object(task), out);
    }

    fn candidate(&self, _task: &Task, c: &Instance<Mobipick>, s: &State, out: &mut Vec<f32>) {
        one_hot(c.method.0 as usize, self.methods().len(), out);
        one_hot(params_index(&c.params), PARAMS.len(), out);
        let (table, obj) = match c.params {
            Params::Table(tb) => (Some(tb), None),
            Params::Obj(o) | Params::Box(o) => (None, Some(o)),
            Params::At(p) | Params::Look(p, ..) => (place_table(p), None),
            Params::None | Params::View(..) => (None, None),
        };
        self.table_block(s, table, out);
        self.object_block(s, obj, out);
        let (pan, lift) = match c.params {
            Params::View(pan, lift) | Params::Look(_, pan, lift) => (pan, lift),
            _ => (0, 0),
        };
        let place = match c.params {
            Params::At(p) | Params::Look(p, ..) => Some(p),
            _ => None,
        };
        out.extend([
            f32::from(pan) / 90.0,
            f32::from(lift) / 90.0,
            place.map_or(0.0, |p| p.approach() as f32 / 3.0),
            place.map_or(0.0, |p| self.distance_to(s, p)),
        ]);
    }
}
