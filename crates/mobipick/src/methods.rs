//! The refinement methods: the paper's listings in Rust. The actor runs
//! them for real and the planner runs them in simulation; neither is
//! visible from here.

mod learning;

use crate::config::{Estimates, Exploration, Layout, Methods, Perception};
use crate::domain::{Command, Mobipick, Params, Task};
use crate::sight::Sight;
use crate::state::State;
use crate::types::{ArmPose, ObjId, Place, Robot, Surface, TableId, TableSet};
use opmodel::{Context, Fail, Method, Outcome};

pub(super) type Cx<'a> = dyn Context<Mobipick> + 'a;

/// A method body of this domain.
pub(super) type MethodBody = fn(&mut Cx<'_>, &Task, &Params) -> Outcome;

/// How many waits an arm command sits through during one e-stop before it gives up.
const MAX_WAITS: u32 = 60;

pub(super) fn wrong_task() -> Fail {
    Fail::because("method called for a task it does not refine")
}

/// Run an arm command; while the e-stop is engaged, wait for the operator
/// and try again instead of failing the method (trial 3.1).
pub(super) fn arm(cx: &mut Cx<'_>, command: Command) -> Outcome {
    let mut waits = 0;
    loop {
        match cx.command(command) {
            Ok(()) => return Ok(()),
            Err(f) if f.is_abort() || !cx.state().estop => return Err(f),
            Err(f) => {
                let (robot, secs) = (cx.domain().robot, cx.domain().estimates.wait_time);
                while cx.state().estop {
                    if waits >= MAX_WAITS {
                        return Err(f);
                    }
                    cx.command(Command::Wait(robot, secs))?;
                    waits += 1;
                }
            }
        }
    }
}

pub(super) fn drive(cx: &mut Cx<'_>, r: Robot, to: Place) -> Outcome {
    if cx.state().at == Some(to) {
        return Ok(());
    }
    cx.task(Task::Drive(r, to))
}

/// The unvisited source tables with something known to collect.
fn tables_left(s: &State) -> TableSet {
    s.tables_left().collect()
}

fn collect_all_objs(cx: &mut Cx<'_>, t: &Task, _p: &Params) -> Outcome {
    let Task::CollectAllObjs(r) = *t else { return Err(wrong_task()) };
    cx.task(Task::Explore(r))?;
    loop {
        let left = tables_left(cx.state());
        if cx.time() > cx.domain().limit || left.is_empty() {
            break;
        }
        // A failure that visited some table still made progress: go on with
        // the others; one that changed nothing would repeat forever.
        if cx.task(Task::CollectObjsFromTable(r)).is_err() && tables_left(cx.state()) == left {
            break;
        }
    }
    Ok(())
}

pub(super) fn explore(cx: &mut Cx<'_>, t: &Task, _p: &Params) -> Outcome {
    let Task::Explore(r) = *t else { return Err(wrong_task()) };
    let (target, n) = (cx.domain().layout.target, cx.domain().layout.tables.len());
    let scanned =
        (0..n as u8).map(TableId).filter(|&tb| tb != target).try_for_each(|tb| scan(cx, r, tb));
    let folded = scanned.and_then(|()| arm(cx, Command::MoveArmToPose(r, ArmPose::Transport)));
    // Looked again, as far as it went: a collection held by a restart goes
    // on with what this found, once the arm is its own again.
    cx.state_mut().stale = false;
    folded
}

/// Scan `tb` from its scan pose, the table counting as scanned even when
/// the base could not reach it (an unreachable table is skipped, not
/// fatal).
pub(super) fn scan(cx: &mut Cx<'_>, r: Robot, tb: TableId) -> Outcome {
    cx.state_mut().scanned.insert(tb);
    if drive(cx, r, Place::Scan(tb)).is_err() {
        return Ok(());
    }
    let view = cx.domain().perception.scan_view;
    arm(cx, Command::MoveArmToPose(r, ArmPose::Scan))?;
    cx.command(Command::PerceiveTable(r, tb, view.0, view.1))
}

fn collect_objs_from_table(cx: &mut Cx<'_>, t: &Task, p: &Params) -> Outcome {
    let (Task::CollectObjsFromTable(r), Params::Table(tb)) = (t, p) else {
        return Err(wrong_task());
    };
    let (r, tb) = (*r, *tb);
    drive(cx, r, Place::Base(tb))?;
    let view = cx.domain().perception.default_view;
    arm(cx, Command::SetArmJoints(r, view.0, view.1))?;
    cx.command(Command::PerceiveTable(r, tb, view.0, view.1))?;
    cx.state_mut().visit(tb);
    while cx.time() <= cx.domain().limit {
        if cx.state().collectable(tb).next().is_none() {
            break;
        }
        // What cannot be collected here stays; what is in the box still goes.
        if cx.task(Task::CollectObj(r, tb)).is_err() {
            break;
        }
        drive(cx, r, Place::Base(tb))?;
    }
    let s = cx.state();
    if let Some(b) = s.loaded_box_on(tb) {
        let target = s.target;
        cx.task(Task::MoveObject(r, b, tb, target))?;
    }
    Ok(())
}

/// The robot and table of a task that collects at a table.
fn at_table(t: &Task) -> Option<(Robot, TableId)> {
    match *t {
        Task::CollectObj(r, tb) | Task::AtTable(r, tb) => Some((r, tb)),
        _ => None,
    }
}

fn collect_obj_without_box(cx: &mut Cx<'_>, t: &Task, p: &Params) -> Outcome {
    let (Some((r, tb)), Params::Obj(o)) = (at_table(t), *p) else { return Err(wrong_task()) };
    cx.task(Task::GetObject(r, o, tb))?;
    let target = cx.state().target;
    drive(cx, r, Place::Base(target))?;
    cx.task(Task::PutObject(r, o, target))
}

fn collect_obj_with_box(cx: &mut Cx<'_>, t: &Task, p: &Params) -> Outcome {
    let (Some((r, tb)), Params::Box(b)) = (at_table(t), *p) else {
        return Err(wrong_task());
    };
    // Everything in the box travels together, so the order does not matter:
    // the box method takes the tools in id order (one instance per box),
    // those looked for in vain (the learning belief) last, so that one the
    // planner stopped looking for does not block the others.
    let s = cx.state();
    let first = s.collectable(tb).find(|&o| !s.obj(o).missed);
    let Some(o) = first.or_else(|| s.collectable(tb).next()) else {
        return Err(Fail::because("nothing left to put in the box"));
    };
    cx.task(Task::GetObject(r, o, tb))?;
    insert_or_doubt(cx, r, tb, o, b)
}

/// How often insert_object stores before it gives up (its retries and one).
const INSERT_TRIES: i32 = 3;

/// Store `o` in box `b` on `tb`; when every try failed (and not for an
/// e-stop), the learning belief takes it as evidence that the box is not
/// there: each try would have worked with `place_success` had it been.
pub(super) fn insert_or_doubt(
    cx: &mut Cx<'_>,
    r: Robot,
    tb: TableId,
    o: ObjId,
    b: ObjId,
) -> Outcome {
    let stored = cx.task(Task::InsertObject(r, tb, o, b));
    if let Err(f) = &stored {
        if !f.is_abort() && !cx.state().estop && cx.domain().learns() {
            let missed = 1.0 - cx.domain().estimates.place_success;
            let pd = 1.0 - missed.powi(INSERT_TRIES);
            crate::belief::missed(cx.state_mut(), b, tb, pd as f32, true);
        }
    }
    stored
}

fn perceive_method(cx: &mut Cx<'_>, t: &Task, p: &Params) -> Outcome {
    let (Task::Perceive(r, o), Params::View(pan, lift)) = (t, p) else { return Err(wrong_task()) };
    let (r, o, pan, lift) = (*r, *o, *pan, *lift);
    arm(cx, Command::SetArmJoints(r, pan, lift))?;
    if !cx.domain().within_reach(cx.state(), o) {
        return Err(Fail::because("object farther than d_MAX"));
    }
    cx.command(Command::ReadCurrentPose(r, o, pan, lift))
}

fn drive_method(cx: &mut Cx<'_>, t: &Task, _p: &Params) -> Outcome {
    let Task::Drive(r, to) = *t else { return Err(wrong_task()) };
    if cx.state().arm != ArmPose::Transport {
        arm(cx, Command::MoveArmToPose(r, ArmPose::Transport))?;
    }
    let from = cx.state().at.unwrap_or(Place::Start);
    cx.command(Command::Move(r, from, to))
}

fn get_object_method(cx: &mut Cx<'_>, t: &Task, _p: &Params) -> Outcome {
    let Task::GetObject(r, o, tb) = *t else { return Err(wrong_task()) };
    if cx.state().holding.is_some() {
        return Err(Fail::because("the gripper is not free"));
    }
    // The listings get an object only beside its table; a robot brought
    // elsewhere (restarted) would try every view from afar in vain.
    if cx.state().at.and_then(Place::beside) != Some(tb) {
        return Err(Fail::because("the robot is not beside the object's table"));
    }
    cx.task(Task::Perceive(r, o))?;
    arm(cx, Command::Grasp(r, o, Surface::Table(tb)))?;
    arm(cx, Command::MoveArmToPose(r, ArmPose::Transport))
}

fn put_object_method(cx: &mut Cx<'_>, t: &Task, _p: &Params) -> Outcome {
    let Task::PutObject(r, o, tb) = *t else { return Err(wrong_task()) };
    arm(cx, Command::MoveArmToPose(r, ArmPose::Place))?;
    arm(cx, Command::Place(r, o, tb))?;
    arm(cx, Command::MoveArmToPose(r, ArmPose::Transport))
}

fn move_object_method(cx: &mut Cx<'_>, t: &Task, _p: &Params) -> Outcome {
    let Task::MoveObject(r, o, from, to) = *t else { return Err(wrong_task()) };
    cx.task(Task::GetObject(r, o, from))?;
    drive(cx, r, Place::Base(to))?;
    cx.task(Task::PutObject(r, o, to))
}

fn insert_object_method(cx: &mut Cx<'_>, t: &Task, _p: &Params) -> Outcome {
    let Task::InsertObject(r, tb, o, b) = *t else { return Err(wrong_task()) };
    arm(cx, Command::StoreObject(r, tb, o, b))
}

fn on_estop(cx: &mut Cx<'_>, _t: &Task, _p: &Params) -> Outcome {
    cx.state_mut().estop = true;
    Ok(())
}

fn on_release(cx: &mut Cx<'_>, _t: &Task, _p: &Params) -> Outcome {
    cx.state_mut().estop = false;
    Ok(())
}

/// The camera views of perceive, the default first: the no-planning
/// baseline takes it.
fn views(perception: &Perception) -> Vec<(i16, i16)> {
    let mut views = vec![perception.default_view];
    for &pan in &perception.pan_set {
        for &lift in &perception.lift_set {
            if !views.contains(&(pan, lift)) {
                views.push((pan, lift));
            }
        }
    }
    views
}

/// Every method of `kind`, in the order their instances are enumerated.
pub(crate) fn all(
    layout: &Layout,
    perception: &Perception,
    estimates: &Estimates,
    sight: &Sight,
    kind: Methods,
    exploration: Exploration,
) -> Vec<Method<Mobipick>> {
    match kind {
        Methods::Paper => paper(perception),
        Methods::Learning => learning::all(layout, perception, estimates, sight, exploration),
    }
}

/// The box method's applicability: a box is worth carrying for two objects
/// or more, and once one on this table is being filled the rest goes in too.
fn box_worth(t: &Task, p: &Params, s: &State) -> bool {
    match (at_table(t), *p) {
        // A box more likely gone than there after failed stores into it
        // (the learning belief) is not filled; the paper's never doubts.
        (Some((_, tb)), Params::Box(b)) => {
            let gone = s.obj(b).missed && crate::belief::chance_on(s, b, tb) < 0.5;
            s.contents(b).next().is_some() || (s.collectable(tb).nth(1).is_some() && !gone)
        }
        _ => false,
    }
}

/// The paper's methods.
fn paper(perception: &Perception) -> Vec<Method<Mobipick>> {
    vec![
        Method::new("collect_all_objs", |t| matches!(t, Task::CollectAllObjs(_)), collect_all_objs),
        Method::new("explore", |t| matches!(t, Task::Explore(_)), explore),
        Method::new(
            "collect_objs_from_table",
            |t| matches!(t, Task::CollectObjsFromTable(_)),
            collect_objs_from_table,
        )
        // {tb | not_visited(tb), tb != target}, with something known to collect.
        .params(|_t, s: &State, out| out.extend(s.tables_left().map(Params::Table))),
    ]
    .into_iter()
    .chain(collect_one(|t| matches!(t, Task::CollectObj(..))))
    .chain([perceive_from_every_view(perception), drive_with_retries()])
    .chain([Method::new("get_object", |t| matches!(t, Task::GetObject(..)), get_object_method)
        .retries(1)])
    .chain(carry_and_estop(move_object_method))
    .collect()
}

/// The two ways to collect one object at a table, alone or into a box, for
/// the task `refines` accepts (the paper's `CollectObj`, the learning
/// `AtTable`).
pub(super) fn collect_one(refines: fn(&Task) -> bool) -> [Method<Mobipick>; 2] {
    [
        Method::new("collect_obj", refines, collect_obj_without_box)
            .params(|t, s: &State, out| {
                if let Some((_, tb)) = at_table(t) {
                    out.extend(s.collectable(tb).map(Params::Obj));
                }
            })
            // Once a box on this table is being filled, the rest goes in too.
            .pre(|t, _p, s: &State| {
                at_table(t).is_some_and(|(_, tb)| s.loaded_box_on(tb).is_none())
            }),
        Method::new("collect_obj_with_box", refines, collect_obj_with_box)
            .params(|t, s: &State, out| {
                if let Some((_, tb)) = at_table(t) {
                    out.extend(s.boxes_on(tb).map(Params::Box));
                }
            })
            .pre(box_worth),
    ]
}

/// Perceiving an object from each camera view (the paper's; the learning
/// list offers the views that can show it).
fn perceive_from_every_view(perception: &Perception) -> Method<Mobipick> {
    let views = views(perception);
    Method::new("perceive_method", |t| matches!(t, Task::Perceive(..)), perceive_method)
        .params(move |_t, _s, out| out.extend(views.iter().map(|&(p, l)| Params::View(p, l))))
}

/// Driving: the same in both lists.
pub(super) fn drive_with_retries() -> Method<Mobipick> {
    Method::new("drive", |t| matches!(t, Task::Drive(..)), drive_method).retries(2)
}

/// The methods both lists end with, in this order: putting, carrying (with
/// the list's own body) and inserting objects, and the e-stop events.
pub(super) fn carry_and_estop(move_object: MethodBody) -> [Method<Mobipick>; 5] {
    [
        Method::new("put_object", |t| matches!(t, Task::PutObject(..)), put_object_method)
            .retries(2),
        Method::new("move_object", |t| matches!(t, Task::MoveObject(..)), move_object).retries(1),
        Method::new("insert_object", |t| matches!(t, Task::InsertObject(..)), insert_object_method)
            .retries(2),
        Method::new("on_estop_engaged", |t| matches!(t, Task::EStopEngaged(_)), on_estop),
        Method::new("on_estop_released", |t| matches!(t, Task::EStopReleased(_)), on_release),
    ]
}
