//! From a run report to the ordered events of its log.
//!
//! Each root contributes one chain of events in causal order: its start,
//! then for each of its commands the decisions made before it (each with
//! its rollouts), its dispatch, its end and the state the root resumed
//! with, then any last decisions and its end. A root waits for one command
//! at a time, so a decision at time `t` comes after exactly the root's
//! commands dispatched before `t`. The chains are then merged by time.

use crate::event::{Candidate, Event, LogLine, RunHeader, Signature};
use crate::{LogError, SCHEMA_VERSION};
use opmodel::{CommandRecord, Domain};
use rae::RunReport;
use serde::Serialize;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// The library and version written into every header.
pub const PRODUCER: &str = concat!("runlog ", env!("CARGO_PKG_VERSION"));

/// How events at the same time from different roots are ordered: what
/// arrived from the platform first (command ends, events), then newly
/// submitted roots, then what the actor did in reaction; ties by root index.
fn class(e: &Event) -> u8 {
    match e {
        Event::CommandEnded { .. } | Event::EventRoot { .. } => 0,
        Event::RootSubmitted { .. } => 1,
        _ => 2,
    }
}

fn encode(
    what: impl FnOnce() -> String,
    v: &impl Serialize,
) -> Result<serde_json::Value, LogError> {
    serde_json::to_value(v).map_err(|source| LogError::Encode { what: what(), source })
}

/// The events of a run's log, in order, `seq` numbered from 0: the `run`
/// header, every root's events merged by simulated time, the problems, and
/// the `run_ended` trailer.
///
/// Only roots that ended carry their commands' states (the report keeps a
/// root's full record once it has ended).
pub fn events<D: Domain>(
    header: &RunHeader,
    report: &RunReport<D>,
) -> Result<Vec<LogLine>, LogError> {
    let n_roots = report.roots.len();
    let mut chains: Vec<Vec<(f64, Event)>> = vec![Vec::new(); n_roots];
    let mut commands: Vec<Vec<usize>> = vec![Vec::new(); n_roots];
    for (k, c) in report.commands.iter().enumerate() {
        let list = commands.get_mut(c.root).ok_or_else(|| {
            LogError::Report(format!("command {} belongs to root {} of {n_roots}", c.id.0, c.root))
        })?;
        if list.last().is_some_and(|&j| report.commands[j].ended.is_none()) {
            return Err(LogError::Report(format!(
                "root {} dispatched command {} while waiting for another",
                c.root, c.id.0
            )));
        }
        list.push(k);
    }
    let mut decisions: Vec<Vec<usize>> = vec![Vec::new(); n_roots];
    for (k, d) in report.decisions.iter().enumerate() {
        decisions
            .get_mut(d.root)
            .ok_or_else(|| {
                LogError::Report(format!("decision {k} belongs to root {} of {n_roots}", d.root))
            })?
            .push(k);
    }
    let mut total_rollouts = 0;
    for (i, root) in report.roots.iter().enumerate() {
        let chain = &mut chains[i];
        let task = encode(|| format!("the task of root {i}"), &root.record.root)?;
        let state = encode(|| format!("the start state of root {i}"), &*root.record.start)?;
        let label = format!("{:?}", root.record.root);
        chain.push((
            root.started.0,
            if root.event {
                Event::EventRoot { root: i, task, label, state }
            } else {
                Event::RootSubmitted { root: i, task, label, state }
            },
        ));
        let records: Vec<&CommandRecord<D>> = root.record.commands().collect();
        let mut pending = decisions[i].iter().copied().peekable();
        let cmds = &commands[i];
        for slot in 0..=cmds.len() {
            // Decisions before this command's dispatch (all the rest after the last).
            while let Some(&k) = pending.peek() {
                let d = &report.decisions[k];
                if slot < cmds.len() && d.at.0 > report.commands[cmds[slot]].dispatched.0 {
                    break;
                }
                pending.next();
                chain.push((d.at.0, decision(k, d)?));
                for (index, r) in d.rollout_records.iter().enumerate() {
                    chain.push((
                        d.at.0,
                        Event::Rollout {
                            decision: k,
                            index,
                            worker: r.worker,
                            choice: r.choice,
                            signature: Signature(r.signature),
                            utility: r.utility,
                            end: r.end,
                        },
                    ));
                }
                total_rollouts += d.rollout_records.len();
            }
            let Some(&ck) = cmds.get(slot) else { break };
            let c = &report.commands[ck];
            chain.push((
                c.dispatched.0,
                Event::CommandDispatched {
                    id: c.id.0,
                    root: i,
                    command: encode(|| format!("command {}", c.id.0), &c.command)?,
                    label: format!("{:?}", c.command),
                },
            ));
            let Some(ended) = c.ended else { continue };
            chain.push((
                ended.0,
                Event::CommandEnded {
                    id: c.id.0,
                    root: i,
                    ok: c.ok.unwrap_or(false),
                    timed_out: c.timed_out,
                    dispatched: c.dispatched.0,
                },
            ));
            if let Some(r) = records.get(slot) {
                let linked = r.command == c.command;
                chain.push((
                    (root.started + r.time_after).0,
                    Event::Observation {
                        root: i,
                        id: linked.then_some(c.id.0),
                        index: slot,
                        ok: r.ok,
                        reward: r.reward,
                        state: encode(
                            || format!("the state after command {}", c.id.0),
                            &*r.state_after,
                        )?,
                    },
                ));
            }
        }
        if let (Some(ended), Some(outcome)) = (root.ended, &root.outcome) {
            chain.push((
                ended.0,
                Event::RootEnded {
                    root: i,
                    event: root.event,
                    ok: outcome.is_ok(),
                    failure: outcome.clone().err(),
                    utility: root.utility,
                    reward: root.reward,
                },
            ));
        }
        // Time never runs backwards along a chain (a state's time is the
        // root's start plus an offset, which may round below the command's end).
        let mut latest = f64::NEG_INFINITY;
        for (t, _) in chain.iter_mut() {
            if t.is_nan() || *t < latest {
                *t = latest;
            }
            latest = *t;
        }
    }

    let merged = merge(chains);
    let first = merged.first().map_or(0.0, |(t, _)| t.min(0.0));
    let last = merged.last().map_or(0.0, |(t, _)| *t).max(first);
    let mut out = Vec::with_capacity(merged.len() + report.problems.len() + 2);
    let mut push = |t: f64, event: Event| {
        out.push(LogLine { seq: out.len() as u64, t, event });
    };
    push(
        first,
        Event::Run {
            schema_version: SCHEMA_VERSION,
            producer: PRODUCER.to_string(),
            header: header.clone(),
        },
    );
    for (t, e) in merged {
        push(t, e);
    }
    for p in &report.problems {
        push(last, Event::Problem { problem: p.clone() });
    }
    push(
        last,
        Event::RunEnded {
            roots: n_roots,
            commands: report.commands.len(),
            decisions: report.decisions.len(),
            rollouts: total_rollouts,
            problems: report.problems.len(),
            utility: report.utility(),
            finished_at: report.finished_at().0,
        },
    );
    Ok(out)
}

fn decision<D: Domain>(k: usize, d: &rae::DecisionLog<D>) -> Result<Event, LogError> {
    Ok(Event::Decision {
        decision: k,
        root: d.root,
        task: encode(|| format!("the task of decision {k}"), &d.task)?,
        label: format!("{:?}", d.task),
        candidates: d
            .candidates
            .iter()
            .map(|c| Candidate { instance: c.instance.clone(), q: c.q, visits: c.visits })
            .collect(),
        chosen: d.chosen,
        by: d.by,
        planning_s: d.planning_s,
        rollouts: d.rollouts,
        recorded: d.rollout_records.len(),
    })
}

/// A chain's next event, as the merge compares them.
struct Head {
    t: f64,
    class: u8,
    root: usize,
}

impl PartialEq for Head {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl Eq for Head {}
impl PartialOrd for Head {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Head {
    /// Reversed: the heap pops the earliest head.
    fn cmp(&self, other: &Self) -> Ordering {
        (other.t.total_cmp(&self.t))
            .then(other.class.cmp(&self.class))
            .then(other.root.cmp(&self.root))
    }
}

/// Merge time-ordered chains into one time-ordered list, keeping each
/// chain's own order.
fn merge(chains: Vec<Vec<(f64, Event)>>) -> Vec<(f64, Event)> {
    let total = chains.iter().map(Vec::len).sum();
    let mut iters: Vec<_> = chains.into_iter().map(|c| c.into_iter().peekable()).collect();
    let mut heap = BinaryHeap::new();
    let head = |root: usize, (t, e): &(f64, Event)| Head { t: *t, class: class(e), root };
    for (root, it) in iters.iter_mut().enumerate() {
        if let Some(first) = it.peek() {
            heap.push(head(root, first));
        }
    }
    let mut out = Vec::with_capacity(total);
    while let Some(Head { root, .. }) = heap.pop() {
        let it = &mut iters[root];
        if let Some(item) = it.next() {
            out.push(item);
        }
        if let Some(next) = it.peek() {
            heap.push(head(root, next));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::toy::*;

    fn kinds(lines: &[LogLine]) -> Vec<String> {
        lines
            .iter()
            .map(|l| match &l.event {
                Event::RootSubmitted { root, .. }
                | Event::EventRoot { root, .. }
                | Event::RootEnded { root, .. }
                | Event::Decision { root, .. }
                | Event::CommandDispatched { root, .. }
                | Event::CommandEnded { root, .. }
                | Event::Observation { root, .. } => format!("{}@{}:{root}", l.event.kind(), l.t),
                e => format!("{}@{}", e.kind(), l.t),
            })
            .collect()
    }

    #[test]
    fn a_report_becomes_ordered_events() {
        let lines = events(&header(), &report()).unwrap();
        assert_eq!(
            kinds(&lines),
            [
                "run@0",
                "root_submitted@0:0",
                "decision@0:0",
                "rollout@0",
                "rollout@0",
                "command_dispatched@0:0",
                "event@1:1",
                "command_dispatched@1:1",
                "command_ended@2:0",
                "command_ended@2:1",
                "observation@2:0",
                "decision@2:0",
                "command_dispatched@2:0",
                "observation@2:1",
                "root_ended@2:1",
                "command_ended@3:0",
                "observation@3:0",
                "root_ended@3:0",
                "problem@3",
                "run_ended@3",
            ]
        );
        for (k, l) in lines.iter().enumerate() {
            assert_eq!(l.seq, k as u64);
        }
        assert!(lines.windows(2).all(|w| w[0].t <= w[1].t));
        let Event::Run { schema_version, ref producer, ref header } = lines[0].event else {
            panic!("no header")
        };
        assert_eq!((schema_version, producer.as_str()), (SCHEMA_VERSION, PRODUCER));
        assert_eq!(header.trial, "toy");
        let Event::Observation { id, ref state, .. } = lines[10].event else { panic!() };
        assert_eq!((id, state), (Some(1), &serde_json::json!({"held": 1})));
        let Event::RunEnded { roots, commands, decisions, rollouts, problems, utility, .. } =
            lines.last().unwrap().event
        else {
            panic!()
        };
        assert_eq!((roots, commands, decisions, rollouts, problems), (2, 3, 2, 2, 1));
        assert_eq!(utility, 1.5);
    }

    #[test]
    fn an_empty_report_is_a_header_and_a_trailer() {
        let lines = events::<Toy>(&RunHeader::default(), &RunReport::default()).unwrap();
        assert_eq!(kinds(&lines), ["run@0", "run_ended@0"]);
    }

    #[test]
    fn an_unfinished_root_has_no_end_and_no_states() {
        let mut r = report();
        r.roots[0].ended = None;
        r.roots[0].outcome = None;
        r.roots[0].record.entries.clear();
        r.commands[2].ended = None;
        r.commands[2].ok = None;
        let lines = events(&header(), &r).unwrap();
        let k = kinds(&lines);
        assert!(!k.iter().any(|s| s.starts_with("root_ended") && s.ends_with(":0")), "{k:?}");
        assert!(!k.iter().any(|s| s.starts_with("observation") && s.ends_with(":0")), "{k:?}");
        assert_eq!(k.iter().filter(|s| s.starts_with("command_dispatched")).count(), 3);
    }

    #[test]
    fn a_zero_length_command_ends_after_its_dispatch() {
        let mut r = report();
        r.commands[1].ended = Some(opmodel::Seconds(1.0));
        let lines = events(&header(), &r).unwrap();
        let k = kinds(&lines);
        let d = k.iter().position(|s| s == "command_dispatched@1:1").unwrap();
        let e = k.iter().position(|s| s == "command_ended@1:1").unwrap();
        assert!(d < e, "{k:?}");
    }

    #[test]
    fn an_inconsistent_report_is_an_error() {
        let mut r = report();
        r.commands[0].root = 9;
        let e = events(&header(), &r).unwrap_err();
        assert!(matches!(e, LogError::Report(_)), "{e}");
        assert!(e.to_string().contains("root 9"), "{e}");
        let mut r = report();
        r.decisions[1].root = 5;
        assert!(matches!(events(&header(), &r), Err(LogError::Report(_))));
        let mut r = report();
        r.commands[0].ended = None;
        assert!(matches!(events(&header(), &r), Err(LogError::Report(_))));
    }

    #[test]
    fn unencodable_domain_data_is_an_error() {
        let mut r = report();
        r.commands[0].command = ToyCommand::Keyed([(vec![1u8], 2u8)].into_iter().collect());
        let e = events(&header(), &r).unwrap_err();
        assert!(matches!(e, LogError::Encode { .. }), "{e}");
        assert!(e.to_string().contains("command 1"), "{e}");
    }

    #[test]
    fn non_finite_times_do_not_break_the_order() {
        let mut r = report();
        r.decisions[0].at = opmodel::Seconds(f64::NAN);
        r.roots[1].started = opmodel::Seconds(f64::NEG_INFINITY);
        let lines = events(&header(), &r).unwrap();
        assert!(lines.windows(2).all(|w| w[0].t <= w[1].t));
    }
}
