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
#[derive(Debug, PartialEq, Serialize, Deserialize)]
pub struct State {
    /// By [`Robot`] index.
    pub robots: Vec<Bot>,
    /// By [`Thing`] index.
    pub things: Vec<Where>,
}

// Field-wise clone_from: the planner resets a rollout's state with it.
opmodel::clone_reusing!(State { robots, things });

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
        Command::Take { robot, thing } | Command::Put { robot, thing } => {
            (vec![robot], Some(thing))
        }
        Command::TransferData { from, to } => (vec![from, to], None),
        Command::Fail => (vec![], None),
    }
}

#[cfg(test)]
#[path = "state_tests.rs"]
mod tests;
