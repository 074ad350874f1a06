//! What a real leg has at its joints and Eq 55 leaves out: viscous damping, Coulomb friction
//! (smoothed, so the integrator sees a continuous torque) and a passive elastic moment about
//! a rest posture. The defaults are all zero: the paper's leg.
//!
//! The passive moment is linear, −k·(q − q_rest), the first-order form of the passive joint
//! moments measured on human legs (e.g. Riener & Edrich 1999, who fit exponentials of the
//! joint angle; about a posture inside the range the linear term dominates).

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Joints {
    /// viscous damping per joint, N·m·s/rad
    pub b: [f64; 2],
    /// Coulomb friction per joint, N·m
    pub fc: [f64; 2],
    /// speed over which the Coulomb friction rises to its full value (tanh), rad/s
    pub fc_speed: f64,
    /// passive joint stiffness, N·m/rad
    pub k: [f64; 2],
    /// posture where the passive moment vanishes, rad
    pub q_rest: [f64; 2],
}

impl Default for Joints {
    fn default() -> Self {
        Joints {
            b: [0.0; 2],
            fc: [0.0; 2],
            fc_speed: 0.01,
            k: [0.0; 2],
            q_rest: [std::f64::consts::FRAC_PI_6, -std::f64::consts::FRAC_PI_3],
        }
    }
}

impl Joints {
    /// The joints' torque on the leg at (q, q̇), N·m.
    pub fn torque(&self, q: &Vector2<f64>, dq: &Vector2<f64>) -> Vector2<f64> {
        Vector2::from_fn(|j, _| {
            -self.b[j] * dq[j]
                - self.fc[j] * libm::tanh(dq[j] / self.fc_speed)
                - self.k[j] * (q[j] - self.q_rest[j])
        })
    }

    /// Nothing at the joints: the paper's leg (skips the work in the integrator).
    pub fn is_ideal(&self) -> bool {
        self.b == [0.0; 2] && self.fc == [0.0; 2] && self.k == [0.0; 2]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_term_by_hand() {
        let j = Joints {
            b: [0.5, 0.2],
            fc: [0.3, 0.0],
            fc_speed: 0.01,
            k: [2.0, 5.0],
            q_rest: [0.5, -1.0],
        };
        let q = Vector2::new(0.7, -1.1);
        let dq = Vector2::new(0.2, -0.004);
        let tau = j.torque(&q, &dq);
        let expected0 = -0.5 * 0.2 - 0.3 * libm::tanh(20.0f64) - 2.0 * 0.2;
        let expected1 = -0.2 * -0.004 - 5.0 * (-1.1 + 1.0);
        assert!((tau[0] - expected0).abs() < 1e-12);
        assert!((tau[1] - expected1).abs() < 1e-12);
        assert!(Joints::default().is_ideal());
        assert_eq!(Joints::default().torque(&q, &dq), Vector2::zeros());
    }
}
