//! The reference's five benchmark domains from the `rae` command, as a
//! planning researcher uses them: every converted problem checked by the
//! domain its file names, a problem run in each mode, an unknown domain
//! refused naming the known ones, `rae eval --domain NAME --quick
//! --json` with the same summary as Mobipick's, and `rae sweep` and `rae
//! plot heatmap|tree` on any domain's problems (a folder swept over seeds
//! gives what `rae run` gives seed by seed; what does not apply to a
//! benchmark domain is refused naming why).

use std::path::{Path, PathBuf};
use std::process::Command;

const DOMAINS: [&str; 5] = ["fetch", "nav", "explore", "rescue", "deliver"];

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn rae(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_rae"))
        .current_dir(root())
        .args(args)
        .output()
        .expect("the rae binary runs")
}

/// Every converted problem file of a domain, every set, relative to the root.
fn problems(domain: &str) -> Vec<String> {
    let base = root().join("problems/reference").join(domain);
    let mut out = Vec::new();
    for set in std::fs::read_dir(&base).unwrap_or_else(|e| panic!("{}: {e}", base.display())) {
        let set = set.expect("a folder entry").path();
        if !set.is_dir() {
            continue;
        }
        for f in std::fs::read_dir(&set).expect("a problem set folder") {
            let f = f.expect("a folder entry").path();
            if f.extension().is_some_and(|e| e == "toml") {
                let rel = f.strip_prefix(root()).expect("under the root");
                out.push(rel.display().to_string());
            }
        }
    }
    out.sort();
    out
}

#[test]
fn every_converted_problem_is_checked_by_the_domain_it_names() {
    for d in DOMAINS {
        let files = problems(d);
        assert!(files.len() >= 8, "{d}: only {} problem files", files.len());
        let mut args = vec!["check"];
        args.extend(files.iter().map(String::as_str));
        let out = rae(&args);
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success(), "{d}: {}", String::from_utf8_lossy(&out.stderr));
        let valid = stdout.lines().filter(|l| l.contains(&format!("valid ({d} problem"))).count();
        assert_eq!(valid, files.len(), "{d}: {stdout}");
    }
}

#[test]
fn a_problem_runs_in_every_mode_and_gives_the_references_measures() {
    for d in DOMAINS {
        let file = format!("problems/reference/{d}/auto/problem{}.toml", first_number(d));
        for mode in [&["--mode", "first"][..], &["--mode", "random"], &["--rollouts", "10"]] {
            let mut args = vec!["run", file.as_str(), "--json", "--seed", "3"];
            args.extend_from_slice(mode);
            let out = rae(&args);
            assert!(out.status.success(), "{d} {mode:?}: {}", String::from_utf8_lossy(&out.stderr));
            let r: serde_json::Value =
                serde_json::from_slice(&out.stdout).expect("one JSON object");
            let roots = r["roots"].as_u64().expect("roots");
            assert!(roots > 0, "{d}: {r}");
            assert!(r["succeeded"].as_u64().expect("succeeded") <= roots);
            let e = r["efficiency"].as_f64().expect("efficiency");
            assert!((0.0..=1.0).contains(&e), "{d}: {r}");
            // The same seed gives the same run.
            let again = rae(&args);
            assert_eq!(out.stdout_without_times(), again.stdout_without_times(), "{d} {mode:?}");
        }
    }
}

/// The smallest problem number of a domain's `auto` set.
fn first_number(domain: &str) -> u64 {
    problems(domain)
        .iter()
        .filter(|p| p.contains("/auto/"))
        .filter_map(|p| {
            let stem = p.rsplit('/').next()?.strip_suffix(".toml")?;
            stem.strip_prefix("problem")?.parse().ok()
        })
        .min()
        .unwrap_or_else(|| panic!("{domain} has auto problems"))
}

trait WithoutTimes {
    fn stdout_without_times(&self) -> serde_json::Value;
}

impl WithoutTimes for std::process::Output {
    /// The JSON result without its wall-clock field.
    fn stdout_without_times(&self) -> serde_json::Value {
        let mut v: serde_json::Value = serde_json::from_slice(&self.stdout).expect("JSON");
        v.as_object_mut().expect("an object").remove("planning_s");
        v
    }
}

#[test]
fn an_unknown_domain_is_refused_naming_the_known_ones() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("unknown-domain");
    std::fs::create_dir_all(&dir).expect("temp dir");
    let file = dir.join("warehouse.toml");
    std::fs::write(&file, "domain = \"warehouse\"\n").expect("written");
    for args in [
        vec!["check", file.to_str().expect("utf-8")],
        vec!["run", file.to_str().expect("utf-8")],
        vec!["eval", "--domain", "warehouse", "--quick"],
    ] {
        let out = rae(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains("warehouse") && err.contains("fetch, nav, explore, rescue, deliver"),
            "{err}"
        );
    }
}

#[test]
fn eval_quick_json_over_a_domain_has_the_modes_summary() {
    for d in DOMAINS {
        let out = rae(&["eval", "--domain", d, "--quick", "--json", "--jobs", "2"]);
        assert!(out.status.success(), "{d}: {}", String::from_utf8_lossy(&out.stderr));
        let s: serde_json::Value = serde_json::from_slice(&out.stdout).expect("a summary");
        let modes = s["modes"].as_array().expect("modes");
        let names: Vec<(String, Option<u64>)> = modes
            .iter()
            .map(|m| (m["mode"].as_str().expect("mode").to_string(), m["rollouts"].as_u64()))
            .collect();
        assert_eq!(
            names,
            [
                ("first".to_string(), None),
                ("random".to_string(), None),
                ("upom".to_string(), Some(10)),
                ("upom".to_string(), Some(100))
            ],
            "{d}"
        );
        for m in modes {
            assert_eq!(m["runs"], 16, "{d}: 8 problems x 2 seeds");
            let u = m["mean_utility"].as_f64().expect("mean utility");
            assert!((0.0..=1.0).contains(&u), "{d}: {m}");
        }
    }
}

#[test]
fn shared_roots_runs_a_benchmark_problem_and_eval_and_is_refused_where_it_does_not_apply() {
    let p = "problems/reference/fetch/auto/problem25.toml";
    for which in [&["--shared-roots"][..], &["--shared-roots", "scheduled"]] {
        let out = rae(&[&["run", p, "--rollouts", "20", "--json"][..], which].concat());
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let r: serde_json::Value = serde_json::from_slice(&out.stdout).expect("a JSON result");
        assert_eq!(r["roots"], 2);
    }
    let rows = std::env::temp_dir().join(format!("shared-roots-rows-{}.jsonl", std::process::id()));
    let rows_arg = rows.display().to_string();
    let out = rae(&[
        "eval",
        "--domain",
        "fetch",
        "--quick",
        "--json",
        "--shared-roots",
        "--rows",
        &rows_arg,
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(&rows).expect("the rows were written");
    let _ = std::fs::remove_file(&rows);
    // The quick preset: 8 problems x 2 seeds x (first, random, upom at 10 and 100).
    assert_eq!(text.lines().count(), 64);
    let bad = rae(&["run", p, "--shared-roots", "sideways"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("off, open, scheduled"));
    let mobipick = rae(&["run", "scenarios/1.1-box-used.toml", "--shared-roots"]);
    assert_eq!(mobipick.status.code(), Some(2));
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// The first `n` problems of a domain's `auto/` set, in the reference's
/// number order, by path relative to the root.
fn first_problems(domain: &str, n: usize) -> Vec<PathBuf> {
    let dir = root().join("problems/reference").join(domain).join("auto");
    let mut numbered: Vec<(u64, PathBuf)> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(|e| {
            let p = e.ok()?.path();
            let k = p.file_stem()?.to_str()?.strip_prefix("problem")?.parse().ok()?;
            Some((k, p))
        })
        .collect();
    numbered.sort();
    numbered.into_iter().take(n).map(|(_, p)| p).collect()
}

/// A fresh folder holding copies of `files`.
fn folder_of(name: &str, files: &[PathBuf]) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    for f in files {
        std::fs::copy(f, dir.join(f.file_name().expect("a file name"))).expect("copied");
    }
    dir
}

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

#[test]
fn a_sweep_of_a_benchmark_folder_gives_what_rae_run_gives_seed_by_seed() {
    let files = first_problems("rescue", 2);
    let dir = folder_of("sweep-rescue", &files);
    let out = rae(&["sweep", "--dir", s(&dir), "--seeds", "3", "--mode", "first", "--jobs", "2"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    let lines: Vec<&str> = stdout.lines().collect();
    assert!(lines[0].starts_with("problem") && lines[0].contains("efficiency"), "{stdout}");
    assert_eq!(lines.len(), 1 + files.len(), "{stdout}");
    for (f, line) in files.iter().zip(&lines[1..]) {
        let stem = f.file_stem().and_then(|x| x.to_str()).expect("a stem");
        let cols: Vec<&str> = line.split_whitespace().collect();
        assert_eq!(cols[0], stem, "problems in the reference's order: {stdout}");
        assert_eq!(cols[1], "3", "{line}");
        let (mut success, mut efficiency) = (0.0, 0.0);
        for seed in ["1", "2", "3"] {
            let run = rae(&["run", s(f), "--json", "--mode", "first", "--seed", seed]);
            assert!(run.status.success(), "{}", text(&run.stderr));
            let r: serde_json::Value = serde_json::from_slice(&run.stdout).expect("JSON");
            let roots = r["roots"].as_f64().expect("roots");
            success += r["succeeded"].as_f64().expect("succeeded") / roots / 3.0;
            efficiency += r["efficiency"].as_f64().expect("efficiency") / 3.0;
        }
        assert_eq!(cols[2], format!("{success:.3}"), "success ratio of {stem}: {line}");
        assert_eq!(cols[4], format!("{efficiency:.4}"), "efficiency of {stem}: {line}");
    }
}

#[test]
fn every_domain_sweeps_with_the_planner_and_draws_its_tree_and_heatmap() {
    for d in DOMAINS {
        let files = first_problems(d, 1);
        let dir = folder_of(&format!("figures-{d}"), &files);
        let out = rae(&["sweep", "--dir", s(&dir), "--seeds", "2", "--rollouts", "10"]);
        assert!(out.status.success(), "{d}: {}", text(&out.stderr));
        assert_eq!(text(&out.stdout).lines().count(), 2, "{d}: {}", text(&out.stdout));

        let dot = dir.join("tree.dot");
        let out = rae(&["plot", "tree", s(&files[0]), "--out", s(&dot), "--rollouts", "10"]);
        assert!(out.status.success(), "{d}: {}", text(&out.stderr));
        let graph = std::fs::read_to_string(&dot).expect("the tree's DOT text");
        assert!(graph.starts_with("digraph") && graph.matches("->").count() >= 2, "{d}: {graph}");

        let svg = dir.join("heatmap.svg");
        let out = rae(&["plot", "heatmap", s(&files[0]), "--out", s(&svg), "--rollouts", "20"]);
        assert!(out.status.success(), "{d}: {}", text(&out.stderr));
        let drawn = std::fs::read_to_string(&svg).expect("the heatmap's SVG");
        assert!(drawn.contains("<svg") && drawn.contains(d), "{d}: the row is labelled");
    }
}

#[test]
fn the_tree_of_a_benchmark_run_is_drawn_as_svg_and_png() {
    let file = first_problems("fetch", 1).remove(0);
    let dir = folder_of("tree-fetch", &[]);
    for ext in ["svg", "png"] {
        let out_file = dir.join(format!("tree.{ext}"));
        let out = rae(&["plot", "tree", s(&file), "--out", s(&out_file), "--seed", "4"]);
        assert!(out.status.success(), "{}", text(&out.stderr));
        let bytes = std::fs::read(&out_file).expect("the figure");
        assert!(bytes.len() > 1000, "{ext}: {} bytes", bytes.len());
    }
    // An efficiency is 0 for a failed task: rollouts above 0 succeeded
    // (Mobipick's threshold of 1 would draw every one as a failure).
    let svg = dir.join("heatmap.svg");
    let out = rae(&["plot", "heatmap", s(&file), "--out", s(&svg), "--rollouts", "50"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let drawn = std::fs::read_to_string(&svg).expect("the heatmap's SVG");
    assert!(drawn.contains("darker = higher"), "no rollout drawn as a success");
}

#[test]
fn what_does_not_apply_to_a_benchmark_domain_is_refused_naming_why() {
    let rescue = first_problems("rescue", 1).remove(0);
    let dir = folder_of("refused", &[]);
    let out = rae(&["plot", "frustum", s(&rescue), "--out", s(&dir.join("f.svg"))]);
    assert_eq!(out.status.code(), Some(2));
    let err = text(&out.stderr);
    assert!(err.contains("frustum figure is Mobipick's") && err.contains("rescue"), "{err}");

    // One domain at a time: a Mobipick scenario among rescue problems.
    let mixed = folder_of("mixed", &[rescue.clone(), root().join("scenarios/1.1-box-used.toml")]);
    let out = rae(&["sweep", "--dir", s(&mixed), "--seeds", "1"]);
    assert_eq!(out.status.code(), Some(2));
    let err = text(&out.stderr);
    assert!(err.contains("one domain at a time") && err.contains("mobipick"), "{err}");

    // A problem file the domain refuses is bad input, named.
    let bad = folder_of("bad-problem", &[]);
    std::fs::write(bad.join("problem1.toml"), "domain = \"rescue\"\nname = 3\n").expect("written");
    let out = rae(&["sweep", "--dir", s(&bad), "--seeds", "1"]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out.stderr));
    assert!(text(&out.stderr).contains("problem1.toml"), "{}", text(&out.stderr));

    // The reference's rules are the benchmark domains'.
    let out = rae(&["sweep", "--dir", "scenarios", "--seeds", "1", "--reference-rules"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr).contains("--reference-rules is for benchmark"),
        "{}",
        text(&out.stderr)
    );
}

#[test]
fn our_rules_on_the_reference_world_run_and_are_refused_where_they_do_not_apply() {
    // Seed 1 of this problem has a failed command, which the rule sets book apart.
    let fetch = root().join("problems/reference/fetch/auto/problem10.toml");
    let json = |extra: &[&str]| {
        let mut args = vec!["run", s(&fetch), "--json", "--mode", "first", "--seed", "1"];
        args.extend_from_slice(extra);
        let out = rae(&args);
        assert!(out.status.success(), "{extra:?}: {}", text(&out.stderr));
        serde_json::from_slice::<serde_json::Value>(&out.stdout).expect("a JSON result")
    };
    let (ours, world, reference) =
        (json(&[]), json(&["--reference-world"]), json(&["--reference-rules"]));
    // RAE alone: the rules left are the world's and the cost booking, which
    // --reference-world shares with --reference-rules.
    for k in ["succeeded", "efficiency", "commands"] {
        assert_eq!(world[k], reference[k], "{k}: {world} against {reference}");
    }
    assert!(ours["efficiency"] != reference["efficiency"], "failures are booked 20: {ours}");

    let out = rae(&["run", s(&fetch), "--reference-world", "--reference-rules"]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out.stderr));
    let out = rae(&["run", "scenarios/1.1-box-used.toml", "--reference-world"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("Mobipick scenario"), "{}", text(&out.stderr));
}

/// A summary without its wall-clock section.
fn without_timing(v: &serde_json::Value) -> String {
    let mut v = v.clone();
    let timing = v.as_object_mut().expect("an object").remove("timing");
    assert!(timing.is_some(), "a summary has a timing section");
    serde_json::to_string_pretty(&v).expect("text")
}

#[test]
fn a_domain_evaluation_in_shares_merges_into_the_unsharded_summary() {
    let dir = folder_of("domain-shards", &[]);
    let d = s(&dir);
    let quick = ["eval", "--domain", "nav", "--quick", "--json", "--jobs", "1"];
    let whole = rae(&quick);
    assert!(whole.status.success(), "{}", text(&whole.stderr));
    let whole: serde_json::Value = serde_json::from_slice(&whole.stdout).expect("a summary");
    for k in 1..=3 {
        let shard = format!("--shard={k}/3");
        let mut args = quick.to_vec();
        args.extend(["--out", d, shard.as_str()]);
        let out = rae(&args);
        assert!(out.status.success(), "shard {k}: {}", text(&out.stderr));
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("a share's JSON");
        assert_eq!(v["shard"], format!("{k}/3"));
    }
    let merged = rae(&["eval", "merge", d, "--json"]);
    assert!(merged.status.success(), "{}", text(&merged.stderr));
    let merged: serde_json::Value = serde_json::from_slice(&merged.stdout).expect("a summary");
    assert_eq!(without_timing(&merged), without_timing(&whole));

    // A share of several needs a folder to write into.
    let out = rae(&["eval", "--domain", "nav", "--quick", "--shard", "1/2"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("needs --out"), "{}", text(&out.stderr));
}
