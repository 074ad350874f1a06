//! A periodic C² cubic spline through the rows of one period of a trajectory table: q_d, q̇_d
//! and q̈_d are continuous everywhere, across the end of the period included, and all three
//! are the spline's own (analytic) values, not differences.
//!
//! On each interval [t_i, t_{i+1}] of length h_i the spline is the cubic with the table's
//! angles y_i, y_{i+1} at its ends and second derivatives m_i, m_{i+1} there. Continuity of
//! q̇_d at every knot, the last one joined to the first, gives the cyclic tridiagonal system
//!
//!   h_{i−1}·m_{i−1} + 2(h_{i−1} + h_i)·m_i + h_i·m_{i+1}
//!       = 6·((y_{i+1} − y_i)/h_i − (y_i − y_{i−1})/h_{i−1}),   indices mod n,
//!
//! strictly diagonally dominant, so it has one solution; it is solved once per joint by the
//! Thomas algorithm with the Sherman–Morrison correction for its two corners.

use super::Desired;
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

/// One knot: its time, the angles there and the spline's second derivatives there.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Knot {
    /// s
    pub t: f64,
    /// q_d, rad
    pub q: [f64; 2],
    /// q̈_d, rad/s²
    pub m: [f64; 2],
}

/// The spline: knots t_0 = 0 < t_1 < … < t_n = T, the last one the first again (its angles
/// and second derivatives are the first knot's).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PeriodicSpline {
    knots: Vec<Knot>,
}

/// The fewest knots a spline has (the table's rows, the closing one included).
pub const MIN_KNOTS: usize = 8;

/// Where a joint's value or speed is largest or smallest on the spline.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Extreme {
    /// the value, rad or rad/s
    pub value: f64,
    /// when, s (within the period)
    pub t: f64,
    /// the interval [t_i, t_{i+1}] it lies in (a knot is the start of its interval)
    pub interval: usize,
    /// true when it lies on knot `interval` itself, not between two knots
    pub at_knot: bool,
}

/// x of the tridiagonal system with sub-diagonal `a` (a[0] unused), diagonal `b` and
/// super-diagonal `c` (c[n−1] unused): the Thomas algorithm.
fn tridiagonal(a: &[f64], b: &[f64], c: &[f64], r: &[f64]) -> Vec<f64> {
    let n = b.len();
    let mut cp = vec![0.0; n];
    let mut x = vec![0.0; n];
    let mut den = b[0];
    x[0] = r[0] / den;
    for i in 1..n {
        cp[i - 1] = c[i - 1] / den;
        den = b[i] - a[i] * cp[i - 1];
        x[i] = (r[i] - a[i] * x[i - 1]) / den;
    }
    for i in (0..n - 1).rev() {
        x[i] -= cp[i] * x[i + 1];
    }
    x
}

/// x of the cyclic tridiagonal system: the tridiagonal one plus `alpha` in the last row's first
/// column and `beta` in the first row's last column (Sherman–Morrison; n ≥ 3).
fn cyclic(a: &[f64], b: &[f64], c: &[f64], alpha: f64, beta: f64, r: &[f64]) -> Vec<f64> {
    let n = b.len();
    let gamma = -b[0];
    let mut bb = b.to_vec();
    bb[0] = b[0] - gamma;
    bb[n - 1] = b[n - 1] - alpha * beta / gamma;
    let mut x = tridiagonal(a, &bb, c, r);
    let mut u = vec![0.0; n];
    u[0] = gamma;
    u[n - 1] = alpha;
    let z = tridiagonal(a, &bb, c, &u);
    let fact = (x[0] + beta * x[n - 1] / gamma) / (1.0 + z[0] + beta * z[n - 1] / gamma);
    for (xi, zi) in x.iter_mut().zip(&z) {
        *xi -= fact * zi;
    }
    x
}

/// The real roots of A·x² + B·x + C in the open interval (0, 1).
fn roots_in_unit(a: f64, b: f64, c: f64) -> impl Iterator<Item = f64> {
    let scale = a.abs().max(b.abs()).max(c.abs());
    let mut out = [f64::NAN; 2];
    if scale > 0.0 {
        if a.abs() <= 1e-12 * scale {
            if b != 0.0 {
                out[0] = -c / b;
            }
        } else {
            let disc = b * b - 4.0 * a * c;
            if disc >= 0.0 {
                let q = -0.5 * (b + b.signum() * disc.sqrt());
                out[0] = q / a;
                if q != 0.0 {
                    out[1] = c / q;
                }
            }
        }
    }
    out.into_iter().filter(|x| *x > 0.0 && *x < 1.0)
}

impl PeriodicSpline {
    /// The spline through the knots `(t[i], q[i])`, where `t` rises strictly from `t[0] = 0`
    /// to the period `t[n]`, and `q[n]` is taken to be `q[0]` (the period closes). `None` when
    /// there are fewer than [`MIN_KNOTS`] knots or the solution is not finite (knots too close
    /// for f64).
    pub fn through(t: &[f64], q: &[[f64; 2]]) -> Option<PeriodicSpline> {
        let count = t.len();
        if count < MIN_KNOTS || q.len() != count {
            return None;
        }
        let n = count - 1; // intervals, and unknowns m_0 … m_{n−1}
        let h: Vec<f64> = (0..n).map(|i| t[i + 1] - t[i]).collect();
        if h.iter().any(|v| !(*v > 0.0 && v.is_finite())) || t[0] != 0.0 {
            return None;
        }
        let y = |j: usize, i: usize| q[i % n][j];
        let prev = |i: usize| (i + n - 1) % n;
        let a: Vec<f64> = (0..n).map(|i| h[prev(i)]).collect();
        let b: Vec<f64> = (0..n).map(|i| 2.0 * (h[prev(i)] + h[i])).collect();
        let c: Vec<f64> = h.clone();
        let mut m = [Vec::new(), Vec::new()];
        for (j, mj) in m.iter_mut().enumerate() {
            let r: Vec<f64> = (0..n)
                .map(|i| {
                    let p = prev(i);
                    6.0 * ((y(j, i + 1) - y(j, i)) / h[i] - (y(j, i) - y(j, p)) / h[p])
                })
                .collect();
            *mj = cyclic(&a, &b, &c, h[n - 1], h[n - 1], &r);
        }
        let knots: Vec<Knot> = (0..=n)
            .map(|i| Knot {
                t: t[i],
                q: [y(0, i), y(1, i)],
                m: [m[0][i % n], m[1][i % n]],
            })
            .collect();
        let s = PeriodicSpline { knots };
        s.well_formed().ok().map(|()| s)
    }

    /// Is this a spline [`PeriodicSpline::through`] could have made (a state restored from
    /// bytes must be, before anything evaluates it)? The reason when not.
    pub fn well_formed(&self) -> Result<(), String> {
        let k = &self.knots;
        if k.len() < MIN_KNOTS {
            return Err(format!(
                "a trajectory spline has {} knots, fewer than {MIN_KNOTS}",
                k.len()
            ));
        }
        let finite = |x: &Knot| x.t.is_finite() && x.q.iter().chain(&x.m).all(|v| v.is_finite());
        // finite first, so that the comparisons below mean what they say
        if let Some(i) = k.iter().position(|x| !finite(x)) {
            return Err(format!("trajectory spline knot {i} is not finite"));
        }
        if k[0].t != 0.0 {
            return Err(format!(
                "the trajectory spline starts at {} s, not 0",
                k[0].t
            ));
        }
        if let Some(i) = k.windows(2).position(|w| w[1].t <= w[0].t) {
            return Err(format!(
                "trajectory spline knot {} does not follow knot {i} in time",
                i + 1
            ));
        }
        let (first, last) = (k[0], k[k.len() - 1]);
        if first.q != last.q || first.m != last.m {
            return Err("the trajectory spline's last knot is not its first".into());
        }
        Ok(())
    }

    /// The period T (the last knot's time), s.
    pub fn period(&self) -> f64 {
        self.knots[self.knots.len() - 1].t
    }

    /// The knots, the closing one included.
    pub fn knots(&self) -> &[Knot] {
        &self.knots
    }

    /// The interval [t_i, t_{i+1}] that holds τ ∈ [0, T].
    fn interval(&self, tau: f64) -> usize {
        let last = self.knots.len() - 2;
        self.knots
            .partition_point(|k| k.t <= tau)
            .saturating_sub(1)
            .min(last)
    }

    /// (q, q̇, q̈) of joint j on interval i at the fraction x ∈ [0, 1] of it.
    fn eval(&self, i: usize, x: f64, j: usize) -> (f64, f64, f64) {
        let (k0, k1) = (&self.knots[i], &self.knots[i + 1]);
        let h = k1.t - k0.t;
        let (b, a) = (x, 1.0 - x);
        let (y0, y1, m0, m1) = (k0.q[j], k1.q[j], k0.m[j], k1.m[j]);
        let q = a * y0 + b * y1 + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * (h * h / 6.0);
        let dq = (y1 - y0) / h + ((1.0 - 3.0 * a * a) * m0 + (3.0 * b * b - 1.0) * m1) * (h / 6.0);
        let ddq = a * m0 + b * m1;
        (q, dq, ddq)
    }

    /// q_d, q̇_d and q̈_d at time t, the spline repeated with its period.
    pub fn at(&self, t: f64) -> Desired {
        let tau = t.rem_euclid(self.period());
        let i = self.interval(tau);
        let (t0, t1) = (self.knots[i].t, self.knots[i + 1].t);
        let x = ((tau - t0) / (t1 - t0)).clamp(0.0, 1.0);
        let (q1, dq1, ddq1) = self.eval(i, x, 0);
        let (q2, dq2, ddq2) = self.eval(i, x, 1);
        Desired {
            q: Vector2::new(q1, q2),
            dq: Vector2::new(dq1, dq2),
            ddq: Vector2::new(ddq1, ddq2),
        }
    }

    fn extreme(&self, i: usize, x: f64, value: f64, best: &mut Option<Extreme>, larger: bool) {
        let better = match best {
            None => true,
            Some(b) if larger => value > b.value,
            Some(b) => value < b.value,
        };
        if better {
            let (t0, t1) = (self.knots[i].t, self.knots[i + 1].t);
            *best = Some(Extreme {
                value,
                t: t0 + x * (t1 - t0),
                interval: i,
                at_knot: x == 0.0,
            });
        }
    }

    /// The smallest and largest q_d of joint j over the period, between the knots included
    /// (a cubic can overshoot its knots): exactly, at the knots and where q̇_d = 0.
    pub fn range(&self, j: usize) -> (Extreme, Extreme) {
        let (mut lo, mut hi) = (None, None);
        for i in 0..self.knots.len() - 1 {
            let (k0, k1) = (&self.knots[i], &self.knots[i + 1]);
            let h = k1.t - k0.t;
            let (m0, m1) = (k0.m[j], k1.m[j]);
            // q̇_d on the interval as A·x² + B·x + C
            let qa = 0.5 * h * (m1 - m0);
            let qb = h * m0;
            let qc = (k1.q[j] - k0.q[j]) / h - h * (2.0 * m0 + m1) / 6.0;
            for x in std::iter::once(0.0).chain(roots_in_unit(qa, qb, qc)) {
                let v = self.eval(i, x, j).0;
                self.extreme(i, x, v, &mut lo, false);
                self.extreme(i, x, v, &mut hi, true);
            }
        }
        (
            lo.expect("a spline has intervals"),
            hi.expect("a spline has intervals"),
        )
    }

    /// The largest |q̇_d| of joint j over the period: exactly, at the knots and where q̈_d = 0.
    pub fn peak_speed(&self, j: usize) -> Extreme {
        let mut best = None;
        for i in 0..self.knots.len() - 1 {
            let (m0, m1) = (self.knots[i].m[j], self.knots[i + 1].m[j]);
            // where q̈_d = 0 inside the interval, if it changes sign there
            let inside = (m0 != m1)
                .then(|| m0 / (m0 - m1))
                .filter(|x| *x > 0.0 && *x < 1.0);
            for x in std::iter::once(0.0).chain(inside) {
                let v = self.eval(i, x, j).1.abs();
                self.extreme(i, x, v, &mut best, true);
            }
        }
        best.expect("a spline has intervals")
    }

    /// The same path run at period `period`: every knot's time scaled by period/T (the last
    /// one set to `period` exactly) and the second derivatives by (T/period)².
    pub fn time_scaled(&self, period: f64) -> PeriodicSpline {
        let own = self.period();
        if period == own {
            return self.clone();
        }
        let k = period / own;
        let n = self.knots.len() - 1;
        let knots = self
            .knots
            .iter()
            .enumerate()
            .map(|(i, x)| Knot {
                t: if i == n { period } else { x.t * k },
                q: x.q,
                m: x.m.map(|m| m / (k * k)),
            })
            .collect();
        PeriodicSpline { knots }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trajectory::Trajectory;

    fn eq56_spline(step: f64) -> PeriodicSpline {
        let tr = Trajectory::default();
        let n = (10.0 / step).round() as usize;
        let t: Vec<f64> = (0..=n).map(|i| i as f64 * step).collect();
        let q: Vec<[f64; 2]> = t
            .iter()
            .map(|&t| {
                let d = tr.at(t);
                [d.q[0], d.q[1]]
            })
            .collect();
        PeriodicSpline::through(&t, &q).unwrap()
    }

    #[test]
    fn eq56_sampled_is_eq56_with_its_derivatives() {
        let tr = Trajectory::default();
        let s = eq56_spline(0.1);
        let mut worst = [0.0f64; 3];
        for k in 0..100_000 {
            let t = k as f64 * 1e-4 - 3.0; // negative times too: the spline repeats
            let (a, b) = (s.at(t), tr.at(t));
            worst[0] = worst[0].max((a.q - b.q).amax());
            worst[1] = worst[1].max((a.dq - b.dq).amax());
            worst[2] = worst[2].max((a.ddq - b.ddq).amax());
        }
        // interpolation errors of a cubic spline at h = 0.1 s: h⁴, h³, h² times the
        // derivatives of Eq 56 (A·ω^k, ω = 0.63 1/s)
        assert!(worst[0] < 1e-6, "{worst:?}");
        assert!(worst[1] < 1e-5, "{worst:?}");
        assert!(worst[2] < 1e-4, "{worst:?}");
    }

    #[test]
    fn q_dot_and_q_ddot_are_continuous_across_the_knots_and_the_period() {
        // an uneven table: knots at irregular times, angles that are no sinusoid
        let t = [0.0, 0.7, 1.1, 2.5, 3.0, 3.2, 4.9, 6.0, 7.5];
        let q: Vec<[f64; 2]> = t
            .iter()
            .enumerate()
            .map(|(i, &t)| {
                [
                    0.6 + 0.1 * (i as f64).sin() + 0.01 * t,
                    -1.0 - 0.2 * (i % 3) as f64,
                ]
            })
            .collect();
        let mut q = q;
        q[8] = q[0];
        let s = PeriodicSpline::through(&t, &q).unwrap();
        let e = 1e-9;
        for (i, &tk) in t.iter().enumerate() {
            let (l, r) = (s.at(tk - e), s.at(tk + e));
            assert!((l.q - r.q).amax() < 1e-7, "q at knot {i}");
            assert!((l.dq - r.dq).amax() < 1e-6, "q' at knot {i}");
            assert!((l.ddq - r.ddq).amax() < 1e-6, "q'' at knot {i}");
            let at = s.at(tk);
            let want = q[i % 8];
            assert!((at.q[0] - want[0]).abs() < 1e-12 && (at.q[1] - want[1]).abs() < 1e-12);
        }
        // and the derivatives are the derivatives
        let h = 1e-6;
        for tk in [0.3, 1.9, 5.5, 7.4999] {
            let num_dq = (s.at(tk + h).q - s.at(tk - h).q) / (2.0 * h);
            let num_ddq = (s.at(tk + h).dq - s.at(tk - h).dq) / (2.0 * h);
            assert!((num_dq - s.at(tk).dq).amax() < 1e-6);
            assert!((num_ddq - s.at(tk).ddq).amax() < 1e-5);
        }
    }

    #[test]
    fn range_and_peak_speed_are_exact_between_the_knots() {
        let t = [0.0, 1.0, 1.5, 2.0, 4.0, 4.2, 6.0, 8.0];
        let mut q: Vec<[f64; 2]> = vec![
            [0.0, -1.0],
            [0.5, -1.2],
            [0.55, -0.8],
            [0.2, -1.5],
            [0.1, -1.1],
            [-0.2, -1.0],
            [0.3, -0.9],
            [0.0, 0.0],
        ];
        q[7] = q[0];
        let s = PeriodicSpline::through(&t, &q).unwrap();
        for j in 0..2 {
            let (lo, hi) = s.range(j);
            let peak = s.peak_speed(j);
            let (mut dlo, mut dhi, mut dpeak) = (f64::INFINITY, f64::NEG_INFINITY, 0.0f64);
            for k in 0..=800_000 {
                let d = s.at(k as f64 * 1e-5);
                dlo = dlo.min(d.q[j]);
                dhi = dhi.max(d.q[j]);
                dpeak = dpeak.max(d.dq[j].abs());
            }
            assert!(
                lo.value <= dlo + 1e-12 && lo.value > dlo - 1e-9,
                "{lo:?} {dlo}"
            );
            assert!(
                hi.value >= dhi - 1e-12 && hi.value < dhi + 1e-9,
                "{hi:?} {dhi}"
            );
            assert!(peak.value >= dpeak - 1e-12 && peak.value < dpeak + 1e-8);
            assert!((s.at(hi.t).q[j] - hi.value).abs() < 1e-12);
        }
        // the knots alone understate the range: the cubic overshoots the table
        let (_, hi) = s.range(0);
        assert!(hi.value > 0.55 && !hi.at_knot, "{hi:?}");
    }

    #[test]
    fn time_scaling_keeps_the_path_and_scales_its_speed() {
        let s = eq56_spline(0.05);
        let slow = s.time_scaled(25.0);
        assert_eq!(slow.period(), 25.0);
        for tau in [0.0, 1.3, 4.0, 9.99] {
            let (a, b) = (s.at(tau), slow.at(tau * 2.5));
            assert!((a.q - b.q).amax() < 1e-12);
            assert!((a.dq / 2.5 - b.dq).amax() < 1e-12);
            assert!((a.ddq / 6.25 - b.ddq).amax() < 1e-12);
        }
        assert!((slow.peak_speed(1).value * 2.5 - s.peak_speed(1).value).abs() < 1e-12);
        assert_eq!(s.time_scaled(10.0), s);
    }

    #[test]
    fn a_spline_that_is_not_one_is_refused() {
        let t = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        assert!(
            PeriodicSpline::through(&t, &[[0.0; 2]; 7]).is_none(),
            "7 knots"
        );
        let t8 = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 6.0];
        assert!(PeriodicSpline::through(&t8, &[[0.0; 2]; 8]).is_none());
        let mut s = eq56_spline(1.0);
        assert!(s.well_formed().is_ok());
        s.knots[3].t = s.knots[2].t;
        assert!(s.well_formed().unwrap_err().contains("knot 3"));
        let mut s = eq56_spline(1.0);
        s.knots[4].m[1] = f64::NAN;
        assert!(s.well_formed().is_err());
        let mut s = eq56_spline(1.0);
        s.knots.last_mut().unwrap().q[0] += 1e-3;
        assert!(s.well_formed().is_err());
        s.knots.truncate(3);
        assert!(s.well_formed().is_err());
    }
}
