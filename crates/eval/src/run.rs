//! Running a share of a plan on several threads.

use crate::error::EvalError;
use crate::plan::{Plan, RunSpec, Shard};
use crate::row::Row;
use mobipick::Scenario;
use std::collections::BTreeMap;
use std::panic::AssertUnwindSafe;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

/// Run the share `shard` of `plan` on `jobs` threads, calling `progress`
/// with (runs done, runs in the share) after each; the rows in plan order.
///
/// Threads take the next run as they come free (runs differ a hundredfold
/// in length, so fixed chunks would leave cores idle); each row goes to
/// its run's slot, so the order and every simulated number are the same
/// for any number of threads. The first failure stops the share.
pub fn run_share(
    plan: &Plan,
    shard: Shard,
    jobs: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<Row>, EvalError> {
    let specs = plan.share(shard);
    let scenarios = generate(plan, &specs)?;
    let slots: Vec<Mutex<Option<Row>>> = specs.iter().map(|_| Mutex::new(None)).collect();
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let failed = AtomicBool::new(false);
    let errors: Mutex<Vec<(usize, EvalError)>> = Mutex::new(Vec::new());
    let work = || {
        while !failed.load(Ordering::Relaxed) {
            let i = next.fetch_add(1, Ordering::Relaxed);
            let Some(spec) = specs.get(i) else { break };
            match run_one(spec, &scenarios[&spec.scenario]) {
                Ok(row) => {
                    *slots[i].lock().unwrap_or_else(|p| p.into_inner()) = Some(row);
                    progress(done.fetch_add(1, Ordering::Relaxed) + 1, specs.len());
                }
                Err(e) => {
                    failed.store(true, Ordering::Relaxed);
                    errors.lock().unwrap_or_else(|p| p.into_inner()).push((i, e));
                }
            }
        }
    };
    let threads = jobs.clamp(1, specs.len().max(1));
    std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads).map(|_| scope.spawn(work)).collect();
        for h in handles {
            if h.join().is_err() {
                failed.store(true, Ordering::Relaxed);
                errors.lock().unwrap_or_else(|p| p.into_inner()).push((
                    usize::MAX,
                    EvalError::Run {
                        what: "of an evaluation thread".into(),
                        message: "it panicked".into(),
                    },
                ));
            }
        }
    });
    let mut errors = errors.into_inner().unwrap_or_else(|p| p.into_inner());
    // Report the earliest failing run in plan order, whichever thread met it first.
    errors.sort_by_key(|(i, _)| *i);
    if let Some((_, e)) = errors.into_iter().next() {
        return Err(e);
    }
    slots
        .into_iter()
        .zip(&specs)
        .map(|(slot, spec)| {
            slot.into_inner().unwrap_or_else(|p| p.into_inner()).ok_or_else(|| EvalError::Run {
                what: spec.what(),
                message: "no row was produced".into(),
            })
        })
        .collect()
}

/// The scenarios the share needs, by index.
fn generate(plan: &Plan, specs: &[RunSpec]) -> Result<BTreeMap<usize, Scenario>, EvalError> {
    let mut out = BTreeMap::new();
    for spec in specs {
        if out.contains_key(&spec.scenario) {
            continue;
        }
        let g = mobipick::generate::generate(&plan.generator, spec.scenario_seed).map_err(
            |source| EvalError::Generate { index: spec.scenario, seed: spec.scenario_seed, source },
        )?;
        out.insert(spec.scenario, g.scenario);
    }
    Ok(out)
}

fn run_one(spec: &RunSpec, sc: &Scenario) -> Result<Row, EvalError> {
    let opts = spec.arm.options(spec.seed);
    // The UCB rule is a scenario setting (run options do not carry it):
    // the arm's goes into a copy of the scenario.
    let planned;
    let sc = if spec.arm.rule().is_some() {
        let mut copy = sc.clone();
        copy.planner = spec.arm.planner(&sc.planner);
        planned = copy;
        &planned
    } else {
        sc
    };
    let started = Instant::now();
    // Domain code that panics is caught by the actor; a panic here would be
    // a bug of the simulator, and it fails this run rather than the thread.
    let run = std::panic::catch_unwind(AssertUnwindSafe(|| simrobot::run(sc, &opts)))
        .map_err(|_| EvalError::Run { what: spec.what(), message: "panicked".into() })?
        .map_err(|e| EvalError::Run { what: spec.what(), message: e.to_string() })?;
    Ok(Row::of(spec, &run, started.elapsed().as_secs_f64()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::Arm;
    use mobipick::generate::GeneratorSettings;

    #[test]
    fn rows_come_in_plan_order_for_any_thread_count() {
        let plan = Plan::new(3, 3, 2, &[Arm::FIRST, Arm::RANDOM], GeneratorSettings::default())
            .expect("plan");
        let strip = |rows: Vec<Row>| -> Vec<Row> {
            rows.into_iter().map(|r| Row { planning_s: 0.0, wall_s: 0.0, ..r }).collect()
        };
        let one = strip(run_share(&plan, Shard::ALL, 1, &|_, _| {}).expect("one thread"));
        let seen = AtomicUsize::new(0);
        let three = strip(
            run_share(&plan, Shard::ALL, 3, &|d, n| {
                assert!(d <= n);
                seen.fetch_add(1, Ordering::Relaxed);
            })
            .expect("three threads"),
        );
        assert_eq!(one, three);
        assert_eq!(seen.into_inner(), plan.len());
        let keys: Vec<_> = one.iter().map(Row::key).collect();
        let mut sorted = keys.clone();
        sorted.sort();
        assert_eq!(keys, sorted, "plan order is the summing order");
        assert!(one.iter().all(|r| r.roots == 1 && r.total > 0));
    }
}
