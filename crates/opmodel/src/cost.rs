//! What a command costs: one rule the actor and the planner's rollouts both
//! book by, so that the utility the planner maximises is the one the actor
//! reports.

use crate::domain::Domain;
use crate::time::Cost;
use serde::{Deserialize, Serialize};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Where a command's cost comes from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ActingCost {
    /// The time the command took: on the robot the platform's time from
    /// dispatch to answer, in a rollout the model's sampled time.
    #[default]
    Measured,
    /// The domain's own figure ([`Domain::cost`]), as its cost table books
    /// it; the measured time for a command it gives none for.
    Model,
}

/// How a command that ended is booked.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CostRule {
    /// Where a command's cost comes from.
    pub acting: ActingCost,
    /// The cost booked for a failed command instead, if set (the
    /// reference books 20 s).
    pub failure: Option<Cost>,
}

impl CostRule {
    /// The cost booked for `command`, which ended (`ok` or not) after
    /// `measured` seconds. A panic in the domain's figure counts as no
    /// figure (the actor reports domain panics where it calls them first).
    pub fn book<D: Domain>(
        &self,
        domain: &D,
        command: &D::Command,
        ok: bool,
        measured: Cost,
    ) -> Cost {
        if let (Some(c), false) = (self.failure, ok) {
            return c;
        }
        match self.acting {
            ActingCost::Measured => measured,
            ActingCost::Model => catch_unwind(AssertUnwindSafe(|| domain.cost(command, ok)))
                .ok()
                .flatten()
                .unwrap_or(measured),
        }
    }

    /// What is wrong with this rule, if anything (a failure cost that is
    /// negative or not a finite number).
    pub fn problem(&self) -> Option<String> {
        match self.failure {
            Some(c) if !(c.0.is_finite() && c.0 >= 0.0) => {
                Some(format!("the failure cost must be a finite number >= 0, got {}", c.0))
            }
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Method, Rng, Sampled, Seconds};

    /// Command 1 has a cost table entry of 7 s; a panicking one for 9.
    struct Table;
    impl Domain for Table {
        type State = ();
        type Task = ();
        type Command = u8;
        type Params = ();
        type Observation = ();
        fn methods(&self) -> &[Method<Table>] {
            &[]
        }
        fn model(&self, _: &u8, _: &mut (), _: &mut Rng) -> Sampled {
            Sampled::success(1.0)
        }
        fn observe(&self, _: &mut (), _: &()) {}
        fn cost(&self, c: &u8, _ok: bool) -> Option<Cost> {
            match c {
                1 => Some(Seconds(7.0)),
                9 => panic!("no figure for 9"),
                _ => None,
            }
        }
    }

    #[test]
    fn the_rule_books_measured_or_table_costs_and_a_failure_cost_for_failures() {
        let took = Seconds(3.0);
        let measured = CostRule::default();
        assert_eq!(measured.book(&Table, &1, true, took), took);
        let model = CostRule { acting: ActingCost::Model, failure: None };
        assert_eq!(model.book(&Table, &1, true, took), Seconds(7.0));
        assert_eq!(model.book(&Table, &2, true, took), took, "no figure: measured");
        assert_eq!(model.book(&Table, &9, false, took), took, "a panic: no figure");
        let failing = CostRule { failure: Some(Seconds(20.0)), ..model };
        assert_eq!(failing.book(&Table, &1, false, took), Seconds(20.0));
        assert_eq!(failing.book(&Table, &1, true, took), Seconds(7.0));
        assert_eq!(failing.problem(), None);
        let bad = CostRule { failure: Some(Seconds(f64::NAN)), ..measured };
        assert!(bad.problem().is_some_and(|p| p.contains("finite")));
    }
}
