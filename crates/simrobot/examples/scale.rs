//! The scale table of BENCHMARKS.md: decision time and memory of one
//! planner call at the first collection decision of generated labs
//! (`GeneratorSettings::sized`, calm, seeds 1 to 3: the median over the
//! three labs) of 4 to 64 tools on 3 to 32 tables.
//!
//! ```sh
//! cargo run --release -p simrobot --example scale [rollouts]
//! ```
//!
//! Time is the CPU time of the calling thread, where a one-worker call
//! plans (so a busy shared host moves it less than wall time); memory is
//! the peak of heap bytes in use during the call above what was in use
//! before it (this program counts every allocation).

use mobipick::generate::{generate, FaultRates, GeneratorSettings};
use mobipick::{Scenario, Task};
use std::alloc::{GlobalAlloc, Layout, System};
use std::error::Error;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// The system allocator, counting the bytes in use and their peak.
struct Counting;

static IN_USE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // SAFETY: the caller's contract is passed on to the system allocator.
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            let now = IN_USE.fetch_add(layout.size(), Ordering::Relaxed) + layout.size();
            PEAK.fetch_max(now, Ordering::Relaxed);
        }
        p
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: as for `alloc`.
        unsafe { System.dealloc(ptr, layout) };
        IN_USE.fetch_sub(layout.size(), Ordering::Relaxed);
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

const TOOLS: [usize; 5] = [4, 8, 16, 32, 64];
const TABLES: [usize; 4] = [3, 6, 12, 32];

/// Labs drawn per size (their median is the table's figure).
const LABS: u64 = 3;

fn lab(tools: usize, tables: usize, seed: u64) -> Result<Scenario, Box<dyn Error>> {
    let s = GeneratorSettings::sized(tools, tables)?;
    let calm = GeneratorSettings { faults: FaultRates::NONE, event_rate: 0.0, ..s };
    Ok(generate(&calm, seed)?.scenario)
}

/// CPU seconds the calling thread has used.
fn thread_cpu_s() -> f64 {
    let mut t = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: `t` is a valid timespec for clock_gettime to fill.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) };
    if rc != 0 {
        return f64::NAN;
    }
    t.tv_sec as f64 + t.tv_nsec as f64 * 1e-9
}

/// The median of `v` (sorted in place; `None` when empty).
fn median(v: &mut [f64]) -> Option<f64> {
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied()
}

fn main() -> Result<(), Box<dyn Error>> {
    let arg = |i: usize, default: u32| -> Result<u32, Box<dyn Error>> {
        match std::env::args().nth(i) {
            None => Ok(default),
            Some(a) => a.parse().map_err(|e| format!("argument {i} `{a}`: {e}").into()),
        }
    };
    let rollouts = arg(1, 1_000)?;
    println!(
        "| Tools | Tables | Decision, ms CPU | ms wall | Per rollout, µs CPU | Peak memory, MB | State, KB |"
    );
    println!("|---:|---:|---:|---:|---:|---:|---:|");
    for tables in TABLES {
        for tools in TOOLS {
            let (mut times, mut walls) = (Vec::new(), Vec::new());
            let (mut peaks, mut bytes) = (Vec::new(), Vec::new());
            for seed in 1..=LABS {
                let sc = lab(tools, tables, seed)?;
                // The decision: the first collection decision of a run whose
                // own choices plan with 10 rollouts (the run is only the way
                // there).
                let opts = simrobot::RunOptions {
                    rollouts: Some(10),
                    keep_decisions: true,
                    ..simrobot::RunOptions::default()
                };
                let run = simrobot::run(&sc, &opts)?;
                let first =
                    run.report.decisions.into_iter().find(|d| {
                        matches!(d.task, Task::CollectObjsFromTable(_)) && d.input.is_some()
                    });
                let Some(dec) = first.and_then(|d| d.input) else {
                    return Err(format!(
                        "{tools} tools on {tables} tables, lab {seed}: no collection decision"
                    )
                    .into());
                };
                let (d, u) = (sc.domain(), sc.utility());
                let s = upom::Settings { seed, ..simrobot::bench::settings_of(&sc, rollouts, 1) };
                let before = IN_USE.load(Ordering::Relaxed);
                PEAK.store(before, Ordering::Relaxed);
                let (t, cpu) = (Instant::now(), thread_cpu_s());
                upom::plan(&d, &u, &dec, &s)?;
                times.push((thread_cpu_s() - cpu) * 1e3);
                walls.push(t.elapsed().as_secs_f64() * 1e3);
                peaks.push((PEAK.load(Ordering::Relaxed) - before) as f64);
                bytes.push(dec.state.bytes() as f64);
            }
            let ms = median(&mut times).unwrap_or(f64::NAN);
            println!(
                "| {tools} | {tables} | {ms:.1} | {:.1} | {:.1} | {:.2} | {:.1} |",
                median(&mut walls).unwrap_or(f64::NAN),
                ms * 1e3 / f64::from(rollouts),
                median(&mut peaks).unwrap_or(f64::NAN) / 1e6,
                median(&mut bytes).unwrap_or(f64::NAN) / 1e3
            );
        }
    }
    println!(
        "\nA state: {} bytes, and {} per object, 4 per object and table, {} per table.",
        std::mem::size_of::<mobipick::State>(),
        std::mem::size_of::<mobipick::Belief>(),
        std::mem::size_of::<mobipick::ObjSet>() + 8
    );
    Ok(())
}
