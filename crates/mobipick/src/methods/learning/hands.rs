//! Whatever the robot holds when the step that was to use it could not
//! (a store into a box that is not there, a drive that failed with a
//! loaded box): it is delivered or put down on a table, never a reason to
//! stop. The planner weighs the ways; the belief records where an object
//! was put down (`placed`), so that it can be collected from there later.

use super::super::{drive, wrong_task, Cx};
use crate::domain::{Params, Task};
use crate::state::State;
use crate::types::{ObjectClass, Place, Robot, TableId};
use opmodel::Outcome;

/// Settle the gripper: if it holds something, the `Holding` task decides
/// what becomes of it.
pub(super) fn settle(cx: &mut Cx<'_>, r: Robot) -> Outcome {
    match cx.state().holding {
        Some(o) => cx.task(Task::Holding(r, o)),
        None => Ok(()),
    }
}

/// Carry the held object to the target table and put it there.
pub(super) fn deliver_held(cx: &mut Cx<'_>, t: &Task, _p: &Params) -> Outcome {
    let Task::Holding(r, o) = *t else { return Err(wrong_task()) };
    let target = cx.state().target;
    drive(cx, r, Place::Base(target))?;
    cx.task(Task::PutObject(r, o, target))
}

/// Whether delivering the held object can earn anything: a tool, or a box
/// with something inside.
pub(super) fn worth_delivering(t: &Task, s: &State) -> bool {
    let Task::Holding(_, o) = *t else { return false };
    s.obj(o).class == ObjectClass::Tool || s.contents(o).next().is_some()
}

/// Put the held object down on a source table (driving there first).
pub(super) fn put_down(cx: &mut Cx<'_>, t: &Task, p: &Params) -> Outcome {
    let (Task::Holding(r, o), Params::Table(tb)) = (*t, *p) else { return Err(wrong_task()) };
    drive(cx, r, Place::Base(tb))?;
    cx.task(Task::PutObject(r, o, tb))
}

/// The tables to put the held object down on: the source table the robot
/// stands at (no drive), and the one the object came from.
pub(super) fn put_down_tables(t: &Task, s: &State, out: &mut Vec<Params>) {
    let Task::Holding(_, o) = *t else { return };
    let here = s.at.and_then(Place::beside);
    let from = s.obj(o).origin;
    let mut add = |tb: Option<TableId>| {
        if let Some(tb) = tb.filter(|&tb| tb != s.target) {
            if !out.contains(&Params::Table(tb)) {
                out.push(Params::Table(tb));
            }
        }
    };
    add(here);
    add(from);
}

/// Whether `o` is held (the task's object is the gripper's).
pub(super) fn held(t: &Task, s: &State) -> bool {
    matches!(*t, Task::Holding(_, o) if s.holding == Some(o))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state::Pose;
    use crate::types::ObjId;

    fn state() -> State {
        let classes = [ObjectClass::Tool, ObjectClass::Box];
        State::initial(Pose::default(), 3, &classes, TableId(2))
    }

    #[test]
    fn the_put_down_tables_are_the_one_here_and_the_origin_never_the_target() {
        let mut s = state();
        let t = Task::Holding(Robot(1), ObjId(0));
        s.obj_mut(ObjId(0)).origin = Some(TableId(0));
        s.at = Some(Place::Base(TableId(1)));
        let mut out = Vec::new();
        put_down_tables(&t, &s, &mut out);
        assert_eq!(out, vec![Params::Table(TableId(1)), Params::Table(TableId(0))]);
        s.at = Some(Place::Base(TableId(2)));
        out.clear();
        put_down_tables(&t, &s, &mut out);
        assert_eq!(out, vec![Params::Table(TableId(0))], "the target is no place to put down");
    }

    #[test]
    fn an_empty_box_is_not_worth_delivering_a_tool_or_a_loaded_box_is() {
        let mut s = state();
        assert!(worth_delivering(&Task::Holding(Robot(1), ObjId(0)), &s));
        let empty = Task::Holding(Robot(1), ObjId(1));
        assert!(!worth_delivering(&empty, &s));
        s.obj_mut(ObjId(0)).inside = Some(ObjId(1));
        assert!(worth_delivering(&empty, &s));
        assert!(!held(&empty, &s), "nothing is held");
        s.holding = Some(ObjId(1));
        assert!(held(&empty, &s));
    }
}
