//! A tiny domain and a hand-made report of two roots, for the unit tests.

use crate::RunHeader;
use opmodel::{CommandRecord, Domain, Entry, Fail, Method, Record, Rng, Sampled, Seconds};
use rae::{
    CandidateLog, ChoiceBy, CommandId, CommandLog, DecisionLog, Problem, RootReport, RunReport,
};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::sync::Arc;
use upom::{RolloutEnd, RolloutRecord};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ToyState {
    pub held: u32,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum ToyTask {
    Fetch,
    Alarm,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum ToyCommand {
    Grab(u8),
    /// Not encodable as JSON (its map keys are not strings).
    Keyed(BTreeMap<Vec<u8>, u8>),
}

pub struct Toy;

impl Domain for Toy {
    type State = ToyState;
    type Task = ToyTask;
    type Command = ToyCommand;
    type Params = ();
    type Observation = u32;
    fn methods(&self) -> &[Method<Toy>] {
        &[]
    }
    fn model(&self, _c: &ToyCommand, _s: &mut ToyState, _rng: &mut Rng) -> Sampled {
        Sampled::success(1.0)
    }
    fn observe(&self, s: &mut ToyState, held: &u32) {
        s.held = *held;
    }
}

pub fn header() -> RunHeader {
    RunHeader {
        trial: "toy".into(),
        name: "two roots".into(),
        seed: 7,
        domain: "toy".into(),
        settings: serde_json::json!({"rollouts": 2}),
    }
}

fn after(command: ToyCommand, time_after: f64, held: u32) -> Entry<Toy> {
    Entry::Command(CommandRecord {
        command,
        ok: true,
        cost: Seconds(1.0),
        reward: f64::from(held) / 2.0,
        time_after: Seconds(time_after),
        ended_at: None,
        state_after: Arc::new(ToyState { held }),
    })
}

fn command(id: u64, root: usize, c: ToyCommand, dispatched: f64, ended: f64) -> CommandLog<Toy> {
    CommandLog {
        id: CommandId(id),
        root,
        command: c,
        dispatched: Seconds(dispatched),
        ended: Some(Seconds(ended)),
        ok: Some(true),
        timed_out: false,
        refused: None,
    }
}

fn decision(root: usize, at: f64, rollouts: Vec<RolloutRecord>) -> DecisionLog<Toy> {
    DecisionLog {
        root,
        task: ToyTask::Fetch,
        at: Seconds(at),
        candidates: vec![
            CandidateLog { instance: "a".into(), q: 0.25, visits: 1 },
            CandidateLog { instance: "b(1)".into(), q: 0.75, visits: 1 },
        ],
        chosen: 1,
        by: if rollouts.is_empty() { ChoiceBy::Fallback } else { ChoiceBy::Planner },
        rollouts: rollouts.len() as u32,
        planning_s: 0.125,
        recorded: rollouts.len() as u32,
        rollout_records: rollouts,
        input: None,
    }
}

/// Root 0 (submitted at 0): decides, runs command 1 over [0, 2], decides
/// again, runs command 3 over [2, 3], succeeds. Root 1 (an event at 1):
/// runs command 2 over [1, 2], fails. One problem.
pub fn report() -> RunReport<Toy> {
    let mut r0 = Record::new(ToyTask::Fetch, ToyState { held: 0 });
    r0.entries.push(after(ToyCommand::Grab(1), 2.0, 1));
    r0.entries.push(after(ToyCommand::Grab(3), 3.0, 2));
    let mut r1 = Record::new(ToyTask::Alarm, ToyState { held: 1 });
    r1.entries.push(after(ToyCommand::Grab(2), 1.0, 1));
    let rollout = |choice, signature, utility, end| RolloutRecord {
        worker: 0,
        choice,
        signature,
        utility,
        end,
    };
    RunReport {
        roots: vec![
            RootReport {
                record: r0,
                started: Seconds(0.0),
                ended: Some(Seconds(3.0)),
                outcome: Some(Ok(())),
                event: false,
                utility: 1.0,
                reward: 1.5,
            },
            RootReport {
                record: r1,
                started: Seconds(1.0),
                ended: Some(Seconds(2.0)),
                outcome: Some(Err(Fail::Command)),
                event: true,
                utility: 0.5,
                reward: 0.5,
            },
        ],
        commands: vec![
            command(1, 0, ToyCommand::Grab(1), 0.0, 2.0),
            command(2, 1, ToyCommand::Grab(2), 1.0, 2.0),
            command(3, 0, ToyCommand::Grab(3), 2.0, 3.0),
        ],
        decisions: vec![
            decision(
                0,
                0.0,
                vec![
                    rollout(0, u64::MAX - 1, 0.25, RolloutEnd::Failure),
                    rollout(1, 99, 0.75, RolloutEnd::Success),
                ],
            ),
            decision(0, 2.0, Vec::new()),
        ],
        problems: vec![Problem::StepBudget { root: 0 }],
        updates: Vec::new(),
        examples: Vec::new(),
    }
}
