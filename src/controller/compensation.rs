//! The patient-dominant compensation of Eq 21–23: τ_c + τ_h = μ(s)·c(τ_h). A push that helps
//! (within θ_c of s) passes, one that half helps is turned onto the edge of the θ_c cone and
//! faded, one that opposes s (beyond π/2) is neutralised.

use nalgebra::Vector2;
use std::f64::consts::{FRAC_PI_2, PI};

/// μ(s) of Eq 22.
pub fn mu(s_norm: f64, s_min: f64) -> f64 {
    if s_norm >= s_min {
        1.0
    } else {
        libm::sin(s_norm * PI / (2.0 * s_min)).powi(2)
    }
}

/// c(τ_h) of Eq 23. s_c is the unit vector at angle θ_c from s on τ_h's side (the nearer of
/// s_c1, s_c2). Undefined angles (s = 0 or τ_h = 0) give 0; μ(0) = 0 makes that continuous.
pub fn c_of_tau(tau_h: &Vector2<f64>, s: &Vector2<f64>, theta_c: f64) -> Vector2<f64> {
    let (nt, ns) = (tau_h.norm(), s.norm());
    if nt == 0.0 || ns == 0.0 {
        return Vector2::zeros();
    }
    let cos = (tau_h.dot(s) / (nt * ns)).clamp(-1.0, 1.0);
    let theta = libm::acos(cos);
    if theta < theta_c {
        *tau_h
    } else if theta <= FRAC_PI_2 {
        let side = (s[0] * tau_h[1] - s[1] * tau_h[0]).signum();
        let (sn, cs) = libm::sincos(side * theta_c);
        let u = s / ns;
        let s_c = Vector2::new(cs * u[0] - sn * u[1], sn * u[0] + cs * u[1]);
        let fade = libm::cos((theta - theta_c) * PI / (2.0 * (FRAC_PI_2 - theta_c))).powi(2);
        s_c * (nt * fade)
    } else {
        Vector2::zeros()
    }
}

/// τ_c + τ_h of Eq 21.
pub fn compensated(
    tau_h: &Vector2<f64>,
    s: &Vector2<f64>,
    theta_c: f64,
    s_min: f64,
) -> Vector2<f64> {
    c_of_tau(tau_h, s, theta_c) * mu(s.norm(), s_min)
}

#[cfg(test)]
mod tests {
    use super::*;

    const THETA_C: f64 = 4.0 * PI / 9.0;

    fn at_angle(theta: f64, len: f64) -> Vector2<f64> {
        Vector2::new(libm::cos(theta), libm::sin(theta)) * len
    }

    #[test]
    fn mu_by_hand() {
        assert_eq!(mu(0.0, 0.008), 0.0);
        assert!((mu(0.004, 0.008) - 0.5).abs() < 1e-12);
        assert_eq!(mu(0.008, 0.008), 1.0);
        assert_eq!(mu(1.0, 0.008), 1.0);
    }

    #[test]
    fn c_by_hand_at_the_four_angles() {
        let s = Vector2::new(2.0, 0.0);
        let tau = at_angle(0.0, 3.0);
        assert_eq!(c_of_tau(&tau, &s, THETA_C), tau);
        // At θ_c the push lies on the cone's edge already: s_c‖τ_h‖ = τ_h.
        let tau = at_angle(THETA_C, 3.0);
        assert!((c_of_tau(&tau, &s, THETA_C) - tau).norm() < 1e-12);
        let tau = at_angle(-THETA_C, 3.0);
        assert!((c_of_tau(&tau, &s, THETA_C) - tau).norm() < 1e-12);
        let tau = at_angle(FRAC_PI_2, 3.0);
        assert!(c_of_tau(&tau, &s, THETA_C).norm() < 1e-12);
        let tau = at_angle(PI, 3.0);
        assert_eq!(c_of_tau(&tau, &s, THETA_C), Vector2::zeros());
    }

    #[test]
    fn c_between_theta_c_and_right_angle_is_on_the_cone_edge() {
        let s = Vector2::new(0.0, 1.0);
        let theta = 0.5 * (THETA_C + FRAC_PI_2);
        // rotate s by +θ
        let tau = Vector2::new(-libm::sin(theta), libm::cos(theta)) * 2.0;
        let c = c_of_tau(&tau, &s, THETA_C);
        let angle = libm::acos(c.dot(&s) / c.norm());
        assert!((angle - THETA_C).abs() < 1e-12);
        // Half-way through the band the fade is cos²(π/4) = 1/2.
        assert!((c.norm() - 1.0).abs() < 1e-12);
        // and on τ_h's side of s
        assert!((s[0] * c[1] - s[1] * c[0]) * (s[0] * tau[1] - s[1] * tau[0]) > 0.0);
    }
}
