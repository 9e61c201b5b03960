//! What a domain declares: its estimates, the evidence an ended command
//! gives about them, and the trait through which it says both.

use serde::de::DeserializeOwned;
use std::fmt;

/// What an estimate measures, which decides how it is fitted.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EstimateKind {
    /// A probability in [0, 1]: a Beta posterior.
    Probability,
    /// A duration in seconds: log-normal.
    Duration,
    /// A speed in m/s: log-normal, from drives (distance and time).
    Speed,
}

impl EstimateKind {
    /// The unit, for tables.
    pub fn unit(self) -> &'static str {
        match self {
            EstimateKind::Probability => "",
            EstimateKind::Duration => "s",
            EstimateKind::Speed => "m/s",
        }
    }
}

/// The fields of a log line that inform an estimate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LogField {
    /// The command payload (`command_dispatched.command`).
    Command,
    /// Whether it succeeded (`command_ended.ok`).
    Ok,
    /// Its duration (`command_ended.t` - `command_ended.dispatched`).
    Duration,
    /// The actor's state before it (the root's last `state`).
    StateBefore,
    /// The actor's state after it (its `observation.state`).
    StateAfter,
}

impl LogField {
    /// The field as the log schema names it.
    pub fn name(self) -> &'static str {
        match self {
            LogField::Command => "command",
            LogField::Ok => "ok",
            LogField::Duration => "duration",
            LogField::StateBefore => "state before",
            LogField::StateAfter => "state after",
        }
    }
}

/// Where an estimate lives in a TOML settings file. Table and array paths
/// are dotted (`map.doors` is the array `doors` of the table `map`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Key {
    /// `[table] field`.
    Field {
        /// The table (`estimates`).
        table: String,
        /// The field (`speed`).
        field: String,
    },
    /// `field` of the item of the array of tables `[[array]]` whose field
    /// `by` is the string `item`.
    Item {
        /// The array (`objects`).
        array: String,
        /// The field naming an item (`name`).
        by: String,
        /// The item's name.
        item: String,
        /// The field (`success`).
        field: String,
    },
    /// Element `index` of the array `field` of `[table]` (`unlatch_s[1]`).
    Element {
        /// The table.
        table: String,
        /// The array.
        field: String,
        /// Which element (0-based).
        index: usize,
    },
}

impl fmt::Display for Key {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Key::Field { table, field } => write!(f, "[{table}] {field}"),
            Key::Item { array, by, item, field } => {
                write!(f, "[[{array}]] {by} = {item:?}: {field}")
            }
            Key::Element { table, field, index } => write!(f, "[{table}] {field}[{index}]"),
        }
    }
}

/// The index of an estimate in the list its domain declared.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct EstimateId(pub usize);

/// One estimate a domain's models use.
#[derive(Clone, Debug, PartialEq)]
pub struct Estimate {
    /// Its name as the settings file spells it (`grasp_time`, `mustard.success`).
    pub name: String,
    /// What it measures.
    pub kind: EstimateKind,
    /// Its value in the settings: the prior's centre.
    pub prior: f64,
    /// One line on what it is and which commands inform it.
    pub doc: String,
    /// The log fields its evidence comes from.
    pub informed_by: Vec<LogField>,
    /// Where it is written in the settings file.
    pub key: Key,
    /// Where the fitted spread (σ of the log) of a duration or speed is
    /// written, if the domain's models sample from it.
    pub spread_key: Option<Key>,
    /// The range the settings accept: a fitted value is clamped into it.
    pub range: (f64, f64),
}

/// How a command ended, as its `command_ended` line says.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// It succeeded.
    Ok,
    /// It failed.
    Failed,
    /// The actor stopped waiting for it.
    TimedOut,
    /// The robot refused it.
    Refused,
}

/// One ended command of a log, with the states around it.
#[derive(Debug)]
pub struct Ended<'a, C, S> {
    /// The command.
    pub command: &'a C,
    /// How it ended.
    pub outcome: Outcome,
    /// `t - dispatched`, s.
    pub seconds: f64,
    /// The actor's state when it went out (the root's last state).
    pub before: &'a S,
    /// The actor's state the root resumed with.
    pub after: &'a S,
}

/// What one ended command says about one estimate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Observation {
    /// A trial whose success the model gives `factor` times the estimate
    /// (1 when the estimate is the whole chance).
    Outcome {
        /// Whether it succeeded.
        ok: bool,
        /// The model's known factor on the estimate, in (0, 1].
        factor: f64,
    },
    /// A duration, s.
    Duration {
        /// Seconds.
        seconds: f64,
    },
    /// A drive of `metres` that took `seconds`, the overhead estimate (if
    /// the model adds one per drive) included.
    Travel {
        /// Distance, m.
        metres: f64,
        /// Seconds.
        seconds: f64,
        /// The duration estimate added to every drive.
        overhead: Option<EstimateId>,
    },
}

/// An observation of one estimate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Evidence {
    /// Which estimate.
    pub estimate: EstimateId,
    /// What was seen.
    pub observation: Observation,
}

/// A fitted value to apply.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fitted {
    /// Which estimate.
    pub estimate: EstimateId,
    /// Its new value.
    pub value: f64,
    /// Its fitted spread (σ of the log), for an estimate with a `spread_key`.
    pub spread: Option<f64>,
}

/// A domain's side of calibration: its estimates, the evidence of its
/// commands, its settings with fitted values.
pub trait Calibrate {
    /// Commands as the log's `command` payloads hold them.
    type Command: DeserializeOwned;
    /// States as the log's `state` payloads hold them.
    type State: DeserializeOwned;
    /// What [`Calibrate::with_fitted`] gives back.
    type Settings;

    /// The estimates the current settings give, in a fixed order
    /// ([`EstimateId`] is the position).
    fn estimates(&self) -> Vec<Estimate>;

    /// What one ended command says about the estimates (nothing, when the
    /// model's outcome or time there does not depend on them).
    fn evidence(&self, ended: &Ended<'_, Self::Command, Self::State>, out: &mut Vec<Evidence>);

    /// The settings with `fitted` applied (every other value as it was).
    fn with_fitted(&self, fitted: &[Fitted]) -> Result<Self::Settings, String>;
}
