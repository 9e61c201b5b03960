//! The frustum visibility check of the paper's section III, as its two-panel
//! figure: from a Mobipick scenario and a camera pose (pan, lift), the wrist
//! camera's frustum ([`Frustum::corners`]) and an object's bounding box
//! ([`Obb::vertices`]), drawn in a 3D view and a top view, with each vertex
//! marked inside (green) or outside (red). An object is visible only when
//! all eight vertices are inside.
//!
//! This is the one module that knows the Mobipick domain; it uses the
//! scenario's layout and the objects' true poses.
//!
//! [`Frustum::corners`]: geometry::Frustum::corners
//! [`Obb::vertices`]: geometry::Obb::vertices

mod figure;
mod geom;
mod scene;
mod top_view;
mod view3d;

pub use figure::{FrustumFigure, CIRCLES_PER_PANEL};
pub use scene::{contrasting_views, FrustumScene};

use plotters::style::RGBColor;

// Shared by the drawing submodules.

/// Length and width of Mobipick's base (a MiR100), metres.
const BASE_SIZE: (f64, f64) = (0.89, 0.58);
/// Height of the base's top, metres.
const BASE_HEIGHT: f64 = 0.35;

const IN: RGBColor = RGBColor(0, 150, 60);
const OUT: RGBColor = RGBColor(220, 20, 20);
const PARTLY: RGBColor = RGBColor(240, 150, 0);
const VIEW: RGBColor = RGBColor(40, 90, 200);
const TABLE: RGBColor = RGBColor(222, 196, 150);
const ROBOT: RGBColor = RGBColor(110, 110, 110);
