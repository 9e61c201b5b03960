//! The Foxglove layout shipped in `docs/foxglove/layout.json` names only
//! topics a run's export writes, and every panel it lays out exists.

use mobipick_foxglove::Topic;
use serde_json::Value;
use std::collections::BTreeSet;
use std::path::PathBuf;

fn layout() -> Value {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../docs/foxglove/layout.json");
    let text = std::fs::read_to_string(&path).expect("the layout file is in docs/foxglove");
    serde_json::from_str(&text).expect("the layout is JSON")
}

/// Every topic a panel of the layout refers to: 3D panels' `topics` keys,
/// the log panel's `topicToRender`, raw-message `topicPath`s and plot
/// paths (a message path starts with its topic, up to `.` or `{`), and any
/// other string field whose name ends in `Topic`.
fn topics_named(v: &Value, key: Option<&str>, out: &mut BTreeSet<String>) {
    let topic_of = |path: &str| {
        let end = path[1..].find(['.', '{', '[']).map_or(path.len(), |k| k + 1);
        path[..end].to_string()
    };
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                if k == "topics" {
                    if let Value::Object(t) = x {
                        out.extend(t.keys().cloned());
                    }
                }
                topics_named(x, Some(k), out);
            }
        }
        Value::Array(a) => a.iter().for_each(|x| topics_named(x, key, out)),
        Value::String(s) => {
            let k = key.unwrap_or_default();
            let named = ["topicToRender", "topicPath", "value", "diffTopicPath"].contains(&k)
                || k.ends_with("Topic");
            if named && s.starts_with('/') {
                out.insert(topic_of(s));
            }
        }
        _ => {}
    }
}

#[test]
fn the_layout_names_only_topics_the_export_writes() {
    let l = layout();
    let mut named = BTreeSet::new();
    topics_named(&l, None, &mut named);
    let written: BTreeSet<String> = Topic::ALL
        .iter()
        .map(|t| t.name().to_string())
        .chain(runlog::BUILTIN_TOPICS.iter().map(|t| t.to_string()))
        .collect();
    assert!(named.contains("/lab/scene") && named.contains("/actor/log"), "{named:?}");
    let unknown: Vec<&String> = named.difference(&written).collect();
    assert!(unknown.is_empty(), "the layout names topics no export writes: {unknown:?}");
}

#[test]
fn every_panel_in_the_layout_is_configured() {
    let l = layout();
    let configured: BTreeSet<&str> =
        l["configById"].as_object().expect("configById").keys().map(String::as_str).collect();
    let mut placed = Vec::new();
    fn leaves<'a>(v: &'a Value, out: &mut Vec<&'a str>) {
        match v {
            Value::String(s) => out.push(s),
            Value::Object(m) => {
                ["first", "second"].iter().filter_map(|k| m.get(*k)).for_each(|x| leaves(x, out))
            }
            _ => {}
        }
    }
    leaves(&l["layout"], &mut placed);
    assert_eq!(placed.len(), configured.len(), "{placed:?} against {configured:?}");
    for p in placed {
        assert!(configured.contains(p), "panel {p} is laid out but not configured");
    }
}

#[test]
fn the_check_catches_a_topic_nobody_writes() {
    let mut l = layout();
    l["configById"]["Log!actor"]["topicToRender"] = Value::from("/rosout");
    let mut named = BTreeSet::new();
    topics_named(&l, None, &mut named);
    assert!(named.contains("/rosout"));
}
