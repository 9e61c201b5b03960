//! The estimates of a Mobipick scenario as the calibration crate sees them:
//! every field the generator's `estimate_gap` perturbs, the two detection
//! probabilities of the learning belief, and each object's `success`; the
//! evidence of each command is in `calibration/evidence.rs`.

mod evidence;

use crate::config::Estimates;
use crate::domain::Mobipick;
use crate::scenario::{range_of, Bound, Scenario};
use calibrate::{
    Calibrate, Ended, Estimate, EstimateId, EstimateKind, Evidence, Fitted, Key, LogField,
};

/// The scalar estimates, in declaration order: name, kind, one line.
const SCALARS: [(&str, EstimateKind, &str); 13] = [
    ("speed", EstimateKind::Speed, "base speed of a drive (move), net of drive_overhead"),
    ("drive_overhead", EstimateKind::Duration, "fixed time per drive (move)"),
    ("nav_success", EstimateKind::Probability, "chance that a move reaches its goal"),
    ("arm_time", EstimateKind::Duration, "time of set_arm_joints and move_arm_to_pose"),
    ("perceive_time", EstimateKind::Duration, "time of perceive_table"),
    ("read_time", EstimateKind::Duration, "time of read_current_pose"),
    ("grasp_time", EstimateKind::Duration, "time of grasp"),
    ("place_time", EstimateKind::Duration, "time of place"),
    ("store_time", EstimateKind::Duration, "time of store_object"),
    ("place_success", EstimateKind::Probability, "chance that a place or store_object works"),
    (
        "loaded_box_grasp",
        EstimateKind::Probability,
        "factor on the grasp success of a box holding objects",
    ),
    (
        "read_detect",
        EstimateKind::Probability,
        "chance that read_current_pose detects an object where it is believed (learning belief)",
    ),
    (
        "table_detect",
        EstimateKind::Probability,
        "chance that perceive_table reports a located object in view (learning belief)",
    ),
];

/// Where each scalar estimate is in [`SCALARS`] (and so its [`EstimateId`]).
mod id {
    pub const SPEED: usize = 0;
    pub const DRIVE_OVERHEAD: usize = 1;
    pub const NAV_SUCCESS: usize = 2;
    pub const ARM_TIME: usize = 3;
    pub const PERCEIVE_TIME: usize = 4;
    pub const READ_TIME: usize = 5;
    pub const GRASP_TIME: usize = 6;
    pub const PLACE_TIME: usize = 7;
    pub const STORE_TIME: usize = 8;
    pub const PLACE_SUCCESS: usize = 9;
    pub const LOADED_BOX_GRASP: usize = 10;
    pub const READ_DETECT: usize = 11;
    pub const TABLE_DETECT: usize = 12;
}

/// The value of a scalar estimate by its position in [`SCALARS`].
fn scalar(e: &Estimates, i: usize) -> f64 {
    [
        e.speed,
        e.drive_overhead,
        e.nav_success,
        e.arm_time,
        e.perceive_time,
        e.read_time,
        e.grasp_time,
        e.place_time,
        e.store_time,
        e.place_success,
        e.loaded_box_grasp,
        e.read_detect,
        e.table_detect,
    ][i]
}

/// The field of a scalar estimate by its position in [`SCALARS`].
fn scalar_mut(e: &mut Estimates, i: usize) -> Option<&mut f64> {
    Some(match i {
        id::SPEED => &mut e.speed,
        id::DRIVE_OVERHEAD => &mut e.drive_overhead,
        id::NAV_SUCCESS => &mut e.nav_success,
        id::ARM_TIME => &mut e.arm_time,
        id::PERCEIVE_TIME => &mut e.perceive_time,
        id::READ_TIME => &mut e.read_time,
        id::GRASP_TIME => &mut e.grasp_time,
        id::PLACE_TIME => &mut e.place_time,
        id::STORE_TIME => &mut e.store_time,
        id::PLACE_SUCCESS => &mut e.place_success,
        id::LOADED_BOX_GRASP => &mut e.loaded_box_grasp,
        id::READ_DETECT => &mut e.read_detect,
        id::TABLE_DETECT => &mut e.table_detect,
        _ => return None,
    })
}

/// The spread the models sample a scalar estimate from (times and the
/// speed; `None` for the others, the overhead included: a drive samples
/// its speed).
fn spread_mut(e: &mut Estimates, i: usize) -> Option<&mut Option<f64>> {
    Some(match i {
        id::SPEED => &mut e.speed_spread,
        id::ARM_TIME => &mut e.arm_time_spread,
        id::PERCEIVE_TIME => &mut e.perceive_time_spread,
        id::READ_TIME => &mut e.read_time_spread,
        id::GRASP_TIME => &mut e.grasp_time_spread,
        id::PLACE_TIME => &mut e.place_time_spread,
        id::STORE_TIME => &mut e.store_time_spread,
        _ => return None,
    })
}

/// The accepted range of a scenario field (an open bound at 0 becomes a
/// thousandth: a fitted time or speed is never 0).
fn range(field: &str) -> (f64, f64) {
    let Some(r) = range_of(field) else { return (0.0, f64::MAX) };
    let lo = match r.min {
        Bound::Closed(v) => v,
        Bound::Open(v) => v + 1e-3,
    };
    (lo, r.max.value())
}

/// A scenario's estimates and the domain its models run in, for calibration.
pub struct Calibration {
    scenario: Scenario,
    domain: Mobipick,
}

impl Calibration {
    /// The calibration of a scenario.
    pub fn new(scenario: &Scenario) -> Calibration {
        Calibration { scenario: scenario.clone(), domain: scenario.domain() }
    }

    /// The estimate of object `o`'s grasp success.
    fn object(&self, o: usize) -> EstimateId {
        EstimateId(SCALARS.len() + o)
    }
}

impl Calibrate for Calibration {
    type Command = crate::Command;
    type State = crate::State;
    type Settings = Scenario;

    fn estimates(&self) -> Vec<Estimate> {
        use LogField::{Command, Duration, Ok, StateAfter, StateBefore};
        let e = &self.scenario.estimates;
        let mut out: Vec<Estimate> = SCALARS
            .iter()
            .enumerate()
            .map(|(i, &(name, kind, doc))| {
                let informed_by = match (i, kind) {
                    (id::SPEED | id::DRIVE_OVERHEAD, _) => {
                        vec![Command, Duration, StateBefore, StateAfter]
                    }
                    (_, EstimateKind::Duration) => vec![Command, Duration],
                    (id::NAV_SUCCESS, _) => vec![Command, Ok],
                    _ => vec![Command, Ok, StateBefore, StateAfter],
                };
                Estimate {
                    name: name.to_string(),
                    kind,
                    prior: scalar(e, i),
                    doc: doc.to_string(),
                    informed_by,
                    key: Key::Field { table: "estimates".into(), field: name.into() },
                    spread_key: spread_mut(&mut Estimates::default(), i).map(|_| Key::Field {
                        table: "estimates".into(),
                        field: format!("{name}_spread"),
                    }),
                    range: range(&format!("estimates.{name}")),
                }
            })
            .collect();
        for spec in &self.scenario.layout.objects {
            out.push(Estimate {
                name: format!("{}.success", spec.name),
                kind: EstimateKind::Probability,
                prior: spec.success,
                doc: format!(
                    "chance that a grasp of {} works (with a fine pose estimate)",
                    spec.name
                ),
                informed_by: vec![Command, Ok, StateBefore],
                key: Key::Item {
                    array: "objects".into(),
                    by: "name".into(),
                    item: spec.name.clone(),
                    field: "success".into(),
                },
                spread_key: None,
                range: range("objects[].success"),
            });
        }
        out
    }

    fn evidence(&self, ended: &Ended<'_, crate::Command, crate::State>, out: &mut Vec<Evidence>) {
        evidence::of(self, ended, out);
    }

    fn with_fitted(&self, fitted: &[Fitted]) -> Result<Scenario, String> {
        let mut sc = self.scenario.clone();
        let n = SCALARS.len();
        for f in fitted {
            let i = f.estimate.0;
            if i < n {
                if let Some(field) = scalar_mut(&mut sc.estimates, i) {
                    *field = f.value;
                }
                if let (Some(spread), Some(s)) = (spread_mut(&mut sc.estimates, i), f.spread) {
                    *spread = Some(s);
                }
            } else {
                let spec =
                    sc.layout.objects.get_mut(i - n).ok_or_else(|| format!("no estimate #{i}"))?;
                spec.success = f.value;
            }
        }
        Ok(sc)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_declared_priors_are_the_scenarios_values() {
        let sc = Scenario::parse("t.toml", include_str!("../../../scenarios/1.1-box-used.toml"))
            .unwrap();
        let c = Calibration::new(&sc);
        let ests = c.estimates();
        assert_eq!(ests.len(), SCALARS.len() + sc.layout.objects.len());
        let by = |name: &str| ests.iter().find(|e| e.name == name).unwrap();
        assert_eq!(by("loaded_box_grasp").prior, 0.95);
        assert_eq!(by("speed").prior, sc.estimates.speed);
        assert_eq!(by("mustard.success").prior, 0.85);
        assert_eq!(by("speed").range, (1e-3, 5.0));
        // Every scalar reads and writes the same field.
        for (i, (name, ..)) in SCALARS.iter().enumerate() {
            let mut e = sc.estimates.clone();
            *scalar_mut(&mut e, i).unwrap() = 0.123;
            assert_eq!(scalar(&e, i), 0.123, "{name}");
        }
        let fitted = [
            Fitted { estimate: EstimateId(id::GRASP_TIME), value: 20.0, spread: Some(0.1) },
            Fitted { estimate: c.object(2), value: 0.5, spread: None },
        ];
        let new = c.with_fitted(&fitted).unwrap();
        assert_eq!(new.estimates.grasp_time, 20.0);
        assert_eq!(new.estimates.grasp_time_spread, Some(0.1));
        assert_eq!(new.estimates.place_time_spread, None);
        let spread = |name: &str| ests.iter().find(|e| e.name == name).unwrap().spread_key.clone();
        assert_eq!(spread("grasp_time").unwrap().to_string(), "[estimates] grasp_time_spread");
        assert_eq!(spread("drive_overhead"), None);
        assert_eq!(spread("nav_success"), None);
        assert_eq!(new.layout.objects[2].success, 0.5);
        assert_eq!(new.truth, sc.truth);
        assert!(c
            .with_fitted(&[Fitted { estimate: EstimateId(99), value: 0.5, spread: None }])
            .is_err());
    }
}
