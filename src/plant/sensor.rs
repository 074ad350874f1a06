//! The leg's sensors: what a controller reads is the state plus seeded Gaussian noise on q and
//! q̇, delayed by a whole number of communication steps. The generator's state and the delay
//! line are part of the leg's state, so an FMU state restores the same noise, and two runs
//! with one seed read the same values. The defaults (no noise, no delay) read the state exactly.

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

/// The longest delay, in communication steps.
pub const MAX_DELAY: usize = 1000;

/// One reading of the sensors.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Reading {
    pub q: Vector2<f64>,
    pub dq: Vector2<f64>,
    pub fh: Vector2<f64>,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SensorParams {
    /// standard deviation of the noise on q, rad
    pub noise_q: f64,
    /// standard deviation of the noise on q̇, rad/s
    pub noise_dq: f64,
    /// seed of the noise
    pub seed: u64,
    /// delay of every reading, communication steps
    pub delay: usize,
}

impl Default for SensorParams {
    fn default() -> Self {
        SensorParams {
            noise_q: 0.0,
            noise_dq: 0.0,
            seed: 1,
            delay: 0,
        }
    }
}

/// The sensors' running state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sensor {
    pub params: SensorParams,
    rng: SplitMix64,
    /// the last `delay + 1` readings, oldest at `head`
    line: Vec<Reading>,
    head: usize,
}

impl Sensor {
    pub fn new(params: SensorParams) -> Sensor {
        Sensor {
            params,
            rng: SplitMix64(params.seed),
            line: Vec::new(),
            head: 0,
        }
    }

    /// Start over from the state `now`: the generator from its seed, and a delay line full of
    /// this reading (the leg was at rest there before the run).
    pub fn reset(&mut self, now: Reading) -> Reading {
        self.rng = SplitMix64(self.params.seed);
        let first = self.noisy(now);
        self.line.clear();
        self.line
            .resize(self.params.delay.min(MAX_DELAY) + 1, first);
        self.head = 0;
        first
    }

    /// The delay line holds `delay + 1` readings (or none before the first reset) and its head
    /// lies inside it: what a state restored from bytes must show before it is used.
    pub fn is_consistent(&self) -> bool {
        self.line.is_empty()
            || (self.line.len() == self.params.delay.min(MAX_DELAY) + 1
                && self.head < self.line.len())
    }

    /// The reading a controller sees after the state has become `now`.
    pub fn read(&mut self, now: Reading) -> Reading {
        if !self.is_consistent() || self.line.is_empty() {
            return self.reset(now);
        }
        let fresh = self.noisy(now);
        let n = self.line.len();
        // the slot of the oldest reading takes the fresh one; the oldest is now at head + 1
        self.line[self.head] = fresh;
        self.head = (self.head + 1) % n;
        self.line[self.head]
    }

    fn noisy(&mut self, mut r: Reading) -> Reading {
        let p = self.params;
        if p.noise_q > 0.0 || p.noise_dq > 0.0 {
            for j in 0..2 {
                r.q[j] += p.noise_q * self.rng.gaussian();
                r.dq[j] += p.noise_dq * self.rng.gaussian();
            }
        }
        r
    }
}

/// SplitMix64: a small seeded generator whose whole state is one u64 (so it fits an FMU
/// state, and a seed gives the same numbers everywhere).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SplitMix64(pub u64);

impl SplitMix64 {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A uniform number in (0, 1).
    pub fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    /// A standard normal number (Box–Muller).
    pub fn gaussian(&mut self) -> f64 {
        let (u1, u2) = (self.uniform(), self.uniform());
        (-2.0 * libm::log(u1)).sqrt() * libm::cos(std::f64::consts::TAU * u2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(q: f64) -> Reading {
        Reading {
            q: Vector2::new(q, -q),
            dq: Vector2::zeros(),
            fh: Vector2::new(q, 0.0),
        }
    }

    #[test]
    fn without_noise_or_delay_it_reads_the_state() {
        let mut s = Sensor::new(SensorParams::default());
        assert_eq!(s.reset(at(0.1)), at(0.1));
        assert_eq!(s.read(at(0.2)), at(0.2));
        assert_eq!(s.read(at(0.3)), at(0.3));
    }

    #[test]
    fn an_inconsistent_delay_line_starts_over_instead_of_indexing_out_of_it() {
        let mut s = Sensor::new(SensorParams {
            delay: 2,
            ..SensorParams::default()
        });
        s.reset(at(0.0));
        assert!(s.is_consistent());
        s.head = 7;
        assert!(!s.is_consistent());
        assert_eq!(s.read(at(1.0)), at(1.0));
        assert!(s.is_consistent());
        s.params.delay = 5;
        assert!(!s.is_consistent());
    }

    #[test]
    fn a_delay_of_three_steps() {
        let mut s = Sensor::new(SensorParams {
            delay: 3,
            ..SensorParams::default()
        });
        s.reset(at(0.0));
        let seen: Vec<f64> = (1..=6).map(|k| s.read(at(k as f64)).q[0]).collect();
        assert_eq!(seen, [0.0, 0.0, 0.0, 1.0, 2.0, 3.0]);
    }

    #[test]
    fn noise_has_its_standard_deviation_and_repeats_with_its_seed() {
        let params = SensorParams {
            noise_q: 1e-4,
            noise_dq: 2e-3,
            seed: 42,
            delay: 0,
        };
        let mut s = Sensor::new(params);
        s.reset(at(0.0));
        let n = 20_000;
        let xs: Vec<Reading> = (0..n).map(|_| s.read(at(0.0))).collect();
        let sd = |f: &dyn Fn(&Reading) -> f64| {
            let m = xs.iter().map(f).sum::<f64>() / n as f64;
            (xs.iter().map(|r| (f(r) - m).powi(2)).sum::<f64>() / n as f64).sqrt()
        };
        assert!((sd(&|r| r.q[0]) / 1e-4 - 1.0).abs() < 0.03);
        assert!((sd(&|r| r.dq[1]) / 2e-3 - 1.0).abs() < 0.03);
        let mut again = Sensor::new(params);
        again.reset(at(0.0));
        assert_eq!(again.read(at(0.0)), xs[0]);
        let mut other = Sensor::new(SensorParams { seed: 43, ..params });
        other.reset(at(0.0));
        assert_ne!(other.read(at(0.0)), xs[0]);
    }
}
