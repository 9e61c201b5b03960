//! A test kit for domain authors: drive a domain's methods through many
//! random choices and command outcomes, and check the two contracts the
//! engine relies on but cannot see at compile time.
//!
//! - **Replay.** The planner and the actor re-run bodies from the start of
//!   a root task, answering every call from the record. A body must do the
//!   same given the same answers: no hidden state (globals, counters,
//!   clocks, I/O, a random generator of its own). Each run is recorded and
//!   replayed; a body that does something else on replay is named.
//! - **`task_class`.** Tasks of one class must be refined by the same
//!   methods; every task the runs meet is checked against the others of
//!   its class, and a method that refines one but not the other is named.
//!
//! Both run the domain's models only. A simulated world that forgets to
//! report an effect the model gives (the robot's new position, say) passes
//! them: `rae::check_world` runs the methods on the world and names such
//! fields (it lives in `rae`, which knows worlds; this crate does not).
//!
//! ```
//! # use opmodel::{Context, Domain, Method, Outcome, Rng, Sampled};
//! # #[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
//! # enum Task { Go }
//! # struct D { m: Vec<Method<D>> }
//! # impl Domain for D {
//! #     type State = u8; type Task = Task; type Command = u8; type Params = ();
//! #     type Observation = u8;
//! #     fn methods(&self) -> &[Method<D>] { &self.m }
//! #     fn model(&self, _: &u8, _: &mut u8, r: &mut Rng) -> Sampled {
//! #         if r.chance(0.5) { Sampled::success(1.0) } else { Sampled::failure(1.0) }
//! #     }
//! #     fn observe(&self, _: &mut u8, _: &u8) {}
//! # }
//! # fn go(cx: &mut dyn Context<D>, _: &Task, _: &()) -> Outcome { cx.command(1) }
//! let d = D { m: vec![Method::new("go", |_| true, go)] };
//! let u = opmodel::Utility::success_ratio();
//! let checked = opmodel::testkit::check_domain(&d, &u, &[(Task::Go, 0)], 50, 7).unwrap();
//! assert_eq!(checked.runs, 50);
//! ```

use crate::domain::{Domain, Instance};
use crate::live::{AbortKind, Ended, Executed, Frontier, Live};
use crate::record::{Entry, Record};
use crate::rng::Rng;
use crate::runner::Runner;
use crate::time::Seconds;
use crate::utility::Utility;
use std::fmt;

/// A contract a domain broke, naming the method.
#[derive(Clone, Debug, PartialEq)]
pub enum ContractBreak {
    /// A body did something else when replayed with the same answers.
    Replay {
        /// The method whose body diverged.
        method: String,
        /// The last body that ran before it (whose hidden state may have
        /// changed what the diverging one read), if any.
        previous: Option<String>,
        /// The root task and the run (seed) that showed it.
        root: String,
        /// What the record held and what the body did instead.
        detail: String,
    },
    /// Two tasks of one class are refined by different methods.
    TaskClass {
        /// The method that refines one of them and not the other.
        method: String,
        /// The class.
        class: u16,
        /// The task it refines.
        refines: String,
        /// The task of the same class it does not refine.
        not: String,
    },
}

impl fmt::Display for ContractBreak {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ContractBreak::Replay { method, root, detail, .. } => write!(
                f,
                "method `{method}` breaks the replay contract (root {root}): {detail}; a body \
                 must do the same given the same answers (no globals, clocks, I/O or random \
                 generator of its own)"
            ),
            ContractBreak::TaskClass { method, class, refines, not } => write!(
                f,
                "task_class {class} breaks its contract: method `{method}` refines {refines} \
                 but not {not}, of the same class"
            ),
        }
    }
}

impl std::error::Error for ContractBreak {}

/// What the checks covered.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Checked {
    /// Runs made (each recorded and replayed).
    pub runs: usize,
    /// Record entries replayed over all runs.
    pub entries: usize,
    /// Distinct tasks checked against their class.
    pub tasks: usize,
}

/// Random choices and command outcomes from the domain's models.
struct Random {
    rng: Rng,
    retries: bool,
}

impl<D: Domain> Live<D> for Random {
    fn retries_failures(&self) -> bool {
        self.retries
    }

    fn choose(&mut self, _: &D::Task, c: &[Instance<D>], _: &D::State) -> Result<usize, AbortKind> {
        Ok(self.rng.below(c.len()))
    }

    fn command(
        &mut self,
        domain: &D,
        command: &D::Command,
        state: &mut D::State,
    ) -> Result<Executed, AbortKind> {
        let s = domain.model(command, state, &mut self.rng);
        Ok(Executed { ok: s.ok, cost: s.cost, label: s.label })
    }
}

/// Context calls one run may make (a body that loops is stopped, not hung).
const STEPS: u64 = 200_000;

/// Run each `(root task, state)` `runs` times with random choices and
/// outcomes (half the runs retrying failed instances as the actor does),
/// replay every run against its record, and check `task_class` on every
/// task met; the first break, by name.
pub fn check_domain<D: Domain>(
    domain: &D,
    utility: &Utility,
    roots: &[(D::Task, D::State)],
    runs: usize,
    seed: u64,
) -> Result<Checked, ContractBreak> {
    let mut checked = Checked::default();
    let mut tasks: Vec<D::Task> = Vec::new();
    for (r, (root, state)) in roots.iter().enumerate() {
        for run in 0..runs {
            let stream = (r * runs + run) as u64;
            let live = Random { rng: Rng::stream(seed, stream), retries: run % 2 == 1 };
            let fresh = Record::new(root.clone(), state.clone());
            let mut runner = Runner::new(domain, utility, &fresh, state, Seconds::ZERO, live)
                .recording(true)
                .step_budget(STEPS);
            let ended = runner.run();
            let end_state = runner.state().clone();
            let tail = runner.take_tail();
            for e in &tail {
                if let Entry::Task(t) = e {
                    if !tasks.contains(t) {
                        tasks.push(t.clone());
                    }
                }
            }
            checked.entries += tail.len();
            let record = Record { root: root.clone(), start: fresh.start.clone(), entries: tail };
            let mut replay =
                Runner::new(domain, utility, &record, &end_state, Seconds::ZERO, Frontier)
                    .step_budget(STEPS);
            let again = replay.run();
            let named = |method: String, previous, detail: String| ContractBreak::Replay {
                method,
                previous,
                root: format!("{root:?}, run {stream} of seed {seed}"),
                detail,
            };
            if let Some(d) = replay.divergence() {
                // A wrong class makes the interpreter pick methods by the
                // wrong list, which shows as a divergence: name the cause.
                task_classes(domain, &tasks)?;
                return Err(named(d.method.clone(), d.previous.clone(), format!("{d}")));
            }
            // A run that succeeded replays to success without leaving the
            // record. (One that failed may end at the frontier instead: a
            // record ending in a failed attempt reads as "retry next", the
            // actor's view of it.)
            if matches!(ended, Ended::Done(Ok(()))) && !matches!(again, Ended::Done(Ok(()))) {
                let method = replay.innermost_method().unwrap_or_else(|| "<root>".into());
                let detail = format!("the run ended {ended:?}, its replay {again:?}");
                task_classes(domain, &tasks)?;
                return Err(named(method, None, detail));
            }
            checked.runs += 1;
        }
    }
    checked.tasks = tasks.len();
    task_classes(domain, &tasks)?;
    Ok(checked)
}

/// Every pair of `tasks` of one class is refined by the same methods.
fn task_classes<D: Domain>(domain: &D, tasks: &[D::Task]) -> Result<(), ContractBreak> {
    let mut classes = TaskClasses::new();
    tasks.iter().try_for_each(|t| classes.check(domain, t))
}

/// The `task_class` contract, checked task by task: the first task met of
/// each class stands for it, and every later one of that class must be
/// refined by the same methods. The test kit checks the tasks of its runs
/// with it; the actor (in debug builds) the tasks of a real run.
pub struct TaskClasses<D: Domain> {
    first: Vec<(u16, D::Task)>,
    /// Classes already found broken (each is named once).
    broken: Vec<u16>,
}

impl<D: Domain> Default for TaskClasses<D> {
    fn default() -> Self {
        TaskClasses { first: Vec::new(), broken: Vec::new() }
    }
}

impl<D: Domain> TaskClasses<D> {
    /// No task met yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// Check `task` against the first task met of its class; a class found
    /// broken is not checked again.
    pub fn check(&mut self, domain: &D, task: &D::Task) -> Result<(), ContractBreak> {
        let Some(class) = domain.task_class(task) else { return Ok(()) };
        if self.broken.contains(&class) {
            return Ok(());
        }
        let Some((_, a)) = self.first.iter().find(|(c, _)| *c == class) else {
            self.first.push((class, task.clone()));
            return Ok(());
        };
        for m in domain.methods() {
            let (ra, rt) = (m.refines(a), m.refines(task));
            if ra != rt {
                let (yes, no) = if ra { (a, task) } else { (task, a) };
                let broke = ContractBreak::TaskClass {
                    method: m.name().to_string(),
                    class,
                    refines: format!("{yes:?}"),
                    not: format!("{no:?}"),
                };
                self.broken.push(class);
                return Err(broke);
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Context, Method, Outcome, Sampled};
    use serde::{Deserialize, Serialize};
    use std::sync::atomic::{AtomicU64, Ordering};

    #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
    enum Task {
        Root,
        A,
        B,
    }

    #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
    enum Cmd {
        Left,
        Right,
    }

    /// A root that asks for A then B; `wrong_class` puts A and B in one class.
    struct Kit {
        methods: Vec<Method<Kit>>,
        wrong_class: bool,
    }

    impl Domain for Kit {
        type State = u32;
        type Task = Task;
        type Command = Cmd;
        type Params = ();
        type Observation = u32;
        fn methods(&self) -> &[Method<Kit>] {
            &self.methods
        }
        fn model(&self, _: &Cmd, s: &mut u32, rng: &mut Rng) -> Sampled {
            *s += 1;
            if rng.chance(0.7) {
                Sampled::success(1.0)
            } else {
                Sampled::failure(1.0)
            }
        }
        fn observe(&self, s: &mut u32, o: &u32) {
            *s = *o;
        }
        fn task_class(&self, t: &Task) -> Option<u16> {
            Some(match t {
                Task::Root => 0,
                Task::A => 1,
                Task::B if self.wrong_class => 1,
                Task::B => 2,
            })
        }
    }

    fn root(cx: &mut dyn Context<Kit>, _: &Task, _: &()) -> Outcome {
        cx.task(Task::A)?;
        cx.task(Task::B)
    }

    /// Honest: what it does depends only on the state it is answered.
    fn by_state(cx: &mut dyn Context<Kit>, _: &Task, _: &()) -> Outcome {
        let cmd = if *cx.state() % 2 == 0 { Cmd::Left } else { Cmd::Right };
        cx.command(cmd)?;
        cx.command(Cmd::Left)
    }

    static CALLS: AtomicU64 = AtomicU64::new(0);

    /// Reads a global counter: replayed, it takes the other branch.
    fn by_counter(cx: &mut dyn Context<Kit>, _: &Task, _: &()) -> Outcome {
        let cmd = if CALLS.fetch_add(1, Ordering::Relaxed).is_multiple_of(2) {
            Cmd::Left
        } else {
            Cmd::Right
        };
        cx.command(cmd)
    }

    static OWN_RNG: AtomicU64 = AtomicU64::new(0x9E37_79B9_7F4A_7C15);

    /// Draws from a generator of its own (a xorshift the engine cannot see).
    fn own_rng(cx: &mut dyn Context<Kit>, _: &Task, _: &()) -> Outcome {
        let mut x = OWN_RNG.load(Ordering::Relaxed);
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        OWN_RNG.store(x, Ordering::Relaxed);
        cx.command(if x & 1 == 0 { Cmd::Left } else { Cmd::Right })
    }

    type Body = fn(&mut dyn Context<Kit>, &Task, &()) -> Outcome;

    fn kit(b: Body, wrong_class: bool) -> Kit {
        Kit {
            methods: vec![
                Method::new("root", |t| *t == Task::Root, root),
                Method::new("a", |t| *t == Task::A, by_state),
                Method::new("b", |t| *t == Task::B, b),
            ],
            wrong_class,
        }
    }

    fn check(d: &Kit) -> Result<Checked, ContractBreak> {
        check_domain(d, &Utility::success_ratio(), &[(Task::Root, 0)], 40, 11)
    }

    #[test]
    fn an_honest_domain_passes() {
        let c = check(&kit(by_state, false)).expect("no contract broken");
        assert_eq!(c.runs, 40);
        assert!(c.entries > 40 && c.tasks == 3, "{c:?}");
    }

    #[test]
    fn a_body_reading_a_global_counter_is_named() {
        match check(&kit(by_counter, false)) {
            Err(ContractBreak::Replay { method, .. }) => assert_eq!(method, "b"),
            other => panic!("expected a replay break of `b`, got {other:?}"),
        }
    }

    #[test]
    fn a_body_with_its_own_random_generator_is_named() {
        let err = check(&kit(own_rng, false)).expect_err("caught");
        assert!(matches!(&err, ContractBreak::Replay { method, .. } if method == "b"), "{err:?}");
        assert!(err.to_string().contains("method `b`"), "{err}");
    }

    static HIDDEN: AtomicU64 = AtomicU64::new(0);

    /// Keeps a hidden counter (it reads nothing from it): a replay runs it
    /// again and moves the counter on.
    fn counts(cx: &mut dyn Context<Kit>, _: &Task, _: &()) -> Outcome {
        HIDDEN.fetch_add(1, Ordering::Relaxed);
        cx.command(Cmd::Left)
    }

    /// Reads the counter `a` writes: on replay it takes the other branch.
    fn reads_hidden(cx: &mut dyn Context<Kit>, _: &Task, _: &()) -> Outcome {
        let even = HIDDEN.load(Ordering::Relaxed).is_multiple_of(2);
        cx.command(if even { Cmd::Left } else { Cmd::Right })
    }

    #[test]
    fn a_divergence_names_the_body_that_ran_before_it_too() {
        let mut d = kit(reads_hidden, false);
        d.methods[1] = Method::new("a", |t| *t == Task::A, counts);
        let err = check(&d).expect_err("b reads what a's hidden counter wrote");
        let text = err.to_string();
        assert!(text.contains("method `b`"), "the body that diverged: {text}");
        assert!(
            text.contains("the last body that ran before it was `a`"),
            "the body whose hidden state changed: {text}"
        );
    }

    #[test]
    fn a_wrong_task_class_is_named() {
        match check(&kit(by_state, true)) {
            Err(ContractBreak::TaskClass { method, class, .. }) => {
                assert_eq!((method.as_str(), class), ("a", 1));
            }
            other => panic!("expected a task_class break, got {other:?}"),
        }
    }
}
