//! The driver: cases from the generators, each run on a worker thread
//! under `catch_unwind` and a watchdog (a case past the hang limit is a
//! hang: reported, its worker abandoned and replaced), judged, and
//! counted by kind, class and the stage that rejected it.

use crate::bases::Base;
use crate::case::{Case, Generator};
use crate::class::{Class, Kind, Stage};
use crate::judge::{judge, Failure};
use crate::target::{check, Outcome};
use mobipick::Scenario;
use std::collections::BTreeMap;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc::{channel, Receiver, RecvTimeoutError, Sender};
use std::sync::{Arc, Once};
use std::time::{Duration, Instant};

/// How to run.
#[derive(Clone, Debug)]
pub struct Config {
    /// Cases in all (split evenly over the kinds).
    pub cases: usize,
    /// Seed of the generators.
    pub seed: u64,
    /// Worker threads.
    pub jobs: usize,
    /// A case running longer than this is a hang.
    pub hang_after: Duration,
    /// Which kinds.
    pub kinds: Vec<Kind>,
}

impl Default for Config {
    fn default() -> Self {
        Config {
            cases: 10_000,
            seed: 7,
            jobs: 2,
            hang_after: Duration::from_secs(5),
            kinds: Kind::ALL.to_vec(),
        }
    }
}

/// The first case of a group of failures (same kind, class, failure,
/// field pattern and error type), and how many the group holds.
#[derive(Clone, Debug)]
pub struct FailureGroup {
    /// Cases in the group.
    pub count: usize,
    /// The index of its first case.
    pub first: usize,
    /// The first case.
    pub case: Case,
    /// What happened to it.
    pub detail: String,
}

/// The key of a failure group.
pub type GroupKey = (Kind, Class, Failure, String, String);

/// Everything a run counted.
#[derive(Debug, Default)]
pub struct Report {
    /// Cases run.
    pub cases: usize,
    /// Cases by kind, class and the stage that rejected them.
    pub stages: BTreeMap<(Kind, Class, Stage), usize>,
    /// Rejections by kind, stage and error type.
    pub errors: BTreeMap<(Kind, Stage, String), usize>,
    /// Cases that had to be rejected, by kind and class: (cases, rejected).
    pub must_reject: BTreeMap<(Kind, Class), (usize, usize)>,
    /// Failures, grouped.
    pub failures: BTreeMap<GroupKey, FailureGroup>,
    /// Wall time of the run (without building the bases).
    pub elapsed: Duration,
    /// The slowest case: its time and what it was.
    pub slowest: Option<(Duration, String)>,
}

impl Report {
    /// Cases of `kind` (all kinds if `None`) that passed parsing.
    pub fn past_parsing(&self, kind: Option<Kind>) -> (usize, usize) {
        let mut past = 0;
        let mut all = 0;
        for (&(k, _, stage), &n) in &self.stages {
            if kind.is_none_or(|x| x == k) {
                all += n;
                if stage != Stage::Parse {
                    past += n;
                }
            }
        }
        (past, all)
    }

    /// Cases of `kind` and `class`.
    pub fn generated(&self, kind: Kind, class: Class) -> usize {
        Stage::ALL.iter().map(|&s| self.stages.get(&(kind, class, s)).copied().unwrap_or(0)).sum()
    }

    /// Failures in all, by failure kind.
    pub fn failure_counts(&self) -> BTreeMap<Failure, usize> {
        let mut out = BTreeMap::new();
        for ((_, _, f, _, _), g) in &self.failures {
            *out.entry(*f).or_insert(0) += g.count;
        }
        out
    }

    fn record(&mut self, idx: usize, case: &Case, out: Result<Outcome, String>, took: Duration) {
        self.cases += 1;
        if self.slowest.as_ref().is_none_or(|(d, _)| took > *d) {
            self.slowest = Some((took, format!("{} {}: {}", case.kind, case.base, case.what)));
        }
        let (stage, failures, error_kind) = match out {
            Err(panic) => (Stage::Run, vec![(Failure::Panic, panic)], "panic".to_string()),
            Ok(o) => (o.stage, judge(case, &o), o.error_kind.clone()),
        };
        *self.stages.entry((case.kind, case.class, stage)).or_insert(0) += 1;
        if stage != Stage::Accepted {
            *self.errors.entry((case.kind, stage, error_kind.clone())).or_insert(0) += 1;
        }
        if case.must_reject {
            let e = self.must_reject.entry((case.kind, case.class)).or_insert((0, 0));
            e.0 += 1;
            e.1 += usize::from(stage != Stage::Accepted);
        }
        for (f, detail) in failures {
            self.fail(idx, case, f, detail, &error_kind);
        }
    }

    fn fail(&mut self, idx: usize, case: &Case, f: Failure, detail: String, error_kind: &str) {
        let mut pattern =
            case.field.as_deref().map(mobipick::ranges::pattern_of).unwrap_or_default();
        // Payload failures all have one cause (payloads are not decoded):
        // one group per payload and class.
        if case.payload && f == Failure::WronglyAccepted {
            pattern = format!("{} (payload)", pattern.split(['.', '[']).next().unwrap_or(""));
        }
        let key = (case.kind, case.class, f, pattern, error_kind.to_string());
        let g = self.failures.entry(key).or_insert_with(|| FailureGroup {
            count: 0,
            first: idx,
            case: case.clone(),
            detail: detail.clone(),
        });
        g.count += 1;
        // Keep the case whose mutated line comes first (a log cut short
        // after it makes a small regression file), then the first drawn.
        let rank = |c: &Case, i: usize| (c.line.unwrap_or(0), i);
        if rank(case, idx) < rank(&g.case, g.first) {
            g.first = idx;
            g.case = case.clone();
            g.detail = detail;
        }
    }
}

/// Panics while a driver runs are recorded, not printed (a case may panic
/// thousands of times); others go to the hook that was there before.
static QUIET: AtomicUsize = AtomicUsize::new(0);
static HOOK: Once = Once::new();

thread_local! {
    static LAST_PANIC: std::cell::RefCell<Option<String>> = const { std::cell::RefCell::new(None) };
}

fn install_hook() {
    HOOK.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if QUIET.load(Ordering::SeqCst) == 0 {
                return previous(info);
            }
            let message = info
                .payload()
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| info.payload().downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "a panic without a message".into());
            let at = info
                .location()
                .map(|l| format!(" at {}:{}", l.file(), l.line()))
                .unwrap_or_default();
            LAST_PANIC.with(|p| *p.borrow_mut() = Some(format!("{message}{at}")));
        }));
    });
}

/// Run `f` with panics recorded, not printed.
pub fn quietly<T>(f: impl FnOnce() -> T) -> T {
    install_hook();
    QUIET.fetch_add(1, Ordering::SeqCst);
    let out = f();
    QUIET.fetch_sub(1, Ordering::SeqCst);
    out
}

/// One case for a worker: its index, the case, its scenario.
type Job = (usize, Arc<Case>, Arc<Scenario>);
/// A worker's answer: which worker, which case, how it went, how long.
type Done = (usize, usize, Result<Outcome, String>, Duration);

/// Run `f` under `catch_unwind`; a panic becomes its message and place
/// (recorded by the hook while [`quietly`] or a run is on).
pub fn guarded<T>(f: impl FnOnce() -> T) -> Result<T, String> {
    LAST_PANIC.with(|p| p.borrow_mut().take());
    catch_unwind(AssertUnwindSafe(f))
        .map_err(|_| LAST_PANIC.with(|p| p.borrow_mut().take()).unwrap_or_else(|| "a panic".into()))
}

/// Run one case under `catch_unwind`; a panic becomes its message.
pub fn run_case(
    case: &Case,
    scenario: &Scenario,
    scratch: &std::path::Path,
) -> Result<Outcome, String> {
    guarded(|| check(case.kind, scenario, &case.base, &case.input, scratch))
}

/// What a worker runs for each case (the program, or a stand-in in tests).
type Runner = fn(&Case, &Scenario, &std::path::Path) -> Result<Outcome, String>;

fn spawn_worker(id: usize, done: Sender<Done>, scratch: PathBuf, runner: Runner) -> Sender<Job> {
    let (tx, rx): (Sender<Job>, Receiver<Job>) = channel();
    std::thread::Builder::new()
        .name(format!("rae-fuzz-{id}"))
        .spawn(move || {
            for (idx, case, scenario) in rx {
                let start = Instant::now();
                let out = runner(&case, &scenario, &scratch);
                if done.send((id, idx, out, start.elapsed())).is_err() {
                    break;
                }
            }
        })
        .expect("a worker thread can be started (the harness needs at least one)");
    tx
}

/// Hangs after which the run stops (each leaves a thread running).
const MAX_HANGS: usize = 3;

/// Run `config.cases` cases over `bases` (grouped by kind).
pub fn run(bases: &BTreeMap<Kind, Vec<Base>>, config: &Config) -> Report {
    run_with(bases, config, run_case)
}

fn run_with(bases: &BTreeMap<Kind, Vec<Base>>, config: &Config, runner: Runner) -> Report {
    install_hook();
    QUIET.fetch_add(1, Ordering::SeqCst);
    let started = Instant::now();
    let scratch =
        std::env::temp_dir().join(format!("rae-fuzz-{}-{}", std::process::id(), config.seed));
    let kinds: Vec<Kind> = config.kinds.iter().copied().filter(|k| bases.contains_key(k)).collect();
    let mut gens: Vec<(Generator<'_>, &[Base])> = kinds
        .iter()
        .map(|k| (Generator::new(*k, &bases[k], config.seed), bases[k].as_slice()))
        .collect();
    let (done_tx, done_rx) = channel::<Done>();
    let jobs = config.jobs.max(1);
    let mut workers: Vec<Sender<Job>> =
        (0..jobs).map(|i| spawn_worker(i, done_tx.clone(), scratch.clone(), runner)).collect();
    let mut busy: Vec<Option<(usize, Arc<Case>, Instant)>> = vec![None; jobs];
    let mut report = Report::default();
    let mut next = 0usize;
    let mut hangs = 0usize;
    let total = if gens.is_empty() { 0 } else { config.cases };
    while next < total || busy.iter().any(Option::is_some) {
        for w in 0..jobs {
            if busy[w].is_none() && next < total && hangs < MAX_HANGS {
                let (generator, kind_bases) = &mut gens[next % kinds.len()];
                let case = Arc::new(generator.next_case());
                let scenario = kind_bases
                    .iter()
                    .find(|b| b.name == case.base)
                    .map(|b| b.scenario.clone())
                    .expect("a case comes from one of the bases");
                busy[w] = Some((next, case.clone(), Instant::now()));
                // A worker that is gone shows up below as a hang.
                let _ = workers[w].send((next, case, scenario));
                next += 1;
            }
        }
        if busy.iter().all(Option::is_none) {
            break;
        }
        let oldest = busy.iter().flatten().map(|(_, _, t)| *t).min().unwrap_or_else(Instant::now);
        let wait = config.hang_after.saturating_sub(oldest.elapsed()).max(Duration::from_millis(1));
        match done_rx.recv_timeout(wait) {
            Ok((w, idx, out, took)) => {
                if let Some((i, case, _)) = busy[w].take() {
                    debug_assert_eq!(i, idx);
                    report.record(idx, &case, out, took);
                }
            }
            Err(RecvTimeoutError::Timeout) => {
                for (w, slot) in busy.iter_mut().enumerate() {
                    let hung =
                        slot.as_ref().is_some_and(|(_, _, t)| t.elapsed() >= config.hang_after);
                    if let (true, Some((idx, case, t))) = (hung, slot.take()) {
                        hangs += 1;
                        let took = t.elapsed();
                        report.cases += 1;
                        *report.stages.entry((case.kind, case.class, Stage::Run)).or_insert(0) += 1;
                        let detail = format!("still running after {:.1} s", took.as_secs_f64());
                        report.fail(idx, &case, Failure::Hang, detail, "hang");
                        // The hung thread cannot be stopped: leave it, start another.
                        workers[w] =
                            spawn_worker(jobs + hangs, done_tx.clone(), scratch.clone(), runner);
                    }
                }
            }
            Err(RecvTimeoutError::Disconnected) => break,
        }
    }
    drop(workers);
    QUIET.fetch_sub(1, Ordering::SeqCst);
    let _ = std::fs::remove_dir_all(&scratch);
    report.elapsed = started.elapsed();
    report
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Both tests swap the process's panic hook and its quiet count: one at a time.
    static SERIAL: std::sync::Mutex<()> = std::sync::Mutex::new(());

    #[test]
    fn a_panic_is_caught_with_its_message_and_place() {
        let _one = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
        let out: Result<(), String> = quietly(|| guarded(|| panic!("index out of bounds: {}", 17)));
        let message = out.expect_err("the panic is caught");
        assert!(message.starts_with("index out of bounds: 17 at "), "{message}");
        assert!(message.contains("driver.rs"), "{message}");
        assert_eq!(quietly(|| guarded(|| 3)), Ok(3));
    }

    /// Every third case hangs (for longer than the limit), every other panics.
    fn flaky(case: &Case, sc: &Scenario, dir: &std::path::Path) -> Result<Outcome, String> {
        match case.input.len() % 3 {
            0 => std::thread::sleep(Duration::from_millis(6_000)),
            1 => return guarded(|| panic!("boom")),
            _ => {}
        }
        run_case(case, sc, dir)
    }

    // Timing-dependent (a "hang" is a case past 2 s of wall time), and
    // seen to fail now and then when the whole suite loads both cores: run
    // it by hand with `cargo test -p rae-fuzz -- --ignored`.
    #[test]
    #[ignore = "wall-clock timing; run by hand"]
    fn hangs_and_panics_are_counted_and_the_run_goes_on() {
        let _one = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
        let root = crate::bases::workspace_root();
        let bases = crate::load_bases(&root, &[Kind::Scenario]).expect("the scenarios load");
        let config = Config {
            cases: 12,
            // Far above a real case's time even on a loaded machine, far
            // below the sleep of a "hanging" one.
            hang_after: Duration::from_millis(2_000),
            kinds: vec![Kind::Scenario],
            ..Config::default()
        };
        let r = run_with(&bases, &config, flaky);
        let counts = r.failure_counts();
        let hangs = counts.get(&Failure::Hang).copied().unwrap_or(0);
        assert!((1..=MAX_HANGS).contains(&hangs), "{counts:?}");
        assert!(counts.get(&Failure::Panic).copied().unwrap_or(0) > 0, "{counts:?}");
        assert!(r.cases > hangs, "the run went on after a hang: {} cases", r.cases);
    }
}
