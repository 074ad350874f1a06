//! The 2-DOF leg of Eq 55: inertia M(q), Coriolis C(q, q̇), gravity G(q), the end-point
//! kinematics and its Jacobian. One implementation, used by the controller's reference term
//! (Eq 3) and by the plant, so that a model mismatch is never an accident of duplicated code.
//!
//! Angles are measured from the horizontal (q1) and relative to the thigh (q2), consistent
//! with G in Eq 55: x = l1·cos q1 + l2·cos(q1+q2), y = l1·sin q1 + l2·sin(q1+q2).

use nalgebra::{Matrix2, Vector2};
use serde::{Deserialize, Serialize};

/// Masses, lengths and gravity of the leg (Table 1, right column).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Robot {
    /// thigh mass, kg
    pub m1: f64,
    /// calf mass, kg
    pub m2: f64,
    /// thigh length, m
    pub l1: f64,
    /// calf length, m
    pub l2: f64,
    /// hip to thigh centre of mass, m
    pub lc1: f64,
    /// knee to calf centre of mass, m
    pub lc2: f64,
    /// gravity, m/s²
    pub g: f64,
    /// thigh inertia about its centre of mass, kg·m² (Eq 55 takes point masses: 0)
    pub i1c: f64,
    /// calf inertia about its centre of mass, kg·m² (Eq 55: 0)
    pub i2c: f64,
}

impl Default for Robot {
    fn default() -> Self {
        Robot {
            m1: 8.0,
            m2: 8.0,
            l1: 0.5,
            l2: 0.6,
            lc1: 0.3,
            lc2: 0.4,
            g: 9.81,
            i1c: 0.0,
            i2c: 0.0,
        }
    }
}

/// The sines and cosines of one posture, computed once per sample and shared by every term
/// that needs them (the Jacobian, the regressor of the estimated model, its inertia).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Posture {
    pub s1: f64,
    pub c1: f64,
    pub s2: f64,
    pub c2: f64,
    pub s12: f64,
    pub c12: f64,
}

/// The sines and cosines of the links' absolute angles q1 and q1 + q2: all the Jacobian needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Links {
    pub s1: f64,
    pub c1: f64,
    pub s12: f64,
    pub c12: f64,
}

impl Links {
    pub fn new(q: &Vector2<f64>) -> Links {
        let (s1, c1) = libm::sincos(q[0]);
        let (s12, c12) = libm::sincos(q[0] + q[1]);
        Links { s1, c1, s12, c12 }
    }
}

impl Posture {
    /// The links' part of the posture.
    pub fn links(&self) -> Links {
        Links {
            s1: self.s1,
            c1: self.c1,
            s12: self.s12,
            c12: self.c12,
        }
    }

    pub fn new(q: &Vector2<f64>) -> Posture {
        let (s1, c1) = libm::sincos(q[0]);
        let (s2, c2) = libm::sincos(q[1]);
        let (s12, c12) = libm::sincos(q[0] + q[1]);
        Posture {
            s1,
            c1,
            s2,
            c2,
            s12,
            c12,
        }
    }
}

impl Robot {
    /// I1 = m1·lc1² + I1c, I2 = m2·lc2² + I2c: each segment's inertia about its joint (Eq 55
    /// has point masses, I_c = 0; a real segment adds its inertia about the centre of mass).
    fn inertias(&self) -> (f64, f64) {
        (
            self.m1 * self.lc1 * self.lc1 + self.i1c,
            self.m2 * self.lc2 * self.lc2 + self.i2c,
        )
    }

    /// M(q), Eq 55.
    pub fn mass(&self, q: &Vector2<f64>) -> Matrix2<f64> {
        let (i1, i2) = self.inertias();
        let k = self.m2 * self.l1 * self.lc2 * libm::cos(q[1]);
        let m11 = i1 + i2 + self.m2 * self.l1 * self.l1 + 2.0 * k;
        let m12 = i2 + k;
        Matrix2::new(m11, m12, m12, i2)
    }

    /// C(q, q̇), Eq 55, with C0 = m2·l1·lc2·sin q2.
    pub fn coriolis(&self, q: &Vector2<f64>, dq: &Vector2<f64>) -> Matrix2<f64> {
        let c0 = self.m2 * self.l1 * self.lc2 * libm::sin(q[1]);
        Matrix2::new(-c0 * dq[1], -c0 * (dq[0] + dq[1]), c0 * dq[0], 0.0)
    }

    /// G(q), Eq 55.
    pub fn gravity(&self, q: &Vector2<f64>) -> Vector2<f64> {
        let c1 = libm::cos(q[0]);
        let c12 = libm::cos(q[0] + q[1]);
        let g2 = self.m2 * self.lc2 * self.g * c12;
        Vector2::new(
            (self.m1 * self.lc1 + self.m2 * self.l1) * self.g * c1 + g2,
            g2,
        )
    }

    /// End point (x, y) of the robot, m.
    pub fn end_point(&self, q: &Vector2<f64>) -> Vector2<f64> {
        let q12 = q[0] + q[1];
        Vector2::new(
            self.l1 * libm::cos(q[0]) + self.l2 * libm::cos(q12),
            self.l1 * libm::sin(q[0]) + self.l2 * libm::sin(q12),
        )
    }

    /// J(q) = ∂(x, y)/∂q, so that ẋ = J q̇ and τ_h = Jᵀ F_h (Eq 2).
    pub fn jacobian(&self, q: &Vector2<f64>) -> Matrix2<f64> {
        // sin and cos of q2 alone are not needed: two sincos, not three
        self.jacobian_of(&Links::new(q))
    }

    /// J at a posture whose sines and cosines are known.
    pub fn jacobian_at(&self, a: &Posture) -> Matrix2<f64> {
        self.jacobian_of(&a.links())
    }

    /// J from the sines and cosines of the links' angles.
    pub fn jacobian_of(&self, a: &Links) -> Matrix2<f64> {
        let (s1, c1, s12, c12) = (a.s1, a.c1, a.s12, a.c12);
        Matrix2::new(
            -self.l1 * s1 - self.l2 * s12,
            -self.l2 * s12,
            self.l1 * c1 + self.l2 * c12,
            self.l2 * c12,
        )
    }

    /// q̈ from Eq 55 for a total joint torque τ_r + τ_h.
    pub fn acceleration(
        &self,
        q: &Vector2<f64>,
        dq: &Vector2<f64>,
        torque: &Vector2<f64>,
    ) -> Vector2<f64> {
        let rhs = torque - self.coriolis(q, dq) * dq - self.gravity(q);
        // M is symmetric positive definite for positive masses and lengths, so the 2×2
        // inverse exists; a closed form keeps it allocation-free and exact enough.
        solve2(&self.mass(q), &rhs)
    }

    /// The smallest eigenvalue of M(q) over every posture, kg·m². M depends on q2 only
    /// through cos q2, and λ_min(M) falls as cos q2 rises, so the minimum is at the
    /// stretched leg (cos q2 = 1). It bounds how stiff a sampled velocity loop may be.
    pub fn smallest_inertia(&self) -> f64 {
        min_eigenvalue(&self.mass(&Vector2::new(0.0, 0.0)))
    }
}

/// x = A⁻¹ b for a 2×2 matrix by Cramer's rule.
pub fn solve2(a: &Matrix2<f64>, b: &Vector2<f64>) -> Vector2<f64> {
    let det = a[(0, 0)] * a[(1, 1)] - a[(0, 1)] * a[(1, 0)];
    Vector2::new(
        (b[0] * a[(1, 1)] - a[(0, 1)] * b[1]) / det,
        (a[(0, 0)] * b[1] - a[(1, 0)] * b[0]) / det,
    )
}

/// Eigenvalues of a symmetric 2×2 matrix, smallest first.
pub fn sym_eigenvalues(a: &Matrix2<f64>) -> (f64, f64) {
    let m = 0.5 * (a[(0, 0)] + a[(1, 1)]);
    let off = 0.5 * (a[(0, 1)] + a[(1, 0)]);
    let half_diff = 0.5 * (a[(0, 0)] - a[(1, 1)]);
    // hypot(x, ±0) is |x|, bit for bit (NaN and infinities included): a diagonal matrix,
    // which every gain L of the controller is by default, needs no call
    let r = if off == 0.0 {
        half_diff.abs()
    } else {
        libm::hypot(half_diff, off)
    };
    (m - r, m + r)
}

/// The smallest eigenvalue of a symmetric 2×2 matrix.
pub fn min_eigenvalue(a: &Matrix2<f64>) -> f64 {
    sym_eigenvalues(a).0
}

/// The largest eigenvalue of a symmetric 2×2 matrix.
pub fn max_eigenvalue(a: &Matrix2<f64>) -> f64 {
    sym_eigenvalues(a).1
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A diagonal matrix's eigenvalues without hypot are those with it, bit for bit.
    #[test]
    fn diagonal_eigenvalues_as_hypot_gives_them() {
        let values = [0.0, -0.0, 4.0, -3.5, 1e-310, 1e300, f64::INFINITY, f64::NAN];
        for a in values {
            for d in values {
                for off in [0.0, -0.0] {
                    let m = Matrix2::new(a, off, off, d);
                    let (lo, hi) = sym_eigenvalues(&m);
                    let c = 0.5 * (a + d);
                    let r = libm::hypot(0.5 * (a - d), 0.5 * (off + off));
                    assert_eq!(lo.to_bits(), (c - r).to_bits(), "{a} {d} {off}");
                    assert_eq!(hi.to_bits(), (c + r).to_bits(), "{a} {d} {off}");
                }
            }
        }
    }

    #[test]
    fn mass_matrix_matches_eq55_by_hand() {
        let r = Robot::default();
        // q2 = -60°: cos = 0.5. I1 = 0.72, I2 = 1.28, m2 l1² = 2, m2 l1 lc2 = 1.6.
        let m = r.mass(&Vector2::new(0.3, -std::f64::consts::FRAC_PI_3));
        assert!((m[(0, 0)] - (0.72 + 1.28 + 2.0 + 1.6)).abs() < 1e-12);
        assert!((m[(0, 1)] - (1.28 + 0.8)).abs() < 1e-12);
        assert_eq!(m[(0, 1)], m[(1, 0)]);
        assert!((m[(1, 1)] - 1.28).abs() < 1e-12);
    }

    #[test]
    fn gravity_is_the_gradient_of_potential_energy() {
        let r = Robot::default();
        let potential = |q: &Vector2<f64>| {
            r.g * (r.m1 * r.lc1 * libm::sin(q[0])
                + r.m2 * (r.l1 * libm::sin(q[0]) + r.lc2 * libm::sin(q[0] + q[1])))
        };
        let q = Vector2::new(0.61, -1.13);
        let h = 1e-6;
        for i in 0..2 {
            let mut dq = Vector2::zeros();
            dq[i] = h;
            let grad = (potential(&(q + dq)) - potential(&(q - dq))) / (2.0 * h);
            assert!((grad - r.gravity(&q)[i]).abs() < 1e-6, "joint {i}");
        }
    }

    #[test]
    fn jacobian_is_the_derivative_of_the_end_point() {
        let r = Robot::default();
        let q = Vector2::new(0.61, -1.13);
        let h = 1e-6;
        let j = r.jacobian(&q);
        for i in 0..2 {
            let mut dq = Vector2::zeros();
            dq[i] = h;
            let col = (r.end_point(&(q + dq)) - r.end_point(&(q - dq))) / (2.0 * h);
            assert!((col - j.column(i)).norm() < 1e-8, "column {i}");
        }
    }

    #[test]
    fn m_dot_minus_2c_is_skew_symmetric() {
        // The property the Lyapunov proof relies on (Eq 32).
        let r = Robot::default();
        let q = Vector2::new(0.4, -0.9);
        let dq = Vector2::new(0.7, -1.3);
        let h = 1e-6;
        let m_dot = (r.mass(&(q + dq * h)) - r.mass(&(q - dq * h))) / (2.0 * h);
        let n = m_dot - 2.0 * r.coriolis(&q, &dq);
        assert!((n + n.transpose()).norm() < 1e-6);
    }

    #[test]
    fn smallest_inertia_is_a_lower_bound_over_postures() {
        let r = Robot::default();
        let lo = r.smallest_inertia();
        for k in 0..=360 {
            let q2 = (k as f64).to_radians() - std::f64::consts::PI;
            assert!(min_eigenvalue(&r.mass(&Vector2::new(0.0, q2))) >= lo - 1e-12);
        }
    }
}
