//! The deliver domain's features for learning, in fixed lengths whatever
//! the number of robots, machines, pallets and objects: counts over them,
//! the order the task is about, and blocks for the machine and object it
//! names (docs/learning-data.md). A candidate is its method and what its
//! parameters name: the machine, the objects and the pallet of an order's
//! instance, or the robot that does the work.

use crate::types::{Item, MachineId, ObjId, Params, Place, RobotId, State, Task};
use crate::Deliver;
use opmodel::features::{flag, names, one_hot};
use opmodel::{Domain, FeatureSchema, Features, Instance};

/// Raised whenever a column is added, removed or changes meaning.
pub const FEATURE_VERSION: u32 = 1;

const TASKS: [&str; 6] =
    ["order_start", "order", "pickup_and_load", "unload_and_deliver", "move_to_pallet", "redo"];
const COUNTS: [&str; 11] = [
    "n_robots",
    "n_machines",
    "n_pallets",
    "n_objects",
    "robots_busy",
    "robots_loaded",
    "machines_busy",
    "objects_available",
    "packages",
    "packages_on_robot",
    "redo_pending",
];
const ORDER: [&str; 3] = ["classes", "focus_objects", "value"];
const MACHINE: [&str; 4] = ["has", "busy", "uses", "dock_dist"];
const OBJECT: [&str; 5] = ["has", "available", "on_robot", "in_machine", "machine_dist"];
const PARAMS: [&str; 4] = ["none", "direct", "via_pallet", "robot"];
const OBJECTS: [&str; 2] = ["count", "machine_dist"];
const PALLET: [&str; 2] = ["has", "machine_dist"];
const ROBOT: [&str; 5] = ["has", "busy", "loaded", "dist", "capacity"];

fn task_machine(t: &Task) -> Option<MachineId> {
    match *t {
        Task::PickupAndLoad { machine, .. } | Task::UnloadAndDeliver { machine, .. } => {
            Some(machine)
        }
        _ => None,
    }
}

fn task_object(t: &Task) -> Option<ObjId> {
    match *t {
        Task::PickupAndLoad { object, .. } | Task::MoveToPallet { object, .. } => Some(object),
        _ => None,
    }
}

impl Deliver {
    /// Ground distance between two places, 0 when either is unknown or
    /// the second cannot be reached.
    fn dist(&self, a: Option<crate::Loc>, b: Option<crate::Loc>) -> f32 {
        a.zip(b).and_then(|(a, b)| self.problem.map.distance(a, b)).map_or(0.0, |d| d as f32)
    }

    fn machine_loc(&self, m: MachineId) -> Option<crate::Loc> {
        self.machine_at.get(m.0 as usize).copied()
    }

    fn object_loc(&self, o: ObjId, s: &State) -> Option<crate::Loc> {
        let at = s.objects.get(o.0 as usize)?.at;
        Some(s.location_of(at, &self.machine_at))
    }

    fn machine_block(&self, m: Option<MachineId>, s: &State, out: &mut Vec<f32>) {
        match m.and_then(|m| Some((m, s.machines.get(m.0 as usize)?))) {
            Some((id, machine)) => out.extend([
                1.0,
                flag(machine.busy.is_some()),
                machine.uses as f32,
                self.dist(self.machine_loc(id), Some(self.problem.shipping_doc)),
            ]),
            None => out.extend([0.0; MACHINE.len()]),
        }
    }

    /// Where the task's robot must go first: the object to pick up, or the
    /// machine to unload.
    fn task_item_loc(&self, t: &Task, s: &State) -> Option<crate::Loc> {
        match *t {
            Task::PickupAndLoad { object, .. } | Task::MoveToPallet { object, .. } => {
                self.object_loc(object, s)
            }
            Task::UnloadAndDeliver { machine, .. } => self.machine_loc(machine),
            _ => None,
        }
    }
}

impl Features<Deliver> for Deliver {
    fn schema(&self) -> FeatureSchema {
        let mut context = Vec::new();
        names("task_", &TASKS, &mut context);
        names("", &COUNTS, &mut context);
        names("order_", &ORDER, &mut context);
        names("machine_", &MACHINE, &mut context);
        names("object_", &OBJECT, &mut context);
        let mut candidate = Vec::new();
        let methods: Vec<&str> = self.methods().iter().map(|m| m.name()).collect();
        names("method_", &methods, &mut candidate);
        names("params_", &PARAMS, &mut candidate);
        names("machine_", &MACHINE, &mut candidate);
        names("objects_", &OBJECTS, &mut candidate);
        names("pallet_", &PALLET, &mut candidate);
        names("robot_", &ROBOT, &mut candidate);
        FeatureSchema { domain: "deliver".into(), version: FEATURE_VERSION, context, candidate }
    }

    fn context(&self, _root: &Task, task: &Task, s: &State, out: &mut Vec<f32>) {
        // The task's variant (every variant has its class, in TASKS' order).
        one_hot(self.task_class(task).map_or(TASKS.len(), usize::from), TASKS.len(), out);
        let p = &self.problem;
        let on_robot = s.packages.iter().filter(|k| matches!(k.at, Place::OnRobot(_))).count();
        out.extend(
            [
                p.robots.len(),
                p.machines.len(),
                p.pallets.len(),
                p.objects.len(),
                s.robots.iter().filter(|r| r.busy).count(),
                s.robots.iter().filter(|r| r.load.is_some()).count(),
                s.machines.iter().filter(|m| m.busy.is_some()).count(),
                s.objects.iter().filter(|o| o.available).count(),
                s.packages.len(),
                on_robot,
                s.redo.len(),
            ]
            .map(|n| n as f32),
        );
        let (classes, focus) = match task {
            Task::OrderStart { order } => (Some(order), 0),
            Task::Order { order, focus } => (Some(order), focus.iter().map(Vec::len).sum()),
            _ => (None, 0),
        };
        out.extend([
            classes.map_or(0.0, |c| c.len() as f32),
            focus as f32,
            classes.map_or(0.0, |c| (self.order_heuristic(c, s) / 100.0) as f32),
        ]);
        let machine = task_machine(task);
        self.machine_block(machine, s, out);
        match task_object(task).and_then(|o| Some((o, s.objects.get(o.0 as usize)?))) {
            Some((o, object)) => out.extend([
                1.0,
                flag(object.available),
                flag(matches!(object.at, Place::OnRobot(_))),
                flag(matches!(object.at, Place::InMachine(_))),
                self.dist(self.object_loc(o, s), machine.and_then(|m| self.machine_loc(m))),
            ]),
            None => out.extend([0.0; OBJECT.len()]),
        }
    }

    fn candidate(&self, task: &Task, c: &Instance<Deliver>, s: &State, out: &mut Vec<f32>) {
        one_hot(c.method.0 as usize, self.methods().len(), out);
        let (kind, machine, objects, pallet, robot) = match &c.params {
            Params::None => (0, None, None, None, None),
            Params::Direct { machine, objects } => (1, Some(*machine), Some(objects), None, None),
            Params::ViaPallet { machine, objects, pallet } => {
                (2, Some(*machine), Some(objects), Some(*pallet), None)
            }
            Params::Robot(r) => (3, None, None, None, Some(*r)),
        };
        one_hot(kind, PARAMS.len(), out);
        self.machine_block(machine, s, out);
        let at_machine = machine.and_then(|m| self.machine_loc(m));
        match objects {
            Some(list) => out.extend([
                list.len() as f32,
                list.iter().map(|&o| self.dist(self.object_loc(o, s), at_machine)).sum(),
            ]),
            None => out.extend([0.0; OBJECTS.len()]),
        }
        match pallet.and_then(|p| self.problem.pallets.get(p.0 as usize)) {
            Some(spec) => out.extend([1.0, self.dist(spec.at, at_machine)]),
            None => out.extend([0.0; PALLET.len()]),
        }
        self.robot_block(robot, task, s, out);
    }
}

impl Deliver {
    fn robot_block(&self, r: Option<RobotId>, task: &Task, s: &State, out: &mut Vec<f32>) {
        let found = r.and_then(|r| {
            Some((s.robots.get(r.0 as usize)?, self.problem.robots.get(r.0 as usize)?))
        });
        match found {
            Some((robot, spec)) => out.extend([
                1.0,
                flag(robot.busy),
                flag(matches!(robot.load, Some(Item::Object(_) | Item::Package(_)))),
                self.dist(Some(robot.at), self.task_item_loc(task, s)),
                spec.capacity as f32,
            ]),
            None => out.extend([0.0; ROBOT.len()]),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::Problem;
    use opmodel::features::encode;

    fn problem(name: &str) -> Problem {
        let path = format!(
            "{}/../../../problems/reference/deliver/auto/{name}.toml",
            env!("CARGO_MANIFEST_DIR")
        );
        let text = std::fs::read_to_string(&path).expect("a shipped deliver problem");
        Problem::parse(&text, &path).expect("the shipped problem parses")
    }

    #[test]
    fn problems_of_several_sizes_encode_to_the_declared_lengths() {
        for name in ["problem11", "problem60", "problem111"] {
            let d = Deliver::new(problem(name));
            let schema = d.schema();
            let s = d.problem().start.clone();
            let robot = RobotId(0);
            let tasks = [
                d.roots()[0].1.clone(),
                Task::PickupAndLoad {
                    order: crate::OrderId(0),
                    object: ObjId(0),
                    machine: MachineId(0),
                },
                Task::MoveToPallet { object: ObjId(0), pallet: crate::PalletId(0) },
            ];
            for task in &tasks {
                let mut c = opmodel::instances(&d, task, &s);
                c.push(opmodel::MethodInstance {
                    method: opmodel::MethodId(0),
                    params: Params::Robot(robot),
                });
                let e = encode(&d, &schema, task, task, &c, &s)
                    .unwrap_or_else(|e| panic!("{name}: {e}"));
                assert_eq!(e.context.len(), schema.context.len());
            }
        }
    }

    #[test]
    fn the_state_and_the_parameters_show_in_the_features() {
        let d = Deliver::new(problem("problem100"));
        let s = d.problem().start.clone();
        let task = Task::PickupAndLoad {
            order: crate::OrderId(0),
            object: ObjId(0),
            machine: MachineId(0),
        };
        let ctx = |s: &State| {
            let mut v = Vec::new();
            d.context(&task, &task, s, &mut v);
            v
        };
        assert_eq!(ctx(&s), ctx(&s), "deterministic");
        let mut busy = s.clone();
        busy.robots[0].busy = true;
        assert_ne!(ctx(&s), ctx(&busy));
        let cand = |r: u16| {
            let mut v = Vec::new();
            let c = opmodel::MethodInstance {
                method: opmodel::MethodId(3),
                params: Params::Robot(RobotId(r)),
            };
            d.candidate(&task, &c, &busy, &mut v);
            v
        };
        assert_ne!(cand(0), cand(1), "each robot's block is its own");
    }
}
