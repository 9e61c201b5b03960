//! The spring-door domain's estimates for calibration from run logs (the
//! `calibrate` crate): every time and chance of [`Model`] but `door_s`
//! (which only orders routes). The model and the world run the same
//! [`step`](super::step), so an outcome or a time counts exactly where
//! `step` uses the estimate: the command's checks held on the state before.
//!
//! The state before a command is its root's last logged state; with robots
//! acting side by side a root's state can miss what another robot did
//! since, which loses a command's evidence (its checks fail) rather than
//! inventing any.

use calibrate::{
    Calibrate, Ended, Estimate, EstimateId, EstimateKind, Evidence, Fitted, Key, LogField,
    Observation, Outcome,
};

use super::{Command, Kind, Load, Model, Place, Problem, State, Status};

/// The estimates, in declaration order (their [`EstimateId`]s): name as
/// the problem file spells it (an array element with its index), kind, line.
const ESTIMATES: [(&str, EstimateKind, &str); 11] = [
    ("move_s", EstimateKind::Duration, "time of a move"),
    ("unlatch_s[0]", EstimateKind::Duration, "time of unlatching by the handle"),
    ("unlatch_s[1]", EstimateKind::Duration, "time of unlatching by a shove"),
    ("hold_s", EstimateKind::Duration, "time of holding a door"),
    ("pass_s", EstimateKind::Duration, "time of passing a door"),
    ("release_s", EstimateKind::Duration, "time of releasing a door"),
    ("take_s", EstimateKind::Duration, "time of a take"),
    ("put_s", EstimateKind::Duration, "time of a put"),
    ("p_move", EstimateKind::Probability, "chance that a move works"),
    ("p_unlatch[0]", EstimateKind::Probability, "chance that the handle unlatches a door"),
    ("p_unlatch[1]", EstimateKind::Probability, "chance that a shove unlatches a door"),
];

/// [`ESTIMATES`]' position of `p_spring`, declared after them.
const P_SPRING: usize = ESTIMATES.len();

fn field(m: &mut Model, i: usize) -> Option<&mut f64> {
    Some(match i {
        0 => &mut m.move_s,
        1 => &mut m.unlatch_s[0],
        2 => &mut m.unlatch_s[1],
        3 => &mut m.hold_s,
        4 => &mut m.pass_s,
        5 => &mut m.release_s,
        6 => &mut m.take_s,
        7 => &mut m.put_s,
        8 => &mut m.p_move,
        9 => &mut m.p_unlatch[0],
        10 => &mut m.p_unlatch[1],
        P_SPRING => &mut m.p_spring,
        _ => return None,
    })
}

/// A spring-door problem's estimates, for calibration.
pub struct Calibration {
    problem: Problem,
}

impl Calibration {
    /// The calibration of a problem.
    pub fn new(problem: &Problem) -> Calibration {
        Calibration { problem: problem.clone() }
    }
}

fn push(out: &mut Vec<Evidence>, i: usize, observation: Observation) {
    out.push(Evidence { estimate: EstimateId(i), observation });
}

impl Calibrate for Calibration {
    type Command = Command;
    type State = State;
    type Settings = Problem;

    fn estimates(&self) -> Vec<Estimate> {
        use LogField::{Command, Duration, Ok, StateAfter, StateBefore};
        let mut m = self.problem.estimates.clone();
        let declared = ESTIMATES.iter().copied().chain([(
            "p_spring",
            EstimateKind::Probability,
            "chance that a door first passed is a spring door",
        )]);
        declared
            .enumerate()
            .map(|(i, (name, kind, doc))| {
                let key = match name.split_once('[') {
                    Some((array, index)) => Key::Element {
                        table: "estimates".into(),
                        field: array.into(),
                        index: usize::from(index.starts_with('1')),
                    },
                    None => Key::Field { table: "estimates".into(), field: name.into() },
                };
                let prior = field(&mut m, i).map_or(f64::NAN, |v| *v);
                Estimate {
                    name: name.into(),
                    kind,
                    prior,
                    doc: doc.into(),
                    informed_by: match (i, kind) {
                        (P_SPRING, _) => vec![Command, StateBefore, StateAfter],
                        (_, EstimateKind::Duration) => vec![Command, Duration, StateBefore],
                        _ => vec![Command, Ok, StateBefore],
                    },
                    key,
                    spread_key: None,
                    range: if kind == EstimateKind::Probability {
                        (0.0, 1.0)
                    } else {
                        (0.0, 3600.0)
                    },
                }
            })
            .collect()
    }

    fn evidence(&self, e: &Ended<'_, Command, State>, out: &mut Vec<Evidence>) {
        let ok = match e.outcome {
            Outcome::Ok => true,
            Outcome::Failed => false,
            Outcome::TimedOut | Outcome::Refused => return,
        };
        let (l, s, seconds) = (&self.problem.layout, e.before, e.seconds);
        let time = |out: &mut Vec<Evidence>, i| push(out, i, Observation::Duration { seconds });
        let chance =
            |out: &mut Vec<Evidence>, i| push(out, i, Observation::Outcome { ok, factor: 1.0 });
        let known = |r: super::Robot| (r.0 as usize) < s.robots.len();
        match *e.command {
            Command::Move { robot, to }
                if known(robot) && l.edge(s.bot(robot).at, to) == Some(None) =>
            {
                time(out, 0);
                chance(out, 8);
            }
            Command::Unlatch { robot, door, how } if known(robot) => {
                let b = s.bot(robot);
                let fits = b.load == Load::Free && l.through(door, b.at).is_some();
                if fits && s.doors.get(door.0 as usize).is_some_and(|d| d.status == Status::Closed)
                {
                    let k = how as usize;
                    time(out, 1 + k);
                    chance(out, 9 + k);
                }
            }
            Command::Hold { robot, .. } | Command::Release { robot, .. } if known(robot) && ok => {
                time(out, if matches!(e.command, Command::Hold { .. }) { 3 } else { 5 });
            }
            Command::Pass { robot, door, to } if known(robot) => {
                let Some(d) = s.doors.get(door.0 as usize) else { return };
                if l.through(door, s.bot(robot).at) != Some(to) || d.status == Status::Closed {
                    return;
                }
                time(out, 4);
                if d.kind == Kind::Unknown {
                    match e.after.doors.get(door.0 as usize).map(|a| a.kind) {
                        Some(Kind::Spring) => {
                            push(out, P_SPRING, Observation::Outcome { ok: true, factor: 1.0 })
                        }
                        Some(Kind::Ordinary) => {
                            push(out, P_SPRING, Observation::Outcome { ok: false, factor: 1.0 })
                        }
                        _ => {}
                    }
                }
            }
            Command::Take { robot, item } if known(robot) && ok => {
                let b = s.bot(robot);
                if b.load == Load::Free
                    && s.items.get(item.0 as usize).is_some_and(|it| it.at == Place::In(b.at))
                {
                    time(out, 6);
                }
            }
            Command::Put { robot, item }
                if known(robot) && ok && s.bot(robot).load == Load::Carrying(item) =>
            {
                time(out, 7);
            }
            _ => {}
        }
    }

    fn with_fitted(&self, fitted: &[Fitted]) -> Result<Problem, String> {
        let mut p = self.problem.clone();
        for f in fitted {
            let v = field(&mut p.estimates, f.estimate.0)
                .ok_or_else(|| format!("no estimate #{}", f.estimate.0))?;
            *v = f.value;
        }
        Ok(p)
    }
}
