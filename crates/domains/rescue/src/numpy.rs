//! numpy's legacy generator (MT19937 with `numpy.random.seed(int)`) and the
//! draw of the reference's `Sense`, `numpy.random.choice(2, 50, p=[q, 1-q])[0]`.
//!
//! Why here: the reference reseeds numpy with 5000 after every successful
//! wheeled move (its cost function is called under `numpy.random.seed(5000)`),
//! so from then on its world's draws are numpy's seed-5000 stream. With the
//! reference's world rule on, our world draws exactly those numbers.

/// Mersenne Twister MT19937, as numpy's legacy `RandomState` runs it.
pub struct Mt19937 {
    state: [u32; 624],
    index: usize,
}

impl Mt19937 {
    /// The generator after `numpy.random.seed(seed)` (numpy seeds an integer
    /// with MT's `init_genrand`).
    pub fn new(seed: u32) -> Mt19937 {
        let mut state = [0u32; 624];
        state[0] = seed;
        for i in 1..624 {
            let prev = state[i - 1];
            state[i] = 1_812_433_253u32.wrapping_mul(prev ^ (prev >> 30)).wrapping_add(i as u32);
        }
        Mt19937 { state, index: 624 }
    }

    fn twist(&mut self) {
        for i in 0..624 {
            let y = (self.state[i] & 0x8000_0000) | (self.state[(i + 1) % 624] & 0x7fff_ffff);
            let mut next = self.state[(i + 397) % 624] ^ (y >> 1);
            if y & 1 != 0 {
                next ^= 0x9908_b0df;
            }
            self.state[i] = next;
        }
        self.index = 0;
    }

    /// The next 32 random bits (`genrand_int32`).
    pub fn next_u32(&mut self) -> u32 {
        if self.index >= 624 {
            self.twist();
        }
        let mut y = self.state[self.index];
        self.index += 1;
        y ^= y >> 11;
        y ^= (y << 7) & 0x9d2c_5680;
        y ^= (y << 15) & 0xefc6_0000;
        y ^= y >> 18;
        y
    }

    /// A double in [0, 1) with 53 random bits (`random_sample`).
    pub fn next_f64(&mut self) -> f64 {
        let a = (self.next_u32() >> 5) as f64;
        let b = (self.next_u32() >> 6) as f64;
        (a * 67_108_864.0 + b) / 9_007_199_254_740_992.0
    }

    /// The reference's `Sense` for a command that succeeds with chance `p`:
    /// 50 samples are drawn and the first decides (index 0, success, when
    /// it falls below the normalised cumulative weight of success).
    pub fn sense(&mut self, p: f64) -> bool {
        let threshold = p / (p + (1.0 - p));
        let first = self.next_f64();
        for _ in 1..50 {
            self.next_f64();
        }
        first < threshold
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_stream_is_mt19937s() {
        // The reference values of MT19937 seeded with init_genrand(5489).
        let mut mt = Mt19937::new(5489);
        assert_eq!(mt.next_u32(), 3_499_211_612);
        assert_eq!(mt.next_u32(), 581_869_302);
        assert_eq!(mt.next_u32(), 3_890_346_734);
    }
}
