//! `Clone` with a field-wise `clone_from`, for states with `Vec` fields.
//!
//! The runner resets its working state from the record's snapshot with
//! `clone_from` once per rollout. A derived `Clone` keeps the default
//! `clone_from` (`*self = source.clone()`), which allocates every `Vec`
//! field anew and frees the old one; field-wise, each `Vec` copies into the
//! capacity it already has.

/// Implement `Clone` for a struct, listing every field, with a field-wise
/// `clone_from` (see the module doc); a field left out is a compile error.
///
/// ```
/// #[derive(Debug, PartialEq)]
/// struct State {
///     robots: Vec<u8>,
///     time: f64,
/// }
/// opmodel::clone_reusing!(State { robots, time });
///
/// let a = State { robots: vec![1, 2, 3], time: 1.5 };
/// let mut b = State { robots: Vec::with_capacity(8), time: 0.0 };
/// let before = b.robots.as_ptr();
/// b.clone_from(&a);
/// assert_eq!(b, a);
/// assert_eq!(b.robots.as_ptr(), before, "the capacity it had is reused");
/// ```
#[macro_export]
macro_rules! clone_reusing {
    ($ty:ident { $($field:ident),+ $(,)? }) => {
        impl ::core::clone::Clone for $ty {
            fn clone(&self) -> Self {
                $ty { $($field: ::core::clone::Clone::clone(&self.$field)),+ }
            }

            fn clone_from(&mut self, source: &Self) {
                $(::core::clone::Clone::clone_from(&mut self.$field, &source.$field);)+
            }
        }
    };
}
