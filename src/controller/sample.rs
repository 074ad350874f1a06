//! One sample of the controller's inputs, taken at the start of a step; the supervisor's
//! [`supervise`](super::supervisor::supervise) checks it before anything else uses it.

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

/// The controller's Real inputs, in `Sample` order.
pub const INPUT_NAMES: [&str; 6] = ["q1", "q2", "dq1", "dq2", "Fh_x", "Fh_y"];

/// One sample of the controller's inputs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// measured joint angles, rad
    pub q: Vector2<f64>,
    /// measured joint speeds, rad/s
    pub dq: Vector2<f64>,
    /// interaction force at the robot end, N
    pub fh: Vector2<f64>,
    /// request to leave a safety-stop (docs/paper-flaws.md #8)
    pub resume: bool,
}
