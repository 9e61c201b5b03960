//! Where two JSON trees of a state differ, as field paths (`robot.pose`,
//! `objects[2].on`): the leaves that differ, whether a path is covered by
//! others, and a set of leaves named by the shallowest fields they fill.

use serde_json::Value;
use std::collections::BTreeSet;

/// The path of the whole state.
pub(super) const ROOT: &str = "";

fn child(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_string()
    } else {
        format!("{path}.{key}")
    }
}

fn index(path: &str, i: usize) -> String {
    format!("{path}[{i}]")
}

/// The paths of the leaves where `a` and `b` differ. Where their shapes
/// differ (an object against a number, arrays of other lengths, other
/// keys), the node itself counts as the leaf.
pub(super) fn changed(a: &Value, b: &Value) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    walk(a, b, ROOT, &mut out);
    out
}

fn walk(a: &Value, b: &Value, path: &str, out: &mut BTreeSet<String>) {
    match (a, b) {
        (Value::Object(x), Value::Object(y)) if x.len() == y.len() && x.keys().eq(y.keys()) => {
            for (k, va) in x {
                walk(va, &y[k], &child(path, k), out);
            }
        }
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => {
            for (i, (va, vb)) in x.iter().zip(y).enumerate() {
                walk(va, vb, &index(path, i), out);
            }
        }
        _ if a == b => {}
        _ => {
            out.insert(path.to_string());
        }
    }
}

/// Whether `p` lies inside `q` (or is it): `robot.pose.x` inside `robot.pose`.
fn within(p: &str, q: &str) -> bool {
    q.is_empty()
        || p == q
        || p.strip_prefix(q).is_some_and(|rest| rest.starts_with('.') || rest.starts_with('['))
}

/// Whether any of `others` touches `p`: is it, holds it or lies inside it.
pub(super) fn covered(p: &str, others: &BTreeSet<String>) -> bool {
    others.iter().any(|q| within(p, q) || within(q, p))
}

/// `leaves` named by the shallowest nodes of `tree` all of whose leaves
/// are among them (`robot.pose` for its `x`, `y` and `theta`); leaves the
/// tree does not hold are named as they are.
pub(super) fn named(tree: &Value, leaves: &BTreeSet<String>) -> Vec<String> {
    let mut out = Vec::new();
    collapse(tree, ROOT, leaves, &mut out);
    for l in leaves {
        if !out.iter().any(|o| within(l, o)) {
            out.push(l.clone());
        }
    }
    out
}

/// Appends the names under `path` and says whether the whole node is named.
fn collapse(tree: &Value, path: &str, leaves: &BTreeSet<String>, out: &mut Vec<String>) -> bool {
    if leaves.contains(path) {
        out.push(path.to_string());
        return true;
    }
    let mark = out.len();
    let children: Vec<(String, &Value)> = match tree {
        Value::Object(m) => m.iter().map(|(k, v)| (child(path, k), v)).collect(),
        Value::Array(a) => a.iter().enumerate().map(|(i, v)| (index(path, i), v)).collect(),
        _ => return false,
    };
    let mut all = !children.is_empty();
    for (p, v) in &children {
        all &= collapse(v, p, leaves, out);
    }
    if all {
        out.truncate(mark);
        out.push(path.to_string());
    }
    all
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn set(paths: &[&str]) -> BTreeSet<String> {
        paths.iter().map(|p| p.to_string()).collect()
    }

    #[test]
    fn leaves_that_differ_are_named_by_path() {
        let a = json!({"robot": {"pose": {"x": 1, "y": 2}, "holding": false}, "seen": [1, 2]});
        let b = json!({"robot": {"pose": {"x": 3, "y": 2}, "holding": false}, "seen": [1, 5]});
        assert_eq!(changed(&a, &b), set(&["robot.pose.x", "seen[1]"]));
        let c = json!({"robot": {"pose": null, "holding": false}, "seen": [1]});
        assert_eq!(changed(&a, &c), set(&["robot.pose", "seen"]));
        assert_eq!(changed(&json!(4), &json!(5)), set(&[ROOT]));
    }

    #[test]
    fn a_path_is_covered_by_what_holds_it_or_lies_inside_it() {
        let reported = set(&["robot.pose"]);
        assert!(covered("robot.pose.x", &reported));
        assert!(covered("robot", &reported));
        assert!(!covered("robot.poses", &reported));
        assert!(!covered("seen[1]", &reported));
        assert!(covered("seen[1]", &set(&[ROOT])));
    }

    #[test]
    fn leaves_are_named_by_the_shallowest_field_they_fill() {
        let tree = json!({"robot": {"pose": {"x": 1, "y": 2}, "holding": false}});
        let all = set(&["robot.pose.x", "robot.pose.y"]);
        assert_eq!(named(&tree, &all), ["robot.pose"]);
        assert_eq!(named(&tree, &set(&["robot.pose.x"])), ["robot.pose.x"]);
        assert_eq!(named(&tree, &set(&["robot.arm"])), ["robot.arm"]);
    }
}
