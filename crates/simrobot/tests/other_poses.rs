//! Objects the default pose cannot detect (issue 11, item 4): a table may
//! declare other sides the base can stand at, and the learning methods look
//! and grasp from them when the planner finds it worth the time. Each claim
//! holds on trial 1.1, trial 1.1 turned by 90 degrees and trial 1.2
//! mirrored (generated layouts), over 20 seeds; trial 3.3's mustard stays
//! undetectable from every reachable pose, as on the paper's robot.

use mobipick::{ArmPose, Mobipick, Place, Pose, Scenario, Side, TableId};
use simrobot::{confidence, run, RunOptions, TrialRun, THRESHOLD};

mod support;
use support::shipped;

/// A tool on table_1 turned to face its left end, so sharply angle-sensitive
/// that only a camera on that side detects it.
const TURNED_AWAY: &str = r#"
[[objects]]
name = "screwdriver"
class = "tool"
reward = 25.0
success = 0.9
grasp = 0.9
visibility = 0.9
angle_sensitivity = 6.0
yaw_deg = -90.0                # its front faces the left end (0: the front)
table = "table_1"
x = 0.0
y = 0.2
"#;

/// `file` with `sides` declared on table_1 and `extra` appended, the time
/// limit moved from 500 s to 900 s: the robot reaches table_1 at about
/// 400 s, and the claim is about an object with 150 s or more left.
fn variant(file: &str, sides: &str, extra: &str) -> Scenario {
    let sided = format!("name = \"table_1\"\nsides = {sides}");
    let text = shipped(file).replacen("name = \"table_1\"", &sided, 1).replacen(
        "eta = 500.0",
        "eta = 900.0",
        1,
    );
    Scenario::parse("variant.toml", &format!("{text}\n{extra}")).expect("a valid variant")
}

/// The same lab with every pose passed through a rigid motion `f`; a
/// reflection swaps the sides left and right (`swap`).
fn moved(mut sc: Scenario, f: impl Fn(Pose) -> Pose, swap: bool) -> Scenario {
    for t in &mut sc.layout.tables {
        t.center = f(t.center);
        if swap {
            for s in &mut t.sides {
                *s = match *s {
                    Side::Left => Side::Right,
                    Side::Right => Side::Left,
                    Side::Back => Side::Back,
                };
            }
        }
    }
    for o in &mut sc.objects {
        o.pose = f(o.pose);
    }
    sc.layout.start = f(sc.layout.start);
    sc
}

/// The three labs of the claims, each with the turned-away screwdriver.
fn labs(sides: &str) -> Vec<(&'static str, Scenario)> {
    let turn = |p: Pose| Pose::new(-p.y, p.x, p.theta + std::f64::consts::FRAC_PI_2);
    let mirror = |p: Pose| Pose::new(-p.x, p.y, std::f64::consts::PI - p.theta);
    vec![
        ("1.1", variant("1.1-box-used.toml", sides, TURNED_AWAY)),
        ("1.1 turned", moved(variant("1.1-box-used.toml", sides, TURNED_AWAY), turn, false)),
        (
            "1.2 mirrored",
            moved(variant("1.2-box-unavailable.toml", sides, TURNED_AWAY), mirror, true),
        ),
    ]
}

fn go(sc: &Scenario, seed: u64) -> TrialRun {
    run(sc, &RunOptions { seed: Some(seed), ..RunOptions::default() }).expect("a run")
}

fn collected(r: &TrialRun, name: &str) -> bool {
    r.result.collected_names.iter().any(|n| n == name)
}

/// The best detection confidence of object `i` from `place` over every
/// camera view of the observation family (and the scan posture there).
fn best_confidence(sc: &Scenario, d: &Mobipick, i: usize, place: Place) -> f64 {
    let base = d.place_pose(place);
    let p = &d.perception;
    let truth = &sc.objects[i];
    let views = p.pan_set.iter().flat_map(|&pan| p.lift_set.iter().map(move |&l| (pan, l)));
    let frusta = views
        .map(|(pan, lift)| d.viewer().frustum(base, ArmPose::Observe, pan, lift))
        .chain([d.viewer().frustum(base, ArmPose::Scan, 0, 0)]);
    let height = d.layout.table(truth.table).height;
    let size = d.layout.objects[i].size;
    frusta
        .flatten()
        .map(|f| confidence(&f, truth, truth.pose, size, height, sc.truth.detect_range))
        .fold(0.0, f64::max)
}

/// Every place the base can stand at near table `tb`.
fn reachable(d: &Mobipick, tb: TableId) -> Vec<Place> {
    let sides = d.layout.table(tb).sides.iter().map(|&s| Place::Side(tb, s));
    [Place::Base(tb), Place::Scan(tb)].into_iter().chain(sides).collect()
}

#[test]
fn the_variants_hide_the_object_from_the_front_only() {
    for (name, sc) in labs("[\"left\"]") {
        let d = sc.domain();
        let i = sc.objects.len() - 1;
        let tb = sc.objects[i].table;
        for place in [Place::Base(tb), Place::Scan(tb)] {
            let c = best_confidence(&sc, &d, i, place);
            assert!(c < THRESHOLD, "{name}: seen from {place:?} ({c:.3})");
        }
        let side = *d.layout.table(tb).sides.first().expect("a declared side");
        let c = best_confidence(&sc, &d, i, Place::Side(tb, side));
        assert!(c >= THRESHOLD, "{name}: not seen from its side ({c:.3})");
    }
}

#[test]
fn an_object_only_another_side_sees_is_collected() {
    for (name, sc) in labs("[\"left\"]") {
        let got = (1..=20).filter(|&seed| collected(&go(&sc, seed), "screwdriver")).count();
        eprintln!("{name}: the screwdriver collected in {got} of 20 seeds");
        assert!(got >= 16, "{name}: the screwdriver collected in {got} of 20 seeds");
    }
    // Without the side, it cannot be: the claim is the side's doing.
    let (_, sc) = labs("[]").swap_remove(0);
    let got = (1..=20).filter(|&seed| collected(&go(&sc, seed), "screwdriver")).count();
    assert_eq!(got, 0, "no side, no screwdriver");
}

#[test]
fn trial_3_3_keeps_its_mustard_hidden_from_every_reachable_pose() {
    // Even with every other side of table_2 reachable but the back (the
    // mustard faces the back: a robot there would see it).
    let text = shipped("3.3-perception-failed.toml").replacen(
        "name = \"table_2\"",
        "name = \"table_2\"\nsides = [\"left\", \"right\"]",
        1,
    );
    for text in [shipped("3.3-perception-failed.toml"), text] {
        let sc = Scenario::parse("3.3.toml", &text).expect("3.3 loads");
        let d = sc.domain();
        let i = d.layout.objects.iter().position(|o| o.name == "mustard").expect("the mustard");
        for place in reachable(&d, sc.objects[i].table) {
            let c = best_confidence(&sc, &d, i, place);
            assert!(c < THRESHOLD, "mustard seen from {place:?} ({c:.3})");
        }
    }
}

#[test]
fn the_changing_lab_file_is_this_lab() {
    // What the README's 200-seed sweeps run is what these tests build.
    let built = variant("1.1-box-used.toml", "[\"left\"]", TURNED_AWAY);
    assert_eq!(support::changing_file_as("other-side.toml", &built), built);
}
