//! Running a share of a plan on several threads.

use crate::error::EvalError;
use crate::plan::{Plan, RunSpec, Shard};
use crate::row::Row;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

/// What runs one run of a plan: the domain's side of an evaluation (the
/// `rae` binary has one for generated Mobipick scenarios and one for a
/// benchmark domain's problem files).
pub trait Runner: Sync {
    /// The row of the run `spec` (its wall time included).
    fn run(&self, spec: &RunSpec) -> Result<Row, EvalError>;
}

/// Run the share `shard` of `plan` on `jobs` threads with `runner`, calling
/// `progress` with (runs done, runs in the share) after each; the rows in
/// plan order.
///
/// Threads take the next run as they come free (runs differ a hundredfold
/// in length, so fixed chunks would leave cores idle); each row goes to
/// its run's slot, so the order and every simulated number are the same
/// for any number of threads. The first failure stops the share.
pub fn run_share(
    plan: &Plan,
    shard: Shard,
    jobs: usize,
    runner: &dyn Runner,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<Row>, EvalError> {
    let specs = plan.share(shard);
    let slots: Vec<Mutex<Option<Row>>> = specs.iter().map(|_| Mutex::new(None)).collect();
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let failed = AtomicBool::new(false);
    let errors: Mutex<Vec<(usize, EvalError)>> = Mutex::new(Vec::new());
    let work = || {
        while !failed.load(Ordering::Relaxed) {
            let i = next.fetch_add(1, Ordering::Relaxed);
            let Some(spec) = specs.get(i) else { break };
            // A panic in the runner fails this run rather than the thread.
            let ran = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| runner.run(spec)))
                .unwrap_or_else(|_| {
                    Err(EvalError::Run { what: spec.what(), message: "panicked".into() })
                });
            match ran {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::Arm;

    /// Rows made from the spec alone, slower for some runs than others.
    struct Arithmetic;

    impl Runner for Arithmetic {
        fn run(&self, spec: &RunSpec) -> Result<Row, EvalError> {
            let spin = (spec.seed % 7) * 20_000;
            let utility = (0..spin).fold(spec.seed as f64, |a, k| (a + k as f64).sqrt());
            Ok(Row {
                utility,
                actor_utility: utility,
                collected: 1,
                total: 2,
                roots: 1,
                acting_s: 1.0,
                ..Row::of_spec(spec)
            })
        }
    }

    struct Failing;

    impl Runner for Failing {
        fn run(&self, spec: &RunSpec) -> Result<Row, EvalError> {
            if spec.scenario == 2 {
                panic!("a runner's bug");
            }
            Arithmetic.run(spec)
        }
    }

    #[test]
    fn rows_come_in_plan_order_for_any_thread_count() {
        let plan =
            Plan::new(3, 3, 2, &[Arm::FIRST, Arm::RANDOM], serde_json::Value::Null).expect("plan");
        let strip = |rows: Vec<Row>| -> Vec<Row> {
            rows.into_iter().map(|r| Row { planning_s: 0.0, wall_s: 0.0, ..r }).collect()
        };
        let one =
            strip(run_share(&plan, Shard::ALL, 1, &Arithmetic, &|_, _| {}).expect("one thread"));
        let seen = AtomicUsize::new(0);
        let three = strip(
            run_share(&plan, Shard::ALL, 3, &Arithmetic, &|d, n| {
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

    #[test]
    fn a_runner_that_panics_fails_its_run_not_the_share() {
        let plan = Plan::new(3, 3, 2, &[Arm::FIRST], serde_json::Value::Null).expect("plan");
        let e = run_share(&plan, Shard::ALL, 2, &Failing, &|_, _| {}).expect_err("a failed run");
        assert!(e.to_string().contains("panicked") && e.to_string().contains("scenario 2"), "{e}");
    }
}
