//! The crate's typed error.

use crate::ur5::Joint;
use thiserror::Error;

/// Everything that can be wrong with the inputs of this crate.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum GeometryError {
    /// A field of view is not finite or not strictly between 0 and 180 degrees.
    #[error("camera {axis} field of view {degrees} deg is not in (0, 180)")]
    FieldOfView {
        /// `"horizontal"` or `"vertical"`.
        axis: &'static str,
        /// The rejected value.
        degrees: f64,
    },
    /// The clip range is not `0 < near < far` with both finite.
    #[error("camera clip range near {near} m / far {far} m is not 0 < near < far < inf")]
    ClipRange {
        /// The rejected near distance.
        near: f64,
        /// The rejected far distance.
        far: f64,
    },
    /// A joint value is outside the arm's limits.
    #[error(
        "{joint} = {value_deg:.2} deg is outside its limits [{lower_deg:.2}, {upper_deg:.2}] deg"
    )]
    JointOutOfRange {
        /// The offending joint.
        joint: Joint,
        /// Its requested value (degrees).
        value_deg: f64,
        /// Lower limit (degrees).
        lower_deg: f64,
        /// Upper limit (degrees).
        upper_deg: f64,
    },
    /// A joint value is NaN or infinite.
    #[error("{joint} value is not finite")]
    JointNotFinite {
        /// The offending joint.
        joint: Joint,
    },
    /// A joint limit pair is not finite or has lower > upper.
    #[error("limits of {joint} are invalid")]
    InvalidLimits {
        /// The offending joint.
        joint: Joint,
    },
    /// A size has a negative edge length.
    #[error("{what} has a negative edge length")]
    NegativeSize {
        /// Which input.
        what: &'static str,
    },
    /// Some other numeric input (a pose, an offset, a size) is not finite.
    #[error("{what} is not finite")]
    NotFinite {
        /// Which input.
        what: &'static str,
    },
}
