//! The delivery robot, acting with the planner: `cargo run --example delivery [-- SEED]`.
//!
//! The domain (in `domain.rs`, with `methods.rs` and `world.rs`) is the
//! robot's know-how plus the expert's estimates. This program
//!
//! 1. builds the default scenario, and asks UPOM for the first decision of
//!    the `Deliver` task, printing every candidate with its Q and visits;
//! 2. builds a simulated building with its own truth ([`Building`]: which
//!    doors are really locked today, how well the card reader works, how
//!    fast the battery really drains), which the planner never sees;
//! 3. hands the task to the RAE actor (`rae::Actor`) on a simulated platform
//!    (`rae::SimPlatform`) over that building: the actor runs the very same
//!    method bodies, sends every command to the building, adopts what the
//!    robot reports, and asks UPOM at every choice between several instances;
//! 4. prints the decisions and the commands in time order, and the utility
//!    earned.

mod domain;

use domain::{
    route_seconds, routes, scenario, utility, Charger, Command, Delivery, Door, DoorState,
    Observation, Package, Place, Room, State, Task,
};
use opmodel::{describe, Seconds};
use rae::{Actor, ActorSettings, ChoiceBy, CommandId, Mode, SimPlatform};
use upom::{Decision, Settings};

/// The planner's settings for every decision.
fn planner(seed: u64) -> Settings {
    Settings {
        rollouts: Some(500),
        // The actor retries failed instances (`badge_through` even has a
        // retry count), so let rollouts do the same: a locked door then
        // costs a detour in simulation, as it does for real, instead of
        // failing the whole delivery.
        simulate_retries: true,
        seed,
        ..Settings::default()
    }
}

// ---------------------------------------------------------------------------
// The simulated building: the truth behind the platform
// ---------------------------------------------------------------------------

/// The ground truth of the simulated building. The planner reasons with the
/// domain's estimates; this is what the robot actually meets.
struct Building {
    robot: Room,
    battery: f64,
    docked: Option<Charger>,
    /// Which doors are really locked today.
    locked: [bool; Door::COUNT],
    /// How often each card reader really accepts the card.
    reader: [f64; Door::COUNT],
    /// Real battery use per second of driving (percent).
    drain_per_s: f64,
    /// Real driving takes this much longer than the map says.
    slowness: f64,
    parcels: Vec<(Package, Place)>,
    rng: opmodel::Rng,
    /// Outcomes of the commands under way: decided when a command starts,
    /// reported when it ends.
    running: Vec<(CommandId, Outcome)>,
    /// One line per executed command, in execution order.
    notes: Vec<String>,
}

/// How a command turns out in the building.
struct Outcome {
    ok: bool,
    seconds: f64,
    seen: Vec<Observation>,
    note: String,
}

impl Outcome {
    fn done(seconds: f64, note: impl Into<String>) -> Outcome {
        Outcome { ok: true, seconds, seen: Vec::new(), note: note.into() }
    }

    fn failed(seconds: f64, note: impl Into<String>) -> Outcome {
        Outcome { ok: false, seconds, seen: Vec::new(), note: note.into() }
    }

    fn seeing(mut self, o: Observation) -> Outcome {
        self.seen.push(o);
        self
    }
}

impl Building {
    /// Today's building: the shortcut is locked (as feared), so is the lab,
    /// and, unexpectedly, so is the corridor's office door (the estimates
    /// give that 5%). The battery drains 10% faster than estimated, and the
    /// lab's reader works a bit better than feared.
    fn today(start: &State, seed: u64) -> Building {
        let mut locked = [false; Door::COUNT];
        for d in [Door::Shortcut, Door::LobbyLab, Door::CorridorOffice] {
            locked[d.index()] = true;
        }
        let mut reader = [0.0; Door::COUNT];
        reader[Door::LobbyLab.index()] = 0.8;
        Building {
            robot: start.robot,
            battery: start.battery,
            docked: start.docked,
            locked,
            reader,
            drain_per_s: 0.55,
            slowness: 1.1,
            parcels: start.parcels.iter().map(|p| (p.package, p.at)).collect(),
            rng: opmodel::Rng::stream(seed, 1),
            running: Vec::new(),
            notes: Vec::new(),
        }
    }

    fn parcel(&mut self, package: Package) -> Option<&mut Place> {
        self.parcels.iter_mut().find(|(p, _)| *p == package).map(|(_, at)| at)
    }

    /// Run a command in the building.
    fn execute(&mut self, command: &Command) -> Outcome {
        let mut out = match *command {
            Command::Move(door) => self.drive(door),
            Command::Unlock(door) => {
                if door.other_side(self.robot).is_none() || !door.spec().card_reader {
                    Outcome::failed(0.0, "no reader here")
                } else if !self.locked[door.index()] || self.rng.chance(self.reader[door.index()]) {
                    self.locked[door.index()] = false;
                    Outcome::done(4.0, "reader green")
                        .seeing(Observation::Door(door, DoorState::Open))
                } else {
                    Outcome::failed(4.0, "reader red")
                        .seeing(Observation::Door(door, DoorState::Locked))
                }
            }
            Command::Pick(package) => {
                let robot = self.robot;
                let free = !self.parcels.iter().any(|(_, at)| *at == Place::Carried);
                match self.parcel(package) {
                    Some(at) if *at == Place::In(robot) && free => {
                        *at = Place::Carried;
                        Outcome::done(8.0, "grasped")
                            .seeing(Observation::Parcel(package, Place::Carried))
                    }
                    _ => Outcome::failed(0.0, "nothing to pick here"),
                }
            }
            Command::Drop(package) => {
                let robot = self.robot;
                match self.parcel(package) {
                    Some(at) if *at == Place::Carried => {
                        *at = Place::In(robot);
                        Outcome::done(5.0, format!("put down in the {robot:?}"))
                            .seeing(Observation::Parcel(package, Place::In(robot)))
                    }
                    _ => Outcome::failed(0.0, "not carrying it"),
                }
            }
            Command::Dock(dock) => {
                if self.robot != dock.room() {
                    Outcome::failed(0.0, "no dock here")
                } else {
                    self.docked = Some(dock);
                    Outcome::done(12.0, "plugged in")
                }
            }
            Command::Charge(dock) => {
                if self.docked != Some(dock) {
                    Outcome::failed(0.0, "not docked")
                } else {
                    let seconds = (100.0 - self.battery) / 2.0;
                    self.battery = 100.0;
                    Outcome::done(seconds, "full")
                }
            }
        };
        // The robot always reports where it is, its charge and its dock.
        out.seen.extend([
            Observation::RobotIn(self.robot),
            Observation::Battery(self.battery),
            Observation::Docked(self.docked),
        ]);
        out.note = format!("{} (battery {:.0}%)", out.note, self.battery);
        out
    }

    fn drive(&mut self, door: Door) -> Outcome {
        let Some(to) = door.other_side(self.robot) else {
            return Outcome::failed(0.0, "that door is not here");
        };
        if self.locked[door.index()] {
            return Outcome::failed(30.0, "the door is locked")
                .seeing(Observation::Door(door, DoorState::Locked));
        }
        let seconds = door.spec().seconds * self.slowness;
        let drain = seconds * self.drain_per_s;
        self.docked = None;
        if drain > self.battery {
            self.battery = 0.0;
            return Outcome::failed(seconds / 2.0, "battery flat");
        }
        self.battery -= drain;
        self.robot = to;
        Outcome::done(seconds, format!("now in the {to:?}"))
            .seeing(Observation::Door(door, DoorState::Open))
    }
}

/// The building behind `rae`'s discrete-event platform: a command's outcome
/// is decided when it starts (that says how long it takes) and reported when
/// the platform's clock reaches its end.
impl rae::World<Delivery> for Building {
    fn start(&mut self, id: CommandId, command: &Command, _now: Seconds) -> Option<Seconds> {
        let out = self.execute(command);
        let seconds = Seconds(out.seconds);
        self.notes.push(out.note.clone());
        self.running.push((id, out));
        Some(seconds)
    }

    fn finish(
        &mut self,
        id: CommandId,
        _command: &Command,
        _started: Seconds,
        _now: Seconds,
    ) -> rae::Report<Delivery> {
        match self.running.iter().position(|(i, _)| *i == id) {
            Some(i) => {
                let (_, out) = self.running.remove(i);
                rae::Report { ok: out.ok, observations: out.seen }
            }
            None => rae::Report { ok: false, observations: Vec::new() },
        }
    }
}

// ---------------------------------------------------------------------------
// The run
// ---------------------------------------------------------------------------

/// Print one of the actor's decisions with its candidates.
fn print_decision(d: &rae::DecisionLog<Delivery>) {
    let by = match d.by {
        ChoiceBy::Planner => format!("UPOM, {} rollouts", d.rollouts),
        other => format!("{other:?}"),
    };
    println!("  t={:>6.1}s  decide {:?} ({by}):", d.at.0, d.task);
    for (i, c) in d.candidates.iter().enumerate() {
        let mark = if i == d.chosen { "  <- chosen" } else { "" };
        println!("               Q {:>6.3}  visits {:>4}  {}{mark}", c.q, c.visits, c.instance);
    }
    if d.chosen != 0 {
        println!("               (without a planner: {})", d.candidates[0].instance);
    }
}

fn main() {
    let seed = match std::env::args().nth(1).map(|a| a.parse::<u64>()) {
        None => 7,
        Some(Ok(s)) => s,
        Some(Err(_)) => {
            eprintln!("usage: delivery [SEED]");
            std::process::exit(2);
        }
    };
    let domain = Delivery::default();
    let u = utility();
    let start = scenario();
    let m = domain.estimates();
    let root = Task::Deliver(Package::Letter);

    println!("Delivery robot, seed {seed}");
    println!(
        "  the Letter (reward 10) waits in the {:?} for the Office; battery {:.0}%",
        start.robot, start.battery
    );
    println!("  routes to the Office, in enumeration order (the planner's estimates):");
    for r in routes(Room::Mailroom, Room::Office) {
        let p_open: f64 = r.iter().map(|d| 1.0 - m.p_locked[d.index()]).product();
        println!("    {:>3.0} s  P(no door locked) {p_open:.2}  {r:?}", route_seconds(&r));
    }

    // 1. The first decision, planned on its own.
    let decision = Decision::fresh(root.clone(), start.clone());
    let answer = match upom::plan(&domain, &u, &decision, &planner(seed)) {
        Ok(a) => a,
        Err(e) => {
            eprintln!("planner error: {e}");
            std::process::exit(1);
        }
    };
    println!("\nthe first decision, planned on its own: {root:?}, {} rollouts", answer.rollouts);
    for (i, c) in answer.candidates.iter().enumerate() {
        let mark = if i == answer.chosen_index { "  <- chosen" } else { "" };
        println!(
            "  Q {:>6.3}  visits {:>4}  {}{mark}",
            c.q,
            c.visits,
            describe(&domain, &c.instance)
        );
    }
    println!("  UPOM chooses {}", describe(&domain, &answer.chosen));

    // 2.-3. Act in today's building.
    let building = Building::today(&start, seed);
    let truth: Vec<Door> = Door::ALL.into_iter().filter(|d| building.locked[d.index()]).collect();
    println!("\nacting (rae::Actor, planning every choice again with its own seeds);");
    println!("today (unknown to the planner) these doors are locked: {truth:?}");
    let settings = ActorSettings { seed, ..ActorSettings::new(Mode::Plan(planner(seed))) };
    let mut actor = match Actor::new(&domain, u, settings, SimPlatform::new(building), start) {
        Ok(a) => a,
        Err(e) => {
            eprintln!("actor error: {e}");
            std::process::exit(1);
        }
    };
    actor.submit(root);
    if let Err(e) = actor.run_until_idle() {
        eprintln!("actor error: {e}");
        std::process::exit(1);
    }

    // 4. The trace: decisions and commands in time order (a decision is
    // printed before the command dispatched at the same instant).
    let notes = actor.platform().world.notes.clone();
    let final_state = actor.state().clone();
    let report = actor.into_report();
    let mut decisions = report.decisions.iter().peekable();
    for (k, c) in report.commands.iter().enumerate() {
        while let Some(d) = decisions.next_if(|d| d.at.0 <= c.dispatched.0) {
            print_decision(d);
        }
        let status = match c.ok {
            Some(true) => "ok",
            Some(false) if c.timed_out => "TIMEOUT",
            Some(false) => "FAILED",
            None => "?",
        };
        let end = c.ended.map_or(f64::NAN, |t| t.0);
        let note = notes.get(k).map_or("", String::as_str);
        println!("  t={end:>6.1}s  {:<22} {status:<6} {note}", format!("{:?}", c.command));
    }
    decisions.for_each(print_decision);
    for p in &report.problems {
        println!("  problem: {p:?}");
    }

    let root = &report.roots[0];
    let outcome = match &root.outcome {
        Some(Ok(())) => "done".to_string(),
        Some(Err(f)) => format!("failed ({f})"),
        None => "unfinished".to_string(),
    };
    let letter = final_state.parcel(Package::Letter).map(|p| p.at);
    println!(
        "\nDeliver(Letter) {outcome} at t={:.1}s: the Letter is {letter:?}; {} commands, {} planned decisions",
        report.finished_at().0,
        report.commands.len(),
        report.decisions.len()
    );
    println!("reward {:.1}, utility earned {:.3}", root.reward, report.utility());
    println!("(planning took {:.0} ms of wall time)", (report.planning_s() + answer.wall_s) * 1e3);
    // A failed delivery is an outcome of acting, not an error of this
    // program; an unfinished task or a problem the actor met is.
    if root.outcome.is_none() || !report.problems.is_empty() {
        std::process::exit(1);
    }
}
