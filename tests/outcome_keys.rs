//! What keys a command's sampled outcomes in UPOM's tree: the outcome label
//! alone merges every outcome under one label into one node, whatever
//! state it left; keying by the resulting state too (as the reference's
//! UPOM does, `FindAmongChildren(nextState)`) keeps outcomes of different
//! value apart.
//!
//! The domain: `Go` samples a value `x` into the state (always labelled
//! `OK`), then `Cash` earns `x`. Under one label, the planner's tree holds
//! one child below `Go` whatever `x` was drawn; keyed by state, one per
//! distinct `x`.

use opmodel::{Context, Decay, Domain, Label, Method, Rng, Sampled, Seconds, Utility};
use serde::{Deserialize, Serialize};
use upom::{plan, Decision, OutcomeKeys, Settings};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct State {
    x: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
enum Task {
    Earn,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
enum Cmd {
    Go,
    Cash,
}

/// How `Go` draws its value.
#[derive(Clone, Copy)]
enum Draw {
    /// 1 or 5, even odds: two outcomes of different value.
    TwoValues,
    /// The same, each outcome labelled by the value it drew (as Mobipick's
    /// perceptions are labelled by what they found).
    TwoValuesLabelled,
    /// Uniform in 0..10: a continuous value.
    Continuous,
}

struct Lottery {
    draw: Draw,
    methods: Vec<Method<Lottery>>,
}

impl Lottery {
    fn new(draw: Draw) -> Lottery {
        let body = |cx: &mut dyn Context<Lottery>, _t: &Task, _p: &u8| {
            cx.command(Cmd::Go)?;
            cx.command(Cmd::Cash)
        };
        // Two instances, so that the planner has a choice to make.
        let methods = vec![Method::new("play", |_t: &Task| true, body)
            .params(|_t, _s: &State, out: &mut Vec<u8>| out.extend([0, 1]))];
        Lottery { draw, methods }
    }
}

impl Domain for Lottery {
    type State = State;
    type Task = Task;
    type Command = Cmd;
    type Params = u8;
    type Observation = ();

    fn methods(&self) -> &[Method<Lottery>] {
        &self.methods
    }

    fn model(&self, c: &Cmd, s: &mut State, rng: &mut Rng) -> Sampled {
        if *c == Cmd::Go {
            s.x = match self.draw {
                Draw::TwoValues | Draw::TwoValuesLabelled if rng.chance(0.5) => 1.0,
                Draw::TwoValues | Draw::TwoValuesLabelled => 5.0,
                Draw::Continuous => rng.uniform(0.0, 10.0),
            };
            if matches!(self.draw, Draw::TwoValuesLabelled) {
                return Sampled::success(1.0).labelled(Label(2 + s.x as u32));
            }
        }
        Sampled::success(1.0)
    }

    fn reward(&self, c: &Cmd, ok: bool, after: &State) -> f64 {
        if *c == Cmd::Cash && ok {
            after.x
        } else {
            0.0
        }
    }

    fn observe(&self, _s: &mut State, _seen: &()) {}

    fn task_class(&self, _t: &Task) -> Option<u16> {
        Some(0)
    }
}

fn nodes(draw: Draw, keys: OutcomeKeys, rollouts: u32) -> usize {
    let d = Lottery::new(draw);
    let u = Utility::decayed(Decay { c1: 1.0, c2: 0.0, k: 0.0, eta: Seconds(1e6) })
        .expect("valid constants");
    let decision = Decision::fresh(Task::Earn, State { x: 0.0 });
    let settings = Settings { outcome_keys: keys, ..Settings::default().with_rollouts(rollouts) };
    plan(&d, &u, &decision, &settings).expect("plans").tree_nodes
}

#[test]
fn label_keys_merge_outcomes_of_different_value_and_state_keys_do_not() {
    // Both outcomes of `Go` share one node under the label: the same tree
    // as a domain whose `Go` always drew the same value.
    let label = nodes(Draw::TwoValues, OutcomeKeys::Label, 200);
    let state = nodes(Draw::TwoValues, OutcomeKeys::State, 200);
    // Per candidate, state keys add the second outcome and the `Cash` below it.
    assert_eq!(state, label + 2 * 2, "label {label}, state {state}");
    // More rollouts add nothing: two values, two nodes each.
    assert_eq!(nodes(Draw::TwoValues, OutcomeKeys::State, 2000), state);
}

#[test]
fn labels_that_say_what_was_drawn_keep_the_outcomes_apart_under_label_keys() {
    // Labelled by the value drawn, label keys branch as state keys do.
    let state = nodes(Draw::TwoValues, OutcomeKeys::State, 200);
    assert_eq!(nodes(Draw::TwoValuesLabelled, OutcomeKeys::Label, 200), state);
    assert_eq!(nodes(Draw::TwoValuesLabelled, OutcomeKeys::State, 200), state);
}

#[test]
fn a_continuous_value_grows_the_tree_only_under_state_keys() {
    let label = [200, 2000].map(|n| nodes(Draw::Continuous, OutcomeKeys::Label, n));
    assert_eq!(label[0], label[1], "one outcome node per candidate, however many rollouts");
    let state = [200, 2000].map(|n| nodes(Draw::Continuous, OutcomeKeys::State, n));
    assert!(state[1] > state[0] && state[0] > label[0], "label {label:?}, state {state:?}");
}

#[test]
fn the_setting_reads_from_files_and_defaults_to_label_keys() {
    assert_eq!(Settings::default().outcome_keys, OutcomeKeys::Label);
    let s: Settings = serde_json::from_str(r#"{"outcome_keys": "state"}"#).expect("parses");
    assert_eq!(s.outcome_keys, OutcomeKeys::State);
    let bad = serde_json::from_str::<Settings>(r#"{"outcome_keys": "hash"}"#);
    assert!(bad.expect_err("refused").to_string().contains("hash"));
}
