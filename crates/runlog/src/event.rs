//! The events of a log, as typed values: what one line of the JSON-lines
//! file holds. `SCHEMA.md` beside this crate's manifest documents the same
//! schema for readers in other languages.

use opmodel::Fail;
use rae::{ChoiceBy, Problem};
use serde::{Deserialize, Serialize};
use serde_json::Value;
use std::fmt;
use upom::RolloutEnd;

/// What the caller knows about a run that the report does not: which
/// scenario, which seed, which settings. It becomes the `run` header line.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RunHeader {
    /// Scenario or trial id (e.g. "1.1").
    pub trial: String,
    /// A readable name of the scenario.
    pub name: String,
    /// The run's seed.
    pub seed: u64,
    /// Which domain ran (e.g. "mobipick"); free text.
    pub domain: String,
    /// The settings the run used, as the caller chooses to record them.
    #[serde(default)]
    pub settings: Value,
}

/// One line of a log: its position, its simulated time, what happened.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LogLine {
    /// Its index in the log (0 for the `run` header).
    pub seq: u64,
    /// Simulated (platform) time in seconds; never decreases along a log.
    #[serde(with = "num")]
    pub t: f64,
    /// What happened.
    #[serde(flatten)]
    pub event: Event,
}

impl LogLine {
    /// The line's deterministic part: the same line without its wall-clock
    /// figures (the `wall` field set). Two runs with the same seed and
    /// settings (and no planning deadline) give logs whose lines have equal
    /// deterministic parts.
    pub fn deterministic(mut self) -> LogLine {
        if let Event::Decision { wall, .. } = &mut self.event {
            *wall = None;
        }
        self
    }
}

/// The wall-clock figures of a decision: they differ from run to run, so
/// they stand apart from the line's deterministic part.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Wall {
    /// Planner wall time, s (0 when not planned).
    #[serde(with = "num")]
    pub planning_s: f64,
}

/// A candidate at a decision, as logged.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Candidate {
    /// `method(params)`.
    pub instance: String,
    /// Its Q (0 when not planned).
    #[serde(with = "num")]
    pub q: f64,
    /// Rollouts that chose it (0 when not planned).
    pub visits: u32,
}

/// A rollout's path signature: identical paths (choices and outcome labels)
/// share one. Written as a decimal string so that readers whose numbers are
/// doubles (JavaScript) keep all 64 bits; a plain JSON integer is accepted
/// when reading.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Signature(pub u64);

impl fmt::Display for Signature {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.0)
    }
}

impl Serialize for Signature {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(&self.0)
    }
}

impl<'de> Deserialize<'de> for Signature {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl serde::de::Visitor<'_> for V {
            type Value = Signature;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a u64 signature as a decimal string or an integer")
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Signature, E> {
                Ok(Signature(v))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<Signature, E> {
                u64::try_from(v).map(Signature).map_err(|_| E::custom("negative signature"))
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Signature, E> {
                v.parse().map(Signature).map_err(|_| E::custom(format!("bad signature {v:?}")))
            }
        }
        d.deserialize_any(V)
    }
}

/// What happened, one variant per `type` of line.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum Event {
    /// The header: always the first line, exactly once.
    Run {
        /// [`crate::SCHEMA_VERSION`] of the writer.
        schema_version: u32,
        /// The writing library and its version (`runlog 0.1.0`).
        producer: String,
        /// What the caller said about the run.
        header: RunHeader,
    },
    /// A root task was submitted to the actor.
    RootSubmitted {
        /// Its index among the run's roots.
        root: usize,
        /// The task, as the domain serialises it.
        task: Value,
        /// The task, readable (its `Debug` text).
        label: String,
        /// The actor's state when it started.
        state: Value,
    },
    /// The platform raised an event; it runs as a root of its own.
    #[serde(rename = "event")]
    EventRoot {
        /// Its index among the run's roots.
        root: usize,
        /// The event task, as the domain serialises it.
        task: Value,
        /// The event, readable.
        label: String,
        /// The actor's state when it started (the event's observations adopted).
        state: Value,
    },
    /// The actor chose between several instances of a task.
    Decision {
        /// Its index among the run's decisions.
        decision: usize,
        /// Which root.
        root: usize,
        /// The task refined, as the domain serialises it.
        task: Value,
        /// The task, readable.
        label: String,
        /// The candidates, in enumeration order.
        candidates: Vec<Candidate>,
        /// Index of the chosen candidate.
        chosen: usize,
        /// How it was chosen.
        by: ChoiceBy,
        /// Rollouts the planner ran (0 when not planned).
        rollouts: u32,
        /// Rollouts recorded: the `rollout` lines that follow this one.
        recorded: usize,
        /// Wall-clock figures: not part of the line's deterministic part
        /// (always written; absent after [`LogLine::deterministic`]).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        wall: Option<Wall>,
    },
    /// One rollout of the planner call behind a decision.
    Rollout {
        /// The decision's index.
        decision: usize,
        /// Its index among the decision's recorded rollouts.
        index: usize,
        /// Which planner worker ran it.
        worker: u32,
        /// Index of the candidate it chose at the decision point.
        choice: u32,
        /// Its path signature.
        signature: Signature,
        /// Its utility.
        #[serde(with = "num")]
        utility: f64,
        /// How it ended.
        end: RolloutEnd,
    },
    /// A command went to the platform.
    CommandDispatched {
        /// The command id.
        id: u64,
        /// Which root.
        root: usize,
        /// The command, as the domain serialises it.
        command: Value,
        /// The command, readable.
        label: String,
    },
    /// A command ended (or the actor stopped waiting for it).
    CommandEnded {
        /// The command id.
        id: u64,
        /// Which root.
        root: usize,
        /// Whether it succeeded.
        ok: bool,
        /// Whether it timed out (then `ok` is false).
        timed_out: bool,
        /// When it was dispatched, s.
        #[serde(with = "num")]
        dispatched: f64,
        /// Why the robot refused it (then `ok` is false), if it did.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        refused: Option<String>,
    },
    /// Online calibration moved estimates of the planner's model on a
    /// command's end (only in runs that calibrate online).
    EstimatesUpdated {
        /// Which root.
        root: usize,
        /// The command whose end moved them.
        id: u64,
        /// The estimates that moved, with their new values.
        values: Vec<rae::ModelValue>,
    },
    /// The actor's state after a command, as the root's body resumed with
    /// it (the command's observations adopted).
    Observation {
        /// Which root.
        root: usize,
        /// The command's id, when the report links it.
        id: Option<u64>,
        /// Index of the command among the root's commands.
        index: usize,
        /// Whether the command succeeded.
        ok: bool,
        /// The reward the command earned.
        #[serde(with = "num")]
        reward: f64,
        /// The state, as the domain serialises it.
        state: Value,
    },
    /// A root task (or event) ended.
    RootEnded {
        /// Which root.
        root: usize,
        /// Whether it was an event.
        event: bool,
        /// Whether it succeeded.
        ok: bool,
        /// Why it failed, when it did.
        failure: Option<Fail>,
        /// Its utility.
        #[serde(with = "num")]
        utility: f64,
        /// Its rewards, undecayed.
        #[serde(with = "num")]
        reward: f64,
    },
    /// Something went wrong without stopping the run (the report keeps no
    /// time for these: they come at the end).
    Problem {
        /// What.
        problem: Problem,
    },
    /// The trailer: always the last line, with totals to check the log by.
    RunEnded {
        /// Roots in the run.
        roots: usize,
        /// Commands dispatched.
        commands: usize,
        /// Decisions.
        decisions: usize,
        /// `rollout` lines.
        rollouts: usize,
        /// `problem` lines.
        problems: usize,
        /// Total utility over all roots.
        #[serde(with = "num")]
        utility: f64,
        /// When the last root ended, s.
        #[serde(with = "num")]
        finished_at: f64,
    },
}

impl Event {
    /// The line's `type`.
    pub fn kind(&self) -> &'static str {
        match self {
            Event::Run { .. } => "run",
            Event::RootSubmitted { .. } => "root_submitted",
            Event::EventRoot { .. } => "event",
            Event::Decision { .. } => "decision",
            Event::Rollout { .. } => "rollout",
            Event::CommandDispatched { .. } => "command_dispatched",
            Event::CommandEnded { .. } => "command_ended",
            Event::EstimatesUpdated { .. } => "estimates_updated",
            Event::Observation { .. } => "observation",
            Event::RootEnded { .. } => "root_ended",
            Event::Problem { .. } => "problem",
            Event::RunEnded { .. } => "run_ended",
        }
    }

    /// The state snapshot the line carries (a root's start, or the state
    /// after a command), if any.
    pub fn state(&self) -> Option<&Value> {
        match self {
            Event::RootSubmitted { state, .. }
            | Event::EventRoot { state, .. }
            | Event::Observation { state, .. } => Some(state),
            _ => None,
        }
    }
}

/// Every `type` a line can have, in the schema's order.
pub const EVENT_TYPES: [&str; 12] = [
    "run",
    "root_submitted",
    "event",
    "decision",
    "rollout",
    "command_dispatched",
    "command_ended",
    "estimates_updated",
    "observation",
    "root_ended",
    "problem",
    "run_ended",
];

/// Numbers that survive JSON: finite values as JSON numbers; NaN and the
/// infinities (which JSON cannot hold) as the strings "NaN", "inf", "-inf".
pub(crate) mod num {
    use serde::{de, Deserializer, Serializer};
    use std::fmt;

    pub fn serialize<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        if v.is_finite() {
            s.serialize_f64(*v)
        } else if v.is_nan() {
            s.serialize_str("NaN")
        } else if *v > 0.0 {
            s.serialize_str("inf")
        } else {
            s.serialize_str("-inf")
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        struct V;
        impl de::Visitor<'_> for V {
            type Value = f64;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a number, or \"NaN\", \"inf\" or \"-inf\"")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<f64, E> {
                Ok(v)
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<f64, E> {
                Ok(v as f64)
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<f64, E> {
                Ok(v as f64)
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<f64, E> {
                match v {
                    "NaN" => Ok(f64::NAN),
                    "inf" => Ok(f64::INFINITY),
                    "-inf" => Ok(f64::NEG_INFINITY),
                    _ => Err(E::invalid_value(de::Unexpected::Str(v), &self)),
                }
            }
        }
        d.deserialize_any(V)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn line(t: f64, event: Event) -> LogLine {
        LogLine { seq: 3, t, event }
    }

    #[test]
    fn a_line_is_flat_with_its_type_tag() {
        let l = line(
            2.5,
            Event::CommandEnded {
                id: 7,
                root: 0,
                ok: true,
                timed_out: false,
                dispatched: 1.0,
                refused: None,
            },
        );
        let v = serde_json::to_value(&l).unwrap();
        assert_eq!(
            v,
            json!({"seq": 3, "t": 2.5, "type": "command_ended", "id": 7, "root": 0,
                   "ok": true, "timed_out": false, "dispatched": 1.0})
        );
        let back: LogLine = serde_json::from_value(v).unwrap();
        assert_eq!(back, l);
    }

    #[test]
    fn signatures_are_strings_and_keep_all_bits() {
        let l = line(
            0.0,
            Event::Rollout {
                decision: 0,
                index: 1,
                worker: 0,
                choice: 2,
                signature: Signature(u64::MAX),
                utility: 1.5,
                end: RolloutEnd::DepthCut,
            },
        );
        let text = serde_json::to_string(&l).unwrap();
        assert!(text.contains("\"signature\":\"18446744073709551615\""), "{text}");
        assert!(text.contains("\"end\":\"depth_cut\""), "{text}");
        assert_eq!(serde_json::from_str::<LogLine>(&text).unwrap(), l);
        // An integer is accepted too; garbage is not.
        let int = text.replace("\"18446744073709551615\"", "42");
        let LogLine { event: Event::Rollout { signature, .. }, .. } =
            serde_json::from_str(&int).unwrap()
        else {
            panic!("not a rollout")
        };
        assert_eq!(signature, Signature(42));
        assert!(serde_json::from_str::<LogLine>(&text.replace("\"1844", "\"x1844")).is_err());
    }

    #[test]
    fn non_finite_numbers_survive() {
        for v in [f64::INFINITY, f64::NEG_INFINITY, f64::NAN, -0.0, 1e300] {
            let l = line(v, Event::Problem { problem: Problem::StepBudget { root: 1 } });
            let text = serde_json::to_string(&l).unwrap();
            let back: LogLine = serde_json::from_str(&text).unwrap();
            assert_eq!(back.t.to_bits(), v.to_bits(), "{text}");
        }
        let bad =
            r#"{"seq":0,"t":"soon","type":"problem","problem":{"kind":"step_budget","root":1}}"#;
        assert!(serde_json::from_str::<LogLine>(bad).is_err());
    }

    /// One event of every type, in [`EVENT_TYPES`] order.
    fn samples() -> Vec<Event> {
        vec![
            Event::Run { schema_version: 2, producer: "p".into(), header: RunHeader::default() },
            Event::RootSubmitted { root: 0, task: json!(1), label: "1".into(), state: json!(0) },
            Event::EventRoot { root: 0, task: json!(1), label: "1".into(), state: json!(0) },
            Event::Decision {
                decision: 0,
                root: 0,
                task: json!(1),
                label: "1".into(),
                candidates: vec![Candidate { instance: "m".into(), q: 0.0, visits: 0 }],
                chosen: 0,
                by: ChoiceBy::First,
                rollouts: 0,
                recorded: 0,
                wall: Some(Wall { planning_s: 0.5 }),
            },
            Event::Rollout {
                decision: 0,
                index: 0,
                worker: 0,
                choice: 0,
                signature: Signature(1),
                utility: 0.0,
                end: RolloutEnd::Success,
            },
            Event::CommandDispatched { id: 1, root: 0, command: json!("c"), label: "c".into() },
            Event::CommandEnded {
                id: 1,
                root: 0,
                ok: false,
                timed_out: false,
                dispatched: 0.0,
                refused: Some("busy".into()),
            },
            Event::EstimatesUpdated {
                root: 0,
                id: 1,
                values: vec![rae::ModelValue {
                    name: "grasp_time".into(),
                    value: 15.5,
                    spread: Some(0.2),
                    evidence: 1.0,
                }],
            },
            Event::Observation {
                root: 0,
                id: None,
                index: 0,
                ok: true,
                reward: 0.0,
                state: json!(0),
            },
            Event::RootEnded {
                root: 0,
                event: false,
                ok: false,
                failure: Some(Fail::because("why")),
                utility: 0.0,
                reward: 0.0,
            },
            Event::Problem { problem: Problem::UnknownStatus { id: 3 } },
            Event::RunEnded {
                roots: 0,
                commands: 0,
                decisions: 0,
                rollouts: 0,
                problems: 0,
                utility: 0.0,
                finished_at: 0.0,
            },
        ]
    }

    #[test]
    fn kinds_match_the_serde_tags() {
        let events = samples();
        assert_eq!(events.len(), EVENT_TYPES.len());
        for (e, kind) in events.iter().zip(EVENT_TYPES) {
            assert_eq!(e.kind(), kind);
            let v = serde_json::to_value(line(0.0, e.clone())).unwrap();
            assert_eq!(v["type"], kind);
            assert_eq!(serde_json::from_value::<LogLine>(v).unwrap().event, *e);
        }
    }

    #[test]
    fn the_deterministic_part_drops_only_the_wall_figures() {
        for e in samples() {
            let l = line(1.5, e);
            let text = serde_json::to_string(&l).unwrap();
            let det = serde_json::to_string(&l.clone().deterministic()).unwrap();
            if matches!(l.event, Event::Decision { .. }) {
                assert!(text.ends_with(r#","wall":{"planning_s":0.5}}"#), "{text}");
                assert_eq!(det, text.replace(r#","wall":{"planning_s":0.5}"#, ""));
                // Without its wall figures the line still reads back.
                let back: LogLine = serde_json::from_str(&det).unwrap();
                assert_eq!(back, l.deterministic());
            } else {
                assert_eq!(det, text);
            }
        }
    }

    /// SCHEMA.md documents every line type and every field a line has.
    #[test]
    fn the_schema_document_is_complete() {
        let doc = include_str!("../SCHEMA.md");
        assert!(doc.starts_with(&format!("# Run log schema, version {}", crate::SCHEMA_VERSION)));
        let sections: Vec<&str> = doc.split("\n### ").skip(1).collect();
        for e in samples() {
            let kind = e.kind();
            let section = sections
                .iter()
                .find(|s| s.lines().next().unwrap().contains(&format!("`{kind}`")))
                .unwrap_or_else(|| panic!("SCHEMA.md has no section for `{kind}`"));
            let section = section.split("\n## ").next().unwrap();
            let v = serde_json::to_value(line(0.0, e.clone())).unwrap();
            for key in v.as_object().unwrap().keys() {
                if ["seq", "t", "type"].contains(&key.as_str()) {
                    continue;
                }
                let documented = section.contains(&format!("| `{key}`"))
                    || section.contains(&format!("| `{key}."));
                assert!(documented, "SCHEMA.md does not document `{key}` of `{kind}`");
            }
        }
    }
}
