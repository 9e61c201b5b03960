//! The Markdown tables of a summary, as EVALUATION.md holds them between
//! two marker comments, so that the document is written from the summary
//! and cannot drift from it (`rae eval report SUMMARY --write FILE`).

use crate::error::EvalError;
use crate::plan::{Arm, Mode};
use crate::summary::{IntervalOver, ModeSummary, Paired, Summary};

/// The comment that opens the generated tables in a document.
pub const BEGIN: &str =
    "<!-- rae eval report: begin (written by `rae eval report`; do not edit) -->";

/// The comment that closes them.
pub const END: &str = "<!-- rae eval report: end -->";

/// A count with thousands separators (10,000), as the documents write counts.
pub fn thousands(n: u64) -> String {
    let s = n.to_string();
    let mut out = String::new();
    for (i, c) in s.chars().enumerate() {
        if i > 0 && (s.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// The budget column: rollouts, or a deadline, or nothing.
fn budget(a: Arm) -> String {
    match (a.rollouts, a.deadline_s) {
        (Some(n), _) => thousands(u64::from(n)),
        (None, Some(d)) => format!("{d} s deadline"),
        (None, None) => String::new(),
    }
}

/// The rule column: `raw C=15`, or nothing without planning.
fn rule(a: Arm) -> String {
    a.rule().map_or(String::new(), |r| r.to_string())
}

fn name(m: Mode) -> &'static str {
    match m {
        Mode::First => "first (RAE alone)",
        Mode::Random => "random",
        Mode::Upom => "upom",
        Mode::Learned => "learned (policy)",
    }
}

fn interval(lo: Option<f64>, hi: Option<f64>, signed: bool) -> String {
    match (lo, hi) {
        (Some(lo), Some(hi)) if signed => format!("[{lo:+.2}, {hi:+.2}]"),
        (Some(lo), Some(hi)) => format!("[{lo:.2}, {hi:.2}]"),
        _ => "-".into(),
    }
}

fn pair_of(b: Option<[f64; 2]>, signed: bool) -> String {
    interval(b.map(|b| b[0]), b.map(|b| b[1]), signed)
}

fn percent(x: Option<[f64; 2]>) -> String {
    x.map_or("-".into(), |[lo, hi]| format!("[{:.0}, {:.0}]", 100.0 * lo, 100.0 * hi))
}

/// The row of one arm in the first table: its paired difference with
/// `first` (if any), then its own mean utility. It depends on that arm's
/// entries only, so a `first`-only evaluation gives `first`'s row as is.
fn arm_row(m: &ModeSummary, p: Option<&Paired>) -> String {
    let (diff, boot, counts) = match p {
        Some(p) => (
            format!("{:+.2} {}", p.mean_difference, interval(p.ci95_low, p.ci95_high, true)),
            pair_of(p.bootstrap95, true),
            format!("{}/{}/{}", p.better, p.worse, p.same),
        ),
        None => (String::new(), String::new(), String::new()),
    };
    format!(
        "| {} | {} | {} | {diff} | {boot} | {counts} | {:.2} | {} | {} |",
        name(m.mode),
        budget(m.arm()),
        rule(m.arm()),
        m.mean_utility,
        interval(m.ci95_low, m.ci95_high, false),
        pair_of(m.bootstrap95, false),
    )
}

/// Every table of the summary, with a line naming the population first.
pub fn tables(s: &Summary) -> String {
    let IntervalOver::Scenarios = s.plan.interval_over;
    let mut out = format!(
        "{} generated scenarios x {} seeds (master seed {}), {} runs. Every \
         interval is 95 % and over the {} scenarios: t over the scenarios' seed \
         means, and a bootstrap that resamples whole scenarios ({} resamples).\n\n",
        s.plan.scenarios,
        s.plan.seeds,
        s.plan.seed,
        thousands(s.plan.runs as u64),
        s.plan.n_scenarios,
        thousands(s.plan.bootstrap_resamples as u64),
    );
    out.push_str(
        "| mode | rollouts | UCB | minus first, paired (t) | paired, bootstrap | \
         better/worse/same | mean U | t interval | bootstrap |\n\
         |---|---|---|---|---|---|---|---|---|\n",
    );
    for m in &s.modes {
        let p = s.paired.iter().find(|p| p.arm() == m.arm());
        out.push_str(&arm_row(m, p));
        out.push('\n');
    }
    if !s.paired_ucb.is_empty() {
        out.push_str(
            "\nNormalised minus raw UCB at the same budget, paired:\n\n\
             | rollouts | versus | mean difference (t) | bootstrap | better/worse/same |\n\
             |---|---|---|---|---|\n",
        );
        for p in &s.paired_ucb {
            out.push_str(&format!(
                "| {} | {} - {} | {:+.2} {} | {} | {}/{}/{} |\n",
                budget(p.arm()),
                rule(p.arm()),
                rule(p.versus_arm()),
                p.mean_difference,
                interval(p.ci95_low, p.ci95_high, true),
                pair_of(p.bootstrap95, true),
                p.better,
                p.worse,
                p.same
            ));
        }
    }
    out.push_str(
        "\nRatios, all runs pooled, with cluster bootstrap intervals (%; retries \
         per root task as they are):\n\n\
         | mode | rollouts | UCB | tools collected | success | retries per root |\n\
         |---|---|---|---|---|---|\n",
    );
    for m in &s.modes {
        out.push_str(&format!(
            "| {} | {} | {} | {:.0} % {} | {:.0} % {} | {:.2} {} |\n",
            name(m.mode),
            budget(m.arm()),
            rule(m.arm()),
            100.0 * m.collected_share,
            percent(m.collected_interval95),
            100.0 * m.success_ratio,
            percent(m.success_interval95),
            m.retry_ratio,
            pair_of(m.retry_interval95, false),
        ));
    }
    out
}

/// `doc` with what stands between its markers replaced by `tables`; an
/// error naming what is wrong if the markers are missing, doubled or out of
/// order.
pub fn rewrite(doc: &str, tables: &str) -> Result<String, EvalError> {
    let bad = |m: &str| EvalError::Document(m.to_string());
    let begin =
        doc.find(BEGIN).ok_or_else(|| bad("no begin marker (`<!-- rae eval report: begin`)"))?;
    let end =
        doc.find(END).ok_or_else(|| bad("no end marker (`<!-- rae eval report: end -->`)"))?;
    if doc.matches(BEGIN).count() > 1 || doc.matches(END).count() > 1 {
        return Err(bad("the markers are there more than once"));
    }
    if end < begin {
        return Err(bad("the end marker comes before the begin marker"));
    }
    let head = &doc[..begin + BEGIN.len()];
    let tail = &doc[end..];
    Ok(format!("{head}\n\n{}\n{tail}", tables.trim_end()))
}

/// The generated block of a document (between its markers), if it has one.
pub fn generated(doc: &str) -> Option<&str> {
    let begin = doc.find(BEGIN)? + BEGIN.len();
    let end = doc[begin..].find(END)? + begin;
    Some(doc[begin..end].trim())
}

/// The table row of `first` in a block of tables (the first table's).
pub fn first_row(block: &str) -> Option<&str> {
    block.lines().find(|l| l.starts_with(&format!("| {} |", name(Mode::First))))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::{Arm, Plan};
    use crate::summarise::summarise;
    use crate::summarise::tests::{plan, rows};

    #[test]
    fn counts_get_separators() {
        assert_eq!(thousands(10_000), "10,000");
        assert_eq!(thousands(100), "100");
        assert_eq!(thousands(1_000_000), "1,000,000");
    }

    #[test]
    fn the_tables_lead_with_the_paired_differences_and_name_the_population() {
        let p = plan();
        let s = summarise(&p, &rows(&p), Vec::new()).expect("summary");
        let t = tables(&s);
        assert!(t.contains("over the 4 scenarios"), "{t}");
        let header = t.lines().find(|l| l.starts_with("| mode |")).expect("header");
        assert!(
            header.find("paired").expect("paired") < header.find("mean U").expect("mean"),
            "{header}"
        );
        let upom = t.lines().find(|l| l.starts_with("| upom | 100 | raw C=15 |")).expect("upom");
        assert!(upom.contains("| +1.50 [+0.58, +2.42] |"), "{upom}");
        // `first`'s row is the same whatever else ran.
        let alone = Plan::new(9, 4, 3, &[Arm::FIRST], serde_json::Value::Null).expect("plan");
        let only = summarise(&alone, &rows(&alone), Vec::new()).expect("first only");
        assert_eq!(first_row(&tables(&only)), first_row(&t));
        assert!(first_row(&t).is_some_and(|r| r.starts_with("| first (RAE alone) |  |  |  |")));
    }

    #[test]
    fn a_document_is_rewritten_between_its_markers_only() {
        let doc = format!("# Title\n\ntext\n\n{BEGIN}\nold\n{END}\n\nmore text\n");
        let new = rewrite(&doc, "| a |\n").expect("markers");
        assert_eq!(new, format!("# Title\n\ntext\n\n{BEGIN}\n\n| a |\n{END}\n\nmore text\n"));
        assert_eq!(
            rewrite(&new, "| a |\n").expect("again"),
            new,
            "rewriting twice changes nothing"
        );
        assert_eq!(generated(&new), Some("| a |"));
        assert!(rewrite("no markers", "x").is_err());
        assert!(rewrite(&format!("{END}\n{BEGIN}"), "x").is_err());
        assert!(rewrite(&format!("{BEGIN}{BEGIN}{END}"), "x").is_err());
    }
}
