//! Generated scenarios (issue 13): a thousand seeds under the default
//! settings and more under others, each valid, written to a file and read
//! back unchanged; the same seed gives the same text; the settings show in
//! what is drawn. Running them is `simrobot`'s test `generated.rs` (this
//! crate cannot depend on the simulator).

use mobipick::generate::{
    generate, FaultRates, GenerateError, Generated, GeneratorSettings, Interval, ScenarioFile,
    MAX_ESTIMATE_GAP,
};
use mobipick::{Change, Fault, ObjectClass, Place, Scenario, TableId};
use std::path::PathBuf;

/// A directory of this test's own under the system's temp dir, removed when dropped.
struct TempDir(PathBuf);

impl TempDir {
    fn new(name: &str) -> TempDir {
        let dir =
            std::env::temp_dir().join(format!("mobipick-generate-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("the temp dir can be made");
        TempDir(dir)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        // Best effort: a leftover temp dir is no test failure.
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn made(settings: &GeneratorSettings, seed: u64) -> Generated {
    match generate(settings, seed) {
        Ok(g) => g,
        Err(e) => panic!("seed {seed}: {e}"),
    }
}

/// What the validator does not check but the generator promises: every
/// pose the base may be sent to, and the start, are off every table top
/// with room for the robot; every object stands on its table; the counts
/// are those asked for.
fn promises(s: &GeneratorSettings, sc: &Scenario, seed: u64) {
    let lay = &sc.layout;
    let (n_tables, n_tools) =
        (lay.tables.len(), lay.objects.iter().filter(|o| o.class == ObjectClass::Tool).count());
    assert!((s.tables.min..=s.tables.max).contains(&n_tables), "seed {seed}: {n_tables} tables");
    assert!((s.tools.min..=s.tools.max).contains(&n_tools), "seed {seed}: {n_tools} tools");
    let free = |x: f64, y: f64, what: &str| {
        for t in &lay.tables {
            assert!(
                !t.contains(x, y, 0.4),
                "seed {seed}: {what} ({x}, {y}) is at table {}",
                t.name
            );
        }
    };
    free(lay.start.x, lay.start.y, "the start");
    for (i, t) in lay.tables.iter().enumerate() {
        let tb = TableId(i as u8);
        let mut places = vec![Place::Base(tb), Place::Scan(tb)];
        places.extend(t.sides.iter().map(|&side| Place::Side(tb, side)));
        for p in places {
            let pose = lay.place(p, &sc.perception);
            free(pose.x, pose.y, &format!("{p:?}"));
        }
    }
    for (o, truth) in lay.objects.iter().zip(&sc.objects) {
        let t = lay.table(truth.table);
        assert!(
            t.contains(truth.pose.x, truth.pose.y, 0.0),
            "seed {seed}: {} off {}",
            o.name,
            t.name
        );
        assert_ne!(truth.table, lay.target, "seed {seed}: {} starts on the target", o.name);
    }
}

/// Generate `seeds`, check each, write it to a file, read it back: the
/// scenario, the file's contents and its text come back unchanged.
fn round_trips(s: &GeneratorSettings, name: &str, seeds: std::ops::Range<u64>) -> Vec<Generated> {
    let dir = TempDir::new(name);
    let mut all = Vec::new();
    for seed in seeds {
        let g = made(s, seed);
        promises(s, &g.scenario, seed);
        let path = dir.0.join(format!("gen-{seed}.toml"));
        std::fs::write(&path, &g.text).expect("the file can be written");
        let back = match Scenario::load(&path) {
            Ok(sc) => sc,
            Err(e) => panic!("seed {seed}: the written file is refused: {e}\n{}", g.text),
        };
        assert_eq!(back, g.scenario, "seed {seed}: the scenario read back differs");
        let text = std::fs::read_to_string(&path).expect("the file can be read");
        let file = ScenarioFile::from_toml(&text).expect("the file's shape reads back");
        assert_eq!(file, g.file, "seed {seed}: the file's contents read back differ");
        assert_eq!(file.to_toml().expect("writes"), g.text, "seed {seed}: the text changes");
        all.push(g);
    }
    all
}

#[test]
fn a_thousand_default_scenarios_are_valid_and_read_back_unchanged() {
    let all = round_trips(&GeneratorSettings::default(), "default", 0..1000);
    // The defaults draw every kind of fault and event somewhere in a thousand.
    let faults = |f: fn(&Fault) -> bool| all.iter().any(|g| g.scenario.faults.iter().any(f));
    assert!(faults(|f| matches!(f, Fault::Navigation { .. })));
    assert!(faults(|f| matches!(f, Fault::EStop { .. })));
    let events =
        |f: fn(&Change) -> bool| all.iter().any(|g| g.scenario.events.iter().any(|e| f(&e.change)));
    assert!(events(|c| matches!(c, Change::Move { .. })));
    assert!(events(|c| matches!(c, Change::Appear { .. })));
    assert!(events(|c| matches!(c, Change::Disappear { .. })));
    assert!(events(|c| matches!(c, Change::Block { .. })));
    let boxes = all.iter().filter(|g| g.file.objects.iter().any(|o| o.class == ObjectClass::Box));
    assert!((300..700).contains(&boxes.count()), "a box about half the time");
    let turned = all.iter().flat_map(|g| &g.file.objects).filter(|o| o.angle_sensitivity >= 5.0);
    assert!(turned.count() > 0, "some perception faults");
    let weak = all.iter().flat_map(|g| &g.file.objects).filter(|o| o.grasp < 0.3);
    assert!(weak.count() > 0, "some grasp faults");
}

#[test]
fn the_largest_settings_fill_the_lab_and_stay_valid() {
    let s = GeneratorSettings::crowded();
    let all = round_trips(&s, "max", 0..200);
    for g in &all {
        assert_eq!(g.scenario.layout.tables.len(), 8);
        assert_eq!(g.scenario.layout.objects.len(), 16);
        // Tools past the known names are numbered and carry their size.
        assert!(g.file.objects.iter().any(|o| o.name.ends_with("_2") && o.size.is_some()));
    }
}

#[test]
fn zero_rates_draw_no_faults_and_no_events() {
    let s = GeneratorSettings {
        faults: FaultRates::NONE,
        event_rate: 0.0,
        ..GeneratorSettings::default()
    };
    for g in round_trips(&s, "calm", 0..200) {
        assert!(g.scenario.faults.is_empty() && g.scenario.events.is_empty(), "{}", g.text);
        for o in &g.file.objects {
            assert!(o.angle_sensitivity < 5.0 && o.grasp >= s.grasp.min, "{}: a fault", o.name);
        }
    }
}

#[test]
fn the_estimate_gap_sets_how_far_the_estimates_are_from_the_truth() {
    let exact = GeneratorSettings { estimate_gap: 0.0, ..GeneratorSettings::default() };
    for g in round_trips(&exact, "exact", 0..100) {
        let (e, t) = (&g.scenario.estimates, &g.scenario.truth);
        let pairs = [
            (e.speed, t.speed),
            (e.drive_overhead, t.drive_overhead),
            (e.nav_success, 1.0 - t.nav_failure),
            (e.arm_time, t.arm_time),
            (e.perceive_time, t.perceive_time),
            (e.read_time, t.read_time),
            (e.grasp_time, t.grasp_time),
            (e.place_time, t.place_time),
            (e.store_time, t.store_time),
            (e.place_success, t.place_success),
            (e.loaded_box_grasp, t.loaded_box_grasp),
        ];
        for (k, (est, truth)) in pairs.into_iter().enumerate() {
            assert!((est - truth).abs() < 1e-9, "seed {}: pair {k}: {est} vs {truth}", g.file.seed);
        }
        let faulty = |o: &mobipick::generate::FileObject| o.grasp < exact.grasp.min;
        for o in g.file.objects.iter().filter(|o| !faulty(o)) {
            assert_eq!(o.success, o.grasp, "seed {}: {}", g.file.seed, o.name);
        }
    }
    let wide = GeneratorSettings { estimate_gap: MAX_ESTIMATE_GAP, ..GeneratorSettings::default() };
    let all = round_trips(&wide, "wide", 0..200);
    let ratio = |g: &Generated| g.scenario.estimates.speed / g.scenario.truth.speed;
    let (lo, hi) = all.iter().map(ratio).fold((f64::MAX, 0.0f64), |(l, h), r| (l.min(r), h.max(r)));
    assert!(lo < 0.5 && hi > 2.0, "a gap of {MAX_ESTIMATE_GAP}: speed ratios {lo}..{hi}");
    assert!(lo >= 1.0 / (1.0 + MAX_ESTIMATE_GAP) - 0.01 && hi <= 1.0 + MAX_ESTIMATE_GAP + 0.01);
}

#[test]
fn the_same_seed_gives_the_same_text() {
    let settings = [
        GeneratorSettings::default(),
        GeneratorSettings::crowded(),
        GeneratorSettings { estimate_gap: 1.0, ..GeneratorSettings::default() },
    ];
    for s in &settings {
        for seed in [0, 1, 42, 999, u64::MAX] {
            let (a, b) = (made(s, seed), made(s, seed));
            assert_eq!(a.text, b.text, "seed {seed}");
            assert_eq!(a, b, "seed {seed}");
        }
        assert_ne!(made(s, 1).text, made(s, 2).text);
    }
    // Streams per part: turning faults off leaves the lab as it was.
    let calm = GeneratorSettings { faults: FaultRates::NONE, ..GeneratorSettings::default() };
    for seed in 0..20 {
        let (a, b) = (made(&GeneratorSettings::default(), seed), made(&calm, seed));
        assert_eq!(a.file.tables, b.file.tables, "seed {seed}");
        assert_eq!(a.file.start, b.file.start, "seed {seed}");
    }
}

#[test]
fn settings_that_could_draw_an_invalid_scenario_are_refused() {
    let d = GeneratorSettings::default;
    let cases = [
        (GeneratorSettings { tables: Interval { min: 1, max: 3 }, ..d() }, "tables"),
        (GeneratorSettings { tables: Interval { min: 4, max: 3 }, ..d() }, "tables"),
        (GeneratorSettings { tables: Interval { min: 2, max: 257 }, ..d() }, "tables"),
        (GeneratorSettings { tables: Interval { min: 2, max: 9 }, ..d() }, "lab_size"),
        (GeneratorSettings { tools: Interval { min: 0, max: 3 }, ..d() }, "tools"),
        (GeneratorSettings { tools: Interval { min: 1, max: 15 }, ..d() }, "tools"),
        (GeneratorSettings { tools: Interval { min: 1, max: 256 }, ..d() }, "tools"),
        (GeneratorSettings { reward: Interval { min: -1.0, max: 3.0 }, ..d() }, "reward"),
        (GeneratorSettings { grasp: Interval { min: 0.5, max: 1.5 }, ..d() }, "grasp"),
        (GeneratorSettings { grasp: Interval { min: f64::NAN, max: 0.9 }, ..d() }, "grasp"),
        (GeneratorSettings { table_depth: Interval { min: 0.0, max: 1.0 }, ..d() }, "table_depth"),
        (GeneratorSettings { lab_size: 8.0, ..d() }, "lab_size"),
        (GeneratorSettings { lab_size: f64::INFINITY, ..d() }, "lab_size"),
        (GeneratorSettings { limit: Interval { min: 10.0, max: 100.0 }, ..d() }, "limit"),
        (GeneratorSettings { box_chance: 1.5, ..d() }, "box_chance"),
        (GeneratorSettings { event_rate: -0.1, ..d() }, "event_rate"),
        (
            GeneratorSettings { faults: FaultRates { e_stop: 2.0, ..FaultRates::NONE }, ..d() },
            "faults.e_stop",
        ),
        (GeneratorSettings { estimate_gap: -0.1, ..d() }, "estimate_gap"),
        (GeneratorSettings { estimate_gap: 5.0, ..d() }, "estimate_gap"),
        (
            GeneratorSettings {
                methods: mobipick::Methods::Paper,
                explore: Some(mobipick::Exploration::Planned),
                ..d()
            },
            "explore",
        ),
    ];
    for (s, field) in cases {
        match generate(&s, 0) {
            Err(GenerateError::Settings { field: f, .. }) => assert_eq!(f, field),
            other => panic!("{field}: expected a refusal, got {other:?}"),
        }
    }
    // The whole seed range reads back (the parser takes TOML integers up to u64::MAX).
    let g = made(&d(), u64::MAX);
    assert_eq!(g.file.seed, u64::MAX);
    assert_eq!(g.scenario.seed, u64::MAX);
}

#[test]
fn settings_read_from_json_with_defaults_for_what_is_left_out() {
    let s: GeneratorSettings =
        serde_json::from_str(r#"{"tables": {"min": 3, "max": 3}, "estimate_gap": 0.5}"#)
            .expect("partial settings read");
    assert_eq!(s.tables, Interval { min: 3, max: 3 });
    assert_eq!(s.faults, FaultRates::default());
    assert_eq!(made(&s, 7).scenario.layout.tables.len(), 3);
    assert!(serde_json::from_str::<GeneratorSettings>(r#"{"tabels": 3}"#).is_err());
}

#[test]
fn sized_labs_hold_exactly_the_tools_and_tables_asked_for() {
    for (tools, tables) in [(4, 3), (64, 3), (64, 32), (100, 40), (1, 2), (255, 64)] {
        let s = GeneratorSettings::sized(tools, tables).expect("a size that fits");
        for g in round_trips(&s, "sized", 0..3) {
            let lay = &g.scenario.layout;
            assert_eq!(lay.tables.len(), tables, "{tools} tools on {tables} tables");
            let n_tools = lay.objects.iter().filter(|o| o.class == ObjectClass::Tool).count();
            assert_eq!(n_tools, tools, "{tools} tools on {tables} tables");
            assert_eq!(lay.objects.len(), tools + 1, "and the box");
        }
    }
    for (tools, tables, field) in
        [(256, 8, "tools"), (0, 8, "tools"), (8, 257, "tables"), (8, 1, "tables")]
    {
        match GeneratorSettings::sized(tools, tables) {
            Err(GenerateError::Settings { field: f, .. }) => {
                assert_eq!(f, field, "{tools}/{tables}")
            }
            other => panic!("{tools} tools on {tables} tables: expected a refusal, got {other:?}"),
        }
    }
}
