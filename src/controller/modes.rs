//! The mode shift factors: β from the tracking error (Eq 8), α from the patient's evaluation
//! (Eq 9), α's smoothing in time (Eq 10), and β's gentle exit from a stop (docs/paper-flaws.md #3).

use serde::{Deserialize, Serialize};
use std::f64::consts::FRAC_PI_2;
use std::fmt;

/// The three training modes, numbered as the FMU's `mode` output.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Mode {
    SafetyStop = 0,
    RobotDominant = 1,
    PatientDominant = 2,
}

impl Mode {
    /// The interface contract: safety-stop when β = 1, else robot-dominant while α ≥ 0.5.
    pub fn from_factors(alpha: f64, beta: f64) -> Mode {
        if beta >= 1.0 {
            Mode::SafetyStop
        } else if alpha >= 0.5 {
            Mode::RobotDominant
        } else {
            Mode::PatientDominant
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Mode::SafetyStop => "safety-stop",
            Mode::RobotDominant => "robot-dominant",
            Mode::PatientDominant => "patient-dominant",
        }
    }
}

impl fmt::Display for Mode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// β of Eq 8. ‖e‖ = a belongs to no interval of the paper; it counts as a stop (docs/paper-flaws.md #7).
pub fn beta(e_norm: f64, a: f64, b: f64) -> f64 {
    if e_norm >= a || e_norm.is_nan() {
        1.0
    } else if e_norm > b {
        let a2 = a * a;
        let w = (b * b - a2).powi(4);
        let num = ((e_norm * e_norm - a2).powi(4) - w).powi(4);
        num / (b * b - a2).powi(16)
    } else {
        0.0
    }
}

/// α of Eq 9 for β ≠ 1 (in a stop α = 0, the last case of Eq 9).
pub fn alpha(r_par: f64, c: f64, d: f64) -> f64 {
    if r_par <= d {
        1.0
    } else if r_par < c {
        let x = (r_par - d) * std::f64::consts::PI / (2.0 * (c - d));
        1.0 - libm::sin(x).powi(2)
    } else {
        0.0
    }
}

/// Eq 10: each time α's target changes, α moves from its last value to the new target along
/// sin² over T_smo. The paper smooths the changes that follow a new r_j; the product smooths
/// the changes of target while the robot moves. Entering a stop sets α = 0 at once (Eq 9:
/// safety first); leaving one starts α at its target, since β's gentle exit already smooths
/// the transition.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AlphaSmoother {
    target: f64,
    start_value: f64,
    start_time: f64,
    value: f64,
}

impl Default for AlphaSmoother {
    fn default() -> Self {
        AlphaSmoother {
            target: 0.0,
            start_value: 0.0,
            start_time: 0.0,
            value: 0.0,
        }
    }
}

impl AlphaSmoother {
    pub fn target(&self) -> f64 {
        self.target
    }

    pub fn reset_to_zero(&mut self) {
        *self = AlphaSmoother::default();
    }

    /// Start at `target` with no transition (leaving a stop: β's exit ramp already makes the
    /// change gentle, and q̇_ref = (1 − β)(…) hides α while β ≈ 1).
    pub fn settle(&mut self, t: f64, target: f64) {
        *self = AlphaSmoother {
            target,
            start_value: target,
            start_time: t,
            value: target,
        };
    }

    /// α at time t for target α₁ (Eq 10 with α_s the value of the previous sample).
    pub fn update(&mut self, t: f64, target: f64, t_smo: f64) -> f64 {
        if target != self.target {
            self.start_value = self.value;
            self.start_time = t;
            self.target = target;
        }
        let x = if t_smo > 0.0 {
            ((t - self.start_time) / t_smo).clamp(0.0, 1.0)
        } else {
            1.0
        };
        // At the end of the move sin²(π/2) is exactly 1 in floating point: no need to ask libm.
        let moved = if x >= 1.0 {
            1.0
        } else {
            libm::sin(x * FRAC_PI_2).powi(2)
        };
        self.value = self.start_value + (self.target - self.start_value) * moved;
        self.value
    }
}

/// β as applied: it rises to 1 at once (a stop is never delayed) but leaves 1 along cos² over
/// T_β, so q̇_ref = (1 − β)(…) grows gently instead of jumping towards A·e (docs/paper-flaws.md #3).
/// β_applied = max(β_Eq8, ramp): the first sample with ‖e‖ < a already has β < 1, so the exit
/// time of Eq 8 is kept.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BetaExit {
    /// time of the last sample at β = 1
    last_stop_time: f64,
    value: f64,
}

impl Default for BetaExit {
    fn default() -> Self {
        BetaExit {
            last_stop_time: f64::NEG_INFINITY,
            value: 1.0,
        }
    }
}

impl BetaExit {
    pub fn update(&mut self, t: f64, beta_eq8: f64, t_beta: f64) -> f64 {
        if beta_eq8 >= 1.0 {
            self.last_stop_time = t;
            self.value = 1.0;
            return 1.0;
        }
        let ramp = if t_beta > 0.0 {
            let x = ((t - self.last_stop_time) / t_beta).clamp(0.0, 1.0);
            // exactly 0 at the end: cos²(π/2) is 4e-33 in floating point
            if x >= 1.0 {
                0.0
            } else {
                libm::cos(x * FRAC_PI_2).powi(2)
            }
        } else {
            0.0
        };
        self.value = beta_eq8.max(ramp);
        self.value
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    const A: f64 = PI / 12.0;
    const B: f64 = PI / 18.0;

    #[test]
    fn beta_by_hand() {
        assert_eq!(beta(B, A, B), 0.0);
        assert_eq!(beta(0.0, A, B), 0.0);
        assert_eq!(beta(A, A, B), 1.0);
        assert_eq!(beta(A + 1e-9, A, B), 1.0);
        // Midway in ‖e‖²: (‖e‖² − a²) = (b² − a²)/2, so the bracket is
        // (b²−a²)⁴·(1/16 − 1) and β = (15/16)⁴.
        let e = ((A * A + B * B) / 2.0).sqrt();
        assert!((beta(e, A, B) - (15.0f64 / 16.0).powi(4)).abs() < 1e-12);
        // Continuous at both edges of the band.
        assert!(beta(A - 1e-9, A, B) > 0.999_999);
        assert!(beta(B + 1e-9, A, B) < 1e-6);
    }

    #[test]
    fn alpha_by_hand() {
        let (c, d) = (-0.1, -0.4);
        assert_eq!(alpha(d, c, d), 1.0);
        assert_eq!(alpha(-3.0, c, d), 1.0);
        assert!(alpha(c, c, d).abs() < 1e-15);
        assert_eq!(alpha(0.5, c, d), 0.0);
        // Midway: 1 − sin²(π/4) = 1/2.
        assert!((alpha(-0.25, c, d) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn alpha_smoothing_follows_eq10() {
        let mut s = AlphaSmoother::default();
        assert_eq!(s.update(1.0, 1.0, 1.7), 0.0);
        let mid = s.update(1.85, 1.0, 1.7);
        assert!((mid - 0.5).abs() < 1e-12);
        assert_eq!(s.update(2.7, 1.0, 1.7), 1.0);
        assert_eq!(s.update(9.0, 1.0, 1.7), 1.0);
        // A new target mid-way starts from the current value.
        s.update(10.0, 0.0, 1.7);
        let v = s.update(10.85, 0.0, 1.7);
        assert!((v - 0.5).abs() < 1e-12);
    }

    #[test]
    fn beta_exit_leaves_at_once_but_gently() {
        let mut b = BetaExit::default();
        assert_eq!(b.update(4.434, 1.0, 2.0), 1.0);
        let first = b.update(4.435, 0.9, 2.0);
        assert!(first < 1.0 && first > 0.99, "{first}");
        assert!((b.update(5.434, 0.0, 2.0) - 0.5).abs() < 1e-9);
        assert_eq!(b.update(6.5, 0.0, 2.0), 0.0);
        // Eq 8 rising again overrides the ramp at once.
        assert_eq!(b.update(6.6, 1.0, 2.0), 1.0);
    }

    #[test]
    fn modes_from_factors() {
        assert_eq!(Mode::from_factors(0.0, 1.0), Mode::SafetyStop);
        assert_eq!(Mode::from_factors(1.0, 0.3), Mode::RobotDominant);
        assert_eq!(Mode::from_factors(0.49, 0.0), Mode::PatientDominant);
    }
}
