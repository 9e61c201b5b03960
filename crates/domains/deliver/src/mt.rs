//! The two Mersenne Twister generators the reference's runs draw from,
//! reproduced so that its deterministic quirks can be reproduced too:
//!
//! - [`NumpyLegacy`]: numpy's legacy `RandomState` (`numpy.random.seed`,
//!   `random_sample`, the polar-method `normal`, and `choice(2, 50, p)` as
//!   the reference's `Sense` calls it). The reference's world draws its
//!   durations and outcomes from it, and reseeds it with 5000 after every
//!   command whose cost is a function (see `world.rs`).
//! - [`PyRandom`]: Python's `random` (`random.seed(int)`, `shuffle`). The
//!   reference shuffles the order's object lists with it, right after a
//!   `random.seed(100)` (see `methods.rs`).
//!
//! Both are the published MT19937 (Matsumoto and Nishimura); the seeding
//! and sampling follow numpy's and CPython's documented algorithms.

const N: usize = 624;
const M: usize = 397;

/// The MT19937 core.
#[derive(Clone, Debug)]
struct Mt {
    state: Box<[u32; N]>,
    index: usize,
}

impl Mt {
    /// `init_genrand`.
    fn from_u32(seed: u32) -> Mt {
        let mut state = Box::new([0u32; N]);
        state[0] = seed;
        for i in 1..N {
            let prev = state[i - 1];
            state[i] = 1_812_433_253u32.wrapping_mul(prev ^ (prev >> 30)).wrapping_add(i as u32);
        }
        Mt { state, index: N }
    }

    /// `init_by_array` (CPython's `random.seed` of an int).
    fn from_key(key: &[u32]) -> Mt {
        let mut mt = Mt::from_u32(19_650_218);
        let s = &mut mt.state;
        let (mut i, mut j) = (1usize, 0usize);
        for _ in 0..N.max(key.len()) {
            let prev = s[i - 1];
            s[i] = (s[i] ^ (prev ^ (prev >> 30)).wrapping_mul(1_664_525))
                .wrapping_add(key[j])
                .wrapping_add(j as u32);
            i += 1;
            j += 1;
            if i >= N {
                s[0] = s[N - 1];
                i = 1;
            }
            if j >= key.len() {
                j = 0;
            }
        }
        for _ in 0..N - 1 {
            let prev = s[i - 1];
            s[i] =
                (s[i] ^ (prev ^ (prev >> 30)).wrapping_mul(1_566_083_941)).wrapping_sub(i as u32);
            i += 1;
            if i >= N {
                s[0] = s[N - 1];
                i = 1;
            }
        }
        s[0] = 0x8000_0000;
        mt.index = N;
        mt
    }

    fn next_u32(&mut self) -> u32 {
        if self.index >= N {
            let s = &mut self.state;
            for k in 0..N {
                let y = (s[k] & 0x8000_0000) | (s[(k + 1) % N] & 0x7fff_ffff);
                let mut v = s[(k + M) % N] ^ (y >> 1);
                if y & 1 == 1 {
                    v ^= 0x9908_b0df;
                }
                s[k] = v;
            }
            self.index = 0;
        }
        let mut y = self.state[self.index];
        self.index += 1;
        y ^= y >> 11;
        y ^= (y << 7) & 0x9d2c_5680;
        y ^= (y << 15) & 0xefc6_0000;
        y ^ (y >> 18)
    }

    /// A double in [0, 1) from 53 random bits (numpy's and CPython's `random()`).
    fn unit(&mut self) -> f64 {
        let a = (self.next_u32() >> 5) as f64;
        let b = (self.next_u32() >> 6) as f64;
        (a * 67_108_864.0 + b) / 9_007_199_254_740_992.0
    }
}

/// numpy's legacy global generator (`numpy.random.*` before `Generator`).
#[derive(Clone, Debug)]
pub struct NumpyLegacy {
    mt: Mt,
    /// The polar method makes two normals at a time; numpy keeps the second.
    spare: Option<f64>,
}

impl NumpyLegacy {
    /// `numpy.random.seed(seed)` for an integer seed below 2^32.
    pub fn seeded(seed: u32) -> NumpyLegacy {
        NumpyLegacy { mt: Mt::from_u32(seed), spare: None }
    }

    /// `numpy.random.random_sample()`.
    pub fn random_sample(&mut self) -> f64 {
        self.mt.unit()
    }

    /// A standard normal (`legacy_gauss`, the polar method).
    pub fn gauss(&mut self) -> f64 {
        if let Some(g) = self.spare.take() {
            return g;
        }
        loop {
            let x1 = 2.0 * self.random_sample() - 1.0;
            let x2 = 2.0 * self.random_sample() - 1.0;
            let r2 = x1 * x1 + x2 * x2;
            if r2 < 1.0 && r2 != 0.0 {
                let f = (-2.0 * r2.ln() / r2).sqrt();
                self.spare = Some(f * x1);
                return f * x2;
            }
        }
    }

    /// `numpy.random.normal(mean, sd)`.
    pub fn normal(&mut self, mean: f64, sd: f64) -> f64 {
        mean + sd * self.gauss()
    }

    /// The reference's `Sense`: `numpy.random.choice(2, 50, p=[p_ok, 1 - p_ok])[0] == 0`.
    /// It draws 50 uniforms and reads the first; the cumulative sum is
    /// normalised by its last entry as numpy does.
    pub fn sense(&mut self, p_ok: f64, p_fail: f64) -> bool {
        let total = p_ok + p_fail;
        let first = self.random_sample();
        for _ in 1..50 {
            self.random_sample();
        }
        first < p_ok / total
    }
}

/// CPython's `random` module generator.
#[derive(Clone, Debug)]
pub struct PyRandom {
    mt: Mt,
}

impl PyRandom {
    /// `random.seed(seed)` for a non-negative integer below 2^32.
    pub fn seeded(seed: u32) -> PyRandom {
        PyRandom { mt: Mt::from_key(&[seed]) }
    }

    /// `random.getrandbits(k)` for 1 <= k <= 32.
    pub fn getrandbits(&mut self, k: u32) -> u32 {
        debug_assert!((1..=32).contains(&k));
        self.mt.next_u32() >> (32 - k)
    }

    /// `random._randbelow(n)` (rejection sampling on `getrandbits`), n >= 1.
    fn below(&mut self, n: usize) -> usize {
        let k = usize::BITS - n.leading_zeros();
        loop {
            let r = self.getrandbits(k) as usize;
            if r < n {
                return r;
            }
        }
    }

    /// `random.shuffle(items)` (Python 3.7).
    pub fn shuffle<T>(&mut self, items: &mut [T]) {
        for i in (1..items.len()).rev() {
            let j = self.below(i + 1);
            items.swap(i, j);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // Expected values printed by Python 3.7.16 with numpy 1.21 (see the
    // crate README, "Generators"): they pin the algorithms, not our domain.

    #[test]
    fn numpy_legacy_matches_numpy() {
        let mut r = NumpyLegacy::seeded(5000);
        assert_eq!(r.random_sample(), 0.22904786524879028);
        assert_eq!(r.random_sample(), 0.36066975872733864);
        assert_eq!(r.random_sample(), 0.727652997930021);
        let mut r = NumpyLegacy::seeded(5000);
        assert_eq!(r.gauss(), -0.6437168073629285);
        assert_eq!(r.gauss(), -1.2518204342221415);
        assert_eq!(r.gauss(), -0.563914553205778);
        let mut r = NumpyLegacy::seeded(5000);
        assert_eq!(r.normal(4.0, 1.0), 3.3562831926370715);
        let mut r = NumpyLegacy::seeded(5000);
        assert!(r.sense(0.95, 0.05));
        assert_eq!(r.random_sample(), 0.9148754272943517, "sense draws 50 uniforms");
    }

    #[test]
    fn python_random_matches_cpython() {
        let mut r = PyRandom::seeded(100);
        assert_eq!(r.getrandbits(32), 625_644_691);
        assert_eq!(r.getrandbits(32), 1_973_661_107);
        let mut r = PyRandom::seeded(100);
        let expect: [&[usize]; 5] = [
            &[0],
            &[1, 0],
            &[2, 1, 0, 4, 3],
            &[1, 0, 4, 3, 2, 5],
            &[0, 23, 20, 18, 19, 15, 9, 5, 11, 16, 21, 22, 12, 13, 4, 7, 10, 6, 1, 8, 14, 2, 3, 17],
        ];
        for e in expect {
            let mut v: Vec<usize> = (0..e.len()).collect();
            r.shuffle(&mut v);
            assert_eq!(v, e);
        }
    }
}
