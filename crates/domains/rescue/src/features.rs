//! The rescue domain's features for learning, in fixed lengths whatever
//! the number of robots, persons and locations: counts over them, and a
//! block for the task's robot and the place it is about
//! (docs/learning-data.md). Only what the robots believe is encoded: the
//! state also holds the real statuses (the reference's rollouts read
//! them), which a learned choice must not see. A candidate is its method
//! (rescue's methods take no parameters).

use crate::domain::Rescue;
use crate::types::{
    lookup, Altitude, Loc, LocStatus, Person, PersonStatus, Robot, RobotKind, RobotStatus, State,
    Task, Weather,
};
use opmodel::features::{flag, names, one_hot};
use opmodel::{Domain, FeatureSchema, Features, Instance};

/// Raised whenever a column is added, removed or changes meaning.
pub const FEATURE_VERSION: u32 = 1;

const TASKS: [&str; 7] =
    ["move_to", "rescue", "help_person", "get_supplies", "survey", "get_robot", "adjust_altitude"];
const COUNTS: [&str; 12] = [
    "n_robots",
    "n_wheeled",
    "n_persons",
    "persons_unknown",
    "persons_ok",
    "persons_injured",
    "persons_dead",
    "locs_debris",
    "locs_clear",
    "robots_free",
    "robots_busy",
    "has_new_robot",
];
const ROBOT: [&str; 9] =
    ["has", "wheeled", "free", "busy", "medicine", "low", "high", "sees_person", "at_base"];
const TARGET: [&str; 3] = ["has", "dist", "here"];
const PERSON: [&str; 5] = ["has", "unknown", "ok", "injured", "dead"];
const LOC: [&str; 3] = ["unknown", "debris", "clear"];
const WEATHER: [&str; 5] = ["none", "clear", "rainy", "foggy", "dust_storm"];

fn task_robot(t: &Task) -> Option<Robot> {
    match *t {
        Task::MoveTo { robot, .. }
        | Task::Rescue { robot, .. }
        | Task::HelpPerson { robot, .. }
        | Task::GetSupplies { robot }
        | Task::Survey { robot, .. }
        | Task::AdjustAltitude { robot } => Some(robot),
        Task::GetRobot => None,
    }
}

fn task_person(t: &Task) -> Option<Person> {
    match *t {
        Task::Rescue { person, .. } | Task::HelpPerson { person, .. } => Some(person),
        _ => None,
    }
}

/// The believed condition of a location, as the methods read it
/// (`'OK'` acts like clear).
fn loc_index(s: Option<LocStatus>) -> usize {
    match s {
        None | Some(LocStatus::Unknown) => 0,
        Some(LocStatus::HasDebri) => 1,
        Some(LocStatus::Clear) | Some(LocStatus::Ok) => 2,
    }
}

fn person_index(s: PersonStatus) -> usize {
    match s {
        PersonStatus::Unknown => 0,
        PersonStatus::Ok => 1,
        PersonStatus::Injured => 2,
        PersonStatus::Dead => 3,
    }
}

fn weather_index(w: Option<Weather>) -> usize {
    match w {
        None => 0,
        Some(Weather::Clear) => 1,
        Some(Weather::Rainy) => 2,
        Some(Weather::Foggy) => 3,
        Some(Weather::DustStorm) => 4,
    }
}

impl Rescue {
    /// Where the task takes its robot: the task's location, the person's,
    /// or the base for supplies.
    fn target(&self, t: &Task) -> Option<Loc> {
        match *t {
            Task::MoveTo { to, .. } => Some(to),
            Task::Survey { at, .. } => Some(at),
            Task::Rescue { person, .. } | Task::HelpPerson { person, .. } => {
                self.map().persons.get(person.0 as usize).and_then(|p| p.at)
            }
            Task::GetSupplies { .. } => Some(Loc::BASE),
            Task::GetRobot | Task::AdjustAltitude { .. } => None,
        }
    }

    fn robot_block(&self, r: Option<Robot>, s: &State, out: &mut Vec<f32>) {
        let i = r.map(|r| r.0 as usize);
        let info = i.and_then(|i| self.map().robots.get(i));
        let Some((i, info)) = i.zip(info) else {
            out.extend([0.0; ROBOT.len()]);
            return;
        };
        let status = s.robot_status.get(i).copied();
        let altitude = s.altitude.get(i).copied().flatten();
        let sees = s.image.get(i).copied().flatten().is_some_and(|im| im.person.is_some());
        out.extend([
            1.0,
            flag(info.kind == RobotKind::Wheeled),
            flag(status == Some(RobotStatus::Free)),
            flag(status == Some(RobotStatus::Busy)),
            s.medicine.get(i).map_or(0.0, |&m| m as f32),
            flag(altitude == Some(Altitude::Low)),
            flag(altitude == Some(Altitude::High)),
            flag(sees),
            flag(s.loc.get(i) == Some(&Loc::BASE)),
        ]);
    }
}

impl Features<Rescue> for Rescue {
    fn schema(&self) -> FeatureSchema {
        let mut context = Vec::new();
        names("task_", &TASKS, &mut context);
        names("", &COUNTS, &mut context);
        names("robot_", &ROBOT, &mut context);
        names("target_", &TARGET, &mut context);
        names("person_", &PERSON, &mut context);
        names("loc_", &LOC, &mut context);
        names("weather_", &WEATHER, &mut context);
        let mut candidate = Vec::new();
        let methods: Vec<&str> = self.methods().iter().map(|m| m.name()).collect();
        names("method_", &methods, &mut candidate);
        FeatureSchema { domain: "rescue".into(), version: FEATURE_VERSION, context, candidate }
    }

    fn context(&self, _root: &Task, task: &Task, s: &State, out: &mut Vec<f32>) {
        // The task's variant (every variant has its class, in TASKS' order).
        one_hot(self.task_class(task).map_or(TASKS.len(), usize::from), TASKS.len(), out);
        let map = self.map();
        let persons = |st: PersonStatus| s.person_status.iter().filter(|&&p| p == st).count();
        let locs = |i: usize| s.loc_status.iter().filter(|e| loc_index(Some(e.1)) == i).count();
        let robots = |st: RobotStatus| s.robot_status.iter().filter(|&&r| r == st).count();
        out.extend(
            [
                map.robots.len(),
                map.wheeled.len(),
                map.persons.len(),
                persons(PersonStatus::Unknown),
                persons(PersonStatus::Ok),
                persons(PersonStatus::Injured),
                persons(PersonStatus::Dead),
                locs(1),
                locs(2),
                robots(RobotStatus::Free),
                robots(RobotStatus::Busy),
                usize::from(s.new_robot.is_some()),
            ]
            .map(|n| n as f32),
        );
        let robot = task_robot(task);
        self.robot_block(robot, s, out);
        let target = self.target(task);
        let here = robot.and_then(|r| s.loc.get(r.0 as usize)).copied();
        let dist = here.zip(target).map(|(a, b)| a.euclidean(b));
        out.extend([
            flag(target.is_some()),
            dist.map_or(0.0, |d| d as f32),
            flag(dist.is_some_and(|d| d == 0.0)),
        ]);
        match task_person(task).and_then(|p| s.person_status.get(p.0 as usize)) {
            Some(&st) => {
                out.push(1.0);
                one_hot(person_index(st), PERSON.len() - 1, out);
            }
            None => out.extend([0.0; PERSON.len()]),
        }
        one_hot(loc_index(target.and_then(|l| lookup(&s.loc_status, l))), LOC.len(), out);
        one_hot(weather_index(target.and_then(|l| map.weather_at(l))), WEATHER.len(), out);
    }

    fn candidate(&self, _task: &Task, c: &Instance<Rescue>, _s: &State, out: &mut Vec<f32>) {
        one_hot(c.method.0 as usize, self.methods().len(), out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::Problem;
    use opmodel::features::encode;

    fn problem(name: &str) -> Problem {
        let path = format!(
            "{}/../../../problems/reference/rescue/training/{name}.toml",
            env!("CARGO_MANIFEST_DIR")
        );
        let text = std::fs::read_to_string(&path).expect("a shipped rescue training problem");
        Problem::parse(&text, &path).expect("the shipped problem parses")
    }

    fn first_training_problems(n: usize) -> Vec<Problem> {
        let dir =
            format!("{}/../../../problems/reference/rescue/training", env!("CARGO_MANIFEST_DIR"));
        let mut names: Vec<String> = std::fs::read_dir(&dir)
            .expect("the training folder is shipped")
            .filter_map(|e| e.ok()?.path().file_stem()?.to_str().map(str::to_owned))
            .collect();
        names.sort();
        names.iter().take(n).map(|n| problem(n)).collect()
    }

    #[test]
    fn every_problem_encodes_to_the_declared_lengths() {
        for p in first_training_problems(8) {
            let d = Rescue::new(p.map.clone());
            let schema = d.schema();
            for (_, task) in &p.tasks {
                let candidates: Vec<Instance<Rescue>> = d
                    .methods()
                    .iter()
                    .enumerate()
                    .map(|(i, _)| opmodel::MethodInstance {
                        method: opmodel::MethodId(i as u16),
                        params: Default::default(),
                    })
                    .collect();
                let e = encode(&d, &schema, task, task, &candidates, &p.initial)
                    .unwrap_or_else(|e| panic!("{}: {e}", p.name));
                assert_eq!(e.context.len(), schema.context.len());
                assert!(e.candidates.iter().all(|c| c.len() == schema.candidate.len()));
            }
        }
    }

    #[test]
    fn a_believed_change_changes_the_context_and_the_truth_does_not() {
        let p = first_training_problems(1).remove(0);
        let d = Rescue::new(p.map.clone());
        let task = Task::HelpPerson { robot: Robot(0), person: Person(0) };
        let encode_state = |s: &State| {
            let mut v = Vec::new();
            d.context(&task, &task, s, &mut v);
            v
        };
        let base = encode_state(&p.initial);
        assert_eq!(base, encode_state(&p.initial), "deterministic");
        let mut believed = p.initial.clone();
        believed.person_status[0] = PersonStatus::Injured;
        assert_ne!(base, encode_state(&believed));
        let mut truth = p.initial.clone();
        truth.person_real[0] = PersonStatus::Dead;
        assert_eq!(base, encode_state(&truth), "the real statuses are not encoded");
    }
}
