//! `rae generate --objects N --tables M --seed S`: a lab of exactly N tools
//! and a box on M tables as a scenario file on stdout, the same for the
//! same seed, that `rae run` runs; sizes it cannot make are refused with
//! exit 2 naming the flag.

use std::process::{Command, Output};

fn rae(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rae")).args(args).output().expect("the rae binary runs")
}

fn generated(tools: &str, tables: &str, seed: &str) -> String {
    let out = rae(&["generate", "--objects", tools, "--tables", tables, "--seed", seed]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).expect("UTF-8")
}

#[test]
fn a_generated_lab_has_the_size_asked_for_and_runs() {
    let text = generated("64", "32", "3");
    assert_eq!(text, generated("64", "32", "3"), "the same seed, the same file");
    assert_ne!(text, generated("64", "32", "4"), "another seed, another lab");
    let sc = mobipick::Scenario::parse("generated.toml", &text).expect("a valid scenario");
    assert_eq!(sc.layout.tables.len(), 32);
    let tools = sc.layout.objects.iter().filter(|o| o.class == mobipick::ObjectClass::Tool);
    assert_eq!(tools.count(), 64);
    assert_eq!(sc.layout.objects.len(), 65, "and the box");
    let dir = std::env::temp_dir().join(format!("rae-generate-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temp dir");
    let file = dir.join("lab.toml");
    std::fs::write(&file, generated("20", "10", "1")).expect("written");
    let f = file.to_string_lossy().to_string();
    let out = rae(&["run", &f, "--mode", "first", "--json"]);
    let _ = std::fs::remove_dir_all(&dir);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let row: serde_json::Value = serde_json::from_slice(&out.stdout).expect("a JSON row");
    assert_eq!(row["total"], 20, "{row}");
}

#[test]
fn sizes_it_cannot_make_exit_2_naming_the_flag() {
    for (args, flag) in [
        (["--objects", "256", "--tables", "8"], "--objects"),
        (["--objects", "0", "--tables", "8"], "--objects"),
        (["--objects", "4", "--tables", "1"], "--tables"),
        (["--objects", "4", "--tables", "300"], "--tables"),
    ] {
        let out = rae(&[&["generate"][..], &args[..]].concat());
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(flag), "{args:?}: {err}");
    }
}
