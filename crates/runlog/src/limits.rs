//! Caps on what a log line may hold: its length, and the length of every
//! name, label and message in it (`SCHEMA.md`, "Limits"). The reader
//! refuses a line over a cap; the writer truncates what the domain made
//! (labels, instances, messages: the payload beside them keeps the whole
//! value) and refuses header values over their cap (the caller chose them).

use crate::event::Event;
use crate::LogError;
use rae::Problem;
use std::borrow::Cow;
use std::fmt;

/// The longest line read or written, bytes (not counting its `\n`): 1 MiB.
pub const MAX_LINE_BYTES: usize = 1 << 20;
/// Cap on names: `producer`, `header.trial`, `header.name`,
/// `header.domain`, a panic's `method`; bytes.
pub const NAME_CAP: usize = 256;
/// Cap on labels: `label` and `candidates[].instance` (the `Debug` text of
/// a task, a command or a method instance; the shipped scenarios' longest
/// is 53 bytes); bytes.
pub const LABEL_CAP: usize = 1024;
/// Cap on free-text messages: a problem's `message` and `observation`, a
/// failure's `why`; bytes.
pub const MESSAGE_CAP: usize = 4096;

/// What a truncated text ends with.
const ELLIPSIS: &str = "…";

/// A capped field of a line, for error messages.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Field {
    Producer,
    Trial,
    Name,
    Domain,
    Label,
    Instance(usize),
    Method,
    Message,
    Observation,
    Why,
    ProblemCommand,
    ProblemWhy,
    Refused,
}

impl Field {
    /// Its cap, bytes.
    pub(crate) fn cap(self) -> usize {
        match self {
            Field::Producer | Field::Trial | Field::Name | Field::Domain | Field::Method => {
                NAME_CAP
            }
            Field::Label | Field::Instance(_) | Field::ProblemCommand => LABEL_CAP,
            Field::Message
            | Field::Observation
            | Field::Why
            | Field::ProblemWhy
            | Field::Refused => MESSAGE_CAP,
        }
    }

    /// Whether the caller of the writer chose it (then an over-long value
    /// is refused, not truncated).
    fn chosen_by_caller(self) -> Option<&'static str> {
        match self {
            Field::Trial => Some("header.trial"),
            Field::Name => Some("header.name"),
            Field::Domain => Some("header.domain"),
            _ => None,
        }
    }
}

impl fmt::Display for Field {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Field::Producer => f.write_str("producer"),
            Field::Trial => f.write_str("header.trial"),
            Field::Name => f.write_str("header.name"),
            Field::Domain => f.write_str("header.domain"),
            Field::Label => f.write_str("label"),
            Field::Instance(k) => write!(f, "candidates[{k}].instance"),
            Field::Method => f.write_str("problem.method"),
            Field::Message => f.write_str("problem.message"),
            Field::Observation => f.write_str("problem.observation"),
            Field::Why => f.write_str("failure.why"),
            Field::ProblemCommand => f.write_str("problem.command"),
            Field::ProblemWhy => f.write_str("problem.why"),
            Field::Refused => f.write_str("refused"),
        }
    }
}

/// What to do with one capped text: keep it (`None`), replace it, or fail.
type Visit<'a> = dyn FnMut(Field, &str) -> Result<Option<String>, LogError> + 'a;

/// Call `f` on every capped text of `e`, replacing those it returns.
fn visit(e: &mut Event, f: &mut Visit<'_>) -> Result<(), LogError> {
    let mut one = |field, s: &mut String| -> Result<(), LogError> {
        if let Some(new) = f(field, s)? {
            *s = new;
        }
        Ok(())
    };
    match e {
        Event::Run { producer, header, .. } => {
            one(Field::Producer, producer)?;
            one(Field::Trial, &mut header.trial)?;
            one(Field::Name, &mut header.name)?;
            one(Field::Domain, &mut header.domain)?;
        }
        Event::RootSubmitted { label, .. }
        | Event::EventRoot { label, .. }
        | Event::CommandDispatched { label, .. } => one(Field::Label, label)?,
        Event::Decision { label, candidates, .. } => {
            one(Field::Label, label)?;
            for (k, c) in candidates.iter_mut().enumerate() {
                one(Field::Instance(k), &mut c.instance)?;
            }
        }
        Event::RootEnded { failure: Some(opmodel::Fail::Body(why)), .. } => {
            if let Some(new) = f(Field::Why, why)? {
                *why = Cow::Owned(new);
            }
        }
        Event::CommandEnded { refused: Some(why), .. } => one(Field::Refused, why)?,
        Event::EstimatesUpdated { values, .. } => {
            for v in values {
                one(Field::Label, &mut v.name)?;
            }
        }
        Event::Problem { problem } => match problem {
            Problem::Panic { method, message, .. } => {
                one(Field::Method, method)?;
                one(Field::Message, message)?;
            }
            Problem::Divergence { message, .. }
            | Problem::Planner { message, .. }
            | Problem::Disconnected { message } => one(Field::Message, message)?,
            Problem::ObservePanic { observation } => one(Field::Observation, observation)?,
            Problem::InvalidObservation { observation, why } => {
                one(Field::Observation, observation)?;
                one(Field::ProblemWhy, why)?;
            }
            Problem::Refused { command, why, .. }
            | Problem::Failed { command, why, .. }
            | Problem::InvalidTimeout { command, why, .. } => {
                one(Field::ProblemCommand, command)?;
                one(Field::ProblemWhy, why)?;
            }
            Problem::Stalled { command, .. } | Problem::TimedOut { command, .. } => {
                one(Field::ProblemCommand, command)?
            }
            Problem::GaveUp { command, command_kind, .. } => {
                one(Field::ProblemCommand, command)?;
                one(Field::Label, command_kind)?;
            }
            Problem::StaleDecision { task, .. } => one(Field::Label, task)?,
            Problem::Cancelled { why, .. } => one(Field::ProblemWhy, why)?,
            Problem::TaskClass { task, method, refines, not, .. } => {
                one(Field::Label, task)?;
                one(Field::Method, method)?;
                one(Field::Label, refines)?;
                one(Field::Label, not)?;
            }
            Problem::StepBudget { .. } | Problem::UnknownStatus { .. } => {}
        },
        _ => {}
    }
    Ok(())
}

/// The reader's check: every capped text of the line at `line` within its cap.
pub(crate) fn check(line: usize, e: &mut Event) -> Result<(), LogError> {
    visit(e, &mut |field, s| {
        if s.len() > field.cap() {
            return Err(LogError::Rule {
                line,
                field: field.to_string(),
                what: format!("{} bytes long; at most {} are allowed", s.len(), field.cap()),
            });
        }
        Ok(None)
    })
}

/// The writer's rule: texts the domain made are truncated to their cap
/// (ending in `…`); header values over their cap are refused.
pub(crate) fn enforce(e: &mut Event) -> Result<(), LogError> {
    visit(e, &mut |field, s| {
        let cap = field.cap();
        if s.len() <= cap {
            return Ok(None);
        }
        if let Some(name) = field.chosen_by_caller() {
            return Err(LogError::HeaderName { field: name, len: s.len(), cap });
        }
        Ok(Some(truncate(s, cap)))
    })
}

/// `s` cut to at most `cap` bytes at a character boundary, ending in `…`.
pub(crate) fn truncate(s: &str, cap: usize) -> String {
    let mut end = cap.saturating_sub(ELLIPSIS.len()).min(s.len());
    while !s.is_char_boundary(end) {
        end -= 1;
    }
    format!("{}{ELLIPSIS}", &s[..end])
}

/// A message cut for an error text: a parser quoting a megabyte-long value
/// must not make a megabyte-long error.
pub(crate) fn shorten(s: &str) -> Cow<'_, str> {
    const KEEP: usize = 300;
    if s.len() <= KEEP {
        Cow::Borrowed(s)
    } else {
        Cow::Owned(format!("{} ({} bytes in all)", truncate(s, KEEP), s.len()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::event::{Candidate, RunHeader};
    use rae::ChoiceBy;
    use serde_json::json;

    fn decision(label: String, instance: String) -> Event {
        Event::Decision {
            decision: 0,
            root: 0,
            task: json!(1),
            label,
            candidates: vec![
                Candidate { instance: "a".into(), q: 0.0, visits: 0 },
                Candidate { instance, q: 0.0, visits: 0 },
            ],
            chosen: 0,
            by: ChoiceBy::First,
            wall: None,
            rollouts: 0,
            recorded: 0,
        }
    }

    #[test]
    fn truncation_keeps_whole_characters_within_the_cap() {
        let s = "é".repeat(1000);
        let t = truncate(&s, 100);
        assert!(t.len() <= 100 && t.ends_with(ELLIPSIS), "{}", t.len());
        assert!(t.starts_with("éé"));
        assert_eq!(truncate("abcdef", 5), "ab…");
        assert!(shorten(&"x".repeat(1 << 20)).len() < 400);
        assert_eq!(shorten("short"), "short");
    }

    #[test]
    fn the_reader_refuses_and_the_writer_truncates_labels() {
        let mut e = decision("ok".into(), "i".repeat(LABEL_CAP + 1));
        let err = check(7, &mut e.clone()).unwrap_err();
        assert!(
            matches!(err, LogError::Rule { line: 7, ref field, .. } if field == "candidates[1].instance"),
            "{err}"
        );
        enforce(&mut e).unwrap();
        let Event::Decision { candidates, .. } = &e else { unreachable!() };
        assert!(candidates[1].instance.len() <= LABEL_CAP);
        check(7, &mut e).unwrap();
        // At the cap is fine.
        check(1, &mut decision("l".repeat(LABEL_CAP), "i".into())).unwrap();
        let mut long = decision("l".repeat(LABEL_CAP + 1), "i".into());
        assert!(
            matches!(check(1, &mut long), Err(LogError::Rule { ref field, .. }) if field == "label")
        );
    }

    #[test]
    fn header_names_over_their_cap_are_refused_on_both_sides() {
        let header = RunHeader { name: "n".repeat(NAME_CAP + 1), ..RunHeader::default() };
        let mut e = Event::Run { schema_version: 2, producer: "p".into(), header };
        let err = enforce(&mut e.clone()).unwrap_err();
        assert!(matches!(err, LogError::HeaderName { field: "header.name", .. }), "{err}");
        assert!(err.is_bad_input());
        let err = check(1, &mut e).unwrap_err();
        assert!(err.to_string().contains("`header.name`"), "{err}");
    }

    #[test]
    fn messages_and_failures_are_capped() {
        let long = "m".repeat(MESSAGE_CAP + 1);
        let mut p = Event::Problem {
            problem: Problem::Panic { root: 0, method: "m".into(), message: long.clone() },
        };
        assert!(
            matches!(check(3, &mut p.clone()), Err(LogError::Rule { ref field, .. }) if field == "problem.message")
        );
        enforce(&mut p).unwrap();
        check(3, &mut p).unwrap();
        let mut r = Event::RootEnded {
            root: 0,
            event: false,
            ok: false,
            failure: Some(opmodel::Fail::because(long)),
            utility: 0.0,
            reward: 0.0,
        };
        assert!(
            matches!(check(3, &mut r.clone()), Err(LogError::Rule { ref field, .. }) if field == "failure.why")
        );
        enforce(&mut r).unwrap();
        check(3, &mut r).unwrap();
    }
}
