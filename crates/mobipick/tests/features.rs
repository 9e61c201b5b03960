//! Mobipick's learning features: the schema's lengths for labs of any
//! size, the same vectors for the same state, other vectors for another.

use mobipick::generate::{generate, GeneratorSettings};
use mobipick::{Mobipick, ObjId, Params, Pose, State, TableId, Task};
use opmodel::features::{encode, Encoded};
use opmodel::{instances, Domain, FeatureSchema, Instance};

fn lab(tools: usize, tables: usize, seed: u64) -> Mobipick {
    let s = GeneratorSettings::sized(tools, tables).expect("a size the generator takes");
    generate(&s, seed).expect("a generated lab").scenario.domain()
}

fn schema(d: &Mobipick) -> FeatureSchema {
    d.features().expect("Mobipick declares features").schema()
}

/// The tasks a collection decides on, each with its candidates in `s`.
fn decisions(d: &Mobipick, s: &State) -> Vec<(Task, Vec<Instance<Mobipick>>)> {
    let r = d.robot;
    let mut tasks = vec![Task::CollectAllObjs(r), Task::CollectObjsFromTable(r), Task::Explore(r)];
    for tb in s.table_ids() {
        tasks.push(Task::CollectObj(r, tb));
        tasks.push(Task::AtTable(r, tb));
    }
    for o in s.object_ids() {
        tasks.push(Task::Perceive(r, o));
    }
    tasks.into_iter().map(|t| (t, instances(d, &t, s))).collect()
}

fn encoded(d: &Mobipick, s: &State, task: &Task, cands: &[Instance<Mobipick>]) -> Encoded {
    let f = d.features().expect("features");
    let root = Task::CollectAllObjs(d.robot);
    encode(f, &schema(d), &root, task, cands, s).expect("the encoding keeps the schema")
}

#[test]
fn every_lab_size_gives_the_schemas_lengths() {
    let mut lengths = None;
    for (tools, tables) in [(2, 3), (6, 5), (16, 8), (64, 32), (100, 40)] {
        let d = lab(tools, tables, 7);
        let s = d.initial_state();
        assert_eq!((s.n_objects(), s.n_tables()), (tools + 1, tables), "the lab's size");
        let sc = schema(&d);
        let mut candidates = 0;
        for (task, cands) in decisions(&d, &s) {
            let e = encoded(&d, &s, &task, &cands);
            assert_eq!(e.context.len(), sc.context.len());
            assert!(e.candidates.iter().all(|c| c.len() == sc.candidate.len()));
            candidates += cands.len();
        }
        assert!(candidates > tables, "{tools} tools on {tables} tables: some candidates");
        // The same columns whatever the size.
        let now = (sc.context.len(), sc.candidate.len());
        assert_eq!(*lengths.get_or_insert(now), now, "{tools} tools on {tables} tables");
    }
}

#[test]
fn the_schema_names_every_column_once() {
    let sc = schema(&lab(4, 4, 1));
    for names in [&sc.context, &sc.candidate] {
        let mut sorted = names.clone();
        sorted.sort();
        sorted.dedup();
        assert_eq!(sorted.len(), names.len(), "duplicate names in {names:?}");
    }
    assert_eq!((sc.domain.as_str(), sc.version), ("mobipick", mobipick::FEATURE_VERSION));
    assert!(
        sc.candidate.iter().any(|n| n == "method_collect_objs_from_table"),
        "{:?}",
        sc.candidate
    );
}

#[test]
fn the_same_state_gives_the_same_vectors_and_another_state_others() {
    let d = lab(6, 5, 3);
    let s = d.initial_state();
    let task = Task::CollectObjsFromTable(d.robot);
    let cands = instances(&d, &task, &s);
    assert!(cands.len() >= 2, "a choice of tables: {cands:?}");
    let a = encoded(&d, &s, &task, &cands);
    assert_eq!(a, encoded(&d, &s, &task, &cands), "deterministic");
    assert_eq!(a, encoded(&lab(6, 5, 3), &s, &task, &cands), "the same lab drawn again");

    // A visited table, a held tool, the robot elsewhere: each shows.
    let tables: Vec<(usize, TableId)> = cands
        .iter()
        .enumerate()
        .filter_map(|(k, c)| match c.params {
            Params::Table(tb) => Some((k, tb)),
            _ => None,
        })
        .collect();
    assert!(tables.len() >= 2, "collect_objs_from_table instances name tables: {cands:?}");
    let (k, first) = tables[0];
    let mut visited = d.initial_state();
    visited.visit(first);
    assert_ne!(a.context, encoded(&d, &visited, &task, &cands).context, "a visit");
    let mut holding = d.initial_state();
    holding.holding = Some(ObjId(0));
    assert_ne!(a.context, encoded(&d, &holding, &task, &cands).context, "holding");
    let mut moved = d.initial_state();
    moved.base = Pose::new(s.base.x + 2.0, s.base.y - 1.0, 0.0);
    let m = encoded(&d, &moved, &task, &cands);
    assert_ne!(a.candidates[k], m.candidates[k], "a table's distance");
    // Two candidates naming two tables differ.
    assert_ne!(a.candidates[k], a.candidates[tables[1].0]);
}
