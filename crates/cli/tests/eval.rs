//! `rae eval` as a user meets it (issue 13): the quick evaluation's JSON,
//! the same numbers again (on another number of threads), four shards
//! merged into the unsharded summary, and bad flags refused with exit 2.

use serde_json::Value;
use std::path::PathBuf;
use std::process::Command;
use std::sync::OnceLock;

#[path = "support/refused.rs"]
mod refused;
use refused::{all_refused, rae};

/// A fresh folder of this test binary's.
fn temp(name: &str) -> PathBuf {
    refused::temp_in("eval", name)
}

/// Run `rae` and parse its standard output as JSON, or fail with its stderr.
fn json(args: &[&str]) -> Value {
    let (code, out, err) = rae(args);
    assert_eq!(code, 0, "rae {}: {err}", args.join(" "));
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("rae {}: {e}\n{out}", args.join(" ")))
}

/// The summary without its wall-clock section, as text: what must agree byte for byte.
fn without_timing(v: &Value) -> String {
    let mut v = v.clone();
    let timing = v.as_object_mut().expect("an object").remove("timing");
    assert!(timing.is_some(), "a summary has a timing section");
    serde_json::to_string_pretty(&v).expect("text")
}

/// `rae eval --quick --json`, run once for every test here.
fn quick() -> &'static Value {
    static QUICK: OnceLock<Value> = OnceLock::new();
    QUICK.get_or_init(|| json(&["eval", "--quick", "--json", "--jobs", "2"]))
}

#[test]
fn quick_json_has_every_field_per_mode() {
    let s = quick();
    let plan = &s["plan"];
    assert!(plan["scenarios"].as_u64().expect("scenarios") >= 30, "{plan}");
    assert!(plan["seeds"].as_u64().expect("seeds") >= 2, "{plan}");
    let runs = plan["scenarios"].as_u64().expect("n") * plan["seeds"].as_u64().expect("n");
    let modes = s["modes"].as_array().expect("modes");
    let names: Vec<(&str, Option<u64>, Option<&str>)> = modes
        .iter()
        .map(|m| (m["mode"].as_str().expect("mode"), m["rollouts"].as_u64(), m["ucb"].as_str()))
        .collect();
    assert_eq!(
        names,
        [
            ("first", None, None),
            ("random", None, None),
            ("upom", Some(100), Some("raw")),
            ("upom", Some(1000), Some("raw")),
            ("upom", Some(1000), Some("normalised"))
        ],
        "{s}"
    );
    for m in modes {
        let planned = m["mode"] == "upom";
        assert_eq!(m["rollouts"].is_null(), !planned, "{m}");
        assert!(m["rollouts"].as_u64().is_none_or(|r| r <= 1000), "{m}");
        assert_eq!(m["runs"].as_u64(), Some(runs), "{m}");
        for f in ["mean_utility", "ci95", "success_ratio", "retry_ratio", "collected_share"] {
            let x = m[f].as_f64().unwrap_or_else(|| panic!("{f} in {m}"));
            assert!(x.is_finite() && (f == "mean_utility" || x >= 0.0), "{f} = {x}");
        }
        for f in ["success_ratio", "collected_share"] {
            assert!(m[f].as_f64().is_some_and(|x| x <= 1.0), "{f} in {m}");
        }
        assert!(m["ci95"].as_f64().is_some_and(|h| h > 0.0), "{m}");
    }
    let paired = s["paired"].as_array().expect("paired");
    assert_eq!(paired.len(), 4, "random and the three UPOMs against first");
    assert!(paired.iter().all(|p| p["versus"] == "first" && p["pairs"].as_u64() == Some(runs)));
    assert_eq!(s["timing"]["modes"].as_array().map(Vec::len), Some(5));
}

#[test]
fn the_same_command_gives_the_same_numbers() {
    // One thread instead of two: the numbers may not depend on it.
    let again = json(&["eval", "--quick", "--json", "--jobs", "1"]);
    assert_eq!(without_timing(&again), without_timing(quick()));
    let other = json(&["eval", "--scenarios", "2", "--seeds", "1", "--modes", "first", "--json"]);
    let seeded = json(&[
        "eval",
        "--scenarios",
        "2",
        "--seeds",
        "1",
        "--modes",
        "first",
        "--seed",
        "2",
        "--json",
    ]);
    assert_ne!(without_timing(&other), without_timing(&seeded), "the master seed matters");
}

#[test]
fn four_shards_merge_into_the_unsharded_summary() {
    let dir = temp("shards");
    let d = dir.to_str().expect("utf-8");
    // The four shares at once, like the tasks of a job array.
    let children: Vec<_> = (1..=4)
        .map(|k| {
            Command::new(env!("CARGO_BIN_EXE_rae"))
                .args(["eval", "--quick", "--jobs", "1", "--out", d, "--json"])
                .arg(format!("--shard={k}/4"))
                .stdout(std::process::Stdio::piped())
                .stderr(std::process::Stdio::piped())
                .spawn()
                .expect("a share starts")
        })
        .collect();
    for (k, c) in children.into_iter().enumerate() {
        let c = c.wait_with_output().expect("a share runs");
        assert!(c.status.success(), "shard {}: {}", k + 1, String::from_utf8_lossy(&c.stderr));
        let v: Value = serde_json::from_slice(&c.stdout).expect("a share's JSON");
        assert_eq!(v["shard"], format!("{}/4", k + 1));
    }
    let merged = json(&["eval", "merge", d, "--json"]);
    assert_eq!(without_timing(&merged), without_timing(quick()));
    let shards = merged["timing"]["shards"].as_array().expect("shards");
    let names: Vec<&str> = shards.iter().map(|s| s["shard"].as_str().expect("name")).collect();
    assert_eq!(names, ["1/4", "2/4", "3/4", "4/4"]);

    // Without one share the merge is refused, naming it.
    std::fs::remove_file(dir.join("shard-2-of-4.json")).expect("rm");
    let (code, _, err) = rae(&["eval", "merge", d]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("2/4"), "{err}");
}

#[test]
fn bad_flags_exit_2_and_say_why() {
    let empty = temp("empty");
    let e = empty.to_str().expect("utf-8");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["eval", "--shard", "5/4", "--out", e], "--shard 5/4"),
        (vec!["eval", "--shard", "0/4", "--out", e], "1..=4"),
        (vec!["eval", "--shard", "x", "--out", e], "K/N"),
        (vec!["eval", "--shard", "2/4"], "--out"),
        (vec!["eval", "--rollouts", "0"], "--rollouts"),
        (vec!["eval", "--rollouts", "10,0"], "--rollouts"),
        (vec!["eval", "--deadline", "0"], "--deadline"),
        (vec!["eval", "--modes", "first,best"], "unknown mode `best`"),
        (vec!["eval", "--modes", "first", "--rollouts", "10"], "upom"),
        (vec!["eval", "--scenarios", "0"], "--scenarios"),
        (vec!["eval", "--seeds", "0"], "--seeds"),
        (vec!["eval", "--jobs", "0"], "--jobs"),
        (vec!["eval", "--quick", "--rollouts", "10000"], "--rollouts"),
        (vec!["eval", "merge"], "DIRS"),
        (vec!["eval", "merge", e], "no shard-K-of-N.json"),
        (vec!["eval", "merge", "no-such-folder"], "no-such-folder"),
    ];
    all_refused(cases);
}

/// An arm of a summary: mode, rollouts, ucb, exploration.
type ArmKey = (String, Option<u64>, Option<String>, Option<f64>);

/// The modes of a summary.
fn arms(s: &Value) -> Vec<ArmKey> {
    s["modes"]
        .as_array()
        .expect("modes")
        .iter()
        .map(|m| {
            (
                m["mode"].as_str().expect("mode").to_string(),
                m["rollouts"].as_u64(),
                m["ucb"].as_str().map(String::from),
                m["exploration"].as_f64(),
            )
        })
        .collect()
}

#[test]
fn each_upom_arm_runs_under_each_named_rule() {
    let dir = temp("ucb");
    let d = dir.to_str().expect("utf-8");
    let s = json(&[
        "eval",
        "--scenarios",
        "3",
        "--seeds",
        "2",
        "--rollouts",
        "10,30",
        "--ucb",
        "raw,normalised",
        "--jobs",
        "2",
        "--out",
        d,
        "--json",
    ]);
    let sqrt2 = std::f64::consts::SQRT_2;
    let up = |n, u: &str, c| ("upom".to_string(), Some(n), Some(u.to_string()), Some(c));
    assert_eq!(
        arms(&s),
        [
            ("first".to_string(), None, None, None),
            ("random".to_string(), None, None, None),
            up(10, "raw", 15.0),
            up(10, "normalised", sqrt2),
            up(30, "raw", 15.0),
            up(30, "normalised", sqrt2),
        ]
    );
    for m in s["modes"].as_array().expect("modes") {
        let [lo, hi] = [0, 1].map(|i| m["success_interval95"][i].as_f64().expect("interval"));
        let r = m["success_ratio"].as_f64().expect("ratio");
        assert!((0.0..=r).contains(&lo) && (r..=1.0).contains(&hi), "{m}");
        let [lo, hi] = [0, 1].map(|i| m["retry_interval95"][i].as_f64().expect("interval"));
        let r = m["retry_ratio"].as_f64().expect("ratio");
        assert!(lo >= 0.0 && lo <= r && r <= hi, "{m}");
    }
    // Every arm but first against first, rule by rule.
    let paired = s["paired"].as_array().expect("paired");
    assert_eq!(paired.len(), 5);
    assert!(paired.iter().all(|p| p["versus"] == "first" && p["versus_ucb"].is_null()));
    let rules: Vec<&str> = paired.iter().filter_map(|p| p["ucb"].as_str()).collect();
    assert_eq!(rules, ["raw", "normalised", "raw", "normalised"]);
    // Normalised against raw at each budget, on the same six pairs.
    let by_rule = s["paired_ucb"].as_array().expect("paired_ucb");
    assert_eq!(by_rule.len(), 2, "{s}");
    for (p, n) in by_rule.iter().zip([10, 30]) {
        assert_eq!(p["rollouts"].as_u64(), Some(n));
        assert_eq!(
            (p["ucb"].as_str(), p["versus_ucb"].as_str()),
            (Some("normalised"), Some("raw"))
        );
        assert_eq!((p["versus"].as_str(), p["pairs"].as_u64()), (Some("upom"), Some(6)));
        let (b, w, same) = (p["better"].as_u64(), p["worse"].as_u64(), p["same"].as_u64());
        assert_eq!(b.zip(w).zip(same).map(|((b, w), s)| b + w + s), Some(6));
    }
    // The rows and the saved summary carry the rule too.
    let rows = std::fs::read_to_string(dir.join("runs-1-of-1.jsonl")).expect("rows");
    let rows: Vec<Value> = rows.lines().map(|l| serde_json::from_str(l).expect("a row")).collect();
    assert_eq!(rows.len(), 3 * 2 * 6);
    assert_eq!(rows.iter().filter(|r| r["ucb"] == "normalised").count(), 12);
    assert!(rows.iter().all(|r| r["ucb"].is_null() == (r["mode"] != "upom")));
    let csv = std::fs::read_to_string(dir.join("runs-1-of-1.csv")).expect("csv");
    assert!(csv.lines().next().is_some_and(|h| h.contains(",ucb,exploration,")), "{csv}");
    let saved: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).expect("summary"))
            .expect("JSON");
    assert_eq!(without_timing(&saved), without_timing(&s));
}

#[test]
fn raw_alone_is_the_default_and_a_constant_can_be_named() {
    let s = json(&["eval", "--scenarios", "2", "--seeds", "1", "--rollouts", "10", "--json"]);
    let upom: Vec<_> = arms(&s).into_iter().filter(|a| a.0 == "upom").collect();
    assert_eq!(upom, [("upom".to_string(), Some(10), Some("raw".to_string()), Some(15.0))]);
    assert_eq!(s["paired_ucb"].as_array().map(Vec::len), Some(0), "one rule: nothing to pair");
    let named = json(&[
        "eval",
        "--scenarios",
        "2",
        "--seeds",
        "1",
        "--modes",
        "upom",
        "--rollouts",
        "10",
        "--ucb",
        "raw:2,raw:15",
        "--json",
    ]);
    let cs: Vec<Option<f64>> = arms(&named).into_iter().map(|a| a.3).collect();
    assert_eq!(cs, [Some(2.0), Some(15.0)]);
    // The raw C = 15 arm is the default's, to the bit (same seeds, same runs).
    let default_raw = &s["modes"][2];
    let named_raw = &named["modes"][1];
    assert_eq!(default_raw["mean_utility"], named_raw["mean_utility"]);
}

#[test]
fn shares_with_two_rules_merge_into_the_unsharded_summary() {
    let dir = temp("ucb-shards");
    let d = dir.to_str().expect("utf-8");
    let flags =
        ["eval", "--scenarios", "3", "--seeds", "2", "--rollouts", "10", "--ucb", "raw,normalised"];
    let whole = json(&[&flags[..], &["--json", "--jobs", "2"]].concat());
    for k in 1..=3 {
        let shard = format!("--shard={k}/3");
        json(&[&flags[..], &["--json", "--jobs", "1", "--out", d, &shard]].concat());
    }
    let meta = std::fs::read_to_string(dir.join("shard-2-of-3.json")).expect("meta");
    assert!(meta.contains("\"normalised\""), "the plan carries the rules: {meta}");
    let merged = json(&["eval", "merge", d, "--json"]);
    assert_eq!(without_timing(&merged), without_timing(&whole));
    assert_eq!(merged["paired_ucb"].as_array().map(Vec::len), Some(1));
}

#[test]
fn bad_ucb_flags_exit_2_and_say_why() {
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["eval", "--ucb", "best"], "unknown UCB rule `best`"),
        (vec!["eval", "--ucb", "raw,ucb2"], "unknown UCB rule `ucb2`"),
        (vec!["eval", "--ucb", "raw:-1"], "--ucb"),
        (vec!["eval", "--ucb", "normalised:x"], "--ucb"),
        (vec!["eval", "--ucb", "raw:1e9"], "--ucb"),
        (vec!["eval", "--modes", "first", "--ucb", "raw"], "upom"),
        (vec!["eval", "--quick", "--ucb", "raw"], "--ucb"),
    ];
    all_refused(cases);
}
