//! Periodic impedance learning (Eq 16–17, values of Eq 58): K(t), D(t) and τ_c(t) learn from
//! their own values one period earlier, at a rate set by the iterative learning factor γ_j.
//!
//! Eq 16 is implicit in K(t): K(t) − K(t−T) = Q_K(s·eᵀ − (1+γ_j)·K(t)). Solved for K(t):
//! K(t) = (I + (1+γ_j)·Q_K)⁻¹·(K(t−T) + Q_K·s·eᵀ), and likewise for D and τ_c.
//!
//! Storage of K(t−T) (the paper is silent): one slot per controller sample of the period,
//! indexed by the phase of t within its cycle, sized once from the task period in force (T, or
//! a trajectory table's) and t_s; a new period (a new run) starts a new memory. Slots keep their
//! value outside robot-dominant mode, so the learned profile survives a patient-dominant
//! stretch. In the first cycle K = D = 0 and τ_c = 0 (under Eq 17).

use super::params::Params;
use crate::dynamics::solve2;
use nalgebra::{Matrix2, Vector2};
use serde::{Deserialize, Serialize};

/// ζ of Eq 17/58 for an evaluation r_ort.
pub fn zeta_step(r_ort: f64, p: &Params) -> f64 {
    let m = r_ort.abs();
    if m > p.r_ort_max {
        p.zeta_down
    } else if m < p.r_ort_min {
        p.zeta_up
    } else {
        0.0
    }
}

/// γ_j = (1 + ζ)(1 + γ_{j−1}) − 1 (Eq 17), kept inside (−1, 1) as the text under Eq 17
/// states (docs/paper-flaws.md #1): unclamped, ζ = 0.3 leaves the range after three cycles.
pub fn next_gamma(gamma_prev: f64, r_ort: f64, p: &Params) -> f64 {
    let g = (1.0 + zeta_step(r_ort, p)) * (1.0 + gamma_prev) - 1.0;
    let lim = 1.0 - p.gamma_margin;
    g.clamp(-lim, lim)
}

/// The learned terms at one phase of the period.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Learned {
    pub k: Matrix2<f64>,
    pub d: Matrix2<f64>,
    pub tau_c: Vector2<f64>,
}

/// The learning rates of one cycle: Q_K, Q_D, Q_τ times the loop's factor `scale`, and the
/// inverses (I + (1+γ)·Q)⁻¹.
///
/// Within a sample, Eq 16 gives τ_c(t) = (I + (1+γ)Q_τ)⁻¹·(τ_c(t−T) + Q_τ·s): a feedback on s
/// of gain (I + (1+γ)Q_τ)⁻¹·Q_τ, which tends to Q_τ = 30 N·m·s/rad as γ tends to −1, on top
/// of L. A slow loop cannot take that gain, any more than a large L (loop_gains.rs), so the
/// rates scale with L's bound.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Rates {
    k: Matrix2<f64>,
    d: Matrix2<f64>,
    tau_c: Matrix2<f64>,
    q_k: Matrix2<f64>,
    q_d: Matrix2<f64>,
    q_tc: Matrix2<f64>,
    scale: f64,
}

fn inv_plus(q: &Matrix2<f64>, gamma: f64) -> Matrix2<f64> {
    let m = Matrix2::identity() + q * (1.0 + gamma);
    // I + (1+γ)Q is positive definite for γ > −1 and Q positive definite.
    let c0 = solve2(&m, &Vector2::new(1.0, 0.0));
    let c1 = solve2(&m, &Vector2::new(0.0, 1.0));
    Matrix2::from_columns(&[c0, c1])
}

impl Rates {
    /// The rates for γ_j, with every Q times `scale` (1: the paper's).
    pub fn new(gamma: f64, p: &Params, scale: f64) -> Rates {
        let (q_k, q_d, q_tc) = (p.q_k * scale, p.q_d * scale, p.q_tc * scale);
        Rates {
            k: inv_plus(&q_k, gamma),
            d: inv_plus(&q_d, gamma),
            tau_c: inv_plus(&q_tc, gamma),
            q_k,
            q_d,
            q_tc,
            scale,
        }
    }

    /// The loop's factor on the rates.
    pub fn scale(&self) -> f64 {
        self.scale
    }
}

/// One update of Eq 16 from the value one period earlier. `ed` is e (Eq 16) or ė (the
/// consistent gradient, docs/paper-flaws.md #4) for D's update.
pub fn update(
    prev: &Learned,
    rates: &Rates,
    s: &Vector2<f64>,
    e: &Vector2<f64>,
    ed: &Vector2<f64>,
) -> Learned {
    Learned {
        k: rates.k * (prev.k + rates.q_k * s * e.transpose()),
        d: rates.d * (prev.d + rates.q_d * s * ed.transpose()),
        tau_c: rates.tau_c * (prev.tau_c + rates.q_tc * s),
    }
}

/// K(t−T), D(t−T), τ_c(t−T) for every sample of one period.
#[derive(Debug, PartialEq, Default, Serialize, Deserialize)]
pub struct LearningBuffer {
    slots: Vec<Learned>,
    sample_time: f64,
}

// By hand for `clone_from`, which copies into the slots' own allocation: an FMU state saved
// into or restored from an in-memory copy then allocates nothing (the derived one allocates).
impl Clone for LearningBuffer {
    fn clone(&self) -> Self {
        LearningBuffer {
            slots: self.slots.clone(),
            sample_time: self.sample_time,
        }
    }

    fn clone_from(&mut self, source: &Self) {
        self.slots.clone_from(&source.slots);
        self.sample_time = source.sample_time;
    }
}

/// The slots of one task period of `period` at `sample_time`: one per sample.
pub fn samples(period: f64, sample_time: f64) -> usize {
    (period / sample_time).round() as usize
}

impl LearningBuffer {
    /// The buffer of one task period (the period in force: T, or a table trajectory's).
    pub fn new(period: f64, sample_time: f64) -> LearningBuffer {
        LearningBuffer {
            slots: vec![Learned::default(); samples(period, sample_time)],
            sample_time,
        }
    }

    /// `LearningBuffer::new(period, sample_time)` in this buffer's allocation, grown or
    /// shrunk to fit.
    pub fn reset(mut self, period: f64, sample_time: f64) -> LearningBuffer {
        let n = samples(period, sample_time);
        self.slots.clear();
        self.slots.resize(n, Learned::default());
        self.slots.shrink_to(n);
        self.sample_time = sample_time;
        self
    }

    /// How many slots (samples of the period) it has.
    pub fn len(&self) -> usize {
        self.slots.len()
    }

    pub fn is_empty(&self) -> bool {
        self.slots.is_empty()
    }

    /// Slot of a phase in [0, T).
    pub fn index(&self, phase: f64) -> Option<usize> {
        if self.slots.is_empty() {
            return None;
        }
        // `as usize` truncates toward zero and saturates (NaN and anything below 1 to 0),
        // which is floor(·).max(0) as usize for every value, without floor's library call
        let i = (phase / self.sample_time + 1e-6) as usize;
        Some(i.min(self.slots.len() - 1))
    }

    pub fn get(&self, idx: Option<usize>) -> Learned {
        idx.map(|i| self.slots[i]).unwrap_or_default()
    }

    pub fn set(&mut self, idx: Option<usize>, value: Learned) {
        if let Some(i) = idx {
            self.slots[i] = value;
        }
    }

    pub fn bytes(&self) -> usize {
        self.slots.capacity() * std::mem::size_of::<Learned>()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The slot of a phase is floor(phase/t_s + 1e-6), at least 0, within the buffer: at the
    /// edges and beyond them, and for phases that are not numbers.
    #[test]
    fn slot_is_the_floor_of_the_phase() {
        let b = LearningBuffer::new(10.0, 1e-3);
        let last = b.slots.len() - 1;
        for (phase, slot) in [
            (0.0, 0),
            (-0.0, 0),
            (-0.5e-3, 0),
            (-5.0, 0),
            (0.999e-3, 0),
            (1e-3, 1),
            (2.5e-3, 2),
            (9.999, 9999),
            (10.0, last),
            (1e300, last),
            (f64::INFINITY, last),
            (f64::NEG_INFINITY, 0),
            (f64::NAN, 0),
        ] {
            let v = phase / 1e-3 + 1e-6;
            let by_floor = (v.floor().max(0.0) as usize).min(last);
            assert_eq!(b.index(phase), Some(by_floor), "phase {phase}");
            assert_eq!(b.index(phase), Some(slot), "phase {phase}");
        }
    }

    #[test]
    fn gamma_stays_inside_its_range() {
        let p = Params::default();
        let mut g = 0.0;
        for _ in 0..30 {
            g = next_gamma(g, 0.0, &p);
            assert!(g < 1.0 && g > -1.0);
        }
        assert!((g - 0.95).abs() < 1e-12);
        for _ in 0..30 {
            g = next_gamma(g, 2.0, &p);
            assert!(g < 1.0 && g > -1.0);
        }
        assert!(next_gamma(0.0, 0.3, &p) == 0.0);
        assert!((next_gamma(0.0, -0.7, &p) + 0.3).abs() < 1e-15);
    }

    #[test]
    fn one_update_of_eq16_by_hand() {
        // Q_K = 50 I, γ = 0: K = (K_prev + 50·s·eᵀ)/51.
        let p = Params::default();
        let rates = Rates::new(0.0, &p, 1.0);
        let prev = Learned {
            k: Matrix2::new(0.51, 0.0, 0.0, 1.02),
            d: Matrix2::zeros(),
            tau_c: Vector2::new(3.1, 0.0),
        };
        let s = Vector2::new(0.1, -0.2);
        let e = Vector2::new(0.02, 0.01);
        let next = update(&prev, &rates, &s, &e, &e);
        // s·eᵀ = [[0.002, 0.001], [-0.004, -0.002]]
        let k_expect = Matrix2::new(0.51 + 0.1, 0.05, -0.2, 1.02 - 0.1) / 51.0;
        assert!((next.k - k_expect).norm() < 1e-15);
        // Q_D = 10 I: D = 10·s·eᵀ/11
        let d_expect = Matrix2::new(0.02, 0.01, -0.04, -0.02) / 11.0;
        assert!((next.d - d_expect).norm() < 1e-15);
        // Q_τc = 30 I: τ_c = (τ_prev + 30 s)/31 = (3.1 + 3, −6)/31
        assert!((next.tau_c - Vector2::new(6.1, -6.0) / 31.0).norm() < 1e-15);
        // and the solved form satisfies the implicit Eq 16
        let lhs = next.k - prev.k;
        let rhs = p.q_k * (s * e.transpose() - next.k);
        assert!((lhs - rhs).norm() < 1e-14);
    }

    #[test]
    fn a_reset_buffer_is_a_new_one_in_the_old_allocation() {
        let p = Params::default();
        let new = |period: f64| LearningBuffer::new(period, p.sample_time);
        let mut b = new(p.period);
        b.set(
            Some(7),
            Learned {
                k: Matrix2::identity(),
                ..Learned::default()
            },
        );
        let at = b.slots.as_ptr();
        let b = b.reset(p.period, p.sample_time);
        assert_eq!(b, new(p.period));
        assert_eq!(b.slots.as_ptr(), at, "same allocation");
        for period in [20.0, 5.0, 13.0] {
            let b = b.clone().reset(period, p.sample_time);
            assert_eq!(b, new(period));
            assert_eq!(b.bytes(), new(period).bytes(), "T = {period}");
            assert_eq!(b.len(), (period * 1000.0) as usize);
        }
        assert_eq!(
            LearningBuffer::default().reset(13.0, p.sample_time),
            new(13.0)
        );
    }

    #[test]
    fn buffer_is_sized_from_period_and_sample_time() {
        let p = Params::default();
        let b = LearningBuffer::new(p.period, p.sample_time);
        assert_eq!(b.index(0.0), Some(0));
        assert_eq!(b.index(9.9995), Some(9999));
        assert_eq!(b.index(0.0030000000001), Some(3));
        assert_eq!(b.index(0.0029999999), Some(3));
        assert_eq!(b.bytes(), 10_000 * 80);
    }
}
