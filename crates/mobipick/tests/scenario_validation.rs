//! Scenario validation: every kind of bad input gets its own error naming
//! the field and its line, and no input makes `Scenario::parse` panic.

use mobipick::{Fault, ObjectClass, Scenario, ScenarioError, TableId, MAX_OBJECTS, MAX_TABLES};
use std::path::Path;

/// The file name errors must carry.
const FILE: &str = "minimal.toml";

/// A small valid scenario: two tables (one the target), a tool and a box.
const VALID: &str = r#"# a minimal scenario
trial = "t.1"
name = "minimal"
seed = 7
limit = 600.0
start = { x = 0.0, y = 0.0 }

[utility]
c1 = 0.2
c2 = 0.8
k = 0.002
eta = 500.0

[planner]
rollouts = 50
depth = 100

[estimates]
speed = 0.5

[perception]
hfov_deg = 62.8
vfov_deg = 49.7
near = 0.05
far = 3.5
d_max = 1.6
pan_set = [-15, 0, 15]
lift_set = [-85]

[[tables]]
name = "source"
x = 2.0
y = 0.0
depth = 0.8
width = 1.2

[[tables]]
name = "goal"
x = -2.0
y = 0.0
yaw_deg = 180.0
depth = 0.8
width = 1.2
target = true

[[objects]]
name = "multimeter"
class = "tool"
reward = 10.0
success = 0.9
grasp = 0.92
visibility = 0.95
table = "source"
x = 0.1
y = 0.1

[[objects]]
name = "klt_box"
class = "box"
success = 0.95
grasp = 0.95
table = "source"
x = -0.1
y = -0.3

[[faults]]
kind = "navigation"
table = "source"
count = 1

[[faults]]
kind = "e_stop"
at = 10.0
duration = 5.0
"#;

/// The 1-based line of the only line of `text` that contains `needle`.
fn line_of(text: &str, needle: &str) -> usize {
    let hits: Vec<usize> =
        text.lines().enumerate().filter(|(_, l)| l.contains(needle)).map(|(i, _)| i + 1).collect();
    assert_eq!(hits.len(), 1, "`{needle}` must occur on exactly one line, found on {hits:?}");
    hits[0]
}

/// `text` with the only line containing `old` replaced by `new` (which may be several lines).
fn replace_line(text: &str, old: &str, new: &str) -> String {
    let n = line_of(text, old);
    let mut out = String::new();
    for (i, l) in text.lines().enumerate() {
        if i + 1 == n {
            out.push_str(new);
        } else {
            out.push_str(l);
        }
        out.push('\n');
    }
    out
}

/// The `k`-th (0-based) occurrence of the line `old` replaced by `new`.
fn replace_nth(text: &str, old: &str, k: usize, new: &str) -> String {
    let mut seen = 0;
    let mut out = String::new();
    for l in text.lines() {
        if l == old {
            if seen == k {
                out.push_str(new);
            } else {
                out.push_str(l);
            }
            seen += 1;
        } else {
            out.push_str(l);
        }
        out.push('\n');
    }
    assert!(seen > k, "line `{old}` occurs only {seen} times");
    out
}

/// The 1-based line number of the `k`-th occurrence of exactly `line`.
fn nth_line(text: &str, line: &str, k: usize) -> usize {
    text.lines().enumerate().filter(|(_, l)| *l == line).nth(k).map(|(i, _)| i + 1).unwrap()
}

/// `text` without the `k`-th occurrence of exactly the line `line`.
fn remove_nth(text: &str, line: &str, k: usize) -> String {
    let n = nth_line(text, line, k);
    text.lines().enumerate().filter(|(i, _)| i + 1 != n).map(|(_, l)| format!("{l}\n")).collect()
}

/// `text` without the only line containing `needle`.
fn remove_line(text: &str, needle: &str) -> String {
    let n = line_of(text, needle);
    text.lines().enumerate().filter(|(i, _)| i + 1 != n).map(|(_, l)| format!("{l}\n")).collect()
}

/// `text` with the table-of-tables section starting at the `k`-th `[[objects]]`
/// (or whatever header) removed up to the next blank line.
fn remove_block(text: &str, header: &str, k: usize) -> String {
    let start = nth_line(text, header, k);
    let mut out = String::new();
    let mut skipping = false;
    for (i, l) in text.lines().enumerate() {
        if i + 1 == start {
            skipping = true;
        }
        if skipping && l.trim().is_empty() {
            skipping = false;
            continue;
        }
        if !skipping {
            out.push_str(l);
            out.push('\n');
        }
    }
    out
}

fn table_block(name: &str, x: f64) -> String {
    format!("[[tables]]\nname = \"{name}\"\nx = {x}\ny = 5.0\ndepth = 0.8\nwidth = 1.2\n\n")
}

fn object_block(name: &str, table: &str) -> String {
    format!(
        "[[objects]]\nname = \"{name}\"\nclass = \"tool\"\nreward = 1.0\nsuccess = 0.9\n\
         size = [0.05, 0.05, 0.1]\ngrasp = 0.9\ntable = \"{table}\"\nx = 0.0\ny = 0.0\n\n"
    )
}

/// `text` with `block` inserted before the first `[[objects]]` header.
fn before_objects(text: &str, block: &str) -> String {
    let at = text.find("[[objects]]").unwrap();
    format!("{}{}{}", &text[..at], block, &text[at..])
}

/// `text` with `block` inserted before the first `[[faults]]` header.
fn before_faults(text: &str, block: &str) -> String {
    let at = text.find("[[faults]]").unwrap();
    format!("{}{}{}", &text[..at], block, &text[at..])
}

/// What a bad input must give. Lines are ranges: one line for a field the
/// error can point at, the lines of its table where it can only point at that.
#[derive(Debug)]
enum Want {
    /// A parse error on one of these lines whose message contains the fragment.
    Parse(Lines, &'static str),
    /// An `Invalid` error for this field, on one of these lines, with this fragment.
    Invalid(&'static str, Lines, &'static str),
}

type Lines = std::ops::RangeInclusive<usize>;

/// Exactly line `n`.
fn at(n: usize) -> Lines {
    n..=n
}

/// The lines of the `k`-th block opened by the header line `header`: from
/// the header to the line before the next blank line.
fn block(text: &str, header: &str, k: usize) -> Lines {
    let start = nth_line(text, header, k);
    let len = text.lines().skip(start).take_while(|l| !l.trim().is_empty()).count();
    start..=start + len
}

fn check(name: &str, text: &str, want: &Want) -> Result<(), String> {
    let got = match Scenario::parse(FILE, text) {
        Ok(_) => return Err(format!("{name}: parsed fine, wanted {want:?}")),
        Err(e) => e,
    };
    let shown = got.to_string();
    if !shown.contains(FILE) {
        return Err(format!("{name}: `{shown}` does not name the file"));
    }
    match (want, &got) {
        (Want::Parse(lines, frag), ScenarioError::Parse { line, message, file }) => {
            if !lines.contains(line) || !message.contains(frag) || file != FILE {
                return Err(format!(
                    "{name}: wanted a parse error on line {lines:?} with `{frag}`, got `{shown}`"
                ));
            }
        }
        (
            Want::Invalid(field, lines, frag),
            ScenarioError::Invalid { field: f, line, message, file },
        ) => {
            if f != field || !lines.contains(line) || !message.contains(frag) || file != FILE {
                return Err(format!(
                    "{name}: wanted `{field}` on line {lines:?} with `{frag}`, got {got:?}"
                ));
            }
        }
        _ => return Err(format!("{name}: wanted {want:?}, got {got:?}")),
    }
    Ok(())
}

fn run_cases(cases: Vec<(&'static str, String, Want)>) {
    let failures: Vec<String> =
        cases.iter().filter_map(|(name, text, want)| check(name, text, want).err()).collect();
    assert!(failures.is_empty(), "{} case(s) wrong:\n{}", failures.len(), failures.join("\n"));
}

#[test]
fn the_minimal_scenario_is_valid() {
    let sc = Scenario::parse(FILE, VALID).expect("the test's scenario parses");
    assert_eq!(sc.trial, "t.1");
    assert_eq!(sc.seed, 7);
    assert_eq!(sc.layout.tables.len(), 2);
    assert_eq!(sc.layout.target, TableId(1));
    assert_eq!(sc.layout.objects.len(), 2);
    assert_eq!(sc.layout.objects[1].class, ObjectClass::Box);
    assert_eq!(sc.layout.objects[1].reward, 0.0);
    // Known names get geometry's sizes.
    let s = geometry::sizes::MULTIMETER;
    assert_eq!(sc.layout.objects[0].size, [s.x, s.y, s.z]);
    assert_eq!(sc.limit.0, 600.0);
    assert_eq!(sc.planner.rollouts, 50);
    assert_eq!(sc.estimates.speed, 0.5);
    assert_eq!(sc.perception.pan_set, vec![-15, 0, 15]);
    assert_eq!(sc.objects[0].table, TableId(0));
    assert_eq!(sc.objects[0].visibility, 0.95);
    // The object's pose is in the world frame (table at x = 2, yaw 0).
    assert!((sc.objects[0].pose.x - 2.1).abs() < 1e-12);
    assert!((sc.objects[0].pose.y - 0.1).abs() < 1e-12);
    assert_eq!(
        sc.faults,
        vec![
            Fault::Navigation { table: TableId(0), count: 1, after_explore: false },
            Fault::EStop { at: 10.0, duration: 5.0 },
        ]
    );
    // The domain and its state build from it.
    let d = sc.domain();
    let s = d.initial_state();
    assert_eq!(s.n_objects(), 2);
    assert_eq!(s.n_tables(), 2);
}

#[test]
fn every_shipped_scenario_parses() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).expect("the scenarios directory") {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("toml") {
            continue;
        }
        let sc = Scenario::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert!(!sc.trial.is_empty());
        let d = sc.domain();
        let s = d.initial_state();
        assert_eq!(s.n_objects(), sc.layout.objects.len());
        assert_eq!(sc.objects.len(), sc.layout.objects.len());
        let _ = sc.utility();
        n += 1;
    }
    assert!(n >= 6, "only {n} scenario files found in {}", dir.display());
}

#[test]
fn a_missing_file_is_an_io_error_naming_it() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("no-such-scenario.toml");
    match Scenario::load(&path) {
        Err(e @ ScenarioError::Io { .. }) => assert!(e.to_string().contains("no-such-scenario")),
        other => panic!("wanted an Io error, got {other:?}"),
    }
}

#[test]
fn syntax_unknown_fields_wrong_types_and_missing_fields() {
    let v = VALID;
    let cases = vec![
        (
            "not TOML",
            replace_line(v, "name = \"minimal\"", "name = = \"minimal\""),
            Want::Parse(at(line_of(v, "name = \"minimal\"")), ""),
        ),
        (
            "unterminated string",
            replace_line(v, "trial = \"t.1\"", "trial = \"t.1"),
            Want::Parse(at(line_of(v, "trial = \"t.1\"")), ""),
        ),
        (
            "unknown top-level field",
            replace_line(v, "seed = 7", "seed = 7\ncolour = \"red\""),
            Want::Parse(at(line_of(v, "seed = 7") + 1), "colour"),
        ),
        (
            "unknown table field",
            replace_nth(v, "width = 1.2", 0, "width = 1.2\nlegs = 4"),
            Want::Parse(at(nth_line(v, "width = 1.2", 0) + 1), "legs"),
        ),
        (
            "unknown object field",
            replace_line(v, "grasp = 0.92", "grasp = 0.92\ncolour = 3"),
            Want::Parse(at(line_of(v, "grasp = 0.92") + 1), "colour"),
        ),
        (
            "unknown utility field",
            replace_line(v, "k = 0.002", "k = 0.002\nlambda = 1.0"),
            Want::Parse(at(line_of(v, "k = 0.002") + 1), "lambda"),
        ),
        (
            "unknown estimates field",
            replace_line(v, "speed = 0.5", "speed = 0.5\nsped = 1.0"),
            Want::Parse(at(line_of(v, "speed = 0.5") + 1), "sped"),
        ),
        (
            "unknown perception field",
            replace_line(v, "d_max = 1.6", "d_max = 1.6\nzoom = 2.0"),
            Want::Parse(at(line_of(v, "d_max = 1.6") + 1), "zoom"),
        ),
        (
            "unknown planner field",
            replace_line(v, "rollouts = 50", "rollouts = 50\nthreads = 2"),
            Want::Parse(at(line_of(v, "rollouts = 50") + 1), "threads"),
        ),
        (
            "unknown fault field",
            replace_line(v, "count = 1", "count = 1\nwhen = 3"),
            // On its own line now, named with its fault.
            Want::Parse(at(line_of(v, "count = 1") + 1), "faults[0].when"),
        ),
        (
            "unknown fault kind",
            replace_line(v, "kind = \"navigation\"", "kind = \"meteor\""),
            Want::Parse(block(v, "[[faults]]", 0), "meteor"),
        ),
        (
            "unknown object class",
            replace_line(v, "class = \"tool\"", "class = \"gadget\""),
            Want::Parse(at(line_of(v, "class = \"tool\"")), "gadget"),
        ),
        (
            "string for a number",
            replace_line(v, "limit = 600.0", "limit = \"long\""),
            Want::Parse(at(line_of(v, "limit = 600.0")), ""),
        ),
        (
            "number for a string",
            replace_nth(v, "name = \"source\"", 0, "name = 3"),
            Want::Parse(at(line_of(v, "name = \"source\"")), ""),
        ),
        (
            "negative seed",
            replace_line(v, "seed = 7", "seed = -7"),
            Want::Parse(at(line_of(v, "seed = 7")), ""),
        ),
        (
            "fractional rollouts",
            replace_line(v, "rollouts = 50", "rollouts = 1.5"),
            Want::Parse(at(line_of(v, "rollouts = 50")), ""),
        ),
        (
            "pan out of i16 range",
            replace_line(v, "pan_set = [-15, 0, 15]", "pan_set = [-15, 0, 99999]"),
            Want::Parse(at(line_of(v, "pan_set =")), ""),
        ),
        (
            "size of two numbers",
            replace_line(v, "grasp = 0.92", "grasp = 0.92\nsize = [0.1, 0.2]"),
            Want::Parse(at(line_of(v, "grasp = 0.92") + 1), ""),
        ),
        (
            "bool for a number",
            replace_line(v, "x = 0.1", "x = true"),
            Want::Parse(at(line_of(v, "x = 0.1")), ""),
        ),
        (
            "negative navigation count",
            replace_line(v, "count = 1", "count = -1"),
            Want::Parse(block(v, "[[faults]]", 0), "u32"),
        ),
    ];
    run_cases(cases);
}

#[test]
fn missing_required_fields_are_named() {
    let v = VALID;
    let mut cases = Vec::new();
    for (line, k, field) in [
        ("trial = \"t.1\"", 0, "trial"),
        ("name = \"minimal\"", 0, "name"),
        ("limit = 600.0", 0, "limit"),
        ("start = { x = 0.0, y = 0.0 }", 0, "start"),
        ("c2 = 0.8", 0, "c2"),
        ("depth = 0.8", 1, "depth"),
        ("success = 0.9", 0, "success"),
        ("grasp = 0.92", 0, "grasp"),
        ("class = \"box\"", 0, "class"),
        ("table = \"source\"", 0, "table"),
        ("x = 0.1", 0, "x"),
        ("duration = 5.0", 0, "duration"),
        ("kind = \"e_stop\"", 0, "kind"),
    ] {
        let text = remove_nth(v, line, k);
        // A missing field has no line of its own: it is reported on its
        // table's line, or (top level) on line 0, "unknown".
        let top_level = ["trial", "name", "limit", "start"].contains(&field);
        match Scenario::parse(FILE, &text) {
            Err(ScenarioError::Parse { message, line, .. }) => {
                if !message.contains(&format!("missing field `{field}`"))
                    || (line == 0 && !top_level)
                {
                    cases.push(format!("{field}: line {line}, message `{message}`"));
                }
            }
            other => cases.push(format!("{field}: wanted a parse error, got {other:?}")),
        }
    }
    assert!(cases.is_empty(), "{}", cases.join("\n"));
    // No tables or no objects at all: a missing field too.
    let no_objects = remove_block(&remove_block(v, "[[objects]]", 1), "[[objects]]", 0);
    assert!(matches!(
        Scenario::parse(FILE, &no_objects),
        Err(ScenarioError::Parse { ref message, .. }) if message.contains("objects")
    ));
}

#[test]
fn bad_values_name_their_field_and_line() {
    let v = VALID;
    let obj_x = nth_line(v, "x = 0.1", 0);
    let cases = vec![
        (
            "empty trial",
            replace_line(v, "trial = \"t.1\"", "trial = \"  \""),
            Want::Invalid("trial", at(line_of(v, "trial =")), "trial"),
        ),
        (
            "c1 + c2 != 1",
            replace_line(v, "c2 = 0.8", "c2 = 0.7"),
            Want::Invalid("utility", at(line_of(v, "[utility]")), "c1 + c2"),
        ),
        (
            "negative k",
            replace_line(v, "k = 0.002", "k = -0.002"),
            Want::Invalid("utility.k", at(line_of(v, "k = 0.002")), "must be in [0, 10]"),
        ),
        (
            "zero limit",
            replace_line(v, "limit = 600.0", "limit = 0.0"),
            Want::Invalid("limit", at(line_of(v, "limit =")), "must be in (0,"),
        ),
        (
            "negative limit",
            replace_line(v, "limit = 600.0", "limit = -5.0"),
            Want::Invalid("limit", at(line_of(v, "limit =")), "must be in (0,"),
        ),
        (
            "infinite limit",
            replace_line(v, "limit = 600.0", "limit = inf"),
            Want::Invalid("limit", at(line_of(v, "limit =")), "must be in (0,"),
        ),
        (
            "duplicate table name",
            replace_line(v, "name = \"goal\"", "name = \"source\""),
            Want::Invalid("tables[1].name", at(line_of(v, "name = \"goal\"")), "twice"),
        ),
        (
            "zero depth",
            replace_nth(v, "depth = 0.8", 0, "depth = 0.0"),
            Want::Invalid("tables[0].depth", at(nth_line(v, "depth = 0.8", 0)), "must be in (0,"),
        ),
        (
            "negative width",
            replace_nth(v, "width = 1.2", 1, "width = -1.2"),
            Want::Invalid("tables[1].width", at(nth_line(v, "width = 1.2", 1)), "must be in (0,"),
        ),
        (
            "negative height",
            replace_nth(v, "width = 1.2", 0, "width = 1.2\nheight = -0.7"),
            Want::Invalid(
                "tables[0].height",
                at(nth_line(v, "width = 1.2", 0) + 1),
                "must be in (0,",
            ),
        ),
        (
            "NaN depth",
            replace_nth(v, "depth = 0.8", 1, "depth = nan"),
            Want::Invalid("tables[1].depth", at(nth_line(v, "depth = 0.8", 1)), "must be in (0,"),
        ),
        (
            "duplicate object name",
            replace_line(v, "name = \"klt_box\"", "name = \"multimeter\""),
            Want::Invalid("objects[1].name", at(line_of(v, "name = \"klt_box\"")), "twice"),
        ),
        (
            "negative reward",
            replace_line(v, "reward = 10.0", "reward = -1.0"),
            Want::Invalid("objects[0].reward", at(line_of(v, "reward = 10.0")), "must be in [0,"),
        ),
        (
            "NaN reward",
            replace_line(v, "reward = 10.0", "reward = nan"),
            Want::Invalid("objects[0].reward", at(line_of(v, "reward = 10.0")), "must be in [0,"),
        ),
        (
            "a box with a reward",
            replace_line(v, "class = \"box\"", "class = \"box\"\nreward = 3.0"),
            Want::Invalid("objects[1].reward", at(line_of(v, "class = \"box\"") + 1), "box"),
        ),
        (
            "success above 1",
            replace_nth(v, "success = 0.9", 0, "success = 1.5"),
            Want::Invalid("objects[0].success", at(nth_line(v, "success = 0.9", 0)), "[0, 1]"),
        ),
        (
            "success below 0",
            replace_line(v, "success = 0.95", "success = -0.1"),
            Want::Invalid("objects[1].success", at(line_of(v, "success = 0.95")), "[0, 1]"),
        ),
        (
            "grasp above 1",
            replace_line(v, "grasp = 0.92", "grasp = 1.01"),
            Want::Invalid("objects[0].grasp", at(line_of(v, "grasp = 0.92")), "[0, 1]"),
        ),
        (
            "NaN grasp",
            replace_line(v, "grasp = 0.92", "grasp = nan"),
            Want::Invalid("objects[0].grasp", at(line_of(v, "grasp = 0.92")), "[0, 1]"),
        ),
        (
            "visibility below 0",
            replace_line(v, "visibility = 0.95", "visibility = -0.5"),
            Want::Invalid("objects[0].visibility", at(line_of(v, "visibility =")), "[0, 1]"),
        ),
        (
            "unknown object size",
            replace_line(v, "name = \"multimeter\"", "name = \"flux_capacitor\""),
            Want::Invalid("objects[0].size", at(line_of(v, "name = \"multimeter\"")), "size"),
        ),
        (
            "zero size extent",
            replace_line(v, "grasp = 0.92", "grasp = 0.92\nsize = [0.1, 0.0, 0.2]"),
            Want::Invalid(
                "objects[0].size[1]",
                at(line_of(v, "grasp = 0.92") + 1),
                "must be in (0,",
            ),
        ),
        (
            "negative size extent",
            replace_line(v, "grasp = 0.92", "grasp = 0.92\nsize = [0.1, 0.2, -0.2]"),
            Want::Invalid(
                "objects[0].size[2]",
                at(line_of(v, "grasp = 0.92") + 1),
                "must be in (0,",
            ),
        ),
        (
            "NaN size extent",
            replace_line(v, "grasp = 0.92", "grasp = 0.92\nsize = [nan, 0.2, 0.2]"),
            Want::Invalid(
                "objects[0].size[0]",
                at(line_of(v, "grasp = 0.92") + 1),
                "must be in (0,",
            ),
        ),
        (
            "object on an unknown table",
            replace_nth(v, "table = \"source\"", 1, "table = \"kitchen\""),
            Want::Invalid("objects[1].table", at(nth_line(v, "table = \"source\"", 1)), "kitchen"),
        ),
        (
            "object beyond the table's depth",
            replace_nth(v, "x = 0.1", 0, "x = 0.41"),
            Want::Invalid("objects[0].x", at(obj_x), "off table"),
        ),
        (
            "object beyond the table's depth, negative side",
            replace_line(v, "x = -0.1", "x = -0.5"),
            Want::Invalid("objects[1].x", at(line_of(v, "x = -0.1")), "off table"),
        ),
        (
            "object beyond the table's width",
            replace_line(v, "y = -0.3", "y = -0.61"),
            Want::Invalid("objects[1].y", at(line_of(v, "y = -0.3")), "off table"),
        ),
        (
            "navigation fault on an unknown table",
            replace_nth(v, "table = \"source\"", 2, "table = \"garage\""),
            Want::Invalid("faults[0].table", block(v, "[[faults]]", 0), "garage"),
        ),
        (
            "e-stop at a negative time",
            replace_line(v, "at = 10.0", "at = -1.0"),
            Want::Invalid("faults[1].at", block(v, "[[faults]]", 1), "must be in [0,"),
        ),
        (
            "e-stop of zero duration",
            replace_line(v, "duration = 5.0", "duration = 0.0"),
            Want::Invalid("faults[1].duration", block(v, "[[faults]]", 1), "must be in (0,"),
        ),
    ];
    run_cases(cases);
}

#[test]
fn table_and_object_counts() {
    let v = VALID;
    // Exactly MAX_TABLES tables and MAX_OBJECTS objects are fine.
    let mut full = v.to_string();
    for i in 2..MAX_TABLES {
        full = before_objects(&full, &table_block(&format!("extra_{i}"), 3.0 * i as f64));
    }
    for i in 2..MAX_OBJECTS {
        full = before_faults(&full, &object_block(&format!("thing_{i}"), "source"));
    }
    let sc = Scenario::parse(FILE, &full).expect("the most tables and objects allowed");
    assert_eq!(sc.layout.tables.len(), MAX_TABLES);
    assert_eq!(sc.layout.objects.len(), MAX_OBJECTS);
    let s = sc.domain().initial_state();
    assert!(s.table_ids().all(|tb| s.is_unvisited(tb)));

    let too_many_tables = before_objects(&full, &table_block("one_too_many", 900.0));
    let too_many_objects = before_faults(&full, &object_block("one_too_many", "source"));
    let no_tables = {
        let t = remove_block(&remove_block(v, "[[tables]]", 1), "[[tables]]", 0);
        replace_line(&t, "seed = 7", "seed = 7\ntables = []")
    };
    let empty_objects = {
        let t = remove_block(&remove_block(v, "[[objects]]", 1), "[[objects]]", 0);
        replace_line(&t, "seed = 7", "seed = 7\nobjects = []")
    };
    for (name, text, field, frag) in [
        ("too many tables", too_many_tables, "tables", "between 1 and 256"),
        ("too many objects", too_many_objects, "objects", "between 1 and 256"),
        ("no tables", no_tables, "tables", "got 0"),
        ("no objects", empty_objects, "objects", "got 0"),
    ] {
        match Scenario::parse(FILE, &text) {
            Err(ScenarioError::Invalid { field: f, message, .. }) => {
                assert_eq!(f, field, "{name}");
                assert!(message.contains(frag), "{name}: `{message}`");
            }
            other => panic!("{name}: wanted an Invalid error, got {other:?}"),
        }
    }
}

#[test]
fn target_table_count() {
    let v = VALID;
    let two = replace_nth(v, "width = 1.2", 0, "width = 1.2\ntarget = true");
    match Scenario::parse(FILE, &two) {
        Err(ScenarioError::Invalid { field, message, line, .. }) => {
            assert_eq!(field, "tables[1].target");
            // `target` has no span of its own: the second target table's lines.
            assert!(block(&two, "[[tables]]", 1).contains(&line), "line {line}");
            assert!(message.contains("only one"), "{message}");
        }
        other => panic!("two targets: {other:?}"),
    }
    let none = remove_line(v, "target = true");
    match Scenario::parse(FILE, &none) {
        Err(ScenarioError::Invalid { field, message, .. }) => {
            assert_eq!(field, "tables");
            assert!(message.contains("target"), "{message}");
        }
        other => panic!("no target: {other:?}"),
    }
    // `target = false` everywhere is the same as none.
    let falses = replace_line(v, "target = true", "target = false");
    assert!(matches!(Scenario::parse(FILE, &falses), Err(ScenarioError::Invalid { .. })));
}

#[test]
fn perception_and_planner_settings() {
    let v = VALID;
    for (name, old, new, field, frag) in [
        (
            "empty pan_set",
            "pan_set = [-15, 0, 15]",
            "pan_set = []",
            "perception.pan_set",
            "at least one",
        ),
        ("fov of 180", "hfov_deg = 62.8", "hfov_deg = 180.0", "perception.hfov_deg", "180"),
        ("fov above 180", "vfov_deg = 49.7", "vfov_deg = 200.0", "perception.vfov_deg", "180"),
        ("zero fov", "vfov_deg = 49.7", "vfov_deg = 0.0", "perception.vfov_deg", "180"),
        ("near = far", "near = 0.05", "near = 3.5", "perception.far", "near"),
        ("near beyond far", "far = 3.5", "far = 0.01", "perception.far", "near"),
        ("zero near", "near = 0.05", "near = 0.0", "perception.near", "must be in (0,"),
        ("zero d_max", "d_max = 1.6", "d_max = 0.0", "perception.d_max", "must be in (0,"),
        ("zero rollouts", "rollouts = 50", "rollouts = 0", "planner.rollouts", "must be in [1,"),
        ("zero depth", "depth = 100", "depth = 0", "planner.depth", "must be in [1,"),
        (
            "zero workers",
            "depth = 100",
            "depth = 100\nworkers = 0",
            "planner.workers",
            "must be in [1,",
        ),
        ("zero speed", "speed = 0.5", "speed = 0.0", "estimates.speed", "must be in (0,"),
        ("negative speed", "speed = 0.5", "speed = -0.5", "estimates.speed", "must be in (0,"),
    ] {
        let text = replace_line(v, old, new);
        match Scenario::parse(FILE, &text) {
            Err(e @ ScenarioError::Invalid { .. }) => {
                let ScenarioError::Invalid { field: ref f, ref message, .. } = e else {
                    unreachable!()
                };
                assert_eq!(f, field, "{name}: {e}");
                assert!(message.contains(frag), "{name}: {e}");
                assert!(e.to_string().contains(FILE), "{name}: {e}");
            }
            other => panic!("{name}: wanted an Invalid error, got {other:?}"),
        }
    }
}

/// BUG: an empty `lift_set` is reported as `perception.pan_set`.
#[test]
fn an_empty_lift_set_is_blamed_on_lift_set() {
    let text = replace_line(VALID, "lift_set = [-85]", "lift_set = []");
    match Scenario::parse(FILE, &text) {
        Err(ScenarioError::Invalid { field, .. }) => assert_eq!(field, "perception.lift_set"),
        other => panic!("wanted an Invalid error, got {other:?}"),
    }
}

/// BUG (reported): these errors have line 0 ("unknown") although the
/// offending value stands on a line of the file.
#[test]
fn every_invalid_value_error_carries_its_line() {
    let v = VALID;
    let mut many_tables = v.to_string();
    for i in 2..=MAX_TABLES {
        many_tables = before_objects(&many_tables, &table_block(&format!("extra_{i}"), i as f64));
    }
    let cases = [
        (
            "zero rollouts",
            replace_line(v, "rollouts = 50", "rollouts = 0"),
            at(line_of(v, "rollouts = 50")),
        ),
        (
            "empty pan_set",
            replace_line(v, "pan_set = [-15, 0, 15]", "pan_set = []"),
            at(line_of(v, "pan_set")),
        ),
        (
            "fov of 180",
            replace_line(v, "hfov_deg = 62.8", "hfov_deg = 180.0"),
            at(line_of(v, "hfov_deg")),
        ),
        (
            "near beyond far",
            replace_line(v, "far = 3.5", "far = 0.01"),
            block(v, "[perception]", 0),
        ),
        (
            "zero speed",
            replace_line(v, "speed = 0.5", "speed = 0.0"),
            at(line_of(v, "speed = 0.5")),
        ),
        ("too many tables", many_tables.clone(), block(&many_tables, "[[tables]]", MAX_TABLES)),
        (
            "empty tables",
            {
                let t = remove_block(&remove_block(v, "[[tables]]", 1), "[[tables]]", 0);
                replace_line(&t, "seed = 7", "seed = 7\ntables = []")
            },
            at(line_of(v, "seed = 7") + 1),
        ),
        (
            "no target table",
            remove_line(v, "target = true"),
            *block(v, "[[tables]]", 0).start()..=nth_line(v, "width = 1.2", 1),
        ),
    ];
    let mut wrong = Vec::new();
    for (name, text, lines) in cases {
        match Scenario::parse(FILE, &text) {
            Err(ScenarioError::Invalid { line, field, .. }) if !lines.contains(&line) => {
                wrong.push(format!("{name}: `{field}` on line {line}, wanted {lines:?}"))
            }
            Err(ScenarioError::Invalid { .. }) => {}
            other => wrong.push(format!("{name}: wanted an Invalid error, got {other:?}")),
        }
    }
    assert!(wrong.is_empty(), "{} error(s) without their line:\n{}", wrong.len(), wrong.join("\n"));
}

/// BUG (reported): non-finite numbers pass where validation checks only
/// comparisons that NaN and infinity slip through, leaving NaN poses or a
/// camera whose frustum cannot be built (so nothing is ever visible).
#[test]
fn non_finite_numbers_are_rejected() {
    let v = VALID;
    let cases = [
        ("object x = nan", replace_nth(v, "x = 0.1", 0, "x = nan")),
        ("object y = nan", replace_nth(v, "y = 0.1", 0, "y = nan")),
        ("table x = inf", replace_line(v, "x = 2.0", "x = inf")),
        ("table yaw = nan", replace_line(v, "yaw_deg = 180.0", "yaw_deg = nan")),
        ("start x = nan", replace_line(v, "start = {", "start = { x = nan, y = 0.0 }")),
        ("far = inf", replace_line(v, "far = 3.5", "far = inf")),
        ("object yaw = inf", replace_line(v, "grasp = 0.92", "grasp = 0.92\nyaw_deg = inf")),
    ];
    let accepted: Vec<&str> = cases
        .iter()
        .filter(|(_, text)| Scenario::parse(FILE, text).is_ok())
        .map(|(name, _)| *name)
        .collect();
    assert!(accepted.is_empty(), "accepted: {accepted:?}");
}

/// BUG (reported): the expert's estimates and the world's truth are not
/// checked at all: probabilities outside [0, 1] and negative times pass.
#[test]
fn estimates_and_truth_are_checked() {
    let v = VALID;
    let mut accepted = Vec::new();
    for (section, field, value) in [
        ("[estimates]", "nav_success", "1.5"),
        ("[estimates]", "place_success", "-0.2"),
        ("[estimates]", "loaded_box_grasp", "2.0"),
        ("[estimates]", "resume_per_wait", "-1.0"),
        ("[estimates]", "drive_overhead", "-6.0"),
        ("[estimates]", "grasp_time", "-14.0"),
        ("[estimates]", "speed", "nan"),
        ("[truth]", "nav_failure", "1.5"),
        ("[truth]", "place_success", "7.0"),
        ("[truth]", "grasp_time", "-1.0"),
        ("[truth]", "fine_noise", "-0.1"),
    ] {
        let text = if section == "[truth]" {
            replace_line(v, "[estimates]", &format!("[truth]\n{field} = {value}\n\n[estimates]"))
        } else {
            replace_line(v, "speed = 0.5", &format!("speed = 0.5\n{field} = {value}"))
                .replace("speed = 0.5\nspeed = nan", "speed = nan")
        };
        if Scenario::parse(FILE, &text).is_ok() {
            accepted.push(format!("{section} {field} = {value}"));
        }
    }
    assert!(accepted.is_empty(), "accepted: {accepted:?}");
}

/// Checks one parse result of a mutated text: no panic, and an error that
/// is displayed naming the file; a scenario that parses builds its domain.
fn never_panics(what: &str, text: &str) {
    let result = std::panic::catch_unwind(|| match Scenario::parse(FILE, text) {
        Ok(sc) => {
            let d = sc.domain();
            let s = d.initial_state();
            let _ = sc.utility();
            for o in s.object_ids() {
                let _ = d.sees(&s, o, sc.perception.default_view.0, sc.perception.default_view.1);
            }
            Ok(())
        }
        Err(e) => {
            let shown = e.to_string();
            if shown.trim().is_empty() || !shown.starts_with(FILE) {
                return Err(format!("error `{shown}` does not start with the file name"));
            }
            if let ScenarioError::Parse { line, .. } | ScenarioError::Invalid { line, .. } = e {
                if line > text.lines().count() + 1 {
                    return Err(format!("line {line} is beyond the text: `{shown}`"));
                }
            }
            Ok(())
        }
    });
    match result {
        Ok(Ok(())) => {}
        Ok(Err(m)) => panic!("{what}: {m}\n--- text ---\n{text}"),
        Err(_) => panic!("{what}: Scenario::parse or the domain panicked\n--- text ---\n{text}"),
    }
}

#[test]
fn truncation_never_panics() {
    let lines: Vec<&str> = VALID.lines().collect();
    for n in 0..lines.len() {
        never_panics(&format!("first {n} lines"), &lines[..n].join("\n"));
        never_panics(&format!("without line {}", n + 1), &{
            let mut l = lines.clone();
            l.remove(n);
            l.join("\n")
        });
    }
    for (i, _) in VALID.char_indices() {
        never_panics(&format!("first {i} bytes"), &VALID[..i]);
    }
}

/// Every number literal in `text`, as byte ranges.
fn numbers(text: &str) -> Vec<std::ops::Range<usize>> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let starts =
            b[i].is_ascii_digit() || (b[i] == b'-' && b.get(i + 1).is_some_and(u8::is_ascii_digit));
        let in_word =
            i > 0 && (b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_' || b[i - 1] == b'.');
        if starts && !in_word {
            let s = i;
            i += 1;
            while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.' || b[i] == b'e') {
                i += 1;
            }
            out.push(s..i);
        } else {
            i += 1;
        }
    }
    out
}

#[test]
fn replacing_any_number_never_panics() {
    let spots = numbers(VALID);
    assert!(spots.len() > 40, "only {} numbers found", spots.len());
    let values =
        ["-1", "0", "-0.0", "1e300", "-1e300", "nan", "inf", "-inf", "32768", "1.5", "\"x\""];
    let mut errors = 0;
    for r in &spots {
        for val in values {
            let text = format!("{}{}{}", &VALID[..r.start], val, &VALID[r.end..]);
            never_panics(&format!("{:?} -> {val} at byte {}", &VALID[r.clone()], r.start), &text);
            errors += usize::from(Scenario::parse(FILE, &text).is_err());
        }
    }
    // Most of these are rejected (each value is wrong somewhere).
    assert!(
        errors > spots.len(),
        "only {errors} of {} mutants rejected",
        spots.len() * values.len()
    );
}

#[test]
fn odd_characters_never_panic() {
    // Multi-byte characters and control characters anywhere.
    let bad = ["é", "😀", "\u{0}", "\t", "\"", "[", "=", "#", "\r", "\u{feff}"];
    let boundaries: Vec<usize> = VALID.char_indices().map(|(i, _)| i).step_by(3).collect();
    for &i in &boundaries {
        for c in bad {
            let text = format!("{}{}{}", &VALID[..i], c, &VALID[i..]);
            never_panics(&format!("{c:?} at byte {i}"), &text);
        }
    }
    // Duplicated and shuffled lines.
    let lines: Vec<&str> = VALID.lines().collect();
    for n in 0..lines.len() {
        let mut l = lines.clone();
        l.insert(n, lines[n]);
        never_panics(&format!("line {} twice", n + 1), &l.join("\n"));
        let mut l = lines.clone();
        l.swap(n, (n * 7 + 3) % lines.len());
        never_panics(&format!("line {} swapped", n + 1), &l.join("\n"));
    }
}
