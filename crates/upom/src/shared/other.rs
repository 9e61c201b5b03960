//! The other root tasks as a decision carries them (`Decision::others`).

use opmodel::{Domain, Invalid, Record, Seconds};
use serde::{Deserialize, Serialize};

/// Another open root task, as the actor holds it at a decision.
#[derive(Serialize, Deserialize)]
#[serde(bound = "", deny_unknown_fields)]
pub struct OtherRoot<D: Domain> {
    /// Its record so far.
    pub record: Record<D>,
    /// Time since it started, now.
    pub time: Seconds,
    /// What its stack is doing now.
    pub doing: Doing<D>,
}

/// What another root's stack is doing at the decision.
#[derive(Serialize, Deserialize)]
#[serde(bound = "", rename_all = "snake_case")]
pub enum Doing<D: Domain> {
    /// It goes on at once (it is re-run to its next command).
    Runnable,
    /// Its command runs on the robot, sent `elapsed` ago.
    Running {
        /// The command.
        command: D::Command,
        /// How long ago it was sent.
        elapsed: Seconds,
    },
    /// Its command waits on the belief (a wait condition), since `elapsed` ago.
    Waiting {
        /// The command.
        command: D::Command,
        /// How long it has waited.
        elapsed: Seconds,
    },
    /// It has not arrived yet: it starts in `left` (its record is empty
    /// and its time 0).
    Arriving {
        /// Time until it arrives.
        left: Seconds,
    },
    /// It pauses before its next try; then it sends `command` (if any) or
    /// goes on.
    Resting {
        /// The command it sends again.
        command: Option<D::Command>,
        /// Time left of the pause.
        left: Seconds,
    },
}

impl<D: Domain> OtherRoot<D> {
    /// Check it against `domain`: the record, a finite time, the command.
    pub(crate) fn check(&self, domain: &D) -> Result<(), Invalid> {
        opmodel::check_record(domain, &self.record).map_err(|e| e.within("record"))?;
        let finite = |field: &str, s: Seconds| {
            opmodel::check::within_range(field, s.0, 0.0, opmodel::check::MAX_SECONDS).map(|_| ())
        };
        finite("time", self.time)?;
        match &self.doing {
            Doing::Runnable => Ok(()),
            Doing::Running { command, elapsed } | Doing::Waiting { command, elapsed } => {
                domain.check_command(command).map_err(|e| e.within("doing.command"))?;
                finite("doing.elapsed", *elapsed)
            }
            Doing::Arriving { left } => finite("doing.left", *left),
            Doing::Resting { command, left } => {
                if let Some(c) = command {
                    domain.check_command(c).map_err(|e| e.within("doing.command"))?;
                }
                finite("doing.left", *left)
            }
        }
    }
}

impl<D: Domain> Clone for OtherRoot<D> {
    fn clone(&self) -> Self {
        OtherRoot { record: self.record.clone(), time: self.time, doing: self.doing.clone() }
    }
}

impl<D: Domain> Clone for Doing<D> {
    fn clone(&self) -> Self {
        match self {
            Doing::Runnable => Doing::Runnable,
            Doing::Running { command, elapsed } => {
                Doing::Running { command: command.clone(), elapsed: *elapsed }
            }
            Doing::Waiting { command, elapsed } => {
                Doing::Waiting { command: command.clone(), elapsed: *elapsed }
            }
            Doing::Resting { command, left } => {
                Doing::Resting { command: command.clone(), left: *left }
            }
            Doing::Arriving { left } => Doing::Arriving { left: *left },
        }
    }
}

impl<D: Domain> std::fmt::Debug for OtherRoot<D> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let doing = match &self.doing {
            Doing::Runnable => "runnable".to_string(),
            Doing::Running { command, elapsed } => format!("running {command:?} for {elapsed:?}"),
            Doing::Waiting { command, elapsed } => format!("waiting {command:?} for {elapsed:?}"),
            Doing::Resting { command, left } => format!("resting before {command:?}, {left:?}"),
            Doing::Arriving { left } => format!("arriving in {left:?}"),
        };
        f.debug_struct("OtherRoot")
            .field("record", &self.record)
            .field("time", &self.time)
            .field("doing", &doing)
            .finish()
    }
}
