//! The object-collection domain's pieces: which method instances each task
//! offers, the planner's command models, how observations change the state,
//! the camera geometry as the domain uses it, and the heuristic.

use mobipick::{
    ArmPose, Command, Mobipick, ObjId, Observation, Params, Place, Pose, Robot, Scenario, State,
    Surface, TableId, Task,
};
use opmodel::{Domain, Label, Rng};
use std::path::Path;

mod support;
use support::offered;

/// Four tables: `a` (east, facing west), `b` (north, turned 90 degrees),
/// `c` (south, empty) and the target `goal` (west). Table `b` holds two
/// tools and the box, `a` two tools.
const TEXT: &str = r#"
trial = "d"
name = "domain tests"
limit = 900.0
start = { x = 0.0, y = 0.0 }

[utility]
c1 = 0.2
c2 = 0.8
k = 0.002
eta = 500.0

[estimates]
speed = 0.5
drive_overhead = 6.0
nav_success = 0.9
grasp_time = 14.0
place_time = 10.0
store_time = 5.0
place_success = 0.95
loaded_box_grasp = 0.8
resume_per_wait = 0.3
wait_time = 10

[[tables]]
name = "a"
x = 3.0
y = 0.0
depth = 0.8
width = 1.2

[[tables]]
name = "b"
x = 0.0
y = 4.0
yaw_deg = 90.0
depth = 0.8
width = 1.2

[[tables]]
name = "c"
x = 0.0
y = -4.0
yaw_deg = -90.0
depth = 0.8
width = 1.2

[[tables]]
name = "goal"
x = -3.0
y = 0.0
yaw_deg = 180.0
depth = 0.8
width = 1.2
target = true

[[objects]]
name = "multimeter"
class = "tool"
reward = 10.0
success = 0.9
grasp = 0.9
table = "a"
x = 0.0
y = 0.0

[[objects]]
name = "power_drill"
class = "tool"
reward = 30.0
success = 0.8
grasp = 0.9
table = "b"
x = 0.0
y = 0.1

[[objects]]
name = "relay"
class = "tool"
reward = 14.0
success = 0.9
grasp = 0.9
table = "b"
x = 0.1
y = -0.2

[[objects]]
name = "klt_box"
class = "box"
success = 0.95
grasp = 0.95
table = "b"
x = -0.1
y = 0.35

[[objects]]
name = "mustard"
class = "tool"
reward = 24.0
success = 0.85
grasp = 0.9
table = "a"
x = 0.1
y = 0.3
"#;

const R: Robot = Robot(1);
const A: TableId = TableId(0);
const B: TableId = TableId(1);
const C: TableId = TableId(2);
const GOAL: TableId = TableId(3);
const MULTIMETER: ObjId = ObjId(0);
const DRILL: ObjId = ObjId(1);
const RELAY: ObjId = ObjId(2);
const KLT: ObjId = ObjId(3);
const MUSTARD: ObjId = ObjId(4);

/// The test scenario with the paper's methods and belief: these tests
/// check the paper's Table I and listings (`tests/learning.rs` checks the
/// learning ones).
fn scenario() -> Scenario {
    let mut sc = Scenario::parse("domain.toml", TEXT).expect("the test scenario is valid");
    sc.methods = mobipick::Methods::Paper;
    sc
}

fn setup() -> (Scenario, Mobipick, State) {
    let sc = scenario();
    let d = sc.domain();
    let s = d.initial_state();
    (sc, d, s)
}

/// The state after the robot perceived every object at its true pose.
fn all_seen(sc: &Scenario, d: &Mobipick, mut s: State) -> State {
    for (i, t) in sc.objects.iter().enumerate() {
        d.observe(&mut s, &Observation::Object(ObjId(i as u8), t.pose, false));
    }
    s
}

/// The state with the base at a named place.
fn at(d: &Mobipick, mut s: State, p: Place) -> State {
    d.observe(&mut s, &Observation::Base(d.place_pose(p), Some(p)));
    s
}

fn named(v: &[(&str, Params)]) -> Vec<(String, Params)> {
    v.iter().map(|(n, p)| (n.to_string(), *p)).collect()
}

/// Runs `command`'s model `n` times from `s` (a fresh copy each time):
/// the share of successes, and one state and cost after a success and a failure.
struct Samples {
    rate: f64,
    ok: Option<(State, f64)>,
    failed: Option<(State, f64)>,
}

fn sample(d: &Mobipick, command: Command, s: &State, n: usize, seed: u64) -> Samples {
    let mut rng = Rng::seed(seed);
    let (mut hits, mut ok, mut failed) = (0, None, None);
    for _ in 0..n {
        let mut t = s.clone();
        let out = d.model(&command, &mut t, &mut rng);
        if out.ok {
            hits += 1;
            ok.get_or_insert((t, out.cost.0));
        } else {
            failed.get_or_insert((t, out.cost.0));
        }
    }
    Samples { rate: hits as f64 / n as f64, ok, failed }
}

/// Asserts a sampled rate is within 4.5 standard errors of `p`.
fn assert_rate(what: &str, got: f64, p: f64, n: usize) {
    let se = (p * (1.0 - p) / n as f64).sqrt().max(1e-9);
    assert!((got - p).abs() <= 4.5 * se + 1e-12, "{what}: rate {got}, expected {p} (se {se})");
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-9
}

// ---------------------------------------------------------------- instances

#[test]
fn collect_objs_from_table_offers_unvisited_source_tables_with_known_tools() {
    let (sc, d, s0) = setup();
    let task = Task::CollectObjsFromTable(R);
    // Nothing perceived: nothing to collect anywhere.
    assert!(offered(&d, task, &s0).is_empty());

    let s = all_seen(&sc, &d, s0.clone());
    let m = "collect_objs_from_table";
    assert_eq!(offered(&d, task, &s), named(&[(m, Params::Table(A)), (m, Params::Table(B))]));

    // A visited table is gone.
    let mut v = s.clone();
    v.visit(A);
    assert_eq!(offered(&d, task, &v), named(&[(m, Params::Table(B))]));

    // Only tools count: a table holding just the box is not offered.
    let mut only_box = s0.clone();
    d.observe(&mut only_box, &Observation::Object(KLT, sc.objects[KLT.0 as usize].pose, false));
    assert!(offered(&d, task, &only_box).is_empty());

    // A table whose tools are all delivered, held or boxed is not offered.
    let mut done = s.clone();
    d.observe(&mut done, &Observation::Placed(MULTIMETER, GOAL));
    d.observe(&mut done, &Observation::Holding(Some(MUSTARD)));
    d.observe(&mut done, &Observation::Inside(DRILL, KLT));
    assert_eq!(offered(&d, task, &done), named(&[(m, Params::Table(B))]));
    d.observe(&mut done, &Observation::Inside(RELAY, KLT));
    assert!(offered(&d, task, &done).is_empty());

    // Tools seen on the empty table c make it a candidate, in table order;
    // tools seen on the target table never do.
    let mut moved = s0.clone();
    let on_c = sc.layout.tables[C.0 as usize].local(0.0, 0.0, 0.0);
    let on_goal = sc.layout.tables[GOAL.0 as usize].local(0.1, 0.0, 0.0);
    d.observe(&mut moved, &Observation::Object(RELAY, on_c, false));
    d.observe(&mut moved, &Observation::Object(DRILL, on_goal, false));
    d.observe(&mut moved, &Observation::Object(MULTIMETER, sc.objects[0].pose, false));
    assert_eq!(offered(&d, task, &moved), named(&[(m, Params::Table(A)), (m, Params::Table(C))]));
}

#[test]
fn collect_obj_offers_each_tool_and_the_box_when_worth_it() {
    let (sc, d, s0) = setup();
    let s = all_seen(&sc, &d, s0);
    let (w, bx) = ("collect_obj", "collect_obj_with_box");

    // Table a: two tools, no box.
    assert_eq!(
        offered(&d, Task::CollectObj(R, A), &s),
        named(&[(w, Params::Obj(MULTIMETER)), (w, Params::Obj(MUSTARD))])
    );
    // Table b: two tools and the box.
    assert_eq!(
        offered(&d, Task::CollectObj(R, B), &s),
        named(&[(w, Params::Obj(DRILL)), (w, Params::Obj(RELAY)), (bx, Params::Box(KLT))])
    );
    // Empty table c: nothing.
    assert!(offered(&d, Task::CollectObj(R, C), &s).is_empty());

    // One tool left beside an empty box: the box is not worth carrying.
    let mut one = s.clone();
    d.observe(&mut one, &Observation::Placed(RELAY, GOAL));
    assert_eq!(offered(&d, Task::CollectObj(R, B), &one), named(&[(w, Params::Obj(DRILL))]));

    // Once the box holds something, the rest goes into it too.
    let mut filling = s.clone();
    d.observe(&mut filling, &Observation::Inside(DRILL, KLT));
    assert_eq!(offered(&d, Task::CollectObj(R, B), &filling), named(&[(bx, Params::Box(KLT))]));

    // ... even when that leaves a single tool; and with nothing left but a
    // loaded box, the box instance stays (its body then has nothing to add).
    let mut full = filling.clone();
    d.observe(&mut full, &Observation::Inside(RELAY, KLT));
    assert_eq!(offered(&d, Task::CollectObj(R, B), &full), named(&[(bx, Params::Box(KLT))]));

    // A held tool is not offered; a held box neither.
    let mut holding = s.clone();
    d.observe(&mut holding, &Observation::Holding(Some(DRILL)));
    assert_eq!(offered(&d, Task::CollectObj(R, B), &holding), named(&[(w, Params::Obj(RELAY))]));
    let mut box_held = s.clone();
    d.observe(&mut box_held, &Observation::Holding(Some(KLT)));
    assert_eq!(
        offered(&d, Task::CollectObj(R, B), &box_held),
        named(&[(w, Params::Obj(DRILL)), (w, Params::Obj(RELAY))])
    );
}

#[test]
fn perceive_offers_the_default_view_first_then_every_other_view_once() {
    let (sc, d, s) = setup();
    let p = &sc.perception;
    let got: Vec<Params> = offered(&d, Task::Perceive(R, DRILL), &s)
        .into_iter()
        .map(|(name, params)| {
            assert_eq!(name, "perceive_method");
            params
        })
        .collect();
    let mut want = vec![Params::View(p.default_view.0, p.default_view.1)];
    for &pan in &p.pan_set {
        for &lift in &p.lift_set {
            if (pan, lift) != p.default_view {
                want.push(Params::View(pan, lift));
            }
        }
    }
    assert_eq!(got, want);
    // The shipped sets: 5 pans x 3 lifts, the default among them.
    assert_eq!(got.len(), 15);
    assert_eq!(got[0], Params::View(0, -85));

    // A default view outside the sets comes first and the sets follow whole.
    let mut perception = sc.perception.clone();
    perception.default_view = (5, -80);
    perception.pan_set = vec![-10, 10];
    perception.lift_set = vec![-90, -80];
    let d2 = Mobipick::new(sc.layout.clone(), sc.estimates.clone(), perception, sc.limit)
        .with_methods(mobipick::Methods::Paper);
    let got: Vec<Params> =
        offered(&d2, Task::Perceive(R, DRILL), &s).into_iter().map(|(_, p)| p).collect();
    assert_eq!(
        got,
        vec![
            Params::View(5, -80),
            Params::View(-10, -90),
            Params::View(-10, -80),
            Params::View(10, -90),
            Params::View(10, -80),
        ]
    );
}

/// BUG (reported): a value repeated in `pan_set` or `lift_set` (which the
/// scenario check allows) gives the same perceive instance several times.
#[test]
fn perceive_offers_each_view_once_even_with_repeated_set_values() {
    let (sc, _d, s) = setup();
    let mut perception = sc.perception.clone();
    perception.pan_set = vec![-15, 0, 15, 15];
    perception.lift_set = vec![-85, -95, -85];
    let d = Mobipick::new(sc.layout.clone(), sc.estimates.clone(), perception, sc.limit)
        .with_methods(mobipick::Methods::Paper);
    let got: Vec<Params> =
        offered(&d, Task::Perceive(R, DRILL), &s).into_iter().map(|(_, p)| p).collect();
    let distinct: std::collections::BTreeSet<String> =
        got.iter().map(|p| format!("{p:?}")).collect();
    assert_eq!(got[0], Params::View(0, -85));
    assert_eq!(got.len(), distinct.len(), "repeated views: {got:?}");
    assert_eq!(distinct.len(), 6);
}

#[test]
fn method_retry_counts_and_single_instance_tasks() {
    let (sc, d, s0) = setup();
    let retries = |name: &str| {
        d.methods().iter().find(|m| m.name() == name).map(|m| m.retry_count()).unwrap()
    };
    assert_eq!(retries("drive"), 2);
    assert_eq!(retries("get_object"), 1);
    assert_eq!(retries("put_object"), 2);
    assert_eq!(retries("insert_object"), 2);
    assert_eq!(retries("collect_obj"), 0);
    let s = all_seen(&sc, &d, s0);
    for (task, name) in [
        (Task::CollectAllObjs(R), "collect_all_objs"),
        (Task::Explore(R), "explore"),
        (Task::Drive(R, Place::Base(A)), "drive"),
        (Task::GetObject(R, DRILL, B), "get_object"),
        (Task::PutObject(R, DRILL, GOAL), "put_object"),
        (Task::MoveObject(R, KLT, B, GOAL), "move_object"),
        (Task::InsertObject(R, B, DRILL, KLT), "insert_object"),
        (Task::EStopEngaged(R), "on_estop_engaged"),
        (Task::EStopReleased(R), "on_estop_released"),
    ] {
        assert_eq!(offered(&d, task, &s), named(&[(name, Params::None)]), "{task:?}");
    }
}

#[test]
fn every_task_class_is_refined_by_the_same_methods() {
    // The contract of `Domain::task_class`: one class, one set of methods.
    let (_sc, d, _s) = setup();
    let (o, tb) = (DRILL, B);
    let places = [Place::Start, Place::Base(A), Place::Scan(GOAL)];
    let mut tasks = vec![Task::CollectAllObjs(R), Task::Explore(R), Task::CollectObjsFromTable(R)];
    for t in [A, B, GOAL] {
        tasks.extend([Task::CollectObj(R, t), Task::GetObject(R, o, t), Task::PutObject(R, o, t)]);
        tasks.extend([Task::MoveObject(R, KLT, t, GOAL), Task::InsertObject(R, t, o, KLT)]);
    }
    tasks.extend([DRILL, KLT].map(|x| Task::Perceive(R, x)));
    tasks.extend(places.map(|p| Task::Drive(R, p)));
    tasks.extend([Task::EStopEngaged(R), Task::EStopReleased(R), Task::CollectObj(R, tb)]);
    let refiners = |t: &Task| -> Vec<usize> {
        d.methods().iter().enumerate().filter(|(_, m)| m.refines(t)).map(|(i, _)| i).collect()
    };
    let mut seen = std::collections::HashMap::new();
    for t in &tasks {
        let class = d.task_class(t).expect("every task has a class");
        let first = seen.entry(class).or_insert_with(|| (*t, refiners(t)));
        assert_eq!(first.1, refiners(t), "{t:?} and {:?} share class {class}", first.0);
    }
    assert_eq!(seen.len(), 12, "one class per task variant");
}

// ----------------------------------------------------------- command models

#[test]
fn move_costs_distance_over_speed_plus_overhead_and_succeeds_at_the_estimate() {
    let (_sc, d, s0) = setup();
    let mut s = s0.clone();
    s.objects[0].fine = true;
    let goal = d.place_pose(Place::Base(A));
    // Table a's centre is at x = 3, its near edge at 2.6, the base 0.7 m before it.
    assert!(close(goal.x, 1.9) && close(goal.y, 0.0) && close(goal.theta, 0.0), "{goal:?}");
    let want = 1.9 / 0.5 + 6.0;
    let n = 20_000;
    let r = sample(&d, Command::Move(R, Place::Start, Place::Base(A)), &s, n, 1);
    assert_rate("move", r.rate, 0.9, n);
    let (ok, cost) = r.ok.unwrap();
    assert!(close(cost, want), "cost {cost}, want {want}");
    assert_eq!(ok.base, goal);
    assert_eq!(ok.at, Some(Place::Base(A)));
    assert!(ok.object_ids().all(|o| !ok.obj(o).fine), "a drive makes estimates coarse");
    let (failed, cost) = r.failed.unwrap();
    assert!(close(cost, want / 2.0), "failure cost {cost}");
    assert_eq!(failed.base, s.base, "a failed drive leaves the believed base pose");
    assert_eq!(failed.at, None);

    // From the scan pose of table b (turned 90 degrees: it stands north of
    // its table) to the base pose of the target (west of the origin).
    let from = d.place_pose(Place::Scan(B));
    assert!(close(from.x, 0.0) && close(from.y, 4.0 - 0.4 - 1.5), "{from:?}");
    let to = d.place_pose(Place::Base(GOAL));
    assert!(close(to.x, -3.0 + 0.4 + 0.7) && close(to.y, 0.0), "{to:?}");
    let mut s = at(&d, s0, Place::Scan(B));
    let mut rng = Rng::seed(2);
    let out = loop {
        let mut t = s.clone();
        let out = d.model(&Command::Move(R, Place::Scan(B), Place::Base(GOAL)), &mut t, &mut rng);
        if out.ok {
            s = t;
            break out;
        }
    };
    assert!(close(out.cost.0, 1.9f64.hypot(2.1) / 0.5 + 6.0), "{out:?}");
    assert_eq!(s.base, to);
}

#[test]
fn read_current_pose_needs_the_box_in_the_frustum_and_within_d_max() {
    let (sc, d, s0) = setup();
    let s = at(&d, s0, Place::Base(A));
    let (dp, dl) = sc.perception.default_view;
    let table = &sc.layout.tables[A.0 as usize];
    let read = |s: &State, o: ObjId, pan: i16, lift: i16| {
        let mut t = s.clone();
        let out = d.model(&Command::ReadCurrentPose(R, o, pan, lift), &mut t, &mut Rng::seed(3));
        assert!(close(out.cost.0, sc.estimates.read_time));
        (out.ok, t)
    };

    // No estimate at all: nothing to read.
    assert!(!read(&s, MULTIMETER, dp, dl).0);

    // The multimeter at the centre of table a: 1.1 m ahead of the base, in view.
    let mut s1 = s.clone();
    d.observe(&mut s1, &Observation::Object(MULTIMETER, table.local(0.0, 0.0, 0.0), false));
    assert!(close(s1.obj(MULTIMETER).pose.unwrap().distance(&s1.base), 1.1));
    assert!(d.sees(&s1, MULTIMETER, dp, dl));
    let (ok, after) = read(&s1, MULTIMETER, dp, dl);
    assert!(ok);
    assert!(after.obj(MULTIMETER).fine);

    // The mustard near a far corner: not in the default view, but in some
    // other view of the sets; reading succeeds exactly from those views.
    let corner = table.local(0.3, 0.45, 0.0);
    let mut s2 = s.clone();
    d.observe(&mut s2, &Observation::Object(MUSTARD, corner, false));
    assert!(corner.distance(&s2.base) < sc.perception.d_max);
    assert!(!d.sees(&s2, MUSTARD, dp, dl));
    assert!(!read(&s2, MUSTARD, dp, dl).0);
    let mut seen_from = 0;
    for &pan in &sc.perception.pan_set {
        for &lift in &sc.perception.lift_set {
            let sees = d.sees(&s2, MUSTARD, pan, lift);
            assert_eq!(read(&s2, MUSTARD, pan, lift).0, sees, "view ({pan}, {lift})");
            seen_from += usize::from(sees);
        }
    }
    assert!(seen_from > 0, "some view of the sets sees the far corner");

    // Beyond d_MAX: the same in-view multimeter with d_MAX below 1.1 m.
    for (d_max, ok) in [(1.0, false), (1.2, true)] {
        let mut p = sc.perception.clone();
        p.d_max = d_max;
        let d2 = Mobipick::new(sc.layout.clone(), sc.estimates.clone(), p, sc.limit);
        assert!(d2.sees(&s1, MULTIMETER, dp, dl));
        let mut t = s1.clone();
        let out =
            d2.model(&Command::ReadCurrentPose(R, MULTIMETER, dp, dl), &mut t, &mut Rng::seed(4));
        assert_eq!(out.ok, ok, "d_max {d_max}");
        assert_eq!(t.obj(MULTIMETER).fine, ok);
    }

    // From the scan pose (0.8 m further back) the centre is 1.9 m away.
    let far = at(&d, s1.clone(), Place::Scan(A));
    assert!(!read(&far, MULTIMETER, dp, dl).0);
}

#[test]
fn grasp_needs_a_reachable_object_and_a_free_gripper() {
    let (sc, d, s0) = setup();
    let seen = all_seen(&sc, &d, s0);
    let g = Command::Grasp(R, MULTIMETER, Surface::Table(A));
    let fails = |s: &State, c: Command| {
        let mut t = s.clone();
        let out = d.model(&c, &mut t, &mut Rng::seed(5));
        !out.ok && t == *s
    };
    // Not at table a's base pose.
    assert!(fails(&seen, g));
    assert!(fails(&at(&d, seen.clone(), Place::Scan(A)), g));
    assert!(fails(&at(&d, seen.clone(), Place::Base(B)), g));
    let here = at(&d, seen.clone(), Place::Base(A));
    // The wrong table.
    assert!(fails(&here, Command::Grasp(R, MULTIMETER, Surface::Table(B))));
    // Something already in the gripper.
    let mut busy = here.clone();
    d.observe(&mut busy, &Observation::Holding(Some(MUSTARD)));
    assert!(fails(&busy, g));
    // Not perceived at all.
    let blind = at(&d, d.initial_state(), Place::Base(A));
    assert!(fails(&blind, g));
    // From a box it is not in.
    assert!(fails(&here, Command::Grasp(R, MULTIMETER, Surface::Box(KLT))));
}

#[test]
fn grasp_succeeds_at_the_experts_rate_halved_for_a_coarse_estimate() {
    let (sc, d, s0) = setup();
    let here = at(&d, all_seen(&sc, &d, s0), Place::Base(A));
    let g = Command::Grasp(R, MULTIMETER, Surface::Table(A));
    let n = 20_000;
    let coarse = sample(&d, g, &here, n, 6);
    assert_rate("coarse grasp", coarse.rate, 0.9 * 0.5, n);
    let mut fine = here.clone();
    fine.obj_mut(MULTIMETER).fine = true;
    let r = sample(&d, g, &fine, n, 7);
    assert_rate("fine grasp", r.rate, 0.9, n);
    let (after, cost) = r.ok.unwrap();
    assert!(close(cost, 14.0));
    assert_eq!(after.holding, Some(MULTIMETER));
    assert_eq!(after.obj(MULTIMETER).on, None);
    let (failed, cost) = r.failed.unwrap();
    assert!(close(cost, 14.0));
    assert_eq!(failed, fine, "a failed grasp changes nothing");

    // A loaded box: the expert's rate times loaded_box_grasp.
    let mut loaded = at(&d, all_seen(&sc, &d, d.initial_state()), Place::Base(B));
    d.observe(&mut loaded, &Observation::Inside(DRILL, KLT));
    loaded.obj_mut(KLT).fine = true;
    let r = sample(&d, Command::Grasp(R, KLT, Surface::Table(B)), &loaded, n, 8);
    assert_rate("loaded box", r.rate, 0.95 * 0.8, n);
    let (after, _) = r.ok.unwrap();
    assert_eq!(after.holding, Some(KLT));
    assert_eq!(after.contents(KLT).collect::<Vec<_>>(), vec![DRILL], "the box keeps its load");
}

/// BUG (reported, minor): the model of a grasp from a box leaves the
/// object `inside` the box while the gripper holds it; the observation of
/// the same grasp (`Holding`) takes it out, so model and actor disagree.
#[test]
fn grasp_from_a_box_takes_the_object_out_of_it() {
    let (sc, d, s0) = setup();
    let mut s = at(&d, all_seen(&sc, &d, s0), Place::Base(B));
    d.observe(&mut s, &Observation::Inside(DRILL, KLT));
    s.obj_mut(DRILL).fine = true;
    let r = sample(&d, Command::Grasp(R, DRILL, Surface::Box(KLT)), &s, 200, 18);
    let (modelled, _) = r.ok.expect("some grasp from the box succeeds");
    let mut observed = s.clone();
    d.observe(&mut observed, &Observation::Holding(Some(DRILL)));
    assert_eq!(modelled.holding, Some(DRILL));
    assert_eq!(observed.obj(DRILL).inside, None);
    assert_eq!(modelled.obj(DRILL).inside, None, "held and still in the box");
    assert_eq!(modelled.contents(KLT).count(), 0);
}

#[test]
fn place_on_the_target_earns_the_reward_with_the_boxs_contents() {
    let (sc, d, s0) = setup();
    let seen = all_seen(&sc, &d, s0);
    let n = 20_000;

    // The multimeter, held at the target's base pose.
    let mut s = at(&d, seen.clone(), Place::Base(GOAL));
    d.observe(&mut s, &Observation::Holding(Some(MULTIMETER)));
    let place = Command::Place(R, MULTIMETER, GOAL);
    let r = sample(&d, place, &s, n, 9);
    assert_rate("place", r.rate, 0.95, n);
    let (after, cost) = r.ok.unwrap();
    assert!(close(cost, 10.0));
    assert_eq!(after.holding, None);
    assert!(after.obj(MULTIMETER).delivered);
    assert_eq!(after.obj(MULTIMETER).on, Some(GOAL));
    assert!(after.collected[A.0 as usize].has(MULTIMETER));
    assert!(close(d.reward(&place, true, &after), 10.0));
    let (failed, _) = r.failed.unwrap();
    assert_eq!(failed, s);
    assert_eq!(d.reward(&place, false, &failed), 0.0);

    // Not at the table, or not holding it: fails without effect.
    let mut elsewhere = at(&d, seen.clone(), Place::Base(A));
    d.observe(&mut elsewhere, &Observation::Holding(Some(MULTIMETER)));
    let mut t = elsewhere.clone();
    assert!(!d.model(&place, &mut t, &mut Rng::seed(1)).ok);
    assert_eq!(t, elsewhere);
    let mut t = s.clone();
    assert!(!d.model(&Command::Place(R, MUSTARD, GOAL), &mut t, &mut Rng::seed(1)).ok);
    assert_eq!(t, s);

    // On a source table: no reward, not delivered.
    let mut back = t.clone();
    d.observe(&mut back, &Observation::Base(d.place_pose(Place::Base(C)), Some(Place::Base(C))));
    let on_c = Command::Place(R, MULTIMETER, C);
    let r = sample(&d, on_c, &back, 200, 10);
    let (after, _) = r.ok.unwrap();
    assert_eq!(after.obj(MULTIMETER).on, Some(C));
    assert!(!after.obj(MULTIMETER).delivered);
    assert_eq!(d.reward(&on_c, true, &after), 0.0);

    // The box with the drill and the relay inside: their rewards.
    let mut s = at(&d, seen, Place::Base(GOAL));
    d.observe(&mut s, &Observation::Inside(DRILL, KLT));
    d.observe(&mut s, &Observation::Inside(RELAY, KLT));
    d.observe(&mut s, &Observation::Holding(Some(KLT)));
    let place = Command::Place(R, KLT, GOAL);
    let r = sample(&d, place, &s, 200, 11);
    let (after, _) = r.ok.unwrap();
    assert!(close(d.reward(&place, true, &after), 30.0 + 14.0));
    for o in [KLT, DRILL, RELAY] {
        assert!(after.obj(o).delivered, "{o}");
        assert!(after.collected[B.0 as usize].has(o), "{o}");
    }
    assert_eq!(after.contents(KLT).count(), 2);
    // Other commands earn nothing.
    assert_eq!(d.reward(&Command::Grasp(R, KLT, Surface::Table(B)), true, &after), 0.0);
}

#[test]
fn store_object_puts_the_held_object_in_the_box() {
    let (sc, d, s0) = setup();
    let mut s = at(&d, all_seen(&sc, &d, s0), Place::Base(B));
    d.observe(&mut s, &Observation::Holding(Some(DRILL)));
    let store = Command::StoreObject(R, B, DRILL, KLT);
    let n = 20_000;
    let r = sample(&d, store, &s, n, 12);
    assert_rate("store", r.rate, 0.95, n);
    let (after, cost) = r.ok.unwrap();
    assert!(close(cost, 5.0));
    assert_eq!(after.holding, None);
    assert_eq!(after.obj(DRILL).inside, Some(KLT));
    assert_eq!(after.obj(DRILL).on, None);
    assert_eq!(after.contents(KLT).collect::<Vec<_>>(), vec![DRILL]);
    assert!(after.collectable(B).all(|o| o != DRILL));
    assert_eq!(r.failed.unwrap().0, s);

    // Not at the box's table, the box not there, or not holding the object.
    let fails = |s: &State, c: Command| {
        let mut t = s.clone();
        !d.model(&c, &mut t, &mut Rng::seed(13)).ok && t == *s
    };
    let mut away = s.clone();
    d.observe(&mut away, &Observation::Base(d.place_pose(Place::Base(A)), Some(Place::Base(A))));
    assert!(fails(&away, Command::StoreObject(R, A, DRILL, KLT)));
    assert!(fails(&away, store));
    assert!(fails(&s, Command::StoreObject(R, B, RELAY, KLT)));
}

#[test]
fn arm_commands_fail_during_an_e_stop_and_waiting_releases_it() {
    let (sc, d, s0) = setup();
    let mut s = at(&d, all_seen(&sc, &d, s0), Place::Base(B));
    d.observe(&mut s, &Observation::EStop(true));
    let mut held = s.clone();
    d.observe(&mut held, &Observation::Holding(Some(DRILL)));
    for (c, from) in [
        (Command::Grasp(R, DRILL, Surface::Table(B)), &s),
        (Command::MoveArmToPose(R, ArmPose::Transport), &s),
        (Command::SetArmJoints(R, 0, -85), &s),
        (Command::Place(R, DRILL, B), &held),
        (Command::StoreObject(R, B, DRILL, KLT), &held),
    ] {
        assert!(c.uses_arm());
        let r = sample(&d, c, from, 500, 14);
        assert_eq!(r.rate, 0.0, "{c:?} during an e-stop");
        assert_eq!(r.failed.unwrap().0, *from, "{c:?} changes nothing");
    }
    // Perception and driving do not move the arm.
    for c in [
        Command::PerceiveTable(R, B, 0, -85),
        Command::ReadCurrentPose(R, DRILL, 0, -85),
        Command::Move(R, Place::Base(B), Place::Base(A)),
        Command::Wait(R, 10),
    ] {
        assert!(!c.uses_arm(), "{c:?}");
    }
    // Without the e-stop the same arm commands work.
    let mut free = s.clone();
    d.observe(&mut free, &Observation::EStop(false));
    let r = sample(&d, Command::SetArmJoints(R, 15, -95), &free, 10, 15);
    assert_eq!(r.rate, 1.0);
    let (after, _) = r.ok.unwrap();
    assert_eq!((after.pan, after.lift, after.arm), (15, -95, ArmPose::Observe));

    // A wait releases the e-stop at resume_per_wait, labelled apart.
    let n = 20_000;
    let mut rng = Rng::seed(16);
    let mut released = 0;
    for _ in 0..n {
        let mut t = s.clone();
        let out = d.model(&Command::Wait(R, 10), &mut t, &mut rng);
        assert!(out.ok && close(out.cost.0, 10.0));
        if !t.estop {
            released += 1;
            assert_eq!(out.label, Label(2));
        } else {
            assert_eq!(out.label, Label::OK);
        }
    }
    assert_rate("release", released as f64 / n as f64, 0.3, n);
}

// ------------------------------------------------------------- observations

#[test]
fn observations_change_the_state_as_documented() {
    let (sc, d, s0) = setup();

    // Base: a new pose makes every estimate coarse; the same pose does not.
    let mut s = all_seen(&sc, &d, s0.clone());
    for o in s.object_ids().collect::<Vec<_>>() {
        s.obj_mut(o).fine = true;
    }
    let here = s.base;
    d.observe(&mut s, &Observation::Base(here, None));
    assert!(s.object_ids().all(|o| s.obj(o).fine));
    assert_eq!(s.at, None);
    let p = d.place_pose(Place::Base(A));
    d.observe(&mut s, &Observation::Base(p, Some(Place::Base(A))));
    assert!(s.object_ids().all(|o| !s.obj(o).fine));
    assert_eq!((s.base, s.at), (p, Some(Place::Base(A))));

    // Object: `on` follows the pose (with a margin beyond the edge), the
    // first table seen is the origin.
    let mut s = s0.clone();
    let a = &sc.layout.tables[A.0 as usize];
    d.observe(&mut s, &Observation::Object(RELAY, a.local(0.2, -0.5, 0.0), true));
    let b = *s.obj(RELAY);
    assert_eq!((b.on, b.origin, b.fine), (Some(A), Some(A), true));
    d.observe(&mut s, &Observation::Object(RELAY, a.local(0.0, 0.65, 0.0), false));
    assert_eq!(s.obj(RELAY).on, Some(A), "5 cm beyond the edge is still on it");
    d.observe(&mut s, &Observation::Object(RELAY, Pose::new(1.0, 1.0, 0.0), false));
    let b = *s.obj(RELAY);
    assert_eq!((b.on, b.origin, b.fine), (None, Some(A), false), "off every table");
    let bt = &sc.layout.tables[B.0 as usize];
    // Table b is turned 90 degrees: its depth runs along world y.
    d.observe(&mut s, &Observation::Object(RELAY, Pose::new(0.55, 4.35, 0.0), false));
    assert_eq!(s.obj(RELAY).on, Some(B));
    d.observe(&mut s, &Observation::Object(RELAY, Pose::new(0.35, 4.55, 0.0), false));
    assert_eq!(s.obj(RELAY).on, None, "0.55 m along b's depth of 0.8 m is off it");
    assert_eq!(s.obj(RELAY).origin, Some(A), "the origin stays the first table seen");
    assert!(bt.contains(0.55, 4.35, 0.0));

    // Holding: the object leaves its table and any box.
    let mut s = all_seen(&sc, &d, s0.clone());
    d.observe(&mut s, &Observation::Inside(DRILL, KLT));
    let b = *s.obj(DRILL);
    assert_eq!((b.inside, b.on), (Some(KLT), None));
    d.observe(&mut s, &Observation::Holding(Some(DRILL)));
    let b = *s.obj(DRILL);
    assert_eq!((s.holding, b.inside, b.on), (Some(DRILL), None, None));
    d.observe(&mut s, &Observation::Holding(None));
    assert_eq!(s.holding, None);

    // Placed on a source table: on it, not delivered.
    d.observe(&mut s, &Observation::Holding(Some(DRILL)));
    d.observe(&mut s, &Observation::Placed(DRILL, C));
    let b = *s.obj(DRILL);
    assert_eq!((s.holding, b.on, b.delivered, b.origin), (None, Some(C), false, Some(B)));
    // Placed on the target: delivered and booked as collected from its origin.
    d.observe(&mut s, &Observation::Holding(Some(DRILL)));
    d.observe(&mut s, &Observation::Placed(DRILL, GOAL));
    let b = *s.obj(DRILL);
    assert_eq!((b.on, b.delivered), (Some(GOAL), true));
    assert!(s.collected[B.0 as usize].has(DRILL));
    assert_eq!(s.collected.iter().map(|c| c.len()).sum::<u32>(), 1);
    // A box placed on the target delivers what is inside it.
    d.observe(&mut s, &Observation::Inside(RELAY, KLT));
    d.observe(&mut s, &Observation::Holding(Some(KLT)));
    d.observe(&mut s, &Observation::Placed(KLT, GOAL));
    assert!(s.obj(RELAY).delivered && s.obj(KLT).delivered);
    assert!(s.collected[B.0 as usize].has(RELAY));

    // Arm and EStop.
    d.observe(&mut s, &Observation::Arm(-30, -95, ArmPose::Observe));
    assert_eq!((s.pan, s.lift, s.arm), (-30, -95, ArmPose::Observe));
    d.observe(&mut s, &Observation::Arm(0, 0, ArmPose::Place));
    assert_eq!(s.arm, ArmPose::Place);
    d.observe(&mut s, &Observation::EStop(true));
    assert!(s.estop);
    d.observe(&mut s, &Observation::EStop(false));
    assert!(!s.estop);
}

/// BUG (reported): `Observation::Holding` with an object id beyond the
/// state's arrays panics, where the other variants ignore unknown ids.
#[test]
fn observations_of_unknown_ids_do_not_panic() {
    let (_sc, d, s0) = setup();
    let mut panicked = Vec::new();
    for obs in [
        Observation::Object(ObjId(9), Pose::new(3.0, 0.0, 0.0), true),
        Observation::Object(ObjId(200), Pose::new(3.0, 0.0, 0.0), true),
        Observation::Inside(ObjId(200), KLT),
        Observation::Placed(ObjId(200), GOAL),
        Observation::Placed(DRILL, TableId(200)),
        Observation::Holding(Some(ObjId(9))),
        Observation::Holding(Some(ObjId(200))),
    ] {
        let mut s = s0.clone();
        let run = std::panic::AssertUnwindSafe(|| d.observe(&mut s, &obs));
        if std::panic::catch_unwind(run).is_err() {
            panicked.push(format!("{obs:?}"));
        }
    }
    assert!(panicked.is_empty(), "observe panicked on {panicked:?}");
}

// ---------------------------------------------------------------- geometry

#[test]
fn the_default_view_from_a_base_pose_looks_at_the_table_centre() {
    let (sc, d, _s) = setup();
    let table = &sc.layout.tables[A.0 as usize];
    let base = d.place_pose(Place::Base(A));
    let (dp, dl) = sc.perception.default_view;
    let f = d.viewer().frustum(base, ArmPose::Observe, dp, dl).expect("a valid camera");
    // As geometry documents it: about 0.63 m ahead of the base (and 11 cm
    // to its left, the camera's offset on the wrist), 0.68 m above the
    // table top, looking 59 degrees down along the base's heading.
    let apex = f.apex();
    let dir = f.direction();
    assert!((apex.x - base.x - 0.63).abs() < 0.08, "apex {apex:?}");
    assert!((apex.y - 0.11).abs() < 0.04, "apex {apex:?}");
    assert!((apex.z - table.height - 0.68).abs() < 0.08, "apex {apex:?}");
    let down = (-dir.z).atan2(dir.x.hypot(dir.y)).to_degrees();
    assert!((down - 59.0).abs() < 4.0, "looks {down} degrees down");
    assert!(dir.x > 0.0 && dir.y < 0.0 && dir.y.abs() < 0.2, "towards the table: {dir:?}");
    // So the optical axis meets the table top near its centre.
    let t = (table.height - apex.z) / dir.z;
    let (hx, hy) = (apex.x + t * dir.x, apex.y + t * dir.y);
    assert!((hx - table.center.x).abs() < 0.1 && hy.abs() < 0.1, "hits ({hx}, {hy})");
}

#[test]
fn boxes_fully_partly_and_not_in_the_frustum() {
    let (sc, d, s0) = setup();
    let table = &sc.layout.tables[A.0 as usize];
    let base = d.place_pose(Place::Base(A));
    let (dp, dl) = sc.perception.default_view;
    let v = d.viewer();
    let f = v.frustum(base, ArmPose::Observe, dp, dl).unwrap();
    let relay = sc.layout.objects[RELAY.0 as usize].size;
    let inside = |pose: Pose| f.vertices_inside(&mobipick::Viewer::obb(pose, relay, table.height));

    // Where the optical axis meets the table top, and the image's width there.
    let (apex, dir) = (f.apex(), f.direction());
    let t = (table.height - apex.z) / dir.z;
    let hit = Pose::new(apex.x + t * dir.x, apex.y + t * dir.y, 0.0);
    // The image's x axis runs across the table (wrist_3 = 180 degrees).
    let across = f.pose().axis(0);
    assert!(across.y.abs() > 0.95, "image x axis {across:?}");
    let depth = t; // along the axis, the hit point is t metres from the camera
    let half = depth * (sc.perception.hfov_deg / 2.0).to_radians().tan();
    assert!((0.3..0.6).contains(&half), "half width {half} at the table centre");

    // Fully inside: at the hit point, and well inside the side edge.
    assert_eq!(inside(hit), 8);
    assert_eq!(inside(Pose::new(hit.x, hit.y + 0.6 * half, 0.0)), 8);
    assert!(v.box_visible(base, dp, dl, hit, relay, table.height));
    // Partly inside: centred on the image's side edge.
    for side in [-1.0, 1.0] {
        let edge = Pose::new(hit.x, hit.y + side * half, 0.0);
        let n = inside(edge);
        assert!((1..8).contains(&n), "{n} of 8 vertices inside at the side edge");
        assert!(!v.box_visible(base, dp, dl, edge, relay, table.height));
    }
    // Outside: beyond the side edge, or with the robot turned away.
    assert_eq!(inside(Pose::new(hit.x, hit.y + 1.5 * half, 0.0)), 0);
    let turned = Pose::new(base.x, base.y, base.theta + std::f64::consts::PI);
    let g = v.frustum(turned, ArmPose::Observe, dp, dl).unwrap();
    assert_eq!(g.vertices_inside(&mobipick::Viewer::obb(hit, relay, table.height)), 0);
    assert!(!v.box_visible(turned, dp, dl, hit, relay, table.height));

    // The domain's check agrees, with the table's height under the estimate.
    let mut s = at(&d, s0, Place::Base(A));
    for (pose, want) in [(hit, true), (Pose::new(hit.x, hit.y + 0.4 * half, 0.0), true)] {
        d.observe(&mut s, &Observation::Object(RELAY, pose, false));
        assert_eq!(d.sees(&s, RELAY, dp, dl), want, "{pose:?}");
    }
    d.observe(&mut s, &Observation::Object(RELAY, Pose::new(hit.x, hit.y + half, 0.0), false));
    assert!(!d.sees(&s, RELAY, dp, dl));
    // From the scan pose, 0.8 m further back, the observation view looks
    // at the floor before the table.
    let mut far = at(&d, s, Place::Scan(A));
    d.observe(&mut far, &Observation::Object(RELAY, hit, false));
    assert!(!d.sees(&far, RELAY, dp, dl));
    // The scan posture, from the scan pose, sees the whole table top.
    let scan = v.frustum(d.place_pose(Place::Scan(A)), ArmPose::Scan, 0, 0).unwrap();
    for (lx, ly) in [(0.0, 0.0), (0.3, 0.45), (-0.3, -0.45), (0.3, -0.45), (-0.3, 0.45)] {
        let o = mobipick::Viewer::obb(table.local(lx, ly, 0.0), relay, table.height);
        assert!(scan.contains_box(&o), "scan misses ({lx}, {ly})");
    }
}

#[test]
fn the_remembered_frustum_check_gives_the_computed_answer() {
    // `sees` keeps its answers; asked again, or after many other checks,
    // it must say what the geometry says.
    let (sc, d, s0) = setup();
    let v = d.viewer();
    let table = &sc.layout.tables[A.0 as usize];
    let hit = d.place_pose(Place::Base(A));
    let mut rng = Rng::seed(3);
    let views: Vec<(i16, i16)> = sc
        .perception
        .pan_set
        .iter()
        .flat_map(|&p| sc.perception.lift_set.iter().map(move |&l| (p, l)))
        .collect();
    let mut cases = Vec::new();
    for _ in 0..3000 {
        let mut s = at(&d, s0.clone(), Place::Base(A));
        s.base = Pose::new(
            hit.x + 0.2 * (rng.unit() - 0.5),
            hit.y + 0.2 * (rng.unit() - 0.5),
            hit.theta + 0.3 * (rng.unit() - 0.5),
        );
        let (lx, ly) = (0.6 * (rng.unit() - 0.5), 0.9 * (rng.unit() - 0.5));
        d.observe(&mut s, &Observation::Object(RELAY, table.local(lx, ly, rng.unit()), false));
        let (pan, lift) = views[rng.below(views.len())];
        cases.push((s, pan, lift));
    }
    let mut seen = 0;
    for round in 0..2 {
        for (s, pan, lift) in &cases {
            let b = s.obj(RELAY);
            let (pose, size) =
                (b.pose.expect("observed"), sc.layout.objects[RELAY.0 as usize].size);
            let want = v.box_visible(s.base, *pan, *lift, pose, size, table.height);
            assert_eq!(d.sees(s, RELAY, *pan, *lift), want, "round {round}: {pose:?} {pan} {lift}");
            seen += usize::from(want);
        }
    }
    assert!(seen > 200 && seen < 5800, "both answers occur: {seen} of 6000");
}

#[test]
fn d_max_is_the_planar_distance_from_the_base() {
    let (sc, d, s0) = setup();
    let s = at(&d, s0, Place::Base(A));
    let table = &sc.layout.tables[A.0 as usize];
    let (dp, dl) = sc.perception.default_view;
    // Hand-computed: the base stands 0.7 m before the near edge, the centre
    // is 0.4 m behind the edge: 1.1 m; 0.1 m further along the depth: 1.2 m.
    for (lx, dist) in [(0.0, 1.1), (0.1, 1.2)] {
        let mut t = s.clone();
        let pose = table.local(lx, 0.0, 0.0);
        d.observe(&mut t, &Observation::Object(MULTIMETER, pose, false));
        assert!(close(pose.distance(&t.base), dist));
        for (d_max, ok) in [(dist - 0.01, false), (dist + 0.01, true)] {
            let mut p = sc.perception.clone();
            p.d_max = d_max;
            let d2 = Mobipick::new(sc.layout.clone(), sc.estimates.clone(), p, sc.limit);
            assert!(d2.sees(&t, MULTIMETER, dp, dl));
            let mut u = t.clone();
            let out = d2.model(
                &Command::ReadCurrentPose(R, MULTIMETER, dp, dl),
                &mut u,
                &mut Rng::seed(1),
            );
            assert_eq!(out.ok, ok, "distance {dist}, d_max {d_max}");
        }
    }
}

// ---------------------------------------------------------------- heuristic

#[test]
fn heuristic_is_non_negative_and_zero_when_nothing_known_is_left() {
    let (sc, d, s0) = setup();
    let task = Task::CollectAllObjs(R);
    assert_eq!(d.heuristic(&Task::CollectAllObjs(R), &task, &s0), 0.0, "nothing known");
    let s = all_seen(&sc, &d, s0.clone());
    let want = 0.5 * (10.0 * 0.9 + 30.0 * 0.8 + 14.0 * 0.9 + 24.0 * 0.85);
    assert!(
        close(d.heuristic(&Task::CollectAllObjs(R), &task, &s), want),
        "{}",
        d.heuristic(&Task::CollectAllObjs(R), &task, &s)
    );
    // Every known object delivered: nothing left.
    let mut done = s.clone();
    for o in [MULTIMETER, DRILL, RELAY, KLT, MUSTARD] {
        d.observe(&mut done, &Observation::Holding(Some(o)));
        d.observe(&mut done, &Observation::Placed(o, GOAL));
    }
    assert_eq!(d.heuristic(&Task::CollectAllObjs(R), &task, &done), 0.0);
    // Only the box left: it has no reward.
    let mut boxed = done.clone();
    boxed.obj_mut(KLT).delivered = false;
    assert_eq!(d.heuristic(&Task::CollectAllObjs(R), &task, &boxed), 0.0);

    // Non-negative along random runs of the command models.
    let commands = |s: &State| {
        let mut v = vec![Command::Wait(R, 10), Command::PerceiveTable(R, A, 0, -85)];
        for p in [Place::Start, Place::Base(A), Place::Base(B), Place::Base(GOAL), Place::Scan(C)] {
            v.push(Command::Move(R, s.at.unwrap_or(Place::Start), p));
        }
        for o in s.object_ids() {
            for tb in s.table_ids() {
                v.push(Command::Grasp(R, o, Surface::Table(tb)));
                v.push(Command::Place(R, o, tb));
                v.push(Command::StoreObject(R, tb, o, KLT));
            }
            v.push(Command::ReadCurrentPose(R, o, 0, -85));
        }
        v
    };
    let mut rng = Rng::seed(17);
    for run in 0..200 {
        let mut s = all_seen(&sc, &d, d.initial_state());
        for _ in 0..60 {
            let cs = commands(&s);
            let c = cs[rng.below(cs.len())];
            let out = d.model(&c, &mut s, &mut rng);
            assert!(out.cost.0 >= 0.0, "{c:?}");
            let r = d.reward(&c, out.ok, &s);
            assert!(r >= 0.0, "{c:?}");
            let h = d.heuristic(&Task::CollectAllObjs(R), &task, &s);
            assert!(h >= 0.0 && h.is_finite(), "run {run}: heuristic {h} after {c:?}");
        }
    }
}

#[test]
fn the_shipped_scenarios_give_consistent_domains() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let mut paths: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    paths.sort();
    assert!(!paths.is_empty());
    for path in paths {
        let mut sc = Scenario::load(&path).unwrap();
        assert_eq!(sc.methods, mobipick::Methods::Learning, "the shipped files use the default");
        sc.methods = mobipick::Methods::Paper;
        let d = sc.domain();
        let s0 = d.initial_state();
        let name = path.display();
        assert_eq!(s0.target, sc.layout.target, "{name}");
        assert!(s0.table_ids().all(|tb| s0.is_unvisited(tb)), "{name}");
        assert_eq!(
            d.heuristic(&Task::CollectAllObjs(R), &Task::CollectAllObjs(R), &s0),
            0.0,
            "{name}"
        );
        // Perceived at their true poses, objects are on their true tables,
        // and the unvisited source tables with tools are offered in order.
        let s = all_seen(&sc, &d, s0);
        for (i, t) in sc.objects.iter().enumerate() {
            assert_eq!(s.obj(ObjId(i as u8)).on, Some(t.table), "{name}: object {i}");
        }
        let mut want: Vec<TableId> = sc
            .objects
            .iter()
            .zip(&sc.layout.objects)
            .filter(|(t, o)| t.table != sc.layout.target && o.class == mobipick::ObjectClass::Tool)
            .map(|(t, _)| t.table)
            .collect();
        want.sort();
        want.dedup();
        let got: Vec<TableId> = offered(&d, Task::CollectObjsFromTable(R), &s)
            .into_iter()
            .map(|(_, p)| match p {
                Params::Table(tb) => tb,
                other => panic!("{other:?}"),
            })
            .collect();
        assert_eq!(got, want, "{name}");
    }
}
