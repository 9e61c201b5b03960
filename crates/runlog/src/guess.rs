//! Naming the field a serde error is about when serde cannot say: a log
//! line is an internally tagged enum, which serde reads whole before it
//! looks at a field, so its errors carry neither a path nor a useful
//! column. The error's text still quotes the offending value (`invalid
//! type: string "NaN", expected u32`): the first field holding that value
//! is the one at fault.

use serde_json::Value;

/// The value an `invalid type` or `invalid value` message quotes.
fn quoted(message: &str) -> Option<Value> {
    if let Some((_, r)) = message.split_once("unknown variant `") {
        return r.split('`').next().map(|s| Value::String(s.to_string()));
    }
    let rest = message
        .split_once("invalid type: ")
        .or_else(|| message.split_once("invalid value: "))
        .map(|(_, r)| r)?;
    let what = rest.split(", expected").next()?.trim();
    let inner = |s: &str| s.trim_matches(|c| c == '`' || c == '"').to_string();
    if let Some(s) = what.strip_prefix("string ") {
        return Some(Value::String(inner(s)));
    }
    if let Some(s) = what.strip_prefix("boolean ") {
        return inner(s).parse().ok().map(Value::Bool);
    }
    if let Some(s) = what.strip_prefix("integer ").or_else(|| what.strip_prefix("floating point "))
    {
        return serde_json::from_str(&inner(s)).ok();
    }
    (what == "null").then_some(Value::Null)
}

fn same(a: &Value, b: &Value) -> bool {
    match (a.as_f64(), b.as_f64()) {
        (Some(x), Some(y)) => x == y,
        _ => a == b,
    }
}

fn find(v: &Value, want: &Value, path: &mut String) -> bool {
    match v {
        Value::Object(m) => m.iter().filter(|(k, _)| k.as_str() != "type").any(|(k, x)| {
            let len = path.len();
            if !path.is_empty() {
                path.push('.');
            }
            path.push_str(k);
            let found = same(x, want) || find(x, want, path);
            if !found {
                path.truncate(len);
            }
            found
        }),
        Value::Array(a) => a.iter().enumerate().any(|(i, x)| {
            let len = path.len();
            path.push_str(&format!("[{i}]"));
            let found = same(x, want) || find(x, want, path);
            if !found {
                path.truncate(len);
            }
            found
        }),
        _ => false,
    }
}

/// The path (below `v`) of the field serde's `message` is about, if the
/// message quotes a value that one field of `v` holds.
pub(crate) fn field_of(v: &Value, message: &str) -> Option<String> {
    let want = quoted(message)?;
    let mut path = String::new();
    (find(v, &want, &mut path) && !path.is_empty()).then_some(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_quoted_value_names_its_field() {
        let v: Value = serde_json::from_str(r#"{"type":"x","a":1,"b":{"c":[0,"NaN"]}}"#).unwrap();
        let m = r#"invalid type: string "NaN", expected u32"#;
        assert_eq!(field_of(&v, m).as_deref(), Some("b.c[1]"));
        assert_eq!(field_of(&v, "invalid value: integer `1`, expected ...").as_deref(), Some("a"));
        assert_eq!(field_of(&v, "missing field `z`"), None);
    }
}
