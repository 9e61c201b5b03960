//! Decision files and log lines: the structured walk over a parsed JSON
//! value, and a writer that writes the value back with one edit (a value
//! replaced by raw text, which may be no JSON at all such as `NaN`; a key
//! renamed; a member or element deleted or written twice).

use crate::site::{Leaf, Meaning, SetKind, Site};
use serde_json::Value;
use std::fmt::Write as _;

/// One step of a path into a JSON value.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Seg {
    /// A member of an object.
    Key(String),
    /// An element of an array.
    Index(usize),
}

/// Where a field is: the log line (0 for a decision file), the steps to
/// it, and whether the site is the key itself (an enum variant's tag).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct JsonLoc {
    /// Index of the line in the log (0 for a decision file).
    pub line: usize,
    /// The steps from the line's (or file's) value.
    pub segs: Vec<Seg>,
    /// Whether the site is the last step's key, not its value.
    pub is_key: bool,
}

/// What a schema says about a field, given its steps (and whether it is a key).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Meta {
    /// Its set, if any.
    pub set: Option<SetKind>,
    /// Its id kind, if any.
    pub id: Option<crate::site::IdKind>,
    /// What a number in it means.
    pub meaning: Meaning,
    /// Whether it lies in a domain payload of a log.
    pub payload: bool,
}

impl Meta {
    /// A field with nothing special about it (a number in it is a value).
    pub const PLAIN: Meta = Meta { set: None, id: None, meaning: Meaning::Value, payload: false };

    /// A number of this meaning.
    pub fn number(meaning: Meaning) -> Meta {
        Meta { meaning, ..Meta::PLAIN }
    }

    /// An enum tag.
    pub fn tag() -> Meta {
        Meta { set: Some(SetKind::Tag), ..Meta::PLAIN }
    }

    /// An id of this kind.
    pub fn id(id: crate::site::IdKind) -> Meta {
        Meta { id: Some(id), meaning: Meaning::Integer, ..Meta::PLAIN }
    }
}

/// A path as text: `record.entries[6].command.cost`.
pub fn path_text(segs: &[Seg]) -> String {
    let mut s = String::new();
    for seg in segs {
        match seg {
            Seg::Key(k) if s.is_empty() => s.push_str(k),
            Seg::Key(k) => {
                s.push('.');
                s.push_str(k);
            }
            Seg::Index(i) => {
                let _ = write!(s, "[{i}]");
            }
        }
    }
    s
}

/// The path with indices dropped and cut to `depth` steps: a site's group.
pub fn group_of(segs: &[Seg], depth: usize) -> String {
    let mut s = String::new();
    for seg in segs.iter().take(depth) {
        match seg {
            Seg::Key(k) => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push_str(k);
            }
            Seg::Index(_) => s.push_str("[]"),
        }
    }
    s
}

/// Whether an object is an externally tagged enum value (one member whose
/// key is a variant name): its key is then a tag site.
fn variant_key(map: &serde_json::Map<String, Value>, tagged_lowercase: bool) -> bool {
    map.len() == 1
        && map
            .keys()
            .next()
            .is_some_and(|k| k.starts_with(|c: char| c.is_ascii_uppercase()) || tagged_lowercase)
}

/// Every site of `value` (on log line `line`); `meta` classifies a path,
/// `lowercase_tags` says which one-member objects are enums even with a
/// lowercase key (a record's entries), `depth` cuts groups.
pub fn sites(
    value: &Value,
    line: usize,
    meta: &dyn Fn(&[Seg], bool) -> Meta,
    lowercase_tags: &dyn Fn(&[Seg]) -> bool,
    depth: usize,
) -> Vec<Site<JsonLoc>> {
    let mut out = Vec::new();
    let mut segs = Vec::new();
    walk(value, line, &mut segs, meta, lowercase_tags, depth, &mut out);
    out
}

fn push(
    out: &mut Vec<Site<JsonLoc>>,
    v: &Value,
    line: usize,
    segs: &[Seg],
    is_key: bool,
    m: Meta,
    depth: usize,
) {
    let leaf = match v {
        _ if is_key => match segs.last() {
            Some(Seg::Key(k)) => Leaf::Text(k.clone()),
            _ => Leaf::Other,
        },
        Value::Number(n) => Leaf::Number { value: n.as_f64().unwrap_or(0.0), integer: !n.is_f64() },
        Value::String(s) => Leaf::Text(s.clone()),
        _ => Leaf::Other,
    };
    // An enum tag is changed only as a tag; a free-text string not at all.
    let set = match (&leaf, m.set) {
        (Leaf::Text(_), Some(SetKind::Tag)) => Some(SetKind::Tag),
        (Leaf::Number { .. }, s @ Some(SetKind::Pan | SetKind::Lift)) => s,
        _ => None,
    };
    let id = if matches!(leaf, Leaf::Number { .. }) { m.id } else { None };
    out.push(Site {
        path: path_text(segs),
        loc: JsonLoc { line, segs: segs.to_vec(), is_key },
        leaf,
        set,
        id,
        meaning: m.meaning,
        removable: !is_key && !segs.is_empty(),
        payload: m.payload,
        // Camera views are few among many tags: a group of their own.
        group: match set {
            Some(SetKind::Pan | SetKind::Lift) => format!("{}#view", group_of(segs, depth)),
            _ => group_of(segs, depth),
        },
    });
}

fn walk(
    v: &Value,
    line: usize,
    segs: &mut Vec<Seg>,
    meta: &dyn Fn(&[Seg], bool) -> Meta,
    lowercase_tags: &dyn Fn(&[Seg]) -> bool,
    depth: usize,
    out: &mut Vec<Site<JsonLoc>>,
) {
    if !segs.is_empty() {
        push(out, v, line, segs, false, meta(segs, false), depth);
    }
    match v {
        Value::Object(map) => {
            let tagged = variant_key(map, lowercase_tags(segs));
            for (k, child) in map {
                segs.push(Seg::Key(k.clone()));
                if tagged {
                    push(out, child, line, segs, true, meta(segs, true), depth);
                }
                walk(child, line, segs, meta, lowercase_tags, depth, out);
                segs.pop();
            }
        }
        Value::Array(items) => {
            for (i, child) in items.iter().enumerate() {
                segs.push(Seg::Index(i));
                walk(child, line, segs, meta, lowercase_tags, depth, out);
                segs.pop();
            }
        }
        _ => {}
    }
}

/// One change to write.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Edit {
    /// The value becomes this raw text.
    Replace(String),
    /// The key (the last step) becomes this one.
    Rename(String),
    /// The member or element goes.
    Delete,
    /// The member or element is written twice.
    Duplicate,
}

/// `value` as compact JSON, with `edit` at `target` (a non-empty path).
pub fn write(value: &Value, target: &[Seg], edit: &Edit) -> String {
    let mut out = String::new();
    write_at(&mut out, value, target, edit);
    out
}

fn plain(out: &mut String, v: &Value) {
    out.push_str(&serde_json::to_string(v).unwrap_or_default());
}

/// How many times a member or element is written: once, or as the edit
/// says when it is the target.
fn times(edit: &Edit, target: bool) -> usize {
    match edit {
        Edit::Delete if target => 0,
        Edit::Duplicate if target => 2,
        _ => 1,
    }
}

fn write_at(out: &mut String, v: &Value, target: &[Seg], edit: &Edit) {
    let Some((first, rest)) = target.split_first() else {
        match edit {
            Edit::Replace(raw) => out.push_str(raw),
            _ => plain(out, v),
        }
        return;
    };
    match v {
        Value::Object(map) => {
            out.push('{');
            let mut sep = "";
            for (k, child) in map {
                let on = matches!(first, Seg::Key(t) if t == k);
                for _ in 0..times(edit, on && rest.is_empty()) {
                    out.push_str(sep);
                    sep = ",";
                    let key = match edit {
                        Edit::Rename(new) if on && rest.is_empty() => new.as_str(),
                        _ => k.as_str(),
                    };
                    plain(out, &Value::String(key.to_string()));
                    out.push(':');
                    if on && !matches!(edit, Edit::Rename(_) if rest.is_empty()) {
                        write_at(out, child, rest, edit);
                    } else {
                        plain(out, child);
                    }
                }
            }
            out.push('}');
        }
        Value::Array(items) => {
            out.push('[');
            let mut sep = "";
            for (i, child) in items.iter().enumerate() {
                let on = matches!(first, Seg::Index(t) if *t == i);
                for _ in 0..times(edit, on && rest.is_empty()) {
                    out.push_str(sep);
                    sep = ",";
                    if on {
                        write_at(out, child, rest, edit);
                    } else {
                        plain(out, child);
                    }
                }
            }
            out.push(']');
        }
        _ => plain(out, v),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn k(s: &str) -> Seg {
        Seg::Key(s.into())
    }

    #[test]
    fn edits_change_one_place() {
        let v = json!({"a": [1, {"Drive": [1, 2]}], "b": 2.5});
        let at = [k("a"), Seg::Index(1), k("Drive"), Seg::Index(0)];
        assert_eq!(
            write(&v, &at, &Edit::Replace("NaN".into())),
            r#"{"a":[1,{"Drive":[NaN,2]}],"b":2.5}"#
        );
        let tag = [k("a"), Seg::Index(1), k("Drive")];
        assert_eq!(
            write(&v, &tag, &Edit::Rename("Fly".into())),
            r#"{"a":[1,{"Fly":[1,2]}],"b":2.5}"#
        );
        assert_eq!(write(&v, &[k("b")], &Edit::Delete), r#"{"a":[1,{"Drive":[1,2]}]}"#);
        assert_eq!(
            write(&v, &[k("b")], &Edit::Duplicate),
            r#"{"a":[1,{"Drive":[1,2]}],"b":2.5,"b":2.5}"#
        );
        assert_eq!(
            write(&v, &[k("a"), Seg::Index(0)], &Edit::Delete),
            r#"{"a":[{"Drive":[1,2]}],"b":2.5}"#
        );
    }

    #[test]
    fn the_walk_sees_values_keys_and_tags() {
        let v = json!({"task": {"Drive": [1, {"Scan": 0}]}, "t": 1.5, "s": "x"});
        let s = sites(
            &v,
            3,
            &|_, is_key| if is_key { Meta::tag() } else { Meta::PLAIN },
            &|_| false,
            2,
        );
        let paths: Vec<(String, bool)> = s.iter().map(|s| (s.path.clone(), s.loc.is_key)).collect();
        for p in ["task", "task.Drive", "task.Drive[0]", "task.Drive[1].Scan", "t", "s"] {
            assert!(paths.contains(&(p.to_string(), false)), "{p} in {paths:?}");
        }
        assert!(paths.contains(&("task.Drive".to_string(), true)));
        assert!(paths.contains(&("task.Drive[1].Scan".to_string(), true)));
        assert!(s.iter().all(|s| s.loc.line == 3));
        let t = s.iter().find(|s| s.path == "t").unwrap();
        assert_eq!(t.leaf, Leaf::Number { value: 1.5, integer: false });
        assert_eq!(t.group, "t");
    }
}
