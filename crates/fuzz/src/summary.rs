//! A run's figures as text: cases by stage, rejections by kind, the
//! classes that must be rejected, and the failures (one example each).

use crate::class::{Class, Kind, Stage};
use crate::driver::Report;
use std::fmt::Write as _;

fn pct(part: usize, all: usize) -> String {
    if all == 0 {
        "-".into()
    } else {
        format!("{:.1} %", 100.0 * part as f64 / all as f64)
    }
}

/// Cases by kind and class, and the stage that rejected them (Markdown).
pub fn stages_table(r: &Report) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "| input | mutation | cases | parse | validation | run | accepted |");
    let _ = writeln!(s, "|---|---|---:|---:|---:|---:|---:|");
    for kind in Kind::ALL {
        let mut totals = [0usize; 4];
        for class in Class::ALL {
            let n = r.generated(kind, class);
            if n == 0 {
                continue;
            }
            let row: Vec<usize> = Stage::ALL
                .iter()
                .map(|&st| r.stages.get(&(kind, class, st)).copied().unwrap_or(0))
                .collect();
            for (t, v) in totals.iter_mut().zip(&row) {
                *t += v;
            }
            let _ = writeln!(
                s,
                "| {kind} | {class} | {n} | {} | {} | {} | {} |",
                row[0], row[1], row[2], row[3]
            );
        }
        let n: usize = totals.iter().sum();
        if n > 0 {
            let _ = writeln!(
                s,
                "| **{kind}** | **all** | **{n}** | {} | {} | {} | {} |",
                totals[0], totals[1], totals[2], totals[3]
            );
        }
    }
    s
}

/// Rejections by kind, stage and error type (Markdown).
pub fn errors_table(r: &Report) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "| input | stage | error | cases |");
    let _ = writeln!(s, "|---|---|---|---:|");
    for ((kind, stage, error), n) in &r.errors {
        let _ = writeln!(s, "| {kind} | {stage} | {error} | {n} |");
    }
    s
}

/// The classes that must be rejected: how many such cases, how many were.
pub fn must_reject_table(r: &Report) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "| input | mutation | must be rejected | rejected |");
    let _ = writeln!(s, "|---|---|---:|---:|");
    for ((kind, class), (n, rejected)) in &r.must_reject {
        let _ = writeln!(s, "| {kind} | {class} | {n} | {rejected} |");
    }
    s
}

/// Every failure group with its first case (plain text).
pub fn failures(r: &Report) -> String {
    let mut s = String::new();
    for ((kind, class, failure, pattern, error), g) in &r.failures {
        let _ = writeln!(
            s,
            "- {failure}: {kind} {class} `{pattern}` ({error}), {} case(s); first: case {} of {}: {}\n    {}",
            g.count,
            g.first,
            g.case.base,
            g.case.what,
            g.detail.chars().take(400).collect::<String>()
        );
    }
    s
}

/// The headline figures (plain text).
pub fn headline(r: &Report) -> String {
    let (past, all) = r.past_parsing(None);
    let mut s = format!(
        "{} cases in {:.1} s; past parsing: {past} ({})",
        r.cases,
        r.elapsed.as_secs_f64(),
        pct(past, all)
    );
    for kind in Kind::ALL {
        let (p, a) = r.past_parsing(Some(kind));
        if a > 0 {
            let _ = write!(s, "; {kind} {a} cases, {} past parsing", pct(p, a));
        }
    }
    let counts = r.failure_counts();
    let _ = write!(s, "\nfailures: ");
    if counts.is_empty() {
        s.push_str("none");
    }
    for (f, n) in counts {
        let _ = write!(s, "{f} {n}; ");
    }
    if let Some((d, what)) = &r.slowest {
        let _ = write!(s, "\nslowest case: {:.3} s ({what})", d.as_secs_f64());
    }
    s
}

/// All of it.
pub fn full(r: &Report) -> String {
    format!(
        "{}\n\n{}\n{}\n{}\nfailures:\n{}",
        headline(r),
        stages_table(r),
        errors_table(r),
        must_reject_table(r),
        failures(r)
    )
}
