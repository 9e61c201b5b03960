//! The delivery robot, acting with the planner: `cargo run --example delivery [-- SEED]`.
//!
//! The domain (in `domain.rs`, with `methods.rs` and `world.rs`) is the
//! robot's know-how plus the expert's estimates. This program
//!
//! 1. builds the default scenario, and asks UPOM for the first decision of
//!    the `Deliver` task, printing every candidate with its Q and visits;
//! 2. builds a simulated building with its own truth (`sim::Building`
//!    over `sim::Truth::today`: which doors are really locked today, how
//!    well the card reader works, how fast the battery really drains),
//!    which the planner never sees;
//! 3. hands the task to the RAE actor (`rae::Actor`) on a simulated platform
//!    (`rae::SimPlatform`) over that building: the actor runs the very same
//!    method bodies, sends every command to the building, adopts what the
//!    robot reports, and asks UPOM at every choice between several instances;
//! 4. prints the decisions and the commands in time order, and the utility
//!    earned.

mod domain;

use domain::sim::{Building, Scenario};
use domain::{utility, Delivery, Package, Room, Task};
use opmodel::describe;
use rae::{Actor, ActorSettings, ChoiceBy, Mode, SimPlatform};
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
    let shipped = Scenario::shipped();
    let domain = shipped.domain();
    let u = utility();
    let start = shipped.start.clone();
    let map = domain.map();
    let root = Task::Deliver(Package::Letter);

    println!("Delivery robot, seed {seed}");
    println!(
        "  the Letter (reward 10) waits in the {:?} for the Office; battery {:.0}%",
        start.robot, start.battery
    );
    println!("  routes to the Office, in enumeration order (the planner's estimates):");
    for r in map.routes(Room::Mailroom, Room::Office) {
        let p_open: f64 = r.iter().filter_map(|&d| map.door(d)).map(|d| 1.0 - d.p_locked).product();
        println!("    {:>3.0} s  P(no door locked) {p_open:.2}  {r:?}", map.route_seconds(&r));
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
    let building = Building::new(map, &shipped.truth, &start, seed);
    let truth = shipped.truth.locked();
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
