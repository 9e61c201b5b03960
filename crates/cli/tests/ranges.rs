//! The one table of accepted ranges in `RELIABILITY.md`, walked: it must be
//! the table the code checks against, and every field and flag in it must
//! accept a value just inside its range and refuse one just outside (and,
//! for reals, NaN and both infinities), naming the field.

use mobipick::ranges::{Bound, FieldRange, Kind, FIELD_RANGES};
use mobipick::{Scenario, ScenarioError};
use rae_cli::flags::{ranges_markdown, FLAG_RANGES};
use std::path::{Path, PathBuf};
use std::process::Command;
use toml::{Table, Value};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

const BEGIN: &str = "<!-- ranges:begin -->";
const END: &str = "<!-- ranges:end -->";

#[test]
fn reliability_md_holds_the_table_the_code_checks() {
    let doc = std::fs::read_to_string(root().join("RELIABILITY.md")).expect("RELIABILITY.md");
    let (_, rest) = doc.split_once(BEGIN).expect("RELIABILITY.md has the begin marker");
    let (table, _) = rest.split_once(END).expect("RELIABILITY.md has the end marker");
    assert_eq!(
        table.trim(),
        ranges_markdown().trim(),
        "RELIABILITY.md's table differs from the code's: paste `ranges_markdown()` between the markers"
    );
}

/// The base for the walk: trial 1.1 with every optional section written,
/// a navigation fault, an e-stop and two world events.
fn base() -> Table {
    let text = std::fs::read_to_string(root().join("scenarios/1.1-box-used.toml")).expect("1.1");
    let mut t: Table = text.parse().expect("1.1 is TOML");
    let faults = r#"
        [[faults]]
        kind = "navigation"
        table = "table_2"
        count = 2
        [[faults]]
        kind = "e_stop"
        at = 100.0
        duration = 20.0
        [[events]]
        kind = "move"
        object = "relay"
        table = "table_1"
        x = 0.0
        y = 0.0
        at = 50.0
        [[events]]
        kind = "block"
        table = "table_3"
        duration = 30.0
        at = 10.0
    "#;
    let extra: Table = faults.parse().expect("faults");
    t.extend(extra);
    t.insert("planner".into(), {
        let mut p = t["planner"].as_table().expect("planner").clone();
        p.insert("workers".into(), Value::Integer(1));
        p.insert("deadline_s".into(), Value::Float(10.0));
        Value::Table(p)
    });
    t.insert("perception".into(), Value::Table(perception_defaults()));
    let table_0 = &mut t["tables"].as_array_mut().expect("tables")[0];
    table_0.as_table_mut().expect("a table").insert("height".into(), Value::Float(0.72));
    t
}

fn perception_defaults() -> Table {
    let text = toml::to_string(&mobipick::Perception::default()).expect("perception serialises");
    text.parse().expect("perception TOML")
}

/// A mutable reference to `path`'s value in `t` (`[]` is the first element
/// holding the rest of the path), created where missing.
fn slot<'a>(t: &'a mut Table, path: &str) -> &'a mut Value {
    let (head, rest) = match path.split_once('.') {
        Some((h, r)) => (h, Some(r)),
        None => (path, None),
    };
    if let Some(name) = head.strip_suffix("[]") {
        // A missing array (an object's `size`) is written in full first.
        let arr = t
            .entry(name.to_string())
            .or_insert_with(|| Value::Array(vec![Value::Float(0.1); 3]))
            .as_array_mut()
            .expect("an array");
        match rest {
            None => &mut arr[0],
            Some(rest) => {
                let key = rest.split(['.', '[']).next().expect("a key");
                let i = arr
                    .iter()
                    .position(|v| v.as_table().is_some_and(|t| t.contains_key(key)))
                    .unwrap_or(0);
                slot(arr[i].as_table_mut().expect("a table"), rest)
            }
        }
    } else {
        match rest {
            None => t.entry(head.to_string()).or_insert(Value::Float(0.0)),
            Some(rest) => {
                let inner = t.entry(head.to_string()).or_insert_with(|| Value::Table(Table::new()));
                slot(inner.as_table_mut().expect("a table"), rest)
            }
        }
    }
}

/// The concrete field the checker must name for a pattern in `t`.
fn concrete(t: &Table, pattern: &str) -> String {
    let mut out = String::new();
    let mut cur = Value::Table(t.clone());
    let parts: Vec<&str> = pattern.split('.').collect();
    for (k, part) in parts.iter().enumerate() {
        if k > 0 {
            out.push('.');
        }
        let name = part.strip_suffix("[]").unwrap_or(part);
        out.push_str(name);
        cur = cur.get(name).cloned().unwrap_or(Value::Float(0.0));
        if part.ends_with("[]") {
            let index = match parts.get(k + 1) {
                Some(next) => {
                    let key = next.trim_end_matches("[]");
                    cur.as_array()
                        .and_then(|a| {
                            a.iter().position(|v| v.as_table().is_some_and(|t| t.contains_key(key)))
                        })
                        .unwrap_or(0)
                }
                None => 0,
            };
            out.push_str(&format!("[{index}]"));
            cur = cur.as_array().and_then(|a| a.get(index).cloned()).unwrap_or(Value::Float(0.0));
        }
    }
    out
}

fn value(kind: Kind, x: f64) -> Value {
    match kind {
        Kind::Integer => Value::Integer(x as i64),
        Kind::Real => Value::Float(x),
    }
}

fn step(r: &FieldRange, b: f64) -> f64 {
    match r.kind {
        Kind::Integer => 1.0,
        Kind::Real => 1e-6 * b.abs().max(1.0),
    }
}

/// A value just inside the range at each end.
fn inside(r: &FieldRange) -> [f64; 2] {
    let lo = match r.min {
        Bound::Closed(v) => v,
        Bound::Open(v) => v + step(r, v),
    };
    let hi = match r.max {
        Bound::Closed(v) => v,
        Bound::Open(v) => v - step(r, v),
    };
    [lo, hi]
}

/// A value just outside the range at each end.
fn outside(r: &FieldRange) -> [f64; 2] {
    let lo = match r.min {
        Bound::Closed(v) => v - step(r, v),
        Bound::Open(v) => v,
    };
    let hi = match r.max {
        Bound::Closed(v) => v + step(r, v),
        Bound::Open(v) => v,
    };
    [lo, hi]
}

/// Set the field; for a value in range, with the edits that keep the rules
/// between fields satisfied, so that only the range decides.
fn mutate(base: &Table, field: &str, kind: Kind, x: f64, in_range: bool) -> Table {
    let mut t = base.clone();
    *slot(&mut t, field) = value(kind, x);
    if !in_range {
        return t;
    }
    let real = |t: &mut Table, f: &str, v: f64| *slot(t, f) = Value::Float(v);
    match field {
        "utility.c1" => real(&mut t, "utility.c2", 1.0 - x),
        "utility.c2" => real(&mut t, "utility.c1", 1.0 - x),
        "perception.near" => real(&mut t, "perception.far", 100.0),
        "perception.far" => real(&mut t, "perception.near", (x / 2.0).min(0.05)),
        "perception.scan_joints_deg[]" => {
            *slot(&mut t, "perception.scan_view[]") = Value::Integer(x as i64);
        }
        // A table grown to its largest or moved must not overlap another:
        // move it where no other stands.
        // Its objects must still fit its top: as small as the top.
        "tables[].depth" | "tables[].width" | "tables[].yaw_deg" => {
            real(&mut t, "tables[].x", 500.0);
            real(&mut t, "objects[].x", 0.0);
            real(&mut t, "objects[].y", 0.0);
            let side = if field == "tables[].yaw_deg" { 0.05 } else { x.min(0.05) };
            let objects = t.get_mut("objects").and_then(Value::as_array_mut).expect("objects");
            for o in objects.iter_mut().filter_map(Value::as_table_mut) {
                let size = [side, side, 0.1].map(Value::Float);
                o.insert("size".into(), Value::Array(size.to_vec()));
            }
        }
        // An object at the edge of the range needs a table that large.
        "objects[].x" | "objects[].y" | "objects[].size[]" => {
            real(&mut t, "tables[].depth", 20.0);
            real(&mut t, "tables[].width", 20.0);
            real(&mut t, "tables[].x", 500.0);
        }
        _ => {}
    }
    t
}

fn parse(t: &Table) -> Result<Scenario, ScenarioError> {
    Scenario::parse("walk.toml", &toml::to_string(t).expect("serialises"))
}

#[test]
fn the_base_of_the_walk_is_valid() {
    if let Err(e) = parse(&base()) {
        panic!("the walk's base scenario: {e}");
    }
}

#[test]
fn every_scenario_field_is_walked_at_both_ends() {
    let base = base();
    let mut wrong = Vec::new();
    for r in FIELD_RANGES {
        let field = concrete(&base, r.field);
        for x in inside(r) {
            if let Err(e) = parse(&mutate(&base, r.field, r.kind, x, true)) {
                wrong.push(format!("{} = {x} is inside {} but refused: {e}", field, r.interval()));
            }
        }
        let mut bad: Vec<f64> = outside(r).to_vec();
        if r.kind == Kind::Real {
            bad.extend([f64::NAN, f64::INFINITY, f64::NEG_INFINITY]);
        }
        for x in bad {
            match parse(&mutate(&base, r.field, r.kind, x, false)) {
                Ok(_) => {
                    wrong.push(format!("{field} = {x} is outside {} but accepted", r.interval()))
                }
                Err(ScenarioError::Invalid { field: f, line, .. }) => {
                    if f != field {
                        wrong.push(format!("{field} = {x}: the error names `{f}`"));
                    }
                    if line == 0 {
                        wrong.push(format!("{field} = {x}: the error has no line"));
                    }
                }
                Err(e) => wrong.push(format!("{field} = {x}: not a validation error: {e}")),
            }
        }
    }
    assert!(wrong.is_empty(), "{} case(s) wrong:\n{}", wrong.len(), wrong.join("\n"));
}

fn rae(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_rae"))
        .args(args)
        .current_dir(root())
        .output()
        .expect("rae runs");
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stderr).into_owned())
}

#[test]
fn every_flag_is_walked_at_both_ends() {
    let empty = std::env::temp_dir().join(format!("rae-ranges-empty-{}", std::process::id()));
    std::fs::create_dir_all(&empty).expect("temp dir");
    let empty_s = empty.display().to_string();
    let mut wrong = Vec::new();
    for r in FLAG_RANGES {
        // The sweep's own flags are checked before its folder is read: an
        // empty folder then shows that the flag itself passed.
        let args = |v: &str| -> Vec<String> {
            match r.field {
                "--seeds" | "--jobs" => vec!["sweep".into(), "--dir".into(), empty_s.clone()],
                // Checked before the modes are: an unknown mode shows it passed.
                "--scenarios" => vec!["eval".into(), "--modes=none".into()],
                // Checked before the scenario is read: a missing file shows it passed.
                "--speed" => vec![
                    "run".into(),
                    "no-such-scenario.toml".into(),
                    "--foxglove=127.0.0.1:0".into(),
                ],
                _ => vec!["check".into(), "scenarios/1.1-box-used.toml".into()],
            }
            .into_iter()
            .chain([format!("{}={v}", r.field)])
            .collect()
        };
        let show = |x: f64| match r.kind {
            Kind::Integer => format!("{}", x as i64),
            Kind::Real => format!("{x}"),
        };
        for x in inside(r) {
            let a = args(&show(x));
            let (code, err) = rae(&a.iter().map(String::as_str).collect::<Vec<_>>());
            if err.contains(r.field) {
                wrong.push(format!("{} {}: inside, but refused: {err}", r.field, show(x)));
            }
            if r.field == "--scenarios" {
                if code != 2 || !err.contains("unknown mode") {
                    wrong.push(format!(
                        "--scenarios {}: wanted the unknown-mode error, got {code}: {err}",
                        show(x)
                    ));
                }
            } else if r.field == "--speed" {
                if code != 2 || !err.contains("no-such-scenario") {
                    wrong.push(format!(
                        "--speed {}: wanted the missing-file error, got {code}: {err}",
                        show(x)
                    ));
                }
            } else if r.field.starts_with("--s") || r.field == "--jobs" {
                if code != 2 || !err.contains("no scenario files") {
                    wrong.push(format!(
                        "{} {}: wanted the empty-folder error, got {code}: {err}",
                        r.field,
                        show(x)
                    ));
                }
            } else if code != 0 {
                wrong.push(format!("{} {}: inside, exit {code}: {err}", r.field, show(x)));
            }
        }
        let mut bad: Vec<String> = outside(r).iter().map(|&x| show(x)).collect();
        if r.kind == Kind::Real {
            bad.extend(["NaN".into(), "inf".into(), "-inf".into()]);
        }
        for v in bad {
            let a = args(&v);
            let (code, err) = rae(&a.iter().map(String::as_str).collect::<Vec<_>>());
            // Values the flag's type cannot hold are clap's usage errors (exit 2 too).
            if code != 2 || !err.contains(r.field) {
                wrong.push(format!(
                    "{} {v}: outside, wanted exit 2 naming the flag, got {code}: {err}",
                    r.field
                ));
            }
        }
    }
    let _ = std::fs::remove_dir_all(&empty);
    assert!(wrong.is_empty(), "{} case(s) wrong:\n{}", wrong.len(), wrong.join("\n"));
}

#[test]
fn names_are_capped() {
    let base = base();
    let long = "n".repeat(mobipick::NAME_CAP + 1);
    let fine = "n".repeat(mobipick::NAME_CAP);
    for field in ["trial", "name", "tables[].name", "objects[].name"] {
        let mut t = base.clone();
        *slot(&mut t, field) = Value::String(long.clone());
        match parse(&t) {
            Err(ScenarioError::Invalid { field: f, message, .. }) => {
                assert_eq!(f, concrete(&base, field), "{message}");
                assert!(message.contains("at most 256"), "{message}");
            }
            other => {
                panic!("{field} of {} bytes: wanted Invalid, got {:?}", long.len(), other.err())
            }
        }
        if field == "trial" || field == "name" {
            let mut t = base.clone();
            *slot(&mut t, field) = Value::String(fine.clone());
            assert!(parse(&t).is_ok(), "{field} of {} bytes is fine", fine.len());
        }
    }
}
