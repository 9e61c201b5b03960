//! The planner's frustum check of an object, memoised, as one handle the
//! domain and the learning methods share (a method's parameters may depend
//! on which camera views can show an object at all).

use crate::memo::Memo;
use crate::state::{Pose, State};
use crate::types::ObjId;
use crate::view::Viewer;
use std::sync::Arc;

/// The camera geometry and the memo of its answers.
#[derive(Clone)]
pub(crate) struct Sight {
    pub(crate) viewer: Arc<Viewer>,
    pub(crate) memo: Arc<Memo>,
}

impl Sight {
    /// A handle on `viewer` with an empty memo.
    pub(crate) fn new(viewer: Viewer) -> Sight {
        Sight { viewer: Arc::new(viewer), memo: Arc::new(Memo::new()) }
    }

    /// Whether `o`'s box (`size`) estimated at `pose` on a top at `height`
    /// lies wholly inside the camera frustum at (pan, lift) from the
    /// believed base of `state`.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn sees(
        &self,
        state: &State,
        o: ObjId,
        pose: Pose,
        size: [f64; 3],
        height: f64,
        pan: i16,
        lift: i16,
    ) -> bool {
        let base = state.base;
        let view = (u64::from(pan as u16) << 16) | u64::from(lift as u16);
        let key = [
            base.x.to_bits(),
            base.y.to_bits(),
            base.theta.to_bits(),
            pose.x.to_bits(),
            pose.y.to_bits(),
            pose.theta.to_bits(),
            size[0].to_bits(),
            size[1].to_bits(),
            size[2].to_bits(),
            height.to_bits(),
            view,
            u64::from(o.0),
        ];
        self.memo.get_or(&key, || self.viewer.box_visible(base, pan, lift, pose, size, height))
    }
}
