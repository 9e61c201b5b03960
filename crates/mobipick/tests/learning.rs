//! The learning belief and methods (the default; `methods = "paper"` turns
//! them off): every perception, hit or miss, updates where each object may
//! be, in the actor (from the robot's reports) and the planner (from its
//! sampled outcomes) alike, and the methods offer moving on once looking has
//! failed. On trial 1.1's layout: table_1 (0) holds the multimeter, table_2
//! (1) the drill, mustard, relay and box, table_3 (2) nothing; 3 is the target.

use mobipick::{
    Methods, Mobipick, ObjId, ObjSet, Observation, Params, Place, Pose, Scenario, State, TableId,
    Task,
};
use opmodel::{Domain, Label, Rng};
use std::collections::BTreeSet;

mod support;
use support::offered;

const R: mobipick::Robot = mobipick::Robot(1);
const T1: TableId = TableId(0);
const T2: TableId = TableId(1);
const T3: TableId = TableId(2);
const GOAL: TableId = TableId(3);
const MULTIMETER: ObjId = ObjId(0);
const DRILL: ObjId = ObjId(1);
const RELAY: ObjId = ObjId(3);
const KLT: ObjId = ObjId(4);

fn scenario() -> Scenario {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/1.1-box-used.toml");
    Scenario::load(std::path::Path::new(path)).expect("trial 1.1 loads")
}

/// Every object seen (coarsely) at its true pose, the base at `p`.
fn seen_from(sc: &Scenario, d: &Mobipick, p: Place) -> State {
    let mut s = d.initial_state();
    for (i, t) in sc.objects.iter().enumerate() {
        d.observe(&mut s, &Observation::Object(ObjId(i as u8), t.pose, false));
    }
    d.observe(&mut s, &Observation::Base(d.place_pose(p), Some(p)));
    s
}

fn names(v: &[(String, Params)]) -> Vec<&str> {
    v.iter().map(|(n, _)| n.as_str()).collect()
}

/// A view from which the model's frustum check sees `o`.
fn seeing_view(d: &Mobipick, s: &State, o: ObjId) -> (i16, i16) {
    let p = &d.perception;
    let views = p.pan_set.iter().flat_map(|&pan| p.lift_set.iter().map(move |&l| (pan, l)));
    views.into_iter().find(|&(pan, lift)| d.sees(s, o, pan, lift)).expect("some view sees it")
}

fn close(a: f32, b: f32) -> bool {
    (a - b).abs() < 1e-5
}

#[test]
fn the_prior_and_a_sighting_say_where_an_object_may_be() {
    let sc = scenario();
    let d = sc.domain();
    let e = &d.estimates;
    let s = d.initial_state();
    // Not seen yet: the prior shared among the three source tables.
    let share = e.prior_on_tables as f32 / 3.0;
    for tb in [T1, T2, T3] {
        assert!(close(s.elsewhere(DRILL)[tb.0 as usize], share));
    }
    assert_eq!(s.elsewhere(DRILL)[GOAL.0 as usize], 0.0, "nothing on the target");
    // Seen on table_2: there with `stays`, the rest on the other source
    // tables and "taken away", in equal shares.
    let s = seen_from(&sc, &d, Place::Start);
    let b = s.obj(DRILL);
    assert_eq!(b.on, Some(T2));
    assert!(close(b.here, e.stays as f32));
    let rest = (1.0 - e.stays as f32) / 3.0;
    let far = s.elsewhere(DRILL);
    assert!(close(far[T1.0 as usize], rest) && close(far[T3.0 as usize], rest));
    assert_eq!(far[T2.0 as usize], 0.0);
}

#[test]
fn a_failed_read_lowers_the_belief_alike_for_actor_and_planner() {
    let sc = scenario();
    let d = sc.domain();
    let s = seen_from(&sc, &d, Place::Base(T2));
    let (pan, lift) = seeing_view(&d, &s, DRILL);
    let read = mobipick::Command::ReadCurrentPose(R, DRILL, pan, lift);
    // The actor: the robot reports the miss.
    let mut actor = s.clone();
    d.observe(&mut actor, &Observation::NotDetected(DRILL, pan, lift));
    let (q, pd) = (d.estimates.stays as f32, d.estimates.read_detect as f32);
    let want = q * (1.0 - pd) / (1.0 - q * pd);
    assert!(close(actor.obj(DRILL).here, want), "{} != {want}", actor.obj(DRILL).here);
    assert!(actor.obj(DRILL).missed);
    assert!(actor.elsewhere(DRILL)[T1.0 as usize] > s.elsewhere(DRILL)[T1.0 as usize]);
    // The planner: success at here x read_detect, and a sampled miss leaves
    // the same belief as the reported one.
    let mut rng = Rng::seed(5);
    let (mut hits, n, mut missed) = (0, 20_000, None);
    for _ in 0..n {
        let mut t = s.clone();
        if d.model(&read, &mut t, &mut rng).ok {
            hits += 1;
            assert!(t.obj(DRILL).fine && t.obj(DRILL).here == 1.0, "a hit makes it certain");
        } else {
            missed.get_or_insert(t);
        }
    }
    let rate = hits as f64 / n as f64;
    let p = f64::from(q * pd);
    assert!((rate - p).abs() < 5.0 * (p * (1.0 - p) / n as f64).sqrt(), "{rate} vs {p}");
    assert_eq!(missed.expect("some misses").obj(DRILL), actor.obj(DRILL));
    // A view the frustum check says cannot see it teaches nothing.
    let blind = d
        .perception
        .pan_set
        .iter()
        .flat_map(|&pan| d.perception.lift_set.iter().map(move |&l| (pan, l)))
        .find(|&(pan, lift)| !d.sees(&s, DRILL, pan, lift));
    if let Some((pan, lift)) = blind {
        let mut t = s.clone();
        d.observe(&mut t, &Observation::NotDetected(DRILL, pan, lift));
        assert_eq!(t.obj(DRILL), s.obj(DRILL));
    }
}

/// How many of the 8 cells of `tb`'s top (2 deep by 4 wide, as the belief
/// documents) a look from the believed base of `s` at (pan, lift) covers:
/// a 10 x 10 x 15 cm box at the cell's centre inside the frustum.
fn cells_covered(d: &Mobipick, s: &State, tb: TableId, (pan, lift): (i16, i16)) -> u32 {
    let t = d.layout.table(tb);
    let centre = |c: usize| {
        t.local(((c / 4) as f64 - 0.5) * t.depth / 2.0, ((c % 4) as f64 - 1.5) * t.width / 4.0, 0.0)
    };
    let probe = [0.1, 0.1, 0.15];
    (0..8)
        .filter(|&c| d.viewer().box_visible(s.base, pan, lift, centre(c), probe, t.height))
        .count() as u32
}

#[test]
fn a_table_perception_learns_from_what_it_did_not_report() {
    let sc = scenario();
    let d = sc.domain();
    let e = &d.estimates;
    let mut s = d.initial_state();
    d.observe(&mut s, &Observation::Base(d.place_pose(Place::Base(T3)), Some(Place::Base(T3))));
    d.observe(&mut s, &Observation::Arm(0, 0, mobipick::ArmPose::Observe));
    let view = d.perception.default_view;
    let cover = cells_covered(&d, &s, T3, view);
    assert!(cover >= 4, "the default view covers most of the top: {cover}");
    // Not located: in each cell alike, detectable from the front with
    // `side_visible`, then found with `table_detect` where the look covers.
    let pd = (e.table_detect * e.side_visible) as f32 * cover as f32 / 8.0;
    let before = s.elsewhere(RELAY).to_vec();
    let m = before[T3.0 as usize];
    let mut after = s.clone();
    d.observe(&mut after, &Observation::TablePerceived(T3, view.0, view.1, ObjSet::default()));
    let b = after.elsewhere(RELAY).to_vec();
    assert!(close(b[T3.0 as usize], m * (1.0 - pd) / (1.0 - m * pd)), "table_3: {b:?}");
    assert!(b[T1.0 as usize] > before[T1.0 as usize], "the others gain");
    // The planner finds an unseen object at the belief's chance times that
    // probability, in a covered cell of the table.
    let scan = mobipick::Command::PerceiveTable(R, T3, view.0, view.1);
    let mut rng = Rng::seed(9);
    let n = 20_000;
    let mut found = 0;
    for _ in 0..n {
        let mut t = s.clone();
        assert!(d.model(&scan, &mut t, &mut rng).ok);
        if t.obj(RELAY).on == Some(T3) {
            found += 1;
            let pose = t.obj(RELAY).pose.expect("found: a pose");
            assert!(d.layout.table(T3).contains(pose.x, pose.y, 0.0));
        } else {
            // The same update as the actor's from the same miss.
            assert_eq!(t.elsewhere(RELAY).to_vec(), b);
            assert_eq!(t.looked, after.looked, "the look is counted alike");
        }
    }
    let p = f64::from(m * pd);
    let rate = found as f64 / n as f64;
    assert!((rate - p).abs() < 5.0 * (p * (1.0 - p) / n as f64).sqrt(), "{rate} vs {p}");
}

#[test]
fn a_miss_from_one_side_leaves_hope_for_the_others() {
    // table_3 of 1.1 with its left and back sides reachable.
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/1.1-box-used.toml"
    ))
    .expect("trial 1.1 reads");
    let text =
        text.replacen("name = \"table_3\"", "name = \"table_3\"\nsides = [\"left\", \"back\"]", 1);
    let sc = Scenario::parse("sides.toml", &text).expect("the variant is valid");
    let d = sc.domain();
    let perceive = |s: &mut State, p: Place| {
        d.observe(s, &Observation::Base(d.place_pose(p), Some(p)));
        d.observe(s, &Observation::Arm(0, 0, mobipick::ArmPose::Observe));
        let (pan, lift) = d.perception.default_view;
        d.observe(s, &Observation::TablePerceived(T3, pan, lift, ObjSet::default()));
    };
    let mut front = d.initial_state();
    perceive(&mut front, Place::Base(T3));
    let m = front.elsewhere(RELAY)[T3.0 as usize];
    // A second look from the front learns less than the first: what the
    // front did not show, it will likely not show again.
    let mut again = front.clone();
    perceive(&mut again, Place::Base(T3));
    let mut aside = front.clone();
    perceive(&mut aside, Place::Side(T3, mobipick::Side::Left));
    let (a, b) = (again.elsewhere(RELAY)[T3.0 as usize], aside.elsewhere(RELAY)[T3.0 as usize]);
    assert!(b < a && a < m, "a look from the left says more: {m} -> front {a}, left {b}");
    // Reads follow the side too: an object seen only from the left is
    // expected less surely from the front.
    let mut s = d.initial_state();
    let left = Place::Side(T3, mobipick::Side::Left);
    d.observe(&mut s, &Observation::Base(d.place_pose(left), Some(left)));
    let spot = d.layout.table(T3).local(0.0, 0.0, 0.0);
    d.observe(&mut s, &Observation::Object(RELAY, spot, false));
    assert_eq!(s.obj(RELAY).seen_from, 1 << 1, "seen from the left only");
    let offered_at = |s: &State| {
        let got = offered(&d, Task::GetObject(R, RELAY, T3), s);
        got.into_iter().map(|(_, p)| p).collect::<Vec<_>>()
    };
    assert_eq!(
        offered_at(&s),
        [Params::At(Place::Base(T3)), Params::At(left)],
        "the front, and the side it was seen from"
    );
    let mut front_seen = s.clone();
    d.observe(
        &mut front_seen,
        &Observation::Base(d.place_pose(Place::Base(T3)), Some(Place::Base(T3))),
    );
    d.observe(&mut front_seen, &Observation::Glimpsed(RELAY, spot));
    assert_eq!(front_seen.obj(RELAY).seen_from, 0b11);
    let back = Place::Side(T3, mobipick::Side::Back);
    assert!(!offered_at(&front_seen).contains(&Params::At(back)), "no reason for the back");
    // A failed read from the front: every side may show it.
    d.observe(&mut front_seen, &Observation::Arm(0, -85, mobipick::ArmPose::Observe));
    let (pan, lift) = seeing_view(&d, &front_seen, RELAY);
    d.observe(&mut front_seen, &Observation::NotDetected(RELAY, pan, lift));
    assert!(front_seen.obj(RELAY).missed);
    assert_eq!(offered_at(&front_seen).len(), 3);
}

#[test]
fn the_papers_belief_learns_nothing_from_misses_or_glimpses() {
    let mut sc = scenario();
    sc.methods = Methods::Paper;
    let d = sc.domain();
    let s = seen_from(&sc, &d, Place::Base(T2));
    let mut t = s.clone();
    let pose = d.layout.table(T1).local(0.0, 0.0, 0.0);
    for obs in [
        Observation::NotDetected(DRILL, 0, -85),
        Observation::TablePerceived(T2, 0, -85, ObjSet::default()),
        Observation::Glimpsed(DRILL, pose),
        Observation::ReadEnded(RELAY, T2, 0, -85, ObjSet::default()),
    ] {
        d.observe(&mut t, &obs);
    }
    assert_eq!(t, s);
    assert_eq!(s.obj(DRILL).here, 1.0, "the paper's belief is certain");
}

#[test]
fn a_glimpse_moves_what_was_believed_elsewhere_and_reopens_a_left_table() {
    let sc = scenario();
    let d = sc.domain();
    let mut s = seen_from(&sc, &d, Place::Base(T1));
    s.left.insert(T1);
    let on_t1 = d.layout.table(T1).local(0.1, 0.1, 0.0);
    d.observe(&mut s, &Observation::Glimpsed(RELAY, on_t1));
    assert_eq!(s.obj(RELAY).on, Some(T1));
    assert!(!s.left.has(T1), "table_1 changed: it is open again");
    // Glimpsed where it was believed: the estimate stays, the doubt goes.
    let mut t = seen_from(&sc, &d, Place::Base(T2));
    let pose = t.obj(DRILL).pose;
    d.observe(&mut t, &Observation::NotDetected(DRILL, 0, -85));
    let nearby = d.layout.table(T2).local(0.0, 0.0, 0.0);
    d.observe(&mut t, &Observation::Glimpsed(DRILL, nearby));
    assert_eq!(t.obj(DRILL).pose, pose);
    assert!(!t.obj(DRILL).missed);
}

#[test]
fn moving_on_is_offered_once_looking_failed_or_nothing_is_left() {
    let sc = scenario();
    let d = sc.domain();
    let s = seen_from(&sc, &d, Place::Base(T2));
    let at = Task::AtTable(R, T2);
    let fresh = offered(&d, at, &s);
    assert_eq!(
        names(&fresh),
        ["collect_obj", "collect_obj", "collect_obj", "collect_obj_with_box"],
        "fresh objects wait: no leaving yet"
    );
    let perceive = Task::Perceive(R, DRILL);
    assert!(!names(&offered(&d, perceive, &s)).contains(&"stop_looking"));
    let (pan, lift) = seeing_view(&d, &s, DRILL);
    let mut missed = s.clone();
    d.observe(&mut missed, &Observation::NotDetected(DRILL, pan, lift));
    let after = offered(&d, at, &missed);
    assert!(names(&after).contains(&"leave_table") && names(&after).contains(&"look_again"));
    assert_eq!(names(&offered(&d, perceive, &missed))[0], "stop_looking", "first: taken on ties");
    // A table with nothing located left: leave or look again.
    let t1 = offered(&d, Task::AtTable(R, T1), &{
        let mut t = seen_from(&sc, &d, Place::Base(T1));
        d.observe(&mut t, &Observation::Holding(Some(MULTIMETER)));
        d.observe(&mut t, &Observation::Placed(MULTIMETER, GOAL));
        t
    });
    // A look from the front only: table_1 declares no other side.
    assert_eq!(names(&t1), ["leave_table", "look_again"]);
    // A certain belief (the box just filled) explains a miss as bad luck.
    let mut boxed = s.clone();
    d.observe(&mut boxed, &Observation::Inside(RELAY, KLT));
    let view = seeing_view(&d, &boxed, KLT);
    d.observe(&mut boxed, &Observation::NotDetected(KLT, view.0, view.1));
    assert!(!boxed.obj(KLT).missed && boxed.obj(KLT).here == 1.0);
}

#[test]
fn a_left_table_with_only_hunches_is_visited_again_only_on_evidence() {
    let sc = scenario();
    let d = sc.domain();
    let tables = |s: &State| -> Vec<Params> {
        offered(&d, Task::CollectObjsFromTable(R), s).into_iter().map(|(_, p)| p).collect()
    };
    let mut s = seen_from(&sc, &d, Place::Base(T1));
    // The multimeter was looked for in vain and the robot left table_1.
    let (pan, lift) = seeing_view(&d, &s, MULTIMETER);
    d.observe(&mut s, &Observation::NotDetected(MULTIMETER, pan, lift));
    s.left.insert(T1);
    assert!(!tables(&s).contains(&Params::Table(T1)), "left, and nothing new seen there");
    assert!(tables(&s).contains(&Params::Table(T2)), "fresh tools wait on table_2");
    assert!(tables(&s).contains(&Params::Table(T3)), "table_3 may hold what was not seen");
    // A sighting there (a person put the relay on it) re-opens it.
    d.observe(&mut s, &Observation::Object(RELAY, d.layout.table(T1).local(0.0, 0.2, 0.0), false));
    assert_eq!(tables(&s)[0], Params::Table(T1), "tables with tools to collect come first");
}

#[test]
fn a_left_table_calls_the_robot_back_for_a_tool_more_likely_there_than_not() {
    let sc = scenario();
    let d = sc.domain();
    let tables = |s: &State| -> Vec<Params> {
        offered(&d, Task::CollectObjsFromTable(R), s).into_iter().map(|(_, p)| p).collect()
    };
    let mut s = seen_from(&sc, &d, Place::Base(T2));
    s.left.insert(T2);
    // In doubt (below what a sighting gives) but more likely there than not,
    // and never looked for in vain: the robot may come back, and may not stop.
    s.obj_mut(RELAY).here = 0.8;
    for o in [MULTIMETER, DRILL, ObjId(2)] {
        s.obj_mut(o).delivered = true;
    }
    assert!(tables(&s).contains(&Params::Table(T2)), "the relay calls the robot back");
    let stop = |s: &State| {
        names(&offered(&d, Task::CollectObjsFromTable(R), s)).contains(&"stop_collecting")
    };
    assert!(!stop(&s), "something likely is left: no stopping");
    // Less likely there than not: only new evidence brings the robot back.
    s.obj_mut(RELAY).here = 0.4;
    assert!(!tables(&s).contains(&Params::Table(T2)), "a hunch on a left table");
    assert!(stop(&s), "only hunches are left: stopping is offered");
    // Looked for in vain: the same, however sure the belief still is.
    s.obj_mut(RELAY).here = 0.8;
    s.obj_mut(RELAY).missed = true;
    assert!(!tables(&s).contains(&Params::Table(T2)), "a failed read settles it");
}

#[test]
fn a_perception_offers_the_views_that_can_show_the_object() {
    let sc = scenario();
    let d = sc.domain();
    let views = |s: &State, o: ObjId| -> Vec<(i16, i16)> {
        offered(&d, Task::Perceive(R, o), s)
            .into_iter()
            .filter_map(|(_, p)| match p {
                Params::View(pan, lift) => Some((pan, lift)),
                _ => None,
            })
            .collect()
    };
    let p = &d.perception;
    let every = 1 + p.pan_set.len() * p.lift_set.len()
        - usize::from(
            p.pan_set.contains(&p.default_view.0) && p.lift_set.contains(&p.default_view.1),
        );
    let s = seen_from(&sc, &d, Place::Base(T2));
    let some = views(&s, DRILL);
    assert!(!some.is_empty() && some.len() < every, "{} of {every} views", some.len());
    assert!(some.iter().all(|&(pan, lift)| d.sees(&s, DRILL, pan, lift)), "each can show it");
    // Within reach but behind the camera (the estimate may be off): no
    // view can, and every view is offered.
    let mut behind = s.clone();
    let base = behind.base;
    let back = Pose::new(base.x - 0.5 * base.theta.cos(), base.y - 0.5 * base.theta.sin(), 0.0);
    behind.obj_mut(DRILL).pose = Some(back);
    assert!(views(&s, DRILL).iter().all(|&(pan, lift)| !d.sees(&behind, DRILL, pan, lift)));
    assert_eq!(views(&behind, DRILL).len(), every, "none can: all are offered");
    // Out of reach from where the robot stands (the start): every view
    // would be refused, so only the default one is offered.
    let far = seen_from(&sc, &d, Place::Start);
    assert_eq!(views(&far, DRILL), [d.perception.default_view], "out of reach");
    // The paper's methods offer every view.
    let paper = sc.domain().with_methods(Methods::Paper);
    let all = offered(&paper, Task::Perceive(R, DRILL), &s);
    assert_eq!(all.len(), every);
}

/// A change that breaks a state.
type Breaks = fn(&mut State);

#[test]
fn bad_probabilities_in_a_state_are_refused_naming_the_field() {
    let sc = scenario();
    let d = sc.domain();
    let s = seen_from(&sc, &d, Place::Start);
    let cases: [(&str, Breaks); 5] = [
        ("objects[1].here", |s| s.obj_mut(DRILL).here = 1.5),
        ("objects[1].elsewhere[0]", |s| s.elsewhere_mut(DRILL)[0] = -0.1),
        ("objects[1].elsewhere", |s| s.elsewhere_mut(DRILL)[0] = 0.5),
        ("left", |s| s.left.insert(TableId(6))),
        ("scanned", |s| s.scanned.insert(TableId(6))),
    ];
    for (field, break_it) in cases {
        let mut t = s.clone();
        break_it(&mut t);
        let e = d.check_state(&t).expect_err(field);
        assert_eq!(e.field, field, "{e:?}");
    }
    d.check_state(&s).expect("the unbroken state is valid");
}

#[test]
fn the_box_may_go_to_another_table_or_be_fetched_from_one() {
    let mut sc = scenario();
    sc.layout.objects[MULTIMETER.0 as usize].reward = 30.0;
    let d = sc.domain();
    let s = seen_from(&sc, &d, Place::Base(T2));
    // The relay (14) in the box on table_2; the multimeter (30) waits on table_1.
    let mut boxed = s.clone();
    d.observe(&mut boxed, &Observation::Inside(RELAY, KLT));
    let deliver = Task::DeliverBox(R, KLT, T2);
    let on = offered(&d, deliver, &boxed);
    assert_eq!(names(&on), ["box_to_target", "box_to_table"], "to the target first");
    assert_eq!(on[1].1, Params::Table(T1));
    // The drill (30) in it as well: the detour would delay more than it hurries.
    let mut full = boxed.clone();
    d.observe(&mut full, &Observation::Inside(DRILL, KLT));
    assert_eq!(names(&offered(&d, deliver, &full)), ["box_to_target"]);
    // The multimeter looked for in vain: nothing located waits there.
    let (pan, lift) = seeing_view(&d, &seen_from(&sc, &d, Place::Base(T1)), MULTIMETER);
    let mut missed = boxed.clone();
    d.observe(
        &mut missed,
        &Observation::Base(d.place_pose(Place::Base(T1)), Some(Place::Base(T1))),
    );
    d.observe(&mut missed, &Observation::NotDetected(MULTIMETER, pan, lift));
    assert_eq!(names(&offered(&d, deliver, &missed)), ["box_to_target"]);
    // Two tools on table_1 and the box on table_2: it may be fetched, last.
    let mut two = seen_from(&sc, &d, Place::Base(T1));
    d.observe(
        &mut two,
        &Observation::Object(DRILL, d.layout.table(T1).local(0.1, 0.2, 0.0), false),
    );
    let at_t1 = offered(&d, Task::AtTable(R, T1), &two);
    assert_eq!(names(&at_t1).last(), Some(&"fetch_box"));
    assert_eq!(at_t1.last().map(|(_, p)| *p), Some(Params::Box(KLT)));
    // Not where the box stands, nor for one tool.
    assert!(!names(&offered(&d, Task::AtTable(R, T2), &two)).contains(&"fetch_box"));
    let one = seen_from(&sc, &d, Place::Base(T1));
    assert!(!names(&offered(&d, Task::AtTable(R, T1), &one)).contains(&"fetch_box"));
}

#[test]
fn a_read_teaches_about_the_others_in_its_view() {
    let sc = scenario();
    let d = sc.domain();
    let mut s = seen_from(&sc, &d, Place::Base(T2));
    d.observe(&mut s, &Observation::Arm(0, -85, mobipick::ArmPose::Observe));
    let (pan, lift) = seeing_view(&d, &s, DRILL);
    let before = s.obj(DRILL).here;
    // A read of the relay whose view shows the drill's estimate: not
    // glimpsed, the drill is in doubt, by the detection estimate.
    let mut missed = s.clone();
    d.observe(&mut missed, &Observation::ReadEnded(RELAY, T2, pan, lift, ObjSet::default()));
    let (m, pd) = (before, d.estimates.table_detect as f32);
    assert!(close(missed.obj(DRILL).here, m * (1.0 - pd) / (1.0 - m * pd)));
    assert!(!missed.obj(DRILL).missed, "only a read of the drill itself marks it missed");
    assert_eq!(
        missed.obj(RELAY).here,
        s.obj(RELAY).here,
        "the read object learns from its own report"
    );
    // Glimpsed: nothing to doubt.
    let mut glimpsed = s.clone();
    let seen: ObjSet = [DRILL].into_iter().collect();
    d.observe(&mut glimpsed, &Observation::ReadEnded(RELAY, T2, pan, lift, seen));
    assert_eq!(glimpsed.obj(DRILL).here, before);
    // In doubt, the drill no longer holds the robot at the table.
    let at = Task::AtTable(R, T2);
    assert!(!names(&offered(&d, at, &s)).contains(&"leave_table"));
    assert!(names(&offered(&d, at, &missed)).contains(&"leave_table"));
}

#[test]
fn a_glimpse_keeps_a_surer_belief() {
    let sc = scenario();
    let d = sc.domain();
    let mut s = seen_from(&sc, &d, Place::Base(T2));
    let pose = s.obj(DRILL).pose.expect("seen");
    d.observe(&mut s, &Observation::Object(DRILL, pose, true));
    assert_eq!(s.obj(DRILL).here, 1.0, "a fine read makes it certain");
    d.observe(&mut s, &Observation::Glimpsed(DRILL, pose));
    assert_eq!(s.obj(DRILL).here, 1.0, "a glimpse does not lower it to `stays`");
}

/// The labels of `command`'s sampled outcomes from `s` that found what
/// `found` asks about, and of those that did not (each seen at least once).
fn labels_found_and_not(
    d: &Mobipick,
    s: &State,
    command: mobipick::Command,
    found: impl Fn(&State) -> bool,
) -> (BTreeSet<Label>, BTreeSet<Label>) {
    let (mut hit, mut miss) = (BTreeSet::new(), BTreeSet::new());
    let mut rng = Rng::seed(5);
    for _ in 0..2_000 {
        let mut t = s.clone();
        let label = d.model(&command, &mut t, &mut rng).label;
        if found(&t) { &mut hit } else { &mut miss }.insert(label);
    }
    assert!(!hit.is_empty() && !miss.is_empty(), "{command:?}: found {hit:?}, missed {miss:?}");
    (hit, miss)
}

#[test]
fn a_look_that_found_an_object_is_labelled_apart_from_one_that_found_none() {
    let sc = scenario();
    let d = sc.domain();
    // A table perception of table_3, where the belief may put any loose
    // object: a find moves an object's belief there, a miss does not.
    let mut s = d.initial_state();
    d.observe(&mut s, &Observation::Base(d.place_pose(Place::Base(T3)), Some(Place::Base(T3))));
    d.observe(&mut s, &Observation::Arm(0, 0, mobipick::ArmPose::Observe));
    let view = d.perception.default_view;
    let scan = mobipick::Command::PerceiveTable(R, T3, view.0, view.1);
    let before = s.clone();
    let found =
        |t: &State| t.object_ids().any(|o| t.obj(o).on == Some(T3) && before.obj(o).on != Some(T3));
    let (hit, miss) = labels_found_and_not(&d, &s, scan, found);
    assert!(hit.is_disjoint(&miss), "perceive_table: found {hit:?}, none {miss:?}");
    // Which objects it found stays out of the label: one label for a find.
    assert_eq!(hit.len(), 1, "perceive_table: {hit:?}");
    // A read of the relay whose view shows the drill: a glimpse of it is
    // a find, never labelled as a plain success or failure.
    let mut s = seen_from(&sc, &d, Place::Base(T2));
    d.observe(&mut s, &Observation::Arm(0, -85, mobipick::ArmPose::Observe));
    let (pan, lift) = seeing_view(&d, &s, DRILL);
    let read = mobipick::Command::ReadCurrentPose(R, RELAY, pan, lift);
    let before = s.obj(DRILL).here;
    let (hit, _) = labels_found_and_not(&d, &s, read, |t| t.obj(DRILL).here >= before);
    let plain = [Label::OK, Label::FAILED];
    assert!(hit.iter().all(|l| !plain.contains(l)), "read_current_pose: glimpsed {hit:?}");
}
