//! The live side of the feed: what is new in an actor's report since the
//! last look, turned into messages (the recorded side reads log lines).

use crate::feed::{Feed, Level, Message};
use crate::truth::Truth;
use mobipick::{Mobipick, Scenario, State};
use rae::RunReport;

/// Watches a run's report as it grows.
pub struct ReportFeed {
    feed: Feed,
    decisions: usize,
    dispatched: usize,
    /// Commands sent whose end is not yet logged.
    open: Vec<usize>,
    roots_ended: Vec<bool>,
}

impl ReportFeed {
    /// A watcher for a run of `sc`.
    pub fn new(sc: &Scenario) -> ReportFeed {
        ReportFeed {
            feed: Feed::new(sc),
            decisions: 0,
            dispatched: 0,
            open: Vec::new(),
            roots_ended: Vec::new(),
        }
    }

    /// The feed (its latest belief and scene).
    pub fn feed(&self) -> &Feed {
        &self.feed
    }

    /// The messages of what happened since the last call, with the belief
    /// `state` and the `utility` so far at simulated time `now`.
    pub fn update(
        &mut self,
        report: &RunReport<Mobipick>,
        state: &State,
        now: f64,
        utility: f64,
        truth: Option<&Truth>,
        out: &mut Vec<Message>,
    ) {
        if self.feed.belief().is_none() {
            self.feed.state(now, state.clone(), truth, out);
        }
        for d in report.decisions.iter().skip(self.decisions) {
            let text = match d.candidates.get(d.chosen) {
                Some(c) => {
                    format!("decide {:?}: {} (Q {:.2}, {:?})", d.task, c.instance, c.q, d.by)
                }
                None => format!("decide {:?}: nothing chosen", d.task),
            };
            self.feed.log(d.at.0, Level::Info, text, out);
        }
        self.decisions = report.decisions.len();
        for k in self.dispatched..report.commands.len() {
            let c = &report.commands[k];
            self.feed.sent(c.dispatched.0, &c.command, truth, out);
            self.open.push(k);
        }
        self.dispatched = report.commands.len();
        let commands = &report.commands;
        let mut ended = Vec::new();
        self.open.retain(|&k| {
            let done = commands[k].ok.is_some();
            if done {
                ended.push(k);
            }
            !done
        });
        for k in ended {
            let c = &commands[k];
            if c.ok == Some(false) {
                let t = c.ended.map_or(now, |e| e.0);
                let why = match (&c.refused, c.timed_out) {
                    (Some(r), _) => format!(" (refused: {r})"),
                    (None, true) => " (timed out)".to_string(),
                    (None, false) => String::new(),
                };
                self.feed.log(t, Level::Warning, format!("failed: {:?}{why}", c.command), out);
            }
        }
        self.roots_ended.resize(report.roots.len(), false);
        for (i, r) in report.roots.iter().enumerate() {
            if self.roots_ended[i] {
                continue;
            }
            if let (Some(end), Some(outcome)) = (r.ended, &r.outcome) {
                self.roots_ended[i] = true;
                let (level, text) = match outcome {
                    Ok(()) => (Level::Info, format!("root {i} done, utility {:.2}", r.utility)),
                    Err(f) => (Level::Error, format!("root {i} failed: {f:?}")),
                };
                self.feed.log(end.0, level, text, out);
            }
        }
        self.feed.state(now, state.clone(), truth, out);
        self.feed.utility(now, utility, out);
    }
}
