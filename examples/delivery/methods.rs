//! The delivery robot's refinement methods: [`Delivery::new`] builds them
//! (task, params, preconditions), and their bodies are plain Rust functions
//! over a [`Context`], the same code for acting and planning. Part 5 of the
//! walk-through in `domain.rs`.

use std::sync::Arc;

use opmodel::{Context, Fail, Method, Outcome};

use super::{
    usable, Command, Delivery, Door, DoorState, Map, Model, Package, Params, Parcel, Place, Room,
    Routes, State, Task, TRIES,
};

// ---------------------------------------------------------------------------
// 5. Refinement methods
// ---------------------------------------------------------------------------

impl Delivery {
    /// The domain for the building `map`, with the expert's estimates `model`.
    ///
    /// The methods, in the order their instances are enumerated (the order
    /// matters: it is what an actor without a planner would try first):
    ///
    /// | task          | method               | params        | pre                                              |
    /// |---------------|----------------------|---------------|--------------------------------------------------|
    /// | `Deliver(p)`  | `deliver`            |               | `p` not delivered yet                            |
    /// | `Deliver(p)`  | `leave_at_reception` |               | same, and `p` is not for the reception           |
    /// | `GoTo(r)`     | `already_there`      |               | the robot is in `r`                              |
    /// | `GoTo(r)`     | `via`                | every route   | no door known locked, battery for it + reserve   |
    /// | `GoTo(r)`     | `recharge_first`     |               | battery low, `r` has no dock (no recursion)      |
    /// | `Recharge`    | `charge_at`          | every dock    | the dock is reachable on the current battery     |
    /// | `Pass(d)`     | `push_through`       |               | `d` is here and not known locked                 |
    /// | `Pass(d)`     | `badge_through`      |               | `d` is here, has a reader, not known open; retried twice |
    pub fn new(map: Map, model: Model) -> Delivery {
        // `params` and `pre` closures see the task, the parameters and the
        // state, not the domain: those that need the map or the estimates
        // capture a share of the map or a copy of the estimates.
        let routes = Arc::new(Routes::new(&map));
        let (r1, r2) = (routes.clone(), routes);
        let map = Arc::new(map);
        let (for_via, for_recharge, for_docks) = (model.clone(), model.clone(), model.clone());
        let share = || Arc::clone(&map);
        let (m1, m2, m4, m5, m6, m7, m8, m9) =
            (share(), share(), share(), share(), share(), share(), share(), share());
        let methods: Vec<Method<Delivery>> = vec![
            Method::new("deliver", is_deliver, deliver)
                .pre(move |t, _, s| pending(&m1, t, s).is_some()),
            Method::new("leave_at_reception", is_deliver, leave_at_reception).pre(
                move |t, _, s| {
                    pending(&m2, t, s).is_some_and(|parcel| parcel.destination != m2.reception)
                },
            ),
            Method::new("already_there", is_goto, already_there)
                .pre(|t, _, s| target(t) == Some(s.robot)),
            Method::new("via", is_goto, via)
                .params(move |t, s, out| route_params(&r1, t, s, out))
                .pre(move |t, p, s| via_pre(&m4, &for_via, t, p, s)),
            Method::new("recharge_first", is_goto, recharge_first)
                .pre(move |t, _, s| recharge_first_pre(&m5, &for_recharge, t, s)),
            Method::new("charge_at", |t| *t == Task::Recharge, charge_at)
                .params(move |_, _, out| {
                    out.extend(m6.docks.iter().map(|d| Params::Charger(d.name)))
                })
                .pre(move |_, p, s| charge_at_pre(&m7, &r2, &for_docks, p, s)),
            Method::new("push_through", is_pass, push_through).pre(move |t, _, s| {
                door_here(&m8, t, s).is_some_and(|d| s.door(&m8, d) != DoorState::Locked)
            }),
            Method::new("badge_through", is_pass, badge_through)
                .pre(move |t, _, s| {
                    door_here(&m9, t, s).is_some_and(|d| {
                        m9.door(d).is_some_and(|spec| spec.card_reader)
                            && s.door(&m9, d) != DoorState::Open
                    })
                })
                // A rejected card is often accepted on the next swipe: the
                // actor tries the same instance up to twice more.
                .retries(2),
        ];
        Delivery { map, model, methods }
    }

    /// The expert's estimates this domain was built with.
    pub fn estimates(&self) -> &Model {
        &self.model
    }

    /// The building this domain was built for.
    pub fn map(&self) -> &Map {
        &self.map
    }
}

/// The shipped building with the default estimates.
impl Default for Delivery {
    fn default() -> Self {
        Delivery::new(Map::shipped(), Model::default())
    }
}

// Which tasks a method refines.
fn is_deliver(t: &Task) -> bool {
    matches!(t, Task::Deliver(_))
}
fn is_goto(t: &Task) -> bool {
    matches!(t, Task::GoTo(_))
}
fn is_pass(t: &Task) -> bool {
    matches!(t, Task::Pass(_))
}

/// The room of a `GoTo` task.
fn target(task: &Task) -> Option<Room> {
    match task {
        Task::GoTo(room) => Some(*room),
        _ => None,
    }
}

/// The door of a `Pass` task, if it is in the robot's room.
fn door_here(map: &Map, task: &Task, s: &State) -> Option<Door> {
    match task {
        Task::Pass(d) if map.other_side(*d, s.robot).is_some() => Some(*d),
        _ => None,
    }
}

/// `via`'s params: every simple route from the robot's room, shortest first.
fn route_params(routes: &Routes, task: &Task, s: &State, out: &mut Vec<Params>) {
    if let Some(to) = target(task) {
        out.extend(routes.between(s.robot, to).iter().cloned().map(Params::Route));
    }
}

/// `via`'s pre: the route avoids the doors known to be locked, and the
/// battery covers it (plus the reserve, unless it ends at a dock).
fn via_pre(map: &Map, m: &Model, task: &Task, p: &Params, s: &State) -> bool {
    match (target(task), p) {
        (Some(to), Params::Route(r)) => usable(map, r, s) && s.battery >= m.needed(map, r, to),
        _ => false,
    }
}

/// `recharge_first`'s pre: the battery is low and the trip does not go to a
/// dock anyway (which also keeps `Recharge`'s own `GoTo` from recursing).
fn recharge_first_pre(map: &Map, m: &Model, task: &Task, s: &State) -> bool {
    target(task).is_some_and(|to| to != s.robot && map.charger_in(to).is_none())
        && s.battery < m.low_battery
}

/// `charge_at`'s pre: the robot is at the dock, or can reach it on the
/// charge it has.
fn charge_at_pre(map: &Map, routes: &Routes, m: &Model, p: &Params, s: &State) -> bool {
    let Params::Charger(dock) = p else { return false };
    let Some(room) = map.dock_room(*dock) else { return false };
    s.robot == room
        || routes
            .between(s.robot, room)
            .iter()
            .any(|r| usable(map, r, s) && s.battery >= m.needed(map, r, room))
}

/// The parcel of a `Deliver` task, if it still has to be delivered.
fn pending<'s>(map: &Map, task: &Task, state: &'s State) -> Option<&'s Parcel> {
    match task {
        Task::Deliver(p) => state.parcel(*p).filter(|parcel| !parcel.done(map.reception)),
        _ => None,
    }
}

/// The package of a `Deliver` task.
fn package(task: &Task) -> Result<Package, Fail> {
    match task {
        Task::Deliver(p) => Ok(*p),
        other => Err(Fail::because(format!("a delivery method got {other:?}"))),
    }
}

/// Get `package` onto the robot: drive to it if needed, then grasp it,
/// trying again once if the grasp slips. (A helper, not a task: bodies may
/// share code like any Rust functions.)
fn fetch(cx: &mut dyn Context<Delivery>, package: Package) -> Outcome {
    let Some(parcel) = cx.state().parcel(package) else {
        return Err(Fail::because("no such parcel"));
    };
    match parcel.at {
        Place::Carried => return Ok(()),
        Place::In(room) => {
            if cx.state().robot != room {
                cx.task(Task::GoTo(room))?;
            }
        }
    }
    for _ in 0..TRIES {
        if cx.command(Command::Pick(package)).is_ok() {
            return Ok(());
        }
    }
    Err(Fail::because("the parcel kept slipping"))
}

/// `deliver`: fetch the parcel, drive it to its destination, put it down.
fn deliver(cx: &mut dyn Context<Delivery>, task: &Task, _: &Params) -> Outcome {
    let package = package(task)?;
    fetch(cx, package)?;
    let Some(destination) = cx.state().parcel(package).map(|p| p.destination) else {
        return Err(Fail::because("no such parcel"));
    };
    cx.task(Task::GoTo(destination))?;
    cx.command(Command::Drop(package))
}

/// `leave_at_reception`: the fallback when the recipient is hard to reach:
/// leave the parcel at the reception desk for a share of the reward.
fn leave_at_reception(cx: &mut dyn Context<Delivery>, task: &Task, _: &Params) -> Outcome {
    let package = package(task)?;
    fetch(cx, package)?;
    let reception = cx.domain().map().reception;
    cx.task(Task::GoTo(reception))?;
    cx.command(Command::Drop(package))
}

/// `already_there`: nothing to do.
fn already_there(_: &mut dyn Context<Delivery>, _: &Task, _: &Params) -> Outcome {
    Ok(())
}

/// `via(route)`: pass the route's doors one by one. Before each door, check
/// that the charge left still covers the rest of the route (drain varies):
/// better to give up here, where the actor can choose to recharge, than to
/// run flat in a doorway.
fn via(cx: &mut dyn Context<Delivery>, task: &Task, params: &Params) -> Outcome {
    let (Task::GoTo(target), Params::Route(route)) = (task, params) else {
        return Err(Fail::because("via needs a GoTo task and a route"));
    };
    for (i, &door) in route.iter().enumerate() {
        let d = cx.domain();
        let rest = d.estimates().drain(d.map(), &route[i..]);
        if cx.state().battery < rest {
            return Err(Fail::because("not enough charge left for the rest of the route"));
        }
        cx.task(Task::Pass(door))?;
    }
    if cx.state().robot != *target {
        return Err(Fail::because("the route did not end at the target"));
    }
    Ok(())
}

/// `recharge_first`: charge somewhere, then go (any way).
fn recharge_first(cx: &mut dyn Context<Delivery>, task: &Task, _: &Params) -> Outcome {
    let Task::GoTo(target) = task else {
        return Err(Fail::because("recharge_first needs a GoTo task"));
    };
    cx.task(Task::Recharge)?;
    cx.task(Task::GoTo(*target))
}

/// `charge_at(dock)`: drive to the dock, plug in (twice if the first try
/// misses the contacts), charge to full.
fn charge_at(cx: &mut dyn Context<Delivery>, _: &Task, params: &Params) -> Outcome {
    let Params::Charger(dock) = *params else {
        return Err(Fail::because("charge_at needs a dock"));
    };
    let Some(room) = cx.domain().map().dock_room(dock) else {
        return Err(Fail::because("no such dock"));
    };
    cx.task(Task::GoTo(room))?;
    let mut docked = cx.state().docked == Some(dock);
    for _ in 0..TRIES {
        if docked {
            break;
        }
        docked = cx.command(Command::Dock(dock)).is_ok();
    }
    if !docked {
        return Err(Fail::because("could not dock"));
    }
    cx.command(Command::Charge(dock))
}

/// `push_through`: just drive through (finds out if it is locked).
fn push_through(cx: &mut dyn Context<Delivery>, task: &Task, _: &Params) -> Outcome {
    let Task::Pass(door) = *task else {
        return Err(Fail::because("push_through needs a Pass task"));
    };
    cx.command(Command::Move(door))
}

/// `badge_through`: swipe the card, then drive through.
fn badge_through(cx: &mut dyn Context<Delivery>, task: &Task, _: &Params) -> Outcome {
    let Task::Pass(door) = *task else {
        return Err(Fail::because("badge_through needs a Pass task"));
    };
    cx.command(Command::Unlock(door))?;
    cx.command(Command::Move(door))
}
