//! The domain's vocabulary: ids, the state, tasks, commands, parameters and
//! observations.

use serde::{Deserialize, Serialize};

/// A location of the factory floor, by the reference's number.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Loc(pub u32);
/// A robot, by its index in the problem's `[[robot]]` list.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct RobotId(pub u16);
/// A machine (it wraps an order's objects into a package), by index.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct MachineId(pub u16);
/// A pallet, by index.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct PalletId(pub u16);
/// An object of the warehouse, by index.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct ObjId(pub u16);
/// An object class (`type0`, ...), by index.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct ClassId(pub u16);
/// One attempt at an order (the reference's `orderName`): it reserves a
/// machine and names the package the machine wraps.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct OrderId(pub u32);

/// One try of a command through its redoer (the reference's `redoId`):
/// the world says by it whether that try must be done again. Commands in a
/// [`Task::Redo`] carry 0; the redoer numbers each try afresh.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct RedoId(pub u32);

/// Something a robot can carry: an object, or the package of an order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Item {
    /// An object.
    Object(ObjId),
    /// The package a machine wrapped for an order.
    Package(OrderId),
}

/// Where an item is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Place {
    /// On the floor (or a pallet, or the dock) at a location.
    At(Loc),
    /// Carried by a robot.
    OnRobot(RobotId),
    /// Loaded into a machine.
    InMachine(MachineId),
}

/// A robot's state variables.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Robot {
    /// Where it is.
    pub at: Loc,
    /// What it carries (the reference's `load`, `NIL` for none).
    pub load: Option<Item>,
    /// Acquired by a task (the reference's `busy`).
    pub busy: bool,
}

/// A machine's state variables.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Machine {
    /// The order it is loaded for (the reference's `busy[m]`, `False` for none).
    pub busy: Option<OrderId>,
    /// Packages wrapped so far, failed tries included (`numUses`): a wrap
    /// jams with probability 1 - exp(-uses / 100).
    pub uses: u32,
}

/// An object's state variables.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Object {
    /// Where it is.
    pub at: Place,
    /// Not reserved by an order yet (the reference's `OBJECTS[o]`); bodies
    /// write it, the world never reports it.
    pub available: bool,
}

/// A package a machine wrapped.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Package {
    /// The order it is the package of.
    pub order: OrderId,
    /// Where it is.
    pub at: Place,
    /// The sum of its objects' weights.
    pub weight: f64,
}

/// The state variables (the belief; the simulated world's truth has the
/// same shape).
#[derive(Debug, PartialEq, Serialize, Deserialize)]
pub struct State {
    /// Indexed by [`RobotId`].
    pub robots: Vec<Robot>,
    /// Indexed by [`MachineId`].
    pub machines: Vec<Machine>,
    /// Indexed by [`ObjId`].
    pub objects: Vec<Object>,
    /// Packages wrapped so far, in the order they were made.
    pub packages: Vec<Package>,
    /// The next order id (the reference's `var1['redoId']` counter).
    pub next_order: u32,
    /// The next redo id.
    pub next_redo: u32,
    /// Tries that failed internally and must be done again, until their
    /// redoer reads them (the reference's `shouldRedo`, popped when read).
    pub redo: Vec<RedoId>,
}

// Field-wise clone_from: the planner resets a rollout's state with it.
opmodel::clone_reusing!(State { robots, machines, objects, packages, next_order, next_redo, redo });

impl State {
    /// Robot `r` (ids come from a validated problem).
    pub fn robot(&self, r: RobotId) -> &Robot {
        &self.robots[r.0 as usize]
    }
    /// Robot `r`, to change.
    pub fn robot_mut(&mut self, r: RobotId) -> &mut Robot {
        &mut self.robots[r.0 as usize]
    }
    /// Machine `m`.
    pub fn machine(&self, m: MachineId) -> &Machine {
        &self.machines[m.0 as usize]
    }
    /// Machine `m`, to change.
    pub fn machine_mut(&mut self, m: MachineId) -> &mut Machine {
        &mut self.machines[m.0 as usize]
    }
    /// Object `o`.
    pub fn object(&self, o: ObjId) -> &Object {
        &self.objects[o.0 as usize]
    }
    /// The package of order `order`, if it was wrapped.
    pub fn package(&self, order: OrderId) -> Option<&Package> {
        self.packages.iter().find(|p| p.order == order)
    }
    /// Where `item` is (`None`: a package not wrapped yet).
    pub fn place(&self, item: Item) -> Option<Place> {
        match item {
            Item::Object(o) => Some(self.object(o).at),
            Item::Package(id) => self.package(id).map(|p| p.at),
        }
    }
    /// Put `item` at `place` (a package not wrapped yet is left alone).
    pub fn set_place(&mut self, item: Item, place: Place) {
        match item {
            Item::Object(o) => self.objects[o.0 as usize].at = place,
            Item::Package(id) => {
                if let Some(p) = self.packages.iter_mut().find(|p| p.order == id) {
                    p.at = place;
                }
            }
        }
    }
    /// The location `place` is at: a carried item is where its robot is, a
    /// loaded one where its machine is (the heuristic's reading).
    pub fn location_of(&self, place: Place, machine_at: &[Loc]) -> Loc {
        match place {
            Place::At(l) => l,
            Place::OnRobot(r) => self.robot(r).at,
            Place::InMachine(m) => machine_at[m.0 as usize],
        }
    }
}

/// Tasks (the reference's `orderStart`, `order`, `pickupAndLoad`,
/// `unloadAndDeliver`, `moveToPallet`, `redoer`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Task {
    /// Fulfil an order: one object of each class, wrapped and shipped (the root).
    OrderStart {
        /// The classes ordered, in order.
        order: Vec<ClassId>,
    },
    /// Fulfil an order with objects of `focus` (the object lists that fit
    /// it, as they were when the order started, in the reference's order
    /// before its shuffles).
    Order {
        /// The classes ordered.
        order: Vec<ClassId>,
        /// Lists of available objects, one per ordered class, that fit.
        focus: Vec<Vec<ObjId>>,
    },
    /// Bring `object` to `machine` and load it, for `order`.
    PickupAndLoad {
        /// The order attempt.
        order: OrderId,
        /// The object.
        object: ObjId,
        /// The machine.
        machine: MachineId,
    },
    /// Take the package of `package` from `machine` to the shipping dock.
    UnloadAndDeliver {
        /// The machine.
        machine: MachineId,
        /// The order whose package it is.
        package: OrderId,
    },
    /// Bring `object` to `pallet`.
    MoveToPallet {
        /// The object.
        object: ObjId,
        /// The pallet.
        pallet: PalletId,
    },
    /// Run the command up to three times while it fails internally (the reference's
    /// `redoer`).
    Redo(Command),
}

/// Commands (the reference's, with its argument lists).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Command {
    /// Fail at once (the reference's `fail`).
    Fail,
    /// Wrap `objects`, loaded into `machine` for `order`, into a package.
    Wrap {
        /// The try (see [`RedoId`]).
        id: RedoId,
        /// The order.
        order: OrderId,
        /// The machine.
        machine: MachineId,
        /// The objects.
        objects: Vec<ObjId>,
    },
    /// Pick `item` up.
    Pickup {
        /// The try (see [`RedoId`]).
        id: RedoId,
        /// The robot.
        robot: RobotId,
        /// The item.
        item: Item,
    },
    /// Reserve `robot` for a task.
    AcquireRobot {
        /// The robot.
        robot: RobotId,
    },
    /// Load the carried `item` into `machine` for `order`.
    LoadMachine {
        /// The try (see [`RedoId`]).
        id: RedoId,
        /// The order.
        order: OrderId,
        /// The robot.
        robot: RobotId,
        /// The machine.
        machine: MachineId,
        /// The item.
        item: Item,
    },
    /// Drive `robot` from `from` to `to`, `dist` long.
    MoveRobot {
        /// The try (see [`RedoId`]).
        id: RedoId,
        /// The robot.
        robot: RobotId,
        /// Where it should be.
        from: Loc,
        /// Where to.
        to: Loc,
        /// The ground distance (shortest path).
        dist: f64,
    },
    /// Release `robot`.
    FreeRobot {
        /// The robot.
        robot: RobotId,
    },
    /// Put the carried `item` down where the robot is.
    Putdown {
        /// The try (see [`RedoId`]).
        id: RedoId,
        /// The robot.
        robot: RobotId,
        /// The item.
        item: Item,
    },
    /// Wait a while (for a robot or machine to become free).
    Wait,
}

/// Method arguments a task does not bind.
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Params {
    /// No arguments.
    #[default]
    None,
    /// `order_direct` (the reference's `Order_Method1`): a machine and the objects.
    Direct {
        /// The machine.
        machine: MachineId,
        /// One object per ordered class.
        objects: Vec<ObjId>,
    },
    /// `order_via_pallet` (`Order_Method2`): a machine, the objects, a pallet.
    ViaPallet {
        /// The machine.
        machine: MachineId,
        /// One object per ordered class.
        objects: Vec<ObjId>,
        /// The pallet the objects are gathered on first.
        pallet: PalletId,
    },
    /// The robot that does the work.
    Robot(RobotId),
}

/// What the world reports after a command: the state of what it touched.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Observation {
    /// A robot's state.
    Robot(RobotId, Robot),
    /// A machine's state.
    Machine(MachineId, Machine),
    /// Where an object is.
    Object(ObjId, Place),
    /// A package (new, or moved).
    Package(Package),
    /// This try failed internally: do it again.
    Redo(RedoId),
}

impl Command {
    /// The same command as try `id` (commands without tries are unchanged).
    pub fn with_id(&self, id: RedoId) -> Command {
        let mut c = self.clone();
        match &mut c {
            Command::Wrap { id: i, .. }
            | Command::Pickup { id: i, .. }
            | Command::LoadMachine { id: i, .. }
            | Command::MoveRobot { id: i, .. }
            | Command::Putdown { id: i, .. } => *i = id,
            Command::Fail
            | Command::AcquireRobot { .. }
            | Command::FreeRobot { .. }
            | Command::Wait => {}
        }
        c
    }

    /// Its try, if it can fail internally.
    pub fn redo_id(&self) -> Option<RedoId> {
        match self {
            Command::Wrap { id, .. }
            | Command::Pickup { id, .. }
            | Command::LoadMachine { id, .. }
            | Command::MoveRobot { id, .. }
            | Command::Putdown { id, .. } => Some(*id),
            Command::Fail
            | Command::AcquireRobot { .. }
            | Command::FreeRobot { .. }
            | Command::Wait => None,
        }
    }
}
