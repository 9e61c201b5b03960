//! With `--log`, memory must not grow with the rollouts: trial 1.1 at
//! 50,000 rollouts per decision must peak within 50 MB of the same run at
//! 5,000 (the figure is 200,000 against 20,000; that case is the
//! documented command in the README, measured by hand), and logging may
//! add no more than fixed buffers to the same run without a log (holding
//! the 450,000 rollouts, even at 32 bytes each, would add 14 MB). Reading
//! the log back into a heatmap streams too. Peak resident memory is the
//! child's `ru_maxrss`, from `wait4`.

#![cfg(target_os = "linux")]

use std::fs::File;
use std::os::raw::{c_int, c_long};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// The allowed growth from 5,000 to 50,000 rollouts per decision, bytes.
const LIMIT: i64 = 50 << 20;
/// What logging may add to a run, bytes (measured: 2.5 MB).
const LOGGING: i64 = 6 << 20;

/// `struct rusage` of Linux: two `struct timeval` (two longs each), then
/// fourteen longs, the first of which is the peak resident set in KiB.
#[repr(C)]
#[derive(Default)]
struct Rusage {
    utime: [c_long; 2],
    stime: [c_long; 2],
    maxrss: c_long,
    rest: [c_long; 13],
}

extern "C" {
    // From the C library the standard library links on Linux.
    fn wait4(pid: c_int, status: *mut c_int, options: c_int, rusage: *mut Rusage) -> c_int;
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("logs-memory");
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir.join(format!("{}-{name}", std::process::id()))
}

/// Run `rae` with `args`; its peak resident memory, bytes.
#[allow(clippy::zombie_processes)] // reaped by `wait4`, not `Child::wait`
fn peak_rss(args: &[&str]) -> i64 {
    let err = scratch("stderr.txt");
    let child = Command::new(env!("CARGO_BIN_EXE_rae"))
        .current_dir(root())
        .args(args)
        .stdout(Stdio::null())
        .stderr(File::create(&err).expect("a file for stderr"))
        .spawn()
        .expect("the rae binary starts");
    let pid = c_int::try_from(child.id()).expect("a pid fits a C int");
    let mut status: c_int = 0;
    let mut usage = Rusage::default();
    // SAFETY: `status` and `usage` are valid for writes and `usage` has the
    // layout of Linux's `struct rusage`; the child is ours and not yet reaped
    // (std's `Child` only reaps in `wait`, which is not called).
    let got = unsafe { wait4(pid, &mut status, 0, &mut usage) };
    assert_eq!(got, pid, "wait4: {}", std::io::Error::last_os_error());
    let stderr = std::fs::read_to_string(&err).unwrap_or_default();
    assert_eq!(status, 0, "rae {args:?} failed (status {status:#x}): {stderr}");
    #[allow(clippy::useless_conversion)] // `c_long` is 32 bits on some targets
    let kib = i64::from(usage.maxrss);
    kib * 1024
}

/// The `rollouts` count of a log's trailer, read line by line.
fn logged_rollouts(log: &Path) -> usize {
    let mut last = None;
    for item in runlog::open_jsonl(log).expect("the log opens") {
        last = Some(item.expect("the log reads back").1);
    }
    match last.map(|l| l.event) {
        Some(runlog::Event::RunEnded { rollouts, .. }) => rollouts,
        other => panic!("no trailer: {other:?}"),
    }
}

#[test]
fn memory_does_not_grow_with_logged_rollouts() {
    let mut peaks = Vec::new();
    for rollouts in [5_000usize, 50_000] {
        let log = scratch(&format!("run-{rollouts}.jsonl"));
        let png = scratch(&format!("heat-{rollouts}.png"));
        let (log_s, png_s) = (log.to_str().expect("utf-8"), png.to_str().expect("utf-8"));
        let n = rollouts.to_string();
        let scenario = "scenarios/1.1-box-used.toml";
        let run = peak_rss(&["run", scenario, "--rollouts", &n, "--json", "--log", log_s]);
        let logged = logged_rollouts(&log);
        assert!(logged >= 3 * rollouts, "{logged} rollouts logged at {rollouts} per decision");
        let plot = peak_rss(&["plot", "heatmap", log_s, "--out", png_s]);
        std::fs::remove_file(&log).expect("the log is removed");
        std::fs::remove_file(&png).expect("the figure was written");
        peaks.push((rollouts, logged, run, plot));
    }
    let [(few, _, run_few, plot_few), (many, logged, run_many, plot_many)] = peaks[..] else {
        unreachable!("two runs")
    };
    let n = many.to_string();
    let unlogged = peak_rss(&["run", "scenarios/1.1-box-used.toml", "--rollouts", &n, "--json"]);
    let mb = |b: i64| b as f64 / f64::from(1u32 << 20);
    eprintln!(
        "peak RSS: run {:.1} MB at {few}, {:.1} MB at {many} ({logged} rollouts logged), \
         {:.1} MB at {many} without a log; heatmap {:.1} MB, {:.1} MB",
        mb(run_few),
        mb(run_many),
        mb(unlogged),
        mb(plot_few),
        mb(plot_many)
    );
    assert!(
        run_many - unlogged < LOGGING,
        "rae run --log: {:.1} MB, {:.1} MB without the log",
        mb(run_many),
        mb(unlogged)
    );
    assert!(
        run_many - run_few < LIMIT,
        "rae run --log: {:.1} MB at {many} rollouts, {:.1} MB at {few}",
        mb(run_many),
        mb(run_few)
    );
    assert!(
        plot_many - plot_few < LIMIT,
        "rae plot heatmap: {:.1} MB for the {many}-rollout log, {:.1} MB for {few}",
        mb(plot_many),
        mb(plot_few)
    );
}
