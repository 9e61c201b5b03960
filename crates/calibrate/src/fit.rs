//! Fitting every declared estimate from the evidence of many logs.

use crate::beta::{self, Trials};
use crate::declare::{Estimate, EstimateId, EstimateKind, Evidence, Fitted, Observation};
use crate::lognormal;
use crate::travel::{self, Drive};
use crate::CalibrateError;

/// How much the declared values weigh against the data.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Priors {
    /// Pseudo-observations of a probability's Beta prior: 10 trials, so
    /// that 10 real ones move it half way to what they say.
    pub probability_weight: f64,
    /// Pseudo-observations of a duration's or speed's prior (and
    /// pseudo-drives of the speed/overhead split): 10.
    pub duration_weight: f64,
    /// The prior spread of a duration or speed, σ of its logarithm: 0.2
    /// (a draw within ±40 % of the median 95 % of the time).
    pub duration_spread: f64,
}

impl Default for Priors {
    fn default() -> Self {
        Priors { probability_weight: 10.0, duration_weight: 10.0, duration_spread: 0.2 }
    }
}

/// One estimate, fitted.
#[derive(Clone, Debug, PartialEq)]
pub struct Fit {
    /// Which estimate.
    pub estimate: EstimateId,
    /// The value to write: the posterior mean of a probability, the
    /// posterior median of a duration or speed; rounded so that files stay
    /// readable ([`rounded`]) and clamped to the declared range.
    pub value: f64,
    /// 95 % credible interval (of the median for durations and speeds).
    pub interval: (f64, f64),
    /// σ of the log of a duration or speed (`None` for probabilities).
    pub spread: Option<f64>,
    /// Observations behind it.
    pub observations: usize,
    /// What they count for, their weights summed (`observations` offline;
    /// less online, where older evidence is forgotten).
    pub weight: f64,
}

impl Fit {
    /// The value to apply, with the spread (rounded to 1e-3) when the fit
    /// has one and any observation behind it.
    pub fn fitted(&self) -> Fitted {
        let spread = self.spread.filter(|_| self.observations > 0).map(|s| (s * 1e3).round() / 1e3);
        Fitted { estimate: self.estimate, value: self.value, spread }
    }
}

/// A fitted value as written: probabilities to 1e-4, times and speeds to
/// 1e-3 (a millisecond, a millimetre per second).
pub fn rounded(kind: EstimateKind, v: f64) -> f64 {
    let scale = if kind == EstimateKind::Probability { 1e4 } else { 1e3 };
    (v * scale).round() / scale
}

/// What a log said of one estimate, gathered.
#[derive(Default)]
struct Gathered {
    trials: Vec<Trials>,
    /// (seconds, weight).
    durations: Vec<(f64, f64)>,
    drives: Vec<Drive>,
    /// The overhead estimate the drives include, if any.
    overhead: Option<EstimateId>,
}

fn kind_name(o: &Observation) -> &'static str {
    match o {
        Observation::Outcome { .. } => "an outcome",
        Observation::Duration { .. } => "a duration",
        Observation::Travel { .. } => "a drive",
    }
}

/// Fit every estimate from `evidence` (in any order). Evidence naming an
/// estimate that is not declared, or of the wrong kind, is the domain's
/// bug: an error naming the estimate.
pub fn fit(
    estimates: &[Estimate],
    evidence: &[Evidence],
    priors: &Priors,
) -> Result<Vec<Fit>, CalibrateError> {
    fit_weighed(estimates, evidence.iter().map(|e| (e, 1.0)), priors)
}

/// [`fit`] with each piece of evidence counted with its weight in (0, 1]
/// (online calibration forgets older evidence so); weights of 1 give
/// [`fit`]'s values bit for bit.
pub fn fit_weighed<'e>(
    estimates: &[Estimate],
    evidence: impl IntoIterator<Item = (&'e Evidence, f64)>,
    priors: &Priors,
) -> Result<Vec<Fit>, CalibrateError> {
    let mut got: Vec<Gathered> = estimates.iter().map(|_| Gathered::default()).collect();
    for (e, w) in evidence {
        let Some(est) = estimates.get(e.estimate.0) else {
            return Err(CalibrateError::Declaration(format!(
                "evidence for estimate #{} of {} declared",
                e.estimate.0,
                estimates.len()
            )));
        };
        let fits = matches!(
            (est.kind, &e.observation),
            (EstimateKind::Probability, Observation::Outcome { .. })
                | (EstimateKind::Duration, Observation::Duration { .. })
                | (EstimateKind::Speed, Observation::Travel { .. })
        );
        if !fits {
            return Err(CalibrateError::Declaration(format!(
                "`{}` is a {:?} estimate but the domain gave {} for it",
                est.name,
                est.kind,
                kind_name(&e.observation)
            )));
        }
        let g = &mut got[e.estimate.0];
        match e.observation {
            Observation::Outcome { ok, factor } => {
                if !(factor > 0.0 && factor <= 1.0) {
                    return Err(CalibrateError::Declaration(format!(
                        "`{}`: an outcome's factor {factor} is not in (0, 1]",
                        est.name
                    )));
                }
                let won = if ok { w } else { 0.0 };
                match g.trials.iter_mut().find(|t| t.factor == factor) {
                    Some(t) => {
                        t.trials += w;
                        t.successes += won;
                        t.count += 1;
                    }
                    None => g.trials.push(Trials { factor, successes: won, trials: w, count: 1 }),
                }
            }
            Observation::Duration { seconds } => g.durations.push((seconds, w)),
            Observation::Travel { metres, seconds, overhead } => {
                if let Some(o) = overhead {
                    if estimates.get(o.0).map(|x| x.kind) != Some(EstimateKind::Duration) {
                        return Err(CalibrateError::Declaration(format!(
                            "`{}`: a drive's overhead #{} is not a duration estimate",
                            est.name, o.0
                        )));
                    }
                }
                g.overhead = overhead;
                g.drives.push(Drive { metres, seconds, weight: w });
            }
        }
    }
    // Drives give their overhead estimate observations too.
    for i in 0..estimates.len() {
        if got[i].drives.is_empty() {
            continue;
        }
        let o = got[i].overhead;
        let o_prior = o.map_or(0.0, |o| estimates[o.0].prior);
        let s = travel::split(
            &got[i].drives,
            estimates[i].prior,
            o_prior,
            priors.duration_weight,
            o.is_some(),
        );
        got[i].durations.extend(s.speeds);
        if let Some(o) = o {
            got[o.0].durations.extend(s.overheads);
        }
    }
    Ok(estimates
        .iter()
        .zip(got)
        .enumerate()
        .map(|(i, (est, g))| {
            // Without evidence the declared value stands exactly (e^ln x need not be x).
            let clamp = |v: f64, n: usize| {
                if n == 0 {
                    est.prior
                } else {
                    rounded(est.kind, v).clamp(est.range.0, est.range.1)
                }
            };
            match est.kind {
                EstimateKind::Probability => {
                    let f = beta::fit(est.prior, priors.probability_weight, &g.trials);
                    Fit {
                        estimate: EstimateId(i),
                        value: clamp(f.mean, f.trials),
                        interval: f.interval,
                        spread: None,
                        observations: f.trials,
                        weight: g.trials.iter().map(|t| t.trials).sum(),
                    }
                }
                EstimateKind::Duration | EstimateKind::Speed => {
                    let f = lognormal::fit_weighed(
                        est.prior,
                        priors.duration_spread,
                        priors.duration_weight,
                        &g.durations,
                    );
                    Fit {
                        estimate: EstimateId(i),
                        value: clamp(f.median, f.observations),
                        interval: f.interval,
                        spread: Some(f.spread),
                        observations: f.observations,
                        weight: f.weight,
                    }
                }
            }
        })
        .collect())
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::declare::Key;

    /// An estimate `[estimates] name` of `kind` and `prior`, range [0, 100].
    pub(crate) fn est(name: &str, kind: EstimateKind, prior: f64) -> Estimate {
        Estimate {
            name: name.into(),
            kind,
            prior,
            doc: String::new(),
            informed_by: Vec::new(),
            key: Key::Field { table: "estimates".into(), field: name.into() },
            spread_key: None,
            range: (0.0, 100.0),
        }
    }

    #[test]
    fn each_estimate_gets_its_own_evidence() {
        let ests = [
            est("p", EstimateKind::Probability, 0.9),
            est("overhead", EstimateKind::Duration, 6.0),
            est("speed", EstimateKind::Speed, 0.4),
            est("untouched", EstimateKind::Duration, 3.0),
        ];
        let mut ev = Vec::new();
        for i in 0..300 {
            ev.push(Evidence {
                estimate: EstimateId(0),
                observation: Observation::Outcome { ok: i % 2 == 0, factor: 1.0 },
            });
            let m = 1.0 + (i % 8) as f64;
            ev.push(Evidence {
                estimate: EstimateId(2),
                observation: Observation::Travel {
                    metres: m,
                    seconds: m / 0.5 + 4.0,
                    overhead: Some(EstimateId(1)),
                },
            });
        }
        let fits = fit(&ests, &ev, &Priors::default()).unwrap();
        assert!((fits[0].value - 0.5).abs() < 0.03, "{:?}", fits[0]);
        assert!((fits[1].value - 4.0).abs() < 0.2, "{:?}", fits[1]);
        assert!((fits[2].value - 0.5).abs() < 0.02, "{:?}", fits[2]);
        assert_eq!(fits[3].observations, 0);
        assert_eq!(fits[3].value, 3.0);
        assert_eq!(fits[0].observations, 300);
        assert_eq!(fits[1].observations, 300);
    }

    #[test]
    fn evidence_of_the_wrong_kind_is_a_declaration_error() {
        let ests = [est("p", EstimateKind::Probability, 0.9)];
        let ev = [Evidence {
            estimate: EstimateId(0),
            observation: Observation::Duration { seconds: 1.0 },
        }];
        let e = fit(&ests, &ev, &Priors::default()).unwrap_err();
        assert!(e.to_string().contains("`p`"), "{e}");
        let ev = [Evidence {
            estimate: EstimateId(3),
            observation: Observation::Duration { seconds: 1.0 },
        }];
        assert!(fit(&ests, &ev, &Priors::default()).is_err());
    }

    #[test]
    fn fitted_values_stay_in_the_declared_range() {
        let mut e = est("p", EstimateKind::Probability, 0.9);
        e.range = (0.8, 1.0);
        let ev: Vec<Evidence> = (0..100)
            .map(|_| Evidence {
                estimate: EstimateId(0),
                observation: Observation::Outcome { ok: false, factor: 1.0 },
            })
            .collect();
        let fits = fit(&[e], &ev, &Priors::default()).unwrap();
        assert_eq!(fits[0].value, 0.8);
    }
}
