//! What each command does, once for both uses: the planner's model (the
//! reference's commands run in planning mode) and the simulated world (the
//! same commands in acting mode, `env_nav.py`'s `Sense`). The two differ
//! only in `passDoor`'s outcome, as in the reference.

use crate::map::Map;
use crate::types::{Command, DoorKind, DoorStatus, Load, Place, State};
use opmodel::Rng;

/// `env_nav.py`'s `commandProb`: the chance each random command succeeds.
pub const P_UNLATCH1: f64 = 0.8;
/// `unlatch2`.
pub const P_UNLATCH2: f64 = 0.5;
/// `move`.
pub const P_MOVE: f64 = 0.95;
/// `passDoor` through an opened door of unknown kind, in planning mode
/// (`random.choice([SUCCESS, FAILURE])`).
pub const P_PASS_UNKNOWN: f64 = 0.5;

/// Which side of the reference's `GetPlanningMode()` a command runs on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    /// Planning: `passDoor` judges by the believed door kind.
    Model,
    /// Acting: `passDoor` judges by the true kind (`rv.DOORTYPES`).
    World,
}

/// How a command ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Ended {
    /// It succeeded.
    pub ok: bool,
    /// It ran its course (the reference waited its duration): false when
    /// its own checks refused it at once, or it had nothing to do.
    pub ran: bool,
}

const REFUSED: Ended = Ended { ok: false, ran: false };
const NOTHING_TO_DO: Ended = Ended { ok: true, ran: false };

fn ran(ok: bool) -> Ended {
    Ended { ok, ran: true }
}

/// Run command `c` on `s` as the reference's command function does: its
/// checks, its random outcome drawn from `rng`, its effects.
pub fn run(map: &Map, side: Side, c: &Command, s: &mut State, rng: &mut Rng) -> Ended {
    match *c {
        Command::Unlatch1 { robot, door } | Command::Unlatch2 { robot, door } => {
            let (r, d) = (robot.0 as usize, door.0 as usize);
            if s.door_status[d] != DoorStatus::Closed {
                return NOTHING_TO_DO; // "Door is already open"
            }
            if s.load[r] != Load::Nil {
                return REFUSED;
            }
            let p = if matches!(c, Command::Unlatch1 { .. }) { P_UNLATCH1 } else { P_UNLATCH2 };
            let ok = rng.chance(p);
            if ok {
                s.door_status[d] = DoorStatus::Opened;
            }
            ran(ok)
        }
        Command::PassDoor { robot, door, to } => {
            let (r, d) = (robot.0 as usize, door.0 as usize);
            let status = s.door_status[d];
            if status == DoorStatus::Closed {
                return REFUSED;
            }
            let held = status == DoorStatus::Held;
            let ok = match side {
                Side::World => match map.door_types[d] {
                    DoorKind::Spring => held,
                    _ => true, // ordinary and not closed
                },
                Side::Model => match s.door_type[d] {
                    DoorKind::Unknown => held || rng.chance(P_PASS_UNKNOWN),
                    DoorKind::Spring => held,
                    DoorKind::Ordinary => true,
                },
            };
            if ok {
                s.loc[r] = to;
            }
            // Passing (or trying to) shows the door's kind, in both modes.
            s.door_type[d] = map.door_types[d];
            ran(ok)
        }
        Command::HoldDoor { robot, door } => {
            let (r, d) = (robot.0 as usize, door.0 as usize);
            if s.door_status[d] == DoorStatus::Closed || s.load[r] != Load::Nil {
                return REFUSED;
            }
            s.load[r] = Load::Door;
            s.door_status[d] = DoorStatus::Held;
            ran(true)
        }
        Command::ReleaseDoor { robot, door } => {
            let (r, d) = (robot.0 as usize, door.0 as usize);
            if s.door_status[d] == DoorStatus::Held && s.load[r] == Load::Door {
                s.door_status[d] = DoorStatus::Closed;
                s.load[r] = Load::Nil;
                ran(true)
            } else {
                NOTHING_TO_DO // the reference answers SUCCESS either way
            }
        }
        Command::Move { robot, from, to } => {
            let r = robot.0 as usize;
            if from == to {
                return NOTHING_TO_DO;
            }
            if s.loc[r] != from || map.door_between(from, to).is_some() {
                return REFUSED;
            }
            let ok = rng.chance(P_MOVE);
            if ok {
                s.loc[r] = to;
            }
            ran(ok)
        }
        Command::Put { robot, object } => {
            let (r, o) = (robot.0 as usize, object.0 as usize);
            if s.pos[o] != Place::With(robot) {
                return REFUSED;
            }
            // `put` succeeds always (`commandProb['put'] = [1, 0]`).
            s.pos[o] = Place::At(s.loc[r]);
            s.load[r] = Load::Nil;
            ran(true)
        }
        Command::Take { robot, object } => {
            let (r, o) = (robot.0 as usize, object.0 as usize);
            if s.load[r] != Load::Nil || s.pos[o] != Place::At(s.loc[r]) {
                return REFUSED;
            }
            // `take` succeeds always (`commandProb['take'] = [1, 0]`).
            s.pos[o] = Place::With(robot);
            s.load[r] = Load::Object(object);
            ran(true)
        }
        Command::HelpRobot { helper, robot } => Ended {
            ok: s.loc[helper.0 as usize] == s.loc[robot.0 as usize],
            ran: false, // the reference's helpRobot takes no time
        },
        Command::Fail => REFUSED,
    }
}
