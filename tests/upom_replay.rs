//! Planning a choice deep inside a root task: UPOM replays the root's
//! executed prefix from its record and scores each candidate by the rest of
//! the whole root task, not by the sub-task alone.
//!
//! The domain: the root task `Serve` prepares (a command), goes to the dock
//! (the sub-task `Go`) and docks. `Go` has a fast method that leaves the
//! robot at the side of the dock, where docking is slow, and a slow method
//! that leaves it in front, where docking is quick. Alone, `Go` is best done
//! fast; as part of `Serve`, slowly.

mod common;

use common::{close, command_entry, settings};
use opmodel::{
    Decay, Domain, Entry, Method, MethodId, MethodInstance, Rng, Sampled, Seconds, Utility,
};
use serde::{Deserialize, Serialize};
use upom::{plan, Answer, Decision, PlanError, RolloutEnd, Settings};

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
enum Spot {
    Home,
    Side,
    Front,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct State {
    at: Spot,
    prepared: bool,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
enum Task {
    Serve,
    Go,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
enum Cmd {
    Prepare,
    DriveFast,
    DriveSlow,
    Dock,
}

const PREPARE_COST: f64 = 2.0;
const FAST: f64 = 1.0;
const SLOW: f64 = 3.0;
const DOCK_FRONT: f64 = 1.0;
const DOCK_SIDE: f64 = 10.0;
const PREPARE_REWARD: f64 = 1.0;
const DOCK_REWARD: f64 = 10.0;

struct Yard {
    methods: Vec<Method<Yard>>,
}

impl Yard {
    fn new() -> Yard {
        let methods = vec![
            Method::new(
                "serve",
                |t| *t == Task::Serve,
                |cx, _t, _p| {
                    cx.command(Cmd::Prepare)?;
                    cx.task(Task::Go)?;
                    cx.command(Cmd::Dock)
                },
            ),
            Method::new("go_fast", |t| *t == Task::Go, |cx, _t, _p| cx.command(Cmd::DriveFast)),
            Method::new("go_slow", |t| *t == Task::Go, |cx, _t, _p| cx.command(Cmd::DriveSlow)),
        ];
        Yard { methods }
    }

    fn instance(&self, name: &str) -> MethodInstance<()> {
        let i = self.methods.iter().position(|m| m.name() == name).expect("a method of the yard");
        MethodInstance { method: MethodId(i as u16), params: () }
    }
}

impl Domain for Yard {
    type State = State;
    type Task = Task;
    type Command = Cmd;
    type Params = ();
    type Observation = State;

    fn methods(&self) -> &[Method<Self>] {
        &self.methods
    }

    fn model(&self, command: &Cmd, state: &mut State, _rng: &mut Rng) -> Sampled {
        match command {
            Cmd::Prepare => {
                state.prepared = true;
                Sampled::success(PREPARE_COST)
            }
            Cmd::DriveFast => {
                state.at = Spot::Side;
                Sampled::success(FAST)
            }
            Cmd::DriveSlow => {
                state.at = Spot::Front;
                Sampled::success(SLOW)
            }
            Cmd::Dock => match state.at {
                Spot::Front => Sampled::success(DOCK_FRONT),
                Spot::Side => Sampled::success(DOCK_SIDE),
                Spot::Home => Sampled::failure(1.0),
            },
        }
    }

    fn reward(&self, command: &Cmd, ok: bool, _after: &State) -> f64 {
        match (command, ok) {
            (Cmd::Prepare, true) => PREPARE_REWARD,
            (Cmd::Dock, true) => DOCK_REWARD,
            _ => 0.0,
        }
    }

    fn observe(&self, state: &mut State, seen: &State) {
        *state = seen.clone();
    }
}

fn home() -> State {
    State { at: Spot::Home, prepared: false }
}

fn prepared() -> State {
    State { at: Spot::Home, prepared: true }
}

/// The decision for `Go` inside `Serve`, after `Prepare` ended at
/// `time_after` seconds since `Serve` started.
fn inside_serve(yard: &Yard, time_after: f64) -> Decision<Yard> {
    let mut d = Decision::fresh(Task::Serve, home());
    d.record.entries = vec![
        Entry::Task(Task::Serve),
        Entry::Choose(yard.instance("serve")),
        command_entry(Cmd::Prepare, true, PREPARE_COST, PREPARE_REWARD, time_after, prepared()),
        Entry::Task(Task::Go),
    ];
    d.state = prepared();
    d.time = Seconds(time_after);
    d
}

fn recorded(rollouts: u32, seed: u64) -> Settings {
    Settings { record_rollouts: true, ..settings(rollouts, seed) }
}

fn q_of(answer: &Answer<Yard>, yard: &Yard, name: &str) -> f64 {
    let want = yard.instance(name);
    answer.candidates.iter().find(|c| c.instance == want).map(|c| c.q).expect("a candidate")
}

fn names(answer: &Answer<Yard>, yard: &Yard) -> Vec<String> {
    answer.candidates.iter().map(|c| opmodel::describe(yard, &c.instance)).collect()
}

#[test]
fn alone_the_sub_task_is_best_done_fast() {
    let yard = Yard::new();
    let a = plan(
        &yard,
        &Utility::efficiency(),
        &Decision::fresh(Task::Go, prepared()),
        &settings(50, 1),
    )
    .expect("plan");
    assert_eq!(names(&a, &yard), vec!["go_fast", "go_slow"]);
    assert_eq!(a.chosen, yard.instance("go_fast"));
    assert!(close(q_of(&a, &yard, "go_fast"), 1.0 / FAST, 1e-12));
    assert!(close(q_of(&a, &yard, "go_slow"), 1.0 / SLOW, 1e-12));
}

#[test]
fn with_the_root_replayed_the_sub_task_is_best_done_slowly() {
    let yard = Yard::new();
    for seed in 0..10 {
        let a = plan(
            &yard,
            &Utility::efficiency(),
            &inside_serve(&yard, PREPARE_COST),
            &recorded(50, seed),
        )
        .expect("plan");
        assert_eq!(
            names(&a, &yard),
            vec!["go_fast", "go_slow"],
            "the decision is the choice for Go"
        );
        assert_eq!(a.chosen, yard.instance("go_slow"), "seed {seed}");
        assert!(a.found_utility);
        // Each candidate is scored by the whole root task, recorded prefix
        // included: 1 / (prepare + drive + dock).
        let fast = 1.0 / (PREPARE_COST + FAST + DOCK_SIDE);
        let slow = 1.0 / (PREPARE_COST + SLOW + DOCK_FRONT);
        assert!(
            close(q_of(&a, &yard, "go_fast"), fast, 1e-12),
            "Q(go_fast) = {}",
            q_of(&a, &yard, "go_fast")
        );
        assert!(
            close(q_of(&a, &yard, "go_slow"), slow, 1e-12),
            "Q(go_slow) = {}",
            q_of(&a, &yard, "go_slow")
        );
        assert!(a.records.iter().all(|r| r.end == RolloutEnd::Success));
    }
}

/// Engine bug: the record's last entry is a failed attempt (the actor asks
/// the planner which instance to retry). Consuming that `AttemptEnd` reaches
/// the frontier, so the runner (opmodel runner.rs, `refine`) takes the
/// recorded failure for a live one and, as rollouts do not retry, lets it
/// propagate: every rollout fails before any choice and `plan` returns
/// `NoCandidates` instead of offering the untried instances.
#[test]
fn a_replayed_failed_attempt_is_not_offered_again() {
    // Go was attempted with go_fast, whose drive failed: the decision is
    // the actor's retry, among the instances not yet tried.
    let yard = Yard::new();
    let mut d = inside_serve(&yard, PREPARE_COST);
    d.record.entries.push(Entry::Choose(yard.instance("go_fast")));
    d.record.entries.push(command_entry(
        Cmd::DriveFast,
        false,
        FAST,
        0.0,
        PREPARE_COST + FAST,
        prepared(),
    ));
    d.record.entries.push(Entry::AttemptEnd { ok: false });
    d.time = Seconds(PREPARE_COST + FAST);
    let a = plan(&yard, &Utility::efficiency(), &d, &settings(10, 3)).expect("plan");
    assert_eq!(names(&a, &yard), vec!["go_slow"]);
    let want = 1.0 / (PREPARE_COST + FAST + SLOW + DOCK_FRONT);
    assert!(close(a.q, want, 1e-12), "Q = {}, want {want}", a.q);
}

fn decay() -> Decay {
    Decay { c1: 0.2, c2: 0.8, k: 0.05, eta: Seconds(100.0) }
}

fn decayed_value(d: &Decay, reward: f64, at: f64) -> f64 {
    if at <= d.eta.0 {
        reward * (d.c1 + d.c2 * (-d.k * at).exp())
    } else {
        0.0
    }
}

#[test]
fn time_runs_from_the_start_of_the_root_task() {
    let yard = Yard::new();
    let d = decay();
    let utility = Utility::decayed(d).expect("valid constants");
    let mut slow_q = Vec::new();
    // The same continuation after a prefix that ended at 2 s, then at 20 s
    // (the robot waited before preparing was reported done).
    for &t in &[2.0, 20.0] {
        let a = plan(&yard, &utility, &inside_serve(&yard, t), &settings(40, 5)).expect("plan");
        let fast = decayed_value(&d, PREPARE_REWARD, t)
            + decayed_value(&d, DOCK_REWARD, t + FAST + DOCK_SIDE);
        let slow = decayed_value(&d, PREPARE_REWARD, t)
            + decayed_value(&d, DOCK_REWARD, t + SLOW + DOCK_FRONT);
        assert!(
            close(q_of(&a, &yard, "go_fast"), fast, 1e-12),
            "t = {t}: Q(go_fast) = {}, want {fast}",
            q_of(&a, &yard, "go_fast")
        );
        assert!(
            close(q_of(&a, &yard, "go_slow"), slow, 1e-12),
            "t = {t}: Q(go_slow) = {}, want {slow}",
            q_of(&a, &yard, "go_slow")
        );
        assert_eq!(a.chosen, yard.instance("go_slow"));
        slow_q.push(q_of(&a, &yard, "go_slow"));
    }
    assert!(slow_q[1] < slow_q[0], "a longer prefix leaves less utility: {slow_q:?}");
}

#[test]
fn the_time_limit_counts_the_recorded_prefix() {
    // eta = 25 s. After a 20 s prefix, go_fast docks at 31 s (past the limit:
    // the rollout stops, the dock reward is lost), go_slow at 24 s.
    let yard = Yard::new();
    let d = Decay { eta: Seconds(25.0), ..decay() };
    let utility = Utility::decayed(d).expect("valid constants");
    let s = Settings { record_rollouts: true, ..settings(40, 2) };
    let a = plan(&yard, &utility, &inside_serve(&yard, 20.0), &s).expect("plan");
    let prefix = decayed_value(&d, PREPARE_REWARD, 20.0);
    assert!(
        close(q_of(&a, &yard, "go_fast"), prefix, 1e-12),
        "Q(go_fast) = {}",
        q_of(&a, &yard, "go_fast")
    );
    let slow = prefix + decayed_value(&d, DOCK_REWARD, 24.0);
    assert!(
        close(q_of(&a, &yard, "go_slow"), slow, 1e-12),
        "Q(go_slow) = {}",
        q_of(&a, &yard, "go_slow")
    );
    for r in &a.records {
        let want = if r.choice == 0 { RolloutEnd::TimeLimit } else { RolloutEnd::Success };
        assert_eq!(r.end, want, "choice {}", r.choice);
    }
    // Control: from a fresh start both finish within 25 s.
    let b = plan(&yard, &utility, &inside_serve(&yard, PREPARE_COST), &s).expect("plan");
    assert!(b.records.iter().all(|r| r.end == RolloutEnd::Success));
}

fn diverged(decision: &Decision<Yard>) -> opmodel::Divergence {
    match plan(&Yard::new(), &Utility::efficiency(), decision, &settings(10, 0)) {
        Err(PlanError::Diverged(d)) => {
            let msg = PlanError::Diverged(d.clone()).to_string();
            assert!(
                msg.contains(&format!("`{}`", d.method)),
                "the message names the method: {msg}"
            );
            d
        }
        Err(e) => panic!("expected PlanError::Diverged, got {e:?}"),
        Ok(a) => panic!("expected PlanError::Diverged, got an answer choosing {:?}", a.chosen),
    }
}

#[test]
fn a_record_the_body_does_not_follow_is_a_divergence() {
    let yard = Yard::new();
    // The record says serve's body docked first; the body prepares.
    let mut d = inside_serve(&yard, PREPARE_COST);
    d.record.entries[2] = command_entry(Cmd::Dock, true, 1.0, DOCK_REWARD, 1.0, prepared());
    let div = diverged(&d);
    assert_eq!(div.method, "serve");
    assert_eq!(div.entry, 2);
    assert!(div.got.contains("Prepare"), "{div:?}");
    assert!(div.expected.contains("Dock"), "{div:?}");

    // The record says serve asked for Serve again; the body asks for Go.
    let mut d = inside_serve(&yard, PREPARE_COST);
    d.record.entries[3] = Entry::Task(Task::Serve);
    let div = diverged(&d);
    assert_eq!(div.method, "serve");
    assert_eq!(div.entry, 3);
    assert!(div.got.contains("Go"), "{div:?}");

    // The record ends the attempt where the body goes on.
    let mut d = inside_serve(&yard, PREPARE_COST);
    d.record.entries[3] = Entry::AttemptEnd { ok: true };
    let div = diverged(&d);
    assert_eq!(div.method, "serve");

    // The record goes on inside go_slow after its body returned.
    let mut d = inside_serve(&yard, PREPARE_COST);
    d.record.entries.push(Entry::Choose(yard.instance("go_slow")));
    d.record.entries.push(command_entry(
        Cmd::DriveSlow,
        true,
        SLOW,
        0.0,
        PREPARE_COST + SLOW,
        prepared(),
    ));
    d.record.entries.push(command_entry(
        Cmd::DriveSlow,
        true,
        SLOW,
        0.0,
        PREPARE_COST + 2.0 * SLOW,
        prepared(),
    ));
    let div = diverged(&d);
    assert_eq!(div.method, "go_slow");
}

/// Engine bug: a recorded choice is replayed without checking that its
/// method refines the task. Here `Go` is recorded as refined by `serve`
/// (e.g. a decision saved before the domain's methods were reordered);
/// serve's body happens to match the rest of the record, so the planner
/// silently answers a decision that cannot have happened.
#[test]
fn a_recorded_choice_of_a_method_that_does_not_refine_the_task_is_a_divergence() {
    let yard = Yard::new();
    let mut d = inside_serve(&yard, PREPARE_COST);
    d.record.entries.push(Entry::Choose(yard.instance("serve")));
    d.record.entries.push(command_entry(
        Cmd::Prepare,
        true,
        PREPARE_COST,
        PREPARE_REWARD,
        2.0 * PREPARE_COST,
        prepared(),
    ));
    d.record.entries.push(Entry::Task(Task::Go));
    d.time = Seconds(2.0 * PREPARE_COST);
    let div = diverged(&d);
    assert_eq!(div.entry, 4, "the bad entry is the choice of serve for Go: {div:?}");
}
