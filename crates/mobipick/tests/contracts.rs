//! Mobipick keeps the contracts the engine relies on (`opmodel::testkit`):
//! its bodies replay the same given the same answers, and its `task_class`
//! groups only tasks the same methods refine. Random choices and sampled
//! outcomes from every shipped scenario's start, with the learning methods
//! (planned exploration and the tour) and the paper's.

use mobipick::{Exploration, Methods, Robot, Scenario, Task};

fn shipped() -> Vec<Scenario> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios");
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .expect("the scenarios folder")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    files.iter().map(|p| Scenario::load(p).expect("a shipped scenario loads")).collect()
}

#[test]
fn every_method_list_keeps_the_replay_and_task_class_contracts() {
    for sc in shipped() {
        let mut variants = vec![("learning, tour", sc.clone())];
        let mut planned = sc.clone();
        planned.explore = Exploration::Planned;
        variants.push(("learning, planned", planned));
        let mut paper = sc.clone();
        paper.methods = Methods::Paper;
        variants.push(("paper", paper));
        for (what, v) in variants {
            let d = v.domain();
            let roots = [(Task::CollectAllObjs(Robot(1)), d.initial_state())];
            let c = opmodel::testkit::check_domain(&d, &v.utility(), &roots, 30, 5)
                .unwrap_or_else(|e| panic!("trial {} ({what}): {e}", v.trial));
            assert!(c.entries > 300 && c.tasks >= 5, "trial {} ({what}): {c:?}", v.trial);
        }
    }
}
