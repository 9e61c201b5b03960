//! The nav domain's features for learning, in fixed lengths whatever the
//! number of robots, objects and doors: counts over them, and a block for
//! the task's robot and door (docs/learning-data.md). A candidate is its
//! method and, for a method that names a helper, that robot's block.

use crate::domain::Nav;
use crate::types::{DoorKind, DoorStatus, Load, Params, Robot, State, Status, Task};
use opmodel::features::{flag, names, one_hot};
use opmodel::{Domain, FeatureSchema, Features, Instance};

/// Raised whenever a column is added, removed or changes meaning.
pub const FEATURE_VERSION: u32 = 1;

const TASKS: [&str; 6] = ["fetch", "move_to", "doorway", "unlatch", "collision", "recover"];
const COUNTS: [&str; 9] = [
    "n_robots",
    "n_objects",
    "n_doors",
    "robots_busy",
    "robots_loaded",
    "doors_closed",
    "doors_opened",
    "doors_held",
    "doors_spring",
];
const ROBOT: [&str; 5] = ["has", "busy", "load_nil", "load_object", "load_door"];
const DOOR: [&str; 7] =
    ["has", "closed", "opened", "held", "kind_unknown", "kind_spring", "kind_ordinary"];

fn task_index(t: &Task) -> usize {
    usize::from(t.variant())
}

fn task_robot(t: &Task) -> Robot {
    match t {
        Task::Fetch { robot, .. }
        | Task::MoveTo { robot, .. }
        | Task::Doorway { robot, .. }
        | Task::Unlatch { robot, .. }
        | Task::Collision { robot }
        | Task::Recover { robot, .. } => *robot,
    }
}

fn robot_block(s: &State, r: Option<Robot>, out: &mut Vec<f32>) {
    let i = r.map(|r| r.0 as usize).filter(|&i| i < s.status.len() && i < s.load.len());
    let Some(i) = i else {
        out.extend([0.0; ROBOT.len()]);
        return;
    };
    let load = match s.load[i] {
        Load::Nil => 0,
        Load::Object(_) => 1,
        Load::Door => 2,
    };
    out.extend([1.0, flag(s.status[i] == Status::Busy)]);
    one_hot(load, 3, out);
}

impl Features<Nav> for Nav {
    fn schema(&self) -> FeatureSchema {
        let mut context = Vec::new();
        names("task_", &TASKS, &mut context);
        names("", &COUNTS, &mut context);
        context.push("task_helpers".into());
        names("robot_", &ROBOT, &mut context);
        names("door_", &DOOR, &mut context);
        let mut candidate = Vec::new();
        let methods: Vec<&str> = self.methods().iter().map(|m| m.name()).collect();
        names("method_", &methods, &mut candidate);
        names("helper_", &ROBOT, &mut candidate);
        candidate.push("helper_same_loc".into());
        FeatureSchema { domain: "nav".into(), version: FEATURE_VERSION, context, candidate }
    }

    fn context(&self, _root: &Task, task: &Task, s: &State, out: &mut Vec<f32>) {
        one_hot(task_index(task), TASKS.len(), out);
        let doors = |k: DoorStatus| s.door_status.iter().filter(|&&d| d == k).count() as f32;
        out.extend([
            s.status.len() as f32,
            s.pos.len() as f32,
            s.door_status.len() as f32,
            s.status.iter().filter(|&&x| x == Status::Busy).count() as f32,
            s.load.iter().filter(|&&l| l != Load::Nil).count() as f32,
            doors(DoorStatus::Closed),
            doors(DoorStatus::Opened),
            doors(DoorStatus::Held),
            s.door_type.iter().filter(|&&k| k == DoorKind::Spring).count() as f32,
        ]);
        let helpers = match task {
            Task::Doorway { helpers, .. } | Task::Recover { helpers, .. } => helpers.len(),
            _ => 0,
        };
        out.push(helpers as f32);
        robot_block(s, Some(task_robot(task)), out);
        let door = match task {
            Task::Doorway { door, .. } | Task::Unlatch { door, .. } => Some(door.0 as usize),
            _ => None,
        };
        let door = door.filter(|&d| d < s.door_status.len() && d < s.door_type.len());
        let Some(d) = door else {
            out.extend([0.0; DOOR.len()]);
            return;
        };
        let status = match s.door_status[d] {
            DoorStatus::Closed => 0,
            DoorStatus::Opened => 1,
            DoorStatus::Held => 2,
        };
        let kind = match s.door_type[d] {
            DoorKind::Unknown => 0,
            DoorKind::Spring => 1,
            DoorKind::Ordinary => 2,
        };
        out.push(1.0);
        one_hot(status, 3, out);
        one_hot(kind, 3, out);
    }

    fn candidate(&self, task: &Task, c: &Instance<Nav>, s: &State, out: &mut Vec<f32>) {
        one_hot(c.method.0 as usize, self.methods().len(), out);
        let helper = match c.params {
            Params::Helper(h) => Some(h),
            Params::None => None,
        };
        robot_block(s, helper, out);
        let loc = |r: Robot| s.loc.get(r.0 as usize).copied();
        let same = helper.is_some_and(|h| loc(h).is_some() && loc(h) == loc(task_robot(task)));
        out.push(flag(same));
    }
}
