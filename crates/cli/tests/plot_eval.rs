//! The evaluation's figures as a user draws them (issue 13 item 7): `rae
//! plot eval-utility` and `eval-ratios` from the summary of a small `rae
//! eval`, `rae plot regret` from regret files, as PNG and SVG; bad input
//! (a missing file, JSON of the wrong kind) exits 2 naming the file.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

fn rae(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_rae")).args(args).output().expect("rae runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The folder of this test binary's files.
fn dir() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("plot-eval");
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).expect("a folder");
        d
    })
}

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8")
}

/// The summary.json of a small evaluation with both UCB rules, made once.
fn summary() -> &'static Path {
    static SUMMARY: OnceLock<PathBuf> = OnceLock::new();
    SUMMARY.get_or_init(|| {
        let out = dir().join("eval");
        let (code, _, err) = rae(&[
            "eval",
            "--scenarios",
            "3",
            "--seeds",
            "2",
            "--rollouts",
            "10,30",
            "--ucb",
            "raw,normalised",
            "--out",
            s(&out),
            "--json",
        ]);
        assert_eq!(code, 0, "{err}");
        out.join("summary.json")
    })
}

/// Two regret files as the regret example writes them.
fn regret_files() -> [PathBuf; 2] {
    let rows = |scale: f64| {
        [(10, 0.04), (100, 0.0065), (1000, 0.0011), (10000, 0.0006)]
            .iter()
            .map(|(n, r)| {
                format!(
                    "{{\"rollouts\":{n},\"mean_regret\":{},\"se\":{},\"instances\":40,\"samples\":800}}\n",
                    r * scale,
                    r * scale / 10.0
                )
            })
            .collect::<String>()
    };
    let a = dir().join("regret.jsonl");
    let b = dir().join("regret-deep.jsonl");
    std::fs::write(&a, rows(1.0)).expect("write");
    std::fs::write(&b, rows(3.0)).expect("write");
    [a, b]
}

/// Check that `path` is a PNG (signature and IHDR) of a sane size, or an SVG document.
fn looks_drawn(path: &Path) {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    if path.extension().is_some_and(|e| e == "png") {
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{}", path.display());
        let w = u32::from_be_bytes([bytes[16], bytes[17], bytes[18], bytes[19]]);
        let h = u32::from_be_bytes([bytes[20], bytes[21], bytes[22], bytes[23]]);
        assert!((800..=2000).contains(&w) && (300..=2000).contains(&h), "{w} x {h}");
        // A blank figure compresses to almost nothing.
        assert!(bytes.len() > 20_000, "{}: {} bytes", path.display(), bytes.len());
    } else {
        let text = String::from_utf8(bytes).expect("SVG is text");
        assert!(text.contains("<svg") && text.trim_end().ends_with("</svg>"), "{text}");
    }
}

#[test]
fn each_figure_renders_from_a_small_evaluation_and_regret_files() {
    let sum = summary();
    for (figure, name) in [("eval-utility", "utility"), ("eval-ratios", "ratios")] {
        for ext in ["png", "svg"] {
            let out = dir().join(format!("{name}.{ext}"));
            let (code, stdout, err) = rae(&["plot", figure, s(sum), "--out", s(&out)]);
            assert_eq!(code, 0, "rae plot {figure}: {err}");
            assert!(stdout.contains(s(&out)), "{stdout}");
            looks_drawn(&out);
        }
    }
    let svg = std::fs::read_to_string(dir().join("utility.svg")).expect("svg");
    assert!(
        svg.contains("normalised UCB, C = 1.41") && svg.contains("raw UCB, C = 15"),
        "both rules"
    );
    assert!(svg.contains("3 generated scenarios x 2 seeds"));
    let svg = std::fs::read_to_string(dir().join("ratios.svg")).expect("svg");
    assert!(svg.contains("upom 30 normalised C=1.41"), "a row per arm");

    let [a, b] = regret_files();
    let out = dir().join("regret.png");
    let labelled = format!("three levels, raw C=2={}", s(&b));
    let (code, _, err) = rae(&["plot", "regret", s(&a), &labelled, "--out", s(&out)]);
    assert_eq!(code, 0, "{err}");
    looks_drawn(&out);
    let svg_out = dir().join("regret.svg");
    let (code, _, err) = rae(&["plot", "regret", s(&a), &labelled, "--out", s(&svg_out)]);
    assert_eq!(code, 0, "{err}");
    let svg = std::fs::read_to_string(&svg_out).expect("svg");
    // The first series is named by its file's stem, the second by its label.
    assert!(svg.lines().any(|l| l.trim() == "regret"), "{svg}");
    assert!(svg.contains("three levels, raw C=2"), "labels");
}

#[test]
fn bad_input_exits_2_naming_the_file() {
    let sum = summary();
    let [regret, _] = regret_files();
    let out = dir().join("bad.png");
    let wrong = dir().join("wrong.json");
    std::fs::write(&wrong, "{\"plan\": {}}").expect("write");
    let broken = dir().join("broken.json");
    std::fs::write(&broken, "{\"modes\": [").expect("write");
    let no_mean = dir().join("no-mean.json");
    let text = std::fs::read_to_string(sum).expect("summary");
    std::fs::write(&no_mean, text.replacen("\"mean_utility\"", "\"mean\"", 1)).expect("write");
    let missing = dir().join("no-such-summary.json");
    let cases: Vec<(Vec<&str>, Vec<&str>)> = vec![
        (vec!["eval-utility", s(&missing)], vec![s(&missing)]),
        (vec!["eval-ratios", s(&missing)], vec![s(&missing)]),
        (vec!["regret", s(&missing)], vec![s(&missing)]),
        (vec!["eval-utility", s(&wrong)], vec![s(&wrong), "no `modes`"]),
        (vec!["eval-ratios", s(&broken)], vec![s(&broken), "not JSON"]),
        (vec!["eval-utility", s(&no_mean)], vec![s(&no_mean), "modes[0]", "mean_utility"]),
        (vec!["eval-utility", s(&regret)], vec![s(&regret), "not JSON"]),
        (vec!["regret", s(sum)], vec![s(sum), "line 1"]),
        (vec!["eval-utility", s(sum), s(sum)], vec!["one summary.json", "2 files"]),
    ];
    let mut bad = Vec::new();
    for (args, says) in cases {
        let mut full = vec!["plot"];
        full.extend(&args);
        full.extend(["--out", s(&out)]);
        let (code, _, err) = rae(&full);
        if code != 2 || !says.iter().all(|w| err.contains(w)) {
            bad.push(format!(
                "rae {}: exit {code}, wanted 2 saying {says:?}: {err}",
                full.join(" ")
            ));
        }
    }
    // An output format the figures do not know.
    let pdf = dir().join("u.pdf");
    let (code, _, err) = rae(&["plot", "eval-utility", s(sum), "--out", s(&pdf)]);
    if code != 2 || !err.contains("u.pdf") {
        bad.push(format!("--out u.pdf: exit {code}: {err}"));
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
    assert!(!out.exists(), "no figure is written from bad input");
}
