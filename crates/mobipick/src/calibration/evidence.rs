//! What one ended Mobipick command says about the estimates, read as the
//! planner's command models (`Domain::model`) use them: an outcome counts
//! for an estimate only where the model's chance is that estimate (times a
//! factor the state before gives), a time only where the model's time is
//! that estimate.
//!
//! Left out: commands that timed out or were refused (their time and
//! outcome are not the command's), arm commands during an e-stop (the
//! model fails them whatever the estimates), commands a restart cut off
//! (the state after is the forgetting one), and waits (not estimated).
//! Drives count only when they reached their goal: the distance is then
//! from the base before to the base after (the goal).

use super::{id, Calibration};
use crate::belief;
use crate::domain::Command;
use crate::state::State;
use crate::types::{Place, Surface};
use calibrate::{Ended, EstimateId, Evidence, Observation, Outcome};

/// Push an outcome of `estimate` with the model's `factor` on it.
fn outcome(out: &mut Vec<Evidence>, estimate: EstimateId, ok: bool, factor: f64) {
    if factor > 0.0 {
        out.push(Evidence {
            estimate,
            observation: Observation::Outcome { ok, factor: factor.min(1.0) },
        });
    }
}

fn duration(out: &mut Vec<Evidence>, i: usize, seconds: f64) {
    out.push(Evidence { estimate: EstimateId(i), observation: Observation::Duration { seconds } });
}

/// The evidence of `e` for `c`'s estimates.
pub fn of(c: &Calibration, e: &Ended<'_, Command, State>, out: &mut Vec<Evidence>) {
    let (s, after) = (e.before, e.after);
    let ok = match e.outcome {
        Outcome::Ok => true,
        Outcome::Failed => false,
        Outcome::TimedOut | Outcome::Refused => return,
    };
    if (s.estop && e.command.uses_arm()) || (after.stale && !s.stale) {
        return;
    }
    let d = &c.domain;
    match *e.command {
        Command::Move(_, _, to) => {
            out.push(Evidence {
                estimate: EstimateId(id::NAV_SUCCESS),
                observation: Observation::Outcome { ok, factor: 1.0 },
            });
            if ok && after.at == Some(to) {
                let metres = s.base.distance(&after.base);
                out.push(Evidence {
                    estimate: EstimateId(id::SPEED),
                    observation: Observation::Travel {
                        metres,
                        seconds: e.seconds,
                        overhead: Some(EstimateId(id::DRIVE_OVERHEAD)),
                    },
                });
            }
        }
        Command::SetArmJoints(..) | Command::MoveArmToPose(..) => {
            duration(out, id::ARM_TIME, e.seconds)
        }
        Command::PerceiveTable(_, tb, pan, lift) => {
            duration(out, id::PERCEIVE_TIME, e.seconds);
            if !d.learns() || !s.is_table(tb) {
                return;
            }
            // Each object located on the table and in view is a trial of
            // table_detect: reported, it has a new pose estimate (or a
            // surer belief) after; missed, the belief only doubts it.
            for o in s.object_ids() {
                let b = s.obj(o);
                let loose = s.holding != Some(o) && b.inside.is_none() && !b.delivered;
                if !loose || b.on != Some(tb) || b.pose.is_none() || !d.sees(s, o, pan, lift) {
                    continue;
                }
                let a = after.obj(o);
                let found = a.pose != b.pose || a.here > b.here;
                let factor = f64::from(belief::chance_on(s, o, tb) * d.side_factor(s, o));
                outcome(out, EstimateId(id::TABLE_DETECT), found, factor);
            }
        }
        Command::ReadCurrentPose(_, o, pan, lift) => {
            duration(out, id::READ_TIME, e.seconds);
            if !d.learns() || !s.is_object(o) {
                return;
            }
            if d.within_reach(s, o) && d.sees(s, o, pan, lift) {
                let here = s.obj(o).on.map_or(0.0, |tb| belief::chance_on(s, o, tb));
                let factor = f64::from(here * d.side_factor(s, o));
                outcome(out, EstimateId(id::READ_DETECT), ok, factor);
            }
        }
        Command::Grasp(_, o, from) => {
            duration(out, id::GRASP_TIME, e.seconds);
            if !s.is_object(o) {
                return;
            }
            let b = *s.obj(o);
            let reachable = match from {
                Surface::Table(tb) => b.on == Some(tb) && s.at.and_then(Place::beside) == Some(tb),
                Surface::Box(bx) => b.inside == Some(bx),
            };
            if s.holding.is_some() || !reachable {
                return;
            }
            // The model halves the chance without a fine pose estimate.
            let coarse = if !b.fine && matches!(from, Surface::Table(_)) { 0.5 } else { 1.0 };
            let success = d.layout.objects[o.0 as usize].success;
            if s.contents(o).next().is_some() {
                // A loaded box: its own success (the declared one) times the factor.
                outcome(out, EstimateId(id::LOADED_BOX_GRASP), ok, coarse * success);
            } else {
                outcome(out, c.object(o.0 as usize), ok, coarse);
            }
        }
        Command::Place(_, o, tb) => {
            duration(out, id::PLACE_TIME, e.seconds);
            if s.holding == Some(o) && s.at.and_then(Place::beside) == Some(tb) {
                outcome(out, EstimateId(id::PLACE_SUCCESS), ok, 1.0);
            }
        }
        Command::StoreObject(_, tb, o, bx) => {
            duration(out, id::STORE_TIME, e.seconds);
            if !s.is_object(bx) {
                return;
            }
            let box_here = s.obj(bx).on == Some(tb) && s.at.and_then(Place::beside) == Some(tb);
            if s.holding != Some(o) || !box_here {
                return;
            }
            // A doubted box is found with the belief's chance (see the model).
            let doubted = d.learns() && s.obj(bx).missed;
            let factor = if doubted { f64::from(belief::chance_on(s, bx, tb)) } else { 1.0 };
            outcome(out, EstimateId(id::PLACE_SUCCESS), ok, factor);
        }
        Command::Wait(..) => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Scenario;
    use crate::types::{ObjId, Robot, TableId};
    use calibrate::Calibrate;

    fn calibration() -> Calibration {
        let text = include_str!("../../../../scenarios/1.1-box-used.toml");
        Calibration::new(&Scenario::parse("1.1.toml", text).unwrap())
    }

    fn evidence(
        c: &Calibration,
        command: Command,
        outcome: Outcome,
        seconds: f64,
        before: &State,
        after: &State,
    ) -> Vec<Evidence> {
        let mut out = Vec::new();
        c.evidence(&Ended { command: &command, outcome, seconds, before, after }, &mut out);
        out
    }

    const R: Robot = Robot(1);
    const T2: TableId = TableId(1);

    /// The state at table_2's base with mustard (object 2) located there.
    fn at_table(c: &Calibration, fine: bool) -> State {
        let mut s = c.domain.initial_state();
        let base = c.domain.place_pose(Place::Base(T2));
        s.base = base;
        s.at = Some(Place::Base(T2));
        let spot = c.domain.layout.table(T2).local(0.1, -0.2, 0.0);
        c.domain.place_belief(&mut s, ObjId(2), spot, fine);
        s
    }

    #[test]
    fn a_drive_that_arrived_is_a_success_and_a_distance() {
        let c = calibration();
        let before = c.domain.initial_state();
        let mut after = c.domain.initial_state();
        after.base = c.domain.place_pose(Place::Base(T2));
        after.at = Some(Place::Base(T2));
        let ev = evidence(
            &c,
            Command::Move(R, Place::Start, Place::Base(T2)),
            Outcome::Ok,
            30.0,
            &before,
            &after,
        );
        assert_eq!(ev.len(), 2);
        assert_eq!(ev[0].estimate, EstimateId(id::NAV_SUCCESS));
        assert_eq!(ev[0].observation, Observation::Outcome { ok: true, factor: 1.0 });
        let Observation::Travel { metres, seconds, overhead } = ev[1].observation else {
            panic!("{ev:?}")
        };
        assert!((metres - before.base.distance(&after.base)).abs() < 1e-12 && metres > 5.0);
        assert_eq!((seconds, overhead), (30.0, Some(EstimateId(id::DRIVE_OVERHEAD))));
        // A drive that failed is a failure, and no distance.
        let ev = evidence(
            &c,
            Command::Move(R, Place::Start, Place::Base(T2)),
            Outcome::Failed,
            30.0,
            &before,
            &before,
        );
        assert_eq!(
            ev,
            vec![Evidence {
                estimate: EstimateId(id::NAV_SUCCESS),
                observation: Observation::Outcome { ok: false, factor: 1.0 }
            }]
        );
    }

    #[test]
    fn a_grasp_informs_its_objects_success_with_the_models_factor() {
        let c = calibration();
        let grasp = Command::Grasp(R, ObjId(2), Surface::Table(T2));
        let fine = at_table(&c, true);
        let ev = evidence(&c, grasp, Outcome::Failed, 14.0, &fine, &fine);
        assert_eq!(
            ev[0],
            Evidence {
                estimate: EstimateId(id::GRASP_TIME),
                observation: Observation::Duration { seconds: 14.0 }
            }
        );
        assert_eq!(
            ev[1],
            Evidence {
                estimate: c.object(2),
                observation: Observation::Outcome { ok: false, factor: 1.0 }
            }
        );
        let coarse = at_table(&c, false);
        let ev = evidence(&c, grasp, Outcome::Ok, 14.0, &coarse, &coarse);
        assert_eq!(ev[1].observation, Observation::Outcome { ok: true, factor: 0.5 });
        // Holding something already, the model fails it whatever the estimate.
        let mut full = at_table(&c, true);
        full.holding = Some(ObjId(0));
        assert_eq!(evidence(&c, grasp, Outcome::Failed, 2.0, &full, &full).len(), 1);
    }

    #[test]
    fn a_loaded_box_informs_the_loaded_factor() {
        let c = calibration();
        let mut s = at_table(&c, true);
        let bx = ObjId(4);
        let spot = c.domain.layout.table(T2).local(0.05, 0.35, 0.0);
        c.domain.place_belief(&mut s, bx, spot, true);
        s.obj_mut(ObjId(3)).inside = Some(bx);
        let ev = evidence(&c, Command::Grasp(R, bx, Surface::Table(T2)), Outcome::Ok, 14.0, &s, &s);
        assert_eq!(
            ev[1],
            Evidence {
                estimate: EstimateId(id::LOADED_BOX_GRASP),
                observation: Observation::Outcome { ok: true, factor: 0.95 }
            }
        );
    }

    #[test]
    fn places_and_stores_inform_place_success() {
        let c = calibration();
        let mut s = at_table(&c, true);
        s.holding = Some(ObjId(2));
        let ev = evidence(&c, Command::Place(R, ObjId(2), T2), Outcome::Ok, 10.0, &s, &s);
        assert_eq!(
            ev[1],
            Evidence {
                estimate: EstimateId(id::PLACE_SUCCESS),
                observation: Observation::Outcome { ok: true, factor: 1.0 }
            }
        );
        // At another table the model fails the place: only the time counts.
        let ev =
            evidence(&c, Command::Place(R, ObjId(2), TableId(0)), Outcome::Failed, 10.0, &s, &s);
        assert_eq!(ev.len(), 1);
    }

    #[test]
    fn what_the_estimates_do_not_decide_gives_nothing() {
        let c = calibration();
        let s = at_table(&c, true);
        let grasp = Command::Grasp(R, ObjId(2), Surface::Table(T2));
        for outcome in [Outcome::TimedOut, Outcome::Refused] {
            assert!(evidence(&c, grasp, outcome, 90.0, &s, &s).is_empty());
        }
        let mut stopped = at_table(&c, true);
        stopped.estop = true;
        assert!(evidence(&c, grasp, Outcome::Failed, 1.0, &stopped, &stopped).is_empty());
        let mut restarted = at_table(&c, true);
        restarted.stale = true;
        assert!(evidence(&c, grasp, Outcome::Failed, 14.0, &s, &restarted).is_empty());
        assert!(evidence(&c, Command::Wait(R, 10), Outcome::Ok, 10.0, &s, &s).is_empty());
        let arm = evidence(&c, Command::SetArmJoints(R, 0, -40), Outcome::Ok, 4.5, &s, &s);
        assert_eq!(
            arm,
            vec![Evidence {
                estimate: EstimateId(id::ARM_TIME),
                observation: Observation::Duration { seconds: 4.5 }
            }]
        );
    }
}
