//! The camera geometry the planner's frustum check and the simulator share:
//! UR5 forward kinematics on the base pose, the wrist camera's frustum, and
//! the all-eight-vertices visibility test.

use crate::config::Perception;
use crate::state::Pose;
use crate::types::ArmPose;
use geometry::{Camera, Frustum, Iso3, Obb, RobotGeometry, Vec3};

/// What the wrist camera sees from a base pose and an arm posture.
#[derive(Clone, Debug)]
pub struct Viewer {
    geo: RobotGeometry,
    /// Camera pose in the robot base frame, per (pan, lift) of the sets.
    views: Vec<((i16, i16), Iso3)>,
    /// The same views' frusta in the robot base frame (the planner's hot path).
    frusta: Vec<((i16, i16), Frustum)>,
    scan: Iso3,
}

impl Viewer {
    /// A viewer for these camera settings, with the views of `pan_set` x
    /// `lift_set` and the default and scan views precomputed.
    pub fn new(p: &Perception) -> Viewer {
        let mut geo = RobotGeometry::mobipick();
        geo.camera =
            Camera { hfov_deg: p.hfov_deg, vfov_deg: p.vfov_deg, near: p.near, far: p.far };
        let scan = geometry::camera_pose(
            geometry::Pose2::new(0.0, 0.0, 0.0),
            &geo.mount,
            &geo.camera_mount,
            &geometry::joints_from_deg(p.scan_joints_deg),
        );
        let mut v = Viewer { geo, views: Vec::new(), frusta: Vec::new(), scan };
        let mut all = vec![p.default_view];
        all.extend(p.pan_set.iter().flat_map(|&pan| p.lift_set.iter().map(move |&l| (pan, l))));
        for (pan, lift) in all {
            if v.lookup(pan, lift).is_none() {
                let rel = v.relative(pan, lift);
                v.views.push(((pan, lift), rel));
                if let Ok(f) = Frustum::new(rel, &v.geo.camera) {
                    v.frusta.push(((pan, lift), f));
                }
            }
        }
        v
    }

    fn relative(&self, pan: i16, lift: i16) -> Iso3 {
        let joints =
            self.geo.observation_joints(geometry::ArmPose::new(f64::from(pan), f64::from(lift)));
        geometry::camera_pose(
            geometry::Pose2::new(0.0, 0.0, 0.0),
            &self.geo.mount,
            &self.geo.camera_mount,
            &joints,
        )
    }

    fn lookup(&self, pan: i16, lift: i16) -> Option<Iso3> {
        self.views.iter().find(|(k, _)| *k == (pan, lift)).map(|(_, t)| *t)
    }

    /// The camera frustum in the world for a base pose and posture: the
    /// scan posture, or the observation family at (pan, lift).
    pub fn frustum(&self, base: Pose, posture: ArmPose, pan: i16, lift: i16) -> Option<Frustum> {
        let rel = match posture {
            ArmPose::Scan => self.scan,
            _ => self.lookup(pan, lift).unwrap_or_else(|| self.relative(pan, lift)),
        };
        let world = base.to_geometry().to_iso3(0.0).compose(&rel);
        Frustum::new(world, &self.geo.camera).ok()
    }

    /// An object's bounding box standing at `pose` on a surface of `height`.
    pub fn obb(pose: Pose, size: [f64; 3], height: f64) -> Obb {
        Obb::on_table(pose.to_geometry(), height, Vec3::new(size[0], size[1], size[2]))
    }

    /// Whether a box of `size` at `pose` on a surface of `height` is fully
    /// inside the frustum at (pan, lift) of the observation family from `base`.
    pub fn box_visible(
        &self,
        base: Pose,
        pan: i16,
        lift: i16,
        pose: Pose,
        size: [f64; 3],
        height: f64,
    ) -> bool {
        match self.frusta.iter().find(|(k, _)| *k == (pan, lift)) {
            // The object seen from the base frame, against the precomputed frustum.
            Some((_, f)) => f.contains_box(&Viewer::obb(relative(base, pose), size, height)),
            None => self
                .frustum(base, ArmPose::Observe, pan, lift)
                .is_some_and(|f| f.contains_box(&Viewer::obb(pose, size, height))),
        }
    }
}

/// `p` in the frame of `base` (planar).
fn relative(base: Pose, p: Pose) -> Pose {
    let (s, c) = geometry::sin_cos(base.theta);
    let (dx, dy) = (p.x - base.x, p.y - base.y);
    Pose::new(c * dx + s * dy, -s * dx + c * dy, p.theta - base.theta)
}
