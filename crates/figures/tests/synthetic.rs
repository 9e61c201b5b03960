//! The figures from hand-made inputs: exact element counts in SVG, PNG
//! headers, files written, and typed errors for bad input.

use figures::check::{check_png, check_svg};
use figures::heatmap::{CIRCLES_PER_MARKER, LEGEND_RECTS};
use figures::{
    FigureError, Format, FrustumFigure, FrustumScene, Heatmap, HeatmapOptions, HeatmapRow,
    TreeFigure, TreeOptions,
};
use opmodel::{CommandRecord, Domain, Entry, Method, MethodId, MethodInstance, Record, Rng};
use opmodel::{Sampled, Seconds};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use upom::{RolloutEnd, RolloutRecord};

fn tmp(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("figures-synthetic");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn rec(worker: u32, signature: u64, utility: f64) -> RolloutRecord {
    RolloutRecord { worker, choice: 0, signature, utility, end: RolloutEnd::Success }
}

fn rows() -> Vec<HeatmapRow> {
    vec![
        HeatmapRow::new(
            "trial A",
            vec![
                // 3 clusters: (0,1) x3 failing, (0,2) x2, (1,2) x1
                vec![rec(0, 1, 0.0), rec(0, 1, 0.0), rec(0, 2, 5.0), rec(0, 1, 0.0)]
                    .into_iter()
                    .chain([rec(0, 2, 7.0), rec(1, 2, 9.0)])
                    .collect(),
                // 1 cluster
                vec![rec(0, 5, 20.0); 6],
                // no rollouts recorded: no segment, still a marker
                vec![],
            ],
        ),
        HeatmapRow::new("trial B", vec![(0..6).map(|i| rec(0, i, i as f64)).collect()]),
        HeatmapRow::new("trial C (no planner calls)", vec![]),
    ]
}

#[test]
fn heatmap_counts_bars_and_markers() {
    let rows = rows();
    for legend in [false, true] {
        let opts = HeatmapOptions { legend, title: None, ..HeatmapOptions::default() };
        let map = Heatmap::new(&rows, opts).unwrap();
        assert_eq!(map.segments(), 3 + 1 + 6);
        assert_eq!(map.markers(), 4);
        let s = check_svg(&map.svg().unwrap()).unwrap();
        let (legend_rects, legend_circles) =
            if legend { (LEGEND_RECTS, CIRCLES_PER_MARKER) } else { (0, 0) };
        assert_eq!(s.count("rect"), 1 + map.segments() + legend_rects);
        assert_eq!(s.count("circle"), CIRCLES_PER_MARKER * map.markers() + legend_circles);
        let (w, h) = map.dimensions();
        assert_eq!((s.width, s.height), (Some(f64::from(w)), Some(f64::from(h))));
        let png = check_png(&map.png().unwrap()).unwrap();
        assert_eq!((png.width, png.height, png.color_type), (w, h, 2));
        assert_eq!(h, 3 * map.options().row_height + if legend { 60 } else { 0 });
    }
}

#[test]
fn heatmap_stacks_best_first_and_colours_by_threshold() {
    let map = Heatmap::new(&rows(), HeatmapOptions::default()).unwrap();
    let call = &map.rows()[0].calls[0];
    assert_eq!(call.rollouts, 6);
    let utilities: Vec<f64> = call.clusters.iter().map(|c| c.mean_utility).collect();
    assert_eq!(utilities, vec![9.0, 6.0, 0.0]);
    assert_eq!(call.clusters.iter().map(|c| c.count).collect::<Vec<_>>(), vec![1, 2, 3]);
    let red = map.colour(&call.clusters[2]);
    let green = map.colour(&call.clusters[0]);
    assert!(red.0 > red.1 && green.1 > green.0);
    // Utility 1.0 is not above the default threshold: red.
    let b = &map.rows()[1].calls[0].clusters;
    let one = b.iter().find(|c| c.mean_utility == 1.0).unwrap();
    let c = map.colour(one);
    assert!(c.0 > c.1, "{c:?}");
    // A higher threshold turns 5-utility clusters red.
    let strict =
        Heatmap::new(&rows(), HeatmapOptions { threshold: 10.0, ..Default::default() }).unwrap();
    let c = strict.colour(&strict.rows()[0].calls[0].clusters[0]);
    assert!(c.0 > c.1, "{c:?}");
}

#[test]
fn files_by_extension_and_io_errors() {
    let map = Heatmap::new(&rows(), HeatmapOptions::default()).unwrap();
    let svg = tmp("heatmap.svg");
    let png = tmp("heatmap.PNG");
    assert_eq!(map.write(&svg).unwrap(), Format::Svg);
    assert_eq!(map.write(&png).unwrap(), Format::Png);
    check_svg(&std::fs::read_to_string(&svg).unwrap()).unwrap();
    check_png(&std::fs::read(&png).unwrap()).unwrap();
    assert!(matches!(map.write(&tmp("heatmap.jpg")), Err(FigureError::Format(_))));
    let missing = tmp("no/such/dir/heatmap.svg");
    match map.write(&missing) {
        Err(FigureError::Io { path, .. }) => assert_eq!(path, missing),
        other => panic!("{other:?}"),
    }
    let [a, b] = map.write_both(&tmp("both")).unwrap();
    assert!(a.ends_with("both.svg") && b.ends_with("both.png"));
}

// A toy domain for the refinement tree.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
enum Task {
    Root,
    Fetch(u8),
}
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
enum Cmd {
    Grab(u8),
    Say(String),
}

struct Toy {
    methods: Vec<Method<Toy>>,
}

impl Domain for Toy {
    type State = ();
    type Task = Task;
    type Command = Cmd;
    type Params = u8;
    type Observation = ();
    fn methods(&self) -> &[Method<Toy>] {
        &self.methods
    }
    fn model(&self, _c: &Cmd, _s: &mut (), _rng: &mut Rng) -> Sampled {
        Sampled::success(1.0)
    }
    fn observe(&self, _s: &mut (), _o: &()) {}
}

fn toy() -> Toy {
    Toy {
        methods: vec![
            Method::new("do_root", |t| *t == Task::Root, |_, _, _| Ok(())),
            Method::new("fetch_with", |t| matches!(t, Task::Fetch(_)), |_, _, _| Ok(())),
        ],
    }
}

fn cmd(c: Cmd, ok: bool, t: f64) -> Entry<Toy> {
    Entry::Command(CommandRecord {
        command: c,
        ok,
        cost: Seconds(1.0),
        reward: 0.0,
        time_after: Seconds(t),
        ended_at: None,
        state_after: Arc::new(()),
    })
}

fn inst(method: u16, params: u8) -> Entry<Toy> {
    Entry::Choose(MethodInstance { method: MethodId(method), params })
}

/// Root -> do_root -> [Fetch(1): fetch_with(3) fails, fetch_with(4) works; Say; Fetch(2) running]
fn record() -> Record<Toy> {
    let mut r = Record::new(Task::Root, ());
    r.entries = vec![
        Entry::Task(Task::Root),
        inst(0, 0),
        Entry::Task(Task::Fetch(1)),
        inst(1, 3),
        cmd(Cmd::Grab(1), false, 1.0),
        Entry::AttemptEnd { ok: false },
        inst(1, 4),
        cmd(Cmd::Grab(1), true, 2.0),
        Entry::AttemptEnd { ok: true },
        cmd(Cmd::Say("a \"quoted\" <word> & more".into()), true, 3.0),
        Entry::Task(Task::Fetch(2)),
        inst(1, 5),
        cmd(Cmd::Grab(2), true, 4.0),
    ];
    r
}

#[test]
fn tree_of_a_toy_record() {
    let domain = toy();
    let tree = opmodel::refinement_tree(&record());
    let size = tree.size();
    assert_eq!(size, 1 + 1 + (1 + 2 + 1 + 1) + 1 + (1 + 1 + 1));
    let fig = TreeFigure::new(&domain, &tree, TreeOptions::default()).unwrap();
    assert_eq!(fig.graph().len(), size);
    let dot = fig.dot();
    let nodes = dot.lines().filter(|l| l.trim_start().starts_with('n') && l.contains("[label="));
    assert_eq!(nodes.count(), size);
    assert_eq!(dot.matches(" -> ").count(), size - 1);
    assert!(dot.contains(r"fetch_with(4)\nattempt 2"), "{dot}");
    assert!(dot.contains("fetch_with(3)\", shape=ellipse, style=\"filled\""));
    // Debug quoting, then DOT quoting.
    assert!(dot.contains(r#"Say(\"a \\\"quoted\\\" <word> & more\")"#), "{dot}");
    assert!(dot.contains("fontcolor=red"), "the failed attempt and command are red");
    assert!(dot.contains("dashed"), "the running task is dashed");
    let svg = fig.svg().unwrap();
    let s = check_svg(&svg).unwrap();
    assert_eq!(s.count("rect"), 1 + size, "background and one box per node");
    assert!(svg.contains("&lt;word&gt; &amp; more"), "text is escaped");
    assert!(svg.contains(">attempt 2<") || svg.contains("attempt 2\n"), "retry marked");
    let png = check_png(&fig.png().unwrap()).unwrap();
    assert_eq!((png.width, png.height), fig.dimensions());
    // Laid out top-down: every child below its parent, parents centred.
    let g = fig.graph();
    let b = &fig.layout().boxes;
    for (i, n) in g.nodes.iter().enumerate() {
        if let (Some(&f), Some(&l)) = (n.children.first(), n.children.last()) {
            assert!((b[i].x - (b[f].x + b[l].x) / 2.0).abs() < 1e-9);
            assert!(b[f].y > b[i].y + b[i].h);
        }
    }
    // A record with nothing in it is still a one-node tree.
    let empty = opmodel::refinement_tree(&Record::<Toy>::new(Task::Root, ()));
    let fig = TreeFigure::new(&domain, &empty, TreeOptions::default()).unwrap();
    assert_eq!(check_svg(&fig.svg().unwrap()).unwrap().count("rect"), 2);
    assert_eq!(figures::tree_dot(&domain, &empty).matches("[label=").count(), 1);
}

#[test]
fn huge_bitmaps_are_refused() {
    // A tree with 3000 leaves is too wide for a bitmap; SVG still works.
    let domain = toy();
    let mut r = Record::new(Task::Root, ());
    r.entries.push(Entry::Task(Task::Root));
    r.entries.push(inst(0, 0));
    for i in 0..3000 {
        r.entries.push(cmd(Cmd::Grab((i % 250) as u8), true, f64::from(i)));
    }
    r.entries.push(Entry::AttemptEnd { ok: true });
    let tree = opmodel::refinement_tree(&r);
    let fig = TreeFigure::new(&domain, &tree, TreeOptions::default()).unwrap();
    assert!(matches!(fig.png(), Err(FigureError::TooLarge { .. })));
    let s = check_svg(&fig.svg().unwrap()).unwrap();
    assert_eq!(s.count("rect"), 1 + tree.size());
}

#[test]
fn frustum_errors_and_single_panel() {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/1.2-box-unavailable.toml");
    let sc = mobipick::Scenario::load(&path).unwrap();
    assert!(matches!(FrustumScene::new(&sc, "banana", 0, -85), Err(FigureError::Scenario(_))));
    assert!(matches!(FrustumFigure::new(vec![], None), Err(FigureError::Invalid(_))));
    let [seen, missed] = figures::contrasting_views(&sc, "power_drill").unwrap();
    assert!(
        sc.perception.pan_set.contains(&missed.0) && sc.perception.lift_set.contains(&missed.1)
    );
    let a = FrustumScene::new(&sc, "power_drill", seen.0, seen.1).unwrap();
    let b = FrustumScene::new(&sc, "power_drill", missed.0, missed.1).unwrap();
    assert!(a.visible() && !b.visible());
    assert_eq!(a.frustum.contains_box(&a.obb), a.visible());
    assert_eq!(b.frustum.vertices_inside(&b.obb), b.vertices_inside());
    // The cross-section at the table top is a convex polygon around what is seen there.
    assert!(a.section(a.table_height).len() >= 3);
    let mut nan = a.clone();
    nan.base.x = f64::NAN;
    assert!(matches!(FrustumFigure::new(vec![nan], None), Err(FigureError::Invalid(_))));
    let fig = FrustumFigure::new(vec![a], Some("one panel".into())).unwrap();
    let s = check_svg(&fig.svg().unwrap()).unwrap();
    assert_eq!(s.count("circle"), figures::frustum::CIRCLES_PER_PANEL);
    assert_eq!(check_png(&fig.png().unwrap()).unwrap().width, fig.dimensions().0);
}
