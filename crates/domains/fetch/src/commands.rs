//! The reference's command functions, once: the planner's model and the
//! simulated world both run them, as the reference runs the same functions
//! when acting and when planning. Where its two modes differ (`perceive`
//! reads the true contents of a location when acting and samples them when
//! planning; `wait` spins on the flag when acting and clears it when
//! planning) the caller says which it is.

use crate::problem::{Durations, Problem};
use crate::types::{Command, FailWhy, Loc, Pos, State, Thing};
use opmodel::Rng;

/// The reference's outcome probabilities (`FetchEnv.commandProb`): the
/// chance that a command whose preconditions hold succeeds.
pub mod chance {
    /// `take`.
    pub const TAKE: f64 = 0.9;
    /// `put`.
    pub const PUT: f64 = 0.99;
    /// `charge`.
    pub const CHARGE: f64 = 0.90;
    /// `moveToEmergency`.
    pub const MOVE_TO_EMERGENCY: f64 = 0.99;
    /// `move`.
    pub const MOVE: f64 = 0.95;
    /// `addressEmergency`.
    pub const ADDRESS_EMERGENCY: f64 = 0.98;
}

/// How `perceive` learns what a location holds.
pub enum Perceive<'a> {
    /// Acting: the location's true contents (`state.containers`).
    Truth(&'a [Option<Vec<Thing>>]),
    /// Planning: every object whose position is unknown is in one of the
    /// unviewed locations, each as likely (the reference's `SenseObjects`).
    Sample,
}

/// How a command ended: whether it succeeded, and how long it ran on the
/// reference's clock (0 when it failed or succeeded before running, as the
/// reference's functions that return before `IsCommandExecutionOver` do).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ran {
    /// Success.
    pub ok: bool,
    /// Seconds.
    pub seconds: f64,
}

const REFUSED: Ran = Ran { ok: false, seconds: 0.0 };
const AT_ONCE: Ran = Ran { ok: true, seconds: 0.0 };

fn draw(rng: &mut Rng, p: f64, seconds: f64) -> Ran {
    Ran { ok: rng.chance(p), seconds }
}

/// Run `command` on `s` (the reference's command function of that name),
/// drawing chance from `rng`.
pub fn run(
    problem: &Problem,
    command: &Command,
    s: &mut State,
    rng: &mut Rng,
    how: Perceive,
) -> Ran {
    let d: &Durations = &problem.counter;
    match *command {
        Command::Take { r, o } => {
            if s.robot(r).load.is_some() || Pos::At(s.robot(r).loc) != s.pos(o) {
                return REFUSED;
            }
            let ran = draw(rng, chance::TAKE, d.take);
            if ran.ok {
                s.pos[o.0 as usize] = Pos::With(r);
                s.robot_mut(r).load = Some(o);
            }
            ran
        }
        Command::Put { r, o } => {
            if s.pos(o) != Pos::With(r) {
                return REFUSED;
            }
            let ran = draw(rng, chance::PUT, d.put);
            if ran.ok {
                s.pos[o.0 as usize] = Pos::At(s.robot(r).loc);
                s.robot_mut(r).load = None;
            }
            ran
        }
        Command::Charge { r, c } => {
            if Pos::At(s.robot(r).loc) != s.pos(c) && s.pos(c) != Pos::With(r) {
                return REFUSED;
            }
            let ran = draw(rng, chance::CHARGE, d.charge);
            if ran.ok {
                s.robot_mut(r).charge = 4;
            }
            ran
        }
        Command::MoveToEmergency { r, l1, l2, dist } => {
            let ran = if l1 == l2 {
                AT_ONCE
            } else {
                let rs = s.robot(r);
                let (here, enough) = (rs.loc == l1, rs.charge >= dist as i32);
                if here && enough {
                    // The reference times this command by DURATION['move'].
                    let ran = draw(rng, chance::MOVE_TO_EMERGENCY, d.mv);
                    if ran.ok {
                        let rs = s.robot_mut(r);
                        rs.loc = l2;
                        rs.charge -= dist as i32;
                    }
                    ran
                } else {
                    if here {
                        s.robot_mut(r).charge = 0;
                    }
                    REFUSED
                }
            };
            if !ran.ok {
                s.robot_mut(r).emergency = false;
            }
            ran
        }
        Command::Perceive { l } => {
            let Some(li) = problem.map.index(l) else { return REFUSED };
            if s.viewed[li] {
                return AT_ONCE;
            }
            match how {
                Perceive::Truth(containers) => {
                    for t in containers[li].iter().flatten() {
                        s.pos[t.0 as usize] = Pos::At(l);
                    }
                }
                Perceive::Sample => sample_contents(problem, s, li, l, rng),
            }
            s.viewed[li] = true;
            Ran { ok: true, seconds: d.perceive }
        }
        Command::Move { r, l1, l2, dist } => {
            let charger = Some(problem.charger);
            let rs = s.robot(r);
            if rs.emergency {
                return REFUSED;
            }
            if l1 == l2 {
                return AT_ONCE;
            }
            let (here, enough, towing) =
                (rs.loc == l1, rs.charge >= dist as i32, rs.load == charger);
            if here && (enough || towing) {
                let ran = draw(rng, chance::MOVE, d.mv);
                if ran.ok {
                    let rs = s.robot_mut(r);
                    rs.loc = l2;
                    if !towing {
                        rs.charge -= dist as i32;
                    }
                }
                ran
            } else {
                if here {
                    // Too little charge: the reference sets it to 0.
                    s.robot_mut(r).charge = 0;
                }
                REFUSED
            }
        }
        Command::AddressEmergency { r, l, .. } => {
            let ran = if s.robot(r).loc == l {
                draw(rng, chance::ADDRESS_EMERGENCY, d.address_emergency)
            } else {
                REFUSED
            };
            s.robot_mut(r).emergency = false;
            ran
        }
        Command::Wait { r } => {
            // Acting never gets here (the actor ends a wait on the belief);
            // planning: the reference's environment clears every robot's flag.
            let waited = s.robot(r).emergency;
            for rs in &mut s.robots {
                rs.emergency = false;
            }
            Ran { ok: true, seconds: if waited { d.wait } else { 0.0 } }
        }
        Command::Step => AT_ONCE,
        Command::Fail(why) => {
            if let FailWhy::Drained(r) = why {
                s.robot_mut(r).charge = 0;
            }
            REFUSED
        }
    }
}

/// The planner's guess of what unviewed location `li` (at `l`) holds: each
/// object of unknown position is in one of the unviewed locations,
/// uniformly, drawn in `rv.OBJECTS` order (the reference redraws them at
/// every perceive); those drawn at `li` are placed there. Without a list of
/// the unviewed locations: the draw picks `li` when it equals `li`'s rank
/// among them (the same draws as indexing the list, and no allocation in a
/// rollout).
fn sample_contents(problem: &Problem, s: &mut State, li: usize, l: Loc, rng: &mut Rng) {
    let unviewed = s.viewed.iter().filter(|v| !**v).count();
    let rank = s.viewed[..li].iter().filter(|v| !**v).count();
    for &o in &problem.objects {
        // Placing an object changes no other object's test: each is read once.
        if s.pos(o) == Pos::Unknown && rng.below(unviewed) == rank {
            s.pos[o.0 as usize] = Pos::At(l);
        }
    }
}

/// The reference's cost of a command that succeeded: its `DURATION.COUNTER`
/// entry (what its efficiency counts; `fail` never succeeds, a step is free).
pub fn counter_cost(d: &Durations, command: &Command) -> Option<f64> {
    Some(match command {
        Command::Put { .. } => d.put,
        Command::Take { .. } => d.take,
        Command::Perceive { .. } => d.perceive,
        Command::Charge { .. } => d.charge,
        Command::MoveToEmergency { .. } => d.move_to_emergency,
        Command::AddressEmergency { .. } => d.address_emergency,
        Command::Move { .. } => d.mv,
        Command::Wait { .. } => d.wait,
        Command::Step => 0.0,
        Command::Fail(_) => return None,
    })
}

/// Whether `l` is a location of the problem's map.
pub fn is_location(problem: &Problem, l: Loc) -> bool {
    problem.map.index(l).is_some()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::parse;
    use crate::types::Robot;

    fn problem() -> Problem {
        let text = std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../../problems/reference/fetch/auto/problem1.toml"
        ))
        .expect("the converted problem1");
        parse(&text, "problem1").expect("parses")
    }

    /// How often `command` succeeds from `state` over many draws.
    fn rate(p: &Problem, command: &Command, state: &State) -> f64 {
        let mut rng = Rng::seed(5);
        let n = 20_000;
        let ok = (0..n)
            .filter(|_| run(p, command, &mut state.clone(), &mut rng, Perceive::Sample).ok)
            .count();
        ok as f64 / n as f64
    }

    #[test]
    fn commands_succeed_with_the_references_probabilities_when_they_can_run() {
        let p = problem();
        let (r, c1, o1) = (Robot(0), Thing(0), Thing(1));
        let mut s = p.initial.clone();
        s.pos[o1.0 as usize] = Pos::At(s.robot(r).loc);
        let near = |x: f64, y: f64| (x - y).abs() < 0.01;
        assert!(near(rate(&p, &Command::Take { r, o: o1 }, &s), chance::TAKE));
        assert!(near(rate(&p, &Command::Charge { r, c: c1 }, &s), chance::CHARGE));
        let mv = Command::Move { r, l1: Loc(1), l2: Loc(3), dist: 1 };
        assert!(near(rate(&p, &mv, &s), chance::MOVE));
        let em = Command::MoveToEmergency { r, l1: Loc(1), l2: Loc(3), dist: 1 };
        assert!(near(rate(&p, &em, &s), chance::MOVE_TO_EMERGENCY));
        s.pos[o1.0 as usize] = Pos::With(r);
        s.robot_mut(r).load = Some(o1);
        assert!(near(rate(&p, &Command::Put { r, o: o1 }, &s), chance::PUT));
        assert!(near(
            rate(&p, &Command::AddressEmergency { r, l: Loc(1), i: 1 }, &s),
            chance::ADDRESS_EMERGENCY
        ));
    }

    #[test]
    fn refused_commands_fail_in_no_time_and_a_short_charge_is_drained() {
        let p = problem();
        let r = Robot(0);
        let mut s = p.initial.clone();
        let mut rng = Rng::seed(1);
        // o1's position is unknown: it cannot be taken.
        assert_eq!(
            run(&p, &Command::Take { r, o: Thing(1) }, &mut s, &mut rng, Perceive::Sample),
            REFUSED
        );
        // Four edges away with charge 4 minus nothing: 1 -> 3 is one edge; ask for 9.
        let far = Command::Move { r, l1: Loc(1), l2: Loc(4), dist: 9 };
        assert_eq!(run(&p, &far, &mut s, &mut rng, Perceive::Sample), REFUSED);
        assert_eq!(s.robot(r).charge, 0, "the reference zeroes a charge too short for the move");
        // A move to where the robot is succeeds at once.
        let stay = Command::Move { r, l1: Loc(1), l2: Loc(1), dist: 0 };
        assert_eq!(run(&p, &stay, &mut s, &mut rng, Perceive::Sample), AT_ONCE);
        // A failed move to an emergency ends the emergency.
        s.robot_mut(r).emergency = true;
        let em = Command::MoveToEmergency { r, l1: Loc(2), l2: Loc(3), dist: 0 };
        assert_eq!(run(&p, &em, &mut s, &mut rng, Perceive::Sample), REFUSED);
        assert!(!s.robot(r).emergency);
        assert_eq!(counter_cost(&p.counter, &Command::Fail(FailWhy::NotFound)), None);
        assert_eq!(counter_cost(&p.counter, &stay), Some(p.counter.mv));
    }

    #[test]
    fn the_planners_perceive_finds_an_unknown_object_as_often_as_one_in_the_unviewed() {
        let p = problem();
        let mut rng = Rng::seed(3);
        let mut s = p.initial.clone();
        s.viewed[0] = true; // three of four unviewed
        let n = 30_000;
        let found = (0..n)
            .filter(|_| {
                let mut t = s.clone();
                run(&p, &Command::Perceive { l: Loc(2) }, &mut t, &mut rng, Perceive::Sample);
                t.pos[1] == Pos::At(Loc(2))
            })
            .count();
        assert!((found as f64 / n as f64 - 1.0 / 3.0).abs() < 0.01);
        // Acting reads the truth: problem1's o1 is at 1.
        let mut t = p.initial.clone();
        run(&p, &Command::Perceive { l: Loc(1) }, &mut t, &mut rng, Perceive::Truth(&p.containers));
        assert_eq!(t.pos[1], Pos::At(Loc(1)));
        assert!(t.viewed[0]);
    }
}
