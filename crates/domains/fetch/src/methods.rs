//! The reference's refinement methods, in its order (`declare_methods`), in
//! our words. None has a precondition or parameters: every method of a task
//! is a candidate, and the actor tries each once (the reference pops a
//! tried candidate and never retries it).

use crate::domain::{Clock, Fetch};
use crate::types::{Command, FailWhy, Loc, Pos, Robot, Task, Thing};
use opmodel::{Context, Fail, Method, Outcome};

type Cx<'a> = dyn Context<Fetch> + 'a;

/// The methods, task by task in the reference's declaration order.
pub fn all() -> Vec<Method<Fetch>> {
    let fetch = |t: &Task| matches!(t, Task::Fetch { .. });
    let search = |t: &Task| matches!(t, Task::Search { .. });
    let recharge = |t: &Task| matches!(t, Task::Recharge { .. });
    vec![
        Method::new("Search_Method1", search, |cx, t, _| search_body(cx, t, false)),
        Method::new("Search_Method2", search, |cx, t, _| search_body(cx, t, true)),
        Method::new("Fetch_Method1", fetch, |cx, t, _| fetch_body(cx, t, false)),
        Method::new("Fetch_Method2", fetch, |cx, t, _| fetch_body(cx, t, true)),
        Method::new("Recharge_Method1", recharge, |cx, t, _| recharge_body(cx, t, GiveBack::Yes)),
        Method::new("Recharge_Method2", recharge, |cx, t, _| recharge_body(cx, t, GiveBack::No)),
        Method::new("Recharge_Method3", recharge, |cx, t, _| {
            recharge_body(cx, t, GiveBack::TakeAlong)
        }),
        Method::new("MoveTo_Method1", |t| matches!(t, Task::MoveTo { .. }), move_to),
        Method::new("Emergency_Method1", |t| matches!(t, Task::Emergency { .. }), emergency),
        Method::new(
            "NonEmergencyMove_Method1",
            |t| matches!(t, Task::NonEmergencyMove { .. }),
            non_emergency_move,
        ),
    ]
}

/// The robot and thing of a fetch or search task (the runner only gives a
/// body the tasks its method refines).
fn robot_and_thing(t: &Task) -> (Robot, Thing) {
    match *t {
        Task::Fetch { r, o } | Task::Search { r, o } | Task::Recharge { r, c: o } => (r, o),
        _ => unreachable!("refined only by fetch, search and recharge methods"),
    }
}

/// The start of a method body: on the reference's step clock, one turn of
/// its round-robin (see [`crate::Clock::Steps`]); on ours, nothing.
fn begin(cx: &mut Cx) -> Outcome {
    match cx.domain().clock {
        Clock::Steps => cx.command(Command::Step),
        Clock::Seconds => Ok(()),
    }
}

/// Run a command; on the reference's step clock, then wait for the stack's
/// next turn (the reference answers a command at the next round, and its
/// effects are seen by the other stacks at once: the world answers in no
/// time, and the [`Command::Step`] after it takes the tick).
fn command(cx: &mut Cx, c: Command) -> Outcome {
    let done = cx.command(c);
    match (&done, cx.domain().clock) {
        (Err(f), _) if f.is_abort() => done,
        (_, Clock::Steps) => {
            cx.command(Command::Step)?;
            done
        }
        (_, Clock::Seconds) => done,
    }
}

/// The charger the reference's methods name (`'c1'`).
fn charger(cx: &Cx) -> Thing {
    cx.domain().problem.charger
}

/// The location a task moves to, where the reference would pass a robot's
/// name or `UNK` on to `moveTo` and crash on it; ours fails the body.
fn location_of(pos: Pos) -> Result<Loc, Fail> {
    match pos {
        Pos::At(l) => Ok(l),
        Pos::With(_) => Err(Fail::because("moveTo a robot: the reference raises KeyError here")),
        Pos::Unknown => {
            Err(Fail::because("moveTo an unknown position: the reference raises KeyError here"))
        }
    }
}

/// Put down whatever `r` carries, then take `o` (the end of a search or fetch).
fn put_down_and_take(cx: &mut Cx, r: Robot, o: Thing) -> Outcome {
    if let Some(load) = cx.state().robot(r).load {
        command(cx, Command::Put { r, o: load })?;
    }
    command(cx, Command::Take { r, o })
}

/// Search_Method1 (`recharge_first` false) and Search_Method2 (true): if `o`
/// is not located yet, go to the first unviewed location (recharging at c1
/// first in Method2), perceive it, and take `o` if it is there; otherwise
/// search on. With every location viewed, fail.
fn search_body(cx: &mut Cx, t: &Task, recharge_first: bool) -> Outcome {
    begin(cx)?;
    let (r, o) = robot_and_thing(t);
    if cx.state().pos(o) != Pos::Unknown {
        return Ok(()); // "Position of o is already known": nothing to do.
    }
    let first_unviewed = cx.state().viewed.iter().position(|v| !v);
    let Some(li) = first_unviewed else {
        return command(cx, Command::Fail(FailWhy::NotFound));
    };
    let l = cx.domain().problem.map.locations[li];
    if recharge_first {
        let c = charger(cx);
        cx.task(Task::Recharge { r, c })?;
    }
    cx.task(Task::MoveTo { r, l })?;
    command(cx, Command::Perceive { l })?;
    if cx.state().pos(o) == Pos::At(l) {
        put_down_and_take(cx, r, o)
    } else {
        cx.task(Task::Search { r, o })
    }
}

/// Fetch_Method1 (`recharge_first` false) and Fetch_Method2 (true): search
/// for `o` if its position is unknown; else go there (recharging at c1 first
/// in Method2), put down any load, and take it.
fn fetch_body(cx: &mut Cx, t: &Task, recharge_first: bool) -> Outcome {
    begin(cx)?;
    let (r, o) = robot_and_thing(t);
    let pos_o = cx.state().pos(o);
    if pos_o == Pos::Unknown {
        return cx.task(Task::Search { r, o });
    }
    if Pos::At(cx.state().robot(r).loc) != pos_o {
        let l = location_of(pos_o)?;
        if recharge_first {
            let c = charger(cx);
            cx.task(Task::Recharge { r, c })?;
        }
        cx.task(Task::MoveTo { r, l })?;
    }
    put_down_and_take(cx, r, o)
}

/// What a recharge does with the charger afterwards.
#[derive(Clone, Copy, PartialEq)]
enum GiveBack {
    /// Method1: the robot that carried it takes it back.
    Yes,
    /// Method2: it stays where it is.
    No,
    /// Method3: the charged robot takes it along.
    TakeAlong,
}

/// Recharge_Method1..3: go to charger `c` (if another robot carries it, that
/// robot puts it down first), charge, then what `give_back` says.
fn recharge_body(cx: &mut Cx, t: &Task, give_back: GiveBack) -> Outcome {
    begin(cx)?;
    let (r, c) = robot_and_thing(t);
    let mut carrier = None;
    let pos_c = cx.state().pos(c);
    if Pos::At(cx.state().robot(r).loc) != pos_c && pos_c != Pos::With(r) {
        match pos_c {
            Pos::With(other) => {
                carrier = Some(other);
                command(cx, Command::Put { r: other, o: c })?;
                let l = location_of(cx.state().pos(c))?;
                cx.task(Task::MoveTo { r, l })?;
            }
            _ => {
                let l = location_of(pos_c)?;
                cx.task(Task::MoveTo { r, l })?;
            }
        }
    }
    command(cx, Command::Charge { r, c })?;
    match (give_back, carrier) {
        (GiveBack::Yes, Some(other)) => command(cx, Command::Take { r: other, o: c }),
        (GiveBack::TakeAlong, _) => command(cx, Command::Take { r, o: c }),
        _ => Ok(()),
    }
}

/// MoveTo_Method1: move if the charge covers the distance (or the robot
/// tows the charger); else the reference zeroes the charge and fails.
fn move_to(cx: &mut Cx, t: &Task, _: &()) -> Outcome {
    begin(cx)?;
    let Task::MoveTo { r, l } = *t else { unreachable!("refined only by moveTo methods") };
    let x = cx.state().robot(r).loc;
    let dist = cx
        .domain()
        .problem
        .map
        .distance(x, l)
        .ok_or_else(|| Fail::because("no path: the reference raises KeyError here"))?;
    let rs = cx.state().robot(r);
    if rs.charge >= dist as i32 || rs.load == Some(charger(cx)) {
        cx.task(Task::NonEmergencyMove { r, l1: x, l2: l, dist })
    } else {
        cx.state_mut().robot_mut(r).charge = 0;
        command(cx, Command::Fail(FailWhy::Drained(r)))
    }
}

/// Emergency_Method1: unless already busy with one, flag the robot busy,
/// put down its load, go to `l` and address emergency `i`.
fn emergency(cx: &mut Cx, t: &Task, _: &()) -> Outcome {
    begin(cx)?;
    let Task::Emergency { r, l, i } = *t else { unreachable!("refined only by emergency methods") };
    if cx.state().robot(r).emergency {
        return command(cx, Command::Fail(FailWhy::Busy));
    }
    cx.state_mut().robot_mut(r).emergency = true;
    if let Some(load) = cx.state().robot(r).load {
        command(cx, Command::Put { r, o: load })?;
    }
    let l1 = cx.state().robot(r).loc;
    let dist = cx
        .domain()
        .problem
        .map
        .distance(l1, l)
        .ok_or_else(|| Fail::because("no path: the reference raises KeyError here"))?;
    command(cx, Command::MoveToEmergency { r, l1, l2: l, dist })?;
    command(cx, Command::AddressEmergency { r, l, i })
}

/// NonEmergencyMove_Method1: move, after waiting out an emergency if the
/// robot is handling one.
fn non_emergency_move(cx: &mut Cx, t: &Task, _: &()) -> Outcome {
    begin(cx)?;
    let Task::NonEmergencyMove { r, l1, l2, dist } = *t else {
        unreachable!("refined only by nonEmergencyMove methods")
    };
    if cx.state().robot(r).emergency {
        command(cx, Command::Wait { r })?;
    }
    command(cx, Command::Move { r, l1, l2, dist })
}

#[cfg(test)]
mod tests {
    use crate::domain::Fetch;
    use crate::problem::parse;
    use crate::types::{Loc, Robot, Task, Thing};
    use opmodel::{describe, instances};
    use std::sync::Arc;

    #[test]
    fn each_task_lists_the_references_methods_in_its_order() {
        let text = std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../../problems/reference/fetch/auto/problem1.toml"
        ))
        .expect("the converted problem1");
        let p = Arc::new(parse(&text, "problem1").expect("parses"));
        let d = Fetch::new(p.clone());
        let names = |t: Task| -> Vec<String> {
            instances(&d, &t, &p.initial).iter().map(|i| describe(&d, i)).collect()
        };
        let (r, o, c) = (Robot(0), Thing(1), Thing(0));
        assert_eq!(names(Task::Fetch { r, o }), ["Fetch_Method1", "Fetch_Method2"]);
        assert_eq!(names(Task::Search { r, o }), ["Search_Method1", "Search_Method2"]);
        assert_eq!(
            names(Task::Recharge { r, c }),
            ["Recharge_Method1", "Recharge_Method2", "Recharge_Method3"]
        );
        assert_eq!(names(Task::MoveTo { r, l: Loc(2) }), ["MoveTo_Method1"]);
        assert_eq!(names(Task::Emergency { r, l: Loc(2), i: 1 }), ["Emergency_Method1"]);
        let nem = Task::NonEmergencyMove { r, l1: Loc(1), l2: Loc(2), dist: 1 };
        assert_eq!(names(nem), ["NonEmergencyMove_Method1"]);
    }
}
