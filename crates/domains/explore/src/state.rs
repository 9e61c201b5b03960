//! The state variables, the commands and what running one does: the
//! reference's command functions, shared by the planner's models and the
//! simulated world (the reference runs the same functions in both).

use crate::ids::{Activity, Loc, Robot, Thing, Where};
use crate::terrain::Terrain;
use opmodel::Rng;
use serde::{Deserialize, Serialize};

/// Data a robot can hold (the reference's commands refuse at 4).
pub const DATA_CAPACITY: u32 = 4;
/// What `charge` fills a battery to.
pub const FULL_CHARGE: f64 = 100.0;

/// One robot's state variables (`loc`, `charge`, `data`, `load`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Bot {
    /// Its location.
    pub at: Loc,
    /// Its battery, in the map's distance units.
    pub charge: f64,
    /// Data it holds, 0 to [`DATA_CAPACITY`].
    pub data: u32,
    /// What it carries (`NIL`: nothing).
    pub load: Option<Thing>,
}

/// The state: every robot and where every thing is (`pos`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct State {
    /// By [`Robot`] index.
    pub robots: Vec<Bot>,
    /// By [`Thing`] index.
    pub things: Vec<Where>,
}

impl State {
    /// Robot `r`.
    pub fn bot(&self, r: Robot) -> &Bot {
        &self.robots[r.0 as usize]
    }
    /// Robot `r`, to change.
    pub fn bot_mut(&mut self, r: Robot) -> &mut Bot {
        &mut self.robots[r.0 as usize]
    }
    /// Where thing `t` is.
    pub fn pos(&self, t: Thing) -> Where {
        self.things[t.0 as usize]
    }
    /// Where thing `t` lies, or the location of the robot that has it.
    pub fn place_of(&self, t: Thing) -> Loc {
        match self.pos(t) {
            Where::At(l) => l,
            Where::With(r) => self.bot(r).at,
        }
    }
}

/// The commands (the reference's, with the five activities as one).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Command {
    /// `survey`, `monitor`, `screen`, `sample` or `process` at a location.
    Perform { robot: Robot, activity: Activity, at: Loc },
    /// `charge(r, c)`: at the charger's location, or carrying it.
    Charge { robot: Robot, charger: Thing },
    /// `move(r, l1, l2)` on the ground.
    Move { robot: Robot, from: Loc, to: Loc },
    /// `fly(r, l1, l2)`: the UAV only, half the distance's charge.
    Fly { robot: Robot, from: Loc, to: Loc },
    /// `take(r, o)`.
    Take { robot: Robot, thing: Thing },
    /// `put(r, o)`.
    Put { robot: Robot, thing: Thing },
    /// `deposit(r)`: leave the data at the base.
    Deposit { robot: Robot },
    /// `transferData(r1, r2)`: as much of `from`'s data as `to` can hold.
    TransferData { from: Robot, to: Robot },
    /// `handleAlien(r, l)`.
    HandleAlien { robot: Robot, at: Loc },
    /// `fail()`: a method's way of failing (no duration; the reference's
    /// efficiency books it as any failed command).
    Fail,
}

/// How a command ended when it was run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Ran {
    /// It succeeded.
    pub ok: bool,
    /// It ran its duration (the reference waits `IsCommandExecutionOver`
    /// only past its preconditions); a refused command takes no time.
    pub timed: bool,
}

const INSTANT_FAIL: Ran = Ran { ok: false, timed: false };
const INSTANT_OK: Ran = Ran { ok: true, timed: false };

/// The chance each non-activity command succeeds when it runs
/// (`commandProb` in the reference's `env_explore.py`).
pub mod p {
    /// `charge`.
    pub const CHARGE: f64 = 0.96;
    /// `move`.
    pub const MOVE: f64 = 0.85;
    /// `deposit`.
    pub const DEPOSIT: f64 = 0.80;
    /// `take`, `put` and `transferData` always succeed once they run.
    pub const SURE: f64 = 1.0;
    /// `fly` in the planner's model (`SenseFly` in planning mode).
    pub const FLY_MODEL: f64 = 0.75;
    /// `fly` in acting when a storm is on.
    pub const FLY_STORM: f64 = 0.5;
    /// `fly` in acting in normal weather.
    pub const FLY_CALM: f64 = 0.9;
}

fn sense(rng: &mut Rng, p: f64) -> Ran {
    // A sure outcome draws nothing.
    let ok = p >= 1.0 || rng.chance(p);
    Ran { ok, timed: true }
}

/// Run `command` on `s` as the reference's command function does, with
/// `p_fly` the chance a flight succeeds: check its preconditions (a refusal
/// takes no time), sample its outcome, apply its effects.
pub fn run(t: &Terrain, command: &Command, s: &mut State, p_fly: f64, rng: &mut Rng) -> Ran {
    match *command {
        Command::Perform { robot, activity, at } => {
            let b = *s.bot(robot);
            let Some(e) = b.load else { return INSTANT_FAIL };
            let Some(kind) = t.equipment_type[e.0 as usize] else { return INSTANT_FAIL };
            // Every activity but the survey is refused to the UAV.
            let able = activity == Activity::Survey || !t.is_uav(robot);
            if b.at == at && kind == activity && able && b.data < DATA_CAPACITY {
                let ran = sense(rng, activity.p_success());
                if ran.ok {
                    s.bot_mut(robot).data += 1;
                }
                ran
            } else {
                INSTANT_FAIL
            }
        }
        Command::Charge { robot, charger } => {
            let here = s.bot(robot).at;
            let pos = s.pos(charger);
            if pos == Where::At(here) || pos == Where::With(robot) {
                let ran = sense(rng, p::CHARGE);
                if ran.ok {
                    s.bot_mut(robot).charge = FULL_CHARGE;
                }
                ran
            } else {
                INSTANT_FAIL
            }
        }
        Command::Move { robot, from, to } => {
            let Some(dist) = t.distance(from, to) else { return INSTANT_FAIL };
            if from == to {
                return INSTANT_OK;
            }
            let b = *s.bot(robot);
            if b.at == from && b.charge >= dist {
                let ran = sense(rng, p::MOVE);
                if ran.ok {
                    let b = s.bot_mut(robot);
                    b.at = to;
                    b.charge -= dist;
                }
                ran
            } else {
                INSTANT_FAIL
            }
        }
        Command::Fly { robot, from, to } => {
            if !t.is_uav(robot) {
                return INSTANT_FAIL;
            }
            if from == to {
                return INSTANT_OK;
            }
            let Some(dist) = t.distance(from, to).map(|d| d / 2.0) else { return INSTANT_FAIL };
            let b = *s.bot(robot);
            if b.at == from && b.charge >= dist {
                let ran = sense(rng, p_fly);
                if ran.ok {
                    let b = s.bot_mut(robot);
                    b.at = to;
                    b.charge -= dist;
                }
                ran
            } else {
                if b.at == from {
                    // The reference drains the battery of a UAV that tries
                    // to fly too far.
                    s.bot_mut(robot).charge = 0.0;
                }
                INSTANT_FAIL
            }
        }
        Command::Take { robot, thing } => {
            let b = *s.bot(robot);
            if b.load.is_none() && s.pos(thing) == Where::At(b.at) {
                let ran = sense(rng, p::SURE);
                if ran.ok {
                    s.things[thing.0 as usize] = Where::With(robot);
                    s.bot_mut(robot).load = Some(thing);
                }
                ran
            } else {
                INSTANT_FAIL
            }
        }
        Command::Put { robot, thing } => {
            if s.pos(thing) == Where::With(robot) {
                let ran = sense(rng, p::SURE);
                if ran.ok {
                    s.things[thing.0 as usize] = Where::At(s.bot(robot).at);
                    s.bot_mut(robot).load = None;
                }
                ran
            } else {
                INSTANT_FAIL
            }
        }
        Command::Deposit { robot } => {
            if Some(s.bot(robot).at) == t.base {
                let ran = sense(rng, p::DEPOSIT);
                if ran.ok {
                    s.bot_mut(robot).data = 0;
                }
                ran
            } else {
                INSTANT_FAIL
            }
        }
        Command::TransferData { from, to } => {
            let (a, b) = (*s.bot(from), *s.bot(to));
            if a.at != b.at || (a.data + b.data > DATA_CAPACITY && b.data >= DATA_CAPACITY) {
                return INSTANT_FAIL;
            }
            let ran = sense(rng, p::SURE);
            if ran.ok {
                if a.data + b.data <= DATA_CAPACITY {
                    s.bot_mut(to).data += a.data;
                    s.bot_mut(from).data = 0;
                } else {
                    let moved = DATA_CAPACITY - b.data;
                    s.bot_mut(to).data = DATA_CAPACITY;
                    s.bot_mut(from).data -= moved;
                }
            }
            ran
        }
        Command::HandleAlien { robot, at } => {
            if s.bot(robot).at == at {
                Ran { ok: true, timed: true }
            } else {
                INSTANT_FAIL
            }
        }
        Command::Fail => INSTANT_FAIL,
    }
}

/// The duration-table entry of a command (`fail` has none: 0).
pub fn duration(t: &Terrain, command: &Command) -> f64 {
    let d = &t.durations;
    match command {
        Command::Perform { activity, .. } => d.activity(*activity),
        Command::Charge { .. } => d.charge,
        Command::Move { .. } => d.move_,
        Command::Fly { .. } => d.fly,
        Command::Take { .. } => d.take,
        Command::Put { .. } => d.put,
        Command::Deposit { .. } => d.deposit,
        Command::TransferData { .. } => d.transfer_data,
        Command::HandleAlien { .. } => d.handle_alien,
        Command::Fail => 0.0,
    }
}

/// The robots and things a command may change, to report after it.
pub fn touched(command: &Command) -> (Vec<Robot>, Option<Thing>) {
    match *command {
        Command::Perform { robot, .. }
        | Command::Move { robot, .. }
        | Command::Fly { robot, .. }
        | Command::Deposit { robot }
        | Command::HandleAlien { robot, .. } => (vec![robot], None),
        Command::Charge { robot, .. } => (vec![robot], None),
        Command::Take { robot, thing } | Command::Put { robot, thing } => (vec![robot], Some(thing)),
        Command::TransferData { from, to } => (vec![from, to], None),
        Command::Fail => (vec![], None),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::terrain::Durations;

    /// base -- 10 -- z1 -- 30 -- z2 (both ways); robots r1 and UAV; things
    /// c1 (charger), e1 (survey), e2 (monitor).
    fn terrain() -> Terrain {
        let (b, z1, z2) = (Loc(0), Loc(1), Loc(2));
        let edges = [(b, z1, 10.0), (z1, b, 10.0), (z1, z2, 30.0), (z2, z1, 30.0)];
        let mut equipment = [None; 5];
        equipment[Activity::Survey.index()] = Some(Thing(1));
        equipment[Activity::Monitor.index()] = Some(Thing(2));
        let d = Durations {
            survey: 5.0,
            monitor: 6.0,
            screen: 5.0,
            sample: 5.0,
            process: 5.0,
            fly: 3.0,
            deposit: 1.0,
            transfer_data: 1.0,
            take: 2.0,
            put: 2.0,
            move_: 10.0,
            charge: 5.0,
            negotiate: 5.0,
            handle_alien: 5.0,
        };
        Terrain::new(
            ["base", "z1", "z2"].map(String::from).to_vec(),
            &edges,
            ["r1", "UAV"].map(String::from).to_vec(),
            ["c1", "e1", "e2"].map(String::from).to_vec(),
            equipment,
            vec![None, Some(Activity::Survey), Some(Activity::Monitor)],
            d,
        )
    }

    fn state() -> State {
        let bot = Bot { at: Loc(0), charge: 50.0, data: 0, load: None };
        State { robots: vec![bot, bot], things: vec![Where::At(Loc(0)); 3] }
    }

    const R1: Robot = Robot(0);
    const UAV: Robot = Robot(1);

    /// Runs a command whose outcome is sure (every probability is 1 in the
    /// draws below or the command is refused).
    fn once(t: &Terrain, c: &Command, s: &mut State) -> Ran {
        run(t, c, s, 1.0, &mut Rng::seed(1))
    }

    #[test]
    fn an_activity_needs_its_equipment_in_hand_the_place_room_for_data_and_a_rover() {
        let t = terrain();
        let mut s = state();
        let survey = Command::Perform { robot: R1, activity: Activity::Survey, at: Loc(0) };
        assert_eq!(once(&t, &survey, &mut s), INSTANT_FAIL, "no equipment");
        assert!(once(&t, &Command::Take { robot: R1, thing: Thing(1) }, &mut s).ok);
        assert_eq!(s.bot(R1).load, Some(Thing(1)));
        assert_eq!(s.pos(Thing(1)), Where::With(R1));
        let elsewhere = Command::Perform { robot: R1, activity: Activity::Survey, at: Loc(1) };
        assert_eq!(once(&t, &elsewhere, &mut s), INSTANT_FAIL, "wrong place");
        let monitor = Command::Perform { robot: R1, activity: Activity::Monitor, at: Loc(0) };
        assert_eq!(once(&t, &monitor, &mut s), INSTANT_FAIL, "wrong equipment");
        s.bot_mut(R1).data = DATA_CAPACITY;
        assert_eq!(once(&t, &survey, &mut s), INSTANT_FAIL, "full");
        s.bot_mut(R1).data = 3;
        // Run until one succeeds (0.95): the data count goes up by one.
        let mut rng = Rng::seed(3);
        while !run(&t, &survey, &mut s, 1.0, &mut rng).ok {}
        assert_eq!(s.bot(R1).data, 4);
        // The UAV may survey but not monitor.
        let mut s = state();
        s.bot_mut(UAV).load = Some(Thing(2));
        s.things[2] = Where::With(UAV);
        let uav_monitor = Command::Perform { robot: UAV, activity: Activity::Monitor, at: Loc(0) };
        assert_eq!(once(&t, &uav_monitor, &mut s), INSTANT_FAIL);
    }

    #[test]
    fn moves_cost_the_distance_in_charge_and_a_flight_too_far_drains_the_uav() {
        let t = terrain();
        let mut s = state();
        let mv = Command::Move { robot: R1, from: Loc(0), to: Loc(1) };
        let mut rng = Rng::seed(5);
        let mut tries = 0;
        while !run(&t, &mv, &mut s, 1.0, &mut rng).ok {
            tries += 1;
            assert!(tries < 50);
        }
        assert_eq!((s.bot(R1).at, s.bot(R1).charge), (Loc(1), 40.0));
        // Not at the start: refused, no time.
        assert_eq!(once(&t, &mv, &mut s), INSTANT_FAIL);
        // A flight costs half the distance; only the UAV flies.
        let fly = Command::Fly { robot: UAV, from: Loc(0), to: Loc(2) };
        assert_eq!(once(&t, &Command::Fly { robot: R1, from: Loc(1), to: Loc(2) }, &mut s), INSTANT_FAIL);
        assert_eq!(once(&t, &fly, &mut s), Ran { ok: true, timed: true });
        assert_eq!((s.bot(UAV).at, s.bot(UAV).charge), (Loc(2), 30.0));
        let back = Command::Fly { robot: UAV, from: Loc(2), to: Loc(0) };
        s.bot_mut(UAV).charge = 10.0;
        assert_eq!(once(&t, &back, &mut s), INSTANT_FAIL);
        assert_eq!(s.bot(UAV).charge, 0.0, "the reference drains it");
        // Flying to where it is succeeds at once.
        let stay = Command::Fly { robot: UAV, from: Loc(2), to: Loc(2) };
        assert_eq!(once(&t, &stay, &mut s), INSTANT_OK);
    }

    #[test]
    fn transfers_fill_the_receiver_up_to_its_capacity() {
        let t = terrain();
        let mut s = state();
        s.bot_mut(R1).data = 3;
        s.bot_mut(UAV).data = 2;
        let tr = Command::TransferData { from: R1, to: UAV };
        assert!(once(&t, &tr, &mut s).ok);
        assert_eq!((s.bot(R1).data, s.bot(UAV).data), (1, 4));
        assert_eq!(once(&t, &tr, &mut s), INSTANT_FAIL, "no room left");
        s.bot_mut(UAV).data = 0;
        assert!(once(&t, &tr, &mut s).ok);
        assert_eq!((s.bot(R1).data, s.bot(UAV).data), (0, 1));
    }

    #[test]
    fn charging_needs_the_charger_here_or_carried_and_put_leaves_things_where_the_robot_is() {
        let t = terrain();
        let mut s = state();
        s.things[0] = Where::At(Loc(1));
        let charge = Command::Charge { robot: R1, charger: Thing(0) };
        assert_eq!(once(&t, &charge, &mut s), INSTANT_FAIL);
        s.things[0] = Where::With(R1);
        s.bot_mut(R1).load = Some(Thing(0));
        s.bot_mut(R1).charge = 1.0;
        let mut rng = Rng::seed(9);
        while !run(&t, &charge, &mut s, 1.0, &mut rng).ok {}
        assert_eq!(s.bot(R1).charge, FULL_CHARGE);
        s.bot_mut(R1).at = Loc(2);
        assert!(once(&t, &Command::Put { robot: R1, thing: Thing(0) }, &mut s).ok);
        assert_eq!((s.pos(Thing(0)), s.bot(R1).load), (Where::At(Loc(2)), None));
        assert_eq!(once(&t, &Command::Put { robot: R1, thing: Thing(0) }, &mut s), INSTANT_FAIL);
        // Take needs a free hand and the thing here.
        s.bot_mut(R1).load = Some(Thing(2));
        assert_eq!(once(&t, &Command::Take { robot: R1, thing: Thing(0) }, &mut s), INSTANT_FAIL);
    }

    #[test]
    fn outcome_frequencies_follow_the_references_command_probabilities() {
        let t = terrain();
        let n = 20_000;
        let rate = |c: &Command, p_fly: f64| {
            let mut rng = Rng::seed(11);
            let ok = (0..n).filter(|_| run(&t, c, &mut state(), p_fly, &mut rng).ok).count();
            ok as f64 / n as f64
        };
        let close = |x: f64, p: f64| (x - p).abs() < 4.0 * (p * (1.0 - p) / n as f64).sqrt() + 1e-9;
        let mv = rate(&Command::Move { robot: R1, from: Loc(0), to: Loc(1) }, 1.0);
        assert!(close(mv, p::MOVE), "move {mv}");
        let dep = rate(&Command::Deposit { robot: R1 }, 1.0);
        assert!(close(dep, p::DEPOSIT), "deposit {dep}");
        let fly = rate(&Command::Fly { robot: UAV, from: Loc(0), to: Loc(1) }, p::FLY_STORM);
        assert!(close(fly, p::FLY_STORM), "fly {fly}");
        let ch = rate(&Command::Charge { robot: R1, charger: Thing(0) }, 1.0);
        assert!(close(ch, p::CHARGE), "charge {ch}");
    }
}
