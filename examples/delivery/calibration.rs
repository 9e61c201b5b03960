//! The delivery robot's estimates for calibration from run logs (the
//! `calibrate` crate): the model's chances and times, and each door's
//! driving time, odds of being locked and (with a reader) of unlocking.
//! An outcome or a time counts only where the command model uses that
//! estimate: a command whose preconditions failed (at once, costing
//! nothing) says nothing.

use calibrate::{
    Calibrate, Ended, Estimate, EstimateId, EstimateKind, Evidence, Fitted, Key, LogField,
    Observation, Outcome,
};

use super::sim::Scenario;
use super::{Command, DoorState, Place, State};

/// The model's estimates, in declaration order (their [`EstimateId`]s):
/// name, kind, one line.
const MODEL: [(&str, EstimateKind, &str); 7] = [
    ("p_pick", EstimateKind::Probability, "chance that a pick works"),
    ("p_dock", EstimateKind::Probability, "chance that docking finds the contacts"),
    ("locked_s", EstimateKind::Duration, "time lost finding a door locked (a failed move)"),
    ("unlock_s", EstimateKind::Duration, "time of a card swipe (unlock)"),
    ("pick_s", EstimateKind::Duration, "time of a pick"),
    ("drop_s", EstimateKind::Duration, "time of a drop"),
    ("dock_s", EstimateKind::Duration, "time of a docking manoeuvre"),
];

/// Estimates per door, after the model's: its time, its odds, its reader.
const PER_DOOR: usize = 3;

/// A delivery scenario's estimates, for calibration.
pub struct Calibration {
    scenario: Scenario,
}

impl Calibration {
    /// The calibration of a scenario.
    pub fn new(scenario: &Scenario) -> Calibration {
        Calibration { scenario: scenario.clone() }
    }

    fn model(i: usize) -> EstimateId {
        EstimateId(i)
    }

    /// The estimates of door `d` (by its index in the map): seconds, p_locked, p_unlock.
    fn door(d: usize, k: usize) -> EstimateId {
        EstimateId(MODEL.len() + PER_DOOR * d + k)
    }

    fn value(&self, i: usize) -> f64 {
        let m = &self.scenario.model;
        [m.p_pick, m.p_dock, m.locked_s, m.unlock_s, m.pick_s, m.drop_s, m.dock_s][i]
    }
}

fn push(out: &mut Vec<Evidence>, estimate: EstimateId, observation: Observation) {
    out.push(Evidence { estimate, observation });
}

fn trial(out: &mut Vec<Evidence>, estimate: EstimateId, ok: bool) {
    push(out, estimate, Observation::Outcome { ok, factor: 1.0 });
}

impl Calibrate for Calibration {
    type Command = Command;
    type State = State;
    type Settings = Scenario;

    fn estimates(&self) -> Vec<Estimate> {
        use LogField::{Command, Duration, Ok, StateAfter, StateBefore};
        let mut out: Vec<Estimate> = MODEL
            .iter()
            .enumerate()
            .map(|(i, &(name, kind, doc))| Estimate {
                name: format!("model.{name}"),
                kind,
                prior: self.value(i),
                doc: doc.into(),
                informed_by: match kind {
                    EstimateKind::Probability => vec![Command, Ok, StateBefore],
                    _ => vec![Command, Ok, Duration],
                },
                key: Key::Field { table: "model".into(), field: name.into() },
                spread_key: None,
                range: if kind == EstimateKind::Probability { (0.0, 1.0) } else { (0.1, 3600.0) },
            })
            .collect();
        for spec in &self.scenario.map.doors {
            let door = format!("{:?}", spec.name);
            let key = |field: &str| Key::Item {
                array: "map.doors".into(),
                by: "name".into(),
                item: door.clone(),
                field: field.into(),
            };
            let per_door = [
                (
                    "seconds",
                    EstimateKind::Duration,
                    spec.seconds,
                    "driving time through it (a move that got through)",
                    vec![Command, Ok, Duration],
                ),
                (
                    "p_locked",
                    EstimateKind::Probability,
                    spec.p_locked,
                    "chance that it is locked when first met",
                    vec![Command, StateBefore, StateAfter],
                ),
                (
                    "p_unlock",
                    EstimateKind::Probability,
                    spec.p_unlock,
                    "chance that its reader accepts the card (a locked door)",
                    vec![Command, Ok, StateBefore],
                ),
            ];
            for (field, kind, prior, doc, informed_by) in per_door {
                out.push(Estimate {
                    name: format!("{door}.{field}"),
                    kind,
                    prior,
                    doc: format!("the {door} door: {doc}"),
                    informed_by,
                    key: key(field),
                    spread_key: None,
                    range: if kind == EstimateKind::Probability {
                        (0.0, 1.0)
                    } else {
                        (0.1, 3600.0)
                    },
                });
            }
        }
        out
    }

    fn evidence(&self, e: &Ended<'_, Command, State>, out: &mut Vec<Evidence>) {
        let ok = match e.outcome {
            Outcome::Ok => true,
            Outcome::Failed => false,
            Outcome::TimedOut | Outcome::Refused => return,
        };
        let (map, s, after) = (&self.scenario.map, e.before, e.after);
        let timed = |out: &mut Vec<Evidence>, i: usize| {
            push(out, Self::model(i), Observation::Duration { seconds: e.seconds })
        };
        match *e.command {
            Command::Move(door) | Command::Unlock(door) => {
                let Some(d) = map.index(door) else { return };
                let Some(spec) = map.door(door) else { return };
                if spec.other_side(s.robot).is_none() {
                    return;
                }
                // A door first met: locked or not, as the robot found it.
                if s.door(map, door) == DoorState::Unknown {
                    match after.door(map, door) {
                        DoorState::Locked => trial(out, Self::door(d, 1), true),
                        DoorState::Open => trial(out, Self::door(d, 1), false),
                        DoorState::Unknown => {}
                    }
                }
                match *e.command {
                    Command::Move(_) if ok => {
                        push(out, Self::door(d, 0), Observation::Duration { seconds: e.seconds })
                    }
                    Command::Move(_) if after.door(map, door) == DoorState::Locked => timed(out, 2),
                    Command::Unlock(_) if spec.card_reader => {
                        timed(out, 3);
                        if s.door(map, door) == DoorState::Locked {
                            trial(out, Self::door(d, 2), ok);
                        }
                    }
                    _ => {}
                }
            }
            Command::Pick(package) => {
                let here = s.parcel(package).is_some_and(|p| p.at == Place::In(s.robot));
                if here && s.carrying().is_none() {
                    trial(out, Self::model(0), ok);
                    timed(out, 4);
                }
            }
            Command::Drop(package) => {
                if ok && s.carrying() == Some(package) {
                    timed(out, 5);
                }
            }
            Command::Dock(dock) => {
                if map.dock_room(dock) == Some(s.robot) && s.docked != Some(dock) {
                    trial(out, Self::model(1), ok);
                    timed(out, 6);
                }
            }
            // Charging runs to full at the model's rate: not declared.
            Command::Charge(_) => {}
        }
    }

    fn with_fitted(&self, fitted: &[Fitted]) -> Result<Scenario, String> {
        let mut sc = self.scenario.clone();
        for f in fitted {
            let i = f.estimate.0;
            let m = &mut sc.model;
            let field = match i {
                0 => &mut m.p_pick,
                1 => &mut m.p_dock,
                2 => &mut m.locked_s,
                3 => &mut m.unlock_s,
                4 => &mut m.pick_s,
                5 => &mut m.drop_s,
                6 => &mut m.dock_s,
                _ => {
                    let (d, k) = ((i - MODEL.len()) / PER_DOOR, (i - MODEL.len()) % PER_DOOR);
                    let spec =
                        sc.map.doors.get_mut(d).ok_or_else(|| format!("no estimate #{i}"))?;
                    match k {
                        0 => &mut spec.seconds,
                        1 => &mut spec.p_locked,
                        _ => &mut spec.p_unlock,
                    }
                }
            };
            *field = f.value;
        }
        Ok(sc)
    }
}
