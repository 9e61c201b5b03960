//! Retry bookkeeping for the interpreter: which instances each open task
//! tried and how often, and the candidates left once those whose retries
//! are used up are dropped.
//!
//! Every operation is linear (at worst) in the candidates of one choice
//! and the attempts of one frame: a frame with many attempts also finds
//! them by hash, so that noting an attempt stays O(1) and dropping the
//! spent ones is one pass over the candidates.

use crate::domain::{Domain, Instance};
use crate::fxhash::FxBuild;
use std::collections::hash_map::{Entry, HashMap};

/// Where one frame's attempts begin.
#[derive(Clone, Copy, Debug)]
pub(crate) struct FrameMark {
    attempts: usize,
}

/// No candidate index known (a choice replayed from the record).
pub(crate) const NO_INDEX: usize = usize::MAX;

/// Frames with this many attempts also find them by hash (below it a
/// scan of a few entries is cheaper than hashing).
const INDEX_FROM: usize = 16;

/// Up to this many spent instances away from their last index,
/// [`Attempts::drop_spent`] scans for each; more take one pass with the
/// frame's index.
const FEW_SCANS: usize = 4;

/// Up to this many removals, [`Attempts::drop_spent`] takes candidates out one
/// by one (a block move each); more take one pass over the list.
const FEW_REMOVALS: usize = 32;

/// One instance tried in a frame.
struct Tried<D: Domain> {
    instance: Instance<D>,
    /// How many times.
    times: u32,
    /// Its index in the frame's candidate list when last chosen: the list
    /// is nearly always the same at the next enumeration, so one comparison
    /// finds it again.
    at: usize,
}

/// A frame with many attempts: where each of its instances' attempt is.
struct Indexed<D: Domain> {
    /// The frame's first attempt.
    start: usize,
    attempt: HashMap<Instance<D>, usize, FxBuild>,
}

/// The attempts of every open frame, innermost last.
pub(crate) struct Attempts<D: Domain> {
    list: Vec<Tried<D>>,
    /// Candidate positions the last [`Attempts::drop_spent`] removed, ascending.
    removed: Vec<usize>,
    /// The open frames with an index, outermost first.
    indexed: Vec<Indexed<D>>,
    /// Emptied indexes, kept for their allocations.
    spare: Vec<HashMap<Instance<D>, usize, FxBuild>>,
}

impl<D: Domain> Attempts<D> {
    pub fn new() -> Self {
        Attempts { list: Vec::new(), removed: Vec::new(), indexed: Vec::new(), spare: Vec::new() }
    }

    /// Forget everything (a new run).
    pub fn clear(&mut self) {
        self.truncate(0);
        self.removed.clear();
    }

    /// A mark for a frame that opens now.
    pub fn open(&self) -> FrameMark {
        FrameMark { attempts: self.list.len() }
    }

    /// Close the frame opened at `mark` (and anything opened after it).
    pub fn close(&mut self, mark: &FrameMark) {
        self.truncate(mark.attempts);
    }

    /// Number of attempts held (to restore after an unwinding body).
    pub fn len(&self) -> usize {
        self.list.len()
    }

    /// Drop the attempts past `len`: those of the frames opened after that
    /// point (a frame's attempts are contiguous, inner frames after them).
    #[inline]
    pub fn truncate(&mut self, len: usize) {
        self.list.truncate(len);
        if self.indexed.last().is_some_and(|f| f.start >= len) {
            self.drop_indexes(len);
        }
    }

    /// Drop the indexes of the frames that began at or past `len`.
    #[cold]
    fn drop_indexes(&mut self, len: usize) {
        while self.indexed.last().is_some_and(|f| f.start >= len) {
            let mut gone = self.indexed.pop().expect("checked just above").attempt;
            gone.clear();
            self.spare.push(gone);
        }
    }

    /// Count one more try of `instance`, candidate `at` of the frame at
    /// `mark` (or [`NO_INDEX`]); the attempt's index.
    pub fn note(&mut self, mark: &FrameMark, instance: &Instance<D>, at: usize) -> usize {
        let start = mark.attempts;
        if self.list.len() - start >= INDEX_FROM {
            return self.note_many(start, instance, at);
        }
        let found = self.list[start..].iter().position(|t| t.instance == *instance);
        match found {
            Some(k) => {
                let t = &mut self.list[start + k];
                t.times += 1;
                t.at = at;
                start + k
            }
            None => {
                self.list.push(Tried { instance: instance.clone(), times: 1, at });
                self.list.len() - 1
            }
        }
    }

    /// [`Attempts::note`] in a frame with many attempts: by its index (made
    /// now if the frame has none yet), one hash per attempt.
    #[inline(never)]
    fn note_many(&mut self, start: usize, instance: &Instance<D>, at: usize) -> usize {
        if index_of(&self.indexed, start).is_none() {
            self.index_frame(start);
        }
        let next = self.list.len();
        let f = self.indexed.last_mut().expect("the frame has an index now");
        match f.attempt.entry(instance.clone()) {
            Entry::Occupied(e) => {
                let k = *e.get();
                let t = &mut self.list[k];
                t.times += 1;
                t.at = at;
                k
            }
            Entry::Vacant(e) => {
                e.insert(next);
                self.list.push(Tried { instance: instance.clone(), times: 1, at });
                next
            }
        }
    }

    /// Give the innermost frame, starting at `start`, an index.
    fn index_frame(&mut self, start: usize) {
        let mut attempt = self.spare.pop().unwrap_or_default();
        let frame = self.list[start..].iter().enumerate();
        attempt.extend(frame.map(|(j, t)| (t.instance.clone(), start + j)));
        self.indexed.push(Indexed { start, attempt });
    }

    /// Where attempt `k`'s instance is among `cands`, if it is there.
    pub fn find(&self, k: usize, cands: &[Instance<D>]) -> Option<usize> {
        let t = &self.list[k];
        if cands.get(t.at) == Some(&t.instance) {
            return Some(t.at);
        }
        cands.iter().position(|c| *c == t.instance)
    }

    /// Whether attempt `k` used up its instance's retries.
    pub fn used_up(&self, domain: &D, k: usize) -> bool {
        let t = &self.list[k];
        t.times > retries(domain, &t.instance)
    }

    /// Drop from `cands` (this frame's fresh enumeration) every instance
    /// whose retries are used up in the frame at `mark`, keeping the order.
    ///
    /// A spent instance is looked for at its last index first. Parameter
    /// values are meant to be distinct; if a method lists one twice, the
    /// second copy is found by a full scan once the value has been tried
    /// one time more than its retry count allows.
    pub fn drop_spent(&mut self, domain: &D, mark: &FrameMark, cands: &mut Vec<Instance<D>>) {
        self.removed.clear();
        let start = mark.attempts;
        if self.list.len() == start {
            return; // nothing tried in the frame yet
        }
        if index_of(&self.indexed, start).is_some() {
            self.find_spent_many(domain, start, cands);
        } else {
            // A few attempts: each looked for at its last index, else by a scan.
            for t in &self.list[start..] {
                match spent(domain, t, cands) {
                    Spent::No => {}
                    Spent::At(p) => self.removed.push(p),
                    Spent::Lost => {
                        let same = cands.iter().enumerate().filter(|(_, c)| **c == t.instance);
                        self.removed.extend(same.map(|(p, _)| p));
                    }
                }
            }
        }
        if self.removed.is_empty() {
            return;
        }
        if self.removed.len() > 1 {
            self.removed.sort_unstable();
            self.removed.dedup();
        }
        if self.removed.len() <= FEW_REMOVALS {
            // A block move per removal beats a pass that moves each candidate.
            for &p in self.removed.iter().rev() {
                cands.remove(p);
            }
        } else {
            // One pass, keeping the order.
            let (removed, mut next, mut p) = (&self.removed, 0, 0);
            cands.retain(|_| {
                let drop = removed.get(next) == Some(&p);
                next += usize::from(drop);
                p += 1;
                !drop
            });
        }
    }

    /// The positions in `cands` of the spent instances of the frame at
    /// `start`, which has an index, into `removed` (unsorted).
    #[inline(never)]
    fn find_spent_many(&mut self, domain: &D, start: usize, cands: &[Instance<D>]) {
        let mut lost = 0;
        for t in &self.list[start..] {
            match spent(domain, t, cands) {
                Spent::No => {}
                Spent::At(p) => self.removed.push(p),
                Spent::Lost => lost += 1,
            }
        }
        if lost == 0 {
            return;
        }
        if lost <= FEW_SCANS {
            for t in &self.list[start..] {
                if spent(domain, t, cands) == Spent::Lost {
                    let same = cands.iter().enumerate().filter(|(_, c)| **c == t.instance);
                    self.removed.extend(same.map(|(p, _)| p));
                }
            }
            return;
        }
        // Many to look for: one pass over the candidates.
        let index = index_of(&self.indexed, start).expect("called for a frame with an index");
        for (p, c) in cands.iter().enumerate() {
            let Some(&k) = index.get(c) else { continue };
            if spent(domain, &self.list[k], cands) == Spent::Lost {
                self.removed.push(p);
            }
        }
    }

    /// The index in the unfiltered list of candidate `i` of the list the
    /// last [`Attempts::drop_spent`] left.
    pub fn unfiltered_index(&self, i: usize) -> usize {
        self.removed.iter().fold(i, |r, &p| if p <= r { r + 1 } else { r })
    }
}

/// The index of the frame starting at `start`, if it has one (only the
/// innermost frame is ever asked about, so only the last can match).
fn index_of<D: Domain>(
    indexed: &[Indexed<D>],
    start: usize,
) -> Option<&HashMap<Instance<D>, usize, FxBuild>> {
    indexed.last().filter(|f| f.start == start).map(|f| &f.attempt)
}

/// Whether an attempt's instance is spent, and where to find it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Spent {
    /// It may be tried again.
    No,
    /// Tried one time more than its retries allow and still at its last
    /// index: only that copy goes.
    At(usize),
    /// Every copy among the candidates goes, wherever it is.
    Lost,
}

fn spent<D: Domain>(domain: &D, t: &Tried<D>, cands: &[Instance<D>]) -> Spent {
    let allowed = retries(domain, &t.instance);
    if t.times <= allowed {
        Spent::No
    } else if t.times == allowed + 1 && cands.get(t.at) == Some(&t.instance) {
        Spent::At(t.at)
    } else {
        Spent::Lost
    }
}

fn retries<D: Domain>(domain: &D, instance: &Instance<D>) -> u32 {
    domain.method(instance.method).map_or(0, |m| m.retry_count())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Context, Method, MethodId, MethodInstance, Outcome, Rng, Sampled};

    /// Method 0 has no retries, method 1 one retry.
    struct D2 {
        methods: Vec<Method<D2>>,
    }
    impl Domain for D2 {
        type State = ();
        type Task = ();
        type Command = ();
        type Params = u8;
        type Observation = ();
        fn methods(&self) -> &[Method<D2>] {
            &self.methods
        }
        fn model(&self, _c: &(), _s: &mut (), _r: &mut Rng) -> Sampled {
            Sampled::success(1.0)
        }
        fn observe(&self, _s: &mut (), _o: &()) {}
    }
    fn body(_cx: &mut dyn Context<D2>, _t: &(), _p: &u8) -> Outcome {
        Ok(())
    }
    fn domain() -> D2 {
        D2 {
            methods: vec![
                Method::new("a", |_| true, body),
                Method::new("b", |_| true, body).retries(1),
            ],
        }
    }
    fn i(m: u16, p: u8) -> Instance<D2> {
        MethodInstance { method: MethodId(m), params: p }
    }
    fn views() -> Vec<Instance<D2>> {
        (0..6).map(|p| i(0, p)).collect()
    }

    #[test]
    fn spent_instances_leave_in_order_and_indices_map_back() {
        let d = domain();
        let mut a = Attempts::<D2>::new();
        let mark = a.open();
        a.note(&mark, &i(0, 2), 2);
        a.note(&mark, &i(0, 4), 4);
        let mut cands = views();
        a.drop_spent(&d, &mark, &mut cands);
        assert_eq!(cands, vec![i(0, 0), i(0, 1), i(0, 3), i(0, 5)]);
        // Candidate 2 of what is left (i(0,3)) was candidate 3 of the list.
        assert_eq!(a.unfiltered_index(2), 3);
        assert_eq!(a.unfiltered_index(3), 5);
        assert_eq!(a.unfiltered_index(0), 0);
    }

    #[test]
    fn a_moved_or_unknown_index_falls_back_to_a_search() {
        let d = domain();
        let mut a = Attempts::<D2>::new();
        let mark = a.open();
        a.note(&mark, &i(0, 2), 5); // recorded at a stale index
        a.note(&mark, &i(0, 4), NO_INDEX); // replayed: no index
        let mut cands = views();
        a.drop_spent(&d, &mark, &mut cands);
        assert_eq!(cands, vec![i(0, 0), i(0, 1), i(0, 3), i(0, 5)]);
    }

    #[test]
    fn retries_keep_an_instance_until_used_up() {
        let d = domain();
        let mut a = Attempts::<D2>::new();
        let mark = a.open();
        let b = [i(1, 0), i(1, 1)];
        let k = a.note(&mark, &b[1], 1);
        assert!(!a.used_up(&d, k));
        assert_eq!(a.find(k, &b), Some(1));
        let mut cands = b.to_vec();
        a.drop_spent(&d, &mark, &mut cands);
        assert_eq!(cands.len(), 2, "one retry left");
        a.note(&mark, &b[1], 1);
        assert!(a.used_up(&d, k));
        a.drop_spent(&d, &mark, &mut cands);
        assert_eq!(cands, vec![b[0].clone()]);
    }

    #[test]
    fn a_value_listed_twice_is_dropped_everywhere_after_one_extra_try() {
        let d = domain();
        let mut a = Attempts::<D2>::new();
        let mark = a.open();
        let twice = vec![i(0, 7), i(0, 1), i(0, 7)];
        a.note(&mark, &i(0, 7), 0);
        let mut cands = twice.clone();
        a.drop_spent(&d, &mark, &mut cands);
        assert_eq!(cands, vec![i(0, 1), i(0, 7)], "the copy at its index goes");
        a.note(&mark, &i(0, 7), 2);
        let mut cands = twice.clone();
        a.drop_spent(&d, &mark, &mut cands);
        assert_eq!(cands, vec![i(0, 1)], "tried too often: every copy goes");
    }

    /// The bookkeeping as it was before frames had an index: a scan of
    /// the frame's attempts `(instance, times, at)`.
    fn dropped_by_scan(
        d: &D2,
        tried: &[(Instance<D2>, u32, usize)],
        cands: &[Instance<D2>],
    ) -> Vec<Instance<D2>> {
        let mut removed = Vec::new();
        for (inst, times, at) in tried {
            let allowed = retries(d, inst);
            if *times <= allowed {
                continue;
            }
            if *times == allowed + 1 && cands.get(*at) == Some(inst) {
                removed.push(*at);
            } else {
                removed
                    .extend(cands.iter().enumerate().filter(|(_, c)| *c == inst).map(|(p, _)| p));
            }
        }
        let kept = cands.iter().enumerate().filter(|(p, _)| !removed.contains(p));
        kept.map(|(_, c)| c.clone()).collect()
    }

    #[test]
    fn frames_with_many_attempts_drop_what_a_scan_drops() {
        let d = domain();
        let mut rng = Rng::seed(7);
        let mut indexed = 0;
        for _ in 0..400 {
            let mut a = Attempts::<D2>::new();
            let outer = a.open();
            a.note(&outer, &i(0, 3), 0);
            let mark = a.open();
            let n = 1 + rng.below(60);
            // Duplicates on purpose: a method may list a value twice.
            let cands: Vec<_> =
                (0..n).map(|_| i(rng.below(2) as u16, rng.below(40) as u8)).collect();
            let mut tried: Vec<(Instance<D2>, u32, usize)> = Vec::new();
            for _ in 0..rng.below(90) {
                let pick = rng.below(n + 1);
                let (inst, at) = match cands.get(pick) {
                    Some(c) => (c.clone(), pick),
                    None => (i(rng.below(2) as u16, rng.below(40) as u8), NO_INDEX),
                };
                let k = a.note(&mark, &inst, at);
                match tried.iter_mut().find(|t| t.0 == inst) {
                    Some(t) => (t.1, t.2) = (t.1 + 1, at),
                    None => tried.push((inst.clone(), 1, at)),
                }
                assert_eq!(a.list[k].instance, inst);
            }
            indexed += usize::from(index_of(&a.indexed, mark.attempts).is_some());
            let mut got = cands.clone();
            a.drop_spent(&d, &mark, &mut got);
            assert_eq!(got, dropped_by_scan(&d, &tried, &cands), "tried {tried:?}");
            for (j, c) in got.iter().enumerate() {
                assert_eq!(cands[a.unfiltered_index(j)], *c);
            }
            a.close(&mark);
            assert!(index_of(&a.indexed, mark.attempts).is_none() && a.len() == 1);
        }
        assert!(indexed > 100, "the index was used in {indexed} rounds");
    }

    #[test]
    fn a_closed_frame_leaves_no_index_behind() {
        let d = domain();
        let mut a = Attempts::<D2>::new();
        let mark = a.open();
        for p in 0..40 {
            a.note(&mark, &i(0, p), p as usize);
        }
        a.close(&mark);
        let again = a.open();
        a.note(&again, &i(0, 1), 1);
        let mut cands: Vec<_> = (0..40).map(|p| i(0, p)).collect();
        a.drop_spent(&d, &again, &mut cands);
        assert_eq!(cands.len(), 39, "only the new frame's one attempt counts");
        assert!(!cands.contains(&i(0, 1)));
    }

    #[test]
    fn frames_keep_their_own_attempts() {
        let d = domain();
        let mut a = Attempts::<D2>::new();
        let outer = a.open();
        a.note(&outer, &i(0, 1), 1);
        let inner = a.open();
        let mut cands = views();
        a.drop_spent(&d, &inner, &mut cands);
        assert_eq!(cands.len(), 6, "the outer frame's attempts do not count inside");
        a.note(&inner, &i(0, 3), 3);
        a.close(&inner);
        assert_eq!(a.len(), 1);
        let mut cands = views();
        a.drop_spent(&d, &outer, &mut cands);
        assert_eq!(cands.len(), 5);
        assert!(!cands.contains(&i(0, 1)));
    }
}
