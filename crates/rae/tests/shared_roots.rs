//! Planning with the other open root tasks in view (`upom::Settings::shared_roots`):
//! a root task whose best method waits for another root's work chooses it
//! only when the rollouts see that other root, and the rollouts then score
//! both roots; with the setting off, nothing changes.

use opmodel::{Context, Domain, Method, Rng, Sampled, Seconds, Utility};
use rae::{Actor, ActorSettings, CommandId, Mode, Report, RunReport, SimPlatform, World};
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
enum Task {
    /// Wants the work done: wait for it and go (1 s), or go the slow way (10 s).
    A,
    /// Does the work (2 s).
    B,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
enum Cmd {
    Work,
    WaitForWork,
    Go,
    Slow,
}

#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
struct State {
    worked: bool,
}

/// The robot reports the work done.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct Worked;

struct Shop {
    methods: Vec<Method<Shop>>,
}

impl Domain for Shop {
    type State = State;
    type Task = Task;
    type Command = Cmd;
    type Params = ();
    type Observation = Worked;

    fn methods(&self) -> &[Method<Shop>] {
        &self.methods
    }

    fn model(&self, c: &Cmd, s: &mut State, _rng: &mut Rng) -> Sampled {
        match c {
            Cmd::Work => {
                s.worked = true;
                Sampled::success(2.0)
            }
            // A rollout of A alone: nobody does the work, the wait fails.
            Cmd::WaitForWork => Sampled::failure(0.0),
            Cmd::Go if s.worked => Sampled::success(1.0),
            Cmd::Go => Sampled::failure(1.0),
            Cmd::Slow => Sampled::success(10.0),
        }
    }

    fn observe(&self, s: &mut State, _: &Worked) {
        s.worked = true;
    }

    fn wait_condition(&self, c: &Cmd, s: &State) -> Option<bool> {
        (*c == Cmd::WaitForWork).then_some(s.worked)
    }
}

fn shop() -> Shop {
    Shop {
        methods: vec![
            Method::new(
                "work",
                |t| *t == Task::B,
                |cx: &mut dyn Context<Shop>, _, _| cx.command(Cmd::Work),
            ),
            Method::new(
                "after_work",
                |t| *t == Task::A,
                |cx: &mut dyn Context<Shop>, _, _| {
                    cx.command(Cmd::WaitForWork)?;
                    cx.command(Cmd::Go)
                },
            ),
            Method::new(
                "slow",
                |t| *t == Task::A,
                |cx: &mut dyn Context<Shop>, _, _| cx.command(Cmd::Slow),
            ),
        ],
    }
}

/// The truth: the work is done when it starts (as the benchmark worlds run
/// a command when it is sent), reported when it ends.
#[derive(Default)]
struct Truth {
    worked: bool,
}

impl World<Shop> for Truth {
    fn start(&mut self, _: CommandId, c: &Cmd, _: Seconds) -> Option<Seconds> {
        if *c == Cmd::Work {
            self.worked = true;
        }
        Some(Seconds(match c {
            Cmd::Work => 2.0,
            Cmd::Go => 1.0,
            Cmd::Slow => 10.0,
            Cmd::WaitForWork => 0.0,
        }))
    }

    fn finish(&mut self, _: CommandId, c: &Cmd, _: Seconds, _: Seconds) -> Report<Shop> {
        match c {
            Cmd::Work => Report { ok: true, observations: vec![Worked] },
            Cmd::Go => Report { ok: self.worked, observations: vec![] },
            _ => Report { ok: true, observations: vec![] },
        }
    }
}

fn planner(shared: bool) -> upom::Settings {
    let shared_roots = if shared { upom::SharedRoots::Open } else { upom::SharedRoots::Off };
    upom::Settings { shared_roots, seed: 3, ..upom::Settings::default().with_rollouts(50) }
}

/// B then A, both at time 0; the report (decision inputs kept).
fn run(shared_roots: bool) -> RunReport<Shop> {
    let domain = shop();
    let settings = ActorSettings {
        seed: 1,
        keep_decision_inputs: true,
        ..ActorSettings::new(Mode::Plan(planner(shared_roots)))
    };
    let platform = SimPlatform::new(Truth::default());
    let mut actor =
        Actor::new(&domain, Utility::efficiency(), settings, platform, State::default())
            .expect("valid settings");
    actor.submit(Task::B);
    actor.submit(Task::A);
    actor.run_until_idle().expect("a simulated platform does not fail");
    actor.into_report()
}

fn chosen(report: &RunReport<Shop>) -> &str {
    let d = &report.decisions[0];
    &d.candidates[d.chosen].instance
}

#[test]
fn seeing_the_other_root_the_planner_waits_for_its_work_and_alone_it_goes_the_slow_way() {
    let alone = run(false);
    assert_eq!(chosen(&alone), "slow");
    assert!((alone.roots[1].utility - 0.1).abs() < 1e-12);
    let shared = run(true);
    assert_eq!(chosen(&shared), "after_work");
    // A waited 2 s for B's work, then went in 1 s.
    assert_eq!(shared.roots[1].outcome, Some(Ok(())));
    assert!((shared.roots[1].utility - 1.0 / 3.0).abs() < 1e-12, "{}", shared.roots[1].utility);
    assert!(shared.utility() > alone.utility());
    // The decision saw B's command running.
    let input = shared.decisions[0].input.as_ref().expect("inputs are kept");
    assert_eq!(input.others.len(), 1);
    assert!(matches!(&input.others[0].doing, upom::Doing::Running { command: Cmd::Work, .. }));
    assert!(alone.decisions[0].input.as_ref().expect("kept").others.is_empty());
}

#[test]
fn a_shared_rollout_scores_both_roots_and_off_the_other_roots_are_ignored() {
    let domain = shop();
    let utility = Utility::efficiency();
    let shared = run(true);
    let input = shared.decisions[0].input.clone().expect("inputs are kept");
    let on = upom::plan(&domain, &utility, &input, &planner(true)).expect("plans");
    let q = |a: &upom::Answer<Shop>, k: usize| a.candidates[k].q;
    // Candidates: after_work, slow. Every rollout of either also runs B to
    // its end (efficiency 1/2), and counts it.
    assert!((q(&on, 0) - (1.0 / 3.0 + 0.5)).abs() < 1e-12, "{}", q(&on, 0));
    assert!((q(&on, 1) - (0.1 + 0.5)).abs() < 1e-12, "{}", q(&on, 1));
    // Off, the same input plans as if B were not there: as the decision
    // without its other roots does, to the last bit.
    let off = upom::plan(&domain, &utility, &input, &planner(false)).expect("plans");
    let mut bare = input.clone();
    bare.others.clear();
    let without = upom::plan(&domain, &utility, &bare, &planner(false)).expect("plans");
    assert_eq!(q(&off, 0), 0.0, "alone, the wait fails");
    assert!((q(&off, 1) - 0.1).abs() < 1e-12, "{}", q(&off, 1));
    let stats = |a: &upom::Answer<Shop>| {
        a.candidates.iter().map(|c| (c.q.to_bits(), c.visits)).collect::<Vec<_>>()
    };
    assert_eq!(stats(&off), stats(&without));
    assert_eq!(off.chosen_index, without.chosen_index);
    // On, with no other root open, it plans as off does.
    let alone_on = upom::plan(&domain, &utility, &bare, &planner(true)).expect("plans");
    assert_eq!(stats(&alone_on), stats(&without));
}

#[test]
fn a_decision_with_other_roots_survives_a_save_and_a_checked_load() {
    let domain = shop();
    let shared = run(true);
    let input = shared.decisions[0].input.clone().expect("inputs are kept");
    let text = serde_json::to_string(&input).expect("serialises");
    assert!(text.contains("\"others\""));
    let back = upom::Decision::parse_for(&domain, "decision.json", &text).expect("valid");
    assert_eq!(back.others.len(), 1);
    // Without other roots the field is not written (older files read as before).
    let mut bare = input;
    bare.others.clear();
    assert!(!serde_json::to_string(&bare).expect("serialises").contains("others"));
}
