//! What each command does to a state: the reference's command functions,
//! one function that the planner's model and the simulated world both run
//! (the reference, too, runs the same functions when acting and planning),
//! each with its own source of chance.
//!
//! A command ends one of three ways, as in the reference: it fails (a
//! precondition does not hold: the robot is elsewhere, the item too heavy),
//! it succeeds, or it "succeeds" with an internal failure that its
//! `redoer` must run again (the reference's `shouldRedo`; our `redo` flag of
//! the robot or machine, labelled [`REDO`]).

use opmodel::Label;

use crate::problem::{Chance, Problem};
use crate::types::{Command, Item, Package, Place, State};

/// The outcome label of a command that must be done again.
pub const REDO: Label = Label(2);

/// The reference's `commandProb`: success and failure weights of `Sense`.
pub const P_MOVE: (f64, f64) = (0.97, 0.03);
/// `pickup`.
pub const P_PICKUP: (f64, f64) = (0.95, 0.05);
/// `putdown`.
pub const P_PUTDOWN: (f64, f64) = (0.95, 0.05);
/// `loadMachine`.
pub const P_LOAD: (f64, f64) = (0.99, 0.01);

/// How a command ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Step {
    /// It did not fail (a redo counts as not failing, as in the reference).
    pub ok: bool,
    /// It failed internally and should be done again.
    pub redo: bool,
    /// How long it took (simulated time: the `COUNTER` table's draw; 0 for
    /// what the reference never waits for: a refused command, `fail`,
    /// acquiring and freeing a robot, a move to where the robot is).
    pub seconds: f64,
    /// Whether the reference's table held a function for it and it did not
    /// fail: the reference then reseeds numpy with 5000 while booking its
    /// cost (`world.rs` reproduces this under the reference's rules).
    pub reseeds: bool,
}

impl Step {
    fn failed() -> Step {
        Step { ok: false, redo: false, seconds: 0.0, reseeds: false }
    }

    /// The label the planner's tree keys this outcome by.
    pub fn label(&self) -> Label {
        match (self.ok, self.redo) {
            (false, _) => Label::FAILED,
            (true, true) => REDO,
            (true, false) => Label::OK,
        }
    }
}

/// Run `command` on `s`, drawing durations and outcomes from `chance`.
pub fn step(p: &Problem, command: &Command, s: &mut State, chance: &mut impl Chance) -> Step {
    let t = &p.durations.counter;
    match command {
        Command::Fail => Step::failed(),
        Command::Wait => {
            Step { ok: true, redo: false, seconds: t.wait.sample(0.0, chance), reseeds: false }
        }
        Command::AcquireRobot { robot } => {
            let r = s.robot_mut(*robot);
            if r.busy || r.load.is_some() {
                return Step::failed();
            }
            r.busy = true;
            Step { ok: true, redo: false, seconds: 0.0, reseeds: false }
        }
        Command::FreeRobot { robot } => {
            let r = s.robot_mut(*robot);
            if r.load.is_some() {
                return Step::failed();
            }
            r.busy = false;
            Step { ok: true, redo: false, seconds: 0.0, reseeds: false }
        }
        Command::MoveRobot { robot, from, to, dist, .. } => {
            let reseeds = t.move_robot.is_function();
            if from == to {
                return Step { ok: true, redo: false, seconds: 0.0, reseeds };
            }
            if s.robot(*robot).at != *from {
                return Step::failed();
            }
            let seconds = t.move_robot.sample(*dist, chance);
            let ok = chance.sense(P_MOVE.0, P_MOVE.1);
            if ok {
                s.robot_mut(*robot).at = *to;
            }
            ask_redo(s, command, !ok);
            Step { ok: true, redo: !ok, seconds, reseeds }
        }
        Command::Pickup { robot, item, .. } => {
            let Some(at) = s.place(*item) else { return Step::failed() };
            let r = *s.robot(*robot);
            if r.load.is_some() || at != Place::At(r.at) {
                return Step::failed();
            }
            let seconds = t.pickup.sample(0.0, chance);
            if weight(p, s, *item) > p.robots[robot.0 as usize].capacity {
                // Too heavy: it takes the time, then fails.
                return Step { ok: false, redo: false, seconds, reseeds: false };
            }
            let ok = chance.sense(P_PICKUP.0, P_PICKUP.1);
            if ok {
                s.set_place(*item, Place::OnRobot(*robot));
                s.robot_mut(*robot).load = Some(*item);
            }
            ask_redo(s, command, !ok);
            Step { ok: true, redo: !ok, seconds, reseeds: t.pickup.is_function() }
        }
        Command::Putdown { robot, item, .. } => {
            if s.robot(*robot).load != Some(*item) {
                return Step::failed();
            }
            let seconds = t.putdown.sample(0.0, chance);
            let ok = chance.sense(P_PUTDOWN.0, P_PUTDOWN.1);
            if ok {
                let at = s.robot(*robot).at;
                s.set_place(*item, Place::At(at));
                s.robot_mut(*robot).load = None;
            }
            ask_redo(s, command, !ok);
            Step { ok: true, redo: !ok, seconds, reseeds: t.putdown.is_function() }
        }
        Command::LoadMachine { order, robot, machine, item, .. } => {
            if s.robot(*robot).at != p.machines[machine.0 as usize].at {
                return Step::failed();
            }
            if s.machine(*machine).busy.is_some_and(|b| b != *order) {
                return Step::failed();
            }
            let seconds = t.load_machine.sample(0.0, chance);
            let ok = chance.sense(P_LOAD.0, P_LOAD.1);
            if ok {
                // As the reference: the robot's load is cleared whatever it
                // carried, and the item is in the machine.
                s.robot_mut(*robot).load = None;
                s.set_place(*item, Place::InMachine(*machine));
                s.machine_mut(*machine).busy = Some(*order);
            }
            ask_redo(s, command, !ok);
            Step { ok: true, redo: !ok, seconds, reseeds: t.load_machine.is_function() }
        }
        Command::Wrap { order, machine, objects, .. } => {
            if objects.iter().any(|o| s.object(*o).at != Place::InMachine(*machine)) {
                return Step::failed();
            }
            if s.machine(*machine).busy != Some(*order) {
                return Step::failed();
            }
            let seconds = t.wrap.sample(0.0, chance);
            let m = s.machine_mut(*machine);
            m.uses += 1;
            // The reference's SenseWrap: p = 1 - exp(-uses / 100) of jamming.
            let p_jam = 1.0 - (-(1.0 / 100.0) * m.uses as f64).exp();
            let ok = chance.sense(1.0 - p_jam, p_jam);
            if ok {
                let weight = objects.iter().map(|o| p.objects[o.0 as usize].weight).sum();
                let at = Place::At(p.machines[machine.0 as usize].at);
                s.packages.retain(|k| k.order != *order);
                s.packages.push(Package { order: *order, at, weight });
                s.machine_mut(*machine).busy = None;
            }
            ask_redo(s, command, !ok);
            Step { ok: true, redo: !ok, seconds, reseeds: t.wrap.is_function() }
        }
    }
}

/// What `item` weighs (a package not wrapped yet weighs nothing; it cannot
/// be picked up anyway).
fn weight(p: &Problem, s: &State, item: Item) -> f64 {
    match item {
        Item::Object(o) => p.objects[o.0 as usize].weight,
        Item::Package(id) => s.package(id).map_or(0.0, |k| k.weight),
    }
}

/// Note that `command`'s try must be done again (if `redo`).
fn ask_redo(s: &mut State, command: &Command, redo: bool) {
    if let (true, Some(id)) = (redo, command.redo_id()) {
        s.redo.push(id);
    }
}

/// Whether try `command` asked to be done again, in `s`.
pub fn wants_redo(command: &Command, s: &State) -> bool {
    command.redo_id().is_some_and(|id| s.redo.contains(&id))
}
