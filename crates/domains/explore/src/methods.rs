//! The tasks and the refinement methods, in the reference's declaration
//! order (`alg.declare_methods` in `domain_explore.py`). The reference's
//! methods have no preconditions: each one checks the state in its body and
//! runs `fail()` when it does not apply, which is a command (booked as a
//! failed one) here too.

use crate::ids::{Activity, Loc, Robot, Where};
use crate::state::Command;
use crate::Explore;
use opmodel::{Context, Fail, Method, Outcome};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// Tasks and the one event (the reference's `declare_task` list).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Task {
    /// `doActivities(r, actList)`: do each activity at its location, keep the data.
    /// (Shared, not owned: the planner copies tasks in every rollout, and a
    /// list's copy would allocate.)
    DoActivities { robot: Robot, activities: Arc<[(Activity, Loc)]> },
    /// `explore(r, activity, l)`.
    Explore { robot: Robot, activity: Activity, at: Loc },
    /// `getEquipment(r, activity)`.
    GetEquipment { robot: Robot, activity: Activity },
    /// `moveTo(r, l)` on the ground.
    MoveTo { robot: Robot, to: Loc },
    /// `flyTo(r, l)`.
    FlyTo { robot: Robot, to: Loc },
    /// `recharge(r)` at the charger `c1`.
    Recharge { robot: Robot },
    /// `depositData(r)`: bring its data to the base.
    DepositData { robot: Robot },
    /// `handleEmergency(r, l)`: deal with an alien at `l`.
    HandleEmergency { robot: Robot, at: Loc },
    /// The event `alienSpotted(l)`: the reference's environment prints it
    /// and changes nothing; its one method does nothing either.
    AlienSpotted { at: Loc },
}

/// No method of this domain has parameters of its own.
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Params {
    /// None.
    #[default]
    None,
}

type Body = fn(&mut dyn Context<Explore>, &Task, &Params) -> Outcome;

fn method(name: &'static str, refines: fn(&Task) -> bool, body: Body) -> Method<Explore> {
    Method::new(name, refines, body)
}

/// The methods, task by task in the reference's order.
pub fn all() -> Vec<Method<Explore>> {
    use Task as T;
    vec![
        method("Explore_Method1", |t| matches!(t, T::Explore { .. }), explore),
        method("GetEquipment_Method1", |t| matches!(t, T::GetEquipment { .. }), get_equipment_1),
        method("GetEquipment_Method2", |t| matches!(t, T::GetEquipment { .. }), get_equipment_2),
        method("GetEquipment_Method3", |t| matches!(t, T::GetEquipment { .. }), get_equipment_3),
        method("MoveTo_Method1", |t| matches!(t, T::MoveTo { .. }), move_to),
        method("FlyTo_Method1", |t| matches!(t, T::FlyTo { .. }), fly_to_1),
        method("FlyTo_Method2", |t| matches!(t, T::FlyTo { .. }), fly_to_2),
        method("Recharge_Method1", |t| matches!(t, T::Recharge { .. }), recharge_1),
        method("Recharge_Method2", |t| matches!(t, T::Recharge { .. }), recharge_2),
        method("DepositData_Method1", |t| matches!(t, T::DepositData { .. }), deposit_1),
        method("DepositData_Method2", |t| matches!(t, T::DepositData { .. }), deposit_2),
        method("DoActivities_Method1", |t| matches!(t, T::DoActivities { .. }), activities_1),
        method("DoActivities_Method2", |t| matches!(t, T::DoActivities { .. }), activities_2),
        method("DoActivities_Method3", |t| matches!(t, T::DoActivities { .. }), activities_3),
        // The reference declares Method2 first, then Method1, then Method3.
        method("HandleEmergency_Method2", |t| matches!(t, T::HandleEmergency { .. }), emergency_2),
        method("HandleEmergency_Method1", |t| matches!(t, T::HandleEmergency { .. }), emergency_1),
        method("HandleEmergency_Method3", |t| matches!(t, T::HandleEmergency { .. }), emergency_3),
        method("AlienSpotted", |t| matches!(t, T::AlienSpotted { .. }), |_, _, _| Ok(())),
    ]
}

fn wrong(t: &Task) -> Fail {
    Fail::because(format!("a method was given the wrong task {t:?}"))
}

/// `fail()`: the reference's methods fail by running this command.
fn fail(cx: &mut dyn Context<Explore>) -> Outcome {
    cx.command(Command::Fail)
}

/// `Explore_Method1`: get the equipment, go there, do the activity.
fn explore(cx: &mut dyn Context<Explore>, t: &Task, _: &Params) -> Outcome {
    let Task::Explore { robot, activity, at } = *t else { return Err(wrong(t)) };
    cx.task(Task::GetEquipment { robot, activity })?;
    cx.task(Task::MoveTo { robot, to: at })?;
    cx.command(Command::Perform { robot, activity, at })
}

/// The robot and the equipment an activity needs, for `getEquipment`.
fn equipment_task(
    cx: &mut dyn Context<Explore>,
    t: &Task,
) -> Result<(Robot, Option<crate::ids::Thing>), Fail> {
    let Task::GetEquipment { robot, activity } = *t else { return Err(wrong(t)) };
    Ok((robot, cx.domain().terrain().equipment[activity.index()]))
}

/// `GetEquipment_Method1`: the equipment lies somewhere and the robot is
/// not carrying it: go there and take it.
fn get_equipment_1(cx: &mut dyn Context<Explore>, t: &Task, _: &Params) -> Outcome {
    let (robot, Some(e)) = equipment_task(cx, t)? else { return fail(cx) };
    match cx.state().pos(e) {
        Where::At(l) if cx.state().bot(robot).load != Some(e) => {
            cx.task(Task::MoveTo { robot, to: l })?;
            cx.command(Command::Take { robot, thing: e })
        }
        _ => fail(cx),
    }
}

/// `GetEquipment_Method2`: as Method1, putting down what the robot
/// carries first (failing when it carries nothing).
fn get_equipment_2(cx: &mut dyn Context<Explore>, t: &Task, _: &Params) -> Outcome {
    let (robot, Some(e)) = equipment_task(cx, t)? else { return fail(cx) };
    match cx.state().pos(e) {
        Where::At(l) if cx.state().bot(robot).load != Some(e) => {
            cx.task(Task::MoveTo { robot, to: l })?;
            match cx.state().bot(robot).load {
                Some(o) => cx.command(Command::Put { robot, thing: o })?,
                None => fail(cx)?,
            }
            cx.command(Command::Take { robot, thing: e })
        }
        _ => fail(cx),
    }
}

/// `GetEquipment_Method3`: another robot has the equipment: go to it, put
/// down what this robot carries, have the other put the equipment down,
/// take it.
fn get_equipment_3(cx: &mut dyn Context<Explore>, t: &Task, _: &Params) -> Outcome {
    let (robot, Some(e)) = equipment_task(cx, t)? else { return fail(cx) };
    if cx.state().bot(robot).load == Some(e) {
        return fail(cx);
    }
    let Where::With(other) = cx.state().pos(e) else { return fail(cx) };
    let there = cx.state().bot(other).at;
    cx.task(Task::MoveTo { robot, to: there })?;
    if let Some(x) = cx.state().bot(robot).load {
        cx.command(Command::Put { robot, thing: x })?;
    }
    cx.command(Command::Put { robot: other, thing: e })?;
    cx.command(Command::Take { robot, thing: e })
}

/// `MoveTo_Method1`: follow the reference's shortest path edge by edge.
fn move_to(cx: &mut dyn Context<Explore>, t: &Task, _: &Params) -> Outcome {
    let Task::MoveTo { robot, to } = *t else { return Err(wrong(t)) };
    let from = cx.state().bot(robot).at;
    // An unreachable target stops the reference with an error; here the
    // method fails.
    let Some(steps) = cx.domain().terrain().route(from, to).map(<[Loc]>::len) else {
        return fail(cx);
    };
    let mut here = from;
    // By index: the route borrows the domain, which `cx.command` needs
    // mutably, and a copy of it would allocate in every rollout.
    for i in 0..steps {
        let Some(&next) = cx.domain().terrain().route(from, to).and_then(|r| r.get(i)) else {
            return fail(cx);
        };
        cx.command(Command::Move { robot, from: here, to: next })?;
        if cx.state().bot(robot).at != next {
            return fail(cx);
        }
        here = next;
    }
    Ok(())
}

/// `FlyTo_Method1`: the UAV flies there.
fn fly_to_1(cx: &mut dyn Context<Explore>, t: &Task, _: &Params) -> Outcome {
    let Task::FlyTo { robot, to } = *t else { return Err(wrong(t)) };
    if !cx.domain().terrain().is_uav(robot) {
        return fail(cx);
    }
    let from = cx.state().bot(robot).at;
    cx.command(Command::Fly { robot, from, to })
}

/// `FlyTo_Method2`: the UAV recharges first, then flies.
fn fly_to_2(cx: &mut dyn Context<Explore>, t: &Task, _: &Params) -> Outcome {
    let Task::FlyTo { robot, to } = *t else { return Err(wrong(t)) };
    if !cx.domain().terrain().is_uav(robot) {
        return fail(cx);
    }
    cx.task(Task::Recharge { robot })?;
    let from = cx.state().bot(robot).at;
    cx.command(Command::Fly { robot, from, to })
}

/// The two recharge methods: go to the charger `c1` if it is neither here
/// nor carried (failing if the battery cannot get there), charge, and with
/// `keep` take the charger along.
fn recharge(cx: &mut dyn Context<Explore>, t: &Task, keep: bool) -> Outcome {
    let Task::Recharge { robot } = *t else { return Err(wrong(t)) };
    let Some(c) = cx.domain().terrain().charger else { return fail(cx) };
    let here = cx.state().bot(robot).at;
    let pos = cx.state().pos(c);
    if pos != Where::At(here) && pos != Where::With(robot) {
        let there = cx.state().place_of(c);
        let reach = cx.domain().terrain().distance(here, there);
        match reach {
            Some(d) if cx.state().bot(robot).charge >= d => {
                cx.task(Task::MoveTo { robot, to: there })?;
            }
            _ => return fail(cx),
        }
    }
    cx.command(Command::Charge { robot, charger: c })?;
    if keep {
        cx.command(Command::Take { robot, thing: c })?;
    }
    Ok(())
}

/// `Recharge_Method1`: charge.
fn recharge_1(cx: &mut dyn Context<Explore>, t: &Task, _: &Params) -> Outcome {
    recharge(cx, t, false)
}

/// `Recharge_Method2`: charge, then take the charger along.
fn recharge_2(cx: &mut dyn Context<Explore>, t: &Task, _: &Params) -> Outcome {
    recharge(cx, t, true)
}

/// `DepositData_Method1`: drive to the base and deposit.
fn deposit_1(cx: &mut dyn Context<Explore>, t: &Task, _: &Params) -> Outcome {
    let Task::DepositData { robot } = *t else { return Err(wrong(t)) };
    let Some(base) = cx.domain().terrain().base else { return fail(cx) };
    if cx.state().bot(robot).data == 0 {
        return fail(cx);
    }
    cx.task(Task::MoveTo { robot, to: base })?;
    cx.command(Command::Deposit { robot })
}

/// `DepositData_Method2`: the UAV flies over, takes the data, flies it to
/// the base and deposits it.
fn deposit_2(cx: &mut dyn Context<Explore>, t: &Task, _: &Params) -> Outcome {
    let Task::DepositData { robot } = *t else { return Err(wrong(t)) };
    let (Some(base), Some(uav)) = (cx.domain().terrain().base, cx.domain().terrain().uav) else {
        return fail(cx);
    };
    if cx.state().bot(robot).data == 0 {
        return fail(cx);
    }
    if robot != uav {
        let there = cx.state().bot(robot).at;
        cx.task(Task::FlyTo { robot: uav, to: there })?;
        cx.command(Command::TransferData { from: robot, to: uav })?;
    }
    cx.task(Task::FlyTo { robot: uav, to: base })?;
    cx.command(Command::Deposit { robot: uav })
}

/// A `doActivities` list: each activity with its location.
type Activities<'a> = &'a [(Activity, Loc)];

fn activities(t: &Task) -> Result<(Robot, Activities<'_>), Fail> {
    match t {
        Task::DoActivities { robot, activities } => Ok((*robot, activities)),
        _ => Err(wrong(t)),
    }
}

/// `DoActivities_Method1`: every activity, then deposit the data.
fn activities_1(cx: &mut dyn Context<Explore>, t: &Task, _: &Params) -> Outcome {
    let (robot, acts) = activities(t)?;
    for &(activity, at) in acts {
        cx.task(Task::Explore { robot, activity, at })?;
    }
    cx.task(Task::DepositData { robot })
}

/// `DoActivities_Method2`: recharge after each activity, deposit at the end.
fn activities_2(cx: &mut dyn Context<Explore>, t: &Task, _: &Params) -> Outcome {
    let (robot, acts) = activities(t)?;
    for &(activity, at) in acts {
        cx.task(Task::Explore { robot, activity, at })?;
        cx.task(Task::Recharge { robot })?;
    }
    cx.task(Task::DepositData { robot })
}

/// `DoActivities_Method3`: deposit and recharge after each activity.
fn activities_3(cx: &mut dyn Context<Explore>, t: &Task, _: &Params) -> Outcome {
    let (robot, acts) = activities(t)?;
    for &(activity, at) in acts {
        cx.task(Task::Explore { robot, activity, at })?;
        cx.task(Task::DepositData { robot })?;
        cx.task(Task::Recharge { robot })?;
    }
    Ok(())
}

fn emergency(t: &Task) -> Result<(Robot, Loc), Fail> {
    match *t {
        Task::HandleEmergency { robot, at } => Ok((robot, at)),
        _ => Err(wrong(t)),
    }
}

/// `HandleEmergency_Method2`: drive there, handle the alien.
fn emergency_2(cx: &mut dyn Context<Explore>, t: &Task, _: &Params) -> Outcome {
    let (robot, at) = emergency(t)?;
    cx.task(Task::MoveTo { robot, to: at })?;
    cx.command(Command::HandleAlien { robot, at })
}

/// `HandleEmergency_Method1`: recharge, drive there, handle the alien.
fn emergency_1(cx: &mut dyn Context<Explore>, t: &Task, _: &Params) -> Outcome {
    let (robot, at) = emergency(t)?;
    cx.task(Task::Recharge { robot })?;
    cx.task(Task::MoveTo { robot, to: at })?;
    cx.command(Command::HandleAlien { robot, at })
}

/// `HandleEmergency_Method3`: fly there (the UAV only), handle the alien.
fn emergency_3(cx: &mut dyn Context<Explore>, t: &Task, _: &Params) -> Outcome {
    let (robot, at) = emergency(t)?;
    cx.task(Task::FlyTo { robot, to: at })?;
    cx.command(Command::HandleAlien { robot, at })
}

impl Task {
    /// The task's variant, numbered in declaration order: the planner's
    /// task class and the features' one-hot column.
    pub fn variant(&self) -> u16 {
        match self {
            Task::DoActivities { .. } => 0,
            Task::Explore { .. } => 1,
            Task::GetEquipment { .. } => 2,
            Task::MoveTo { .. } => 3,
            Task::FlyTo { .. } => 4,
            Task::Recharge { .. } => 5,
            Task::DepositData { .. } => 6,
            Task::HandleEmergency { .. } => 7,
            Task::AlienSpotted { .. } => 8,
        }
    }
}
