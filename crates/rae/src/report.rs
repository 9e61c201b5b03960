//! What a run recorded: root tasks with their records, commands, decisions
//! and problems met on the way.

use opmodel::{Domain, Fail, Record, Seconds};
use serde::{Deserialize, Serialize};

use crate::platform::CommandId;

/// How the actor chose at a decision.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ChoiceBy {
    /// UPOM recommended it.
    Planner,
    /// UPOM found no utility; the first untried instance was taken.
    Fallback,
    /// UPOM found every candidate worth the same (up to rounding, all
    /// tried); the first was taken.
    Tie,
    /// The no-planning baseline: first applicable instance.
    First,
    /// The random baseline.
    Random,
    /// A learned policy scored it highest (`Mode::Learned`).
    Policy,
}

/// One candidate at a decision, as logged.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CandidateLog {
    /// `method(params)`.
    pub instance: String,
    /// Its Q (0 when not planned).
    pub q: f64,
    /// Its visits (0 when not planned).
    pub visits: u32,
}

/// One decision the actor made between several instances.
#[derive(Serialize, Deserialize)]
#[serde(bound = "")]
pub struct DecisionLog<D: Domain> {
    /// Which root task (index into [`RunReport::roots`]).
    pub root: usize,
    /// The task refined.
    pub task: D::Task,
    /// When (platform time).
    pub at: Seconds,
    /// The candidates, in enumeration order.
    pub candidates: Vec<CandidateLog>,
    /// The index of the chosen one.
    pub chosen: usize,
    /// How it was chosen.
    pub by: ChoiceBy,
    /// Rollouts the planner ran (0 when not planned).
    pub rollouts: u32,
    /// Wall time the planner took.
    pub planning_s: f64,
    /// The planner's rollouts, when the planner settings record them and
    /// no rollout sink took them (see [`crate::Actor::with_rollout_sink`]).
    pub rollout_records: Vec<upom::RolloutRecord>,
    /// How many rollouts were recorded (kept here or handed to the sink).
    #[serde(default)]
    pub recorded: u32,
    /// The planner's input, when the actor keeps them.
    #[serde(default)]
    pub input: Option<upom::Decision<D>>,
}

/// One command the actor dispatched.
#[derive(Serialize, Deserialize)]
#[serde(bound = "")]
pub struct CommandLog<D: Domain> {
    /// Its id.
    pub id: CommandId,
    /// Which root task.
    pub root: usize,
    /// The command.
    pub command: D::Command,
    /// When it was dispatched.
    pub dispatched: Seconds,
    /// When it ended (or timed out).
    pub ended: Option<Seconds>,
    /// Whether it succeeded.
    pub ok: Option<bool>,
    /// Whether the actor stopped waiting for it.
    pub timed_out: bool,
    /// Why it failed at once without running, if it did: the robot refused
    /// it, or the domain gave it no valid timeout.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub refused: Option<String>,
}

/// One root task (or event) and how it went.
#[derive(Serialize, Deserialize)]
#[serde(bound = "")]
pub struct RootReport<D: Domain> {
    /// Its record: replayable, and the source of its refinement tree.
    pub record: Record<D>,
    /// When it started (platform time).
    pub started: Seconds,
    /// When it ended.
    pub ended: Option<Seconds>,
    /// How it ended (`None` while running).
    pub outcome: Option<Result<(), Fail>>,
    /// Whether it came from the platform as an event.
    pub event: bool,
    /// Its utility under the actor's utility function.
    pub utility: f64,
    /// Its rewards, undecayed.
    pub reward: f64,
}

/// Something that went wrong without stopping the run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum Problem {
    /// Domain code panicked; the method failed.
    Panic {
        /// Which root task.
        root: usize,
        /// The method.
        method: String,
        /// The panic message.
        message: String,
    },
    /// A body diverged from its own record (a domain bug); the root failed.
    Divergence {
        /// Which root task.
        root: usize,
        /// What happened.
        message: String,
    },
    /// A root task's bodies used up their step budget; it failed.
    StepBudget {
        /// Which root task.
        root: usize,
    },
    /// The planner could not answer; the first candidate was taken.
    Planner {
        /// Which root task.
        root: usize,
        /// Why.
        message: String,
    },
    /// The platform reported an observation the domain refuses (an id out
    /// of range, a NaN pose, ...); it was skipped, the belief unchanged.
    InvalidObservation {
        /// The observation.
        observation: String,
        /// The field and what is wrong with it.
        why: String,
    },
    /// Adopting an observation panicked; it was skipped.
    ObservePanic {
        /// The observation.
        observation: String,
    },
    /// The robot reported a command id nobody waits for.
    UnknownStatus {
        /// The id.
        id: u64,
    },
    /// The robot refused a command; it failed at once.
    Refused {
        /// Which root task.
        root: usize,
        /// The command.
        command: String,
        /// The robot's reason.
        why: String,
    },
    /// The domain's timeout for a command was not a number; the command
    /// failed at once without being dispatched.
    InvalidTimeout {
        /// Which root task.
        root: usize,
        /// The command.
        command: String,
        /// What was wrong.
        why: String,
    },
    /// A command without a deadline waits and nothing can ever answer it
    /// (the platform said so); its root task failed.
    Stalled {
        /// Which root task.
        root: usize,
        /// The command.
        command: String,
    },
    /// An operator cancelled a root task; it failed, its command in flight
    /// was cancelled on the robot.
    Cancelled {
        /// Which root task.
        root: usize,
        /// Who or why.
        why: String,
    },
    /// The domain's `task_class` puts tasks that different methods refine
    /// in one class (checked in debug builds): planner and actor may
    /// enumerate the wrong methods for them.
    TaskClass {
        /// The root task that met `task`.
        root: usize,
        /// The task whose class broke.
        task: String,
        /// The class.
        class: u16,
        /// A method that refines one of the two tasks and not the other.
        method: String,
        /// The task it refines.
        refines: String,
        /// The task of the same class it does not refine.
        not: String,
    },
    /// The robot said a command failed, and why (an aborted goal, an error
    /// code, its own reason); the command failed as any other.
    Failed {
        /// Which root task.
        root: usize,
        /// The command.
        command: String,
        /// The robot's reason, as the platform put it.
        why: String,
    },
    /// A command passed its deadline: the actor stopped waiting (and asked
    /// the robot to cancel it); it failed.
    TimedOut {
        /// Which root task.
        root: usize,
        /// The command.
        command: String,
        /// How long the actor waited.
        after: Seconds,
        /// Whether it was a wait on the belief (never sent to the robot).
        on_belief: bool,
    },
    /// A root task used up its retry budget (see
    /// [`crate::RetryPolicy`]): the next try was not sent, the root failed.
    GaveUp {
        /// Which root task.
        root: usize,
        /// The command it would have sent.
        command: String,
        /// The command's kind (its variant's name).
        command_kind: String,
        /// Which budget ran out.
        budget: crate::Budget,
        /// The failures that used it up.
        failures: u32,
    },
    /// The belief changed between a decision and its body's next step (a
    /// status adopted while the planner thought beside the loop or the actor
    /// was paused): the decision was dropped and made again on the new
    /// belief (it stays in the decision log).
    StaleDecision {
        /// Which root task.
        root: usize,
        /// The task decided on.
        task: String,
    },
    /// The link to the robot was lost; every root task still open failed.
    Disconnected {
        /// The platform's message.
        message: String,
    },
}

/// Everything a run recorded.
#[derive(Serialize, Deserialize)]
#[serde(bound = "")]
pub struct RunReport<D: Domain> {
    /// Root tasks and events, in arrival order.
    pub roots: Vec<RootReport<D>>,
    /// Dispatched commands, in dispatch order.
    pub commands: Vec<CommandLog<D>>,
    /// Decisions between several instances, in order.
    pub decisions: Vec<DecisionLog<D>>,
    /// Problems met.
    pub problems: Vec<Problem>,
    /// What a learner changed in the planner's model, in order (empty
    /// without one).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub updates: Vec<crate::learn::ModelUpdate>,
    /// The planner decisions encoded as examples, when the actor records
    /// them (in memory only: a dataset is their saved form).
    #[serde(skip)]
    pub examples: Vec<crate::examples::Example>,
}

impl<D: Domain> Default for RunReport<D> {
    fn default() -> Self {
        RunReport {
            roots: Vec::new(),
            commands: Vec::new(),
            decisions: Vec::new(),
            problems: Vec::new(),
            updates: Vec::new(),
            examples: Vec::new(),
        }
    }
}

impl<D: Domain> RunReport<D> {
    /// Total utility over all root tasks.
    pub fn utility(&self) -> f64 {
        // fold from +0.0: f64's `Sum` starts at -0.0, printed "-0.000".
        self.roots.iter().map(|r| r.utility).fold(0.0, |a, b| a + b)
    }

    /// Total planner wall time.
    pub fn planning_s(&self) -> f64 {
        self.decisions.iter().map(|d| d.planning_s).fold(0.0, |a, b| a + b)
    }

    /// When the last root task ended (acting time on the platform's clock).
    pub fn finished_at(&self) -> Seconds {
        self.roots.iter().filter_map(|r| r.ended).fold(Seconds::ZERO, Seconds::max)
    }

    /// Every planner call that ran rollouts, with the rollouts it recorded
    /// (none unless the run recorded rollouts and kept them in the report,
    /// not in a rollout sink): what the rollout heatmap draws.
    pub fn rollout_calls(&self) -> Vec<Vec<upom::RolloutRecord>> {
        self.decisions
            .iter()
            .filter(|d| d.rollouts > 0 || !d.rollout_records.is_empty())
            .map(|d| d.rollout_records.clone())
            .collect()
    }
}
