//! The learning methods: the paper's listings where they hold, and where a
//! changing lab breaks them, choices the planner scores by expected utility
//! over the learning belief (look again or move on, re-perceive a table or
//! leave it, go back to a table for a tool likely there or on evidence) and
//! a collection loop that keeps going while time is left.

use super::{
    arm, carry_and_estop, collect_one, drive, drive_with_retries, explore, scan, wrong_task, Cx,
};
use crate::belief;
use crate::config::{Estimates, Exploration, Layout, Perception};
use crate::domain::{Command, Mobipick, Params, Task};
use crate::sight::{Sight, ViewList};
use crate::state::{Pose, State};
use crate::types::{ArmPose, ObjId, ObjectClass, Place, Robot, Surface, TableId};
use opmodel::{Fail, Method, Outcome};
use std::sync::Arc;

mod boxes;
mod hands;
use boxes::{
    box_destinations, box_to_table, box_to_target, boxes_to_fetch, fetch_box, move_object,
};

/// Per table, the base poses the robot can work from: the front, then the
/// sides the layout declares.
fn places(layout: &Layout) -> Arc<Vec<Vec<Place>>> {
    let per_table = (0..layout.tables.len() as u8).map(TableId).map(|tb| {
        let sides = layout.table(tb).sides.iter().map(move |&side| Place::Side(tb, side));
        std::iter::once(Place::Base(tb)).chain(sides).collect()
    });
    Arc::new(per_table.collect())
}

/// Whether grasping `o` from another side of its table than the front has
/// a reason: it was seen from that side, a look for it failed since it was
/// seen, or its estimate is out of `d_max` reach from the front (`front`:
/// the tables' front base poses).
fn side_has_reason(s: &State, o: ObjId, side: Place, front: &[Pose], d_max: f64) -> bool {
    let b = s.obj(o);
    let far = match (b.pose, side.beside()) {
        (Some(p), Some(tb)) => p.distance(&front[tb.0 as usize]) > d_max,
        _ => false,
    };
    b.missed || far || b.seen_from & (1 << side.approach()) != 0
}

/// When a located object's whereabouts are in doubt: a look for it failed
/// (`missed`), or a look that should have shown it did not, since it was
/// seen (its chance there fell below `stays`, what a sighting gives).
#[derive(Clone, Copy)]
struct Doubt {
    /// The chance a sighting gives, less a margin for the f32 round trip.
    below: f32,
}

impl Doubt {
    fn new(e: &Estimates) -> Doubt {
        Doubt { below: e.stays as f32 - 1e-4 }
    }

    fn of(self, s: &State, o: ObjId) -> bool {
        let b = s.obj(o);
        b.missed || b.here < self.below
    }

    /// Not looked for in vain, and more likely where it was seen than not
    /// (or as likely as a sighting makes it, where `stays` is below an even
    /// chance): in doubt or not, it is worth coming back for, and the
    /// collection goes on for it.
    fn likely(self, s: &State, o: ObjId) -> bool {
        let b = s.obj(o);
        !b.missed && b.here >= self.below.min(0.5)
    }
}

/// Source tables worth a visit: a tool seen there and likely there
/// ([`Doubt::likely`]), even after the robot left the table; or, unless it
/// chose to leave the table and nothing was seen there since, a tool less
/// likely there or a chance that a perception finds one. Every visit
/// drives or perceives, so it costs time, and the collection loop's
/// `limit` ends the search; a look that can show a tool and does not
/// lowers its chance, and a failed read of it settles it.
fn worth_a_visit(s: &State, tb: TableId, doubt: Doubt) -> bool {
    // The cheap tests first: this runs for every table at every round.
    if tb == s.target {
        return false;
    }
    let fresh = || s.collectable(tb).any(|o| doubt.likely(s, o));
    let doubtful = || s.collectable(tb).next().is_some() || belief::discoverable(s, tb);
    fresh() || (!s.left.has(tb) && doubtful())
}

/// Whether leaving (or looking again) is an option at `t`'s table: nothing
/// located is left to collect there, or one of them is in doubt. While only
/// objects in no doubt wait, neither is: they can be had first.
fn may_leave(t: &Task, s: &State, doubt: Doubt) -> bool {
    let Task::AtTable(_, tb) = *t else { return false };
    let mut left = s.collectable(tb).peekable();
    left.peek().is_none() || left.any(|o| doubt.of(s, o))
}

/// The names of the tools not delivered yet, comma-separated.
fn left_behind(cx: &Cx<'_>) -> String {
    let s = cx.state();
    let names: Vec<&str> = s
        .object_ids()
        .filter(|&o| s.obj(o).class == ObjectClass::Tool && !s.obj(o).delivered)
        .map(|o| cx.domain().layout.objects[o.0 as usize].name.as_str())
        .collect();
    names.join(", ")
}

fn collect_all_objs(cx: &mut Cx<'_>, t: &Task, _p: &Params) -> Outcome {
    let Task::CollectAllObjs(r) = *t else { return Err(wrong_task()) };
    cx.task(Task::Explore(r))?;
    let doubt = Doubt::new(&cx.domain().estimates);
    loop {
        // A held object is never a reason to stop: it is delivered or put
        // down first (a failure here leaves it to the next round).
        let _ = hands::settle(cx, r);
        let s = cx.state();
        if !s.table_ids().any(|tb| worth_a_visit(s, tb, doubt)) {
            break;
        }
        if cx.time() > cx.domain().limit {
            let left = left_behind(cx);
            return Err(Fail::because(format!("the time limit came with tools left: {left}")));
        }
        // Every attempt drives or perceives, so it costs time and the limit
        // ends the loop; one that cost nothing would repeat for ever.
        let before = cx.time();
        if cx.task(Task::CollectObjsFromTable(r)).is_err() && cx.time() <= before {
            let left = left_behind(cx);
            return Err(Fail::because(format!("no table could be visited; tools left: {left}")));
        }
    }
    Ok(())
}

fn collect_objs_from_table(cx: &mut Cx<'_>, t: &Task, p: &Params) -> Outcome {
    let (Task::CollectObjsFromTable(r), Params::Table(tb)) = (*t, *p) else {
        return Err(wrong_task());
    };
    process_table(cx, r, tb)
}

/// Drive to `tb`, perceive it, and collect there until leaving; a loaded
/// box then goes on (to the target or another table: `DeliverBox`).
fn process_table(cx: &mut Cx<'_>, r: Robot, tb: TableId) -> Outcome {
    drive(cx, r, Place::Base(tb))?;
    let view = cx.domain().perception.default_view;
    arm(cx, Command::SetArmJoints(r, view.0, view.1))?;
    cx.command(Command::PerceiveTable(r, tb, view.0, view.1))?;
    cx.state_mut().visit(tb);
    cx.state_mut().left.remove(tb);
    let doubt = Doubt::new(&cx.domain().estimates);
    while cx.time() <= cx.domain().limit {
        // What the last step could not use (a store into a box not there)
        // is delivered or put down before anything else here.
        if hands::settle(cx, r).is_err() {
            break;
        }
        let s = cx.state();
        if !worth_a_visit(s, tb, doubt) || s.left.has(tb) {
            break;
        }
        // A filled box goes once nothing else goes in, and the robot leaves
        // the table with it: only new evidence brings it back.
        if s.collectable(tb).next().is_none() && s.loaded_box_on(tb).is_some() {
            cx.state_mut().left.insert(tb);
            break;
        }
        // Collect something, look again, or leave: the planner weighs them.
        // A failure that cost time (a missed grasp) is tried again; one
        // that cost nothing would repeat for ever.
        let before = cx.time();
        if cx.task(Task::AtTable(r, tb)).is_err() && cx.time() <= before {
            break;
        }
    }
    if let Some(b) = cx.state().loaded_box_on(tb) {
        cx.task(Task::DeliverBox(r, b, tb))?;
    }
    Ok(())
}

/// Perceive the table again from a base pose and view: finds what was
/// missed, moved here, or hidden from where the robot looked before.
fn look_again(cx: &mut Cx<'_>, t: &Task, p: &Params) -> Outcome {
    let (Task::AtTable(r, tb), Params::Look(place, pan, lift)) = (*t, *p) else {
        return Err(wrong_task());
    };
    drive(cx, r, place)?;
    arm(cx, Command::SetArmJoints(r, pan, lift))?;
    cx.command(Command::PerceiveTable(r, tb, pan, lift))
}

/// Scan one table during exploration, then choose again: which tables to
/// scan, and in which order, are the planner's choices (a far table may
/// not pay for its drive within the time limit).
fn scan_table(cx: &mut Cx<'_>, t: &Task, p: &Params) -> Outcome {
    let (Task::Explore(r), Params::Table(tb)) = (*t, *p) else { return Err(wrong_task()) };
    scan(cx, r, tb)?;
    cx.task(Task::Explore(r))
}

/// End exploration: the tables not scanned are left to the collection
/// loop, which may still visit them on the belief's chance.
fn end_exploration(cx: &mut Cx<'_>, t: &Task, _p: &Params) -> Outcome {
    let Task::Explore(r) = *t else { return Err(wrong_task()) };
    let folded = if cx.state().arm == ArmPose::Transport {
        Ok(())
    } else {
        arm(cx, Command::MoveArmToPose(r, ArmPose::Transport))
    };
    // Looked again: a collection held by a restart goes on.
    cx.state_mut().stale = false;
    folded
}

/// The source tables not scanned yet where a tool not located may stand.
fn to_scan(s: &State) -> impl Iterator<Item = TableId> + '_ {
    s.table_ids()
        .filter(|&tb| tb != s.target && !s.scanned.has(tb))
        .filter(|&tb| belief::discoverable(s, tb))
}

/// End the collection: only hunches are left (no tool located, likely
/// there and not looked for in vain), and the planner finds no visit worth
/// more. Every source table counts as left, so only a new sighting brings
/// one back.
fn stop_collecting(cx: &mut Cx<'_>, t: &Task, _p: &Params) -> Outcome {
    let Task::CollectObjsFromTable(_) = *t else { return Err(wrong_task()) };
    let s = cx.state_mut();
    let target = s.target;
    let mut left = s.left;
    s.table_ids().filter(|&tb| tb != target).for_each(|tb| left.insert(tb));
    s.left = left;
    Ok(())
}

/// Whether some source table holds a tool located and more likely there
/// than not.
fn fresh_somewhere(s: &State, doubt: Doubt) -> bool {
    let fresh = |tb: TableId| s.collectable(tb).any(|o| doubt.likely(s, o));
    s.table_ids().filter(|&tb| tb != s.target).any(fresh)
}

fn leave_table(cx: &mut Cx<'_>, t: &Task, _p: &Params) -> Outcome {
    let Task::AtTable(_, tb) = *t else { return Err(wrong_task()) };
    cx.state_mut().left.insert(tb);
    Ok(())
}

/// Keep the coarse estimate and look no more (get_object then gives up on
/// the object): the planner's alternative to another view.
fn stop_looking(_cx: &mut Cx<'_>, t: &Task, _p: &Params) -> Outcome {
    let Task::Perceive(..) = *t else { return Err(wrong_task()) };
    Ok(())
}

/// Perceive and grasp from a base pose of the table (the front, or a side
/// it was seen from or that may see what the front missed).
fn get_object_method(cx: &mut Cx<'_>, t: &Task, p: &Params) -> Outcome {
    let (Task::GetObject(r, o, tb), Params::At(place)) = (*t, *p) else {
        return Err(wrong_task());
    };
    if cx.state().holding.is_some() {
        return Err(Fail::because("the gripper is not free"));
    }
    drive(cx, r, place)?;
    cx.task(Task::Perceive(r, o))?;
    if !cx.state().obj(o).fine {
        return Err(Fail::because("not found from the views tried"));
    }
    arm(cx, Command::Grasp(r, o, Surface::Table(tb)))?;
    arm(cx, Command::MoveArmToPose(r, ArmPose::Transport))
}

/// Perceiving an object from the camera views that can show it where it
/// is believed (within `d_max` of the base and its box inside the frustum),
/// in the paper's order; from every view when none can (the estimate may
/// be off), but from the default view only when it is out of reach (the
/// body refuses every view then). A view the model says shows nothing is a
/// read that costs time and teaches nothing: offered, it takes the
/// rollouts' visits (a box plan, two reads deep, is then undervalued) and,
/// at a tie, the robot's time.
fn perceive_where_readable(
    layout: &Layout,
    perception: &Perception,
    sight: &Sight,
) -> Method<Mobipick> {
    let list = ViewList::new(super::views(perception));
    let sizes: Vec<[f64; 3]> = layout.objects.iter().map(|o| o.size).collect();
    let heights: Vec<f64> = layout.tables.iter().map(|t| t.height).collect();
    let (sight, d_max) = (sight.clone(), perception.d_max);
    Method::new("perceive_method", |t| matches!(t, Task::Perceive(..)), super::perceive_method)
        .params(move |t, s: &State, out| {
            let Task::Perceive(_, o) = *t else { return };
            let b = s.obj(o);
            let before = out.len();
            if let (Some(pose), Some(tb)) = (b.pose, b.on) {
                if pose.distance(&s.base) <= d_max {
                    let boxed = sight.of(s, pose, sizes[o.0 as usize], heights[tb.0 as usize]);
                    boxed.views_seen(o, &list, |(p, l)| out.push(Params::View(p, l)));
                }
            }
            if out.len() == before {
                let near = b.pose.is_some_and(|pose| pose.distance(&s.base) <= d_max);
                let some = if near { list.views() } else { &list.views()[..1] };
                out.extend(some.iter().map(|&(p, l)| Params::View(p, l)));
            }
        })
}

/// Every learning method, in the order their instances are enumerated.
pub(super) fn all(
    layout: &Layout,
    perception: &Perception,
    estimates: &Estimates,
    sight: &Sight,
    exploration: Exploration,
) -> Vec<Method<Mobipick>> {
    let view = perception.default_view;
    let doubt = Doubt::new(estimates);
    let (looks, grasps) = (places(layout), places(layout));
    let front: Vec<Pose> = (0..layout.tables.len() as u8)
        .map(|t| layout.place(Place::Base(TableId(t)), perception))
        .collect();
    let d_max = perception.d_max;
    let reward: Vec<f64> = layout.objects.iter().map(|o| o.reward).collect();
    let explore = match exploration {
        Exploration::Tour => {
            vec![Method::new("explore", |t| matches!(t, Task::Explore(_)), explore)]
        }
        // The tables in layout order, then the end: taken first, the
        // paper's tour (of the tables where something may yet be found).
        Exploration::Planned => vec![
            Method::new("scan_table", |t| matches!(t, Task::Explore(_)), scan_table)
                .params(|_t, s: &State, out| out.extend(to_scan(s).map(Params::Table))),
            Method::new("end_exploration", |t| matches!(t, Task::Explore(_)), end_exploration),
        ],
    };
    vec![Method::new(
        "collect_all_objs",
        |t| matches!(t, Task::CollectAllObjs(_)),
        collect_all_objs,
    )]
    .into_iter()
    .chain(explore)
    .chain([
        // First, so that it is taken when no visit is worth more (after
        // the utility's time limit, say); offered only once nothing located
        // and likely there waits, so that the no-planning actor keeps
        // collecting.
        Method::new(
            "stop_collecting",
            |t| matches!(t, Task::CollectObjsFromTable(_)),
            stop_collecting,
        )
        .pre(move |_t, _p, s: &State| !fresh_somewhere(s, doubt)),
        Method::new(
            "collect_objs_from_table",
            |t| matches!(t, Task::CollectObjsFromTable(_)),
            collect_objs_from_table,
        )
        // Any source table worth a visit, processed before or not; those
        // with something located to collect first.
        .params(move |_t, s: &State, out| {
            let located = |tb: TableId| s.collectable(tb).next().is_some();
            let worth = |tb: &TableId| worth_a_visit(s, *tb, doubt);
            out.extend(s.table_ids().filter(worth).filter(|&t| located(t)).map(Params::Table));
            out.extend(s.table_ids().filter(worth).filter(|&t| !located(t)).map(Params::Table));
        }),
    ])
    .chain(collect_one(|t| matches!(t, Task::AtTable(..))))
    .chain([
        // Leaving first: after the time limit every choice is worth the
        // same, and the first one is taken.
        Method::new("leave_table", |t| matches!(t, Task::AtTable(..)), leave_table)
            .pre(move |t, _p, s: &State| may_leave(t, s, doubt)),
        Method::new("look_again", |t| matches!(t, Task::AtTable(..)), look_again)
            .params(move |t, _s, out| {
                let Some(tb) = t.table() else { return };
                // The default view from each base pose: more views per pose
                // spread the rollouts of a choice worth little over more
                // branches (measured: utility lost on trials 1.1 and 3.3).
                let at = looks[tb.0 as usize].iter();
                out.extend(at.map(|&place| Params::Look(place, view.0, view.1)));
            })
            .pre(move |t, _p, s: &State| may_leave(t, s, doubt)),
        // Once a look has failed: before that there is nothing to weigh.
        // First, so that when nothing is to be gained any more it is taken.
        Method::new("stop_looking", |t| matches!(t, Task::Perceive(..)), stop_looking)
            .pre(|t, _p, s: &State| matches!(*t, Task::Perceive(_, o) if s.obj(o).missed)),
    ])
    .chain([perceive_where_readable(layout, perception, sight), drive_with_retries()])
    // As the paper's: a missed grasp is tried once more, perceiving again.
    .chain([Method::new("get_object", |t| matches!(t, Task::GetObject(..)), get_object_method)
        .params(move |t, _s, out| {
            if let Some(tb) = t.table() {
                out.extend(grasps[tb.0 as usize].iter().map(|&p| Params::At(p)));
            }
        })
        // Another side once there is a reason (the front may serve less).
        .pre(move |t, p, s: &State| match (*t, *p) {
            (_, Params::At(Place::Base(_))) => true,
            (Task::GetObject(_, o, _), Params::At(side)) => {
                side_has_reason(s, o, side, &front, d_max)
            }
            _ => false,
        })
        .retries(1)])
    .chain(carry_and_estop(move_object))
    // Appended, so that the ids of the methods above stay those saved
    // decisions and logs name. A loaded box to the target first: the
    // paper's way, and the no-planning actor's.
    .chain([
        Method::new("box_to_target", |t| matches!(t, Task::DeliverBox(..)), box_to_target),
        Method::new("box_to_table", |t| matches!(t, Task::DeliverBox(..)), box_to_table).params(
            move |t, s: &State, out| {
                if let Task::DeliverBox(_, b, tb) = *t {
                    out.extend(box_destinations(s, b, tb, &reward).map(Params::Table));
                }
            },
        ),
        // Last among the choices at a table: the no-planning actor keeps
        // to the paper's.
        Method::new("fetch_box", |t| matches!(t, Task::AtTable(..)), fetch_box).params(
            |t, s: &State, out| {
                if let Some(tb) = t.table() {
                    out.extend(boxes_to_fetch(s, tb).map(Params::Box));
                }
            },
        ),
        // What the gripper holds: delivered first (the no-planning actor's
        // way), or put down at this table or where it came from.
        Method::new("deliver_held", |t| matches!(t, Task::Holding(..)), hands::deliver_held)
            .pre(|t, _p, s: &State| hands::held(t, s) && hands::worth_delivering(t, s)),
        Method::new("put_down", |t| matches!(t, Task::Holding(..)), hands::put_down)
            .params(|t, s: &State, out| hands::put_down_tables(t, s, out))
            .pre(|t, _p, s: &State| hands::held(t, s)),
    ])
    .collect()
}
