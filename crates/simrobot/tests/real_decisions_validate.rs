//! No false alarms: every decision the actor really meets on the shipped
//! scenarios, and records extended by random continuations of them, pass
//! the domain's validation (the checks that refuse hand-edited files).

use mobipick::{Mobipick, Scenario};
use opmodel::{AbortKind, Domain, Executed, Instance, Live, Rng, Runner, Utility};
use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Chooses at random and samples the command models: a plausible future.
struct Random(Rng);
impl Live<Mobipick> for Random {
    fn retries_failures(&self) -> bool {
        true
    }
    fn choose(
        &mut self,
        _t: &mobipick::Task,
        c: &[Instance<Mobipick>],
        _s: &mobipick::State,
    ) -> Result<usize, AbortKind> {
        Ok(self.0.below(c.len()))
    }
    fn command(
        &mut self,
        d: &Mobipick,
        c: &mobipick::Command,
        s: &mut mobipick::State,
    ) -> Result<Executed, AbortKind> {
        let x = d.model(c, s, &mut self.0);
        Ok(Executed { ok: x.ok, cost: x.cost, label: x.label })
    }
}

#[test]
fn every_real_decision_and_its_continuations_validate() {
    let mut n = 0;
    let mut bad = 0;
    let mut tails = 0;
    for f in std::fs::read_dir(root().join("scenarios")).expect("the scenarios folder") {
        let f = f.expect("a folder entry").path();
        // The six trial files; `changing/` holds labs of their own.
        if f.extension().is_none_or(|x| x != "toml") {
            continue;
        }
        let sc = Scenario::load(&f).expect("a shipped scenario loads");
        let d = sc.domain();
        let u = Utility::efficiency();
        for seed in 1..=3 {
            for chooser in
                [simrobot::Chooser::Planner, simrobot::Chooser::First, simrobot::Chooser::Random]
            {
                let opts = simrobot::RunOptions {
                    seed: Some(seed),
                    rollouts: Some(100),
                    keep_decisions: true,
                    chooser,
                    ..Default::default()
                };
                let run = simrobot::run(&sc, &opts).expect("the run ends");
                for dl in &run.report.decisions {
                    if let Some(dec) = &dl.input {
                        n += 1;
                        if let Err(e) = dec.validate(&d) {
                            bad += 1;
                            if bad < 10 {
                                eprintln!("BAD {} seed {seed}: {e}", sc.trial);
                            }
                        }
                        for k in 0..5 {
                            let mut r = Runner::new(
                                &d,
                                &u,
                                &dec.record,
                                &dec.state,
                                dec.time,
                                Random(Rng::stream(seed * 100 + k, 0)),
                            )
                            .recording(true);
                            r.run();
                            let mut rec = dec.record.clone();
                            rec.entries.extend(r.take_tail());
                            tails += 1;
                            if let Err(e) = opmodel::check_record(&d, &rec) {
                                bad += 1;
                                if bad < 10 {
                                    eprintln!("BAD TAIL {} seed {seed}: {e}", sc.trial);
                                }
                            }
                        }
                    }
                }
            }
        }
    }
    assert!(n > 50 && tails == 5 * n, "{n} decisions, {tails} continuations");
    assert_eq!(bad, 0, "{bad} of {n} decisions and {tails} continuations refused");
}
