//! The learning methods' box as a tool: delivered from where it was
//! filled, carried on partly filled to another table, fetched to the tools,
//! and emptied tool by tool when, loaded, it cannot be lifted.

use super::super::{arm, drive, wrong_task, Cx};
use super::process_table;
use crate::domain::{Command, Params, Task};
use crate::state::State;
use crate::types::{ArmPose, ObjId, Place, Robot, Surface, TableId};
use opmodel::{Fail, Outcome};

/// A loaded box goes to the target table.
pub(super) fn box_to_target(cx: &mut Cx<'_>, t: &Task, _p: &Params) -> Outcome {
    let Task::DeliverBox(r, b, tb) = *t else { return Err(wrong_task()) };
    let target = cx.state().target;
    cx.task(Task::MoveObject(r, b, tb, target))
}

/// A partly filled box goes to another source table where tools wait, and
/// is filled there too: one trip to the target for both tables' tools.
pub(super) fn box_to_table(cx: &mut Cx<'_>, t: &Task, p: &Params) -> Outcome {
    let (Task::DeliverBox(r, b, tb), Params::Table(to)) = (*t, *p) else {
        return Err(wrong_task());
    };
    cx.task(Task::MoveObject(r, b, tb, to))?;
    cx.state_mut().left.insert(tb);
    process_table(cx, r, to)
}

/// Tables the loaded box `b` on `from` may go on to: another source table
/// with no box of its own, where tools located and not looked for in vain
/// are worth at least what the box holds. The detour delays the box's
/// tools to hurry those; where it mostly delays, it is not offered, which
/// keeps the planner's tree narrow (measured: offered always, the extra
/// branch drew trial 1.1's rollouts away from the box, 42.8 to 34.1).
pub(super) fn box_destinations<'s>(
    s: &'s State,
    b: ObjId,
    from: TableId,
    reward: &'s [f64],
) -> impl Iterator<Item = TableId> + 's {
    let worth = |o: ObjId| reward.get(o.0 as usize).copied().unwrap_or(0.0);
    let carried: f64 = s.contents(b).map(worth).sum();
    s.table_ids()
        .filter(move |&tb| tb != from && tb != s.target && s.boxes_on(tb).next().is_none())
        .filter(move |&tb| {
            let waiting: f64 = s.collectable(tb).filter(|&o| !s.obj(o).missed).map(worth).sum();
            waiting > 0.0 && waiting >= carried
        })
}

/// Fetch a box from another source table to this one, where two tools or
/// more wait, and fill it with them. Filling is part of the choice: left
/// to later choices, the rollouts would weigh the fetch by continuations
/// that leave the box unused (measured: it was then never chosen).
pub(super) fn fetch_box(cx: &mut Cx<'_>, t: &Task, p: &Params) -> Outcome {
    let (Task::AtTable(r, tb), Params::Box(b)) = (*t, *p) else { return Err(wrong_task()) };
    let Some(from) = cx.state().obj(b).on else {
        return Err(Fail::because("the box is on no table"));
    };
    cx.task(Task::MoveObject(r, b, from, tb))?;
    // Each round puts one tool in or fails: the loop ends.
    loop {
        let Some(o) = cx.state().collectable(tb).next() else { break };
        cx.task(Task::GetObject(r, o, tb))?;
        super::super::insert_or_doubt(cx, r, tb, o, b)?;
    }
    Ok(())
}

/// Boxes worth fetching to `tb`: none stands there, two tools or more wait
/// there, and the box stands on another source table.
pub(super) fn boxes_to_fetch(s: &State, tb: TableId) -> impl Iterator<Item = ObjId> + '_ {
    let wanted = s.boxes_on(tb).next().is_none() && s.collectable(tb).nth(1).is_some();
    s.table_ids()
        .filter(move |&from| wanted && from != tb && from != s.target)
        .flat_map(move |from| s.boxes_on(from))
}

/// Carry an object to another table. A loaded box that cannot be lifted
/// is emptied instead, once get_object failed twice (the grasps the
/// paper's retry of move_object would make): its tools are taken out one
/// by one and carried singly, the box (worth nothing itself) stays. A
/// fallback in the body, not a choice of its own, so that the planner's
/// rollouts of a box plan do not spend half their visits on it.
pub(super) fn move_object(cx: &mut Cx<'_>, t: &Task, _p: &Params) -> Outcome {
    let Task::MoveObject(r, o, from, to) = *t else { return Err(wrong_task()) };
    let loaded = |cx: &Cx<'_>| cx.state().contents(o).next().is_some();
    let mut got = cx.task(Task::GetObject(r, o, from));
    if matches!(&got, Err(f) if !f.is_abort()) && loaded(cx) {
        got = cx.task(Task::GetObject(r, o, from));
    }
    match got {
        Ok(()) => {}
        Err(f) if f.is_abort() || !loaded(cx) => return Err(f),
        Err(_) => return unload_box(cx, r, o, from, to),
    }
    drive(cx, r, Place::Base(to))?;
    cx.task(Task::PutObject(r, o, to))
}

fn unload_box(cx: &mut Cx<'_>, r: Robot, b: ObjId, from: TableId, to: TableId) -> Outcome {
    // Each round takes one tool out or fails: the loop ends.
    loop {
        let Some(o) = cx.state().contents(b).next() else { break };
        if cx.state().at.and_then(Place::beside) != Some(from) {
            drive(cx, r, Place::Base(from))?;
        }
        arm(cx, Command::Grasp(r, o, Surface::Box(b)))?;
        arm(cx, Command::MoveArmToPose(r, ArmPose::Transport))?;
        drive(cx, r, Place::Base(to))?;
        cx.task(Task::PutObject(r, o, to))?;
    }
    Ok(())
}
