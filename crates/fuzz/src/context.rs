//! What the mutations need to know of the domain a base input belongs to:
//! how many tables, objects and methods there are (to put an id just out
//! of range), and camera values outside the perception sets.

use crate::site::IdKind;
use mobipick::Scenario;
use opmodel::Domain;

/// The domain's sizes and sets, for choosing values outside them.
#[derive(Clone, Debug, PartialEq)]
pub struct Context {
    /// Tables in the layout.
    pub tables: usize,
    /// Objects in the layout.
    pub objects: usize,
    /// The domain's robot id.
    pub robot: u8,
    /// Refinement methods of the domain.
    pub methods: usize,
    /// A pan within the joint limits that is not in the pan set (nor a
    /// pan of the default or scan view).
    pub outside_pan: i16,
    /// A lift within the joint limits that is not in the lift set (nor a
    /// lift of the default or scan view).
    pub outside_lift: i16,
}

impl Context {
    /// The context of a scenario.
    pub fn of(sc: &Scenario) -> Context {
        let p = &sc.perception;
        let outside = |set: &[i16], a: i16, b: i16, from: i16| {
            (from..).find(|v| !set.contains(v) && *v != a && *v != b).unwrap_or(from)
        };
        let domain = sc.domain();
        Context {
            tables: sc.layout.tables.len(),
            objects: sc.layout.objects.len(),
            robot: domain.robot.0,
            methods: domain.methods().len(),
            outside_pan: outside(&p.pan_set, p.default_view.0, p.scan_view.0, 7),
            outside_lift: outside(&p.lift_set, p.default_view.1, p.scan_view.1, -80),
        }
    }

    /// A context for unit tests that need none in particular.
    #[cfg(test)]
    pub fn for_tests() -> Context {
        Context { tables: 4, objects: 5, robot: 1, methods: 12, outside_pan: 7, outside_lift: -80 }
    }

    /// An id just (or far) out of range for `kind`; `pick` chooses which.
    pub fn out_of_range(&self, kind: IdKind, pick: u64) -> u64 {
        let choose = |options: &[u64]| options[(pick % options.len() as u64) as usize];
        match kind {
            IdKind::Table => choose(&[self.tables as u64, mobipick::MAX_TABLES as u64, 255]),
            IdKind::Object => choose(&[self.objects as u64, mobipick::MAX_OBJECTS as u64, 255]),
            IdKind::Robot => choose(&[u64::from(self.robot) + 1, 255]),
            IdKind::Method => choose(&[self.methods as u64, 255, 65_535]),
            IdKind::Root => choose(&[1_000, 65_536]),
            IdKind::Decision => choose(&[10_000, 1 << 32]),
            IdKind::Command => choose(&[1_000_000, 1 << 40]),
            IdKind::Candidate => choose(&[1_000, 65_535]),
            IdKind::Rollout => choose(&[100_000_000, 1 << 33]),
        }
    }
}
