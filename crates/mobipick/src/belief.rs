//! The learning belief: for each object, the probability that it stands
//! where it was last seen, on each other table, or on none, with the Bayes
//! updates of a hit or a miss. The actor applies them to the robot's
//! reports and the planner to its sampled outcomes, through the same
//! functions, with the expert's detection estimates (never the truth).

use crate::config::{Estimates, TableSpec};
use crate::state::{Pose, State};
use crate::types::{ObjId, ObjectClass, TableId, TableSet};

/// The parts of a table top an object not located yet may stand in, each
/// equally likely at first: 2 along the depth by 4 along the width.
pub const CELLS: usize = 8;
/// The sides a table is looked at from: the front, then [`crate::Side`]'s.
pub const SIDES: usize = 4;

/// The centre of cell `c` of a table (in its top's plane, world frame).
pub fn cell_centre(t: &TableSpec, c: usize) -> Pose {
    let lx = ((c / 4) as f64 - 0.5) * t.depth / 2.0;
    let ly = ((c % 4) as f64 - 1.5) * t.width / 4.0;
    t.local(lx, ly, 0.0)
}

/// The cells in a set of cells (bit `c` for cell `c`).
fn cells(cover: u8) -> impl Iterator<Item = usize> + Clone {
    (0..CELLS).filter(move |c| cover & (1 << c) != 0)
}

/// How often cell `c` of `tb` was looked at from `side` in vain (0..=3).
fn looks(s: &State, tb: TableId, c: usize, side: usize) -> i32 {
    ((s.looked[tb.0 as usize] >> ((c * SIDES + side) * 2)) & 3) as i32
}

/// Count a look at the cells of `cover` of `tb` from `side` that found
/// nothing new (the counts stop at 3: by then the cell is settled).
pub(crate) fn add_look(s: &mut State, tb: TableId, cover: u8, side: usize) {
    for c in cells(cover) {
        if looks(s, tb, c, side) < 3 {
            s.looked[tb.0 as usize] += 1 << ((c * SIDES + side) * 2);
        }
    }
}

/// Per cell of `tb`, the weight that an object not located yet, if it
/// stands there, stands in it and is still to be found from `side`, and the
/// weight that it stands in it at all, given the looks so far. Its cell
/// is uniform at first; from each side it can be detected at all with
/// `side_visible` (each side on its own), and then a look covering its cell
/// finds it with `table_detect`.
fn cell_weights(s: &State, tb: TableId, side: usize, e: &Estimates) -> [(f32, f32); CELLS] {
    let (p, q) = (e.table_detect as f32, e.side_visible as f32);
    // (1 - p)^k for the counts 0..=3, multiplied as `powi` does (the
    // same bits), without its call in the rollouts' hottest loop.
    let m = 1.0 - p;
    let powers: [f32; 4] = [1.0, m, m * m, m * (m * m)];
    // Per count of vain looks from a side: the chance the object is
    // visible from it and still missed, and that term or not visible at
    // all (the same operations, in the same order, as per cell).
    let visible = powers.map(|x| q * x);
    let factor = powers.map(|x| q * x + 1.0 - q);
    let word = s.looked[tb.0 as usize];
    let mut out = [(0.0, 0.0); CELLS];
    for (c, w) in out.iter_mut().enumerate() {
        // Cell c's counts, two bits per side, are byte c of the word.
        let counts = word >> (c * SIDES * 2);
        let count = |d: usize| ((counts >> (d * 2)) & 3) as usize;
        let mut others = 1.0;
        for d in 0..SIDES {
            if d != side {
                others *= factor[count(d)];
            }
        }
        let v = visible[count(side)];
        *w = (v * others, (v + 1.0 - q) * others);
    }
    out
}

/// The probability that a look at `tb` from `side` covering the cells of
/// `cover` finds an object not located yet, if the object stands on `tb`.
pub(crate) fn find_unlocated(s: &State, tb: TableId, cover: u8, side: usize, e: &Estimates) -> f32 {
    let w = cell_weights(s, tb, side, e);
    let total: f32 = w.iter().map(|x| x.1).sum();
    let found: f32 = cells(cover).map(|c| w[c].0).sum();
    if total <= 0.0 {
        return 0.0;
    }
    e.table_detect as f32 * found / total
}

/// A cell of `cover` to place an object just found by the model's look
/// from `side`, drawn by how likely it is there (`u` uniform in 0..1).
pub(crate) fn found_cell(
    s: &State,
    tb: TableId,
    cover: u8,
    side: usize,
    e: &Estimates,
    u: f64,
) -> usize {
    let w = cell_weights(s, tb, side, e);
    let total: f32 = cells(cover).map(|c| w[c].0).sum();
    let mut left = u as f32 * total;
    for c in cells(cover) {
        if left < w[c].0 {
            return c;
        }
        left -= w[c].0;
    }
    cells(cover).last().unwrap_or(0)
}

/// Source tables of `s` other than `except`, and their count.
fn sources_but(s: &State, except: Option<TableId>) -> (TableSet, u32) {
    let set: TableSet = s.table_ids().filter(|&t| t != s.target && Some(t) != except).collect();
    (set, set.len())
}

/// The prior of objects not seen yet: `prior_on_tables` shared equally
/// among the source tables.
pub(crate) fn prior(s: &mut State, e: &Estimates) {
    let (bits, n) = sources_but(s, None);
    let share = if n == 0 { 0.0 } else { e.prior_on_tables as f32 / n as f32 };
    for o in s.object_ids() {
        for (t, x) in s.elsewhere_mut(o).iter_mut().enumerate() {
            *x = if bits.has(TableId(t as u8)) { share } else { 0.0 };
        }
    }
}

/// `o` was just seen on `on` (coarsely): it stays there with probability
/// `stays`; the rest is spread over the other source tables and "taken away".
pub(crate) fn seen(s: &mut State, o: ObjId, on: Option<TableId>, e: &Estimates) {
    let (bits, n) = sources_but(s, on);
    let rest = (1.0 - e.stays as f32) / (n + 1) as f32;
    let (b, elsewhere) = s.belief_mut(o);
    b.here = if on.is_some() { e.stays as f32 } else { 0.0 };
    b.missed = false;
    for (t, x) in elsewhere.iter_mut().enumerate() {
        *x = if bits.has(TableId(t as u8)) { rest } else { 0.0 };
    }
}

/// `o`'s whereabouts are certain (held, in a box, placed, just read finely).
pub(crate) fn certain(s: &mut State, o: ObjId) {
    let (b, elsewhere) = s.belief_mut(o);
    b.here = 1.0;
    elsewhere.fill(0.0);
    b.missed = false;
}

/// Bayes after a look that would have found `o` on `tb` with probability
/// `pd` had it been there, and did not: the hypothesis "on `tb`" shrinks by
/// `1 - pd`, every other grows by the normalisation. A `directed` look (a
/// read of `o` itself) that changed the belief marks `o` as looked for in
/// vain; a table perception does not, since it looks from one view only.
pub(crate) fn missed(s: &mut State, o: ObjId, tb: TableId, pd: f32, directed: bool) {
    let (b, elsewhere) = s.belief_mut(o);
    let believed_here = b.on == Some(tb);
    let m = if believed_here { b.here } else { elsewhere[tb.0 as usize] };
    let norm = 1.0 - m * pd;
    if m <= 0.0 || pd <= 0.0 || norm <= f32::EPSILON {
        // Nothing to learn, or an outcome the belief called impossible:
        // keep the belief rather than divide by zero.
        return;
    }
    if b.on.is_some() {
        b.here /= norm;
    }
    for x in elsewhere.iter_mut() {
        *x /= norm;
    }
    let shrunk = m * (1.0 - pd) / norm;
    if believed_here {
        // A certain belief explains a miss as bad luck: nothing to weigh.
        b.missed |= directed && shrunk < m;
        b.here = shrunk;
    } else {
        elsewhere[tb.0 as usize] = shrunk;
    }
}

/// The probability that `o` stands on `tb`.
#[inline]
pub fn chance_on(s: &State, o: ObjId, tb: TableId) -> f32 {
    let b = s.obj(o);
    if s.holding == Some(o) || b.inside.is_some() || b.delivered {
        return 0.0;
    }
    if b.on == Some(tb) {
        b.here
    } else {
        s.elsewhere_on(o, tb)
    }
}

/// The probability that `o` exists somewhere it can still be collected from
/// (the belief's mass on all tables, held and boxed counting as certain).
pub fn chance_somewhere(s: &State, o: ObjId) -> f32 {
    let b = s.obj(o);
    if s.holding == Some(o) || b.inside.is_some() {
        return 1.0;
    }
    let here = if b.on.is_some() { b.here } else { 0.0 };
    here + s.elsewhere(o).iter().sum::<f32>()
}

/// Whether a perception of `tb` could find a tool not yet believed there.
pub fn discoverable(s: &State, tb: TableId) -> bool {
    // `chance_on` is 0 for what is held, boxed or delivered.
    s.object_ids().any(|o| {
        let b = s.obj(o);
        b.class == ObjectClass::Tool && b.on != Some(tb) && chance_on(s, o, tb) > 0.0
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state::Pose;

    fn state() -> State {
        let classes = [ObjectClass::Tool, ObjectClass::Tool];
        State::initial(Pose::default(), 4, &classes, TableId(3))
    }

    #[test]
    fn the_prior_shares_its_mass_among_source_tables_only() {
        let mut s = state();
        prior(&mut s, &Estimates { prior_on_tables: 0.9, ..Estimates::default() });
        let b = s.elsewhere(ObjId(0));
        assert!((b[0] - 0.3).abs() < 1e-6);
        assert_eq!(b[3], 0.0, "nothing on the target table");
        assert!((chance_somewhere(&s, ObjId(0)) - 0.9).abs() < 1e-6);
    }

    #[test]
    fn a_miss_moves_mass_away_and_a_certain_belief_does_not_move() {
        let e = Estimates { stays: 0.95, ..Estimates::default() };
        let mut s = state();
        s.obj_mut(ObjId(0)).on = Some(TableId(0));
        seen(&mut s, ObjId(0), Some(TableId(0)), &e);
        assert!((chance_somewhere(&s, ObjId(0)) - (0.95 + 0.05 * 2.0 / 3.0)).abs() < 1e-6);
        let before = s.elsewhere(ObjId(0))[1];
        missed(&mut s, ObjId(0), TableId(0), 0.9, true);
        let b = s.obj(ObjId(0));
        // 0.95 * 0.1 / (1 - 0.95 * 0.9)
        assert!((b.here - 0.095 / 0.145).abs() < 1e-5, "{}", b.here);
        assert!(s.elsewhere(ObjId(0))[1] > before, "the other tables gain");
        let mut sure = state();
        sure.obj_mut(ObjId(1)).on = Some(TableId(1));
        certain(&mut sure, ObjId(1));
        missed(&mut sure, ObjId(1), TableId(1), 0.9, true);
        assert_eq!(sure.obj(ObjId(1)).here, 1.0, "a certain belief explains a miss as bad luck");
        missed(&mut sure, ObjId(1), TableId(1), 1.0, true);
        assert_eq!(sure.obj(ObjId(1)).here, 1.0, "an impossible miss changes nothing");
    }

    #[test]
    fn misses_elsewhere_shrink_that_table_and_keep_a_distribution() {
        let mut s = state();
        prior(&mut s, &Estimates::default());
        for _ in 0..3 {
            missed(&mut s, ObjId(1), TableId(2), 0.85, false);
        }
        let b = s.elsewhere(ObjId(1));
        assert!(b[2] < b[0] / 50.0);
        assert!(chance_somewhere(&s, ObjId(1)) <= 1.0 + 1e-6);
        assert!(discoverable(&s, TableId(0)));
        assert!(!discoverable(&s, TableId(3)), "the target table is no source");
    }
}
