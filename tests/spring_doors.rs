//! Tests of the spring-door example domain (`examples/spring_doors/`):
//! contracts, instances and preconditions, a command model, and acting with
//! and without the planner over many seeds.

#[path = "../examples/spring_doors/domain.rs"]
mod domain;

use domain::*;
use opmodel::{describe, instances, Domain, Rng};
use rae::{ChoiceBy, Mode, RunReport};

const SEEDS: u64 = 30;

/// The report as JSON, without the wall-clock figures.
fn json(mut r: RunReport<SpringDoors>) -> String {
    for d in &mut r.decisions {
        d.planning_s = 0.0;
    }
    serde_json::to_string(&r).expect("the report serialises")
}

fn names(d: &SpringDoors, task: Task, s: &State) -> Vec<String> {
    instances(d, &task, s).iter().map(|i| describe(d, i)).collect()
}

fn by_name(name: &str) -> Problem {
    problems().into_iter().find(|p| p.name == name).expect("a problem of that name")
}

#[test]
fn there_are_at_least_five_problems_with_consistent_layouts() {
    let ps = problems();
    assert!(ps.len() >= 5);
    for p in &ps {
        assert!(!p.source.is_empty());
        assert_eq!(p.truth.len(), p.start.doors.len(), "{}", p.name);
        assert!(p.truth.iter().all(|k| *k != Kind::Unknown));
        for &(a, b, door) in &p.layout.edges {
            assert!(a.0 >= 1 && a.0 <= p.layout.rooms && b.0 >= 1 && b.0 <= p.layout.rooms);
            if let Some(d) = door {
                assert!((d.0 as usize) < p.truth.len(), "{}", p.name);
            }
        }
        // Every door is on exactly one passage.
        for d in 0..p.truth.len() as u8 {
            let n = p.layout.edges.iter().filter(|e| e.2 == Some(DoorId(d))).count();
            assert_eq!(n, 1, "{}: door {d}", p.name);
        }
    }
}

#[test]
fn the_domain_keeps_the_replay_and_task_class_contracts() {
    let u = utility();
    for p in problems() {
        let d = p.domain();
        let roots: Vec<(Task, State)> =
            p.roots.iter().map(|t| (t.clone(), p.start.clone())).collect();
        let c = opmodel::testkit::check_domain(&d, &u, &roots, 100, 5)
            .unwrap_or_else(|e| panic!("{}: {e}", p.name));
        assert_eq!(c.runs, 100);
        assert!(c.entries > 500 && c.tasks > 3, "{}: the runs went somewhere: {c:?}", p.name);
    }
}

#[test]
fn doorway_instances_follow_the_arm_and_the_known_door_kind() {
    let p = by_name("ring");
    let d = p.domain();
    let mut s = p.start.clone();
    let r = Robot(0);
    let through = Task::Doorway { robot: r, door: DoorId(0), to: Loc(2) };
    // Empty-handed at an unknown door: open it, or hold it.
    assert_eq!(names(&d, through.clone(), &s), vec!["open_and_pass", "hold_and_pass"]);
    s.doors[0].kind = Kind::Spring;
    assert_eq!(names(&d, through.clone(), &s), vec!["hold_and_pass"]);
    // Carrying, at a spring door: only a helper will do (robot 1).
    s.items[0].at = Place::With(r);
    s.robots[0].load = Load::Carrying(Obj(0));
    assert_eq!(names(&d, through.clone(), &s), vec!["helper_holds(Helper(Robot(1)))"]);
    s.doors[0].kind = Kind::Unknown;
    assert_eq!(
        names(&d, through.clone(), &s),
        vec!["set_down_and_open", "helper_holds(Helper(Robot(1)))"]
    );
    // A helper that holds another door is not offered.
    s.robots[1].load = Load::Holding(DoorId(1));
    assert_eq!(names(&d, through.clone(), &s), vec!["set_down_and_open"]);
    // Not at that door: nothing.
    let far = Task::Doorway { robot: r, door: DoorId(1), to: Loc(4) };
    assert!(names(&d, far, &s).is_empty());
}

#[test]
fn routes_are_offered_cheapest_first_and_unlatching_needs_a_closed_door() {
    let p = by_name("ring");
    let d = p.domain();
    let mut s = p.start.clone();
    let go = Task::MoveTo { robot: Robot(0), to: Loc(4) };
    assert_eq!(
        names(&d, go, &s),
        vec!["via(Route([Loc(2), Loc(4)]))", "via(Route([Loc(5), Loc(3), Loc(4)]))"]
    );
    let here = Task::MoveTo { robot: Robot(0), to: Loc(1) };
    assert_eq!(names(&d, here, &s), vec!["already_there"]);
    let un = Task::Unlatch { robot: Robot(0), door: DoorId(0) };
    assert_eq!(
        names(&d, un.clone(), &s),
        vec!["unlatch(Technique(Handle))", "unlatch(Technique(Shove))"]
    );
    s.doors[0].status = Status::Ajar;
    assert!(names(&d, un.clone(), &s).is_empty());
    s.doors[0].status = Status::Closed;
    s.robots[0].load = Load::Carrying(Obj(0));
    assert!(names(&d, un, &s).is_empty());
}

#[test]
fn passing_an_unseen_ajar_door_finds_a_spring_door_about_half_the_time() {
    let p = by_name("ring");
    let d = p.domain();
    let m = d.estimates().clone();
    let mut rng = Rng::seed(11);
    let pass = Command::Pass { robot: Robot(0), door: DoorId(0), to: Loc(2) };
    // A closed door cannot be passed, at no cost.
    let mut s = p.start.clone();
    let out = d.model(&pass, &mut s, &mut rng);
    assert!(!out.ok && out.cost.0 == 0.0);
    let n = 4000;
    let mut sprung = 0;
    for _ in 0..n {
        let mut s = p.start.clone();
        s.doors[0].status = Status::Ajar;
        let out = d.model(&pass, &mut s, &mut rng);
        assert_eq!(out.cost.0, m.pass_s);
        if out.ok {
            assert_eq!(s.robots[0].at, Loc(2));
            assert_eq!(s.doors[0].kind, Kind::Ordinary);
        } else {
            sprung += 1;
            assert_eq!(out.label, SPRUNG);
            assert_eq!(s.doors[0], Door { status: Status::Closed, kind: Kind::Spring });
            assert_eq!(s.robots[0].at, Loc(1));
        }
    }
    let rate = sprung as f64 / n as f64;
    assert!((rate - m.p_spring).abs() < 0.03, "sprung {rate}");
    // Held, a spring door lets the robot through; released, it shuts.
    let mut s = p.start.clone();
    s.doors[0] = Door { status: Status::Held(Robot(1)), kind: Kind::Spring };
    s.robots[1] = Bot { at: Loc(1), load: Load::Holding(DoorId(0)) };
    assert!(d.model(&pass, &mut s, &mut rng).ok);
    let release = Command::Release { robot: Robot(1), door: DoorId(0) };
    assert!(d.model(&release, &mut s, &mut rng).ok);
    assert_eq!(s.doors[0].status, Status::Closed);
    assert_eq!(s.robots[1].load, Load::Free);
    // Unlatching with the handle works about 80 % of the time.
    let un = Command::Unlatch { robot: Robot(0), door: DoorId(0), how: Technique::Handle };
    let ok = (0..n)
        .filter(|_| {
            let mut s = p.start.clone();
            d.model(&un, &mut s, &mut rng).ok
        })
        .count();
    assert!((ok as f64 / n as f64 - m.p_unlatch[0]).abs() < 0.03);
}

#[test]
fn reward_and_heuristic_count_objects_at_their_goal() {
    let p = by_name("ring");
    let d = p.domain();
    let mut s = p.start.clone();
    assert!((d.heuristic(&p.roots[0], &p.roots[0], &s) - 10.0 * DECAY.c1 * 0.5).abs() < 1e-12);
    s.items[0].at = Place::In(Loc(4));
    let put = Command::Put { robot: Robot(0), item: Obj(0) };
    assert_eq!(d.reward(&put, true, &s), 10.0);
    assert_eq!(d.reward(&put, false, &s), 0.0);
    assert_eq!(d.heuristic(&p.roots[0], &p.roots[0], &s), 0.0);
    s.items[0].at = Place::In(Loc(3));
    assert_eq!(d.reward(&put, true, &s), 0.0);
}

#[test]
fn every_run_ends_is_reproducible_and_planning_does_at_least_as_well() {
    let (mut planned, mut first) = (0.0, 0.0);
    for p in problems() {
        let d = p.domain();
        let (mut up, mut uf) = (0.0, 0.0);
        for seed in 0..SEEDS {
            for plan in [true, false] {
                let mode = if plan { Mode::Plan(planner()) } else { Mode::First };
                let r = run(&p, &d, mode, seed);
                assert!(r.problems.is_empty(), "{} seed {seed}: {:?}", p.name, r.problems);
                assert!(r.roots.iter().all(|x| x.outcome.is_some()), "{} seed {seed}", p.name);
                if plan {
                    up += r.utility();
                    if seed == 0 {
                        let rollouts: u32 = r.decisions.iter().map(|x| x.rollouts).sum();
                        eprintln!(
                            "{}: {} decisions, {rollouts} rollouts, {} commands",
                            p.name,
                            r.decisions.len(),
                            r.commands.len()
                        );
                    }
                    assert!(r.decisions.iter().all(|x| x.by == ChoiceBy::Planner));
                } else {
                    uf += r.utility();
                }
                if seed < 3 {
                    let again =
                        run(&p, &d, if plan { Mode::Plan(planner()) } else { Mode::First }, seed);
                    assert_eq!(json(r), json(again), "{} seed {seed}", p.name);
                }
            }
        }
        eprintln!(
            "{:<10} planned {:.3}  first {:.3}",
            p.name,
            up / SEEDS as f64,
            uf / SEEDS as f64
        );
        planned += up / SEEDS as f64;
        first += uf / SEEDS as f64;
    }
    eprintln!("summed mean utility: planned {planned:.3}, first instance {first:.3}");
    assert!(planned >= first, "planned {planned:.3} vs first {first:.3}");
}
