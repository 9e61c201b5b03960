//! The spring-door example's estimates calibrated from its own run logs:
//! runs of its problems in the building whose physics differ from the
//! estimates (everything 10 % slower, the handle surer, the shove less
//! sure, moves failing less), logged with `runlog` and fitted.

// Only the problems, the runs and the calibration of the domain are used here.
#[allow(dead_code)]
#[path = "../examples/spring_doors/domain.rs"]
mod domain;

use calibrate::{Calibrate, Evidence, Expect, Fitted, Priors};
use domain::calibration::Calibration;
use rae::Mode;

#[test]
fn the_logs_move_the_estimates_to_the_physics() {
    let dir = std::env::temp_dir().join(format!("calibrate-spring-doors-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let problems = domain::problems();
    let problem = &problems[0];
    let cal = Calibration::new(problem);
    let ests = cal.estimates();
    let expect = Expect {
        trial: problem.name.clone(),
        name: problem.name.clone(),
        domain: "spring_doors".into(),
    };
    let mut evidence: Vec<Evidence> = Vec::new();
    for seed in 1..=12 {
        let report = domain::run(problem, &problem.domain(), Mode::First, seed);
        let header = runlog::RunHeader {
            trial: problem.name.clone(),
            name: problem.name.clone(),
            seed,
            domain: "spring_doors".into(),
            settings: serde_json::Value::Null,
        };
        let log = dir.join(format!("run-{seed}.jsonl"));
        runlog::save_jsonl(&log, &runlog::events(&header, &report).expect("lines"))
            .expect("written");
        calibrate::read_log(&cal, &log, &expect, &mut evidence).expect("the log reads");
    }
    let fits = calibrate::fit(&ests, &evidence, &Priors::default()).expect("the fit");
    let by = |name: &str| {
        let i = ests.iter().position(|e| e.name == name).unwrap_or_else(|| panic!("no {name}"));
        (&ests[i], &fits[i])
    };
    let physics = domain::building_physics();
    // Every time that was seen moves up toward the physics' (10 % longer),
    // not past it.
    let mut seen = 0;
    for name in [
        "move_s",
        "unlatch_s[0]",
        "unlatch_s[1]",
        "hold_s",
        "pass_s",
        "release_s",
        "take_s",
        "put_s",
    ] {
        let (e, f) = by(name);
        if f.observations == 0 {
            assert_eq!(f.value, e.prior, "{name}");
            continue;
        }
        seen += 1;
        assert!(f.value > e.prior && f.value <= e.prior * 1.1 + 1e-3, "{name}: {f:?}");
    }
    assert!(seen >= 4, "{seen} times seen");
    let (e, f) = by("move_s");
    assert!(f.observations > 0 && f.value > e.prior, "{f:?}");
    assert!(f.interval.1 - f.interval.0 < 0.2 * physics.move_s, "{f:?}");
    // The doors first passed say whether they spring.
    let (_, f) = by("p_spring");
    assert!(f.observations > 0, "{f:?}");
    // The problem with the values applied: only the estimates differ.
    let fitted: Vec<Fitted> = fits.iter().map(calibrate::Fit::fitted).collect();
    let new = cal.with_fitted(&fitted).expect("applied");
    assert_eq!(new.physics, problem.physics);
    assert_eq!(new.truth, problem.truth);
    assert_eq!(new.estimates.move_s, by("move_s").1.value);
    assert_eq!(new.estimates.door_s, problem.estimates.door_s);
    std::fs::remove_dir_all(&dir).expect("the scratch folder is removed");
}
