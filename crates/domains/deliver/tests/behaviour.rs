//! The domain's behaviour: instances in the reference's order, command
//! models against the reference's probabilities, the heuristic, and runs
//! that reproduce the reference's printed figures.

mod common;

use domain_deliver::{
    focus, step, Command, Deliver, Item, Loc, MachineId, ObjId, Params, Place, RedoId, RobotId,
    Task, P_PICKUP,
};
use opmodel::{describe, instances, Domain, Rng};
use suite::Rules;

fn names(d: &Deliver, t: &Task) -> Vec<String> {
    instances(d, t, &d.problem().start).iter().map(|i| describe(d, i)).collect()
}

/// The reference's trace of auto/problem12 (RAE alone, `--v 1`) starts
/// `PickupAndLoad_Method1(frozenset({0, ('o1',)}), 'o1', 'm0')`: its first
/// instance of the order is machine m0 with o1, after Python's
/// `random.seed(100)` shuffle of `[(o0,), (o1,)]`.
#[test]
fn the_order_candidates_are_the_reference_s_shuffled_lists() {
    let d = common::domain("auto/problem12");
    let order = d.problem().tasks[0].order.clone();
    let f = focus(d.problem(), &order, &d.problem().start);
    assert_eq!(f, vec![vec![ObjId(0)], vec![ObjId(1)]]);
    let t = Task::Order { order, focus: f };
    let all = instances(&d, &t, &d.problem().start);
    // 4 machines x 2 lists, then 4 x 2 x 1 pallet.
    assert_eq!(all.len(), 16);
    assert_eq!(all[0].params, Params::Direct { machine: MachineId(0), objects: vec![ObjId(1)] });
    assert!(names(&d, &t)[8].starts_with("order_via_pallet"));
    // Robots in order for the sub-tasks.
    let n = names(
        &d,
        &Task::PickupAndLoad {
            order: domain_deliver::OrderId(0),
            object: ObjId(0),
            machine: MachineId(0),
        },
    );
    assert_eq!(n, ["pickup_and_load(Robot(RobotId(0)))"]);
}

#[test]
fn pickups_succeed_as_often_as_the_reference_says_and_heavy_items_never() {
    let d = common::domain("manual/problem2");
    let p = d.problem();
    let mut rng = Rng::seed(7);
    // r2 (capacity 10) is at 1; o1 (weight 5) is at 2: put r2 there.
    let mut s = p.start.clone();
    s.robots[1].at = Loc(2);
    let pick = Command::Pickup { id: RedoId(1), robot: RobotId(1), item: Item::Object(ObjId(0)) };
    let n = 20_000;
    let mut ok = 0;
    for _ in 0..n {
        let mut t = s.clone();
        let out = step(p, &pick, &mut t, &mut rng);
        assert!(out.ok, "a pickup that can run never fails outright");
        if !out.redo {
            ok += 1;
            assert_eq!(t.objects[0].at, Place::OnRobot(RobotId(1)));
        }
        assert!(out.seconds >= 1.0, "max(1, normal(4, 1))");
    }
    let rate = ok as f64 / n as f64;
    assert!((rate - P_PICKUP.0).abs() < 0.01, "pickup success {rate}");
    // A robot of capacity 3 and an object of 5: it takes the time, and fails.
    let mut t = p.start.clone();
    let heavy = Command::Pickup { id: RedoId(1), robot: RobotId(0), item: Item::Object(ObjId(0)) };
    let out = step(p, &heavy, &mut t, &mut rng);
    assert!(!out.ok && out.seconds >= 1.0);
    assert_eq!(t, p.start, "a refused pickup changes nothing");
}

#[test]
fn the_heuristic_is_the_reference_s_heuristic2() {
    // manual/problem2: the dock is 4; type1's o1 is at 2 (2-3-4: 1 + 5),
    // type2's o2 at 7 (7-6-5-4: 1 + 5 + 8): 100 / (1 + 6 + 14).
    let d = common::domain("manual/problem2");
    let root = Task::OrderStart { order: d.problem().tasks[0].order.clone() };
    let h = d.heuristic(&root, &root, &d.problem().start);
    assert!((h - 100.0 / 21.0).abs() < 1e-12, "{h}");
}

#[test]
fn the_booked_costs_are_the_reference_s_seeded_figures() {
    let d = common::domain("auto/problem100");
    let cost = |c: &Command| d.cost(c, true).map(|s| s.0);
    let pick = Command::Pickup { id: RedoId(3), robot: RobotId(0), item: Item::Object(ObjId(0)) };
    assert_eq!(cost(&pick), Some(3.3562831926370715));
    let mv = Command::MoveRobot {
        id: RedoId(1),
        robot: RobotId(0),
        from: Loc(2),
        to: Loc(5),
        dist: 6.5,
    };
    assert_eq!(cost(&mv), Some(7.5));
    assert_eq!(cost(&Command::AcquireRobot { robot: RobotId(0) }), Some(1.0));
    assert_eq!(cost(&Command::Fail), Some(20.0));
}

/// With the reference's rules, RAE alone reproduces the efficiencies the
/// reference printed for these problems (`main.py --domain deliver
/// --planner None`, its "v2" lines; the sanity comparison in README.md):
/// problem11 0.02484338047078717 (most runs), problem12 one order failed
/// and one 0.020568547823804597 (all runs), problem20 one failed and one
/// 0.02132344951559753 (all runs), problem15 both 0.008374795543700865 and
/// 0.00493738251093391 with 2 + 4 retries, problem18 one failed and one
/// 0.010098560911560564 with 8 + 1 retries (all runs).
#[test]
fn with_the_reference_s_rules_rae_alone_gives_the_reference_s_figures() {
    let eff = |name: &str| common::run(name, rae::Mode::First, 0, Rules::reference());
    let r = eff("auto/problem11");
    assert_eq!(r.succeeded, 1);
    assert!((r.efficiency - 0.02484338047078717).abs() < 1e-12, "{}", r.efficiency);
    let r = eff("auto/problem12");
    assert_eq!((r.succeeded, r.roots, r.retries), (1, 2, 7));
    assert!((r.efficiency - 0.020568547823804597 / 2.0).abs() < 1e-12, "{}", r.efficiency);
    let r = eff("auto/problem20");
    assert_eq!((r.succeeded, r.roots, r.retries), (1, 2, 3));
    assert!((r.efficiency - 0.02132344951559753 / 2.0).abs() < 1e-12, "{}", r.efficiency);
    let r = eff("auto/problem15");
    assert_eq!((r.succeeded, r.roots, r.retries), (2, 2, 6));
    assert!(
        (r.efficiency - (0.008374795543700865 + 0.00493738251093391) / 2.0).abs() < 1e-12,
        "{}",
        r.efficiency
    );
    let r = eff("auto/problem18");
    assert_eq!((r.succeeded, r.roots, r.retries), (1, 2, 9));
    assert!((r.efficiency - 0.010098560911560564 / 2.0).abs() < 1e-12, "{}", r.efficiency);
}

/// Under the reference's planner quirk (numpy reseeded before every
/// `Sense`), rollouts never see a chance failure, and a wrap jams from 32
/// uses on (exp(-uses / 100) against the uniform 0.7277).
#[test]
fn the_reference_planner_quirk_makes_rollouts_deterministic() {
    let d = common::domain("manual/problem2").reference_planner();
    let mut rng = Rng::seed(3);
    let mut s = d.problem().start.clone();
    s.robots[1].at = Loc(2);
    let pick = Command::Pickup { id: RedoId(1), robot: RobotId(1), item: Item::Object(ObjId(0)) };
    for _ in 0..2_000 {
        let mut t = s.clone();
        assert_eq!(d.model(&pick, &mut t, &mut rng).label, opmodel::Label::OK);
    }
    let wrap = Command::Wrap {
        id: RedoId(2),
        order: domain_deliver::OrderId(0),
        machine: MachineId(0),
        objects: vec![ObjId(0)],
    };
    let mut s = d.problem().start.clone();
    s.objects[0].at = Place::InMachine(MachineId(0));
    s.machines[0].busy = Some(domain_deliver::OrderId(0));
    for (uses, label) in
        [(30, opmodel::Label::OK), (31, domain_deliver::REDO), (40, domain_deliver::REDO)]
    {
        let mut t = s.clone();
        t.machines[0].uses = uses; // the wrap counts this try: uses + 1
        assert_eq!(d.model(&wrap, &mut t, &mut rng).label, label, "uses {uses}");
    }
}
