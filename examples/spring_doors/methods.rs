//! The spring-door refinement methods: [`SpringDoors::new`] builds them
//! (task, params, pre) and their bodies follow.

use std::sync::Arc;

use opmodel::{Context, Fail, Method, Outcome};

use super::{
    Command, Kind, Layout, Load, Loc, Model, Params, Place, Robot, SpringDoors, State, Status,
    Task, Technique,
};

/// How often a body tries a failed drive along a passage before giving up
/// (ours).
const MOVE_TRIES: usize = 3;

impl SpringDoors {
    /// The domain for `layout`, with the estimates `model`.
    ///
    /// | task          | method               | params        | pre                                        |
    /// |---------------|----------------------|---------------|--------------------------------------------|
    /// | `Fetch`       | `fetch`              |               | the object is not at its goal              |
    /// | `MoveTo`      | `already_there`      |               | the robot is there                         |
    /// | `MoveTo`      | `via`                | every route   | the robot's arm is not holding a door      |
    /// | `Doorway`     | `open_and_pass`      |               | arm free, door not known spring            |
    /// | `Doorway`     | `hold_and_pass`      |               | arm free, door not known ordinary          |
    /// | `Doorway`     | `set_down_and_open`  |               | carrying, door not known spring            |
    /// | `Doorway`     | `helper_holds`       | other robots  | carrying, door not known ordinary, helper not holding a door |
    /// | `Unlatch`     | `unlatch`            | technique     | arm free, door here and closed; retried once |
    ///
    /// The doorway methods are in the published order (ordinary-free,
    /// spring-free, ordinary-loaded, spring-loaded): with every door
    /// unknown, the first-instance actor tries "it is an ordinary door"
    /// first and learns the hard way.
    pub fn new(layout: Layout, model: Model) -> SpringDoors {
        let layout = Arc::new(layout);
        let model = Arc::new(model);
        let (l1, l2, l3, m1) = (layout.clone(), layout.clone(), layout.clone(), model.clone());
        let methods: Vec<Method<SpringDoors>> = vec![
            Method::new("fetch", |t| matches!(t, Task::Fetch { .. }), fetch).pre(|t, _, s| {
                let Task::Fetch { item, .. } = t else { return false };
                s.item(*item).at != Place::In(s.item(*item).goal)
            }),
            Method::new("already_there", is_move_to, already_there)
                .pre(|t, _, s| matches!(t, Task::MoveTo { robot, to } if s.bot(*robot).at == *to)),
            Method::new("via", is_move_to, via)
                .params(move |t, s, out| {
                    if let Task::MoveTo { robot, to } = t {
                        let from = s.bot(*robot).at;
                        out.extend(l1.routes(&m1, from, *to).into_iter().map(Params::Route));
                    }
                })
                .pre(|t, p, s| match (t, p) {
                    (Task::MoveTo { robot, .. }, Params::Route(_)) => {
                        !matches!(s.bot(*robot).load, Load::Holding(_))
                    }
                    _ => false,
                }),
            Method::new("open_and_pass", is_doorway, open_and_pass)
                .pre(move |t, _, s| doorway_pre(&l2, t, s, false, Kind::Spring)),
            Method::new("hold_and_pass", is_doorway, hold_and_pass)
                .pre(move |t, _, s| doorway_pre(&l3, t, s, false, Kind::Ordinary)),
            Method::new("set_down_and_open", is_doorway, set_down_and_open).pre({
                let l = layout.clone();
                move |t, _, s| doorway_pre(&l, t, s, true, Kind::Spring)
            }),
            Method::new("helper_holds", is_doorway, helper_holds)
                .params(|t, s, out| {
                    if let Task::Doorway { robot, .. } = t {
                        let others = (0..s.robots.len() as u8).map(Robot).filter(|h| h != robot);
                        out.extend(others.map(Params::Helper));
                    }
                })
                .pre({
                    let l = layout.clone();
                    move |t, p, s| {
                        let Params::Helper(h) = p else { return false };
                        doorway_pre(&l, t, s, true, Kind::Ordinary)
                            && !matches!(s.bot(*h).load, Load::Holding(_))
                    }
                }),
            Method::new("unlatch", |t| matches!(t, Task::Unlatch { .. }), unlatch)
                .params(|_, _, out| {
                    out.extend([Technique::Handle, Technique::Shove].map(Params::Technique))
                })
                .pre({
                    let l = layout.clone();
                    move |t, _, s| {
                        let Task::Unlatch { robot, door } = *t else { return false };
                        let b = s.bot(robot);
                        b.load == Load::Free
                            && l.through(door, b.at).is_some()
                            && s.door(door).status == Status::Closed
                    }
                })
                .retries(1),
        ];
        SpringDoors { layout, model, methods }
    }
}

/// `already_there`: nothing to do.
fn already_there(_: &mut dyn Context<SpringDoors>, _: &Task, _: &Params) -> Outcome {
    Ok(())
}

fn is_move_to(t: &Task) -> bool {
    matches!(t, Task::MoveTo { .. })
}
fn is_doorway(t: &Task) -> bool {
    matches!(t, Task::Doorway { .. })
}

/// A doorway method applies: the robot is at the door, its arm carries
/// (`loaded`) or is free, and the door is not known to be `not`.
fn doorway_pre(l: &Layout, t: &Task, s: &State, loaded: bool, not: Kind) -> bool {
    let Task::Doorway { robot, door, to } = *t else { return false };
    let b = s.bot(robot);
    let arm_ok = match b.load {
        Load::Free => !loaded,
        Load::Carrying(_) => loaded,
        Load::Holding(_) => false,
    };
    arm_ok && l.through(door, b.at) == Some(to) && s.door(door).kind != not
}

/// `fetch`: go to the object, take it, bring it to its goal, put it down.
fn fetch(cx: &mut dyn Context<SpringDoors>, t: &Task, _: &Params) -> Outcome {
    let Task::Fetch { robot, item } = *t else { return Err(Fail::because("fetch needs Fetch")) };
    let it = cx.state().item(item).clone();
    match it.at {
        Place::With(r) if r == robot => {}
        Place::With(_) => return Err(Fail::because("another robot has it")),
        Place::In(room) => {
            if cx.state().bot(robot).load != Load::Free {
                return Err(Fail::because("the arm is busy"));
            }
            cx.task(Task::MoveTo { robot, to: room })?;
            cx.command(Command::Take { robot, item })?;
        }
    }
    cx.task(Task::MoveTo { robot, to: it.goal })?;
    cx.command(Command::Put { robot, item })
}

/// `via(route)`: room by room, driving along open passages (a failed
/// drive is tried again, up to [`MOVE_TRIES`] times) and crossing doors
/// with the `Doorway` task.
fn via(cx: &mut dyn Context<SpringDoors>, t: &Task, p: &Params) -> Outcome {
    let (Task::MoveTo { robot, .. }, Params::Route(route)) = (t, p) else {
        return Err(Fail::because("via needs MoveTo and a route"));
    };
    let robot = *robot;
    for &next in route {
        let at = cx.state().bot(robot).at;
        match cx.domain().layout().edge(at, next) {
            Some(Some(door)) => cx.task(Task::Doorway { robot, door, to: next })?,
            Some(None) => {
                let mut moved = false;
                for _ in 0..MOVE_TRIES {
                    if cx.command(Command::Move { robot, to: next }).is_ok() {
                        moved = true;
                        break;
                    }
                }
                if !moved {
                    return Err(Fail::because("the drive kept failing"));
                }
            }
            None => return Err(Fail::because("the route left the map")),
        }
        if cx.state().bot(robot).at != next {
            return Err(Fail::because("not where the route says"));
        }
    }
    Ok(())
}

fn doorway(t: &Task) -> Result<(Robot, super::DoorId, Loc), Fail> {
    match *t {
        Task::Doorway { robot, door, to } => Ok((robot, door, to)),
        _ => Err(Fail::because("a doorway method needs Doorway")),
    }
}

/// Unlatch the door unless it is open already.
fn open(cx: &mut dyn Context<SpringDoors>, robot: Robot, door: super::DoorId) -> Outcome {
    if cx.state().door(door).status == Status::Closed {
        cx.task(Task::Unlatch { robot, door })?;
    }
    Ok(())
}

/// `open_and_pass`: an ordinary door, empty-handed: unlatch, go through.
fn open_and_pass(cx: &mut dyn Context<SpringDoors>, t: &Task, _: &Params) -> Outcome {
    let (robot, door, to) = doorway(t)?;
    open(cx, robot, door)?;
    cx.command(Command::Pass { robot, door, to })
}

/// `hold_and_pass`: a spring door, empty-handed: unlatch, hold it, go
/// through holding it, let go on the other side.
fn hold_and_pass(cx: &mut dyn Context<SpringDoors>, t: &Task, _: &Params) -> Outcome {
    let (robot, door, to) = doorway(t)?;
    open(cx, robot, door)?;
    cx.command(Command::Hold { robot, door })?;
    let passed = cx.command(Command::Pass { robot, door, to });
    cx.command(Command::Release { robot, door })?;
    passed
}

/// `set_down_and_open`: an ordinary door with a load: put it down, unlatch,
/// take it again, go through.
fn set_down_and_open(cx: &mut dyn Context<SpringDoors>, t: &Task, _: &Params) -> Outcome {
    let (robot, door, to) = doorway(t)?;
    if cx.state().door(door).status == Status::Closed {
        let Load::Carrying(item) = cx.state().bot(robot).load else {
            return Err(Fail::because("not carrying"));
        };
        cx.command(Command::Put { robot, item })?;
        cx.task(Task::Unlatch { robot, door })?;
        cx.command(Command::Take { robot, item })?;
    }
    cx.command(Command::Pass { robot, door, to })
}

/// `helper_holds(h)`: a spring door with a load: robot `h` puts down what
/// it carries, comes over, unlatches and holds the door; the loaded robot
/// goes through; `h` lets go.
fn helper_holds(cx: &mut dyn Context<SpringDoors>, t: &Task, p: &Params) -> Outcome {
    let (robot, door, to) = doorway(t)?;
    let Params::Helper(h) = *p else { return Err(Fail::because("helper_holds needs a helper")) };
    if let Load::Carrying(other) = cx.state().bot(h).load {
        cx.command(Command::Put { robot: h, item: other })?;
    }
    let here = cx.state().bot(robot).at;
    cx.task(Task::MoveTo { robot: h, to: here })?;
    open(cx, h, door)?;
    cx.command(Command::Hold { robot: h, door })?;
    let passed = cx.command(Command::Pass { robot, door, to });
    cx.command(Command::Release { robot: h, door })?;
    passed
}

/// `unlatch(how)`.
fn unlatch(cx: &mut dyn Context<SpringDoors>, t: &Task, p: &Params) -> Outcome {
    let (Task::Unlatch { robot, door }, Params::Technique(how)) = (t, p) else {
        return Err(Fail::because("unlatch needs Unlatch and a technique"));
    };
    cx.command(Command::Unlatch { robot: *robot, door: *door, how: *how })
}
