//! The fuzz harness in CI: 10,200 mutated scenario files, decision files
//! and logs (seed 7) through the program's readers, validation and short
//! runs, once for all tests here; each test checks one requirement of
//! issue 9 on that run. And every kept regression case, replayed.

use rae_fuzz::{bases, driver, regress, summary, Class, Failure, Kind, Report};
use std::sync::OnceLock;
use std::time::Duration;

/// Cases in CI (a third of them per kind).
const CASES: usize = 10_200;
/// The seed of the CI run.
const SEED: u64 = 7;
/// At most this many failure groups are printed per requirement.
const SHOWN: usize = 40;

fn report() -> &'static Report {
    static REPORT: OnceLock<Report> = OnceLock::new();
    REPORT.get_or_init(|| {
        let bases =
            rae_fuzz::load_bases(&bases::workspace_root(), &Kind::ALL).expect("the bases load");
        let config = driver::Config { cases: CASES, seed: SEED, ..driver::Config::default() };
        let r = driver::run(&bases, &config);
        println!("{}", summary::headline(&r));
        r
    })
}

/// The failure groups of the given failure kinds, as text, or empty.
fn failures_of(r: &Report, kinds: &[Failure]) -> String {
    let groups: Vec<String> = r
        .failures
        .iter()
        .filter(|((_, _, f, _, _), _)| kinds.contains(f))
        .map(|((kind, class, f, pattern, error), g)| {
            format!(
                "{f}: {kind} {class} `{pattern}` ({error}) x{}: {}\n      {}",
                g.count,
                g.case.what,
                g.detail.chars().take(300).collect::<String>()
            )
        })
        .collect();
    if groups.is_empty() {
        return String::new();
    }
    let n: usize = r
        .failures
        .iter()
        .filter(|((_, _, f, _, _), _)| kinds.contains(f))
        .map(|(_, g)| g.count)
        .sum();
    let mut text = format!("{n} case(s) in {} group(s):\n", groups.len());
    for g in groups.iter().take(SHOWN) {
        text.push_str(&format!("  - {g}\n"));
    }
    if groups.len() > SHOWN {
        text.push_str(&format!(
            "  ... and {} more groups (`cargo run --release -p rae-fuzz` lists all)\n",
            groups.len() - SHOWN
        ));
    }
    text
}

#[test]
fn at_least_10000_cases_run_and_half_pass_parsing() {
    let r = report();
    assert!(r.cases >= 10_000, "{} cases", r.cases);
    let (past, all) = r.past_parsing(None);
    assert!(
        2 * past >= all,
        "only {past} of {all} cases passed parsing:\n{}",
        summary::stages_table(r)
    );
}

#[test]
fn every_class_is_generated_for_every_kind() {
    let r = report();
    let missing: Vec<String> = Kind::ALL
        .iter()
        .flat_map(|&k| k.classes().into_iter().map(move |c| (k, c)))
        .filter(|&(k, c)| r.generated(k, c) == 0)
        .map(|(k, c)| format!("{k} {c}"))
        .collect();
    assert!(missing.is_empty(), "never generated: {missing:?}");
    // The classes that must be rejected were each drawn where they apply.
    for (kind, class) in [
        (Kind::Scenario, Class::Nan),
        (Kind::Scenario, Class::Huge),
        (Kind::Scenario, Class::OutsideSet),
        (Kind::Decision, Class::OutOfRangeId),
        (Kind::Decision, Class::Huge),
        (Kind::Decision, Class::OutsideSet),
        (Kind::Log, Class::OutOfRangeId),
        (Kind::Log, Class::Nan),
    ] {
        let (n, _) = r.must_reject.get(&(kind, class)).copied().unwrap_or((0, 0));
        assert!(n > 0, "no {kind} {class} case had to be rejected");
    }
}

#[test]
fn no_panics_and_no_hangs() {
    let text = failures_of(report(), &[Failure::Panic, Failure::CaughtPanic, Failure::Hang]);
    assert!(text.is_empty(), "{text}");
}

#[test]
fn no_impossible_value_is_accepted() {
    let text = failures_of(report(), &[Failure::WronglyAccepted]);
    assert!(text.is_empty(), "{text}");
}

#[test]
fn every_rejection_exits_2_and_names_its_field() {
    let text = failures_of(report(), &[Failure::NotExit2, Failure::FieldNotNamed]);
    assert!(text.is_empty(), "{text}");
}

#[test]
fn a_seed_gives_the_same_cases() {
    let root = bases::workspace_root();
    let all = rae_fuzz::load_bases(&root, &Kind::ALL).expect("the bases load");
    for kind in Kind::ALL {
        let cases = |seed| {
            let mut g = rae_fuzz::Generator::new(kind, &all[&kind], seed);
            (0..200).map(|_| g.next_case()).collect::<Vec<_>>()
        };
        let (a, b, c) = (cases(SEED), cases(SEED), cases(SEED + 1));
        assert!(a == b, "{kind}: seed {SEED} gave different cases");
        assert!(a != c, "{kind}: seeds {SEED} and {} gave the same cases", SEED + 1);
        // The bases themselves (logs are made by running scenarios) are the same too.
        let again = rae_fuzz::load_bases(&root, &[kind]).expect("the bases load");
        let texts = |b: &[bases::Base]| b.iter().map(|x| x.text.clone()).collect::<Vec<_>>();
        assert_eq!(texts(&all[&kind]), texts(&again[&kind]), "{kind}: the bases differ");
    }
}

#[test]
fn every_kept_regression_case_passes() {
    let root = bases::workspace_root();
    let results = regress::replay(&regress::folder(), &root, Duration::from_secs(10))
        .expect("the regression index loads");
    let failing: Vec<String> = results
        .iter()
        .filter(|(_, f)| !f.is_empty())
        .map(|(e, f)| {
            let what: Vec<String> = f
                .iter()
                .map(|(k, d)| format!("{k}: {}", d.chars().take(200).collect::<String>()))
                .collect();
            format!("  - regressions/{} ({}): {}", e.file, e.what, what.join("; "))
        })
        .collect();
    assert!(
        failing.is_empty(),
        "{} of {} kept cases fail:\n{}",
        failing.len(),
        results.len(),
        failing.join("\n")
    );
}
