//! One panel's scene: the camera frustum at (pan, lift), the object's
//! bounding box and which of its vertices are inside, and the choice of two
//! contrasting views.

use super::geom::section;
use crate::error::FigureError;
use geometry::{Frustum, Obb, Vec3};
use mobipick::{ArmPose, Place, Pose, Scenario, Viewer};

/// One panel: the camera at (pan, lift) from the base pose in front of the
/// object's table, and the object's true bounding box.
#[derive(Clone, Debug, PartialEq)]
pub struct FrustumScene {
    /// The object's name.
    pub object: String,
    /// Its table's name.
    pub table: String,
    /// Shoulder pan, degrees.
    pub pan: i16,
    /// Shoulder lift, degrees.
    pub lift: i16,
    /// The base pose (in front of the table).
    pub base: Pose,
    /// The camera frustum.
    pub frustum: Frustum,
    /// The object's bounding box.
    pub obb: Obb,
    /// Whether each of `obb.vertices()` is inside the frustum.
    pub inside: [bool; 8],
    /// Planar distance from the base to the object, metres.
    pub distance: f64,
    /// The scenario's d_MAX, metres.
    pub d_max: f64,
    /// Height of the table top, metres.
    pub table_height: f64,
    /// The table top's corners (at `table_height`).
    pub table_corners: [Vec3; 4],
    /// Where the arm is mounted on the base, in the world.
    pub arm_mount: Vec3,
}

fn scenario_err(s: impl Into<String>) -> FigureError {
    FigureError::Scenario(s.into())
}

impl FrustumScene {
    /// The scene of `object` (by name) seen at (pan, lift) from the base pose
    /// in front of its table.
    pub fn new(
        sc: &Scenario,
        object: &str,
        pan: i16,
        lift: i16,
    ) -> Result<FrustumScene, FigureError> {
        let i = sc
            .layout
            .objects
            .iter()
            .position(|o| o.name == object)
            .ok_or_else(|| scenario_err(format!("no object named `{object}`")))?;
        let spec = &sc.layout.objects[i];
        let truth =
            sc.objects.get(i).ok_or_else(|| scenario_err(format!("no truth for `{object}`")))?;
        let table = sc
            .layout
            .tables
            .get(truth.table.0 as usize)
            .ok_or_else(|| scenario_err(format!("`{object}` stands on an unknown table")))?;
        let base = sc.layout.place(Place::Base(truth.table), &sc.perception);
        let viewer = Viewer::new(&sc.perception);
        let frustum = viewer
            .frustum(base, ArmPose::Observe, pan, lift)
            .ok_or_else(|| scenario_err(format!("no camera frustum at pan {pan}, lift {lift}")))?;
        let obb = Viewer::obb(truth.pose, spec.size, table.height);
        obb.validate()?;
        let vertices = obb.vertices();
        let inside = vertices.map(|v| frustum.contains(v));
        let h = table.height;
        let table_corners = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)].map(|(sx, sy)| {
            let p = table.local(sx * table.depth / 2.0, sy * table.width / 2.0, 0.0);
            Vec3::new(p.x, p.y, h)
        });
        let mount = geometry::Mount::MOBIPICK.to_iso3().translation();
        let arm_mount = base.to_geometry().to_iso3(0.0).apply(mount);
        Ok(FrustumScene {
            object: object.to_string(),
            table: table.name.clone(),
            pan,
            lift,
            base,
            frustum,
            obb,
            inside,
            distance: truth.pose.distance(&base),
            d_max: sc.perception.d_max,
            table_height: h,
            table_corners,
            arm_mount,
        })
    }

    /// Whether the object is fully inside the frustum (all eight vertices).
    pub fn visible(&self) -> bool {
        self.inside.iter().all(|&b| b)
    }

    /// How many of the eight vertices are inside.
    pub fn vertices_inside(&self) -> usize {
        self.inside.iter().filter(|&&b| b).count()
    }

    /// The frustum's cross-section with the horizontal plane at height `z`:
    /// a convex polygon (counter-clockwise, seen from above), empty when the
    /// plane misses the frustum.
    pub fn section(&self, z: f64) -> Vec<(f64, f64)> {
        section(&self.frustum.corners(), z)
    }
}

/// The two views of the paper's figure for `object`: one of the planner's
/// (pan, lift) choices that sees it fully (the default view when it does),
/// and one that does not (the one with the most vertices inside, so the box
/// straddles the frustum's boundary).
pub fn contrasting_views(sc: &Scenario, object: &str) -> Result<[(i16, i16); 2], FigureError> {
    let p = &sc.perception;
    let mut views = vec![p.default_view];
    for &pan in &p.pan_set {
        for &lift in &p.lift_set {
            if !views.contains(&(pan, lift)) {
                views.push((pan, lift));
            }
        }
    }
    let mut seen = None;
    let mut missed: Option<((i16, i16), usize)> = None;
    for &(pan, lift) in &views {
        let s = FrustumScene::new(sc, object, pan, lift)?;
        if s.visible() {
            seen.get_or_insert((pan, lift));
        } else if missed.is_none_or(|(_, n)| s.vertices_inside() > n) {
            missed = Some(((pan, lift), s.vertices_inside()));
        }
    }
    match (seen, missed) {
        (Some(a), Some((b, _))) => Ok([a, b]),
        (None, _) => Err(scenario_err(format!("no view sees `{object}` fully"))),
        (_, None) => Err(scenario_err(format!("every view sees `{object}` fully"))),
    }
}
