//! The explore domain's features for learning, in fixed lengths whatever
//! the number of robots, things and locations: counts over them, and a
//! block for the task's robot and the place the task takes it
//! (docs/learning-data.md). A candidate is its method (the methods have no
//! parameters).

use crate::domain::Explore;
use crate::ids::{Activity, Loc, Robot, Where};
use crate::methods::Task;
use crate::state::{State, DATA_CAPACITY, FULL_CHARGE};
use opmodel::features::{flag, names, one_hot};
use opmodel::{Domain, FeatureSchema, Features, Instance};

/// Raised whenever a column is added, removed or changes meaning.
pub const FEATURE_VERSION: u32 = 1;

const TASKS: [&str; 9] = [
    "do_activities",
    "explore",
    "get_equipment",
    "move_to",
    "fly_to",
    "recharge",
    "deposit_data",
    "handle_emergency",
    "alien_spotted",
];
const CONTEXT: [&str; 15] = [
    "n_robots",
    "n_things",
    "n_locations",
    "robots_loaded",
    "data_held",
    "task_activities",
    "robot_has",
    "robot_is_uav",
    "robot_charge",
    "robot_data",
    "robot_loaded",
    "robot_load_fits",
    "has_target",
    "target_reachable",
    "target_dist",
];

fn task_index(t: &Task) -> usize {
    usize::from(t.variant())
}

fn task_robot(t: &Task) -> Option<Robot> {
    match t {
        Task::DoActivities { robot, .. }
        | Task::Explore { robot, .. }
        | Task::GetEquipment { robot, .. }
        | Task::MoveTo { robot, .. }
        | Task::FlyTo { robot, .. }
        | Task::Recharge { robot }
        | Task::DepositData { robot }
        | Task::HandleEmergency { robot, .. } => Some(*robot),
        Task::AlienSpotted { .. } => None,
    }
}

fn task_activity(t: &Task) -> Option<Activity> {
    match t {
        Task::Explore { activity, .. } | Task::GetEquipment { activity, .. } => Some(*activity),
        _ => None,
    }
}

impl Explore {
    /// Where the task takes its robot, if anywhere known.
    fn target(&self, t: &Task, s: &State) -> Option<Loc> {
        let t_ = self.terrain();
        let place = |th: crate::ids::Thing| match s.things.get(th.0 as usize) {
            Some(Where::At(l)) => Some(*l),
            Some(Where::With(r)) => s.robots.get(r.0 as usize).map(|b| b.at),
            None => None,
        };
        match t {
            Task::Explore { at, .. } | Task::HandleEmergency { at, .. } => Some(*at),
            Task::MoveTo { to, .. } | Task::FlyTo { to, .. } => Some(*to),
            Task::DepositData { .. } => t_.base,
            Task::Recharge { .. } => t_.charger.and_then(place),
            Task::GetEquipment { activity, .. } => {
                t_.equipment.get(activity.index()).copied().flatten().and_then(place)
            }
            Task::DoActivities { .. } | Task::AlienSpotted { .. } => None,
        }
    }
}

impl Features<Explore> for Explore {
    fn schema(&self) -> FeatureSchema {
        let mut context = Vec::new();
        names("task_", &TASKS, &mut context);
        let activities: Vec<&str> = Activity::ALL.iter().map(|a| a.name()).collect();
        names("activity_", &activities, &mut context);
        names("", &CONTEXT, &mut context);
        let mut candidate = Vec::new();
        let methods: Vec<&str> = self.methods().iter().map(|m| m.name()).collect();
        names("method_", &methods, &mut candidate);
        FeatureSchema { domain: "explore".into(), version: FEATURE_VERSION, context, candidate }
    }

    fn context(&self, _root: &Task, task: &Task, s: &State, out: &mut Vec<f32>) {
        one_hot(task_index(task), TASKS.len(), out);
        let activity = task_activity(task);
        one_hot(activity.map_or(usize::MAX, Activity::index), Activity::ALL.len(), out);
        let activities = match task {
            Task::DoActivities { activities, .. } => activities.len(),
            _ => 0,
        };
        out.extend([
            s.robots.len() as f32,
            s.things.len() as f32,
            self.terrain().locations.len() as f32,
            s.robots.iter().filter(|b| b.load.is_some()).count() as f32,
            s.robots.iter().map(|b| b.data as f32).sum::<f32>(),
            activities as f32,
        ]);
        let robot = task_robot(task).and_then(|r| s.robots.get(r.0 as usize).map(|b| (r, b)));
        let fits = robot.and_then(|(_, b)| b.load).is_some_and(|th| {
            let kind = self.terrain().equipment_type.get(th.0 as usize).copied().flatten();
            activity.is_some() && kind == activity
        });
        out.extend([
            flag(robot.is_some()),
            flag(robot.is_some_and(|(r, _)| self.terrain().is_uav(r))),
            robot.map_or(0.0, |(_, b)| (b.charge / FULL_CHARGE) as f32),
            robot.map_or(0.0, |(_, b)| b.data as f32 / DATA_CAPACITY as f32),
            flag(robot.is_some_and(|(_, b)| b.load.is_some())),
            flag(fits),
        ]);
        let target = self.target(task, s);
        let dist = match (robot, target) {
            (Some((_, b)), Some(l)) => self.terrain().distance(b.at, l),
            _ => None,
        };
        out.extend([flag(target.is_some()), flag(dist.is_some()), dist.map_or(0.0, |d| d as f32)]);
    }

    fn candidate(&self, _task: &Task, c: &Instance<Explore>, _s: &State, out: &mut Vec<f32>) {
        one_hot(c.method.0 as usize, self.methods().len(), out);
    }
}
