//! Retry bookkeeping for the interpreter: which instances each open task
//! tried and how often, and the candidates left once those whose retries
//! are used up are dropped.

use crate::domain::{Domain, Instance};

/// Where one frame's attempts begin.
#[derive(Clone, Copy, Debug)]
pub(crate) struct FrameMark {
    attempts: usize,
}

/// No candidate index known (a choice replayed from the record).
pub(crate) const NO_INDEX: usize = usize::MAX;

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

/// The attempts of every open frame, innermost last.
pub(crate) struct Attempts<D: Domain> {
    list: Vec<Tried<D>>,
    /// Candidate positions the last [`Attempts::drop_spent`] removed, ascending.
    removed: Vec<usize>,
}

impl<D: Domain> Attempts<D> {
    pub fn new() -> Self {
        Attempts { list: Vec::new(), removed: Vec::new() }
    }

    /// Forget everything (a new run).
    pub fn clear(&mut self) {
        self.list.clear();
        self.removed.clear();
    }

    /// A mark for a frame that opens now.
    pub fn open(&self) -> FrameMark {
        FrameMark { attempts: self.list.len() }
    }

    /// Close the frame opened at `mark` (and anything opened after it).
    pub fn close(&mut self, mark: &FrameMark) {
        self.list.truncate(mark.attempts);
    }

    /// Number of attempts held (to restore after an unwinding body).
    pub fn len(&self) -> usize {
        self.list.len()
    }

    /// Drop the attempts past `len`.
    pub fn truncate(&mut self, len: usize) {
        self.list.truncate(len);
    }

    /// Count one more try of `instance`, candidate `at` of the frame at
    /// `mark` (or [`NO_INDEX`]); the attempt's index.
    pub fn note(&mut self, mark: &FrameMark, instance: &Instance<D>, at: usize) -> usize {
        let found = self.list[mark.attempts..].iter().position(|t| t.instance == *instance);
        match found {
            Some(k) => {
                let t = &mut self.list[mark.attempts + k];
                t.times += 1;
                t.at = at;
                mark.attempts + k
            }
            None => {
                self.list.push(Tried { instance: instance.clone(), times: 1, at });
                self.list.len() - 1
            }
        }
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
        for t in &self.list[mark.attempts..] {
            let allowed = retries(domain, &t.instance);
            if t.times <= allowed {
                continue;
            }
            if t.times == allowed + 1 && cands.get(t.at) == Some(&t.instance) {
                self.removed.push(t.at);
            } else {
                let same = cands.iter().enumerate().filter(|(_, c)| **c == t.instance);
                self.removed.extend(same.map(|(p, _)| p));
            }
        }
        if self.removed.is_empty() {
            return;
        }
        if self.removed.len() > 1 {
            self.removed.sort_unstable();
            self.removed.dedup();
        }
        for &p in self.removed.iter().rev() {
            cands.remove(p);
        }
    }

    /// The index in the unfiltered list of candidate `i` of the list the
    /// last [`Attempts::drop_spent`] left.
    pub fn unfiltered_index(&self, i: usize) -> usize {
        self.removed.iter().fold(i, |r, &p| if p <= r { r + 1 } else { r })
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
