//! The schema's own rules, checked line by line as a log is read
//! (`SCHEMA.md`, "Rules"): one header first, `seq` counting up by one, `t`
//! a time that never decreases, each decision followed by exactly its
//! rollouts, lines naming only roots and commands that exist, problems
//! last, and a trailer whose counts agree with the lines. The checker
//! holds a few counters and the sets of root, command and decision ids
//! (not the lines), so it streams.

use crate::event::{Event, LogLine};
use crate::{limits, LogError, ACCEPTED_VERSIONS};
use std::collections::{HashMap, HashSet};

/// The decision whose rollouts are being read.
struct Pending {
    /// Its line.
    line: usize,
    decision: usize,
    t: f64,
    recorded: usize,
    /// Rollout lines seen so far.
    seen: usize,
    candidates: usize,
}

/// Lines of each type seen, for the trailer.
#[derive(Default)]
struct Counts {
    roots: usize,
    commands: usize,
    decisions: usize,
    rollouts: usize,
    problems: usize,
}

/// What the rules need to remember of the lines read so far.
#[derive(Default)]
pub(crate) struct Checker {
    lines: u64,
    last_t: f64,
    trailer: Option<usize>,
    pending: Option<Pending>,
    problems_from: Option<usize>,
    /// Root index to whether it ended.
    roots: HashMap<usize, bool>,
    /// Command id to (its root, whether it ended).
    commands: HashMap<u64, (usize, bool)>,
    decisions: HashSet<usize>,
    max_decision: Option<usize>,
    counts: Counts,
}

fn rule(line: usize, field: &str, what: String) -> LogError {
    LogError::Rule { line, field: field.to_string(), what }
}

/// A time field: a number of seconds in [0, `opmodel::MAX_SECONDS`].
fn time(line: usize, field: &str, t: f64) -> Result<(), LogError> {
    if (0.0..=opmodel::MAX_SECONDS).contains(&t) {
        Ok(())
    } else {
        Err(rule(
            line,
            field,
            format!("{t} is not a time (seconds in [0, {:e}])", opmodel::MAX_SECONDS),
        ))
    }
}

/// A utility, reward or Q: a finite number (a domain's utilities are; a
/// NaN in a log is nonsense, whatever wrote it).
fn value(line: usize, field: &str, v: f64) -> Result<(), LogError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(rule(line, field, format!("{v} is not a finite number")))
    }
}

impl Checker {
    /// Check the line at `line` (1-based), read after all those before.
    pub(crate) fn line(&mut self, line: usize, l: &mut LogLine) -> Result<(), LogError> {
        if let Some(at) = self.trailer {
            return Err(rule(
                line,
                "type",
                format!("a `{}` line after the `run_ended` trailer of line {at}", l.event.kind()),
            ));
        }
        let first = self.lines == 0;
        match &l.event {
            Event::Run { schema_version, .. } if first => {
                if !ACCEPTED_VERSIONS.contains(schema_version) {
                    return Err(LogError::Version { line, found: *schema_version });
                }
                if l.t != 0.0 {
                    return Err(rule(line, "t", format!("{} in the header; it is 0", l.t)));
                }
            }
            Event::Run { .. } => {
                return Err(LogError::Header { line, what: "a second `run` header".into() })
            }
            e if first => {
                return Err(LogError::Header {
                    line,
                    what: format!("the log must open with a `run` header, not `{}`", e.kind()),
                })
            }
            _ => {}
        }
        if l.seq != self.lines {
            return Err(rule(
                line,
                "seq",
                format!("{} where {} was due (it counts up by one from 0)", l.seq, self.lines),
            ));
        }
        self.lines += 1;
        time(line, "t", l.t)?;
        if l.t < self.last_t {
            return Err(rule(
                line,
                "t",
                format!("{} after {}: time runs backwards", l.t, self.last_t),
            ));
        }
        self.last_t = l.t;
        limits::check(line, &mut l.event)?;
        self.rollouts(line, l)?;
        if let Some(from) = self.problems_from {
            if !matches!(l.event, Event::Problem { .. } | Event::RunEnded { .. }) {
                return Err(rule(
                    line,
                    "type",
                    format!(
                        "a `{}` line after the problems of line {from} (they come last)",
                        l.event.kind()
                    ),
                ));
            }
        }
        self.event(line, l)
    }

    /// The rule of a decision's rollouts: exactly `recorded` of them, right
    /// after it, numbered from 0, at its time, choosing one of its candidates.
    fn rollouts(&mut self, line: usize, l: &LogLine) -> Result<(), LogError> {
        let open = self.pending.as_ref().filter(|p| p.seen < p.recorded);
        let Event::Rollout { decision, index, choice, utility, .. } = l.event else {
            return match open {
                Some(p) => Err(self.short(p, &format!("line {line} is a `{}`", l.event.kind()))),
                None => Ok(()),
            };
        };
        let Some(p) = open else {
            return Err(match &self.pending {
                Some(p) if p.decision == decision => {
                    self.short(p, &format!("line {line} is one more"))
                }
                _ => rule(
                    line,
                    "decision",
                    format!("a rollout of decision {decision} that does not follow its decision"),
                ),
            });
        };
        if decision != p.decision {
            let what = format!(
                "{decision}, among the rollouts of decision {} (line {})",
                p.decision, p.line
            );
            return Err(rule(line, "decision", what));
        }
        if index != p.seen {
            return Err(rule(line, "index", format!("{index} where {} was due", p.seen)));
        }
        if l.t != p.t {
            return Err(rule(line, "t", format!("{}, not the time {} of its decision", l.t, p.t)));
        }
        value(line, "utility", utility)?;
        if choice as usize >= p.candidates {
            let what = format!("{choice}, but decision {decision} has {} candidates", p.candidates);
            return Err(rule(line, "choice", what));
        }
        if let Some(p) = &mut self.pending {
            p.seen += 1;
        }
        self.counts.rollouts += 1;
        Ok(())
    }

    /// A decision followed by more or fewer rollouts than it says.
    fn short(&self, p: &Pending, why: &str) -> LogError {
        let what = format!(
            "decision {} says {} rollout lines follow it; {} do ({why})",
            p.decision, p.recorded, p.seen
        );
        rule(p.line, "recorded", what)
    }

    /// A line naming root `root` that must have started and not ended.
    fn live_root(&self, line: usize, root: usize) -> Result<(), LogError> {
        match self.roots.get(&root) {
            Some(false) => Ok(()),
            Some(true) => Err(rule(line, "root", format!("root {root} has already ended"))),
            None => Err(rule(line, "root", format!("root {root} has not started"))),
        }
    }

    fn event(&mut self, line: usize, l: &LogLine) -> Result<(), LogError> {
        match &l.event {
            Event::Run { .. } | Event::Rollout { .. } => {}
            Event::RootSubmitted { root, .. } | Event::EventRoot { root, .. } => {
                if self.roots.insert(*root, false).is_some() {
                    return Err(rule(line, "root", format!("root {root} started twice")));
                }
                self.counts.roots += 1;
            }
            Event::Decision { decision, root, candidates, chosen, recorded, wall, .. } => {
                self.live_root(line, *root)?;
                if !self.decisions.insert(*decision) {
                    return Err(rule(line, "decision", format!("decision {decision} came twice")));
                }
                if *chosen >= candidates.len() {
                    let what = format!("{chosen}, but there are {} candidates", candidates.len());
                    return Err(rule(line, "chosen", what));
                }
                if let Some(w) = wall {
                    time(line, "wall.planning_s", w.planning_s)?;
                }
                for (k, c) in candidates.iter().enumerate() {
                    value(line, &format!("candidates[{k}].q"), c.q)?;
                }
                self.max_decision = self.max_decision.max(Some(*decision));
                self.counts.decisions += 1;
                self.pending = Some(Pending {
                    line,
                    decision: *decision,
                    t: l.t,
                    recorded: *recorded,
                    seen: 0,
                    candidates: candidates.len(),
                });
            }
            Event::CommandDispatched { id, root, .. } => {
                self.live_root(line, *root)?;
                if self.commands.insert(*id, (*root, false)).is_some() {
                    return Err(rule(line, "id", format!("command {id} went out twice")));
                }
                self.counts.commands += 1;
            }
            Event::CommandEnded { id, root, dispatched, .. } => {
                self.live_root(line, *root)?;
                match self.commands.get_mut(id) {
                    None => return Err(rule(line, "id", format!("command {id} never went out"))),
                    Some((_, true)) => {
                        return Err(rule(line, "id", format!("command {id} ended twice")))
                    }
                    Some((r, _)) if r != root => {
                        return Err(rule(
                            line,
                            "root",
                            format!("{root}, but command {id} is of root {r}"),
                        ))
                    }
                    Some((_, ended)) => *ended = true,
                }
                time(line, "dispatched", *dispatched)?;
                if *dispatched > l.t {
                    let what = format!("{dispatched}, after the line's time {}", l.t);
                    return Err(rule(line, "dispatched", what));
                }
            }
            Event::EstimatesUpdated { root, id, values } => {
                self.live_root(line, *root)?;
                match self.commands.get(id) {
                    Some((r, true)) if r == root => {}
                    Some((r, true)) => {
                        let what = format!("{id}, a command of root {r}, not of root {root}");
                        return Err(rule(line, "id", what));
                    }
                    Some(_) => return Err(rule(line, "id", format!("command {id} has not ended"))),
                    None => return Err(rule(line, "id", format!("command {id} never went out"))),
                }
                for v in values {
                    value(line, "values.value", v.value)?;
                    value(line, "values.evidence", v.evidence)?;
                    if let Some(s) = v.spread {
                        value(line, "values.spread", s)?;
                    }
                }
            }
            Event::Observation { root, id, reward, .. } => {
                self.live_root(line, *root)?;
                value(line, "reward", *reward)?;
                match id.map(|id| (id, self.commands.get(&id))) {
                    None => {}
                    Some((id, None)) => {
                        return Err(rule(line, "id", format!("command {id} never went out")))
                    }
                    Some((id, Some((r, _)))) if r != root => {
                        let what = format!("{id}, a command of root {r}, not of root {root}");
                        return Err(rule(line, "id", what));
                    }
                    Some((id, Some((_, false)))) => {
                        return Err(rule(line, "id", format!("command {id} has not ended")))
                    }
                    Some(_) => {}
                }
            }
            Event::RootEnded { root, utility, reward, .. } => {
                self.live_root(line, *root)?;
                value(line, "utility", *utility)?;
                value(line, "reward", *reward)?;
                self.roots.insert(*root, true);
            }
            Event::Problem { .. } => {
                self.problems_from.get_or_insert(line);
                self.counts.problems += 1;
            }
            Event::RunEnded {
                roots,
                commands,
                decisions,
                rollouts,
                problems,
                finished_at,
                utility,
                ..
            } => {
                value(line, "utility", *utility)?;
                let c = &self.counts;
                for (field, said, seen) in [
                    ("roots", roots, c.roots),
                    ("commands", commands, c.commands),
                    ("decisions", decisions, c.decisions),
                    ("rollouts", rollouts, c.rollouts),
                    ("problems", problems, c.problems),
                ] {
                    if *said != seen {
                        return Err(rule(line, field, format!("{said}, but the log has {seen}")));
                    }
                }
                if let Some(m) = self.max_decision.filter(|m| m >= decisions) {
                    let what = format!("{decisions}, but a decision is numbered {m}");
                    return Err(rule(line, "decisions", what));
                }
                time(line, "finished_at", *finished_at)?;
                if *finished_at > l.t {
                    let what = format!("{finished_at}, after the trailer's time {}", l.t);
                    return Err(rule(line, "finished_at", what));
                }
                self.trailer = Some(line);
            }
        }
        Ok(())
    }

    /// At the end of the input (`last` is the last line's number): the log
    /// had a header and ends with its trailer.
    pub(crate) fn end(&self, last: usize) -> Result<(), LogError> {
        if self.lines == 0 {
            Err(LogError::Empty)
        } else if self.trailer.is_none() {
            Err(LogError::Truncated { line: last })
        } else {
            Ok(())
        }
    }
}

#[cfg(test)]
#[path = "check_tests.rs"]
mod tests;
