//! A decision as the planner sees it: a root task, what it did so far, the
//! current state and time. Saveable, so tests and benchmarks can replay a
//! real decision without an actor; read back with [`Decision::load_for`],
//! which checks it against the domain it will be planned with.

use crate::shared::OtherRoot;
use crate::PlanError;
use opmodel::check::{within_range, MAX_SECONDS};
use opmodel::{Domain, Frontier, Invalid, Record, Runner, Seconds, Utility};
use serde::{Deserialize, Serialize};
use std::path::Path;

mod locate;
pub use locate::path_at as json_path_at;

/// Largest decision file read (64 MiB: a record of tens of thousands of
/// commands; the shipped one is 30 kB).
pub const MAX_DECISION_BYTES: u64 = 64 << 20;

/// One decision point: choose an instance for the task at the record's frontier.
#[derive(Serialize, Deserialize)]
#[serde(bound = "", deny_unknown_fields)]
pub struct Decision<D: Domain> {
    /// The root task and what it has done so far.
    pub record: opmodel::Record<D>,
    /// The state now.
    pub state: D::State,
    /// Time since the root task started.
    pub time: Seconds,
    /// The other open root tasks the actor interleaves with this one, in
    /// the actor's order (read only with [`crate::Settings::shared_roots`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub others: Vec<OtherRoot<D>>,
}

impl<D: Domain> Decision<D> {
    /// The first decision of a fresh root task in `state`.
    pub fn fresh(root: D::Task, state: D::State) -> Decision<D> {
        Decision {
            record: Record::new(root, state.clone()),
            state,
            time: Seconds::ZERO,
            others: Vec::new(),
        }
    }

    /// Write the decision as JSON.
    pub fn save(&self, path: &Path) -> Result<(), PlanError> {
        let text = serde_json::to_string(self)
            .map_err(|cause| PlanError::Json { path: path.display().to_string(), cause })?;
        std::fs::write(path, text)
            .map_err(|cause| PlanError::Write { path: path.display().to_string(), cause })
    }

    /// Read a decision written by [`Decision::save`] and check it against
    /// `domain` ([`Decision::validate`]): how a decision from a file must be
    /// read before it is planned.
    pub fn load_for(domain: &D, path: &Path) -> Result<Decision<D>, PlanError> {
        let (file, text) = read(path)?;
        Decision::parse_for(domain, &file, &text)
    }

    /// Read a decision written by [`Decision::save`] without checking it
    /// against a domain: only for files this program wrote itself.
    pub fn load(path: &Path) -> Result<Decision<D>, PlanError> {
        let (file, text) = read(path)?;
        Decision::parse(&file, &text)
    }

    /// A decision from JSON text, checked against `domain`; `file` names
    /// the text in errors, which give the line, column and JSON path of the
    /// wrong field.
    pub fn parse_for(domain: &D, file: &str, text: &str) -> Result<Decision<D>, PlanError> {
        let decision = Decision::parse(file, text)?;
        decision.validate(domain).map_err(|e| match e {
            PlanError::Invalid { field, message, .. } => {
                let text = text.strip_prefix('\u{feff}').unwrap_or(text);
                let (line, column) = locate::line_column(text, locate::offset_of(text, &field));
                PlanError::Invalid { file: Some(file.to_string()), line, column, field, message }
            }
            other => other,
        })?;
        Ok(decision)
    }

    /// A decision from JSON text (a UTF-8 byte-order mark is skipped),
    /// unchecked; `file` names the text in errors.
    pub fn parse(file: &str, text: &str) -> Result<Decision<D>, PlanError> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let parse_error = |line, column, field: String, message: String| PlanError::Parse {
            file: file.to_string(),
            line,
            column,
            field,
            message,
        };
        if text.trim().is_empty() {
            return Err(parse_error(
                1,
                1,
                String::new(),
                "the file is empty: a decision is a JSON object with `record`, `state` and `time`"
                    .into(),
            ));
        }
        serde_json::from_str(text).map_err(|e| {
            let field = locate::path_at(text, locate::offset_at(text, e.line(), e.column()));
            let message = e.to_string();
            // serde_json appends the position, which the error says its own way.
            let message = match message.rfind(" at line ") {
                Some(i) => message[..i].to_string(),
                None => message,
            };
            parse_error(e.line(), e.column(), field, message)
        })
    }

    /// Check the decision against `domain`: the record ([`opmodel::check_record`]:
    /// the root task, the start state, every entry in order), the current
    /// state, and the time (finite, non-negative, at most
    /// [`opmodel::check::MAX_SECONDS`], no earlier than the last command's
    /// end); then replay the record with the domain's bodies, which must
    /// ask for exactly what it holds, up to its end. An error names the
    /// field as a JSON path into the decision (`state.objects[7].on`).
    pub fn validate(&self, domain: &D) -> Result<(), PlanError> {
        let invalid = |e: Invalid, prefix: &str| {
            let e = e.within(prefix);
            PlanError::Invalid {
                file: None,
                line: 0,
                column: 0,
                field: e.field,
                message: e.message,
            }
        };
        opmodel::check_record(domain, &self.record).map_err(|e| invalid(e, "record"))?;
        for (k, other) in self.others.iter().enumerate() {
            other.check(domain).map_err(|e| invalid(e, &format!("others[{k}]")))?;
        }
        domain.check_state(&self.state).map_err(|e| invalid(e, "state"))?;
        let time =
            within_range("time", self.time.0, 0.0, MAX_SECONDS).map_err(|e| invalid(e, ""))?;
        let last = self.record.commands().last().map_or(0.0, |c| c.time_after.0);
        if time < last {
            let message = format!("{time} s is before the last recorded command ended ({last} s)");
            return Err(invalid(Invalid::new("time", message), ""));
        }
        let utility = Utility::efficiency();
        let mut runner =
            Runner::new(domain, &utility, &self.record, &self.state, self.time, Frontier);
        runner.run();
        if let Some(d) = runner.divergence() {
            let field = format!("entries[{}]", d.entry);
            return Err(invalid(Invalid::new(field, d.to_string()), "record"));
        }
        Ok(())
    }
}

/// Read a decision file's text, with its name for errors.
fn read(path: &Path) -> Result<(String, String), PlanError> {
    let file = path.display().to_string();
    let io = |cause| PlanError::Io { path: file.clone(), cause };
    let parse_error = |line, column, message: String| PlanError::Parse {
        file: file.clone(),
        line,
        column,
        field: String::new(),
        message,
    };
    let bytes = match opmodel::read_capped(path, MAX_DECISION_BYTES) {
        Ok(bytes) => bytes,
        Err(opmodel::ReadError::Io(cause)) => return Err(io(cause)),
        Err(too_large) => return Err(parse_error(0, 0, too_large.to_string())),
    };
    if bytes.starts_with(&[0xff, 0xfe]) || bytes.starts_with(&[0xfe, 0xff]) {
        return Err(parse_error(
            1,
            1,
            "UTF-16 text (a UTF-16 byte-order mark): save it as UTF-8".into(),
        ));
    }
    match String::from_utf8(bytes) {
        Ok(text) => Ok((file, text)),
        Err(e) => {
            let good = e.utf8_error().valid_up_to();
            let bytes = e.as_bytes();
            // The valid prefix is text, so lines and columns can be counted in it.
            let prefix = std::str::from_utf8(&bytes[..good]).unwrap_or_default();
            let (line, column) = locate::line_column(prefix, good);
            Err(parse_error(
                line,
                column,
                format!("not UTF-8 text: byte 0x{:02x} cannot start a character", bytes[good]),
            ))
        }
    }
}

impl<D: Domain> Clone for Decision<D> {
    fn clone(&self) -> Self {
        Decision {
            record: self.record.clone(),
            state: self.state.clone(),
            time: self.time,
            others: self.others.clone(),
        }
    }
}

impl<D: Domain> std::fmt::Debug for Decision<D> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Decision")
            .field("record", &self.record)
            .field("state", &self.state)
            .field("time", &self.time)
            .field("others", &self.others)
            .finish()
    }
}
