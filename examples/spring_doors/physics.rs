//! What each command does: one function, [`step`], that the planner's
//! command models run with the expert's estimates and the simulated world
//! runs with its own truth.

use opmodel::{Rng, Sampled};

use super::{Command, Kind, Layout, Load, Model, Place, State, Status, SPRUNG};

/// The physics shared by the planner's model and the simulated world:
/// checks, samples with `p` (the estimates or the truth), applies effects.
pub fn step(l: &Layout, m: &Model, c: &Command, s: &mut State, rng: &mut Rng) -> Sampled {
    match *c {
        Command::Move { robot, to } => {
            let b = s.bot(robot);
            if l.edge(b.at, to) != Some(None) {
                return Sampled::failure(0.0);
            }
            if !rng.chance(m.p_move) {
                return Sampled::failure(m.move_s);
            }
            s.robots[robot.0 as usize].at = to;
            Sampled::success(m.move_s)
        }
        Command::Unlatch { robot, door, how } => {
            let b = s.bot(robot);
            if b.load != Load::Free || l.through(door, b.at).is_none() {
                return Sampled::failure(0.0);
            }
            if s.door(door).status != Status::Closed {
                return Sampled::success(0.0);
            }
            let k = how as usize;
            if !rng.chance(m.p_unlatch[k]) {
                return Sampled::failure(m.unlatch_s[k]);
            }
            s.doors[door.0 as usize].status = Status::Ajar;
            Sampled::success(m.unlatch_s[k])
        }
        Command::Hold { robot, door } => {
            let b = s.bot(robot);
            if b.load != Load::Free
                || l.through(door, b.at).is_none()
                || s.door(door).status != Status::Ajar
            {
                return Sampled::failure(0.0);
            }
            s.doors[door.0 as usize].status = Status::Held(robot);
            s.robots[robot.0 as usize].load = Load::Holding(door);
            Sampled::success(m.hold_s)
        }
        Command::Pass { robot, door, to } => {
            let b = s.bot(robot);
            let d = s.door(door);
            if l.through(door, b.at) != Some(to) || d.status == Status::Closed {
                return Sampled::failure(0.0);
            }
            let kind = match d.kind {
                Kind::Unknown if rng.chance(m.p_spring) => Kind::Spring,
                Kind::Unknown => Kind::Ordinary,
                k => k,
            };
            s.doors[door.0 as usize].kind = kind;
            if d.status == Status::Ajar && kind == Kind::Spring {
                s.doors[door.0 as usize].status = Status::Closed;
                return Sampled::failure(m.pass_s).labelled(SPRUNG);
            }
            s.robots[robot.0 as usize].at = to;
            Sampled::success(m.pass_s)
        }
        Command::Release { robot, door } => {
            if s.bot(robot).load != Load::Holding(door) {
                return Sampled::failure(0.0);
            }
            s.robots[robot.0 as usize].load = Load::Free;
            let d = &mut s.doors[door.0 as usize];
            d.status = if d.kind == Kind::Ordinary { Status::Ajar } else { Status::Closed };
            Sampled::success(m.release_s)
        }
        Command::Take { robot, item } => {
            let b = s.bot(robot);
            if b.load != Load::Free || s.item(item).at != Place::In(b.at) {
                return Sampled::failure(0.0);
            }
            s.items[item.0 as usize].at = Place::With(robot);
            s.robots[robot.0 as usize].load = Load::Carrying(item);
            Sampled::success(m.take_s)
        }
        Command::Put { robot, item } => {
            let b = s.bot(robot);
            if b.load != Load::Carrying(item) {
                return Sampled::failure(0.0);
            }
            s.items[item.0 as usize].at = Place::In(b.at);
            s.robots[robot.0 as usize].load = Load::Free;
            Sampled::success(m.put_s)
        }
    }
}
