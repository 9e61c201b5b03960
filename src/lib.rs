//! # raeupom: acting and planning with hierarchical operational models
//!
//! The flat surface of the engine: write a [`Domain`] once (refinement
//! methods and commands), execute it for real with the RAE [`Actor`], and
//! let the UPOM planner ([`plan`]) choose method instances by simulating the
//! very same bodies.
//!
//! This facade re-exports; it holds no logic of its own.

pub use opmodel::*;
pub use rae::*;
pub use upom::*;
