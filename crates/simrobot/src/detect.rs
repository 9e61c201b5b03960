//! The detector's model: confidence from what is in the frustum, distance,
//! viewing angle and object type, with the paper's 0.5 threshold.

use mobipick::{ObjectTruth, Pose, Viewer};

/// Below this confidence an object is not reported at all (the paper's DOPE threshold).
pub const THRESHOLD: f64 = 0.5;

/// Distance (m) over which confidence halves away from the best distance.
const FALLOFF: f64 = 1.5;

/// Detection confidence of an object of `size` truly at `truth` on a
/// surface of `height`, for a camera whose frustum is `frustum`.
pub fn confidence(
    frustum: &geometry::Frustum,
    truth: &ObjectTruth,
    pose: Pose,
    size: [f64; 3],
    height: f64,
    range: f64,
) -> f64 {
    let obb = Viewer::obb(pose, size, height);
    if !frustum.contains_box(&obb) {
        return 0.0;
    }
    let apex = frustum.apex();
    let d = apex.distance(obb.center);
    if d > range {
        return 0.0;
    }
    let dist_factor = 1.0 / (1.0 + ((d - truth.best_distance) / FALLOFF).powi(2));
    // Viewing angle: between the object's front (its +x) and the direction
    // from the object to the camera, seen from above.
    let to_cam = (apex.y - obb.center.y).atan2(apex.x - obb.center.x);
    let angle = geometry::wrap_angle(to_cam - pose.theta).abs();
    let angle_factor = if truth.angle_sensitivity > 0.0 {
        (0.5 + 0.5 * angle.cos()).powf(truth.angle_sensitivity)
    } else {
        1.0
    };
    truth.visibility * dist_factor * angle_factor
}
