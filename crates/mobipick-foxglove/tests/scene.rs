//! The scene drawn for hand-made beliefs: where the belief puts an object
//! and with what opacity, the truth beside it, and the frustum of a
//! perception coloured by what it saw.

use foxglove::messages::{SceneEntity, SceneUpdate};
use mobipick::{Command, ObjId, Pose, Robot, Scenario, State, TableId};
use mobipick_foxglove::{foxglove, LabScene, Truth, LOOKS_SHOWN};
use simrobot::Whereabouts;
use std::path::PathBuf;

fn scenario() -> Scenario {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    Scenario::load(&root.join("scenarios/1.1-box-used.toml")).expect("trial 1.1 loads")
}

fn entity<'a>(s: &'a SceneUpdate, id: &str) -> Option<&'a SceneEntity> {
    s.entities.iter().find(|e| e.id == id)
}

fn meta(e: &SceneEntity, key: &str) -> f64 {
    e.metadata
        .iter()
        .find(|kv| kv.key == key)
        .and_then(|kv| kv.value.parse().ok())
        .unwrap_or(f64::NAN)
}

/// The truth at the start of the scenario.
fn start_truth(sc: &Scenario) -> Truth {
    Truth {
        base: sc.layout.start,
        objects: sc.objects.iter().map(|t| Whereabouts::On(t.table, t.pose)).collect(),
    }
}

#[test]
fn an_object_never_perceived_is_believed_only_as_the_prior_puts_it() {
    let sc = scenario();
    let lab = LabScene::new(&sc);
    let s = sc.domain().initial_state();
    let name = &sc.layout.objects[0].name;
    let truth = start_truth(&sc);
    let with = lab.scene(0.0, &s, Some(&truth));
    assert!(entity(&with, &format!("object/{name}/true")).is_some());
    // The learning belief's prior spreads it over the tables: drawn in the
    // middle of the likeliest, as faint as the prior says; never at a pose.
    let prior = s.elsewhere(ObjId(0)).to_vec().iter().copied().fold(0.0f32, f32::max);
    match entity(&with, &format!("object/{name}/belief")) {
        None => assert_eq!(prior, 0.0),
        Some(e) => {
            assert!((meta(e, "probability") - f64::from(prior)).abs() < 1e-6);
            assert!(prior < 1.0);
            let p = e.cubes[0].pose.as_ref().and_then(|p| p.position.as_ref()).expect("a position");
            let at_a_centre = sc
                .layout
                .tables
                .iter()
                .any(|t| (t.center.x - p.x).abs() < 1e-9 && (t.center.y - p.y).abs() < 1e-9);
            assert!(at_a_centre, "drawn in the middle of a table");
        }
    }
    let without = lab.scene(0.0, &s, None);
    assert!(without.entities.iter().all(|e| !e.id.ends_with("/true")), "no truth, none drawn");
    for t in &sc.layout.tables {
        assert!(entity(&without, &format!("table/{}", t.name)).is_some());
    }
}

#[test]
fn the_likeliest_place_is_drawn_with_its_probability_as_opacity() {
    let sc = scenario();
    let lab = LabScene::new(&sc);
    let mut s: State = sc.domain().initial_state();
    let o = ObjId(0);
    let (tb, pose) = (sc.objects[0].table, sc.objects[0].pose);
    let other = TableId(if tb.0 == 0 { 1 } else { 0 });
    {
        let b = s.obj_mut(o);
        b.pose = Some(pose);
        b.on = Some(tb);
        b.here = 0.3;
        let far = s.elsewhere_mut(o);
        far.fill(0.0);
        far[other.0 as usize] = 0.6;
    }
    let name = &sc.layout.objects[0].name;
    let scene = lab.scene(1.0, &s, None);
    let e = entity(&scene, &format!("object/{name}/belief")).expect("a belief is drawn");
    let c = &e.cubes[0];
    let centre = sc.layout.table(other).center;
    let p = c.pose.as_ref().and_then(|p| p.position.as_ref()).expect("a position");
    assert!((p.x - centre.x).abs() < 1e-9 && (p.y - centre.y).abs() < 1e-9, "on the other table");
    assert!((c.color.as_ref().expect("a colour").a - 0.6).abs() < 1e-6);
    assert!((meta(e, "probability") - 0.6).abs() < 1e-6);

    // Likelier where it was seen: drawn there, at 0.3 + nothing else bigger.
    s.obj_mut(o).here = 0.7;
    s.elsewhere_mut(o)[other.0 as usize] = 0.2;
    let scene = lab.scene(2.0, &s, None);
    let e = entity(&scene, &format!("object/{name}/belief")).expect("a belief is drawn");
    let p = e.cubes[0].pose.as_ref().and_then(|p| p.position.as_ref()).expect("a position");
    assert!((p.x - pose.x).abs() < 1e-9 && (p.y - pose.y).abs() < 1e-9, "where it was seen");
    assert!((meta(e, "probability") - 0.7).abs() < 1e-6);
}

#[test]
fn a_perception_adds_its_frustum_coloured_by_what_it_saw_and_only_the_latest_stay() {
    let sc = scenario();
    let mut lab = LabScene::new(&sc);
    let mut s: State = sc.domain().initial_state();
    let o = ObjId(0);
    let tb = sc.objects[0].table;
    // The robot at the object's table's base pose, the object known there.
    let base = sc.layout.place(mobipick::Place::Base(tb), &sc.perception);
    s.base = base;
    s.obj_mut(o).pose = Some(sc.objects[0].pose);
    s.obj_mut(o).on = Some(tb);
    let truth = Truth { base, ..start_truth(&sc) };
    let (pan, lift) = sc.perception.default_view;
    lab.command(5.0, &Command::ReadCurrentPose(Robot(1), o, pan, lift), &s, Some(&truth));
    // Turned far away: the object cannot be in view.
    let away = Truth {
        base: Pose::new(base.x, base.y, base.theta + std::f64::consts::PI),
        ..truth.clone()
    };
    lab.command(6.0, &Command::ReadCurrentPose(Robot(1), o, pan, lift), &s, Some(&away));
    let looks: Vec<_> = lab.looks().collect();
    assert_eq!(looks.len(), 2);
    assert!(!looks[1].visible, "turned away, nothing in view");
    let scene = lab.scene(6.0, &s, Some(&away));
    let frusta: Vec<&SceneEntity> =
        scene.entities.iter().filter(|e| e.id.starts_with("perception/")).collect();
    assert_eq!(frusta.len(), 2);
    let colour = |e: &SceneEntity| e.lines[0].color.expect("a colour");
    assert!(colour(frusta[1]).r > colour(frusta[1]).g, "not seen: red");
    assert_eq!(frusta[0].lines[0].points.len(), 24, "12 face edges and 4 rays, as point pairs");
    for k in 0..LOOKS_SHOWN + 3 {
        lab.command(
            7.0 + k as f64,
            &Command::PerceiveTable(Robot(1), tb, pan, lift),
            &s,
            Some(&truth),
        );
    }
    assert_eq!(lab.looks().count(), LOOKS_SHOWN, "memory stays bounded");
    let scene = lab.scene(20.0, &s, Some(&truth));
    let ids: Vec<&str> = scene
        .entities
        .iter()
        .map(|e| e.id.as_str())
        .filter(|i| i.starts_with("perception/"))
        .collect();
    assert_eq!(ids.len(), LOOKS_SHOWN);
    assert_eq!(ids.last().copied(), Some(format!("perception/{}", LOOKS_SHOWN + 4).as_str()));
    let _ = foxglove::messages::SceneUpdate::default();
}

/// Labs nobody drew by hand: on generated scenarios (2 to 5 tables, any
/// headings, 1 to 6 tools, a box or none) every table and every object's
/// true cube stands where the scenario puts it, with its size.
#[test]
fn generated_labs_are_drawn_as_their_scenarios_say() {
    let settings = mobipick::GeneratorSettings::default();
    for seed in 0..40 {
        let sc = mobipick::generate(&settings, seed).expect("a generated scenario").scenario;
        let lab = LabScene::new(&sc);
        let scene = lab.scene(0.0, &sc.domain().initial_state(), Some(&start_truth(&sc)));
        for t in &sc.layout.tables {
            let e = entity(&scene, &format!("table/{}", t.name)).expect("every table is drawn");
            let c = &e.cubes[0];
            let p = c.pose.as_ref().and_then(|p| p.position.as_ref()).expect("a position");
            let size = c.size.as_ref().expect("a size");
            assert!((p.x - t.center.x).abs() < 1e-9 && (p.y - t.center.y).abs() < 1e-9, "{seed}");
            assert!((size.x - t.depth).abs() < 1e-9 && (size.y - t.width).abs() < 1e-9, "{seed}");
            assert!((size.z - t.height).abs() < 1e-9, "{seed}");
        }
        for (o, truth) in sc.layout.objects.iter().zip(&sc.objects) {
            let e = entity(&scene, &format!("object/{}/true", o.name)).expect("drawn");
            let c = &e.cubes[0];
            let p = c.pose.as_ref().and_then(|p| p.position.as_ref()).expect("a position");
            let h = sc.layout.table(truth.table).height;
            assert!((p.x - truth.pose.x).abs() < 1e-9 && (p.y - truth.pose.y).abs() < 1e-9);
            assert!((p.z - (h + o.size[2] / 2.0)).abs() < 1e-9, "{seed}: {}", o.name);
        }
    }
}
