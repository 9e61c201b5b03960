//! An object that disappears after the robot saw it (issue 11): the extra
//! acting time it costs against a run in which the robot knew it was gone
//! (the same lab without it), over 20 seeds, on trial 1.1, trial 1.1 turned
//! by 90 degrees and trial 1.2 mirrored (generated layouts). Run with
//! `--nocapture` for the per-seed figures.

use mobipick::{Command, Mobipick, Scenario};
use rae::CommandLog;
use simrobot::{run, RunOptions, TrialRun};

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

/// The seeds every lab runs.
const SEEDS: u64 = 20;

fn runs(sc: &Scenario) -> Vec<TrialRun> {
    (1..=SEEDS)
        .map(|seed| {
            run(sc, &RunOptions { seed: Some(seed), ..RunOptions::default() }).expect("a run")
        })
        .collect()
}

/// Stops (the commands between two drives) at which the robot read the
/// vanished relay in vain and grasped nothing: the robot was called back
/// for it.
fn relay_call_backs(sc: &Scenario, r: &TrialRun) -> usize {
    let relay = sc.layout.objects.iter().position(|o| o.name == "relay").expect("the relay");
    let mut stops = vec![Vec::new()];
    for c in &r.report.commands {
        match c.command {
            Command::Move(..) => stops.push(Vec::new()),
            _ => stops.last_mut().expect("one stop at least").push(c),
        }
    }
    let ended = |c: &&CommandLog<Mobipick>, ok| c.ok == Some(ok);
    stops
        .iter()
        .filter(|stop| {
            stop.iter().any(|c| {
                matches!(c.command, Command::ReadCurrentPose(_, o, ..) if o.0 as usize == relay)
                    && ended(c, false)
            }) && !stop.iter().any(|c| matches!(c.command, Command::Grasp(..)) && ended(c, true))
        })
        .count()
}

#[test]
fn an_object_that_disappears_costs_little_acting_time() {
    // What holds the cost down: what reads teach about the others in view
    // (`ReadEnded`: not glimpsed where it was believed), the relay, once in
    // doubt, no longer holding the robot at its table (it calls it back
    // only while more likely there than not), and perceptions offered only
    // the views that can show it.
    //
    // What sets the cost: in some seeds the relay is still more likely
    // there than not after the robot left its table, and the robot is
    // called back once for it (`relay_call_backs`): the drive back, a read
    // in vain and the drive on. In the others it costs nothing. On 1.2
    // mirrored, seeds 1..=100: 34 called back at +91.5 s on average, the
    // other 66 at -6.3 s, 26.9 s a run (200 seeds: 26.5 s); these 20 seeds
    // have 8 call-backs, hence 27.7 s. 1.1 and 1.1 turned: 1 call-back in
    // 20 seeds; 1.4 s and 8.3 s a run over 200 seeds. (Figures: this test
    // with `--nocapture`, `SEEDS` raised to 100 and 200.)
    //
    // The bound: a 20-seed mean of a per-seed difference whose standard
    // deviation is 39.4 / 40.0 / 57.3 s (200 seeds) has a standard error of
    // 8.8 / 8.9 / 12.8 s, so the "under 30 s" cannot be told from
    // 27.7 s on 1.2 mirrored at 20 seeds (nor at 200: 26.5 +- 4.1 s). Each
    // lab's bound is its 200-seed mean plus 3 standard errors of a 20-seed
    // mean, rounded up: a mean above it is a change of the behaviour, not
    // of the seeds. The call-back itself is asserted exactly: at most once
    // a run.
    let labs: [(&str, &str, &Layout, f64); 3] = [
        ("1.1", "1.1-box-used.toml", &|s| s, 28.0),
        ("1.1 turned", "1.1-box-used.toml", &turned, 36.0),
        ("1.2 mirrored", "1.2-box-unavailable.toml", &mirrored, 65.0),
    ];
    for (name, file, f, bound) in labs {
        let text = shipped(file);
        let gone = f(Scenario::parse("gone.toml", &format!("{text}{GONE}")).expect("valid"));
        let known = f(Scenario::parse("known.toml", &without(&text, "relay")).expect("valid"));
        assert_eq!(known.objects.len() + 1, gone.objects.len(), "{name}: the relay is left out");
        let (g, k) = (runs(&gone), runs(&known));
        let called: Vec<usize> = g.iter().map(|r| relay_call_backs(&gone, r)).collect();
        let extra: Vec<f64> =
            g.iter().zip(&k).map(|(a, b)| a.result.acting_s - b.result.acting_s).collect();
        for (seed, (c, e)) in (1..).zip(called.iter().zip(&extra)) {
            eprintln!("{name} seed {seed}: {e:+.1} s, called back {c} time(s)");
        }
        let mean = extra.iter().sum::<f64>() / SEEDS as f64;
        let n_called = called.iter().filter(|&&c| c > 0).count();
        eprintln!(
            "{name}: {mean:.1} s more acting time; called back in {n_called} of {SEEDS} seeds"
        );
        assert!(
            called.iter().all(|&c| c <= 1),
            "{name}: the robot was called back for the vanished relay more than once: {called:?}"
        );
        assert!(
            mean < bound,
            "{name}: the vanished relay costs {mean:.1} s of acting time (bound {bound} s)"
        );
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
