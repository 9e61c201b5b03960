//! The delivery example's estimates calibrated from its own run logs: runs
//! of the shipped building (whose doors drive 10 % slower than the map
//! says, whose dock always finds the contacts and takes 12 s, not 10)
//! logged with `runlog`, read back with `calibrate::read_log`, fitted.

#[path = "../examples/delivery/domain.rs"]
mod domain;

use calibrate::{Calibrate, EstimateKind, Evidence, Expect, Observation, Priors};
use domain::calibration::Calibration;
use domain::sim::{self, Scenario};
use domain::Door;
use rae::Mode;
use std::path::{Path, PathBuf};

/// A folder of its own for each test (they run side by side).
fn scratch(test: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("calibrate-delivery-{}-{test}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

fn expect() -> Expect {
    Expect { trial: "shipped".into(), name: "shipped".into(), domain: "delivery".into() }
}

/// Run the shipped scenario with `seed` (the first instance, no planner:
/// it drives into the doors the planner avoids) and log it at `path`.
fn logged(sc: &Scenario, seed: u64, path: &Path) {
    let report = sim::run(sc, &sc.domain(), Mode::First, seed).expect("the run");
    let header = runlog::RunHeader {
        trial: "shipped".into(),
        name: "shipped".into(),
        seed,
        domain: "delivery".into(),
        settings: serde_json::Value::Null,
    };
    let lines = runlog::events(&header, &report).expect("the log lines");
    runlog::save_jsonl(path, &lines).expect("the log is written");
}

#[test]
fn the_logs_move_the_estimates_to_the_building() {
    let sc = Scenario::shipped();
    let cal = Calibration::new(&sc);
    let ests = cal.estimates();
    let mut evidence: Vec<Evidence> = Vec::new();
    let dir = scratch("fit");
    for seed in 1..=8 {
        let log = dir.join(format!("run-{seed}.jsonl"));
        logged(&sc, seed, &log);
        let got = calibrate::read_log(&cal, &log, &expect(), &mut evidence).expect("the log reads");
        assert!(got.with_state > 0 && got.evidence > 0, "{got:?}");
    }
    // Every piece of evidence is of the kind its estimate declares.
    for e in &evidence {
        let kind = ests[e.estimate.0].kind;
        let fits = matches!(
            (kind, e.observation),
            (EstimateKind::Probability, Observation::Outcome { .. })
                | (EstimateKind::Duration, Observation::Duration { .. })
        );
        assert!(fits, "{} got {:?}", ests[e.estimate.0].name, e.observation);
    }
    let fits = calibrate::fit(&ests, &evidence, &Priors::default()).expect("the fit");
    let by = |name: &str| {
        let i = ests.iter().position(|e| e.name == name).unwrap_or_else(|| panic!("no {name}"));
        (&ests[i], &fits[i])
    };
    // Picks always work in the building (the model says 0.95), and take
    // the model's 8 s: the chance moves up, the time stays.
    let (e, f) = by("model.p_pick");
    assert!(f.observations > 0 && f.value > e.prior && f.value < 1.0, "{f:?}");
    let (e, f) = by("model.pick_s");
    assert!(f.observations > 0 && f.value == e.prior, "{f:?}");
    // Doors driven through: their time moves toward 1.1 times the map's.
    for door in [Door::MailroomLobby, Door::LobbyCorridor, Door::LabOffice] {
        let (e, f) = by(&format!("{door:?}.seconds"));
        assert!(f.observations > 0, "{door:?}: {f:?}");
        assert!(f.value > e.prior && f.value <= e.prior * 1.1 + 1e-9, "{door:?}: {f:?}");
        assert!(f.interval.0 < f.value && f.value < f.interval.1);
    }
    // The shortcut and the corridor's office door, found locked every
    // time: more likely locked (the latter from 0.05: 8 trials against 10
    // pseudo-trials bring it near half way).
    let (e, f) = by(&format!("{:?}.p_locked", Door::Shortcut));
    assert!(f.observations > 0 && f.value > e.prior, "{f:?}");
    let (_, f) = by(&format!("{:?}.p_locked", Door::CorridorOffice));
    assert!(f.observations == 8 && (f.value - 0.4722).abs() < 1e-9, "{f:?}");
    // What was never tried stays exactly as declared.
    for f in fits.iter().filter(|f| f.observations == 0) {
        assert_eq!(f.value, ests[f.estimate.0].prior);
    }
    // The fitted values applied change those estimates and nothing else.
    let fitted: Vec<calibrate::Fitted> = fits.iter().map(calibrate::Fit::fitted).collect();
    let new = cal.with_fitted(&fitted).expect("applied");
    assert_eq!(new.truth, sc.truth);
    assert_eq!(new.start, sc.start);
    assert_eq!(new.model.dock_s, by("model.dock_s").1.value);
    assert_eq!(new.model.reserve, sc.model.reserve);
    std::fs::remove_dir_all(&dir).expect("the scratch folder is removed");
}

#[test]
fn a_log_of_another_scenario_is_refused() {
    let sc = Scenario::shipped();
    let dir = scratch("other");
    let log = dir.join("other.jsonl");
    logged(&sc, 1, &log);
    let other = Expect { name: "elsewhere".into(), ..expect() };
    let e = calibrate::read_log(&Calibration::new(&sc), &log, &other, &mut Vec::new()).unwrap_err();
    let msg = e.to_string();
    assert!(msg.contains("other.jsonl, line 1, field `header.name`"), "{msg}");
    std::fs::remove_dir_all(&dir).expect("the scratch folder is removed");
}
