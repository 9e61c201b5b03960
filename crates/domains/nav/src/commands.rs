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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::{Durations, HELP_ROBOT_COST};
    use crate::types::{Door, DoorKind, Loc, Obj, Robot, Status};

    /// 1 - 2 = 3 (a spring door d0 between 2 and 3), robots r0 at 2, r1 at 3.
    fn map() -> Map {
        Map {
            locations: vec![Loc(1), Loc(2), Loc(3)],
            edges: vec![
                (Loc(1), vec![Loc(2)]),
                (Loc(2), vec![Loc(1), Loc(3)]),
                (Loc(3), vec![Loc(2)]),
            ],
            door_locations: vec![((Loc(2), Loc(3)), Door(0))],
            door_types: vec![DoorKind::Spring],
            robots: vec!["r1".into(), "r2".into()],
            doors: vec!["d1".into()],
            objects: vec!["o1".into()],
            durations: Durations {
                unlatch1: 5.0,
                unlatch2: 5.0,
                hold_door: 2.0,
                pass_door: 3.0,
                release_door: 2.0,
                r#move: 7.0,
                take: 2.0,
                put: 2.0,
                help_robot: HELP_ROBOT_COST,
            },
        }
    }

    fn state() -> State {
        State {
            load: vec![Load::Nil, Load::Nil],
            status: vec![Status::Free, Status::Free],
            loc: vec![Loc(2), Loc(3)],
            pos: vec![Place::At(Loc(2))],
            door_status: vec![DoorStatus::Closed],
            door_type: vec![DoorKind::Unknown],
        }
    }

    fn rate(side: Side, c: &Command, s: &State, n: usize) -> f64 {
        let (m, mut rng) = (map(), Rng::seed(9));
        let ok = (0..n).filter(|_| run(&m, side, c, &mut s.clone(), &mut rng).ok).count();
        ok as f64 / n as f64
    }

    #[test]
    fn random_commands_succeed_at_the_reference_rates() {
        let (r, d) = (Robot(0), Door(0));
        let n = 20_000;
        let close = |got: f64, p: f64| (got - p).abs() < 0.015;
        assert!(close(
            rate(Side::World, &Command::Unlatch1 { robot: r, door: d }, &state(), n),
            0.8
        ));
        assert!(close(
            rate(Side::World, &Command::Unlatch2 { robot: r, door: d }, &state(), n),
            0.5
        ));
        let mv = Command::Move { robot: r, from: Loc(2), to: Loc(1) };
        assert!(close(rate(Side::Model, &mv, &state(), n), 0.95));
        // An opened door of unknown kind: the model flips a coin, the world knows.
        let mut opened = state();
        opened.door_status[0] = DoorStatus::Opened;
        let pass = Command::PassDoor { robot: r, door: d, to: Loc(3) };
        assert!(close(rate(Side::Model, &pass, &opened, n), 0.5));
        assert_eq!(rate(Side::World, &pass, &opened, 100), 0.0, "a spring door not held");
        opened.door_status[0] = DoorStatus::Held;
        assert_eq!(rate(Side::World, &pass, &opened, 100), 1.0);
    }

    #[test]
    fn commands_check_and_change_the_state_as_the_reference_does() {
        let (m, mut rng) = (map(), Rng::seed(1));
        let (r, d) = (Robot(0), Door(0));
        let mut s = state();
        // Nothing passes a closed door, and it costs no time.
        let pass = Command::PassDoor { robot: r, door: d, to: Loc(3) };
        assert_eq!(run(&m, Side::World, &pass, &mut s, &mut rng), REFUSED);
        // A move across a door is refused; helpRobot needs the two together.
        let across = Command::Move { robot: r, from: Loc(2), to: Loc(3) };
        assert_eq!(run(&m, Side::World, &across, &mut s, &mut rng), REFUSED);
        let help = Command::HelpRobot { helper: Robot(1), robot: r };
        assert!(!run(&m, Side::World, &help, &mut s, &mut rng).ok);
        // Take, then the arm is busy: no hold.
        let take = Command::Take { robot: r, object: Obj(0) };
        assert_eq!(run(&m, Side::World, &take, &mut s, &mut rng), ran(true));
        assert_eq!((s.load[0], s.pos[0]), (Load::Object(Obj(0)), Place::With(r)));
        s.door_status[0] = DoorStatus::Opened;
        let hold = Command::HoldDoor { robot: r, door: d };
        assert_eq!(run(&m, Side::World, &hold, &mut s, &mut rng), REFUSED);
        // A failed pass through a spring door leaves it opened and shows its kind.
        assert_eq!(run(&m, Side::World, &pass, &mut s, &mut rng), ran(false));
        assert_eq!(
            (s.door_status[0], s.door_type[0], s.loc[0]),
            (DoorStatus::Opened, DoorKind::Spring, Loc(2))
        );
        // Robot 1 holds it, robot 0 passes with its load, robot 1 lets go.
        let hold1 = Command::HoldDoor { robot: Robot(1), door: d };
        assert_eq!(run(&m, Side::World, &hold1, &mut s, &mut rng), ran(true));
        assert_eq!(run(&m, Side::World, &pass, &mut s, &mut rng), ran(true));
        assert_eq!(s.loc[0], Loc(3));
        // Releasing a door one does not hold "succeeds" doing nothing.
        let release0 = Command::ReleaseDoor { robot: r, door: d };
        assert_eq!(run(&m, Side::World, &release0, &mut s, &mut rng), NOTHING_TO_DO);
        let release1 = Command::ReleaseDoor { robot: Robot(1), door: d };
        assert_eq!(run(&m, Side::World, &release1, &mut s, &mut rng), ran(true));
        assert_eq!((s.door_status[0], s.load[1]), (DoorStatus::Closed, Load::Nil));
        // Unlatching an open door needs no free arm; a closed one does.
        let unlatch = Command::Unlatch1 { robot: r, door: d };
        assert_eq!(run(&m, Side::World, &unlatch, &mut s, &mut rng), REFUSED);
        let put = Command::Put { robot: r, object: Obj(0) };
        assert_eq!(run(&m, Side::World, &put, &mut s, &mut rng), ran(true));
        assert_eq!((s.pos[0], s.load[0]), (Place::At(Loc(3)), Load::Nil));
        assert_eq!(run(&m, Side::World, &Command::Fail, &mut s, &mut rng), REFUSED);
    }
}
