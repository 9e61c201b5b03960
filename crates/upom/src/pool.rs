//! The planner's workers: the calling thread is worker 0, and the others
//! are persistent threads, one pool per count, made on first use and kept
//! for the process, so that a call with several workers never pays for
//! starting threads; and the rule that small calls plan on one thread,
//! where handing work to a pool costs more than it saves.

use rayon::{ThreadPool, ThreadPoolBuilder};
use std::sync::{Arc, Mutex, OnceLock};

/// Below this many rollouts per worker a call runs as one worker (on the
/// calling thread): waking a pool thread and merging trees then costs more
/// than the parallel rollouts save (measured in BENCHMARKS.md, "Workers").
pub const MIN_ROLLOUTS_PER_WORKER: u32 = 50;

/// The workers a call with `workers` and a budget of `rollouts` runs.
pub fn effective_workers(workers: usize, rollouts: Option<u32>) -> usize {
    match rollouts {
        // Never more workers than rollouts: an idle worker would see no candidate.
        Some(n) if n / (workers.max(1) as u32) < MIN_ROLLOUTS_PER_WORKER => 1,
        Some(n) => workers.min(n as usize),
        None => workers,
    }
}

/// The pool of `workers` threads (made once): a call with `workers + 1`
/// workers runs its first on the calling thread.
pub(crate) fn pool(workers: usize) -> Result<Arc<ThreadPool>, String> {
    static POOLS: OnceLock<Mutex<Vec<Option<Arc<ThreadPool>>>>> = OnceLock::new();
    let pools = POOLS.get_or_init(|| Mutex::new(Vec::new()));
    // A panic while holding the lock leaves a list of pools still usable.
    let mut pools = pools.lock().unwrap_or_else(|e| e.into_inner());
    if pools.len() <= workers {
        pools.resize(workers + 1, None);
    }
    if let Some(p) = &pools[workers] {
        return Ok(p.clone());
    }
    let made = ThreadPoolBuilder::new()
        .num_threads(workers)
        .thread_name(|w| format!("upom-worker-{}", w + 1))
        .build()
        .map_err(|e| format!("cannot start the worker threads: {e}"))?;
    let made = Arc::new(made);
    pools[workers] = Some(made.clone());
    Ok(made)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_calls_run_as_one_worker() {
        assert_eq!(effective_workers(2, Some(10)), 1);
        assert_eq!(effective_workers(2, Some(2 * MIN_ROLLOUTS_PER_WORKER - 1)), 1);
        assert_eq!(effective_workers(2, Some(2 * MIN_ROLLOUTS_PER_WORKER)), 2);
        assert_eq!(effective_workers(4, Some(10_000)), 4);
        assert_eq!(effective_workers(3, None), 3, "a deadline call uses every worker");
        assert_eq!(effective_workers(1, Some(1)), 1);
    }

    #[test]
    fn a_pool_is_made_once_per_worker_count() {
        let (a, b) = (pool(2).expect("a pool"), pool(2).expect("a pool"));
        assert!(Arc::ptr_eq(&a, &b));
        assert_eq!(a.current_num_threads(), 2);
        assert!(!Arc::ptr_eq(&a, &pool(3).expect("a pool")));
    }
}
