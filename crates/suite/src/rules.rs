//! How a run chooses, and the reference's rules where ours differ.

use serde::{Deserialize, Serialize};
pub use upom::Ties;

/// One run of a problem: how it chooses, its seed, and the rules it follows.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSpec {
    /// Plan with UPOM (its settings), the first instance, or a random one.
    pub mode: rae::Mode,
    /// Seed of the actor's choices, its planner calls and the simulated
    /// world's outcomes (each draws from its own generator derived from it).
    pub seed: u64,
    /// Ours or the reference's rules.
    pub rules: Rules,
}

impl RunSpec {
    /// A spec with our default rules.
    pub fn new(mode: rae::Mode, seed: u64) -> Self {
        RunSpec { mode, seed, rules: Rules::ours() }
    }
}

/// Where ours and the reference's code differ, each rule a setting: with
/// [`Rules::reference`] a run follows the reference's, with [`Rules::ours`]
/// this project's defaults. A domain applies the rules it has (a rule
/// about the world, such as reseeding it, is documented by its domain).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Rules {
    /// Cost booked for a failed command, in acting and in rollouts (the
    /// reference books 20); `None` books what the command took.
    pub failure_cost: Option<f64>,
    /// What tells a command's sampled outcomes apart in the planner's tree
    /// (the reference keys them by the state they leave).
    pub outcome_keys: upom::OutcomeKeys,
    /// Where the depth limit cuts (the reference: only on entering a task).
    pub depth_cut: upom::DepthCut,
    /// Which of equally scored children a rollout's UCB1 pick descends to
    /// (the reference: the last, by its `v >= vmax`).
    pub ties: Ties,
    /// The actor's budget for a command kind that keeps failing (the
    /// reference has none: it retries as its methods say, forever).
    pub retry_budget: bool,
    /// The domain's own departures of its world from ours that the
    /// reference makes (for example reseeding the world after every move);
    /// each domain documents which.
    pub reference_world: bool,
    /// Let rollouts see the other open root tasks (the planner's
    /// [`upom::Settings::shared_roots`]); not a rule of the reference's,
    /// off in both rule sets.
    #[serde(default)]
    pub shared_roots: upom::SharedRoots,
}

impl Rules {
    /// This project's defaults.
    pub fn ours() -> Self {
        Rules {
            failure_cost: None,
            outcome_keys: upom::OutcomeKeys::Label,
            depth_cut: upom::DepthCut::AnyStep,
            ties: Ties::First,
            retry_budget: true,
            reference_world: false,
            shared_roots: upom::SharedRoots::Off,
        }
    }

    /// Our planner's and actor's rules on the reference's world and with
    /// its cost booking (a failed command costs 20): the reference's
    /// problem as it poses it, solved with our rules, so that success and
    /// efficiency compare like for like with [`Rules::reference`].
    pub fn ours_in_reference_world() -> Self {
        Rules { failure_cost: Some(20.0), reference_world: true, ..Rules::ours() }
    }

    /// The reference's rules, as its code behaves.
    pub fn reference() -> Self {
        Rules {
            failure_cost: Some(20.0),
            outcome_keys: upom::OutcomeKeys::State,
            depth_cut: upom::DepthCut::TaskEntry,
            ties: Ties::Last,
            retry_budget: false,
            reference_world: true,
            shared_roots: upom::SharedRoots::Off,
        }
    }
}

impl Rules {
    /// Apply the rules the engine has to an actor's settings: the failure
    /// cost, and in a planning mode the outcome keys, the depth cut and the
    /// tie rule (and whether rollouts see the other roots); without a retry budget, a retry policy that never gives up.
    /// A domain applies [`Rules::reference_world`] to its own world.
    pub fn apply(&self, settings: &mut rae::ActorSettings) {
        settings.failure_cost = self.failure_cost.map(opmodel::Seconds);
        if let rae::Mode::Plan(p) = &mut settings.mode {
            p.outcome_keys = self.outcome_keys;
            p.depth_cut = self.depth_cut;
            p.ties = self.ties;
            p.shared_roots = self.shared_roots;
        }
        if !self.retry_budget {
            settings.retry = rae::RetryPolicy::unlimited();
        }
    }
}

impl RunSpec {
    /// The actor's settings for this spec: its mode and seed, commands
    /// booked by `acting_cost` (the reference's domains book their duration
    /// tables: [`opmodel::ActingCost::Model`]), and the rules applied
    /// ([`Rules::apply`]).
    pub fn actor_settings(&self, acting_cost: opmodel::ActingCost) -> rae::ActorSettings {
        let mut settings = rae::ActorSettings {
            seed: self.seed,
            acting_cost,
            ..rae::ActorSettings::new(self.mode.clone())
        };
        self.rules.apply(&mut settings);
        settings
    }
}

impl Default for Rules {
    fn default() -> Self {
        Rules::ours()
    }
}
