//! The virtual patient: the interaction force F_h it applies at the robot end.
//!
//! Eq 11 models the patient as an impedance, τ_h = τ_0 + K_h·e + D_h·ė. The virtual patient
//! applies it at the end point, towards the target it sees (x_d = fk(q_des)), and adds an effort
//! along the desired path and one across it, which is what Eq 4–5 evaluate:
//!   F_h = K_h·(x_d − x) + D_h·(ẋ_d − ẋ) + f_par·t̂ + f_ort·n̂,
//! with t̂ = ẋ_d/‖ẋ_d‖ and n̂ = t̂ turned by +90° (the directions of Eq 4–5).

use super::scenario::Scenario;
use crate::controller::evaluation::path_directions;
use crate::dynamics::Robot;
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

/// The target the patient sees (the controller's q_des, dq_des outputs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Target {
    pub q: Vector2<f64>,
    pub dq: Vector2<f64>,
}

pub fn force(
    scenario: &Scenario,
    robot: &Robot,
    t: f64,
    q: &Vector2<f64>,
    dq: &Vector2<f64>,
    target: &Target,
) -> Vector2<f64> {
    let b = scenario.behaviour_at(t);
    let (push_par, push_ort) = scenario.push_at(t);
    let j_d = robot.jacobian(&target.q);
    let xd = robot.end_point(&target.q);
    let xd_dot = j_d * target.dq;
    let x = robot.end_point(q);
    let x_dot = robot.jacobian(q) * dq;
    let mut f = (xd - x) * b.k_h + (xd_dot - x_dot) * b.d_h;
    if let Some((along, across)) = path_directions(&xd_dot) {
        f += along * (b.f_par + push_par) + across * (b.f_ort + push_ort);
    }
    f
}
