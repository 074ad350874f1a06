//! The admittance of Eq 20, τ_h = M_im·q̈_h + B_im·q̇_h, which turns the patient's torque into
//! a change of the reference speed in patient-dominant mode.
//!
//! Discretised with backward Euler over each step, (M_im + h·B_im)·q̇_h⁺ = M_im·q̇_h + h·τ_h:
//! unconditionally stable for any symmetric positive definite M_im, B_im and any step.

use crate::dynamics::solve2;
use nalgebra::{Matrix2, Vector2};

pub fn advance(
    dq_h: &Vector2<f64>,
    tau_h: &Vector2<f64>,
    m_im: &Matrix2<f64>,
    b_im: &Matrix2<f64>,
    h: f64,
) -> Vector2<f64> {
    solve2(&(m_im + b_im * h), &(m_im * dq_h + tau_h * h))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settles_at_b_inverse_tau_with_time_constant_m_over_b() {
        let m = Matrix2::new(120.0, 0.0, 0.0, 60.0);
        let b = Matrix2::new(60.0, 0.0, 0.0, 30.0);
        let tau = Vector2::new(6.0, -3.0);
        let mut v = Vector2::zeros();
        let h = 1e-3;
        for _ in 0..2000 {
            v = advance(&v, &tau, &m, &b, h);
        }
        // After one time constant (M/B = 2 s) the first-order response is at 1 − 1/e.
        let expect = (1.0 - libm::exp(-1.0f64)) * 0.1;
        assert!((v[0] - expect).abs() < 1e-4, "{}", v[0]);
        for _ in 0..100_000 {
            v = advance(&v, &tau, &m, &b, h);
        }
        assert!((v - Vector2::new(0.1, -0.1)).norm() < 1e-9);
    }
}
