//! Online calibration of a Mobipick run (`[planner] calibrate_online`):
//! the actor's [`Learner`] that turns each ended command into evidence
//! through the same declaration `rae calibrate` reads logs with
//! ([`mobipick::Calibration`]), keeps the fits current with forgetting
//! ([`calibrate::Online`], rate `[planner] forgetting`), and hands the
//! planner a domain built from the scenario with the fitted values.
//!
//! Navigation success is one estimate for every table (`nav_success`): a
//! table that became blocked lowers it for all of them, and drives that
//! work anywhere raise it again. The planner cannot learn that one table
//! is blocked; it learns that drives fail more often than it believed.

use calibrate::{Calibrate, Ended, Online, Outcome, Priors};
use mobipick::{Calibration, Mobipick, Scenario};
use rae::{CommandEnd, Ending, Learner, ModelValue};
use std::sync::Arc;

/// The learner of a run that calibrates online.
pub struct OnlineCalibration {
    calibration: Calibration,
    online: Online,
    /// The planner's model.
    model: Arc<Mobipick>,
    /// The scenario with the latest fits, when they moved since `model`
    /// was built (built into it at the next decision).
    pending: Option<Scenario>,
}

impl OnlineCalibration {
    /// Calibration of `sc`'s estimates, with its forgetting rate and the
    /// offline priors' weights (10 pseudo-observations, spread 0.2).
    pub fn new(sc: &Scenario) -> Result<OnlineCalibration, calibrate::CalibrateError> {
        let calibration = Calibration::new(sc);
        let online =
            Online::new(calibration.estimates(), Priors::default(), sc.planner.forgetting)?;
        Ok(OnlineCalibration { calibration, online, model: Arc::new(sc.domain()), pending: None })
    }

    /// The estimates as calibrated so far.
    pub fn online(&self) -> &Online {
        &self.online
    }
}

impl Learner<Mobipick> for OnlineCalibration {
    fn ended(&mut self, end: &CommandEnd<'_, Mobipick>) -> Result<Vec<ModelValue>, String> {
        let outcome = match end.ending {
            Ending::Ok => Outcome::Ok,
            Ending::Failed => Outcome::Failed,
            Ending::TimedOut => Outcome::TimedOut,
            Ending::Refused => Outcome::Refused,
        };
        let ended = Ended {
            command: end.command,
            outcome,
            seconds: end.seconds,
            before: end.before,
            after: end.after,
        };
        let mut evidence = Vec::new();
        self.calibration.evidence(&ended, &mut evidence);
        let moved = self.online.add(&evidence).map_err(|e| e.to_string())?;
        if !moved.is_empty() {
            self.pending = Some(self.calibration.with_fitted(&self.online.fitted())?);
        }
        let (estimates, fits) = (self.online.estimates(), self.online.fits());
        Ok(moved
            .into_iter()
            .map(|id| {
                let fit = &fits[id.0];
                ModelValue {
                    name: estimates[id.0].name.clone(),
                    value: fit.value,
                    spread: fit.fitted().spread,
                    evidence: fit.weight,
                }
            })
            .collect())
    }

    fn model(&mut self) -> Option<Arc<Mobipick>> {
        if let Some(sc) = self.pending.take() {
            self.model = Arc::new(sc.domain());
        }
        Some(Arc::clone(&self.model))
    }
}
