//! A rover that drives between docks and picks a crate up, and a world
//! that may forget to report where the rover got to.

use super::*;
use crate::CommandId;
use opmodel::{Context, Method, Outcome, Sampled};
use serde::Deserialize;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct Rover {
    pose: u8,
    carrying: bool,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct State {
    robot: Rover,
    /// Docks found empty (a failed pick teaches it).
    empty: Vec<u8>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
enum Task {
    Fetch(u8),
    GoTo(u8),
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
enum Cmd {
    Drive(u8),
    Pick,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
enum Obs {
    At(u8),
    Carrying(bool),
    Empty(u8),
}

struct Docks {
    methods: Vec<Method<Docks>>,
    /// The model says a drive never fails.
    sure_drives: bool,
}

impl Domain for Docks {
    type State = State;
    type Task = Task;
    type Command = Cmd;
    type Params = ();
    type Observation = Obs;

    fn methods(&self) -> &[Method<Docks>] {
        &self.methods
    }

    fn model(&self, c: &Cmd, s: &mut State, rng: &mut Rng) -> Sampled {
        match *c {
            Cmd::Drive(to) => {
                if self.sure_drives || rng.chance(0.8) {
                    s.robot.pose = to;
                    Sampled::success(10.0)
                } else {
                    Sampled::failure(10.0)
                }
            }
            Cmd::Pick => {
                if rng.chance(0.7) {
                    s.robot.carrying = true;
                    Sampled::success(2.0)
                } else {
                    // Only sometimes the dock turns out empty: not every
                    // failed draw changes `empty`, so it is never blamed.
                    if rng.chance(0.5) {
                        s.empty.push(s.robot.pose);
                    }
                    Sampled::failure(2.0)
                }
            }
        }
    }

    fn observe(&self, s: &mut State, o: &Obs) {
        match *o {
            Obs::At(p) => s.robot.pose = p,
            Obs::Carrying(c) => s.robot.carrying = c,
            Obs::Empty(d) => s.empty.push(d),
        }
    }
}

fn fetch(cx: &mut dyn Context<Docks>, t: &Task, _: &()) -> Outcome {
    let Task::Fetch(dock) = *t else { return Err(opmodel::Fail::because("not a Fetch")) };
    cx.task(Task::GoTo(dock))?;
    cx.command(Cmd::Pick)
}

fn go(cx: &mut dyn Context<Docks>, t: &Task, _: &()) -> Outcome {
    let Task::GoTo(dock) = *t else { return Err(opmodel::Fail::because("not a GoTo")) };
    if cx.state().robot.pose == dock {
        return Ok(());
    }
    cx.command(Cmd::Drive(dock))
}

fn docks() -> Docks {
    Docks {
        sure_drives: false,
        methods: vec![
            Method::new("fetch", |t| matches!(t, Task::Fetch(_)), fetch).retries(3),
            Method::new("go", |t| matches!(t, Task::GoTo(_)), go).retries(3),
        ],
    }
}

/// The truth: a drive succeeds 3 times in 4, a pick 2 in 3.
struct Yard {
    pose: u8,
    carrying: bool,
    reports_pose: bool,
    rng: Rng,
}

impl World<Docks> for Yard {
    fn start(&mut self, _: CommandId, _: &Cmd, _: Seconds) -> Option<Seconds> {
        Some(Seconds(5.0))
    }

    fn finish(&mut self, _: CommandId, c: &Cmd, _: Seconds, _: Seconds) -> Report<Docks> {
        match *c {
            Cmd::Drive(to) => {
                let ok = self.rng.chance(0.75);
                if ok {
                    self.pose = to;
                }
                let observations =
                    if self.reports_pose { vec![Obs::At(self.pose)] } else { vec![] };
                Report { ok, observations }
            }
            Cmd::Pick => {
                self.carrying = self.rng.chance(0.67);
                Report { ok: self.carrying, observations: vec![Obs::Carrying(self.carrying)] }
            }
        }
    }
}

fn start() -> State {
    State { robot: Rover { pose: 0, carrying: false }, empty: vec![] }
}

fn yard(reports_pose: bool, seed: u64) -> Yard {
    Yard { pose: 0, carrying: false, reports_pose, rng: Rng::seed(seed) }
}

fn roots() -> Vec<Task> {
    vec![Task::Fetch(2), Task::Fetch(3), Task::Fetch(1)]
}

#[test]
fn a_world_that_forgets_the_new_position_is_named() {
    let d = docks();
    // The models alone keep their contracts: the test kit cannot see it.
    let u = Utility::success_ratio();
    let at = [(Task::Fetch(2), start())];
    opmodel::testkit::check_domain(&d, &u, &at, 50, 3).expect("the domain keeps its contracts");
    let err = check_world(&d, &mut yard(false, 5), &roots(), start(), &WorldCheck::default())
        .expect_err("the drive's new pose is never reported");
    let WorldCheckError::Unreported(report) = &err else { panic!("expected gaps, got {err}") };
    let paths: Vec<&str> = report.gaps.iter().map(|g| g.path.as_str()).collect();
    assert_eq!(paths, ["robot.pose"], "{err}");
    let gap = &report.gaps[0];
    assert!(gap.command.starts_with("Drive(") && gap.ok, "{gap:?}");
    assert!(err.to_string().contains("`robot.pose`: the model of Drive("), "{err}");
}

#[test]
fn a_world_that_reports_its_effects_passes() {
    let d = docks();
    for seed in 1..=10 {
        let report =
            check_world(&d, &mut yard(true, seed), &roots(), start(), &WorldCheck::default())
                .unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        assert!(report.compared > 3 && report.compared <= report.commands, "{report:?}");
        assert!(report.unmatched.is_empty(), "{report:?}");
    }
}

#[test]
fn an_outcome_the_model_never_draws_is_listed_not_compared() {
    // A model that says a drive always succeeds, on a world where it may fail.
    let d = Docks { sure_drives: true, ..docks() };
    let mut unmatched = BTreeSet::new();
    for seed in 1..=10 {
        let r = check_world(&d, &mut yard(true, seed), &roots(), start(), &WorldCheck::default())
            .unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        assert!(r.compared + r.unmatched.len() <= r.commands, "{r:?}");
        unmatched.extend(r.unmatched);
    }
    assert!(
        !unmatched.is_empty()
            && unmatched.iter().all(|u| u.starts_with("Drive(") && u.ends_with(": failed")),
        "the failed drives are listed: {unmatched:?}"
    );
}
