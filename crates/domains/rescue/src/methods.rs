//! The refinement methods, in the reference's order per task (RAE alone
//! takes the first): `moveTo` 4, 3, 2, 1; `rescue` 1, 2; `helpPerson` 2, 1;
//! `getSupplies` 2, 1; `survey` 1, 2; `getRobot` 1, 2; `adjustAltitude` 1, 2.
//!
//! No method has parameters or a precondition of its own: the reference
//! tests everything inside the bodies and gives up with its `fail` command
//! (which costs what a failed command costs), and so do these bodies.

use crate::domain::Rescue;
use crate::types::{
    lookup, Altitude, Camera, Command, Loc, LocStatus, Params, Person, PersonStatus, Robot,
    RobotKind, RobotStatus, Task,
};
use opmodel::{Context, Method, Outcome};

type Cx<'a> = dyn Context<Rescue> + 'a;

/// Every method, task by task, each task's in the reference's order.
pub fn all() -> Vec<Method<Rescue>> {
    let is_move = |t: &Task| matches!(t, Task::MoveTo { .. });
    let is_rescue = |t: &Task| matches!(t, Task::Rescue { .. });
    let is_help = |t: &Task| matches!(t, Task::HelpPerson { .. });
    let is_supplies = |t: &Task| matches!(t, Task::GetSupplies { .. });
    let is_survey = |t: &Task| matches!(t, Task::Survey { .. });
    let is_get_robot = |t: &Task| matches!(t, Task::GetRobot);
    let is_altitude = |t: &Task| matches!(t, Task::AdjustAltitude { .. });
    vec![
        Method::new("MoveTo_Method4", is_move, move_fly),
        Method::new("MoveTo_Method3", is_move, move_curved),
        Method::new("MoveTo_Method2", is_move, move_manhattan),
        Method::new("MoveTo_Method1", is_move, move_straight),
        Method::new("Rescue_Method1", is_rescue, rescue_self),
        Method::new("Rescue_Method2", is_rescue, rescue_by_other),
        Method::new("HelpPerson_Method2", is_help, help_clear_debris),
        Method::new("HelpPerson_Method1", is_help, help_injured),
        Method::new("GetSupplies_Method2", is_supplies, supplies_from_base),
        Method::new("GetSupplies_Method1", is_supplies, supplies_from_robot),
        Method::new("Survey_Method1", is_survey, survey_front),
        Method::new("Survey_Method2", is_survey, survey_bottom),
        Method::new("GetRobot_Method1", is_get_robot, get_nearest_free_robot),
        Method::new("GetRobot_Method2", is_get_robot, get_first_robot),
        Method::new("AdjustAltitude_Method1", is_altitude, go_low),
        Method::new("AdjustAltitude_Method2", is_altitude, go_high),
    ]
}

/// The robot and target of a `moveTo`.
fn move_args(task: &Task) -> (Robot, Loc) {
    match *task {
        Task::MoveTo { robot, to } => (robot, to),
        // `refines` admits only MoveTo tasks to these bodies.
        _ => unreachable!("a moveTo method refines only moveTo"),
    }
}

/// A wheeled move by `command` (built from the robot's position), a
/// `fail` for a drone, nothing if the robot is there already.
fn wheeled_move(cx: &mut Cx<'_>, task: &Task, command: fn(Robot, Loc, Loc) -> Command) -> Outcome {
    let (robot, to) = move_args(task);
    let at = cx.state().loc[robot.0 as usize];
    if at == to {
        return Ok(());
    }
    if cx.domain().map().kind(robot) == RobotKind::Wheeled {
        cx.command(command(robot, at, to))
    } else {
        cx.command(Command::Fail)
    }
}

fn move_straight(cx: &mut Cx<'_>, task: &Task, _: &Params) -> Outcome {
    wheeled_move(cx, task, |robot, from, to| Command::MoveEuclidean {
        robot,
        from,
        to,
        dist: from.euclidean(to),
    })
}

fn move_manhattan(cx: &mut Cx<'_>, task: &Task, _: &Params) -> Outcome {
    wheeled_move(cx, task, |robot, from, to| Command::MoveManhattan {
        robot,
        from,
        to,
        dist: from.manhattan(to),
    })
}

fn move_curved(cx: &mut Cx<'_>, task: &Task, _: &Params) -> Outcome {
    wheeled_move(cx, task, |robot, from, to| Command::MoveCurved {
        robot,
        from,
        to,
        dist: from.curved(to),
    })
}

fn move_fly(cx: &mut Cx<'_>, task: &Task, _: &Params) -> Outcome {
    let (robot, to) = move_args(task);
    let at = cx.state().loc[robot.0 as usize];
    if at == to {
        return Ok(());
    }
    if cx.domain().map().kind(robot) == RobotKind::Uav {
        cx.command(Command::Fly { robot, from: at, to })
    } else {
        cx.command(Command::Fail)
    }
}

/// The robot and person of a `rescue` or `helpPerson`.
fn person_args(task: &Task) -> (Robot, Person) {
    match *task {
        Task::Rescue { robot, person } | Task::HelpPerson { robot, person } => (robot, person),
        _ => unreachable!("rescue and helpPerson methods refine only those tasks"),
    }
}

fn rescue_self(cx: &mut Cx<'_>, task: &Task, _: &Params) -> Outcome {
    let (robot, person) = person_args(task);
    if cx.domain().map().kind(robot) == RobotKind::Uav {
        return cx.command(Command::Fail);
    }
    if cx.state().medicine[robot.0 as usize] == 0 {
        cx.task(Task::GetSupplies { robot })?;
    }
    cx.task(Task::HelpPerson { robot, person })
}

fn rescue_by_other(cx: &mut Cx<'_>, task: &Task, _: &Params) -> Outcome {
    let (robot, person) = person_args(task);
    if cx.domain().map().kind(robot) == RobotKind::Uav {
        cx.task(Task::GetRobot)?;
    }
    let Some(helper) = cx.state().new_robot else {
        return cx.command(Command::Fail);
    };
    if cx.state().medicine[helper.0 as usize] == 0 {
        cx.task(Task::GetSupplies { robot: helper })?;
    }
    cx.task(Task::HelpPerson { robot: helper, person })?;
    cx.state_mut().robot_status[helper.0 as usize] = RobotStatus::Free;
    Ok(())
}

fn help_injured(cx: &mut Cx<'_>, task: &Task, _: &Params) -> Outcome {
    let (robot, person) = person_args(task);
    let Some(to) = cx.domain().map().person_at(person) else {
        // Nowhere to go: the reference fails with a KeyError here.
        return cx.command(Command::Fail);
    };
    cx.task(Task::MoveTo { robot, to })?;
    cx.command(Command::InspectPerson { robot, person })?;
    if cx.state().person_status[person.0 as usize] == PersonStatus::Injured {
        cx.command(Command::GiveSupportToPerson { robot, person })
    } else {
        cx.command(Command::Fail)
    }
}

fn help_clear_debris(cx: &mut Cx<'_>, task: &Task, _: &Params) -> Outcome {
    let (robot, person) = person_args(task);
    let Some(to) = cx.domain().map().person_at(person) else {
        // Nowhere to go: the reference fails with a KeyError here.
        return cx.command(Command::Fail);
    };
    cx.task(Task::MoveTo { robot, to })?;
    let here = cx.state().loc[robot.0 as usize];
    cx.command(Command::InspectLocation { robot, at: here })?;
    if lookup(&cx.state().loc_status, here) == Some(LocStatus::HasDebri) {
        cx.command(Command::ClearLocation { robot, at: here })
    } else {
        check_real(cx, to)?;
        cx.command(Command::Fail)
    }
}

/// The reference's `CheckReal(l)`: if the person really at `l` is injured
/// or dead, or `l` still has debris, they could not be saved: `deadEnd`
/// marks them dead (and fails).
fn check_real(cx: &mut Cx<'_>, at: Loc) -> Outcome {
    let Some(person) = cx.domain().map().real_person_at(at) else {
        return Ok(());
    };
    let s = cx.state();
    let hurt =
        matches!(s.person_real[person.0 as usize], PersonStatus::Injured | PersonStatus::Dead);
    if hurt || lookup(&s.loc_real, at) == Some(LocStatus::HasDebri) {
        cx.command(Command::DeadEnd { person })?;
        cx.command(Command::Fail)?;
    }
    Ok(())
}

fn robot_arg(task: &Task) -> Robot {
    match *task {
        Task::GetSupplies { robot } | Task::AdjustAltitude { robot } => robot,
        Task::Survey { robot, .. } => robot,
        _ => unreachable!("these methods refine only tasks with one robot"),
    }
}

fn supplies_from_robot(cx: &mut Cx<'_>, task: &Task, _: &Params) -> Outcome {
    let robot = robot_arg(task);
    let here = cx.state().loc[robot.0 as usize];
    // The nearest wheeled robot with medicine, the first of equals (strict <).
    let mut best: Option<(Robot, f64)> = None;
    for &other in &cx.domain().map().wheeled {
        if cx.state().medicine[other.0 as usize] > 0 {
            let d = here.euclidean(cx.state().loc[other.0 as usize]);
            if best.is_none_or(|(_, b)| d < b) {
                best = Some((other, d));
            }
        }
    }
    match best {
        Some((giver, _)) => {
            let to = cx.state().loc[giver.0 as usize];
            cx.task(Task::MoveTo { robot, to })?;
            cx.command(Command::Transfer { from: giver, to: robot })
        }
        None => cx.command(Command::Fail),
    }
}

fn supplies_from_base(cx: &mut Cx<'_>, task: &Task, _: &Params) -> Outcome {
    let robot = robot_arg(task);
    cx.task(Task::MoveTo { robot, to: Loc::BASE })?;
    cx.command(Command::ReplenishSupplies { robot })
}

/// Both survey methods: the drone adjusts its altitude, takes a picture
/// with `camera`, rescues whoever it saw, then `CheckReal`.
fn survey_with(cx: &mut Cx<'_>, task: &Task, camera: Camera) -> Outcome {
    let (robot, at) = match *task {
        Task::Survey { robot, at } => (robot, at),
        _ => unreachable!("survey methods refine only survey"),
    };
    if cx.domain().map().kind(robot) != RobotKind::Uav {
        cx.command(Command::Fail)?;
    }
    cx.task(Task::AdjustAltitude { robot })?;
    cx.command(Command::CaptureImage { robot, camera, at })?;
    let seen = cx.state().image[robot.0 as usize].and_then(|i| i.person);
    if let Some(person) = seen {
        cx.task(Task::Rescue { robot, person })?;
    }
    check_real(cx, at)
}

fn survey_front(cx: &mut Cx<'_>, task: &Task, _: &Params) -> Outcome {
    survey_with(cx, task, Camera::Front)
}

fn survey_bottom(cx: &mut Cx<'_>, task: &Task, _: &Params) -> Outcome {
    survey_with(cx, task, Camera::Bottom)
}

fn get_nearest_free_robot(cx: &mut Cx<'_>, _: &Task, _: &Params) -> Outcome {
    // The free wheeled robot nearest the base, the first of equals.
    let mut best: Option<(Robot, f64)> = None;
    for &r in &cx.domain().map().wheeled {
        if cx.state().robot_status[r.0 as usize] == RobotStatus::Free {
            let d = cx.state().loc[r.0 as usize].euclidean(Loc::BASE);
            if best.is_none_or(|(_, b)| d < b) {
                best = Some((r, d));
            }
        }
    }
    match best {
        Some((r, _)) => {
            let s = cx.state_mut();
            s.robot_status[r.0 as usize] = RobotStatus::Busy;
            s.new_robot = Some(r);
            Ok(())
        }
        None => cx.command(Command::Fail),
    }
}

fn get_first_robot(cx: &mut Cx<'_>, _: &Task, _: &Params) -> Outcome {
    let Some(&r) = cx.domain().map().wheeled.first() else {
        // The reference indexes an empty list here and crashes; give up.
        return cx.command(Command::Fail);
    };
    let s = cx.state_mut();
    s.new_robot = Some(r);
    s.robot_status[r.0 as usize] = RobotStatus::Busy;
    Ok(())
}

fn go_low(cx: &mut Cx<'_>, task: &Task, _: &Params) -> Outcome {
    let robot = robot_arg(task);
    if cx.state().altitude[robot.0 as usize] == Some(Altitude::High) {
        cx.command(Command::ChangeAltitude { robot, to: Altitude::Low })?;
    }
    Ok(())
}

fn go_high(cx: &mut Cx<'_>, task: &Task, _: &Params) -> Outcome {
    let robot = robot_arg(task);
    if cx.state().altitude[robot.0 as usize] == Some(Altitude::Low) {
        cx.command(Command::ChangeAltitude { robot, to: Altitude::High })?;
    }
    Ok(())
}
