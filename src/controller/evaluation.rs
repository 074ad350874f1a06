//! The per-cycle interaction-force evaluation of Eq 4–5: the mean over one task period of the
//! force along (r_par) and across (r_ort) the desired end-point velocity.
//!
//! docs/paper-flaws.md #5: r_j is the mean over the cycle that just ended (t_{j−1}..t_j with t_j the start
//! of cycle j); r_1 comes from Table 1. Each sample's force is held over its step (the
//! controller samples its inputs), so the integral is the exact sum of F·h.

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

/// Unit vectors along and across the desired end-point velocity ẋ_d (Eq 4–5), or `None` where
/// ẋ_d vanishes and the directions are undefined (that sample then adds nothing).
pub fn path_directions(xd_dot: &Vector2<f64>) -> Option<(Vector2<f64>, Vector2<f64>)> {
    let n = xd_dot.norm();
    if n < 1e-12 || !n.is_finite() {
        return None;
    }
    let along = xd_dot / n;
    Some((along, Vector2::new(-along[1], along[0])))
}

#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct CycleIntegral {
    par: f64,
    ort: f64,
}

impl CycleIntegral {
    /// Add F_h held over a step of length h.
    pub fn add(&mut self, fh: &Vector2<f64>, xd_dot: &Vector2<f64>, h: f64) {
        if let Some((along, across)) = path_directions(xd_dot) {
            self.par += fh.dot(&along) * h;
            self.ort += fh.dot(&across) * h;
        }
    }

    /// (r_par, r_ort) = (1/T)·∫F dt, and a fresh integral for the next cycle.
    pub fn finish(&mut self, period: f64) -> (f64, f64) {
        let r = (self.par / period, self.ort / period);
        *self = CycleIntegral::default();
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_force_along_and_across_the_path() {
        let mut c = CycleIntegral::default();
        let xd = Vector2::new(0.0, 2.0); // moving up: along = +y, across = −x
        for _ in 0..1000 {
            c.add(&Vector2::new(-3.0, 1.5), &xd, 0.01);
        }
        let (par, ort) = c.finish(10.0);
        assert!((par - 1.5).abs() < 1e-12);
        assert!((ort - 3.0).abs() < 1e-12);
        assert_eq!(c.finish(10.0), (0.0, 0.0));
    }

    #[test]
    fn a_standing_target_adds_nothing() {
        let mut c = CycleIntegral::default();
        c.add(&Vector2::new(5.0, 5.0), &Vector2::zeros(), 1.0);
        assert_eq!(c.finish(1.0), (0.0, 0.0));
    }
}
