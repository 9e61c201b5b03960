//! Saved decisions checked against the Mobipick domain they are planned
//! with: the shipped decision validates and plans; each of its fields,
//! changed one at a time (ids out of range, numbers that cannot be meant,
//! fields deleted, duplicated or renamed, enum tags that do not exist) and
//! the text itself damaged (a byte-order mark, cut short, not UTF-8) is
//! rejected with an error naming the file once, the field and its place,
//! and nothing panics. Before these checks an out-of-range table id made
//! every rollout panic in `Layout::table`, and other ids went through.

use mobipick::{Mobipick, ObjId, Scenario, TableId};
use serde_json::Value;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;
use upom::{Decision, PlanError};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The name mutated texts go by in errors.
const FILE: &str = "decision-1.1.json";

fn domain() -> Mobipick {
    Scenario::load(&root().join("scenarios/1.1-box-used.toml")).expect("scenario loads").domain()
}

fn shipped() -> String {
    std::fs::read_to_string(root().join("benches/data/decision-1.1.json")).expect("shipped file")
}

/// Parse and validate `text`, failing the test (not unwinding it) on a panic.
fn check(d: &Mobipick, text: &str) -> Result<Decision<Mobipick>, PlanError> {
    catch_unwind(AssertUnwindSafe(|| Decision::parse_for(d, FILE, text)))
        .unwrap_or_else(|_| panic!("panicked on this text: {text}"))
}

/// The field an error names, with its line and column.
fn place(e: &PlanError) -> Option<(&str, usize, usize)> {
    match e {
        PlanError::Parse { field, line, column, .. } => Some((field, *line, *column)),
        PlanError::Invalid { field, line, column, .. } => Some((field, *line, *column)),
        _ => None,
    }
}

/// Whether one JSON path lies on the way to the other (or is it).
fn related(a: &str, b: &str) -> bool {
    let under = |long: &str, short: &str| {
        short.is_empty()
            || long == short
            || (long.starts_with(short) && matches!(long.as_bytes()[short.len()], b'.' | b'['))
    };
    under(a, b) || under(b, a)
}

/// Why a rejection of a change at `path` is not good enough, if it is not.
fn poor_rejection(e: &PlanError, path: &str) -> Option<String> {
    let msg = e.to_string();
    let Some((field, line, column)) = place(e) else {
        return Some(format!("not a parse or validation error: {msg}"));
    };
    if !e.is_bad_input() {
        return Some(format!("not counted as bad input: {msg}"));
    }
    if msg.matches(FILE).count() != 1 {
        return Some(format!("does not name the file exactly once: {msg}"));
    }
    if line == 0 || column == 0 {
        return Some(format!("has no line and column: {msg}"));
    }
    if !related(field, path) {
        return Some(format!("names `{field}`, not the changed `{path}`: {msg}"));
    }
    None
}

/// Every value in `v` with its JSON path, parents before children.
fn paths(v: &Value, at: String, out: &mut Vec<(String, Value)>) {
    out.push((at.clone(), v.clone()));
    let join = |k: &str| if at.is_empty() { k.to_string() } else { format!("{at}.{k}") };
    match v {
        Value::Object(m) => m.iter().for_each(|(k, x)| paths(x, join(k), out)),
        Value::Array(a) => {
            a.iter().enumerate().for_each(|(i, x)| paths(x, format!("{at}[{i}]"), out))
        }
        _ => {}
    }
}

/// The value at `path` in `v`, to change it.
fn at_mut<'a>(v: &'a mut Value, path: &str) -> &'a mut Value {
    let mut cur = v;
    for part in path.split('.') {
        let (key, rest) = part.split_at(part.find('[').unwrap_or(part.len()));
        if !key.is_empty() {
            cur = cur.get_mut(key).expect("path from `paths`");
        }
        for i in rest.split('[').filter(|s| !s.is_empty()) {
            let i: usize = i.trim_end_matches(']').parse().expect("index");
            cur = cur.get_mut(i).expect("path from `paths`");
        }
    }
    cur
}

/// The parent path and last step of `path` (`a.b[3]` -> `a.b`, `[3]`).
fn split(path: &str) -> (&str, &str) {
    match path.rfind(['.', '[']) {
        Some(i) if path.as_bytes()[i] == b'.' => (&path[..i], &path[i + 1..]),
        Some(i) => (&path[..i], &path[i..]),
        None => ("", path),
    }
}

/// The shipped decision as a JSON value, with every path in it but those
/// inside the states after commands other than the first (the same fields
/// again: the first stands for them all, and the tests stay fast).
fn tree() -> (Value, Vec<(String, Value)>) {
    let v: Value = serde_json::from_str(&shipped()).expect("JSON");
    let mut all = Vec::new();
    paths(&v, String::new(), &mut all);
    let first = all
        .iter()
        .find(|(p, _)| p.ends_with(".command.state_after"))
        .map(|(p, _)| p.clone())
        .expect("a command in the record");
    all.retain(|(p, _)| !p.contains(".state_after.") || p.starts_with(&first));
    (v, all)
}

/// The text of `v` with the value at `path` written as `literal`.
fn with_literal(v: &Value, path: &str, literal: &str) -> String {
    let mut v = v.clone();
    *at_mut(&mut v, path) = Value::String("@@HERE@@".into());
    serde_json::to_string(&v).expect("JSON").replace("\"@@HERE@@\"", literal)
}

/// Check every case; report the first failures together.
fn expect_rejected(d: &Mobipick, cases: Vec<(String, String, String)>) {
    let n = cases.len();
    let mut failures = Vec::new();
    for (what, path, text) in cases {
        match check(d, &text) {
            Ok(_) => failures.push(format!("{what}: accepted")),
            Err(e) => {
                if let Some(why) = poor_rejection(&e, &path) {
                    failures.push(format!("{what}: {why}"));
                }
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {n} changes not rejected as they should be:\n{}",
        failures.len(),
        failures.iter().take(20).cloned().collect::<Vec<_>>().join("\n")
    );
}

#[test]
fn the_shipped_decision_validates_and_plans() {
    let d = domain();
    let path = root().join("benches/data/decision-1.1.json");
    let dec = Decision::load_for(&d, &path).expect("the shipped decision is valid");
    let sc = Scenario::load(&root().join("scenarios/1.1-box-used.toml")).expect("scenario");
    let answer = upom::plan(&d, &sc.utility(), &dec, &upom::Settings::default().with_rollouts(100))
        .expect("plans");
    assert_eq!(answer.rollouts, 100);
    // The learning belief keeps every source table worth a visit: the one
    // with nothing seen may still hold a tool the scan missed.
    assert_eq!(answer.candidates.len(), 3, "three source tables to choose from");
    assert!(answer.panics.is_empty(), "no domain code panicked: {:?}", answer.panics);
    // Re-written through a JSON value (keys reordered), it is still valid.
    let (v, _) = tree();
    check(&d, &serde_json::to_string(&v).expect("JSON")).expect("the same decision");
}

#[test]
fn every_integer_out_of_its_range_is_rejected_naming_its_field() {
    let d = domain();
    let (v, all) = tree();
    let mut cases = Vec::new();
    for (path, _) in all.iter().filter(|(_, x)| x.is_u64() || x.is_i64()) {
        // 200 is a valid u8 but no table, object, robot or method of the
        // domain (a state's own joints may take it: 361 is past them).
        let state_joint = path.ends_with(".pan") || path.ends_with(".lift");
        // Counts of looks are packed 2-bit fields, so most words are valid;
        // 8 counts a look from the left, which 1.1's tables do not declare.
        let looked = path.contains(".looked[");
        let bads: &[&str] = if looked {
            &["8", "-1", "18446744073709551616", "1e300", "1.5"]
        } else if state_joint {
            &["361", "-361", "65536", "1e300", "1.5"]
        } else {
            &["200", "361", "-1", "256", "65536", "1e300", "1.5"]
        };
        for bad in bads {
            cases.push((format!("{path} = {bad}"), path.clone(), with_literal(&v, path, bad)));
        }
    }
    assert!(cases.len() > 500, "the file has its ids: {} cases", cases.len());
    expect_rejected(&d, cases);
}

#[test]
fn numbers_that_cannot_be_meant_are_rejected_naming_their_field() {
    let d = domain();
    let (v, all) = tree();
    let mut cases = Vec::new();
    for (path, _) in all.iter().filter(|(_, x)| x.is_number()) {
        let mut bad =
            vec!["NaN", "Infinity", "-Infinity", "1e999", "1e300", "-1e300", "null", "\"1\""];
        // Costs and times may not be negative (a coordinate may).
        let last = split(path).1;
        if ["cost", "time_after", "time"].contains(&last) {
            bad.extend(["-1", "-0.001"]);
        }
        for b in bad {
            cases.push((format!("{path} = {b}"), path.clone(), with_literal(&v, path, b)));
        }
    }
    expect_rejected(&d, cases);
}

/// Whether the array at `path` is a set of ids (a state's table sets, or
/// the objects collected from one table).
fn is_set(path: &str) -> bool {
    let (parent, last) = split(path);
    [".not_visited", ".left", ".scanned"].iter().any(|s| path.ends_with(s))
        || (last.starts_with('[') && parent.ends_with(".collected"))
}

#[test]
fn fields_deleted_duplicated_or_renamed_are_rejected() {
    let d = domain();
    let (v, all) = tree();
    let mut cases = Vec::new();
    for (path, x) in all.iter().filter(|(p, _)| !p.is_empty()) {
        let (parent, last) = split(path);
        let in_object = !last.starts_with('[');
        if in_object {
            let mut cut = v.clone();
            at_mut(&mut cut, parent).as_object_mut().expect("an object").remove(last);
            let text = serde_json::to_string(&cut).expect("JSON");
            cases.push((format!("{path} deleted"), parent.to_string(), text));
            let member = format!("\"{last}\":{}", serde_json::to_string(x).expect("JSON"));
            let marked = with_literal(&v, path, "@@DUP@@");
            let dup =
                marked.replacen(&format!("\"{last}\":@@DUP@@"), &format!("{member},{member}"), 1);
            cases.push((format!("{path} twice"), parent.to_string(), dup));
            let mut renamed = v.clone();
            let obj = at_mut(&mut renamed, parent).as_object_mut().expect("an object");
            let value = obj.remove(last).expect("there");
            obj.insert("Bogus".into(), value);
            let text = serde_json::to_string(&renamed).expect("JSON");
            cases.push((format!("{path} renamed"), parent.to_string(), text));
        } else if !parent.ends_with("record.entries") && !is_set(parent) {
            // Fixed-length arrays and variant arguments lose an element (a
            // set of ids less one is another set, as valid).
            let mut cut = v.clone();
            let i: usize = last[1..last.len() - 1].parse().expect("index");
            at_mut(&mut cut, parent).as_array_mut().expect("an array").remove(i);
            let text = serde_json::to_string(&cut).expect("JSON");
            cases.push((format!("{path} deleted"), parent.to_string(), text));
        }
        if x.is_string() {
            let text = with_literal(&v, path, "\"Bogus\"");
            cases.push((format!("{path} = \"Bogus\""), path.clone(), text));
        }
    }
    expect_rejected(&d, cases);
}

#[test]
fn a_record_missing_an_entry_is_rejected() {
    let d = domain();
    let (v, _) = tree();
    let n = v["record"]["entries"].as_array().expect("entries").len();
    let mut cases = Vec::new();
    // Without its last entry (the task the decision is for) the record is
    // the same decision; without any other, it is no record of these bodies.
    for i in 0..n - 1 {
        let mut cut = v.clone();
        cut["record"]["entries"].as_array_mut().expect("entries").remove(i);
        let text = serde_json::to_string(&cut).expect("JSON");
        cases.push((format!("entry {i} deleted"), "record.entries".to_string(), text));
    }
    expect_rejected(&d, cases);
}

#[test]
fn damaged_text_is_rejected_with_its_line_and_column() {
    let d = domain();
    let text = shipped();
    // A UTF-8 byte-order mark is accepted: editors write one.
    let with_bom = format!("\u{feff}{text}");
    let a = check(&d, &with_bom).expect("a byte-order mark is skipped");
    let b = check(&d, &text).expect("valid");
    assert_eq!(format!("{a:?}"), format!("{b:?}"));
    // Cut short anywhere.
    for cut in (0..text.len()).step_by(97).chain([text.len() - 1]) {
        let e = check(&d, &text[..cut]).map(|_| ()).expect_err("cut short");
        let PlanError::Parse { line, column, message, .. } = &e else {
            panic!("cut at {cut}: not a parse error: {e}")
        };
        assert!(*line >= 1 && (*column >= 1 || cut == 0), "cut at {cut}: {e}");
        assert!(!message.is_empty() && !message.contains(" at line "), "{e}");
        assert_eq!(e.to_string().matches(FILE).count(), 1, "{e}");
    }
    let e = check(&d, "").map(|_| ()).expect_err("empty");
    assert!(e.to_string().contains("empty"), "{e}");
    let e = check(&d, &format!("{text} trailing")).map(|_| ()).expect_err("trailing text");
    assert!(matches!(e, PlanError::Parse { .. }), "{e}");
    // Files: not UTF-8, UTF-16, missing.
    let dir = std::env::temp_dir().join(format!("mobipick-decision-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let latin1 = dir.join("latin1.json");
    std::fs::write(&latin1, [b"{\"record\":\n \xe9".as_slice()].concat()).expect("write");
    match Decision::<Mobipick>::load_for(&d, &latin1) {
        Err(PlanError::Parse { line: 2, column: 2, message, .. }) => {
            assert!(message.contains("UTF-8"), "{message}")
        }
        other => panic!("not UTF-8: {:?}", other.map(|_| ())),
    }
    let utf16 = dir.join("utf16.json");
    std::fs::write(&utf16, [0xff, 0xfe, b'{', 0]).expect("write");
    let e = Decision::<Mobipick>::load_for(&d, &utf16).map(|_| ()).expect_err("UTF-16");
    assert!(e.to_string().contains("UTF-16") && e.is_bad_input(), "{e}");
    let missing = dir.join("missing.json");
    let e = Decision::<Mobipick>::load_for(&d, &missing).map(|_| ()).expect_err("missing");
    assert!(e.is_bad_input() && e.to_string().matches("missing.json").count() == 1, "{e}");
    std::fs::remove_dir_all(&dir).expect("clean up");
}

#[test]
fn an_invalid_state_injected_directly_is_rejected_before_planning() {
    let d = domain();
    let good = Decision::<Mobipick>::parse_for(&d, FILE, &shipped()).expect("valid");
    type Edit = fn(&mut Decision<Mobipick>);
    let edits: [(&str, Edit); 8] = [
        ("state.target", |x| x.state.target = TableId(9)),
        ("state.holding", |x| x.state.holding = Some(ObjId(200))),
        ("state.objects[1].on", |x| x.state.objects[1].on = Some(TableId(7))),
        ("state.objects[1].inside", |x| {
            x.state.objects[1].inside = Some(ObjId(2));
            x.state.objects[1].on = None;
        }),
        ("state.objects[1].pose.x", |x| {
            x.state.objects[1].pose.as_mut().expect("seen").x = f64::NAN
        }),
        ("state.base.y", |x| x.state.base.y = 1e300),
        ("time", |x| x.time = opmodel::Seconds(f64::INFINITY)),
        ("state.objects[4]", |x| x.state.objects[4].class = mobipick::ObjectClass::Tool),
    ];
    for (field, edit) in edits {
        let mut dec = good.clone();
        edit(&mut dec);
        let r = catch_unwind(AssertUnwindSafe(|| dec.validate(&d))).expect("no panic");
        match r {
            Err(PlanError::Invalid { file: None, field: f, message, .. }) => {
                assert!(related(&f, field), "{field}: names `{f}`: {message}")
            }
            other => panic!("{field}: expected an invalid decision, got {other:?}"),
        }
    }
}
