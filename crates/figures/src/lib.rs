//! # figures: the paper's figures from planning logs
//!
//! This room is for drawing what a run recorded, as SVG and PNG files
//! (and Graphviz DOT text), without any system font or Graphviz install:
//!
//! - [`heatmap`]: the rollout heatmap of section V (one row per trial, one
//!   column per planner call, stacked bars of rollout clusters coloured by
//!   outcome, red dots for the number of clusters), from domain-free
//!   [`HeatmapRow`]s of `upom::RolloutRecord`s;
//! - [`tree`]: the refinement tree of a root task (`opmodel::refinement_tree`)
//!   for any domain, as DOT and as a tidy top-down drawing of our own layout;
//! - [`frustum`]: the frustum visibility check of section III on a Mobipick
//!   scenario (the only module that knows that domain);
//! - [`check`]: minimal validators for the SVG and PNG files written.
//!
//! It must not know how the actor, the planner or the simulator work inside,
//! nor run anything: it reads their records (reports, rollout records,
//! refinement trees, scenarios) and draws them. Command-line wiring lives in
//! the CLI crate.
//!
//! PNG text uses the bundled DejaVu Sans (`assets/DejaVuSans.ttf`, Bitstream
//! Vera licence in `assets/DejaVuSans-LICENSE.txt`); SVG text names the
//! viewer's `sans-serif`.
//!
//! ```
//! use figures::{clusters, check, Heatmap, HeatmapOptions, HeatmapRow};
//! use upom::{RolloutEnd, RolloutRecord};
//!
//! let r = |signature, utility| RolloutRecord {
//!     worker: 0, choice: 0, signature, utility, end: RolloutEnd::Success,
//! };
//! let call = vec![r(1, 0.0), r(1, 0.0), r(2, 12.5)];
//! assert_eq!(clusters(&call).len(), 2);
//! let rows = [HeatmapRow::new("trial", vec![call])];
//! let map = Heatmap::new(&rows, HeatmapOptions { legend: false, ..Default::default() })?;
//! let svg = check::check_svg(&map.svg()?)?;
//! assert_eq!(svg.count("rect"), 1 + map.segments()); // background + bar segments
//! assert_eq!(check::check_png(&map.png()?)?.width, map.dimensions().0);
//! # Ok::<(), figures::FigureError>(())
//! ```

pub mod check;
mod error;
pub mod eval;
pub mod frustum;
pub mod heatmap;
mod render;
pub mod tree;

pub use error::FigureError;
pub use frustum::{contrasting_views, FrustumFigure, FrustumScene};
pub use heatmap::{clusters, Cluster, Heatmap, HeatmapOptions, HeatmapRow};
pub use render::{Format, MAX_PIXELS, MAX_SIDE, MAX_SVG_SIDE};
pub use tree::{tree_dot, RefinementGraph, TreeFigure, TreeLayout, TreeOptions};
