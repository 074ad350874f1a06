//! The leg of Eq 55 with the virtual patient attached, integrated with classical RK4 on fixed
//! sub-steps inside each communication step.
//!
//! Timing: the torque τ_r and the patient's force F_h are held over a step. F_h is sampled at
//! each communication point from the leg's state and the target the patient was last shown,
//! so the force the controller reads at t is exactly the force the leg feels over [t, t+h];
//! τ_h = J(q)ᵀ·F_h follows the posture within the step.

use super::joints::Joints;
use super::patient::{self, Target};
use super::scenario::Scenario;
use super::sensor::{Reading, Sensor, SensorParams};
use crate::dynamics::Robot;
use crate::trajectory::Trajectory;
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// q0 of §5: [7π/36, −13π/36], at rest.
pub const Q0: [f64; 2] = [7.0 * PI / 36.0, -13.0 * PI / 36.0];

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Leg {
    pub robot: Robot,
    /// damping, friction and passive moments at the joints (none in Eq 55)
    pub joints: Joints,
    pub sensor: Sensor,
    /// what the sensors read at the last communication point
    measured: Reading,
    pub scenario: Scenario,
    /// longest RK4 sub-step, s
    pub max_substep: f64,
    pub q: Vector2<f64>,
    pub dq: Vector2<f64>,
    /// inputs
    pub tau: Vector2<f64>,
    pub target: Target,
    /// F_h held over the next step, N
    pub fh: Vector2<f64>,
    pub t: f64,
}

impl Leg {
    /// A leg at q0, at rest, at time t0, with its inputs at the values a master would set first:
    /// the holding torque G(q0) and the target of Eq 56 at t0.
    pub fn new(robot: Robot, scenario: Scenario, t0: f64) -> Leg {
        let q = Vector2::new(Q0[0], Q0[1]);
        let d = Trajectory::default().at(t0);
        let mut leg = Leg {
            tau: robot.gravity(&q),
            robot,
            joints: Joints::default(),
            sensor: Sensor::new(SensorParams::default()),
            measured: Reading {
                q,
                dq: Vector2::zeros(),
                fh: Vector2::zeros(),
            },
            scenario,
            max_substep: 2.5e-4,
            q,
            dq: Vector2::zeros(),
            target: Target { q: d.q, dq: d.dq },
            fh: Vector2::zeros(),
            t: t0,
        };
        leg.sample_force();
        leg.restart_sensor();
        leg
    }

    /// The state itself: q, q̇ and the force held over the next step.
    pub fn truth(&self) -> Reading {
        Reading {
            q: self.q,
            dq: self.dq,
            fh: self.fh,
        }
    }

    /// What the sensors read at the last communication point (the leg's outputs). Exact
    /// sensors read the state as it is now, whoever last changed it.
    pub fn reading(&self) -> Reading {
        let p = &self.sensor.params;
        if p.noise_q == 0.0 && p.noise_dq == 0.0 && p.delay == 0 {
            self.truth()
        } else {
            self.measured
        }
    }

    /// Start the sensors over from the state as it is (a new run; the noise from its seed).
    pub fn restart_sensor(&mut self) {
        self.measured = self.sensor.reset(self.truth());
    }

    /// Re-sample F_h at the current time from the state and the last target.
    pub fn sample_force(&mut self) {
        self.fh = patient::force(
            &self.scenario,
            &self.robot,
            self.t,
            &self.q,
            &self.dq,
            &self.target,
        );
    }

    pub fn end_point(&self) -> Vector2<f64> {
        self.robot.end_point(&self.q)
    }

    fn derivative(&self, q: &Vector2<f64>, dq: &Vector2<f64>) -> Vector2<f64> {
        let mut tau = self.tau + self.robot.jacobian(q).transpose() * self.fh;
        if !self.joints.is_ideal() {
            tau += self.joints.torque(q, dq);
        }
        self.robot.acceleration(q, dq, &tau)
    }

    /// Advance from t to t + h.
    pub fn step(&mut self, h: f64) {
        let n = (h / self.max_substep).ceil().max(1.0) as usize;
        let dt = h / n as f64;
        for _ in 0..n {
            let (q, v) = (self.q, self.dq);
            let a1 = self.derivative(&q, &v);
            let (q2, v2) = (q + v * (dt / 2.0), v + a1 * (dt / 2.0));
            let a2 = self.derivative(&q2, &v2);
            let (q3, v3) = (q + v2 * (dt / 2.0), v + a2 * (dt / 2.0));
            let a3 = self.derivative(&q3, &v3);
            let (q4, v4) = (q + v3 * dt, v + a3 * dt);
            let a4 = self.derivative(&q4, &v4);
            self.q = q + (v + v2 * 2.0 + v3 * 2.0 + v4) * (dt / 6.0);
            self.dq = v + (a1 + a2 * 2.0 + a3 * 2.0 + a4) * (dt / 6.0);
        }
        self.t += h;
        self.sample_force();
        self.measured = self.sensor.read(self.truth());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn passive() -> Scenario {
        Scenario::built_in("passive").unwrap()
    }

    #[test]
    fn holding_torque_keeps_the_leg_still() {
        let mut leg = Leg::new(Robot::default(), passive(), 0.0);
        leg.target = Target {
            q: leg.q,
            dq: Vector2::zeros(),
        };
        leg.sample_force();
        for _ in 0..1000 {
            leg.step(1e-3);
        }
        assert!(leg.dq.norm() < 1e-12, "{}", leg.dq.norm());
    }

    #[test]
    fn free_swing_conserves_energy() {
        let robot = Robot::default();
        let mut leg = Leg::new(robot, passive(), 0.0);
        leg.tau = Vector2::zeros();
        leg.target = Target {
            q: leg.q,
            dq: Vector2::zeros(),
        };
        let energy = |l: &Leg| {
            let kin = 0.5 * l.dq.dot(&(l.robot.mass(&l.q) * l.dq));
            let r = &l.robot;
            let pot = r.g
                * (r.m1 * r.lc1 * libm::sin(l.q[0])
                    + r.m2 * (r.l1 * libm::sin(l.q[0]) + r.lc2 * libm::sin(l.q[0] + l.q[1])));
            kin + pot
        };
        let e0 = energy(&leg);
        for _ in 0..2000 {
            leg.fh = Vector2::zeros();
            leg.step(1e-3);
        }
        assert!(leg.dq.norm() > 0.5, "the leg should swing");
        assert!((energy(&leg) - e0).abs() < 1e-6, "{}", energy(&leg) - e0);
    }
}
