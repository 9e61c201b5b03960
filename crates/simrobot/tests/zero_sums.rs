//! A report with nothing in it reads as zero, not minus zero (Rust's f64
//! `Sum` starts at -0.0: `planning_s: -0.0` and `utility -0.000` were printed).

use mobipick::Mobipick;
use rae::RunReport;

#[test]
fn an_empty_report_sums_to_plus_zero() {
    let r = RunReport::<Mobipick>::default();
    let (u, p) = (r.utility(), r.planning_s());
    assert_eq!(format!("{u:.3} {p:?}"), "0.000 0.0", "utility {u:.3}, planning_s {p:?}");
}
