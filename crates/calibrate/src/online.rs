//! Calibration while acting: the evidence of each command as it ends,
//! older evidence forgotten at a rate, the estimates it moved refitted.
//!
//! Forgetting is exponential per estimate: each new observation of an
//! estimate multiplies the weight of every earlier observation of it by
//! `1 - forgetting`, so the k-th most recent counts `(1 - forgetting)^k`.
//! The prior's pseudo-observations ([`Priors`]) never fade: with a rate
//! `f`, at most `1 / f` observations' worth of evidence stand against
//! them, and an estimate whose evidence turned (a grasp that failed ten
//! times and then works) comes back towards what it now sees. A rate of 0
//! forgets nothing: the fit is then [`crate::fit`]'s of the same evidence.

use crate::declare::{Estimate, EstimateId, Evidence, Fitted, Observation};
use crate::fit::{fit_weighed, Fit, Priors};
use crate::CalibrateError;

/// The forgetting rate a scenario gets unless it sets one: 0.05 per
/// observation (the 20th most recent counts 0.36; the evidence of an
/// estimate weighs at most 20 observations against the prior's 10).
pub const DEFAULT_FORGETTING: f64 = 0.05;

/// Weights below this are dropped with their observation.
const NEGLIGIBLE: f64 = 1e-9;

/// The current fits of a domain's estimates, updated as evidence arrives.
#[derive(Clone, Debug)]
pub struct Online {
    estimates: Vec<Estimate>,
    priors: Priors,
    keep: f64,
    /// Per estimate, its evidence so far with its weight now.
    seen: Vec<Vec<(Evidence, f64)>>,
    fits: Vec<Fit>,
}

impl Online {
    /// Online calibration of `estimates` (the priors' centres) with
    /// `forgetting` in [0, 1).
    pub fn new(
        estimates: Vec<Estimate>,
        priors: Priors,
        forgetting: f64,
    ) -> Result<Online, CalibrateError> {
        if !(0.0..1.0).contains(&forgetting) {
            return Err(CalibrateError::Declaration(format!(
                "a forgetting rate of {forgetting} is not in [0, 1)"
            )));
        }
        let fits = crate::fit(&estimates, &[], &priors)?;
        let seen = estimates.iter().map(|_| Vec::new()).collect();
        Ok(Online { estimates, priors, keep: 1.0 - forgetting, seen, fits })
    }

    /// The estimates calibrated.
    pub fn estimates(&self) -> &[Estimate] {
        &self.estimates
    }

    /// The current fit of every estimate, by [`EstimateId`].
    pub fn fits(&self) -> &[Fit] {
        &self.fits
    }

    /// The current values to apply (every estimate with evidence).
    pub fn fitted(&self) -> Vec<Fitted> {
        self.fits.iter().filter(|f| f.observations > 0).map(Fit::fitted).collect()
    }

    /// Add the evidence of one ended command and refit the estimates it
    /// informs; returns those whose applied value or spread moved.
    pub fn add(&mut self, evidence: &[Evidence]) -> Result<Vec<EstimateId>, CalibrateError> {
        if evidence.is_empty() {
            return Ok(Vec::new());
        }
        let n = self.estimates.len();
        if let Some(e) = evidence.iter().find(|e| e.estimate.0 >= n) {
            return Err(CalibrateError::Declaration(format!(
                "evidence for estimate #{} of {n} declared",
                e.estimate.0
            )));
        }
        let mut touched = vec![false; n];
        for e in evidence {
            let list = &mut self.seen[e.estimate.0];
            for (_, w) in list.iter_mut() {
                *w *= self.keep;
            }
            list.retain(|(_, w)| *w >= NEGLIGIBLE);
            list.push((*e, 1.0));
            touched[e.estimate.0] = true;
        }
        // A drive's overhead is fitted from the drives: refit the two together.
        for list in &self.seen {
            for (e, _) in list {
                if let Observation::Travel { overhead: Some(o), .. } = e.observation {
                    if o.0 < n && (touched[o.0] || touched[e.estimate.0]) {
                        touched[o.0] = true;
                        touched[e.estimate.0] = true;
                    }
                }
            }
        }
        let refit = (0..n).filter(|&i| touched[i]);
        let pieces = refit.clone().flat_map(|i| self.seen[i].iter().map(|(e, w)| (e, *w)));
        let fits = fit_weighed(&self.estimates, pieces, &self.priors)?;
        let mut moved = Vec::new();
        for i in refit {
            let before = self.fits[i].fitted();
            self.fits[i] = fits[i].clone();
            if self.fits[i].fitted() != before {
                moved.push(EstimateId(i));
            }
        }
        Ok(moved)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::declare::EstimateKind;
    use crate::fit::tests::est;

    fn outcome(ok: bool) -> Evidence {
        Evidence { estimate: EstimateId(0), observation: Observation::Outcome { ok, factor: 1.0 } }
    }

    fn grasp() -> Online {
        Online::new(vec![est("p", EstimateKind::Probability, 0.9)], Priors::default(), 0.05)
            .unwrap()
    }

    #[test]
    fn after_failures_then_successes_the_estimate_comes_back_up() {
        let mut on = grasp();
        for _ in 0..60 {
            on.add(&[outcome(false)]).unwrap();
        }
        let low = on.fits()[0].value;
        // 20 observations' worth of failures against the prior's 10 at 0.9.
        assert!((low - 0.3).abs() < 0.01, "{low}");
        let mut trace = Vec::new();
        for _ in 0..60 {
            on.add(&[outcome(true)]).unwrap();
            trace.push(on.fits()[0].value);
        }
        assert!(trace.windows(2).all(|w| w[1] >= w[0]), "{trace:?}");
        // Back above the prior (0.9): what is left of the failures is
        // 0.95^60 of them, 0.9 observations' worth.
        assert!(trace[59] > 0.93, "back up: {}", trace[59]);
        // What is left of the failures weighs almost nothing.
        assert!(on.fits()[0].weight < 20.0 + 1e-9 && on.fits()[0].weight > 19.0);
        // Without forgetting, 60 failures then 60 successes stay near 0.5.
        let mut all = Online::new(on.estimates().to_vec(), Priors::default(), 0.0).unwrap();
        for ok in (0..120).map(|i| i >= 60) {
            all.add(&[outcome(ok)]).unwrap();
        }
        assert!((all.fits()[0].value - (9.0 + 60.0) / 130.0).abs() < 1e-4);
    }

    #[test]
    fn without_forgetting_it_is_the_offline_fit() {
        let ests = vec![
            est("p", EstimateKind::Probability, 0.8),
            est("overhead", EstimateKind::Duration, 6.0),
            est("speed", EstimateKind::Speed, 0.4),
        ];
        let mut ev = Vec::new();
        for i in 0..40 {
            ev.push(Evidence {
                estimate: EstimateId(0),
                observation: Observation::Outcome {
                    ok: i % 3 > 0,
                    factor: 0.5 + (i % 2) as f64 / 2.0,
                },
            });
            let m = 1.0 + (i % 7) as f64;
            ev.push(Evidence {
                estimate: EstimateId(2),
                observation: Observation::Travel {
                    metres: m,
                    seconds: m / 0.5 + 4.0 + (i % 5) as f64 / 10.0,
                    overhead: Some(EstimateId(1)),
                },
            });
        }
        let mut on = Online::new(ests.clone(), Priors::default(), 0.0).unwrap();
        for pair in ev.chunks(2) {
            on.add(pair).unwrap();
        }
        assert_eq!(on.fits(), crate::fit(&ests, &ev, &Priors::default()).unwrap().as_slice());
    }

    #[test]
    fn what_moved_is_reported_and_bad_evidence_refused() {
        let mut on = grasp();
        assert_eq!(on.add(&[outcome(false)]).unwrap(), vec![EstimateId(0)]);
        assert!(on.add(&[]).unwrap().is_empty());
        let stray = Evidence {
            estimate: EstimateId(5),
            observation: Observation::Outcome { ok: true, factor: 1.0 },
        };
        assert!(on.add(&[stray]).is_err());
        assert!(Online::new(Vec::new(), Priors::default(), 1.0).is_err());
        assert_eq!(on.fitted().len(), 1);
    }
}
