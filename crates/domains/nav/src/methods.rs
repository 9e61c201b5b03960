//! The refinement methods, in the reference's order (`declare_methods` in
//! `domain_nav.py`). The reference's methods have no preconditions: a body
//! that does not apply runs the `fail` command, so every instance is
//! listed and the first-instance actor tries them in order, paying for
//! each `fail`. Ours do the same.

use crate::domain::Nav;
use crate::types::{
    Command, Door, DoorKind, Load, Loc, Params, Place, Robot, Status, Target, Task,
};
use opmodel::{Context, Fail, Method, Outcome};

type Cx<'a> = &'a mut dyn Context<Nav>;

/// The index of our own `collision` method in [`methods`].
pub const COLLISION: opmodel::MethodId = opmodel::MethodId(8);

/// The methods, by task, in the reference's order.
///
/// | task | methods (instances) |
/// |---|---|
/// | `Fetch` | `Fetch_Method1` |
/// | `MoveTo` | `MoveTo_Method1` |
/// | `Doorway` | `MoveThroughDoorway_Method1`, `_Method3`, `_Method4`, `_Method2` (one per helper) |
/// | `Unlatch` | `Unlatch_Method1`, `Unlatch_Method2` |
/// | `Collision` | `collision` (ours: lists the free helpers) |
/// | `Recover` | `Recover_Method1` (one per helper) |
pub fn methods() -> Vec<Method<Nav>> {
    vec![
        Method::new("Fetch_Method1", |t| matches!(t, Task::Fetch { .. }), fetch),
        Method::new("MoveTo_Method1", |t| matches!(t, Task::MoveTo { .. }), move_to),
        Method::new("MoveThroughDoorway_Method1", is_doorway, doorway_ordinary_free),
        Method::new("MoveThroughDoorway_Method3", is_doorway, doorway_spring_free),
        Method::new("MoveThroughDoorway_Method4", is_doorway, doorway_ordinary_loaded),
        Method::new("MoveThroughDoorway_Method2", is_doorway, doorway_spring_loaded)
            .params(helpers_of),
        Method::new("Unlatch_Method1", is_unlatch, unlatch1),
        Method::new("Unlatch_Method2", is_unlatch, unlatch2),
        Method::new("collision", |t| matches!(t, Task::Collision { .. }), collision),
        Method::new("Recover_Method1", |t| matches!(t, Task::Recover { .. }), recover)
            .params(helpers_of),
    ]
}

fn is_doorway(t: &Task) -> bool {
    matches!(t, Task::Doorway { .. })
}

fn is_unlatch(t: &Task) -> bool {
    matches!(t, Task::Unlatch { .. })
}

/// One instance per helper the task was given, in robot order.
fn helpers_of(t: &Task, _: &crate::types::State, out: &mut Vec<Params>) {
    if let Task::Doorway { helpers, .. } | Task::Recover { helpers, .. } = t {
        out.extend(helpers.iter().map(|h| Params::Helper(*h)));
    }
}

/// The robots other than `robot` that are free now, in robot order (the
/// reference's `[r2 for r2 in rv.ROBOTS if r2 != r and status[r2] == 'free']`).
fn free_helpers(cx: Cx<'_>, robot: Robot) -> Vec<Robot> {
    let s = cx.state();
    (0..s.status.len() as u8)
        .map(Robot)
        .filter(|h| *h != robot && s.status[h.0 as usize] == Status::Free)
        .collect()
}

/// `do_command(fail)`: the method does not apply. It never succeeds; if a
/// platform said it did, the body stops anyway rather than go on.
fn fail(cx: Cx<'_>, why: &'static str) -> Outcome {
    cx.command(Command::Fail)?;
    Err(Fail::because(why))
}

fn wrong(task: &'static str) -> Outcome {
    Err(Fail::because(task))
}

/// Take robot `r` for this task, as the reference does: busy if free,
/// else `fail`.
fn take_robot(cx: Cx<'_>, r: Robot) -> Outcome {
    if cx.state().status[r.0 as usize] == Status::Free {
        cx.state_mut().status[r.0 as usize] = Status::Busy;
        Ok(())
    } else {
        fail(cx, "the robot is busy")
    }
}

fn free_robot(cx: Cx<'_>, r: Robot) {
    cx.state_mut().status[r.0 as usize] = Status::Free;
}

/// `Fetch_Method1(r, o, l)`: go to the object, take it, go to `l`.
fn fetch(cx: Cx<'_>, t: &Task, _: &Params) -> Outcome {
    let Task::Fetch { robot, object, to } = *t else { return wrong("Fetch_Method1 needs fetch") };
    take_robot(cx, robot)?;
    let target = match cx.state().pos[object.0 as usize] {
        Place::At(l) => Target::Loc(l),
        Place::With(r) => Target::Robot(r),
    };
    cx.task(Task::MoveTo { robot, to: target })?;
    cx.command(Command::Take { robot, object })?;
    cx.task(Task::MoveTo { robot, to: Target::Loc(to) })?;
    free_robot(cx, robot);
    Ok(())
}

/// `MoveTo_Method1(r, l)`: along the shortest path, a `move` per open
/// passage and a `moveThroughDoorway` per door; `fail` when the robot is
/// not where a step should have left it.
fn move_to(cx: Cx<'_>, t: &Task, _: &Params) -> Outcome {
    let Task::MoveTo { robot, to } = *t else { return wrong("MoveTo_Method1 needs moveTo") };
    let goal = match to {
        Target::Loc(l) => l,
        Target::Robot(other) => {
            let at = cx.state().loc[other.0 as usize];
            return cx.task(Task::MoveTo { robot, to: Target::Loc(at) });
        }
    };
    let map = cx.domain().shared_map();
    if !map.has(goal) {
        return fail(cx, "going to an invalid location");
    }
    let from = cx.state().loc[robot.0 as usize];
    let Some(path) = map.path(from, goal) else {
        // The reference stops with a KeyError here; ours fails the method.
        return fail(cx, "no path");
    };
    let mut at = from;
    for next in path {
        match map.door_between(at, next) {
            Some(door) => {
                let helpers = free_helpers(cx, robot);
                cx.task(Task::Doorway { robot, door, to: next, helpers })?;
            }
            None => cx.command(Command::Move { robot, from: at, to: next })?,
        }
        if cx.state().loc[robot.0 as usize] != next {
            return fail(cx, "not where the path says");
        }
        at = next;
    }
    Ok(())
}

fn doorway(t: &Task) -> Result<(Robot, Door, Loc), Fail> {
    match *t {
        Task::Doorway { robot, door, to, .. } => Ok((robot, door, to)),
        _ => Err(Fail::because("a doorway method needs moveThroughDoorway")),
    }
}

/// The believed kind of `door` is `kind` or unknown.
fn may_be(cx: Cx<'_>, door: Door, kind: DoorKind) -> bool {
    let k = cx.state().door_type[door.0 as usize];
    k == kind || k == DoorKind::Unknown
}

fn load_of(cx: Cx<'_>, r: Robot) -> Load {
    cx.state().load[r.0 as usize]
}

/// `MoveThroughDoorway_Method1`: an ordinary door without a load.
fn doorway_ordinary_free(cx: Cx<'_>, t: &Task, _: &Params) -> Outcome {
    let (robot, door, to) = doorway(t)?;
    if load_of(cx, robot) == Load::Nil && may_be(cx, door, DoorKind::Ordinary) {
        cx.task(Task::Unlatch { robot, door })?;
        cx.command(Command::PassDoor { robot, door, to })
    } else {
        fail(cx, "not an ordinary door without a load")
    }
}

/// `MoveThroughDoorway_Method3`: a spring door without a load: unlatch,
/// hold, pass, release.
fn doorway_spring_free(cx: Cx<'_>, t: &Task, _: &Params) -> Outcome {
    let (robot, door, to) = doorway(t)?;
    if load_of(cx, robot) == Load::Nil && may_be(cx, door, DoorKind::Spring) {
        cx.task(Task::Unlatch { robot, door })?;
        cx.command(Command::HoldDoor { robot, door })?;
        cx.command(Command::PassDoor { robot, door, to })?;
        cx.command(Command::ReleaseDoor { robot, door })
    } else {
        fail(cx, "not a spring door without a load")
    }
}

/// `MoveThroughDoorway_Method4`: an ordinary door with a load: put it
/// down, unlatch, take it again, pass.
fn doorway_ordinary_loaded(cx: Cx<'_>, t: &Task, _: &Params) -> Outcome {
    let (robot, door, to) = doorway(t)?;
    let load = load_of(cx, robot);
    if load != Load::Nil && may_be(cx, door, DoorKind::Ordinary) {
        let Load::Object(object) = load else {
            return fail(cx, "holding another door");
        };
        cx.command(Command::Put { robot, object })?;
        cx.task(Task::Unlatch { robot, door })?;
        cx.command(Command::Take { robot, object })?;
        cx.command(Command::PassDoor { robot, door, to })
    } else {
        fail(cx, "not an ordinary door with a load")
    }
}

/// `MoveThroughDoorway_Method2(r2)`: a spring door with a load: `r2` puts
/// down what it carries, comes over, unlatches and holds the door; the
/// loaded robot passes; `r2` lets go.
fn doorway_spring_loaded(cx: Cx<'_>, t: &Task, p: &Params) -> Outcome {
    let (robot, door, to) = doorway(t)?;
    let Params::Helper(helper) = *p else { return wrong("Method2 needs a helper") };
    if !(load_of(cx, robot) != Load::Nil && may_be(cx, door, DoorKind::Spring)) {
        return fail(cx, "not a spring door with a load");
    }
    take_robot(cx, helper)?;
    match load_of(cx, helper) {
        Load::Nil => {}
        Load::Object(object) => cx.command(Command::Put { robot: helper, object })?,
        Load::Door => return fail(cx, "the helper holds a door"),
    }
    let here = cx.state().loc[robot.0 as usize];
    cx.task(Task::MoveTo { robot: helper, to: Target::Loc(here) })?;
    cx.task(Task::Unlatch { robot: helper, door })?;
    cx.command(Command::HoldDoor { robot: helper, door })?;
    cx.command(Command::PassDoor { robot, door, to })?;
    cx.command(Command::ReleaseDoor { robot: helper, door })?;
    free_robot(cx, helper);
    Ok(())
}

fn unlatch_args(t: &Task) -> Result<(Robot, Door), Fail> {
    match *t {
        Task::Unlatch { robot, door } => Ok((robot, door)),
        _ => Err(Fail::because("an unlatch method needs unlatch")),
    }
}

/// `Unlatch_Method1`: `unlatch1`.
fn unlatch1(cx: Cx<'_>, t: &Task, _: &Params) -> Outcome {
    let (robot, door) = unlatch_args(t)?;
    cx.command(Command::Unlatch1 { robot, door })
}

/// `Unlatch_Method2`: `unlatch2`.
fn unlatch2(cx: Cx<'_>, t: &Task, _: &Params) -> Outcome {
    let (robot, door) = unlatch_args(t)?;
    cx.command(Command::Unlatch2 { robot, door })
}

/// `collision(r)` (ours): list the helpers free now, then recover with them.
fn collision(cx: Cx<'_>, t: &Task, _: &Params) -> Outcome {
    let Task::Collision { robot } = *t else { return wrong("collision needs collision") };
    let helpers = free_helpers(cx, robot);
    cx.task(Task::Recover { robot, helpers })
}

/// `Recover_Method1(r, r2)`: `r2` comes over and helps.
fn recover(cx: Cx<'_>, t: &Task, p: &Params) -> Outcome {
    let Task::Recover { robot, .. } = *t else { return wrong("Recover_Method1 needs recover") };
    let Params::Helper(helper) = *p else { return wrong("Recover_Method1 needs a helper") };
    take_robot(cx, helper)?;
    let at = cx.state().loc[robot.0 as usize];
    cx.task(Task::MoveTo { robot: helper, to: Target::Loc(at) })?;
    cx.command(Command::HelpRobot { helper, robot })?;
    free_robot(cx, helper);
    Ok(())
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_collision_index_names_our_collision_method() {
        let m = super::methods();
        assert_eq!(m[super::COLLISION.0 as usize].name(), "collision");
        assert_eq!(m.len(), 10);
    }
}
