//! The fetch domain's features for learning, in fixed lengths whatever
//! the number of robots, objects and locations: counts and shares over
//! them, and a block for the robot and the place the task is about
//! (docs/learning-data.md). A candidate is its method (the methods have
//! no parameters).

use crate::domain::Fetch;
use crate::types::{Loc, Pos, Robot, State, Task};
use opmodel::features::{flag, names, one_hot};
use opmodel::{Domain, FeatureSchema, Features, Instance};

/// Raised whenever a column is added, removed or changes meaning.
pub const FEATURE_VERSION: u32 = 1;

const TASKS: [&str; 6] =
    ["fetch", "search", "recharge", "move_to", "emergency", "non_emergency_move"];
const CONTEXT: [&str; 14] = [
    "n_robots",
    "n_objects",
    "n_locations",
    "viewed_share",
    "objects_unknown",
    "objects_placed",
    "objects_carried",
    "robots_in_emergency",
    "robot_charge",
    "robot_loaded",
    "robot_emergency",
    "has_target",
    "target_reachable",
    "target_dist",
];

fn task_index(t: &Task) -> usize {
    usize::from(t.variant())
}

fn task_robot(t: &Task) -> Robot {
    match *t {
        Task::Fetch { r, .. }
        | Task::Search { r, .. }
        | Task::Recharge { r, .. }
        | Task::MoveTo { r, .. }
        | Task::Emergency { r, .. }
        | Task::NonEmergencyMove { r, .. } => r,
    }
}

impl Fetch {
    /// Where the task takes its robot, if it is known.
    fn target(&self, t: &Task, s: &State) -> Option<Loc> {
        let at = |p: Pos| match p {
            Pos::At(l) => Some(l),
            Pos::Unknown | Pos::With(_) => None,
        };
        match *t {
            Task::Fetch { o, .. } | Task::Search { o, .. } => {
                s.pos.get(o.0 as usize).copied().and_then(at)
            }
            Task::Recharge { c, .. } => s.pos.get(c.0 as usize).copied().and_then(at),
            Task::MoveTo { l, .. } | Task::Emergency { l, .. } => Some(l),
            Task::NonEmergencyMove { l2, .. } => Some(l2),
        }
    }
}

impl Features<Fetch> for Fetch {
    fn schema(&self) -> FeatureSchema {
        let mut context = Vec::new();
        names("task_", &TASKS, &mut context);
        names("", &CONTEXT, &mut context);
        let mut candidate = Vec::new();
        let methods: Vec<&str> = self.methods().iter().map(|m| m.name()).collect();
        names("method_", &methods, &mut candidate);
        FeatureSchema { domain: "fetch".into(), version: FEATURE_VERSION, context, candidate }
    }

    fn context(&self, _root: &Task, task: &Task, s: &State, out: &mut Vec<f32>) {
        one_hot(task_index(task), TASKS.len(), out);
        let objects: Vec<Pos> =
            self.problem.objects.iter().filter_map(|o| s.pos.get(o.0 as usize).copied()).collect();
        let count = |f: fn(&Pos) -> bool| objects.iter().filter(|p| f(p)).count() as f32;
        let viewed = s.viewed.iter().filter(|&&v| v).count() as f32;
        let share = if s.viewed.is_empty() { 0.0 } else { viewed / s.viewed.len() as f32 };
        out.extend([
            s.robots.len() as f32,
            objects.len() as f32,
            self.problem.map.locations.len() as f32,
            share,
            count(|p| matches!(p, Pos::Unknown)),
            count(|p| matches!(p, Pos::At(_))),
            count(|p| matches!(p, Pos::With(_))),
            s.robots.iter().filter(|r| r.emergency).count() as f32,
        ]);
        let robot = s.robots.get(task_robot(task).0 as usize);
        out.extend([
            robot.map_or(0.0, |r| r.charge as f32 / 4.0),
            flag(robot.is_some_and(|r| r.load.is_some())),
            flag(robot.is_some_and(|r| r.emergency)),
        ]);
        let target = self.target(task, s);
        let dist = match (robot, target) {
            (Some(r), Some(l)) => self.problem.map.distance(r.loc, l),
            _ => None,
        };
        out.extend([flag(target.is_some()), flag(dist.is_some()), dist.map_or(0.0, |d| d as f32)]);
    }

    fn candidate(&self, _task: &Task, c: &Instance<Fetch>, _s: &State, out: &mut Vec<f32>) {
        one_hot(c.method.0 as usize, self.methods().len(), out);
    }
}
