//! What the tests share: the scenarios shipped in scenarios/ and every kind
//! of command for a layout.
#![allow(dead_code)] // each test binary uses a part

use mobipick::{ArmPose, Command, Mobipick, ObjId, ObjectClass, Place, Scenario, Surface, TableId};
use std::path::PathBuf;

/// The repository's root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Every scenario file of scenarios/, loaded (name, scenario).
pub fn scenarios() -> Vec<(String, Scenario)> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(root().join("scenarios"))
        .expect("scenarios/ is part of the repository")
        .map(|e| e.expect("a readable directory entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 6, "the six trials of the paper are in scenarios/: {files:?}");
    files
        .into_iter()
        .map(|p| {
            let sc = Scenario::load(&p).unwrap_or_else(|e| panic!("{e}"));
            (p.file_name().unwrap_or_default().to_string_lossy().into_owned(), sc)
        })
        .collect()
}

/// Trial 1.1.
pub fn trial_1_1() -> Scenario {
    Scenario::load(&root().join("scenarios/1.1-box-used.toml")).unwrap_or_else(|e| panic!("{e}"))
}

/// Every place of a layout.
pub fn places(d: &Mobipick) -> Vec<Place> {
    let mut all = vec![Place::Start];
    for i in 0..d.layout.tables.len() as u8 {
        all.extend([Place::Base(TableId(i)), Place::Scan(TableId(i))]);
    }
    all
}

/// Commands of every variant over the layout, each passing the domain's checks.
pub fn every_command(d: &Mobipick) -> Vec<Command> {
    let r = d.robot;
    let tables: Vec<TableId> = (0..d.layout.tables.len() as u8).map(TableId).collect();
    let objects: Vec<ObjId> = (0..d.layout.objects.len() as u8).map(ObjId).collect();
    let boxes: Vec<ObjId> =
        objects.iter().copied().filter(|&o| d.class(o) == ObjectClass::Box).collect();
    let tools: Vec<ObjId> =
        objects.iter().copied().filter(|&o| d.class(o) == ObjectClass::Tool).collect();
    let p = &d.perception;
    let mut out = Vec::new();
    for from in [Place::Start, Place::Base(TableId(0)), Place::Scan(TableId(0))] {
        for to in places(d) {
            out.push(Command::Move(r, from, to));
        }
    }
    for &o in &objects {
        for &pan in &p.pan_set {
            out.push(Command::ReadCurrentPose(r, o, pan, p.lift_set[0]));
        }
        for &tb in &tables {
            out.push(Command::Grasp(r, o, Surface::Table(tb)));
            out.push(Command::Place(r, o, tb));
        }
        for &b in &boxes {
            out.push(Command::Grasp(r, o, Surface::Box(b)));
        }
    }
    for &tb in &tables {
        out.push(Command::PerceiveTable(r, tb, p.scan_view.0, p.scan_view.1));
        out.push(Command::PerceiveTable(r, tb, p.default_view.0, p.default_view.1));
        for &o in &tools {
            for &b in &boxes {
                out.push(Command::StoreObject(r, tb, o, b));
            }
        }
    }
    for pose in [ArmPose::Transport, ArmPose::Scan, ArmPose::Place, ArmPose::Observe] {
        out.push(Command::MoveArmToPose(r, pose));
    }
    for &lift in &p.lift_set {
        out.push(Command::SetArmJoints(r, p.pan_set[0], lift));
    }
    out.push(Command::Wait(r, 10));
    out.push(Command::Wait(r, 0));
    for c in &out {
        opmodel::Domain::check_command(d, c).unwrap_or_else(|e| panic!("{c:?}: {e}"));
    }
    out
}
