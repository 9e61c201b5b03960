//! An object that disappears after the robot saw it (issue 11): the extra
//! acting time it costs against a run in which the robot knew it was gone
//! (the same lab without it), over 20 seeds, on trial 1.1, trial 1.1 turned
//! by 90 degrees and trial 1.2 mirrored (generated layouts).

use mobipick::Scenario;
use simrobot::{run, RunOptions};

mod support;
use support::{mirrored, shipped, turned};

/// The relay taken away once exploration has seen it (after the last scan).
const GONE: &str =
    "\n[[events]]\nkind = \"disappear\"\nobject = \"relay\"\nafter_perceived = \"table_3\"\n";

/// `text` without the `[[objects]]` entry named `name`.
fn without(text: &str, name: &str) -> String {
    let mut out = String::new();
    for (i, part) in text.split("[[objects]]").enumerate() {
        if i > 0 && part.contains(&format!("name = \"{name}\"")) {
            continue;
        }
        if i > 0 {
            out.push_str("[[objects]]");
        }
        out.push_str(part);
    }
    out
}

/// A generated layout: the shipped one passed through a motion.
type Layout = dyn Fn(Scenario) -> Scenario;

/// Mean acting time over seeds 1..=20.
fn mean_acting(sc: &Scenario) -> f64 {
    let runs = (1..=20).map(|seed| {
        let r = run(sc, &RunOptions { seed: Some(seed), ..RunOptions::default() }).expect("a run");
        r.result.acting_s
    });
    runs.sum::<f64>() / 20.0
}

#[test]
fn an_object_that_disappears_costs_little_acting_time() {
    // The claim: under 30 s on each lab. It rests on what reads
    // teach about the others in view (`ReadEnded`: not glimpsed where it
    // was believed), on the relay, once in doubt, no longer holding the
    // robot at its table (it calls it back only while more likely there
    // than not), and on perceptions offered only the views that can show
    // it.
    let labs: [(&str, &str, &Layout); 3] = [
        ("1.1", "1.1-box-used.toml", &|s| s),
        ("1.1 turned", "1.1-box-used.toml", &turned),
        ("1.2 mirrored", "1.2-box-unavailable.toml", &mirrored),
    ];
    for (name, file, f) in labs {
        let text = shipped(file);
        let gone = f(Scenario::parse("gone.toml", &format!("{text}{GONE}")).expect("valid"));
        let known = f(Scenario::parse("known.toml", &without(&text, "relay")).expect("valid"));
        assert_eq!(known.objects.len() + 1, gone.objects.len(), "{name}: the relay is left out");
        let extra = mean_acting(&gone) - mean_acting(&known);
        eprintln!("{name}: {extra:.1} s more acting time");
        assert!(extra < 30.0, "{name}: the vanished relay costs {extra:.1} s of acting time");
    }
}

#[test]
fn the_changing_lab_files_are_these_labs() {
    // What the README's 200-seed sweeps run is what this test builds.
    let text = shipped("1.1-box-used.toml");
    let gone = Scenario::parse("gone.toml", &format!("{text}{GONE}")).expect("valid");
    let known = Scenario::parse("known.toml", &without(&text, "relay")).expect("valid");
    assert_eq!(support::changing_file_as("gone.toml", &gone), gone);
    assert_eq!(support::changing_file_as("known-gone.toml", &known), known);
}
