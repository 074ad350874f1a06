//! The way out of a safety-stop that does not depend on luck (docs/paper-flaws.md #8). By Eq 8 a stop ends
//! only when ‖q_d(t) − q‖ falls below a; if the leg stopped far from the path, the periodic q_d
//! may never come back within a. On a rising edge of the `resume` input, with sane inputs, the
//! controller
//! 1. re-anchors the trajectory's phase at the point of the path nearest the leg, and
//! 2. leads the leg there along a homing target that starts at the leg and blends into the
//!    path along sin² over D = π·d/(2·v), so the homing speed never exceeds `resume_speed` v
//!    (d the distance to the path), robot-dominant (α = 1) all the way. Learning is paused while
//!    homing, so the return does not enter the learned profile.

use crate::trajectory::Desired;
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};
use std::f64::consts::{FRAC_PI_2, PI};

/// Shortest homing, s: even a leg that stopped on the path is led back over this time.
const MIN_DURATION: f64 = 0.5;

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Homing {
    t_start: f64,
    duration: f64,
    q_start: Vector2<f64>,
}

/// The trajectory time (in [0, period)) whose q_d (`path`, Eq 56 or a table's spline) is
/// nearest `q`, by a scan of one period at 1 ms and a local refinement.
pub fn nearest_phase(path: impl Fn(f64) -> Vector2<f64>, period: f64, q: &Vector2<f64>) -> f64 {
    let n = ((period / 1e-3).round() as usize).clamp(16, 100_000);
    let dist = |tau: f64| (path(tau) - q).norm_squared();
    let mut best = (0.0, f64::INFINITY);
    for i in 0..n {
        let tau = period * i as f64 / n as f64;
        let d = dist(tau);
        if d < best.1 {
            best = (tau, d);
        }
    }
    // golden-section refinement within one grid cell either side
    let (mut lo, mut hi) = (best.0 - period / n as f64, best.0 + period / n as f64);
    let g = (5f64.sqrt() - 1.0) / 2.0;
    for _ in 0..40 {
        let (a, b) = (hi - g * (hi - lo), lo + g * (hi - lo));
        if dist(a) < dist(b) {
            hi = b;
        } else {
            lo = a;
        }
    }
    (0.5 * (lo + hi)).rem_euclid(period)
}

impl Homing {
    pub fn start(t: f64, q: &Vector2<f64>, target: &Vector2<f64>, speed: f64) -> Homing {
        let d = (target - q).norm();
        Homing {
            t_start: t,
            duration: (PI * d / (2.0 * speed)).max(MIN_DURATION),
            q_start: *q,
        }
    }

    /// The homing target at t for the path point `path`, or `None` once the path is reached.
    pub fn target(&self, t: f64, path: &Desired) -> Option<Desired> {
        let x = (t - self.t_start) / self.duration;
        if x >= 1.0 {
            return None;
        }
        let x = x.max(0.0);
        let u = x * FRAC_PI_2;
        let sigma = libm::sin(u).powi(2);
        let sigma_dot = libm::sin(2.0 * u) * FRAC_PI_2 / self.duration;
        let sigma_ddot = libm::cos(2.0 * u) * PI * PI / (2.0 * self.duration * self.duration);
        let offset = path.q - self.q_start;
        // q = q_start + (q_path − q_start)·σ, differentiated twice (a table's q̈_ref takes ddq)
        Some(Desired {
            q: self.q_start + offset * sigma,
            dq: path.dq * sigma + offset * sigma_dot,
            ddq: path.ddq * sigma + path.dq * (2.0 * sigma_dot) + offset * sigma_ddot,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trajectory::Trajectory;

    #[test]
    fn finds_the_nearest_point_of_the_path() {
        let tr = Trajectory::default();
        let q = tr.at(3.21).q + Vector2::new(0.01, 0.0);
        let tau = nearest_phase(|t| tr.at(t).q, 10.0, &q);
        assert!((tr.at(tau).q - q).norm() <= 0.01 + 1e-9);
        assert!((tau - 3.21).abs() < 0.05, "{tau}");
    }

    #[test]
    fn homing_starts_at_the_leg_ends_on_the_path_and_keeps_its_speed() {
        let tr = Trajectory::default();
        let q = Vector2::new(1.0, -0.3);
        let path0 = tr.at(0.0);
        let h = Homing::start(10.0, &q, &path0.q, 0.3);
        let first = h.target(10.0, &path0).unwrap();
        assert!((first.q - q).norm() < 1e-12);
        let d = (path0.q - q).norm();
        let mut peak: f64 = 0.0;
        let mut t = 10.0;
        while let Some(target) = h.target(t, &tr.at(t - 10.0)) {
            // the homing part of the speed, without the path's own
            let path = tr.at(t - 10.0);
            let sigma = ((target.q - q).norm_squared() / (path.q - q).norm_squared()).sqrt();
            peak = peak.max((target.dq - path.dq * sigma).norm());
            t += 1e-3;
        }
        assert!(peak <= 0.3 * (1.0 + 1e-3), "{peak}");
        assert!((t - 10.0 - PI * d / 0.6).abs() < 2e-3);
        assert!(h.target(t + 1.0, &tr.at(t)).is_none());
    }

    /// The homing target's q̇ and q̈ are the derivatives of its q and q̇ (a table's q̈_ref
    /// takes q̈ from it): central differences agree to the differences' own error.
    #[test]
    fn the_homing_targets_derivatives_are_its_own() {
        let tr = Trajectory::default();
        let q = Vector2::new(1.0, -0.3);
        let h = Homing::start(10.0, &q, &tr.at(0.0).q, 0.3);
        let at = |t: f64| h.target(t, &tr.at(t - 10.0)).unwrap();
        let dt = 1e-5;
        for k in 1..20 {
            let t = 10.0 + 0.1 * k as f64;
            let (a, b, c) = (at(t - dt), at(t), at(t + dt));
            assert!(((c.q - a.q) / (2.0 * dt) - b.dq).norm() < 1e-7, "q̇ at {t}");
            assert!(
                ((c.dq - a.dq) / (2.0 * dt) - b.ddq).norm() < 1e-6,
                "q̈ at {t}"
            );
        }
    }
}
