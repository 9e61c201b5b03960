//! What the fields of a decision file and of a log line mean: which hold
//! ids (and of what), which come from a set, what a number means. Written
//! from Mobipick's types (`mobipick::{Task, Command, Params, State}`) and
//! the log schema (`crates/runlog/SCHEMA.md`).

use crate::json_doc::{Meta, Seg};
use crate::site::{IdKind, Meaning, SetKind};

/// The type of one argument of a Mobipick task, command or parameter.
#[derive(Clone, Copy)]
enum Arg {
    Robot,
    Table,
    Object,
    /// `Place`: `"Start"`, `{"Base": table}`, `{"Scan": table}`.
    Place,
    /// `Surface`: `{"Table": table}`, `{"Box": object}`.
    Surface,
    Pan,
    Lift,
    /// `ArmPose`: a string tag.
    Arm,
    /// Seconds of a wait (an integer).
    Seconds,
}

use Arg::*;

/// The arguments of a variant of `Task`, `Command` or `Params`.
fn args(variant: &str) -> Option<&'static [Arg]> {
    Some(match variant {
        "CollectAllObjs"
        | "Explore"
        | "CollectObjsFromTable"
        | "EStopEngaged"
        | "EStopReleased" => &[Robot],
        "CollectObj" => &[Robot, Table],
        "Perceive" => &[Robot, Object],
        "Drive" => &[Robot, Place],
        "GetObject" | "PutObject" | "DeliverBox" | "Place" => &[Robot, Object, Table],
        "MoveObject" => &[Robot, Object, Table, Table],
        "InsertObject" | "StoreObject" => &[Robot, Table, Object, Object],
        "Move" => &[Robot, Place, Place],
        "ReadCurrentPose" | "PerceiveTable" => &[Robot, Object, Pan, Lift],
        "Grasp" => &[Robot, Object, Surface],
        "MoveArmToPose" => &[Robot, Arm],
        "SetArmJoints" => &[Robot, Pan, Lift],
        "Wait" => &[Robot, Seconds],
        // Params.
        "Table" => &[Table],
        "Obj" | "Box" => &[Object],
        "View" => &[Pan, Lift],
        _ => return None,
    })
}

/// A value of Mobipick's `Task`, `Command` or `Params` at `rest` below it.
fn variant_value(rest: &[Seg], is_key: bool) -> Meta {
    let Some((Seg::Key(variant), rest)) = rest.split_first() else {
        // A unit variant as a string ("None").
        return Meta::tag();
    };
    if is_key && rest.is_empty() {
        return Meta::tag();
    }
    let Some(types) = args(variant) else { return Meta::PLAIN };
    // PerceiveTable's second argument is a table, not an object.
    let fix = |k: usize, a: Arg| if variant == "PerceiveTable" && k == 1 { Table } else { a };
    match rest.split_first() {
        None if types.len() == 1 => arg(types[0], &[], is_key),
        Some((Seg::Index(k), deeper)) => {
            types.get(*k).map_or(Meta::PLAIN, |&a| arg(fix(*k, a), deeper, is_key))
        }
        _ => Meta::PLAIN,
    }
}

fn arg(a: Arg, rest: &[Seg], is_key: bool) -> Meta {
    match (a, rest) {
        (Robot, []) => Meta::id(IdKind::Robot),
        (Table, []) => Meta::id(IdKind::Table),
        (Object, []) => Meta::id(IdKind::Object),
        (Pan, []) => Meta { set: Some(SetKind::Pan), meaning: Meaning::Coordinate, ..Meta::PLAIN },
        (Lift, []) => {
            Meta { set: Some(SetKind::Lift), meaning: Meaning::Coordinate, ..Meta::PLAIN }
        }
        (Seconds, []) => Meta::number(Meaning::Integer),
        (Place | Surface | Arm, []) => Meta::tag(),
        (Place | Surface, [Seg::Key(_)]) if is_key => Meta::tag(),
        (Place, [Seg::Key(_)]) => Meta::id(IdKind::Table),
        (Surface, [Seg::Key(k)]) if k == "Table" => Meta::id(IdKind::Table),
        (Surface, [Seg::Key(_)]) => Meta::id(IdKind::Object),
        _ => Meta::PLAIN,
    }
}

/// A field of Mobipick's `State` at `rest` below it.
fn state(rest: &[Seg], is_key: bool) -> Meta {
    let key = |i: usize| match rest.get(i) {
        Some(Seg::Key(k)) => k.as_str(),
        _ => "",
    };
    match (key(0), rest.len()) {
        ("base", 2) => Meta::number(Meaning::Coordinate),
        ("at", 1) => Meta::tag(),
        ("at", 2) if is_key => Meta::tag(),
        ("at", 2) => Meta::id(IdKind::Table),
        ("objects", 3) => match key(2) {
            "class" => Meta::tag(),
            "on" | "origin" => Meta::id(IdKind::Table),
            "inside" => Meta::id(IdKind::Object),
            _ => Meta::PLAIN,
        },
        ("objects", 4) if key(2) == "pose" => Meta::number(Meaning::Coordinate),
        ("target", 1) => Meta::id(IdKind::Table),
        ("holding", 1) => Meta::id(IdKind::Object),
        ("pan" | "lift", 1) => Meta::number(Meaning::Coordinate),
        ("arm", 1) => Meta::tag(),
        ("n_objects" | "n_tables", 1) => Meta::number(Meaning::Integer),
        // Sets: lists of ids (tables; objects per table for `collected`).
        ("not_visited" | "left" | "scanned", 2) => Meta::id(IdKind::Table),
        ("collected", 3) => Meta::id(IdKind::Object),
        _ => Meta::PLAIN,
    }
}

/// A field of a saved `upom::Decision<Mobipick>`.
pub fn decision(segs: &[Seg], is_key: bool) -> Meta {
    let key = |i: usize| match segs.get(i) {
        Some(Seg::Key(k)) => k.as_str(),
        _ => "",
    };
    match (key(0), key(1)) {
        ("time", _) => Meta::number(Meaning::Magnitude),
        ("state", _) => state(&segs[1..], is_key),
        ("record", "start") => state(&segs[2..], is_key),
        ("record", "root") => variant_value(&segs[2..], is_key),
        ("record", "entries") => entry(&segs[3.min(segs.len())..], is_key),
        _ => Meta::PLAIN,
    }
}

/// Which one-member objects of a decision are enums with lowercase tags:
/// a record's entries (`{"task": ...}`, `{"choose": ...}`).
pub fn decision_lowercase_tags(segs: &[Seg]) -> bool {
    matches!(segs, [Seg::Key(r), Seg::Key(e), Seg::Index(_)] if r == "record" && e == "entries")
}

/// A field of one record entry, at `rest` below the entry.
fn entry(rest: &[Seg], is_key: bool) -> Meta {
    let key = |i: usize| match rest.get(i) {
        Some(Seg::Key(k)) => k.as_str(),
        _ => "",
    };
    if is_key && rest.len() == 1 {
        return Meta::tag();
    }
    match (key(0), key(1)) {
        ("task", _) => variant_value(&rest[1..], is_key),
        ("choose", "method") => Meta::id(IdKind::Method),
        ("choose", "params") => variant_value(&rest[2..], is_key),
        ("command", "command") => variant_value(&rest[2..], is_key),
        ("command", "state_after") => state(&rest[2..], is_key),
        ("command", "cost" | "time_after" | "ended_at") => Meta::number(Meaning::Magnitude),
        _ => Meta::PLAIN,
    }
}

/// A field of a log line (of type `kind`), payloads decoded as Mobipick's.
pub fn log_line(kind: &str, segs: &[Seg], is_key: bool) -> Meta {
    let key = |i: usize| match segs.get(i) {
        Some(Seg::Key(k)) => k.as_str(),
        _ => "",
    };
    let payload = |m: Meta| Meta { payload: true, ..m };
    let top = key(0);
    match (kind, top) {
        (_, "task") => payload(variant_value(&segs[1..], is_key)),
        (_, "command") => payload(variant_value(&segs[1..], is_key)),
        (_, "state") => payload(state(&segs[1..], is_key)),
        // The caller's own record of its settings: any JSON (`SCHEMA.md`).
        ("run", "header") if key(1) == "settings" => Meta { payload: true, ..Meta::PLAIN },
        (_, "t" | "dispatched" | "finished_at") => Meta::number(Meaning::Magnitude),
        (_, "wall") => Meta::number(Meaning::Magnitude),
        (_, "type" | "by" | "end") => Meta::tag(),
        (_, "failure" | "problem") if key(1) == "kind" => Meta::tag(),
        (_, "problem") if key(1) == "root" => Meta::id(IdKind::Root),
        (_, "problem") if key(1) == "id" => Meta::id(IdKind::Command),
        (_, "root") => Meta::id(IdKind::Root),
        ("decision" | "rollout", "decision") => Meta::id(IdKind::Decision),
        ("command_dispatched" | "command_ended" | "observation", "id") => Meta::id(IdKind::Command),
        ("decision", "chosen") | ("rollout", "choice") => Meta::id(IdKind::Candidate),
        ("rollout", "index") => Meta::id(IdKind::Rollout),
        (_, "candidates") if key(2) == "q" => Meta::number(Meaning::Value),
        (_, "utility" | "reward") => Meta::number(Meaning::Value),
        _ => Meta::number(Meaning::Integer),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn segs(spec: &[&str]) -> Vec<Seg> {
        spec.iter()
            .map(|s| match s.parse::<usize>() {
                Ok(i) => Seg::Index(i),
                Err(_) => Seg::Key(s.to_string()),
            })
            .collect()
    }

    #[test]
    fn decision_fields() {
        let d = |spec: &[&str]| decision(&segs(spec), false);
        assert_eq!(d(&["record", "entries", "4", "task", "Drive", "0"]).id, Some(IdKind::Robot));
        assert_eq!(
            d(&["record", "entries", "4", "task", "Drive", "1", "Scan"]).id,
            Some(IdKind::Table)
        );
        assert_eq!(
            d(&["record", "entries", "9", "command", "command", "PerceiveTable", "1"]).id,
            Some(IdKind::Table)
        );
        assert_eq!(
            d(&["record", "entries", "9", "command", "command", "PerceiveTable", "2"]).set,
            Some(SetKind::Pan)
        );
        assert_eq!(d(&["record", "entries", "1", "choose", "method"]).id, Some(IdKind::Method));
        assert_eq!(d(&["state", "objects", "3", "on"]).id, Some(IdKind::Table));
        assert_eq!(d(&["state", "objects", "3", "pose", "x"]).meaning, Meaning::Coordinate);
        assert_eq!(d(&["record", "root", "CollectAllObjs"]).id, Some(IdKind::Robot));
        assert_eq!(d(&["time"]).meaning, Meaning::Magnitude);
        assert_eq!(
            decision(&segs(&["record", "entries", "4", "task"]), true).set,
            Some(SetKind::Tag)
        );
    }

    #[test]
    fn log_fields() {
        let l = |kind: &str, spec: &[&str]| log_line(kind, &segs(spec), false);
        assert_eq!(l("rollout", &["choice"]).id, Some(IdKind::Candidate));
        assert_eq!(l("decision", &["candidates", "1", "q"]).meaning, Meaning::Value);
        assert_eq!(l("command_ended", &["dispatched"]).meaning, Meaning::Magnitude);
        let p = l("observation", &["state", "objects", "0", "on"]);
        assert!(p.payload && p.id == Some(IdKind::Table));
        assert!(l("run", &["header", "settings", "planner", "rollouts"]).payload);
        assert_eq!(l("run_ended", &["rollouts"]).meaning, Meaning::Integer);
    }
}
