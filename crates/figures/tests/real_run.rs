//! Every figure rendered once from real runs of the paper's trials 1.1 and
//! 1.2 on the simulated robot (100 rollouts per planner call, rollouts
//! recorded). The files go to `$FIGURES_SAMPLES` if set, else to a
//! directory under the target's temporary directory.

use figures::check::{check_png, check_svg};
use figures::frustum::CIRCLES_PER_PANEL;
use figures::heatmap::{CIRCLES_PER_MARKER, LEGEND_RECTS};
use figures::{
    FrustumFigure, Heatmap, HeatmapOptions, HeatmapRow, RefinementGraph, TreeFigure, TreeOptions,
};
use mobipick::Scenario;
use simrobot::{RunOptions, TrialRun};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

fn scenario(file: &str) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios").join(file);
    Scenario::load(&path).expect("scenario loads")
}

struct Trials {
    used: (Scenario, TrialRun),
    unavailable: (Scenario, TrialRun),
}

fn trials() -> &'static Trials {
    static T: OnceLock<Trials> = OnceLock::new();
    T.get_or_init(|| {
        let opts =
            RunOptions { record_rollouts: true, rollouts: Some(100), ..RunOptions::default() };
        let run = |file: &str| {
            let sc = scenario(file);
            let r = simrobot::run(&sc, &opts).expect("trial runs");
            (sc, r)
        };
        Trials { used: run("1.1-box-used.toml"), unavailable: run("1.2-box-unavailable.toml") }
    })
}

fn out_dir() -> PathBuf {
    let dir = std::env::var_os("FIGURES_SAMPLES")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_TARGET_TMPDIR")).join("figures-samples"));
    std::fs::create_dir_all(&dir).expect("sample directory");
    dir
}

fn read_back(paths: &[PathBuf; 2]) -> (String, Vec<u8>) {
    (std::fs::read_to_string(&paths[0]).unwrap(), std::fs::read(&paths[1]).unwrap())
}

#[test]
fn heatmap_of_trials_1_1_and_1_2() {
    let t = trials();
    let rows = [
        HeatmapRow::from_report(
            format!("Trial {} ({})", t.used.0.trial, t.used.0.name),
            &t.used.1.report,
        ),
        HeatmapRow::from_report(
            format!("Trial {} ({})", t.unavailable.0.trial, t.unavailable.0.name),
            &t.unavailable.1.report,
        ),
    ];
    for row in &rows {
        assert!(!row.calls.is_empty(), "{}: the planner was called", row.label);
        assert!(row.calls.iter().all(|c| c.len() == 100), "100 rollouts a call recorded");
    }
    let map = Heatmap::new(&rows, HeatmapOptions::default()).unwrap();
    // Clusters partition each call's rollouts.
    for (row, summary) in rows.iter().zip(map.rows()) {
        for (call, s) in row.calls.iter().zip(&summary.calls) {
            assert_eq!(s.clusters.iter().map(|c| c.count as usize).sum::<usize>(), call.len());
        }
    }
    let paths = map.write_both(&out_dir().join("heatmap")).unwrap();
    let (svg, png) = read_back(&paths);
    let s = check_svg(&svg).unwrap();
    assert_eq!(s.count("rect"), 1 + map.segments() + LEGEND_RECTS, "background, segments, legend");
    assert_eq!(s.count("circle"), CIRCLES_PER_MARKER * (map.markers() + 1), "markers and legend");
    let info = check_png(&png).unwrap();
    assert_eq!((info.width, info.height), map.dimensions());
    assert_eq!((s.width, s.height), (Some(f64::from(info.width)), Some(f64::from(info.height))));
    println!(
        "heatmap: {} calls, {} clusters; {}",
        map.markers(),
        map.segments(),
        paths[1].display()
    );
}

#[test]
fn refinement_tree_of_trial_1_1() {
    let t = trials();
    let domain = t.used.0.domain();
    let root = &t.used.1.report.roots[0];
    let tree = opmodel::refinement_tree(&root.record);
    let size = tree.size();
    let fig = TreeFigure::new(
        &domain,
        &tree,
        TreeOptions {
            title: Some("Refinement tree of trial 1.1".into()),
            ..TreeOptions::default()
        },
    )
    .unwrap();
    assert_eq!(fig.graph().len(), size);
    let dot = fig.dot();
    let dot_nodes =
        dot.lines().filter(|l| l.trim_start().starts_with('n') && l.contains("[label=")).count();
    assert_eq!(dot_nodes, size);
    assert!(
        dot.contains("attempt 2")
            == fig.graph().nodes.iter().any(|n| n.note.as_deref() == Some("attempt 2"))
    );
    let dir = out_dir();
    std::fs::write(dir.join("tree.dot"), &dot).unwrap();
    let paths = fig.write_both(&dir.join("tree")).unwrap();
    let (svg, png) = read_back(&paths);
    let s = check_svg(&svg).unwrap();
    assert_eq!(s.count("rect"), 1 + size, "background and one box per node");
    let info = check_png(&png).unwrap();
    assert_eq!((info.width, info.height), fig.dimensions());
    // The same numbers for a subtree, by the generic entry point.
    let graph = RefinementGraph::new(&domain, &tree);
    assert_eq!(graph.dot(), figures::tree_dot(&domain, &tree));
    println!("tree: {size} nodes, {} x {} px; {}", info.width, info.height, paths[1].display());
}

#[test]
fn frustum_figure_of_trial_1_1() {
    let sc = scenario("1.1-box-used.toml");
    let fig = FrustumFigure::paper(&sc, "mustard").unwrap();
    let [seen, missed] = fig.scenes() else { panic!("two panels") };
    assert!(seen.visible() && seen.vertices_inside() == 8);
    assert!(!missed.visible() && missed.vertices_inside() < 8);
    // The figure agrees with the planner's own check.
    let viewer = mobipick::Viewer::new(&sc.perception);
    let truth = &sc.objects[sc.layout.objects.iter().position(|o| o.name == "mustard").unwrap()];
    let size = sc.layout.objects.iter().find(|o| o.name == "mustard").unwrap().size;
    let h = sc.layout.table(truth.table).height;
    for s in fig.scenes() {
        assert_eq!(viewer.box_visible(s.base, s.pan, s.lift, truth.pose, size, h), s.visible());
    }
    let paths = fig.write_both(&out_dir().join("frustum")).unwrap();
    let (svg, png) = read_back(&paths);
    let s = check_svg(&svg).unwrap();
    assert_eq!(s.count("circle"), 2 * CIRCLES_PER_PANEL);
    let info = check_png(&png).unwrap();
    assert_eq!((info.width, info.height), fig.dimensions());
    println!(
        "frustum: views ({}, {}) and ({}, {}) [{} of 8 inside]; {}",
        seen.pan,
        seen.lift,
        missed.pan,
        missed.lift,
        missed.vertices_inside(),
        paths[1].display()
    );
}
