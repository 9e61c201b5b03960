//! What the harness requires of each case's outcome: no panic, no hang,
//! no impossible value accepted, and every rejection with exit code 2
//! naming its field (or, for a raw byte mutation, its line).

use crate::case::Case;
use crate::class::{Class, Kind, Stage};
use crate::site::{leaf_name, parent};
use crate::target::Outcome;
use std::fmt;

/// A way a case can fail the harness.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Failure {
    /// A panic reached the harness's `catch_unwind`.
    Panic,
    /// The program caught a panic (or a domain bug) itself and went on.
    CaughtPanic,
    /// The case did not end within the hang limit.
    Hang,
    /// A value that must be rejected was accepted.
    WronglyAccepted,
    /// A rejection whose exit code is not 2.
    NotExit2,
    /// A rejection that names neither the field nor a line.
    FieldNotNamed,
}

impl Failure {
    /// Its name in reports and regression files.
    pub fn name(self) -> &'static str {
        match self {
            Failure::Panic => "panic",
            Failure::CaughtPanic => "caught_panic",
            Failure::Hang => "hang",
            Failure::WronglyAccepted => "wrongly_accepted",
            Failure::NotExit2 => "not_exit_2",
            Failure::FieldNotNamed => "field_not_named",
        }
    }

    /// The failure named `name`.
    pub fn from_name(name: &str) -> Option<Failure> {
        [
            Failure::Panic,
            Failure::CaughtPanic,
            Failure::Hang,
            Failure::WronglyAccepted,
            Failure::NotExit2,
            Failure::FieldNotNamed,
        ]
        .into_iter()
        .find(|f| f.name() == name)
    }
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Whether the rejection's text `text` names the case's field: its path,
/// its name in backquotes, the field holding it in backquotes, an
/// element of an array holding it (`state.objects[3]`), or the name of
/// the table or object it belongs to. A deleted or duplicated element of
/// a log line may show only where the log stops adding up: any field and
/// line named will do. For a raw byte mutation: a line number, a missing
/// field by name, or (for an empty input) that it is empty.
pub fn names_field(case: &Case, out: &Outcome, text: &str) -> bool {
    let line = out.error_line.is_some_and(|l| l >= 1 && text.contains(&l.to_string()));
    let Some(path) = case.field.as_deref() else {
        let empty = case.input.iter().all(u8::is_ascii_whitespace) && text.contains("empty");
        return line || empty || text.contains("missing field `");
    };
    let leaf = leaf_name(path);
    let structural = matches!(case.class, Class::Deleted | Class::Duplicated);
    if structural
        && case.kind == Kind::Log
        && path.ends_with(']')
        && line
        && text.contains("field `")
    {
        return true;
    }
    let mut up = parent(path);
    let mut element = false;
    while !up.is_empty() {
        element |= up.ends_with(']') && text.contains(up);
        up = parent(up);
    }
    let direct = parent(path);
    text.contains(path)
        || [
            format!("`{leaf}`"),
            format!(".{leaf}`"),
            format!("`{leaf}["),
            format!(".{leaf}["),
            format!("`{leaf} ="),
        ]
        .iter()
        .any(|p| text.contains(p.as_str()))
        || (!direct.is_empty() && text.contains(&format!("`{direct}`")))
        || element
        || case.aliases.iter().any(|a| text.contains(a.as_str()))
}

/// The failures of one finished case (a panic or a hang is judged where
/// it is caught).
pub fn judge(case: &Case, out: &Outcome) -> Vec<(Failure, String)> {
    let mut failures = Vec::new();
    if !out.caught.is_empty() {
        failures.push((Failure::CaughtPanic, out.caught.join("; ")));
    }
    match (&out.error, out.stage) {
        (None, _) | (_, Stage::Accepted) => {
            if case.must_reject {
                failures.push((Failure::WronglyAccepted, "accepted".into()));
            }
        }
        (Some(e), stage) => {
            let text = format!("{e:#}");
            let code = rae_cli::exit::exit_code(e);
            if code != rae_cli::exit::BAD_INPUT {
                failures.push((Failure::NotExit2, format!("exit {code} at {stage}: {text}")));
            }
            if !names_field(case, out, &text) {
                failures.push((Failure::FieldNotNamed, format!("at {stage}: {text}")));
            }
        }
    }
    failures
}

#[cfg(test)]
mod tests {
    use super::*;

    fn case(class: Class, field: Option<&str>, must_reject: bool) -> Case {
        Case {
            kind: Kind::Scenario,
            base: "s.toml".into(),
            class,
            field: field.map(String::from),
            line: None,
            aliases: vec!["`table_1`".into()],
            what: String::new(),
            must_reject,
            payload: false,
            input: b"x = 1\n".to_vec(),
        }
    }

    fn rejected(text: &str, line: Option<usize>) -> Outcome {
        let e = mobipick::ScenarioError::Parse {
            file: "s.toml".into(),
            line: line.unwrap_or(0),
            message: text.into(),
        };
        Outcome {
            stage: Stage::Parse,
            error: Some(e.into()),
            error_kind: String::new(),
            error_line: line,
            caught: vec![],
        }
    }

    #[test]
    fn an_accepted_case_that_must_be_rejected_fails() {
        let out = Outcome {
            stage: Stage::Accepted,
            error: None,
            error_kind: String::new(),
            error_line: None,
            caught: vec![],
        };
        let f = judge(&case(Class::Nan, Some("limit"), true), &out);
        assert_eq!(f.iter().map(|x| x.0).collect::<Vec<_>>(), vec![Failure::WronglyAccepted]);
        assert!(judge(&case(Class::Deleted, Some("limit"), false), &out).is_empty());
        let caught = Outcome { caught: vec!["boom".into()], ..out };
        assert_eq!(
            judge(&case(Class::Deleted, Some("limit"), false), &caught)[0].0,
            Failure::CaughtPanic
        );
    }

    #[test]
    fn a_rejection_must_name_the_field_or_the_line() {
        let c = case(Class::Huge, Some("objects[2].size[1]"), true);
        let named = |text: &str| names_field(&c, &rejected(text, Some(3)), text);
        assert!(named("`objects[2].size[1]`: must be in (0, 5] m"));
        assert!(named("missing field `size`"));
        assert!(named("`objects[2]`: overlaps"));
        assert!(named("table `table_1` overlaps table `t2`"));
        assert!(!named("invalid type: floating point, expected u32"));
        let raw = case(Class::ByteFlip, None, false);
        assert!(names_field(&raw, &rejected("s.toml:3: bad", Some(3)), "s.toml:3: bad"));
        assert!(!names_field(&raw, &rejected("s.toml: bad", Some(0)), "s.toml: bad"));
        // A scenario error is bad input: exit 2; its text must still name the field.
        let f = judge(&c, &rejected("nothing useful", Some(0)));
        assert_eq!(f.iter().map(|x| x.0).collect::<Vec<_>>(), vec![Failure::FieldNotNamed]);
    }
}
