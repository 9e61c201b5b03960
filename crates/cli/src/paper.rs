//! The paper's Table II (real robot, 100 rollouts), to print beside ours.

/// One published row.
pub struct PaperRow {
    /// Trial id.
    pub trial: &'static str,
    /// Collected utility.
    pub utility: f64,
    /// Collected objects.
    pub collected: u32,
    /// Planning time, s (`None`: N/A in the paper).
    pub planning_s: Option<f64>,
    /// Acting time, s.
    pub acting_s: f64,
}

/// Table II of the paper.
pub const TABLE_II: [PaperRow; 6] = [
    PaperRow {
        trial: "1.1",
        utility: 47.45,
        collected: 4,
        planning_s: Some(42.18),
        acting_s: 500.0,
    },
    PaperRow {
        trial: "1.2",
        utility: 32.09,
        collected: 4,
        planning_s: Some(40.74),
        acting_s: 549.0,
    },
    PaperRow {
        trial: "2.1",
        utility: 27.69,
        collected: 2,
        planning_s: Some(21.55),
        acting_s: 359.0,
    },
    PaperRow { trial: "3.1", utility: 27.49, collected: 3, planning_s: None, acting_s: 396.0 },
    PaperRow {
        trial: "3.2",
        utility: 35.83,
        collected: 3,
        planning_s: Some(28.77),
        acting_s: 453.0,
    },
    PaperRow {
        trial: "3.3",
        utility: 32.73,
        collected: 3,
        planning_s: Some(28.59),
        acting_s: 425.0,
    },
];

/// The published row of a trial.
pub fn row(trial: &str) -> Option<&'static PaperRow> {
    TABLE_II.iter().find(|r| r.trial == trial)
}
