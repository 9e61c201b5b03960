//! Unit tests of the commands: preconditions, effects, outcome frequencies.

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
    assert_eq!(
        once(&t, &Command::Fly { robot: R1, from: Loc(1), to: Loc(2) }, &mut s),
        INSTANT_FAIL
    );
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
