//! Enumerating a task's applicable method instances for the interpreter,
//! with domain panics caught and the refining methods of each task class
//! remembered (see [`Domain::task_class`]).

use crate::domain::{Domain, Instance, MethodId, MethodInstance};
use std::cell::Cell;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Task classes past this are not remembered (asked every time).
const MAX_CLASSES: usize = 4096;

/// In debug builds, every this many cache hits the methods are asked
/// again, so that a `task_class` that breaks its contract fails the tests.
const VERIFY_EVERY: u32 = 8;

/// What is known about the methods refining one task class.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Slot {
    Unknown,
    /// Their ids are `ids[lo..hi]`.
    Known(u32, u32),
    /// Known (ids `ids[lo..hi]`, the first two), and each method has one
    /// instance, with default parameters, always applicable (no params, no
    /// pre): the instances are `fixed[a..b]` (the last two), whatever the
    /// state, and are copied out without asking the methods.
    Fixed(u32, u32, u32, u32),
    /// Tasks of the class were refined by different methods: ask each time.
    Mixed,
}

/// A panic caught in a method's `refines`, `params` or `pre`, or in `task_class`.
pub(crate) struct Caught {
    /// What panicked.
    pub what: String,
    /// The panic message.
    pub message: String,
}

/// Reusable buffers and the per-class cache.
pub(crate) struct Enumerator<D: Domain> {
    scratch: Vec<D::Params>,
    out: Vec<D::Params>,
    slots: Vec<Slot>,
    ids: Vec<u16>,
    fixed: Vec<Instance<D>>,
    asked: Vec<u16>,
    hits: u32,
}

impl Slot {
    /// The range of `ids` a known class's methods are.
    fn ids(self) -> Option<(u32, u32)> {
        match self {
            Slot::Known(lo, hi) | Slot::Fixed(lo, hi, _, _) => Some((lo, hi)),
            Slot::Unknown | Slot::Mixed => None,
        }
    }
}

fn message(p: &(dyn std::any::Any + Send)) -> String {
    match p.downcast_ref::<&str>() {
        Some(s) => (*s).to_string(),
        None => p.downcast_ref::<String>().cloned().unwrap_or_default(),
    }
}

impl<D: Domain> Enumerator<D> {
    pub fn new() -> Self {
        Enumerator {
            scratch: Vec::new(),
            out: Vec::new(),
            slots: Vec::new(),
            ids: Vec::new(),
            fixed: Vec::new(),
            asked: Vec::new(),
            hits: 0,
        }
    }

    /// Fill `cands` with the applicable instances of `task` in `state`, in
    /// method order then parameter order. A panicking method is skipped and
    /// passed to `caught`; the others still count.
    pub fn fill(
        &mut self,
        domain: &D,
        task: &D::Task,
        state: &D::State,
        cands: &mut Vec<Instance<D>>,
        mut caught: impl FnMut(Caught),
    ) {
        cands.clear();
        let class = match catch_unwind(AssertUnwindSafe(|| domain.task_class(task))) {
            Ok(c) => c.map(|c| c as usize).filter(|&c| c < MAX_CLASSES),
            Err(p) => {
                caught(Caught { what: "task_class".to_string(), message: message(&*p) });
                None
            }
        };
        let slot =
            class.map_or(Slot::Mixed, |c| self.slots.get(c).copied().unwrap_or(Slot::Unknown));
        if let Some((lo, hi)) = slot.ids() {
            if !self.verify_now() {
                if let Slot::Fixed(_, _, a, b) = slot {
                    cands.extend(self.fixed[a as usize..b as usize].iter().cloned());
                    return;
                }
                let ids = &self.ids[lo as usize..hi as usize];
                let (scratch, out) = (&mut self.scratch, &mut self.out);
                instances(domain, ids, task, state, scratch, out, cands, &mut caught);
                return;
            }
        }
        let clean = self.ask(domain, task, &mut caught);
        match (class, slot.ids()) {
            (Some(c), None) if clean && slot == Slot::Unknown => {
                let lo = self.ids.len() as u32;
                self.ids.extend_from_slice(&self.asked);
                if self.slots.len() <= c {
                    self.slots.resize(c + 1, Slot::Unknown);
                }
                let hi = self.ids.len() as u32;
                let methods = domain.methods();
                self.slots[c] =
                    if self.asked.iter().all(|&i| methods[i as usize].has_one_instance()) {
                        let a = self.fixed.len() as u32;
                        self.fixed.extend(self.asked.iter().map(|&i| MethodInstance {
                            method: MethodId(i),
                            params: D::Params::default(),
                        }));
                        Slot::Fixed(lo, hi, a, self.fixed.len() as u32)
                    } else {
                        Slot::Known(lo, hi)
                    };
            }
            (Some(c), Some((lo, hi)))
                if clean && self.ids[lo as usize..hi as usize] != self.asked[..] =>
            {
                self.slots[c] = Slot::Mixed;
                caught(Caught {
                    what: "task_class".to_string(),
                    message: format!(
                        "class {c} holds tasks that different methods refine \
                         ({task:?} among them); it must not"
                    ),
                });
            }
            _ => {}
        }
        let (scratch, out) = (&mut self.scratch, &mut self.out);
        instances(domain, &self.asked, task, state, scratch, out, cands, &mut caught);
    }

    fn verify_now(&mut self) -> bool {
        if !cfg!(debug_assertions) {
            return false;
        }
        self.hits = self.hits.wrapping_add(1);
        self.hits.is_multiple_of(VERIFY_EVERY)
    }

    /// Put the ids of the methods refining `task` in `asked`; whether no
    /// `refines` panicked.
    fn ask(&mut self, domain: &D, task: &D::Task, caught: &mut impl FnMut(Caught)) -> bool {
        self.asked.clear();
        let methods = domain.methods();
        let mut start = 0;
        let mut clean = true;
        // One unwinding guard for the loop; a panicking method is skipped.
        while start < methods.len() {
            let at = Cell::new(start);
            let asked = &mut self.asked;
            let r = catch_unwind(AssertUnwindSafe(|| {
                for (i, m) in methods.iter().enumerate().skip(start) {
                    at.set(i);
                    if m.refines(task) {
                        asked.push(i as u16);
                    }
                }
            }));
            match r {
                Ok(()) => break,
                Err(p) => {
                    clean = false;
                    let m = &methods[at.get()];
                    caught(Caught { what: format!("{} (task)", m.name()), message: message(&*p) });
                    start = at.get() + 1;
                }
            }
        }
        clean
    }
}

/// Append the applicable instances of the methods `ids` to `cands`.
#[allow(clippy::too_many_arguments)] // the enumerator's buffers, split for borrowing
fn instances<D: Domain>(
    domain: &D,
    ids: &[u16],
    task: &D::Task,
    state: &D::State,
    scratch: &mut Vec<D::Params>,
    out: &mut Vec<D::Params>,
    cands: &mut Vec<Instance<D>>,
    caught: &mut impl FnMut(Caught),
) {
    let methods = domain.methods();
    let mut start = 0;
    // One unwinding guard for the loop (guards stop inlining); a panicking
    // method is skipped and the loop goes on.
    while start < ids.len() {
        let at = Cell::new(start);
        let kept = Cell::new(cands.len());
        let r = catch_unwind(AssertUnwindSafe(|| {
            for (k, &i) in ids.iter().enumerate().skip(start) {
                at.set(k);
                kept.set(cands.len());
                methods[i as usize].push_instances(
                    MethodId(i),
                    (task, state),
                    (scratch, out),
                    cands,
                );
            }
        }));
        match r {
            Ok(()) => break,
            Err(p) => {
                cands.truncate(kept.get());
                let m = &methods[ids[at.get()] as usize];
                caught(Caught {
                    what: format!("{} (task, pre or params)", m.name()),
                    message: message(&*p),
                });
                start = at.get() + 1;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Context, Method, Outcome, Rng, Sampled};

    #[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
    enum T {
        A(u8),
        B(u8),
        C(u8),
    }

    /// `task_class` is the variant; `split` adds a method that refines only
    /// small `A`s, which breaks that class's contract.
    struct Dom {
        methods: Vec<Method<Dom>>,
        classes: bool,
    }
    impl Domain for Dom {
        type State = ();
        type Task = T;
        type Command = ();
        type Params = u8;
        type Observation = ();
        fn methods(&self) -> &[Method<Dom>] {
            &self.methods
        }
        fn model(&self, _c: &(), _s: &mut (), _r: &mut Rng) -> Sampled {
            Sampled::success(1.0)
        }
        fn observe(&self, _s: &mut (), _o: &()) {}
        fn task_class(&self, t: &T) -> Option<u16> {
            self.classes.then_some(match t {
                T::A(_) => 0,
                T::B(_) => 1,
                T::C(_) => 2,
            })
        }
    }
    fn body(_cx: &mut dyn Context<Dom>, _t: &T, _p: &u8) -> Outcome {
        Ok(())
    }
    fn dom(classes: bool, split: bool) -> Dom {
        let mut methods = vec![
            Method::new("a", |t| matches!(t, T::A(_)), body)
                .params(|_t, _s, out| out.extend([1, 2])),
            Method::new("b", |t| matches!(t, T::B(_)), body),
            // Class C: methods of one instance each, copied out once known.
            Method::new("c1", |t| matches!(t, T::C(_)), body),
            Method::new("boom", |t| matches!(t, T::B(_)), body).params(|t, _s, out| {
                assert!(*t != T::B(9), "no");
                out.push(5);
            }),
        ];
        methods.push(Method::new("c2", |t| matches!(t, T::C(_)), body));
        if split {
            methods.push(Method::new("small_a", |t| matches!(t, T::A(x) if *x < 5), body));
            methods.push(Method::new("small_c", |t| matches!(t, T::C(x) if *x < 5), body));
        }
        Dom { methods, classes }
    }
    fn fill(e: &mut Enumerator<Dom>, d: &Dom, t: T) -> (Vec<(u16, u8)>, Vec<String>) {
        let (mut cands, mut caught) = (Vec::new(), Vec::new());
        e.fill(d, &t, &(), &mut cands, |c| caught.push(format!("{}: {}", c.what, c.message)));
        (cands.iter().map(|i| (i.method.0, i.params)).collect(), caught)
    }

    #[test]
    fn classes_give_the_same_instances_as_asking_every_method() {
        let (with, without) = (dom(true, false), dom(false, false));
        let (mut e1, mut e2) = (Enumerator::new(), Enumerator::new());
        for t in [T::A(1), T::B(1), T::C(1), T::A(7), T::B(9), T::A(1), T::C(4), T::B(9), T::B(2)] {
            for _ in 0..20 {
                assert_eq!(fill(&mut e1, &with, t), fill(&mut e2, &without, t), "{t:?}");
            }
        }
        assert_eq!(fill(&mut e1, &with, T::A(3)).0, vec![(0, 1), (0, 2)]);
        assert_eq!(fill(&mut e1, &with, T::B(3)).0, vec![(1, 0), (3, 5)]);
        assert_eq!(fill(&mut e1, &with, T::C(3)).0, vec![(2, 0), (4, 0)]);
        assert!(matches!(e1.slots[2], Slot::Fixed(..)), "{:?}", e1.slots[2]);
        assert!(matches!(e1.slots[1], Slot::Known(..)), "boom has params");
        let (cands, caught) = fill(&mut e1, &with, T::B(9));
        assert_eq!(cands, vec![(1, 0)], "the panicking method is skipped");
        assert_eq!(caught, vec!["boom (task, pre or params): no".to_string()]);
    }

    #[test]
    fn a_class_whose_tasks_different_methods_refine_is_reported_and_dropped() {
        let d = dom(true, true);
        // Class A has a method with params (its instances are asked for),
        // class C only methods of one instance (copied out once known).
        for (small, big, first, then) in [
            (T::A(1), T::A(7), vec![(0, 1), (0, 2), (5, 0)], vec![(0, 1), (0, 2)]),
            (T::C(1), T::C(7), vec![(2, 0), (4, 0), (6, 0)], vec![(2, 0), (4, 0)]),
        ] {
            let mut e = Enumerator::new();
            // The class is learnt from the small task (refined by one method more).
            assert_eq!(fill(&mut e, &d, small).0, first);
            let mut reports = Vec::new();
            for _ in 0..(2 * VERIFY_EVERY) {
                let (cands, caught) = fill(&mut e, &d, big);
                reports.extend(caught);
                if !reports.is_empty() {
                    assert_eq!(cands, then, "once found out, the class is asked");
                }
            }
            if cfg!(debug_assertions) {
                assert_eq!(reports.len(), 1, "{reports:?}");
                assert!(reports[0].contains("holds tasks that different methods refine"));
                assert_eq!(fill(&mut e, &d, big).0, then);
                assert_eq!(fill(&mut e, &d, small).0, first);
            }
        }
    }
}
