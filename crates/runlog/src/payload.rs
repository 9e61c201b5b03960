//! A log's domain payloads (`task`, `command`, `state`) checked against the
//! domain they claim to be of: decoded as its types and passed through its
//! validation hooks (`Domain::check_task`, `check_command`, `check_state`),
//! so a log with an object id out of range or a NaN pose is refused like a
//! hand-edited decision file. The schema's own rules need no domain; these
//! do, so a reader asks for them when it knows the domain.

use crate::event::{Event, LogLine};
use crate::LogError;
use opmodel::{Domain, Invalid};
use serde::de::DeserializeOwned;
use serde_json::Value;

fn decode<T: DeserializeOwned>(line: usize, field: &str, v: &Value) -> Result<T, LogError> {
    serde_path_to_error::deserialize(v.clone()).map_err(|e| {
        let inner = e.path().to_string();
        let field = match inner.as_str() {
            "." | "" => field.to_string(),
            i if i.starts_with('[') => format!("{field}{i}"),
            i => format!("{field}.{i}"),
        };
        let message = e.into_inner().to_string();
        LogError::Rule {
            line,
            field,
            what: format!("not a value of the domain: {}", crate::limits::shorten(&message)),
        }
    })
}

fn refused(line: usize, field: &str, e: Invalid) -> LogError {
    let field = if e.field.is_empty() { field.to_string() } else { format!("{field}.{}", e.field) };
    LogError::Rule { line, field, what: e.message }
}

/// Check the payloads of the line at `line` (1-based) against `domain`.
pub fn check_payloads<D: Domain>(domain: &D, line: usize, l: &LogLine) -> Result<(), LogError> {
    let task = |v: &Value| -> Result<(), LogError> {
        let t: D::Task = decode(line, "task", v)?;
        domain.check_task(&t).map_err(|e| refused(line, "task", e))
    };
    let state = |v: &Value| -> Result<(), LogError> {
        let s: D::State = decode(line, "state", v)?;
        domain.check_state(&s).map_err(|e| refused(line, "state", e))
    };
    match &l.event {
        Event::RootSubmitted { task: t, state: s, .. }
        | Event::EventRoot { task: t, state: s, .. } => {
            task(t)?;
            state(s)
        }
        Event::Decision { task: t, .. } => task(t),
        Event::CommandDispatched { command, .. } => {
            let c: D::Command = decode(line, "command", command)?;
            domain.check_command(&c).map_err(|e| refused(line, "command", e))
        }
        Event::Observation { state: s, .. } => state(s),
        _ => Ok(()),
    }
}
