//! A memo of the planner's frustum check. Within one planning call the
//! believed base poses (the places driven to) and object estimates take few
//! values, so the same check comes back thousands of times; the answer is a
//! pure function of its inputs, kept here under a 64-bit hash of them.
//!
//! The table is lock-free (one atomic word per slot, shared by the planner's
//! workers) and lossy: each key has a pair of slots, the newest
//! answer goes into the first and the one it displaces into the second (so
//! two checks that share a slot and come back in turn do not evict each
//! other for ever, as they did with one slot each), and a miss recomputes.
//! Answers never depend on what is cached, so runs stay deterministic. The
//! slots are chosen by a second hash, so a different check in them gets a
//! wrong answer only if its tag bits agree too: 62 bits for a yes-or-no
//! answer (odds of 2^-61 per such look-up, below 1e-12 for a whole
//! planning call of a few hundred thousand checks), 55 for the eight cells
//! a look covers (one word for all eight; odds of 2^-54 per look-up).

use opmodel::fxhash::FxHasher;
use std::hash::Hasher;
use std::sync::atomic::{AtomicU64, Ordering};

/// Slots in the table (a power of two): 32 KB.
const SLOTS: usize = 4096;

/// The inputs of one check, as bit patterns (the tests' keys).
#[cfg(test)]
type Key = [u64; 12];

/// The memo table.
pub(crate) struct Memo {
    slots: Box<[AtomicU64]>,
}

impl Memo {
    /// An empty table.
    pub fn new() -> Memo {
        Memo { slots: (0..SLOTS).map(|_| AtomicU64::new(0)).collect() }
    }

    /// The answer for `key`, from the table or from `compute`.
    #[cfg(test)]
    pub fn get_or(&self, key: &Key, compute: impl FnOnce() -> bool) -> bool {
        self.get_or_hashed(KeyHash::of(key).finish(), compute)
    }

    /// The answer for the key whose [`KeyHash`] finished as `h`, from the
    /// table or from `compute`.
    #[inline]
    pub fn get_or_hashed(&self, h: u64, compute: impl FnOnce() -> bool) -> bool {
        self.get_or_bits::<1>(h, || u64::from(compute())) == 1
    }

    /// An answer of `W` bits (below 16) for the key hashed to `h`, from the
    /// table or from `compute` (which must fit it in `W` bits): the other
    /// bits of the word hold the tag, so a wider answer leaves fewer tag
    /// bits (`64 - W - 1`).
    pub fn get_or_bits<const W: u32>(&self, h: u64, compute: impl FnOnce() -> u64) -> u64 {
        let answer_bits = (1u64 << W) - 1;
        // Bit W is set so that no tag is 0 (empty).
        let tag = (h & !answer_bits) | (1 << W);
        let i = pair(h);
        let (first, second) = (&self.slots[i], &self.slots[i + 1]);
        let entry = first.load(Ordering::Relaxed);
        if entry & !answer_bits == tag {
            return entry & answer_bits;
        }
        let other = second.load(Ordering::Relaxed);
        if other & !answer_bits == tag {
            return other & answer_bits;
        }
        let answer = compute() & answer_bits;
        // A race between workers may lose an entry, never mix two: each
        // word is one tag with its answer.
        second.store(entry, Ordering::Relaxed);
        first.store(tag | answer, Ordering::Relaxed);
        answer
    }
}

/// The first of the two slots of the key hashed to `h`: keys that share
/// one share both.
fn pair(h: u64) -> usize {
    (mix(h ^ SLOT_SALT) >> 52) as usize & (SLOTS - 2)
}

/// Mixed into the hash before choosing a slot, so that the slot index and
/// the tag are independent bits.
const SLOT_SALT: u64 = 0x9E37_79B9_7F4A_7C15;

/// A key's hash built word by word: FxHash over the words, then
/// SplitMix64's finaliser so that keys that differ in a few low bits spread
/// over the whole word. Checks that share their first words (one object
/// under every camera view, one table's cells) hash those words once and
/// finish a copy per check; the hash is the same as of the whole key.
#[derive(Clone, Copy, Default)]
pub(crate) struct KeyHash(FxHasher);

impl KeyHash {
    /// The hash state after `words`.
    pub fn of(words: &[u64]) -> KeyHash {
        KeyHash::default().then(words)
    }

    /// This state with `words` appended.
    #[inline]
    pub fn then(mut self, words: &[u64]) -> KeyHash {
        for &w in words {
            self.0.write_u64(w);
        }
        self
    }

    /// The finished hash.
    #[inline]
    pub fn finish(self) -> u64 {
        mix(self.0.finish())
    }
}

/// SplitMix64's finaliser (a bijection on 64-bit words).
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::Cell;

    fn hash(key: &Key) -> u64 {
        KeyHash::of(key).finish()
    }

    #[test]
    fn answers_come_back_and_a_miss_recomputes() {
        let m = Memo::new();
        let calls = Cell::new(0);
        let f = |k: u64| {
            let key: Key = [k, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11];
            m.get_or(&key, || {
                calls.set(calls.get() + 1);
                k.is_multiple_of(3)
            })
        };
        for k in 0..100 {
            assert_eq!(f(k), k % 3 == 0);
        }
        assert_eq!(calls.get(), 100);
        for k in 0..100 {
            assert_eq!(f(k), k % 3 == 0, "cached answers are the computed ones");
        }
        assert!(calls.get() < 110, "most come from the table: {}", calls.get());
        // Far more keys than slots: every answer is still right.
        for k in 0..(4 * SLOTS as u64) {
            assert_eq!(f(k), k % 3 == 0);
        }
    }

    #[test]
    fn a_key_hashed_in_parts_hashes_as_a_whole() {
        let key: Key = [3, 1, 4, 1, 5, 9, 2, 6, 5, 3, 5, 8];
        let whole = KeyHash::of(&key).finish();
        for cut in 0..=key.len() {
            assert_eq!(KeyHash::of(&key[..cut]).then(&key[cut..]).finish(), whole, "cut at {cut}");
        }
        assert_ne!(KeyHash::of(&key[..11]).then(&[9]).finish(), whole);
    }

    #[test]
    fn wide_answers_come_back_whole_beside_yes_or_no_ones() {
        let m = Memo::new();
        let wide = |k: u64| hash(&[k, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, u64::MAX]);
        let narrow = |k: u64| hash(&[k, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 0]);
        for k in 0..1000u64 {
            assert_eq!(m.get_or_bits::<8>(wide(k), || k % 251), k % 251);
            assert_eq!(m.get_or_bits::<8>(wide(k), || unreachable!("kept")), k % 251);
            assert_eq!(m.get_or_hashed(narrow(k), || k % 2 == 0), k % 2 == 0);
        }
        // Both kinds share the table: every answer is still right.
        for k in 0..1000u64 {
            assert_eq!(m.get_or_bits::<8>(wide(k), || k % 251), k % 251);
            assert_eq!(m.get_or_hashed(narrow(k), || k % 2 == 0), k % 2 == 0);
        }
    }

    #[test]
    fn two_keys_of_one_pair_both_stay() {
        // Find two keys whose slot pair is the same, then use them in turn.
        let m = Memo::new();
        let key = |k: u64| -> Key { [k, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7] };
        let of = |k: u64| pair(hash(&key(k)));
        let b = (1..100_000).find(|&k| of(k) == of(0)).expect("a pair is shared");
        let calls = std::cell::Cell::new(0);
        for _ in 0..10 {
            for k in [0, b] {
                m.get_or(&key(k), || {
                    calls.set(calls.get() + 1);
                    true
                });
            }
        }
        assert_eq!(calls.get(), 2, "each computed once");
    }

    #[test]
    fn nearby_keys_spread_over_the_slots() {
        let mut used = std::collections::HashSet::new();
        for k in 0..1000u64 {
            let key: Key = [f64::to_bits(1.0 + k as f64 * 1e-12), 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0];
            used.insert((mix(hash(&key) ^ SLOT_SALT) >> 52) as usize & (SLOTS - 1));
        }
        assert!(used.len() > 800, "{} slots for 1000 keys", used.len());
    }
}
