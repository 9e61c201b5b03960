//! Any domain's tasks, commands and observations as ROS 2 message fields,
//! through their serde form: a variant `CollectObj(Robot(1), TableId(2))`
//! is the name `collect_obj` and the arguments `[1,2]` (JSON); a unit
//! variant has the arguments `null`.

use serde::de::DeserializeOwned;
use serde::Serialize;
use serde_json::Value;
use thiserror::Error;

/// A name or its arguments do not make a value of the domain.
#[derive(Debug, Error, PartialEq)]
pub enum NameError {
    /// The value has no variant form (not an enum of the domain).
    #[error("{0} is not an enum variant: it has no name to send")]
    NotAVariant(String),
    /// The arguments are not JSON.
    #[error("{what} '{name}': its arguments are not JSON ({why})")]
    BadJson {
        /// Task, command or observations.
        what: &'static str,
        /// The name.
        name: String,
        /// The parser's message.
        why: String,
    },
    /// The domain has no such name, or the arguments do not fit it.
    #[error("{what} '{name}' with arguments {args}: {why}")]
    Unknown {
        /// Task or command.
        what: &'static str,
        /// The name.
        name: String,
        /// The arguments as given.
        args: String,
        /// What serde said (the known names, the field that does not fit).
        why: String,
    },
    /// A result's or event's observations are not JSON or do not fit the domain.
    #[error("observations_json {json} does not parse as the domain's observations: {why}")]
    BadObservations {
        /// The text as given (its first 200 characters).
        json: String,
        /// What serde said.
        why: String,
    },
}

/// `CollectAllObjs` → `collect_all_objs`.
pub fn snake(camel: &str) -> String {
    let mut out = String::with_capacity(camel.len() + 4);
    for (i, ch) in camel.chars().enumerate() {
        if ch.is_ascii_uppercase() {
            if i > 0 {
                out.push('_');
            }
            out.push(ch.to_ascii_lowercase());
        } else {
            out.push(ch);
        }
    }
    out
}

/// `collect_all_objs` → `CollectAllObjs`.
pub fn camel(snake: &str) -> String {
    snake
        .split('_')
        .map(|part| {
            let mut c = part.chars();
            match c.next() {
                Some(f) => f.to_ascii_uppercase().to_string() + c.as_str(),
                None => String::new(),
            }
        })
        .collect()
}

/// A variant's name (snake_case) and arguments (JSON).
pub fn split<T: Serialize + std::fmt::Debug>(value: &T) -> Result<(String, String), NameError> {
    let not = || NameError::NotAVariant(format!("{value:?}"));
    match serde_json::to_value(value).map_err(|_| not())? {
        Value::String(name) => Ok((snake(&name), "null".into())),
        Value::Object(map) if map.len() == 1 => {
            let (name, args) = map.into_iter().next().ok_or_else(not)?;
            Ok((snake(&name), args.to_string()))
        }
        _ => Err(not()),
    }
}

/// The value a name and its arguments make (`what` names it in errors).
pub fn join<T: DeserializeOwned>(
    what: &'static str,
    name: &str,
    args_json: &str,
) -> Result<T, NameError> {
    let trimmed = args_json.trim();
    let args = if trimmed.is_empty() {
        Value::Null
    } else {
        serde_json::from_str(trimmed).map_err(|e| NameError::BadJson {
            what,
            name: name.to_string(),
            why: e.to_string(),
        })?
    };
    let variant = camel(name);
    let value = match args {
        Value::Null => Value::String(variant),
        args => Value::Object([(variant, args)].into_iter().collect()),
    };
    serde_json::from_value(value).map_err(|e| NameError::Unknown {
        what,
        name: name.to_string(),
        args: trimmed.to_string(),
        why: snake_quoted(&e.to_string().replace("unknown variant", "unknown name")),
    })
}

/// serde quotes variant names in backticks (`CollectObj`): show them as the
/// names a ROS peer sends (`collect_obj`).
fn snake_quoted(message: &str) -> String {
    message
        .split('`')
        .enumerate()
        .map(|(i, part)| {
            let ident = part.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
            if i % 2 == 1 && ident && part.starts_with(|c: char| c.is_ascii_uppercase()) {
                snake(part)
            } else {
                part.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("`")
}

/// A JSON array of observations (empty text: none).
pub fn observations<O: DeserializeOwned>(json: &str) -> Result<Vec<O>, NameError> {
    if json.trim().is_empty() {
        return Ok(Vec::new());
    }
    serde_json::from_str(json).map_err(|e| NameError::BadObservations {
        json: json.chars().take(200).collect(),
        why: e.to_string(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Deserialize;

    #[derive(Debug, PartialEq, Serialize, Deserialize)]
    enum Task {
        CollectAllObjs(u8),
        GoTo(u8, String),
        Recharge,
    }

    #[test]
    fn names_round_trip() {
        for t in [Task::CollectAllObjs(1), Task::GoTo(2, "office".into()), Task::Recharge] {
            let (name, args) = split(&t).unwrap();
            assert_eq!(join::<Task>("task", &name, &args).unwrap(), t);
        }
        assert_eq!(
            split(&Task::CollectAllObjs(1)).unwrap(),
            ("collect_all_objs".into(), "1".into())
        );
        assert_eq!(join::<Task>("task", "recharge", "").unwrap(), Task::Recharge);
    }

    #[test]
    fn bad_names_say_what_is_wrong() {
        let e = join::<Task>("task", "fly", "1").unwrap_err().to_string();
        assert!(e.contains("task 'fly'") && e.contains("unknown name"), "{e}");
        assert!(e.contains("`collect_all_objs`") && e.contains("`go_to`"), "{e}");
        let e = join::<Task>("task", "go_to", "[1,").unwrap_err().to_string();
        assert!(e.contains("not JSON"), "{e}");
        let e = join::<Task>("task", "go_to", "[1]").unwrap_err().to_string();
        assert!(e.contains("go_to"), "{e}");
        assert!(observations::<Task>("{").is_err());
        // Observations are no name with arguments: the text names them as what they are.
        let e = observations::<Task>(r#"[{"Fly": 1}]"#).unwrap_err().to_string();
        assert!(
            e.starts_with(r#"observations_json [{"Fly": 1}] "#) && !e.contains("arguments"),
            "{e}"
        );
        assert!(e.contains("unknown variant `Fly`"), "{e}");
        assert_eq!(observations::<Task>("").unwrap(), vec![]);
    }
}
