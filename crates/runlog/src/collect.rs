//! From a run report to the ordered lines of its log, one line at a time.
//!
//! Each root contributes one chain of steps in causal order: its start,
//! then for each of its commands the decisions made before it (each with
//! its rollouts), its dispatch, its end and the state the root resumed
//! with, then any last decisions and its end. A root waits for one command
//! at a time, so a decision at time `t` comes after exactly the root's
//! commands dispatched before `t`. The chains (small: indices into the
//! report) are merged by time as the lines are made; each line is encoded
//! only when its turn comes, and a decision's rollouts are read from the
//! report or from a [`Spill`] right after it, so no more than one line is
//! held at a time.

use crate::event::{Candidate, Event, LogLine, RunHeader, Signature, Wall};
use crate::{limits, LogError, Spill, SCHEMA_VERSION};
use opmodel::{Domain, Entry, Record};
use rae::RunReport;
use serde::Serialize;
use std::cmp::Ordering;
use std::collections::{BTreeMap, BinaryHeap};
use upom::RolloutRecord;

/// The library and version written into every header.
pub const PRODUCER: &str = concat!("runlog ", env!("CARGO_PKG_VERSION"));

/// What a step of a root's chain stands for (indices into the report).
#[derive(Clone, Copy, Debug)]
enum Item {
    /// Root `i` started.
    Start(usize),
    /// Decision `k` (its rollouts follow it).
    Decision(usize),
    /// Command `k` (index into the report's commands) went out.
    Dispatch(usize),
    /// Command `k` ended.
    Ended(usize),
    /// Update `u` of the planner's model (on a command's end).
    Updated(usize),
    /// The state after the root's `slot`-th command (report command `k`,
    /// entry `entry` of the root's record).
    Observed { root: usize, slot: usize, k: usize, entry: usize },
    /// Root `i` ended.
    RootEnd(usize),
}

/// How steps at the same time from different roots are ordered: what
/// arrived from the platform first (command ends, events), then newly
/// submitted roots, then what the actor did in reaction; ties by root index.
fn class<D: Domain>(report: &RunReport<D>, item: Item) -> u8 {
    match item {
        Item::Ended(_) => 0,
        Item::Start(i) if report.roots[i].event => 0,
        Item::Start(_) => 1,
        _ => 2,
    }
}

fn encode(
    what: impl FnOnce() -> String,
    v: &impl Serialize,
) -> Result<serde_json::Value, LogError> {
    serde_json::to_value(v).map_err(|cause| LogError::Encode { what: what(), cause })
}

/// A time of the report as a log time: a finite number of seconds, not
/// before 0 (the schema's rule for `t`).
fn time(what: impl FnOnce() -> String, t: f64) -> Result<f64, LogError> {
    if t.is_finite() && t >= 0.0 {
        Ok(t)
    } else {
        Err(LogError::Report(format!("{} at {t} s: not a time of the run", what())))
    }
}

/// The lines of a run's log, in order, `seq` numbered from 0: the `run`
/// header, every root's lines merged by simulated time, the problems, and
/// the `run_ended` trailer. Collects [`for_each_line`] (rollouts from the
/// report); for a long run, stream instead.
pub fn events<D: Domain>(
    header: &RunHeader,
    report: &RunReport<D>,
) -> Result<Vec<LogLine>, LogError> {
    let mut out = Vec::new();
    for_each_line(header, report, None, &mut |l| {
        out.push(l);
        Ok(())
    })?;
    Ok(out)
}

/// Make the lines of a run's log one at a time, in order, and hand each to
/// `out` (see [`events`] for what they are). A decision's rollouts come
/// from the report (`DecisionLog::rollout_records`) or, when the run gave
/// them to a rollout sink, from `spill`; the decision's `recorded` count
/// must match what is found. Texts over their cap are truncated (see
/// `SCHEMA.md`, "Limits"); a header value over its cap is an error.
///
/// Only roots that ended carry their commands' states (the report keeps a
/// root's full record once it has ended).
pub fn for_each_line<D: Domain>(
    header: &RunHeader,
    report: &RunReport<D>,
    spill: Option<&mut Spill>,
    out: &mut dyn FnMut(LogLine) -> Result<(), LogError>,
) -> Result<(), LogError> {
    if let Some(s) = &spill {
        s.check()?;
    }
    let mut lines = Lines::new(header, out)?;
    let mut source = match spill {
        Some(s) => Source::Spill(s),
        None => Source::Report,
    };
    lines.until(report, &|_| None, &mut source, f64::INFINITY, out)?;
    lines.end(report, out)
}

/// Where the lines made so far stand: how many of each root's steps were
/// written, the next `seq`, the last time.
struct Lines {
    written: Vec<usize>,
    seq: u64,
    last: f64,
    rollouts: usize,
}

/// Where a decision's recorded rollouts are.
enum Source<'s> {
    /// In the report's decisions, or else in the spill.
    Report,
    Spill(&'s mut Spill),
    /// Handed over by the run's rollout sink, by decision; taken when written.
    Pending(&'s mut BTreeMap<usize, Vec<RolloutRecord>>),
}

impl Lines {
    /// Start with the `run` header line.
    fn new(
        header: &RunHeader,
        out: &mut dyn FnMut(LogLine) -> Result<(), LogError>,
    ) -> Result<Lines, LogError> {
        let mut lines = Lines { written: Vec::new(), seq: 0, last: 0.0, rollouts: 0 };
        let run = Event::Run {
            schema_version: SCHEMA_VERSION,
            producer: PRODUCER.to_string(),
            header: header.clone(),
        };
        lines.emit(0.0, run, out)?;
        Ok(lines)
    }

    fn emit(
        &mut self,
        t: f64,
        mut event: Event,
        out: &mut dyn FnMut(LogLine) -> Result<(), LogError>,
    ) -> Result<(), LogError> {
        limits::enforce(&mut event)?;
        out(LogLine { seq: self.seq, t, event })?;
        self.seq += 1;
        Ok(())
    }

    /// Write every step not written yet that comes before simulated time
    /// `before`, in the order the whole log has them. `live` gives a
    /// running root's record (the report holds it once the root ended).
    /// Steps before `before` must be final: nothing can be added before it.
    fn until<'r, D: Domain>(
        &mut self,
        report: &'r RunReport<D>,
        live: &dyn Fn(usize) -> Option<&'r Record<D>>,
        source: &mut Source<'_>,
        before: f64,
        out: &mut dyn FnMut(LogLine) -> Result<(), LogError>,
    ) -> Result<(), LogError> {
        let record = |i: usize| live(i).unwrap_or(&report.roots[i].record);
        let mut chains = chains(report, &record)?;
        self.written.resize(chains.len(), 0);
        for (chain, &n) in chains.iter_mut().zip(&self.written) {
            if n > chain.len() {
                return Err(LogError::Report("a root's steps went missing".into()));
            }
            chain.drain(..n);
        }
        let mut merge = Merge::new(report, chains);
        while let Some((root, t, item)) = merge.next_before(before) {
            self.written[root] += 1;
            self.last = t;
            let Item::Decision(k) = item else {
                self.emit(t, event(report, &record, item)?, out)?;
                continue;
            };
            self.decision(report, k, t, source, out)?;
        }
        Ok(())
    }

    /// A decision's line and its rollouts' lines.
    fn decision<D: Domain>(
        &mut self,
        report: &RunReport<D>,
        k: usize,
        t: f64,
        source: &mut Source<'_>,
        out: &mut dyn FnMut(LogLine) -> Result<(), LogError>,
    ) -> Result<(), LogError> {
        let d = &report.decisions[k];
        let held = &d.rollout_records;
        let pending = match source {
            Source::Pending(p) if held.is_empty() => p.remove(&k).unwrap_or_default(),
            _ => Vec::new(),
        };
        let found = match source {
            _ if !held.is_empty() => held.len(),
            Source::Spill(s) => s.count(k).unwrap_or(0),
            Source::Pending(_) => pending.len(),
            Source::Report => 0,
        };
        // Reports made before rollout sinks existed may leave `recorded` at 0.
        let expected = if d.recorded == 0 { held.len() } else { d.recorded as usize };
        if found != expected {
            return Err(LogError::Report(format!(
                "decision {k} recorded {expected} rollouts but {found} were handed to the log"
            )));
        }
        self.emit(t, decision(k, d, found)?, out)?;
        let mut index = 0;
        let mut rollout = |r: RolloutRecord| {
            index += 1;
            self.emit(t, rollout_event(k, index - 1, &r), out)
        };
        match source {
            Source::Spill(s) if held.is_empty() => s.for_each(k, &mut rollout)?,
            _ if !held.is_empty() => held.iter().try_for_each(|r| rollout(r.clone()))?,
            _ => pending.into_iter().try_for_each(&mut rollout)?,
        }
        self.rollouts += found;
        Ok(())
    }

    /// The problems and the `run_ended` trailer (after every step).
    fn end<D: Domain>(
        &mut self,
        report: &RunReport<D>,
        out: &mut dyn FnMut(LogLine) -> Result<(), LogError>,
    ) -> Result<(), LogError> {
        let last = self.last;
        for p in &report.problems {
            self.emit(last, Event::Problem { problem: p.clone() }, out)?;
        }
        let finished_at = time(|| "the run finished".into(), report.finished_at().0)?;
        let ended = Event::RunEnded {
            roots: report.roots.len(),
            commands: report.commands.len(),
            decisions: report.decisions.len(),
            rollouts: self.rollouts,
            problems: report.problems.len(),
            utility: report.utility(),
            finished_at,
        };
        self.emit(last, ended, out)
    }
}

/// A run's log written while the run goes on: after each step of the
/// actor, [`LiveLog::advance`] writes the lines that can no longer change
/// (those before the current simulated time), and [`LiveLog::finish`] the
/// rest and the trailer once the run has ended. The lines are those
/// [`for_each_line`] makes of the finished run's report, in the same order;
/// a log cut short (a killed run) is a prefix of them without the trailer.
/// Decisions' rollouts come from the run's rollout sink through
/// [`LiveLog::rollouts`] and are held only until their decision is written.
pub struct LiveLog {
    lines: Lines,
    pending: BTreeMap<usize, Vec<RolloutRecord>>,
}

impl LiveLog {
    /// Start a log: hands `out` the `run` header line.
    pub fn new(
        header: &RunHeader,
        out: &mut dyn FnMut(LogLine) -> Result<(), LogError>,
    ) -> Result<LiveLog, LogError> {
        Ok(LiveLog { lines: Lines::new(header, out)?, pending: BTreeMap::new() })
    }

    /// Decision `decision`'s recorded rollouts, as the rollout sink gets them.
    pub fn rollouts(&mut self, decision: usize, records: Vec<RolloutRecord>) {
        self.pending.insert(decision, records);
    }

    /// Hand `out` the lines before simulated time `now` not written yet;
    /// `record` gives a running root's record (e.g. `rae::Actor::record`).
    pub fn advance<'r, D: Domain>(
        &mut self,
        report: &'r RunReport<D>,
        record: &dyn Fn(usize) -> Option<&'r Record<D>>,
        now: f64,
        out: &mut dyn FnMut(LogLine) -> Result<(), LogError>,
    ) -> Result<(), LogError> {
        let mut source = Source::Pending(&mut self.pending);
        self.lines.until(report, record, &mut source, now, out)
    }

    /// Hand `out` the rest of the lines of the finished run and its trailer.
    pub fn finish<D: Domain>(
        mut self,
        report: &RunReport<D>,
        out: &mut dyn FnMut(LogLine) -> Result<(), LogError>,
    ) -> Result<(), LogError> {
        let mut source = Source::Pending(&mut self.pending);
        self.lines.until(report, &|_| None, &mut source, f64::INFINITY, out)?;
        self.lines.end(report, out)
    }
}

/// Every root's steps in causal order, times checked and never decreasing.
fn chains<'r, D: Domain>(
    report: &'r RunReport<D>,
    record: &dyn Fn(usize) -> &'r Record<D>,
) -> Result<Vec<Vec<(f64, Item)>>, LogError> {
    let n_roots = report.roots.len();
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
    // The model's updates by the command whose end made them.
    let mut updates: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
    for (u, up) in report.updates.iter().enumerate() {
        if report.commands.get(up.command).is_none_or(|c| c.root != up.root) {
            return Err(LogError::Report(format!(
                "model update {u} names command #{} of root {}, not a command of that root",
                up.command, up.root
            )));
        }
        updates.entry(up.command).or_default().push(u);
    }
    let mut chains = Vec::with_capacity(n_roots);
    for (i, root) in report.roots.iter().enumerate() {
        let mut chain = Vec::new();
        chain.push((time(|| format!("root {i} started"), root.started.0)?, Item::Start(i)));
        // Where each command's record is among the root's entries.
        let rec = record(i);
        let records: Vec<usize> = (rec.entries.iter().enumerate())
            .filter_map(|(e, entry)| matches!(entry, Entry::Command(_)).then_some(e))
            .collect();
        let mut pending = decisions[i].iter().copied().peekable();
        let cmds = &commands[i];
        for slot in 0..=cmds.len() {
            // Decisions before this command's dispatch (all the rest after the last).
            while let Some(&k) = pending.peek() {
                let at = time(|| format!("decision {k}"), report.decisions[k].at.0)?;
                if slot < cmds.len() && at > report.commands[cmds[slot]].dispatched.0 {
                    break;
                }
                pending.next();
                chain.push((at, Item::Decision(k)));
            }
            let Some(&k) = cmds.get(slot) else { break };
            let c = &report.commands[k];
            let id = c.id.0;
            chain.push((
                time(|| format!("command {id} went out"), c.dispatched.0)?,
                Item::Dispatch(k),
            ));
            let Some(ended) = c.ended else { continue };
            chain.push((time(|| format!("command {id} ended"), ended.0)?, Item::Ended(k)));
            for &u in updates.get(&k).into_iter().flatten() {
                let at = time(|| format!("model update {u}"), report.updates[u].at.0)?;
                chain.push((at, Item::Updated(u)));
            }
            if let Some(&entry) = records.get(slot) {
                let Entry::Command(r) = &rec.entries[entry] else {
                    unreachable!("entry {entry} was found to be a command")
                };
                let after = (root.started + r.time_after).0;
                let t = time(|| format!("the state after command {id}"), after)?;
                chain.push((t, Item::Observed { root: i, slot, k, entry }));
            }
        }
        if let (Some(ended), Some(_)) = (root.ended, &root.outcome) {
            chain.push((time(|| format!("root {i} ended"), ended.0)?, Item::RootEnd(i)));
        }
        // Time never runs backwards along a chain (a state's time is the
        // root's start plus an offset, which may round below the command's end).
        let mut latest = 0.0f64;
        for (t, _) in chain.iter_mut() {
            latest = latest.max(*t);
            *t = latest;
        }
        chains.push(chain);
    }
    Ok(chains)
}

/// The line of a step other than a decision.
fn event<'r, D: Domain>(
    report: &'r RunReport<D>,
    record: &dyn Fn(usize) -> &'r Record<D>,
    item: Item,
) -> Result<Event, LogError> {
    Ok(match item {
        Item::Start(i) => {
            let root = &report.roots[i];
            let task = encode(|| format!("the task of root {i}"), &root.record.root)?;
            let state = encode(|| format!("the start state of root {i}"), &*root.record.start)?;
            let label = format!("{:?}", root.record.root);
            if root.event {
                Event::EventRoot { root: i, task, label, state }
            } else {
                Event::RootSubmitted { root: i, task, label, state }
            }
        }
        Item::Dispatch(k) => {
            let c = &report.commands[k];
            Event::CommandDispatched {
                id: c.id.0,
                root: c.root,
                command: encode(|| format!("command {}", c.id.0), &c.command)?,
                label: format!("{:?}", c.command),
            }
        }
        Item::Ended(k) => {
            let c = &report.commands[k];
            Event::CommandEnded {
                id: c.id.0,
                root: c.root,
                ok: c.ok.unwrap_or(false),
                timed_out: c.timed_out,
                dispatched: c.dispatched.0,
                refused: c.refused.clone(),
            }
        }
        Item::Updated(u) => {
            let up = &report.updates[u];
            Event::EstimatesUpdated {
                root: up.root,
                id: report.commands[up.command].id.0,
                values: up.values.clone(),
            }
        }
        Item::Observed { root, slot, k, entry } => {
            let c = &report.commands[k];
            let Entry::Command(r) = &record(root).entries[entry] else {
                unreachable!("entry {entry} was found to be a command")
            };
            Event::Observation {
                root,
                id: (r.command == c.command).then_some(c.id.0),
                index: slot,
                ok: r.ok,
                reward: r.reward,
                state: encode(|| format!("the state after command {}", c.id.0), &*r.state_after)?,
            }
        }
        Item::RootEnd(i) => {
            let root = &report.roots[i];
            let outcome = root
                .outcome
                .as_ref()
                .ok_or_else(|| LogError::Report(format!("root {i} ended without an outcome")))?;
            Event::RootEnded {
                root: i,
                event: root.event,
                ok: outcome.is_ok(),
                failure: outcome.clone().err(),
                utility: root.utility,
                reward: root.reward,
            }
        }
        Item::Decision(k) => unreachable!("decision {k} is made by `decision`"),
    })
}

fn decision<D: Domain>(
    k: usize,
    d: &rae::DecisionLog<D>,
    recorded: usize,
) -> Result<Event, LogError> {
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
        rollouts: d.rollouts,
        recorded,
        wall: Some(Wall { planning_s: d.planning_s }),
    })
}

fn rollout_event(decision: usize, index: usize, r: &RolloutRecord) -> Event {
    Event::Rollout {
        decision,
        index,
        worker: r.worker,
        choice: r.choice,
        signature: Signature(r.signature),
        utility: r.utility,
        end: r.end,
    }
}

/// A chain's next step, as the merge compares them.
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

/// Time-ordered chains merged into one time-ordered sequence, keeping each
/// chain's own order.
struct Merge<'r, D: Domain> {
    report: &'r RunReport<D>,
    chains: Vec<std::iter::Peekable<std::vec::IntoIter<(f64, Item)>>>,
    heap: BinaryHeap<Head>,
}

impl<'r, D: Domain> Merge<'r, D> {
    fn new(report: &'r RunReport<D>, chains: Vec<Vec<(f64, Item)>>) -> Self {
        let mut m = Merge {
            report,
            chains: chains.into_iter().map(|c| c.into_iter().peekable()).collect(),
            heap: BinaryHeap::new(),
        };
        for root in 0..m.chains.len() {
            m.push_head(root);
        }
        m
    }

    fn push_head(&mut self, root: usize) {
        if let Some(&(t, item)) = self.chains[root].peek() {
            self.heap.push(Head { t, class: class(self.report, item), root });
        }
    }
}

impl<D: Domain> Merge<'_, D> {
    /// The next step (with its root) if it comes before `before`.
    fn next_before(&mut self, before: f64) -> Option<(usize, f64, Item)> {
        if self.heap.peek()?.t >= before {
            return None;
        }
        let Head { root, .. } = self.heap.pop()?;
        let step = self.chains[root].next();
        self.push_head(root);
        step.map(|(t, item)| (root, t, item))
    }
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
    fn times_that_are_not_times_are_an_error() {
        let mut r = report();
        r.decisions[0].at = opmodel::Seconds(f64::NAN);
        let e = events(&header(), &r).unwrap_err();
        assert!(matches!(e, LogError::Report(_)) && e.to_string().contains("decision 0"), "{e}");
        let mut r = report();
        r.roots[1].started = opmodel::Seconds(f64::NEG_INFINITY);
        let e = events(&header(), &r).unwrap_err();
        assert!(e.to_string().contains("root 1 started"), "{e}");
        let mut r = report();
        r.commands[1].dispatched = opmodel::Seconds(-1.0);
        assert!(matches!(events(&header(), &r), Err(LogError::Report(_))));
    }

    /// The lines made with the rollouts in a spill are those made with the
    /// rollouts in the report.
    #[test]
    fn rollouts_from_a_spill_make_the_same_log() {
        let held = events(&header(), &report()).unwrap();
        let mut r = report();
        let mut spill = Spill::new().unwrap();
        for (k, d) in r.decisions.iter_mut().enumerate() {
            spill.push(k, &std::mem::take(&mut d.rollout_records));
        }
        let mut streamed = Vec::new();
        for_each_line(&header(), &r, Some(&mut spill), &mut |l| {
            streamed.push(l);
            Ok(())
        })
        .unwrap();
        assert_eq!(streamed, held);
        // Without the spill the rollouts are missing: an error, not a short log.
        let e = events(&header(), &r).unwrap_err();
        assert!(e.to_string().contains("decision 0 recorded 2 rollouts but 0"), "{e}");
    }

    /// A log written as the run goes, at any steps, is the whole log; a
    /// cut one is a prefix of it.
    #[test]
    fn a_live_log_is_the_whole_log() {
        let whole = events(&header(), &report()).unwrap();
        let mut r = report();
        let mut got = Vec::new();
        let mut out = |l: LogLine| {
            got.push(l);
            Ok(())
        };
        let mut live = LiveLog::new(&header(), &mut out).unwrap();
        for (k, d) in r.decisions.iter_mut().enumerate() {
            live.rollouts(k, std::mem::take(&mut d.rollout_records));
        }
        for now in [0.0, 0.5, 1.0, 2.0, 2.0, 2.5, 3.0] {
            live.advance(&r, &|_| None, now, &mut out).unwrap();
        }
        live.finish(&r, &mut out).unwrap();
        assert_eq!(got, whole);
        // Cut at time 2: the lines before it, nothing at or after it.
        let mut cut = Vec::new();
        let mut out = |l: LogLine| {
            cut.push(l);
            Ok(())
        };
        let mut live = LiveLog::new(&header(), &mut out).unwrap();
        let r = report();
        live.advance(&r, &|_| None, 2.0, &mut out).unwrap();
        let n = whole.iter().position(|l| l.t >= 2.0).unwrap();
        assert_eq!(cut, whole[..n]);
    }

    #[test]
    fn long_labels_are_truncated_and_long_header_names_refused() {
        let mut r = report();
        r.decisions[0].candidates[0].instance = "i".repeat(5000);
        let lines = events(&header(), &r).unwrap();
        let Event::Decision { candidates, .. } = &lines[2].event else { panic!("{:?}", lines[2]) };
        assert!(candidates[0].instance.len() <= crate::LABEL_CAP);
        assert!(candidates[0].instance.ends_with('…'));
        let mut h = header();
        h.trial = "t".repeat(crate::NAME_CAP + 1);
        let e = events(&h, &report()).unwrap_err();
        assert!(matches!(e, LogError::HeaderName { field: "header.trial", .. }), "{e}");
    }

    #[test]
    fn the_writer_stops_at_the_first_error_of_its_output() {
        let mut n = 0;
        let e = for_each_line(&header(), &report(), None, &mut |_| {
            n += 1;
            if n == 3 {
                Err(LogError::Write(std::io::Error::other("disk full")))
            } else {
                Ok(())
            }
        })
        .unwrap_err();
        assert!(matches!(e, LogError::Write(_)) && n == 3, "{e}");
    }
}
