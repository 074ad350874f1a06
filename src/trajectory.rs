//! The desired trajectory of Eq 56:
//! q_d1 = o1 − A1·cos(ωt), q_d2 = o2 + A2·sin(ωt), with o = (π/6, −π/3), A = (π/12, π/9),
//! ω = 0.2π rad/s (one task cycle every T = 10 s); or, in its place, one period of a table
//! interpolated by a periodic C² cubic spline ([`table`], [`spline`]).

pub mod spline;
pub mod table;

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Trajectory {
    /// o1, o2: rad
    pub offset: [f64; 2],
    /// A1, A2: rad
    pub amplitude: [f64; 2],
    /// ω: rad/s
    pub omega: f64,
}

impl Default for Trajectory {
    fn default() -> Self {
        Trajectory {
            offset: [PI / 6.0, -PI / 3.0],
            amplitude: [PI / 12.0, PI / 9.0],
            omega: 0.2 * PI,
        }
    }
}

/// q_d, q̇_d and q̈_d at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Desired {
    pub q: Vector2<f64>,
    pub dq: Vector2<f64>,
    pub ddq: Vector2<f64>,
}

impl Trajectory {
    pub fn at(&self, t: f64) -> Desired {
        let (s, c) = libm::sincos(self.omega * t);
        let [a1, a2] = self.amplitude;
        let w = self.omega;
        Desired {
            q: Vector2::new(self.offset[0] - a1 * c, self.offset[1] + a2 * s),
            dq: Vector2::new(a1 * w * s, a2 * w * c),
            ddq: Vector2::new(a1 * w * w * c, -a2 * w * w * s),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn starts_where_eq56_says() {
        let d = Trajectory::default().at(0.0);
        assert!((d.q[0] - PI / 12.0).abs() < 1e-15);
        assert!((d.q[1] + PI / 3.0).abs() < 1e-15);
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let tr = Trajectory::default();
        let (t, h) = (3.3, 1e-6);
        let dq = (tr.at(t + h).q - tr.at(t - h).q) / (2.0 * h);
        let ddq = (tr.at(t + h).dq - tr.at(t - h).dq) / (2.0 * h);
        assert!((dq - tr.at(t).dq).norm() < 1e-8);
        assert!((ddq - tr.at(t).ddq).norm() < 1e-8);
    }
}
