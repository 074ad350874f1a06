//! A momentum observer of the torque the estimated model does not explain (beyond the paper;
//! docs/paper-flaws.md, patient-dominant mode on a leg that is not the model).
//!
//! The leg's momentum p = M(q)·q̇ obeys ṗ = τ_r + τ_h + (Ṁ − C)·q̇ − G − F·q̇ − K·q − o,
//! where (Ṁ − C)·q̇ = θ2·sin q2·(0, −q̇1·(q̇1 + q̇2)) for the leg of Eq 55. With the estimate θ̂ in
//! place of θ, the residual
//!
//!   r = K_o·(p̂(t) − ∫ (τ_r + τ_h − n̂(q, q̇) + r) dt),   n̂ = Ĝ + F̂·q̇ + K̂·q + ô − (Ṁ − C)^·q̇
//!
//! follows the unexplained torque d through a first-order lag of bandwidth K_o (De Luca &
//! Mattone 2003): ṙ = K_o·(d − r). It needs no acceleration, and because τ_h is measured, the
//! patient's own effort is not part of it: what it finds is the model's error, which
//! patient-dominant mode then cancels.

use super::adaptation::{mass_at, Theta};
use crate::dynamics::Posture;
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Observer {
    /// p̂(t₀) + ∫ (τ_r + τ_h − n̂ + r) dt
    integral: Vector2<f64>,
    /// r, N·m
    residual: Vector2<f64>,
    /// the torque τ_r + τ_h held over the step that ends at the next sample, and its length
    applied: Vector2<f64>,
    applied_for: f64,
    /// n̂ at the last sample: the integral takes the mean of its ends over each step
    last_n: Vector2<f64>,
    /// false until a trusted sample has set the integral
    started: bool,
}

/// n̂(q, q̇): the momentum's rate less the torques, for the estimate θ̂ (module table of
/// adaptation.rs).
fn nonlinear(th: &Theta, a: &Posture, q: &Vector2<f64>, dq: &Vector2<f64>) -> Vector2<f64> {
    let (c1, c12, s2) = (a.c1, a.c12, a.s2);
    Vector2::new(
        th[3] * c1 + th[4] * c12 + th[5] * dq[0] + th[7] * q[0] + th[9],
        th[4] * c12 + th[6] * dq[1] + th[8] * q[1] + th[10] + th[1] * s2 * dq[0] * (dq[0] + dq[1]),
    )
}

impl Observer {
    /// The estimated unexplained torque at the last sample, N·m.
    pub fn residual(&self) -> Vector2<f64> {
        self.residual
    }

    /// Take the sample (q, q̇), whose sines and cosines are `a`, with the estimate θ̂; `gain`
    /// is K_o, 1/s.
    // Inlined always into the step, its one caller: the posture and the estimate are read
    // where they are, not passed (32 instructions a sample).
    #[inline(always)]
    pub fn sample(
        &mut self,
        th: &Theta,
        a: &Posture,
        q: &Vector2<f64>,
        dq: &Vector2<f64>,
        gain: f64,
    ) {
        let p = mass_at(th, a.c2) * dq;
        let n = nonlinear(th, a, q, dq);
        if !self.started || self.applied_for.is_nan() || self.applied_for <= 0.0 {
            // Start the integral where it gives back the residual held over a gap of untrusted
            // readings (none at the very start): r = K_o·(p̂ − ∫) stays continuous.
            let held = if gain > 0.0 && self.residual.iter().all(|v| v.is_finite()) {
                self.residual
            } else {
                Vector2::zeros()
            };
            *self = Observer {
                integral: p - held / gain.max(f64::MIN_POSITIVE),
                residual: held,
                started: true,
                last_n: n,
                ..Observer::default()
            };
            return;
        }
        let mean_n = (self.last_n + n) * 0.5;
        self.integral += (self.applied - mean_n + self.residual) * self.applied_for;
        self.residual = (p - self.integral) * gain;
        self.last_n = n;
    }

    /// The torque the leg feels over the next `h` seconds (the command and the patient's).
    pub fn apply(&mut self, tau: &Vector2<f64>, h: f64) {
        self.applied = *tau;
        self.applied_for = h;
    }

    /// Forget the momentum (the readings cannot be trusted); the estimate of the unexplained
    /// torque is held as it was, and the next trusted sample starts the integral over from it.
    pub fn restart(&mut self) {
        *self = Observer {
            residual: self.residual,
            ..Observer::default()
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::adaptation::parameters;
    use crate::dynamics::Robot;

    /// The leg of Eq 55 integrated with a finely stepped RK4 under a known extra torque:
    /// the residual converges to that torque, whatever the motion.
    #[test]
    fn the_residual_finds_an_unmodelled_torque() {
        let robot = Robot::default();
        let th = parameters(&robot);
        let extra = Vector2::new(3.0, -1.5);
        let (mut q, mut dq) = (Vector2::new(0.5, -1.0), Vector2::zeros());
        let mut obs = Observer::default();
        let h = 1e-3;
        let gain = 30.0;
        for k in 0..3000 {
            obs.sample(&th, &Posture::new(&q), &q, &dq, gain);
            let t = k as f64 * h;
            // a commanded torque that moves the leg about: gravity plus a wobble
            let tau =
                robot.gravity(&q) + Vector2::new(libm::sin(3.0 * t) * 5.0, libm::cos(2.0 * t));
            obs.apply(&tau, h);
            let n = 20;
            let dt = h / n as f64;
            for _ in 0..n {
                let f =
                    |q: &Vector2<f64>, v: &Vector2<f64>| robot.acceleration(q, v, &(tau - extra));
                let a1 = f(&q, &dq);
                let a2 = f(&(q + dq * dt / 2.0), &(dq + a1 * dt / 2.0));
                let a3 = f(
                    &(q + (dq + a1 * dt / 2.0) * dt / 2.0),
                    &(dq + a2 * dt / 2.0),
                );
                let a4 = f(&(q + (dq + a2 * dt / 2.0) * dt), &(dq + a3 * dt));
                q += (dq * 6.0 + (a1 + a2 + a3) * dt) * (dt / 6.0);
                dq += (a1 + a2 * 2.0 + a3 * 2.0 + a4) * (dt / 6.0);
            }
        }
        assert!(dq.norm() > 0.1, "the leg moved");
        // the observer sees the torque the model lacks: here the leg feels τ − extra, so the
        // unexplained torque is −extra
        let err = (obs.residual() + extra).norm();
        assert!(err < 0.05, "residual {:?}", obs.residual());
    }
}
