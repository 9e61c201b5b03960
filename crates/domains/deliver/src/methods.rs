//! The refinement methods, in the reference's order, and their bodies.
//!
//! | task               | method             | params                                  |
//! |--------------------|--------------------|-----------------------------------------|
//! | `OrderStart`       | `order_start`      |                                         |
//! | `Order`            | `order_direct`     | machine x object list (shuffled)        |
//! | `Order`            | `order_via_pallet` | machine x object list (shuffled) x pallet |
//! | `PickupAndLoad`    | `pickup_and_load`  | robot                                   |
//! | `UnloadAndDeliver` | `unload_and_deliver` | robot                                 |
//! | `MoveToPallet`     | `move_to_pallet`   | robot                                   |
//! | `Redo`             | `redoer`           |                                         |
//!
//! None has a precondition: as in the reference, the bodies check and fail
//! with the `fail` command. The reference fixes the candidates of an order
//! when it starts; so does `Task::Order`, which carries the object lists
//! that fit in the state the order started in.

use std::sync::Arc;

use opmodel::{Context, Fail, Method, Outcome};

use crate::commands::wants_redo;
use crate::mt::PyRandom;
use crate::problem::Problem;
use crate::types::{
    ClassId, Command, Item, MachineId, ObjId, OrderId, PalletId, Params, Place, RedoId, RobotId,
    State, Task,
};
use crate::Deliver;

/// Tries of a command that keeps asking for a redo (the reference's `Redoer`).
const REDO_TRIES: usize = 3;
/// Waits for a busy robot or machine before giving up (the reference's 5).
const WAITS: usize = 5;

/// The methods for `problem`.
pub(crate) fn methods(problem: &Arc<Problem>) -> Vec<Method<Deliver>> {
    let (p1, p2) = (problem.clone(), problem.clone());
    let robots = problem.robots.len() as u16;
    let each_robot = move |_: &Task, _: &State, out: &mut Vec<Params>| {
        out.extend((0..robots).map(|r| Params::Robot(RobotId(r))));
    };
    vec![
        Method::new("order_start", |t| matches!(t, Task::OrderStart { .. }), order_start),
        Method::new("order_direct", is_order, order_direct).params(move |t, _, out| {
            let Task::Order { focus, .. } = t else { return };
            let machines = p1.machines.len() as u16;
            let lists = shuffled(focus, machines as usize, 0);
            for (m, list) in lists.into_iter().enumerate() {
                out.extend(
                    list.into_iter()
                        .map(|objects| Params::Direct { machine: MachineId(m as u16), objects }),
                );
            }
        }),
        Method::new("order_via_pallet", is_order, order_via_pallet).params(move |t, _, out| {
            let Task::Order { focus, .. } = t else { return };
            let machines = p2.machines.len();
            let pallets = p2.pallets.len() as u16;
            let lists = shuffled(focus, machines, machines);
            for (m, list) in lists.into_iter().enumerate() {
                for objects in list {
                    out.extend((0..pallets).map(|p| Params::ViaPallet {
                        machine: MachineId(m as u16),
                        objects: objects.clone(),
                        pallet: PalletId(p),
                    }));
                }
            }
        }),
        Method::new(
            "pickup_and_load",
            |t| matches!(t, Task::PickupAndLoad { .. }),
            pickup_and_load,
        )
        .params(each_robot),
        Method::new(
            "unload_and_deliver",
            |t| matches!(t, Task::UnloadAndDeliver { .. }),
            unload_and_deliver,
        )
        .params(each_robot),
        Method::new("move_to_pallet", |t| matches!(t, Task::MoveToPallet { .. }), move_to_pallet)
            .params(each_robot),
        Method::new("redoer", |t| matches!(t, Task::Redo(_)), redoer),
    ]
}

/// Run the reference's `fail` command: the body fails with it.
fn fail(cx: &mut dyn Context<Deliver>) -> Outcome {
    cx.command(Command::Fail)?;
    // `fail` never succeeds (commands.rs); should a world say otherwise,
    // the body fails all the same.
    Err(Fail::because("the fail command succeeded"))
}

fn is_order(t: &Task) -> bool {
    matches!(t, Task::Order { .. })
}

/// The object lists of an order's instances, one per machine, as the
/// reference enumerates them: its parameter expression calls the list
/// maker once per machine, and each call shuffles with Python's `random`,
/// which the reference reseeds with 100 at the end of every enumeration
/// (so every enumeration starts from `random.seed(100)`: `order_direct`'s
/// lists are the first `machines` shuffles after it, `order_via_pallet`'s
/// the next ones, `skip` = machines).
pub fn shuffled(focus: &[Vec<ObjId>], machines: usize, skip: usize) -> Vec<Vec<Vec<ObjId>>> {
    SHUFFLES.with_borrow_mut(|cache| {
        let perms = cache.first(focus.len(), skip + machines);
        perms[skip..skip + machines]
            .iter()
            .map(|perm| perm.iter().map(|&i| focus[i].clone()).collect())
            .collect()
    })
}

thread_local! {
    /// The shuffles made so far after `random.seed(100)`, per list length.
    /// A shuffle's draws depend only on the list's length, so every
    /// enumeration of lists of one length repeats the same permutations;
    /// seeding CPython's generator anew for each cost more than the rest
    /// of a deliver rollout (55 % of its CPU).
    static SHUFFLES: std::cell::RefCell<Shuffles> = std::cell::RefCell::default();
}

/// Per list length: the generator after the shuffles made so far, and the
/// permutations they made (position i of the k-th shuffle holds the index
/// of the item it took).
#[derive(Default)]
struct Shuffles(Vec<(usize, PyRandom, Vec<Vec<usize>>)>);

impl Shuffles {
    /// The first `count` permutations of lists of `len` items after
    /// `random.seed(100)`.
    fn first(&mut self, len: usize, count: usize) -> &[Vec<usize>] {
        let at = match self.0.iter().position(|(l, _, _)| *l == len) {
            Some(at) => at,
            None => {
                self.0.push((len, PyRandom::seeded(100), Vec::new()));
                self.0.len() - 1
            }
        };
        let (_, rng, perms) = &mut self.0[at];
        while perms.len() < count {
            let mut perm: Vec<usize> = (0..len).collect();
            rng.shuffle(&mut perm);
            perms.push(perm);
        }
        &perms[..count]
    }
}

/// The object lists that fit `order` in `s` (the reference's
/// `MakeFocusedObjList` before its shuffle): the combinations of available
/// objects, in object order, of the order's length, whose i-th object is
/// of the i-th ordered class.
pub fn focus(p: &Problem, order: &[ClassId], s: &State) -> Vec<Vec<ObjId>> {
    let available: Vec<ObjId> =
        (0..s.objects.len()).filter(|&o| s.objects[o].available).map(|o| ObjId(o as u16)).collect();
    let k = order.len();
    let mut out = Vec::new();
    if k > available.len() {
        return out;
    }
    // itertools.combinations: index tuples in lexicographic order.
    let mut idx: Vec<usize> = (0..k).collect();
    loop {
        let combo: Vec<ObjId> = idx.iter().map(|&i| available[i]).collect();
        if combo.iter().zip(order).all(|(o, c)| p.classes[c.0 as usize].objects.contains(o)) {
            out.push(combo);
        }
        let n = available.len();
        let Some(i) = (0..k).rev().find(|&i| idx[i] != i + n - k) else { break };
        idx[i] += 1;
        for j in i + 1..k {
            idx[j] = idx[j - 1] + 1;
        }
    }
    out
}

fn order_start(cx: &mut dyn Context<Deliver>, t: &Task, _: &Params) -> Outcome {
    let Task::OrderStart { order } = t else { return Err(Fail::because("not an order")) };
    let focus = focus(cx.domain().problem(), order, cx.state());
    cx.task(Task::Order { order: order.clone(), focus })
}

/// The checks and reservations both order methods start with.
fn reserve(
    cx: &mut dyn Context<Deliver>,
    order: &[ClassId],
    objects: &[ObjId],
) -> Result<(), Fail> {
    if order.len() != objects.len() {
        return fail(cx);
    }
    for (o, c) in objects.iter().zip(order) {
        let fits = cx.domain().problem().classes[c.0 as usize].objects.contains(o);
        if !fits || !cx.state().object(*o).available {
            return fail(cx);
        }
        cx.state_mut().objects[o.0 as usize].available = false;
    }
    Ok(())
}

fn new_order(cx: &mut dyn Context<Deliver>) -> OrderId {
    let id = OrderId(cx.state().next_order);
    cx.state_mut().next_order += 1;
    id
}

/// Load the objects into the machine, wrap them, ship the package.
fn load_wrap_ship(
    cx: &mut dyn Context<Deliver>,
    id: OrderId,
    machine: MachineId,
    objects: &[ObjId],
) -> Outcome {
    for o in objects {
        cx.task(Task::PickupAndLoad { order: id, object: *o, machine })?;
    }
    cx.task(Task::Redo(Command::Wrap {
        id: RedoId(0),
        order: id,
        machine,
        objects: objects.to_vec(),
    }))?;
    cx.task(Task::UnloadAndDeliver { machine, package: id })
}

fn order_direct(cx: &mut dyn Context<Deliver>, t: &Task, p: &Params) -> Outcome {
    let (Task::Order { order, .. }, Params::Direct { machine, objects }) = (t, p) else {
        return Err(Fail::because("order_direct: wrong task or params"));
    };
    reserve(cx, order, objects)?;
    let id = new_order(cx);
    load_wrap_ship(cx, id, *machine, objects)
}

fn order_via_pallet(cx: &mut dyn Context<Deliver>, t: &Task, p: &Params) -> Outcome {
    let (Task::Order { order, .. }, Params::ViaPallet { machine, objects, pallet }) = (t, p) else {
        return Err(Fail::because("order_via_pallet: wrong task or params"));
    };
    reserve(cx, order, objects)?;
    for o in objects {
        cx.task(Task::MoveToPallet { object: *o, pallet: *pallet })?;
    }
    let id = new_order(cx);
    load_wrap_ship(cx, id, *machine, objects)
}

/// Wait (at most five times) while `busy` holds, then fail if it still does.
fn wait_while(cx: &mut dyn Context<Deliver>, busy: impl Fn(&State) -> bool) -> Outcome {
    let mut i = 0;
    while busy(cx.state()) && i < WAITS {
        cx.command(Command::Wait)?;
        i += 1;
    }
    if busy(cx.state()) {
        return fail(cx);
    }
    Ok(())
}

fn redo(cx: &mut dyn Context<Deliver>, c: Command) -> Outcome {
    cx.task(Task::Redo(c))
}

/// Where a location-bound item is, or the body's failure (the reference
/// stops with a `KeyError` when it asks the distance to a robot or machine).
fn floor(cx: &dyn Context<Deliver>, item: Item) -> Result<crate::Loc, Fail> {
    match cx.state().place(item) {
        Some(Place::At(l)) => Ok(l),
        _ => Err(Fail::because("the item is not on the floor: no distance to it")),
    }
}

/// Drive robot `r` to `to` (through its redoer).
fn drive(cx: &mut dyn Context<Deliver>, r: RobotId, to: crate::Loc) -> Outcome {
    let from = cx.state().robot(r).at;
    let Some(dist) = cx.domain().problem().map.distance(from, to) else {
        return Err(Fail::because("no ground path"));
    };
    redo(cx, Command::MoveRobot { id: RedoId(0), robot: r, from, to, dist })
}

fn robot_of(p: &Params) -> Result<RobotId, Fail> {
    match p {
        Params::Robot(r) => Ok(*r),
        _ => Err(Fail::because("expected a robot")),
    }
}

fn pickup_and_load(cx: &mut dyn Context<Deliver>, t: &Task, p: &Params) -> Outcome {
    let Task::PickupAndLoad { order, object, machine } = *t else {
        return Err(Fail::because("not a pickup_and_load"));
    };
    let r = robot_of(p)?;
    wait_while(cx, |s| s.robot(r).busy)?;
    redo(cx, Command::AcquireRobot { robot: r })?;
    let item = Item::Object(object);
    if let Place::OnRobot(holder) = cx.state().object(object).at {
        redo(cx, Command::Putdown { id: RedoId(0), robot: holder, item })?;
    }
    let at = floor(cx, item)?;
    drive(cx, r, at)?;
    redo(cx, Command::Pickup { id: RedoId(0), robot: r, item })?;
    let m_at = cx.domain().problem().machines[machine.0 as usize].at;
    drive(cx, r, m_at)?;
    wait_while(cx, |s| s.machine(machine).busy.is_some_and(|b| b != order))?;
    redo(cx, Command::LoadMachine { id: RedoId(0), order, robot: r, machine, item })?;
    redo(cx, Command::FreeRobot { robot: r })
}

fn unload_and_deliver(cx: &mut dyn Context<Deliver>, t: &Task, p: &Params) -> Outcome {
    let Task::UnloadAndDeliver { machine, package } = *t else {
        return Err(Fail::because("not an unload_and_deliver"));
    };
    let r = robot_of(p)?;
    wait_while(cx, |s| s.robot(r).busy)?;
    redo(cx, Command::AcquireRobot { robot: r })?;
    let m_at = cx.domain().problem().machines[machine.0 as usize].at;
    drive(cx, r, m_at)?;
    let item = Item::Package(package);
    redo(cx, Command::Pickup { id: RedoId(0), robot: r, item })?;
    let doc = cx.domain().problem().shipping_doc;
    drive(cx, r, doc)?;
    redo(cx, Command::Putdown { id: RedoId(0), robot: r, item })?;
    redo(cx, Command::FreeRobot { robot: r })
}

fn move_to_pallet(cx: &mut dyn Context<Deliver>, t: &Task, p: &Params) -> Outcome {
    let Task::MoveToPallet { object, pallet } = *t else {
        return Err(Fail::because("not a move_to_pallet"));
    };
    let r = robot_of(p)?;
    wait_while(cx, |s| s.robot(r).busy)?;
    redo(cx, Command::AcquireRobot { robot: r })?;
    let item = Item::Object(object);
    let at = floor(cx, item)?;
    drive(cx, r, at)?;
    redo(cx, Command::Pickup { id: RedoId(0), robot: r, item })?;
    let Some(p_at) = cx.domain().problem().pallets[pallet.0 as usize].at else {
        return Err(Fail::because("the pallet has no location"));
    };
    drive(cx, r, p_at)?;
    redo(cx, Command::Putdown { id: RedoId(0), robot: r, item })?;
    redo(cx, Command::FreeRobot { robot: r })
}

fn redoer(cx: &mut dyn Context<Deliver>, t: &Task, _: &Params) -> Outcome {
    let Task::Redo(c) = t else { return Err(Fail::because("not a redo")) };
    for _ in 0..REDO_TRIES {
        let id = RedoId(cx.state().next_redo);
        cx.state_mut().next_redo += 1;
        let c = c.with_id(id);
        cx.command(c.clone())?;
        let again = wants_redo(&c, cx.state());
        // The reference pops the flag as it reads it.
        cx.state_mut().redo.retain(|r| *r != id);
        if !again {
            return Ok(());
        }
    }
    fail(cx)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `shuffled` as the reference computes it: a fresh `random.seed(100)`
    /// and `skip + machines` shuffles of the lists themselves.
    fn reseeded(focus: &[Vec<ObjId>], machines: usize, skip: usize) -> Vec<Vec<Vec<ObjId>>> {
        let mut rng = PyRandom::seeded(100);
        let mut out = Vec::new();
        for k in 0..skip + machines {
            let mut list = focus.to_vec();
            rng.shuffle(&mut list);
            if k >= skip {
                out.push(list);
            }
        }
        out
    }

    #[test]
    fn cached_shuffles_are_the_reseeded_ones_whatever_the_order_of_calls() {
        let lists = |n: u16| (0..n).map(|o| vec![ObjId(o), ObjId(o + 1)]).collect::<Vec<_>>();
        // Lengths interleaved, counts growing and shrinking, as enumerations
        // of different orders would ask.
        for (n, machines, skip) in [
            (5, 2, 0),
            (3, 4, 4),
            (5, 3, 3),
            (1, 2, 0),
            (24, 4, 0),
            (5, 1, 0),
            (24, 4, 4),
            (0, 2, 2),
        ] {
            let f = lists(n);
            assert_eq!(
                shuffled(&f, machines, skip),
                reseeded(&f, machines, skip),
                "{n} {machines} {skip}"
            );
        }
    }
}
