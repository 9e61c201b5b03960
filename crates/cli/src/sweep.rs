//! Many seeds of one scenario, run in parallel, summarised as rates.

use anyhow::{anyhow, Result};
use mobipick::Scenario;
use simrobot::{RunOptions, TrialResult};

/// Run seeds `1..=seeds` of `sc` on `jobs` threads; results in seed order.
pub fn run(sc: &Scenario, base: &RunOptions, seeds: u64, jobs: usize) -> Result<Vec<TrialResult>> {
    over_seeds(seeds, jobs, |seed| {
        let opts = RunOptions { seed: Some(seed), ..base.clone() };
        simrobot::run(sc, &opts).map(|r| r.result).map_err(|e| anyhow!("seed {seed}: {e}"))
    })
}

/// `run(seed)` for seeds `1..=seeds` on `jobs` threads; results in seed order.
pub fn over_seeds<T: Send>(
    seeds: u64,
    jobs: usize,
    run: impl Fn(u64) -> Result<T> + Sync,
) -> Result<Vec<T>> {
    let all: Vec<u64> = (1..=seeds).collect();
    let chunks: Vec<&[u64]> = all.chunks(all.len().div_ceil(jobs).max(1)).collect();
    let run = &run;
    let parts: Vec<Result<Vec<T>>> = std::thread::scope(|scope| {
        let handles: Vec<_> = chunks
            .iter()
            .map(|chunk| scope.spawn(move || chunk.iter().map(|&seed| run(seed)).collect()))
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().unwrap_or_else(|_| Err(anyhow!("a sweep thread panicked"))))
            .collect()
    });
    let mut out = Vec::new();
    for p in parts {
        out.extend(p?);
    }
    Ok(out)
}

/// The column names of [`line`].
pub fn header() -> String {
    format!(
        "{:<6} {:>6} {:>9} {:>6} {:>9} {:>9} {:>9} {:>10} {:>9}  {}",
        "trial",
        "seeds",
        "mean U",
        "se U",
        "mean objs",
        "all objs",
        "box used",
        "mean act s",
        "plan s",
        "first table"
    )
}

/// The standard error of the mean of `xs` (0 for fewer than two).
pub fn standard_error(xs: impl Iterator<Item = f64> + Clone) -> f64 {
    let n = xs.clone().count() as f64;
    if n < 2.0 {
        return 0.0;
    }
    let mean = xs.clone().sum::<f64>() / n;
    let var = xs.map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (var / n).sqrt()
}

/// One summary line: means and rates over the seeds.
pub fn line(sc: &Scenario, rows: &[TrialResult]) -> String {
    let n = rows.len().max(1) as f64;
    let mean = |f: &dyn Fn(&TrialResult) -> f64| rows.iter().map(f).sum::<f64>() / n;
    let rate =
        |f: &dyn Fn(&TrialResult) -> bool| 100.0 * rows.iter().filter(|r| f(r)).count() as f64 / n;
    let mut tables: Vec<(String, usize)> = Vec::new();
    for r in rows {
        let name = r.first_table.clone().unwrap_or_else(|| "-".into());
        match tables.iter_mut().find(|(t, _)| *t == name) {
            Some(e) => e.1 += 1,
            None => tables.push((name, 1)),
        }
    }
    tables.sort_by_key(|t| std::cmp::Reverse(t.1));
    let first: Vec<String> =
        tables.iter().map(|(t, c)| format!("{t} {:.0}%", 100.0 * *c as f64 / n)).collect();
    format!(
        "{:<6} {:>6} {:>9.2} {:>6.2} {:>9.2} {:>8.0}% {:>8.0}% {:>10.0} {:>9.3}  {}",
        sc.trial,
        rows.len(),
        mean(&|r| r.utility),
        standard_error(rows.iter().map(|r| r.utility)),
        mean(&|r| r.collected as f64),
        rate(&|r| r.collected == r.total),
        rate(&|r| r.box_used),
        mean(&|r| r.acting_s),
        mean(&|r| r.planning_s),
        first.join(", ")
    )
}
