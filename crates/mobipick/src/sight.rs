//! The planner's frustum check of an object, memoised, as one handle the
//! domain and the learning methods share (a method's parameters may depend
//! on which camera views can show an object at all).

use crate::memo::{KeyHash, Memo};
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
        self.of(state, pose, size, height).sees(o, pan, lift)
    }

    /// The checks of one box estimate from the believed base of `state`,
    /// under any view: their common inputs hashed once.
    pub(crate) fn of(
        &self,
        state: &State,
        pose: Pose,
        size: [f64; 3],
        height: f64,
    ) -> BoxSight<'_> {
        let base = state.base;
        let prefix = KeyHash::of(&[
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
        ]);
        BoxSight { sight: self, base, pose, size, height, prefix }
    }
}

/// The frustum checks of one box estimate from one base pose.
pub(crate) struct BoxSight<'a> {
    sight: &'a Sight,
    base: Pose,
    pose: Pose,
    size: [f64; 3],
    height: f64,
    prefix: KeyHash,
}

/// Views per memo word of [`BoxSight::views_seen`] (the answer's bits; the
/// word's other 48 hold the tag).
const VIEWS_PER_WORD: usize = 15;

/// A list of camera views (pan, lift) and a hash of it, so that the memo's
/// answers for the list are told apart from those for another.
pub(crate) struct ViewList {
    views: Vec<(i16, i16)>,
    id: u64,
}

impl ViewList {
    /// The list of `views`, in their order.
    pub(crate) fn new(views: Vec<(i16, i16)>) -> ViewList {
        let words: Vec<u64> =
            views.iter().map(|&(p, l)| (u64::from(p as u16) << 16) | u64::from(l as u16)).collect();
        let id = KeyHash::of(&words).then(&[views.len() as u64]).finish();
        ViewList { views, id }
    }

    /// The views, in their order.
    pub(crate) fn views(&self) -> &[(i16, i16)] {
        &self.views
    }
}

impl BoxSight<'_> {
    /// The views of `list` under which object `o`'s box lies wholly inside
    /// the frustum, in the list's order: the answers for each run of
    /// [`VIEWS_PER_WORD`] views share one memo word (one look-up instead of
    /// one per view), computed by the same check as [`BoxSight::sees`].
    pub(crate) fn views_seen(&self, o: ObjId, list: &ViewList, mut seen: impl FnMut((i16, i16))) {
        let (s, b) = (self.sight, self);
        for (i, chunk) in list.views.chunks(VIEWS_PER_WORD).enumerate() {
            // Tagged apart from the other keys by the last word.
            let h = b.prefix.then(&[list.id, i as u64, u64::from(o.0), u64::MAX - 1]).finish();
            let mask = s.memo.get_or_bits::<{ VIEWS_PER_WORD as u32 }>(h, || {
                chunk.iter().enumerate().fold(0, |mask, (j, &(pan, lift))| {
                    let yes = s.viewer.box_visible(b.base, pan, lift, b.pose, b.size, b.height);
                    mask | (u64::from(yes) << j)
                })
            });
            for (j, &v) in chunk.iter().enumerate() {
                if mask & (1 << j) != 0 {
                    seen(v);
                }
            }
        }
    }

    /// Whether object `o`'s box lies wholly inside the frustum at (pan, lift).
    #[inline]
    pub(crate) fn sees(&self, o: ObjId, pan: i16, lift: i16) -> bool {
        let view = (u64::from(pan as u16) << 16) | u64::from(lift as u16);
        let h = self.prefix.then(&[view, u64::from(o.0)]).finish();
        let (s, b) = (self.sight, self);
        s.memo
            .get_or_hashed(h, || s.viewer.box_visible(b.base, pan, lift, b.pose, b.size, b.height))
    }
}
