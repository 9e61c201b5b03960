//! What the behaviour tests share: the shipped scenario files and the
//! generated layouts (a shipped lab passed through a rigid motion).

#![allow(dead_code)] // each test file uses its own part

use mobipick::{Exploration, Pose, Scenario};
use simrobot::TrialRun;

/// The text of a shipped scenario file.
pub fn shipped(file: &str) -> String {
    let path = format!("{}/../../scenarios/{file}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(path).expect("the shipped scenario reads")
}

/// `scenarios/changing/FILE`, the changing-lab file the README's sweeps
/// run, with its trial id, name and seed set to `like`'s: what is left to
/// compare is the lab.
pub fn changing_file_as(file: &str, like: &Scenario) -> Scenario {
    let path = format!("{}/../../scenarios/changing/{file}", env!("CARGO_MANIFEST_DIR"));
    let mut sc = Scenario::load(std::path::Path::new(&path)).unwrap_or_else(|e| panic!("{e}"));
    sc.trial.clone_from(&like.trial);
    sc.name.clone_from(&like.name);
    sc.seed = like.seed;
    sc
}

/// The same lab with every pose (tables, objects, start) passed through `f`,
/// a rigid motion: what stood on a table still does.
pub fn moved(mut sc: Scenario, f: impl Fn(Pose) -> Pose) -> Scenario {
    for t in &mut sc.layout.tables {
        t.center = f(t.center);
    }
    for o in &mut sc.objects {
        o.pose = f(o.pose);
    }
    sc.layout.start = f(sc.layout.start);
    sc
}

/// The lab mirrored across the y axis.
pub fn mirrored(sc: Scenario) -> Scenario {
    moved(sc, |p| Pose::new(-p.x, p.y, std::f64::consts::PI - p.theta))
}

/// The lab turned by 90 degrees about the origin.
pub fn turned(sc: Scenario) -> Scenario {
    moved(sc, |p| Pose::new(-p.y, p.x, p.theta + std::f64::consts::FRAC_PI_2))
}

/// The mean of `f` over `runs`.
pub fn mean(runs: &[TrialRun], f: impl Fn(&TrialRun) -> f64) -> f64 {
    runs.iter().map(f).sum::<f64>() / runs.len() as f64
}

/// An empty table about 57 m from the lab's centre: some 180 s of driving
/// each way at the robot's speed, against a utility horizon of 500 s.
const FAR_TABLE: &str =
    "[[tables]]\nname = \"far_table\"\nx = 40.0\ny = -40.0\ndepth = 0.8\nwidth = 1.2\n\n";

/// `file` with the far table, exploring as `explore` says.
pub fn with_far_table(file: &str, explore: Exploration) -> Scenario {
    let text = shipped(file);
    let at = text.find("[[tables]]\nname = \"target_table\"").expect("a target table");
    let text = format!("{}{FAR_TABLE}{}", &text[..at], &text[at..]);
    let mut sc = Scenario::parse("far.toml", &text).expect("a valid variant");
    sc.explore = explore;
    sc
}
