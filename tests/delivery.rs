//! Tests of the delivery-robot example domain (`examples/delivery/domain.rs`):
//! instance enumeration and preconditions, command models, reward,
//! observations, heuristic, and what the planner makes of it.

#[path = "../examples/delivery/domain.rs"]
mod domain;

use domain::*;
use opmodel::{
    describe, instances, AbortKind, Domain, Ended, Entry, Executed, Instance, Label, Live, Rng,
    Runner, Seconds,
};
use upom::{Decision, RolloutEnd, Settings};

// ---------------------------------------------------------------------------
// Helpers
// ---------------------------------------------------------------------------

/// The instances of `task` in `state`, by name.
fn names(d: &Delivery, task: Task, state: &State) -> Vec<String> {
    instances(d, &task, state).iter().map(|i| describe(d, i)).collect()
}

fn route_name(route: &[Door]) -> String {
    format!("via(Route({route:?}))")
}

const SHORTCUT: [Door; 1] = [Door::Shortcut];
const CORRIDOR: [Door; 3] = [Door::MailroomLobby, Door::LobbyCorridor, Door::CorridorOffice];
const LAB: [Door; 3] = [Door::MailroomLobby, Door::LobbyLab, Door::LabOffice];

/// A live driver for tests: commands are sampled from the domain's own
/// models, choices are made by `policy` (`None` stops the run there).
struct Scripted<F> {
    rng: Rng,
    policy: F,
    retries: bool,
    choices: u32,
}

type Policy<'a> = dyn FnMut(u32, &Task, &[Instance<Delivery>], &State) -> Option<usize> + 'a;

impl<F> Live<Delivery> for Scripted<F>
where
    F: FnMut(u32, &Task, &[Instance<Delivery>], &State) -> Option<usize>,
{
    fn retries_failures(&self) -> bool {
        self.retries
    }

    fn choose(
        &mut self,
        task: &Task,
        candidates: &[Instance<Delivery>],
        state: &State,
    ) -> Result<usize, AbortKind> {
        let k = self.choices;
        self.choices += 1;
        (self.policy)(k, task, candidates, state).ok_or(AbortKind::Stop)
    }

    fn command(
        &mut self,
        domain: &Delivery,
        command: &Command,
        state: &mut State,
    ) -> Result<Executed, AbortKind> {
        let s = domain.model(command, state, &mut self.rng);
        Ok(Executed { ok: s.ok, cost: s.cost, label: s.label })
    }
}

/// Run `decision` on with an actor-like driver (failed instances are
/// retried) until `policy` declines a choice or the root task ends; the
/// record grows by what happened. Returns how the run ended and its utility.
fn advance(
    d: &Delivery,
    decision: &mut Decision<Delivery>,
    seed: u64,
    policy: &mut Policy<'_>,
) -> (Ended, f64) {
    let u = utility();
    let live = Scripted { rng: Rng::seed(seed), policy, retries: true, choices: 0 };
    let mut runner =
        Runner::new(d, &u, &decision.record, &decision.state, decision.time, live).recording(true);
    let ended = runner.run();
    assert!(runner.divergence().is_none(), "diverged: {:?}", runner.divergence());
    assert!(runner.panics().is_empty(), "panicked: {:?}", runner.panics());
    let value = runner.value(&ended);
    let tail = runner.take_tail();
    let (state, time) = (runner.state().clone(), runner.time());
    drop(runner);
    decision.record.entries.extend(tail);
    decision.state = state;
    decision.time = time;
    (ended, value)
}

fn index_of(d: &Delivery, cands: &[Instance<Delivery>], name: &str) -> Option<usize> {
    cands.iter().position(|c| describe(d, c) == name)
}

/// The decision an actor faces after picking up the letter: which way to
/// the office? (The record holds `Deliver`, its `deliver` instance, the
/// pick, and the `GoTo(Office)` sub-task waiting for a choice.)
fn route_decision(d: &Delivery, seed: u64) -> Decision<Delivery> {
    let mut decision = Decision::fresh(Task::Deliver(Package::Letter), scenario());
    let (ended, _) = advance(d, &mut decision, seed, &mut |_, task, cands, _| match task {
        Task::Deliver(_) => index_of(d, cands, "deliver"),
        _ => None,
    });
    assert_eq!(ended, Ended::Aborted(AbortKind::Stop));
    assert!(
        matches!(decision.record.entries.last(), Some(Entry::Task(Task::GoTo(Room::Office)))),
        "the record should end at the GoTo(Office) choice: {:?}",
        decision.record
    );
    assert_eq!(decision.state.carrying(), Some(Package::Letter));
    decision
}

fn settings(seed: u64, rollouts: u32, simulate_retries: bool) -> Settings {
    Settings { simulate_retries, ..Settings::default().with_rollouts(rollouts).with_seed(seed) }
}

/// An expert's policy for the choices after the route: badge at a reader
/// rather than wait in front of a possibly locked door; otherwise the first
/// instance.
fn expert(d: &Delivery, cands: &[Instance<Delivery>]) -> usize {
    index_of(d, cands, "badge_through").unwrap_or(0)
}

// ---------------------------------------------------------------------------
// Enumeration and preconditions
// ---------------------------------------------------------------------------

#[test]
fn routes_are_simple_connected_and_shortest_first() {
    let map = Map::shipped();
    let routes = |from, to| map.routes(from, to);
    assert_eq!(
        routes(Room::Mailroom, Room::Office),
        vec![SHORTCUT.to_vec(), CORRIDOR.to_vec(), LAB.to_vec()]
    );
    let rooms = [Room::Mailroom, Room::Lobby, Room::Corridor, Room::Lab, Room::Office];
    for from in rooms {
        assert!(routes(from, from).is_empty());
        for to in rooms.into_iter().filter(|&r| r != from) {
            let rs = routes(from, to);
            assert!(!rs.is_empty(), "{from:?} -> {to:?} has no route");
            for w in rs.windows(2) {
                let (a, b) = (map.route_seconds(&w[0]), map.route_seconds(&w[1]));
                assert!(a <= b, "not sorted: {rs:?}");
            }
            for r in &rs {
                let mut at = from;
                let mut seen = vec![from];
                for door in r {
                    at = map
                        .other_side(*door, at)
                        .expect("each door is in the room the route reached");
                    assert!(!seen.contains(&at), "{r:?} visits {at:?} twice");
                    seen.push(at);
                }
                assert_eq!(at, to, "{r:?} does not end at {to:?}");
            }
        }
    }
}

#[test]
fn goto_instances_are_the_routes_in_order_the_shortcut_first() {
    let d = Delivery::default();
    let s = scenario();
    assert_eq!(
        names(&d, Task::GoTo(Room::Office), &s),
        vec![route_name(&SHORTCUT), route_name(&CORRIDOR), route_name(&LAB)]
    );
    // Already there: nothing to choose.
    assert_eq!(names(&d, Task::GoTo(Room::Mailroom), &s), vec!["already_there"]);
}

#[test]
fn low_battery_excludes_long_routes_and_offers_recharging() {
    let d = Delivery::default();
    let mut s = scenario();
    // Needs: shortcut 10 + 10 reserve, corridor 17.5 + 10, lab 20 + 10.
    s.battery = 28.0;
    assert_eq!(
        names(&d, Task::GoTo(Room::Office), &s),
        vec![route_name(&SHORTCUT), route_name(&CORRIDOR), "recharge_first".into()]
    );
    s.battery = 25.0;
    assert_eq!(
        names(&d, Task::GoTo(Room::Office), &s),
        vec![route_name(&SHORTCUT), "recharge_first".into()]
    );
    s.battery = 5.0;
    assert_eq!(names(&d, Task::GoTo(Room::Office), &s), vec!["recharge_first"]);
    // The corridor dock is 20 s (10%) away: out of reach; the mailroom's is here.
    assert_eq!(names(&d, Task::Recharge, &s), vec!["charge_at(Charger(MailroomDock))"]);
    s.battery = 45.0;
    assert_eq!(
        names(&d, Task::Recharge, &s),
        vec!["charge_at(Charger(MailroomDock))", "charge_at(Charger(CorridorDock))"]
    );
}

#[test]
fn trips_to_a_dock_need_no_reserve_and_never_recharge_first() {
    let d = Delivery::default();
    let mut s = scenario();
    s.battery = 12.0; // Mailroom -> Corridor drains 10: fine without a reserve
    assert_eq!(
        names(&d, Task::GoTo(Room::Corridor), &s),
        vec![route_name(&[Door::MailroomLobby, Door::LobbyCorridor])]
    );
    // Going to the lobby (no dock) keeps the reserve: 5 + 10 > 12.
    assert_eq!(names(&d, Task::GoTo(Room::Lobby), &s), vec!["recharge_first"]);
}

#[test]
fn known_locked_doors_are_excluded() {
    let d = Delivery::default();
    let mut s = scenario();
    s.set_door(d.map(), Door::Shortcut, DoorState::Locked);
    assert_eq!(
        names(&d, Task::GoTo(Room::Office), &s),
        vec![route_name(&CORRIDOR), route_name(&LAB)]
    );
    // No reader at the shortcut: once it is known locked, no way through.
    assert!(names(&d, Task::Pass(Door::Shortcut), &s).is_empty());
    s.set_door(d.map(), Door::CorridorOffice, DoorState::Locked);
    assert_eq!(names(&d, Task::GoTo(Room::Office), &s), vec![route_name(&LAB)]);

    // The lab door has a reader: badge when it is locked, push when it is
    // open, either when it has not been seen.
    s.robot = Room::Lobby;
    assert_eq!(names(&d, Task::Pass(Door::LobbyLab), &s), vec!["push_through", "badge_through"]);
    s.set_door(d.map(), Door::LobbyLab, DoorState::Locked);
    assert_eq!(names(&d, Task::Pass(Door::LobbyLab), &s), vec!["badge_through"]);
    s.set_door(d.map(), Door::LobbyLab, DoorState::Open);
    assert_eq!(names(&d, Task::Pass(Door::LobbyLab), &s), vec!["push_through"]);
    // And a door elsewhere cannot be passed from here.
    assert!(names(&d, Task::Pass(Door::LabOffice), &s).is_empty());
}

#[test]
fn deliver_variants_and_retry_counts() {
    let d = Delivery::default();
    let mut s = scenario();
    assert_eq!(
        names(&d, Task::Deliver(Package::Letter), &s),
        vec!["deliver", "leave_at_reception"]
    );
    assert!(names(&d, Task::Deliver(Package::Toner), &s).is_empty(), "no such parcel");
    s.parcels[0].destination = RECEPTION;
    assert_eq!(names(&d, Task::Deliver(Package::Letter), &s), vec!["deliver"]);
    s.parcels[0].at = Place::In(RECEPTION);
    assert!(names(&d, Task::Deliver(Package::Letter), &s).is_empty(), "already delivered");

    for m in d.methods() {
        let want = if m.name() == "badge_through" { 2 } else { 0 };
        assert_eq!(m.retry_count(), want, "{}", m.name());
    }
}

// ---------------------------------------------------------------------------
// Command models
// ---------------------------------------------------------------------------

const N: usize = 20_000;

#[test]
fn moving_through_an_unseen_door_finds_it_locked_as_often_as_estimated() {
    let d = Delivery::default();
    let m = d.estimates();
    let mut rng = Rng::seed(11);
    let (mut locked, mut drains) = (0usize, Vec::new());
    for _ in 0..N {
        let mut s = scenario();
        let out = d.model(&Command::Move(Door::Shortcut), &mut s, &mut rng);
        if out.ok {
            assert_eq!(out.cost, Seconds(20.0));
            assert_eq!(out.label, Label::OK);
            assert_eq!(s.robot, Room::Office);
            assert_eq!(s.door(d.map(), Door::Shortcut), DoorState::Open);
            let drain = 45.0 - s.battery;
            assert!((9.0..=13.0).contains(&drain), "drain {drain}");
            drains.push(drain);
        } else {
            locked += 1;
            assert_eq!(out.cost, Seconds(m.locked_s));
            assert_eq!(out.label, LOCKED);
            assert_eq!(s.robot, Room::Mailroom, "a locked door keeps the robot here");
            assert_eq!(s.door(d.map(), Door::Shortcut), DoorState::Locked);
            assert_eq!(s.battery, 45.0);
        }
    }
    let p = locked as f64 / N as f64;
    assert!((p - 0.8).abs() < 0.015, "P(locked) = {p}");
    let mean = drains.iter().sum::<f64>() / drains.len() as f64;
    assert!((mean - 11.0).abs() < 0.1, "mean drain {mean}, want 20 s * 0.5 %/s * 1.1");

    // A door seen open is never locked; one known locked always is.
    let mut s = scenario();
    s.set_door(d.map(), Door::Shortcut, DoorState::Open);
    for _ in 0..100 {
        let mut t = s.clone();
        assert!(d.model(&Command::Move(Door::Shortcut), &mut t, &mut rng).ok);
    }
    s.set_door(d.map(), Door::Shortcut, DoorState::Locked);
    for _ in 0..100 {
        assert!(!d.model(&Command::Move(Door::Shortcut), &mut s.clone(), &mut rng).ok);
    }
    // A door that is not in the robot's room: fails at once, costs nothing.
    let mut t = scenario();
    let out = d.model(&Command::Move(Door::LabOffice), &mut t, &mut rng);
    assert!(!out.ok);
    assert_eq!(out.cost, Seconds(0.0));
    assert_eq!(t, scenario());
}

#[test]
fn the_card_reader_works_as_estimated() {
    let d = Delivery::default();
    let mut rng = Rng::seed(12);
    let mut lobby = scenario();
    lobby.robot = Room::Lobby;
    let rate = |start: &State, rng: &mut Rng| {
        let mut ok = 0;
        for _ in 0..N {
            let mut s = start.clone();
            let out = d.model(&Command::Unlock(Door::LobbyLab), &mut s, rng);
            assert_eq!(out.cost, Seconds(d.estimates().unlock_s));
            if out.ok {
                ok += 1;
                assert_eq!(s.door(d.map(), Door::LobbyLab), DoorState::Open);
            } else {
                assert_eq!(out.label, LOCKED);
                assert_eq!(s.door(d.map(), Door::LobbyLab), DoorState::Locked);
            }
            assert_eq!(s.robot, Room::Lobby);
        }
        ok as f64 / N as f64
    };
    // Unseen: open anyway (40%), or locked and the card works (60% * 70%).
    let p = rate(&lobby, &mut rng);
    assert!((p - 0.82).abs() < 0.015, "P(unlock | unseen) = {p}");
    lobby.set_door(d.map(), Door::LobbyLab, DoorState::Locked);
    let p = rate(&lobby, &mut rng);
    assert!((p - 0.7).abs() < 0.015, "P(unlock | locked) = {p}");
    // No reader: nothing to swipe.
    let mut s = scenario();
    let out = d.model(&Command::Unlock(Door::Shortcut), &mut s, &mut rng);
    assert!(!out.ok);
    assert_eq!(out.cost, Seconds(0.0));
}

#[test]
fn pick_drop_dock_and_charge_have_their_costs_odds_and_effects() {
    let d = Delivery::default();
    let m = d.estimates().clone();
    let mut rng = Rng::seed(13);
    let (mut picked, mut docked) = (0, 0);
    for _ in 0..N {
        let mut s = scenario();
        let out = d.model(&Command::Pick(Package::Letter), &mut s, &mut rng);
        assert_eq!(out.cost, Seconds(m.pick_s));
        assert_eq!(out.ok, s.carrying() == Some(Package::Letter));
        picked += usize::from(out.ok);
        let out = d.model(&Command::Dock(Charger::MailroomDock), &mut s, &mut rng);
        assert_eq!(out.cost, Seconds(m.dock_s));
        assert_eq!(out.ok, s.docked == Some(Charger::MailroomDock));
        docked += usize::from(out.ok);
    }
    let (pp, pd) = (picked as f64 / N as f64, docked as f64 / N as f64);
    assert!((pp - 0.95).abs() < 0.01, "P(pick) = {pp}");
    assert!((pd - 0.9).abs() < 0.01, "P(dock) = {pd}");

    // Charging takes (100 - charge) / rate and fills the battery.
    let mut s = scenario();
    s.docked = Some(Charger::MailroomDock);
    let out = d.model(&Command::Charge(Charger::MailroomDock), &mut s, &mut rng);
    assert!(out.ok);
    assert_eq!(out.cost, Seconds(55.0 / m.charge_per_s));
    assert_eq!(s.battery, 100.0);
    // Driving off undocks.
    s.set_door(d.map(), Door::MailroomLobby, DoorState::Open);
    assert!(d.model(&Command::Move(Door::MailroomLobby), &mut s, &mut rng).ok);
    assert_eq!(s.docked, None);

    // Drop puts the carried parcel in the robot's room.
    let mut s = scenario();
    s.parcels[0].at = Place::Carried;
    s.robot = Room::Lab;
    let out = d.model(&Command::Drop(Package::Letter), &mut s, &mut rng);
    assert!(out.ok);
    assert_eq!(out.cost, Seconds(m.drop_s));
    assert_eq!(s.parcel(Package::Letter).map(|p| p.at), Some(Place::In(Room::Lab)));

    // Preconditions: each of these fails at once, costs nothing, changes nothing.
    let mut elsewhere = scenario();
    elsewhere.robot = Room::Lobby;
    let mut carrying = scenario();
    carrying.parcels.push(Parcel {
        package: Package::Toner,
        at: Place::Carried,
        destination: Room::Lab,
        reward: 4.0,
    });
    for (state, command) in [
        (elsewhere.clone(), Command::Pick(Package::Letter)), // not here
        (carrying, Command::Pick(Package::Letter)),          // hands full
        (scenario(), Command::Drop(Package::Letter)),        // not carried
        (elsewhere, Command::Dock(Charger::MailroomDock)),   // no such dock here
        (scenario(), Command::Charge(Charger::MailroomDock)), // not docked
    ] {
        let mut s = state.clone();
        let out = d.model(&command, &mut s, &mut rng);
        assert!(!out.ok, "{command:?} should fail");
        assert_eq!(out.cost, Seconds(0.0), "{command:?}");
        assert_eq!(s, state, "{command:?} changed the state");
    }
}

#[test]
fn a_flat_battery_strands_the_robot() {
    let d = Delivery::default();
    let mut rng = Rng::seed(14);
    let mut s = scenario();
    s.battery = 1.0;
    s.set_door(d.map(), Door::MailroomLobby, DoorState::Open);
    let out = d.model(&Command::Move(Door::MailroomLobby), &mut s, &mut rng);
    assert!(!out.ok);
    assert_eq!(out.label, FLAT);
    assert_eq!(out.cost, Seconds(5.0), "half the way");
    assert_eq!((s.robot, s.battery), (Room::Mailroom, 0.0));
    let out = d.model(&Command::Move(Door::MailroomLobby), &mut s, &mut rng);
    assert!(!out.ok);
    assert_eq!(out.label, FLAT);
    assert_eq!(
        d.heuristic(&Task::Deliver(Package::Letter), &Task::Deliver(Package::Letter), &s),
        0.0
    );
}

// ---------------------------------------------------------------------------
// Reward, observations, heuristic, utility
// ---------------------------------------------------------------------------

#[test]
fn reward_is_earned_by_a_drop_at_the_destination_or_a_share_at_reception() {
    let d = Delivery::default();
    let drop = Command::Drop(Package::Letter);
    let at = |room: Room| {
        let mut s = scenario();
        s.parcels[0].at = Place::In(room);
        s
    };
    assert_eq!(d.reward(&drop, true, &at(Room::Office)), 10.0);
    assert!((d.reward(&drop, true, &at(RECEPTION)) - 3.0).abs() < 1e-12);
    assert_eq!(d.reward(&drop, true, &at(Room::Lab)), 0.0);
    assert_eq!(d.reward(&drop, false, &at(Room::Office)), 0.0, "a failed drop earns nothing");
    assert_eq!(d.reward(&Command::Move(Door::Shortcut), true, &at(Room::Office)), 0.0);
    assert_eq!(d.reward(&Command::Drop(Package::Toner), true, &at(Room::Office)), 0.0);
}

#[test]
fn observations_update_the_state() {
    let d = Delivery::default();
    let mut s = scenario();
    for o in [
        Observation::RobotIn(Room::Corridor),
        Observation::Battery(120.0),
        Observation::Docked(Some(Charger::CorridorDock)),
        Observation::Door(Door::CorridorOffice, DoorState::Locked),
        Observation::Parcel(Package::Letter, Place::Carried),
        Observation::Parcel(Package::Toner, Place::Carried), // unknown parcel: ignored
    ] {
        d.observe(&mut s, &o);
    }
    let mut want = scenario();
    want.robot = Room::Corridor;
    want.battery = 100.0; // clamped
    want.docked = Some(Charger::CorridorDock);
    want.set_door(d.map(), Door::CorridorOffice, DoorState::Locked);
    want.parcels[0].at = Place::Carried;
    assert_eq!(s, want);
}

#[test]
fn the_heuristic_credits_undelivered_parcels() {
    let d = Delivery::default();
    let task = Task::Deliver(Package::Letter);
    let mut s = scenario();
    assert!(
        (d.heuristic(&Task::Deliver(Package::Letter), &task, &s) - 1.0).abs() < 1e-12,
        "10 * 0.2 * half"
    );
    s.parcels[0].at = Place::Carried;
    assert!((d.heuristic(&Task::Deliver(Package::Letter), &task, &s) - 2.0).abs() < 1e-12);
    s.parcels[0].at = Place::In(Room::Office);
    assert_eq!(d.heuristic(&Task::Deliver(Package::Letter), &task, &s), 0.0);

    // A planner whose depth limit cuts every rollout after the first choice
    // scores each candidate with exactly the heuristic.
    let decision = Decision::fresh(task, scenario());
    let settings = Settings { depth: 1, record_rollouts: true, ..settings(1, 50, false) };
    let answer = upom::plan(&d, &utility(), &decision, &settings).expect("plans");
    assert!(answer.records.iter().all(|r| r.end == RolloutEnd::DepthCut));
    for c in &answer.candidates {
        assert!((c.q - 1.0).abs() < 1e-12, "Q {}", c.q);
    }
}

#[test]
fn the_utility_decays_with_time_and_stops_at_the_limit() {
    let u = utility();
    assert_eq!(u.time_limit(), Some(Seconds(600.0)));
    let mut e = opmodel::Earned::default();
    u.book(&mut e, Seconds(35.0), 10.0, Seconds(35.0));
    let want = 10.0 * (0.2 + 0.8 * (-0.7f64).exp());
    assert!((u.value(&e, true) - want).abs() < 1e-12);
    assert!((u.value(&e, false) - want).abs() < 1e-12, "a failure keeps what was delivered");
    u.book(&mut e, Seconds(0.0), 10.0, Seconds(601.0));
    assert!((u.value(&e, true) - want).abs() < 1e-12, "nothing counts after the limit");
}

// ---------------------------------------------------------------------------
// Acting and planning
// ---------------------------------------------------------------------------

/// Mean utility of taking route `k` at the route decision and following the
/// expert's policy afterwards, over `runs` runs sampled from the models.
fn brute_force(d: &Delivery, decision: &Decision<Delivery>, k: usize, runs: u64) -> f64 {
    let mut total = 0.0;
    for seed in 0..runs {
        let mut dec = decision.clone();
        let (ended, value) = advance(d, &mut dec, 1000 + seed, &mut |i, _, cands, _| {
            Some(if i == 0 { k } else { expert(d, cands) })
        });
        assert!(matches!(ended, Ended::Done(_)), "{ended:?}");
        total += value;
    }
    total / runs as f64
}

#[test]
fn the_first_route_is_not_the_best_one() {
    let d = Delivery::default();
    let decision = route_decision(&d, 3);
    let values: Vec<f64> = (0..3).map(|k| brute_force(&d, &decision, k, 4000)).collect();
    // Shortcut (probably locked), corridor (probably open), lab (reader).
    let best = (0..3).max_by(|&a, &b| values[a].total_cmp(&values[b])).expect("three routes");
    assert_eq!(best, 1, "the corridor should be best: {values:?}");
    assert!(values[1] > values[0] + 0.4, "clearly better than the shortcut: {values:?}");
    assert!(values[1] > values[2] + 0.2, "and than the lab: {values:?}");
}

#[test]
fn the_planner_prefers_the_better_route_over_the_first_enumerated_one() {
    let d = Delivery::default();
    let u = utility();
    for simulate_retries in [false, true] {
        let mut best = 0;
        for seed in 0..20 {
            let decision = route_decision(&d, seed);
            let answer = upom::plan(&d, &u, &decision, &settings(seed, 500, simulate_retries))
                .expect("plans");
            let names: Vec<String> =
                answer.candidates.iter().map(|c| describe(&d, &c.instance)).collect();
            assert_eq!(names[0], route_name(&SHORTCUT), "the naive choice is the shortcut");
            assert!(answer.found_utility);
            if describe(&d, &answer.chosen) == route_name(&CORRIDOR) {
                best += 1;
            }
        }
        assert!(
            best >= 18,
            "corridor chosen in {best}/20 seeds (simulate_retries {simulate_retries})"
        );
    }
}

#[test]
fn the_planner_prefers_delivering_to_leaving_at_reception() {
    let d = Delivery::default();
    let decision = Decision::fresh(Task::Deliver(Package::Letter), scenario());
    let answer = upom::plan(&d, &utility(), &decision, &settings(5, 500, true)).expect("plans");
    assert_eq!(describe(&d, &answer.chosen), "deliver");
    let q: Vec<f64> = answer.candidates.iter().map(|c| c.q).collect();
    assert!(q[0] > q[1] + 1.0, "{q:?}");
}

#[test]
fn a_decision_survives_a_save_and_load() {
    let d = Delivery::default();
    let decision = route_decision(&d, 4);
    let path = std::env::temp_dir().join(format!("delivery-decision-{}.json", std::process::id()));
    decision.save(&path).expect("saves");
    let loaded: Decision<Delivery> = Decision::load(&path).expect("loads");
    std::fs::remove_file(&path).ok();
    assert_eq!(loaded.state, decision.state);
    assert_eq!(loaded.time, decision.time);
    assert_eq!(loaded.record.root, decision.record.root);
    assert_eq!(*loaded.record.start, *decision.record.start);
    assert_eq!(
        serde_json::to_string(&loaded).expect("json"),
        serde_json::to_string(&decision).expect("json")
    );
    // The loaded decision plans exactly like the original.
    let (u, s) = (utility(), settings(9, 300, true));
    let a = upom::plan(&d, &u, &decision, &s).expect("plans");
    let b = upom::plan(&d, &u, &loaded, &s).expect("plans");
    assert_eq!(a.chosen, b.chosen);
    let stats = |x: &upom::Answer<Delivery>| -> Vec<(f64, u32)> {
        x.candidates.iter().map(|c| (c.q, c.visits)).collect()
    };
    assert_eq!(stats(&a), stats(&b));
}

/// The decision after the corridor route failed at a locked office door:
/// the robot is in the corridor and `GoTo(Office)` needs another instance.
fn after_a_locked_door(seed: u64) -> Decision<Delivery> {
    // Record the run in a world where that door is surely locked ...
    let mut map = Map::shipped();
    map.door_mut(Door::CorridorOffice).expect("a door of the shipped map").p_locked = 1.0;
    let surely_locked = Delivery::new(map, Model::default());
    let d = &surely_locked;
    let mut decision = route_decision(d, seed);
    let mut first = true;
    let (ended, _) = advance(d, &mut decision, seed, &mut |_, task, cands, _| match task {
        Task::GoTo(Room::Office) if first => {
            first = false;
            index_of(d, cands, &route_name(&CORRIDOR))
        }
        Task::GoTo(Room::Office) => None,
        _ => Some(0),
    });
    assert_eq!(ended, Ended::Aborted(AbortKind::Stop));
    // ... which the default domain replays just the same: bodies only see
    // what the record answers.
    assert_eq!(decision.state.robot, Room::Corridor);
    assert_eq!(decision.state.door(d.map(), Door::CorridorOffice), DoorState::Locked);
    assert!(matches!(decision.record.entries.last(), Some(Entry::AttemptEnd { ok: false })));
    decision
}

#[test]
fn after_a_locked_door_the_planner_replans_from_where_the_robot_is() {
    let d = Delivery::default();
    for seed in 0..5 {
        let decision = after_a_locked_door(seed);
        let answer =
            upom::plan(&d, &utility(), &decision, &settings(seed, 300, true)).expect("plans");
        let names: Vec<String> =
            answer.candidates.iter().map(|c| describe(&d, &c.instance)).collect();
        assert!(!names.is_empty());
        for c in &answer.candidates {
            if let Params::Route(r) = &c.instance.params {
                assert!(!r.contains(&Door::CorridorOffice), "{names:?}");
                assert_eq!(r[0], Door::LobbyCorridor, "routes start in the corridor: {names:?}");
            }
        }
        assert!(answer.found_utility, "{names:?}");
    }
}

/// A world for `rae`'s simulated platform whose truth is sampled from the
/// domain's own model (doors are decided when first met), reporting the
/// whole state after every command.
struct ModelWorld {
    domain: Delivery,
    truth: State,
    rng: Rng,
    running: Vec<(rae::CommandId, bool)>,
}

impl ModelWorld {
    fn new(seed: u64) -> ModelWorld {
        ModelWorld {
            domain: Delivery::default(),
            truth: scenario(),
            rng: Rng::stream(seed, 77),
            running: Vec::new(),
        }
    }
}

impl rae::World<Delivery> for ModelWorld {
    fn start(&mut self, id: rae::CommandId, command: &Command, _: Seconds) -> Option<Seconds> {
        let out = self.domain.model(command, &mut self.truth, &mut self.rng);
        self.running.push((id, out.ok));
        Some(out.cost)
    }

    fn finish(
        &mut self,
        id: rae::CommandId,
        _: &Command,
        _: Seconds,
        _: Seconds,
    ) -> rae::Report<Delivery> {
        let i = self.running.iter().position(|(c, _)| *c == id);
        let ok = i.is_some_and(|i| self.running.remove(i).1);
        let t = &self.truth;
        let mut observations = vec![
            Observation::RobotIn(t.robot),
            Observation::Battery(t.battery),
            Observation::Docked(t.docked),
        ];
        let map = self.domain.map();
        observations
            .extend(map.doors.iter().map(|d| Observation::Door(d.name, t.door(map, d.name))));
        observations.extend(t.parcels.iter().map(|p| Observation::Parcel(p.package, p.at)));
        rae::Report { ok, observations }
    }
}

/// Deliver the letter with the RAE actor in a model-sampled world.
fn act(mode: rae::Mode, seed: u64) -> rae::RunReport<Delivery> {
    let d = Delivery::default();
    let settings = rae::ActorSettings { seed, ..rae::ActorSettings::new(mode) };
    let platform = rae::SimPlatform::new(ModelWorld::new(seed));
    let mut actor =
        rae::Actor::new(&d, utility(), settings, platform, scenario()).expect("valid settings");
    actor.submit(Task::Deliver(Package::Letter));
    actor.run_until_idle().expect("the simulated platform does not fail");
    actor.into_report()
}

#[test]
fn the_rae_actor_delivers_with_the_planner_and_its_record_replays() {
    let d = Delivery::default();
    let u = utility();
    let mut delivered = 0;
    for seed in 0..8 {
        let report = act(rae::Mode::Plan(settings(seed, 300, true)), seed);
        assert!(report.problems.is_empty(), "{:?}", report.problems);
        let root = &report.roots[0];
        // The first planned route is the corridor, whatever the world holds.
        let first_route = report
            .decisions
            .iter()
            .find(|x| x.task == Task::GoTo(Room::Office))
            .expect("a route decision");
        assert_eq!(first_route.candidates[first_route.chosen].instance, route_name(&CORRIDOR));
        assert!(report.decisions.iter().all(|x| x.by == rae::ChoiceBy::Planner));
        if root.outcome == Some(Ok(())) {
            delivered += 1;
            assert!(root.reward >= 10.0 * d.estimates().reception_share);
            assert!(root.utility > 0.0);
        }
        // Replaying the finished record needs no live driver at all.
        let live = Scripted {
            rng: Rng::seed(0),
            policy: |_: u32, _: &Task, _: &[Instance<Delivery>], _: &State| -> Option<usize> {
                panic!("a full replay makes no new choice")
            },
            retries: true,
            choices: 0,
        };
        let end = scenario();
        let mut runner = Runner::new(&d, &u, &root.record, &end, Seconds(0.0), live);
        let ended = runner.run();
        assert!(runner.divergence().is_none(), "{:?}", runner.divergence());
        assert!(runner.panics().is_empty(), "{:?}", runner.panics());
        assert_eq!(Some(ended.clone()), root.outcome.clone().map(Ended::Done));
        assert!((runner.value(&ended) - root.utility).abs() < 1e-9);
    }
    assert!(delivered >= 7, "delivered in {delivered}/8 runs");
}

#[test]
fn acting_with_the_planner_beats_taking_the_first_instance() {
    let runs = 30;
    let mean = |mode: &dyn Fn(u64) -> rae::Mode| -> f64 {
        (0..runs).map(|seed| act(mode(seed), seed).utility()).sum::<f64>() / runs as f64
    };
    let planned = mean(&|seed| rae::Mode::Plan(settings(seed, 300, true)));
    let first = mean(&|_| rae::Mode::First);
    assert!(planned > first + 0.3, "planned {planned:.3} vs first instance {first:.3}");
}

#[test]
fn the_domain_keeps_the_replay_and_task_class_contracts() {
    let d = Delivery::default();
    let u = opmodel::Utility::success_ratio();
    let roots = [(Task::Deliver(Package::Letter), scenario())];
    let c =
        opmodel::testkit::check_domain(&d, &u, &roots, 200, 3).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(c.runs, 200);
    assert!(c.entries > 1_000 && c.tasks > 3, "the runs went somewhere: {c:?}");
}
