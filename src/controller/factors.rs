//! The mode shift factors of one sample: β of Eq 8 with its exit ramp, then α of Eq 9–10.

use super::modes::{self, AlphaSmoother, BetaExit};
use super::params::Params;
use nalgebra::Vector2;

/// α and β of one sample, and the smoothers' states after it (committed with the step).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Factors {
    pub alpha: f64,
    pub beta: f64,
    pub alpha_state: AlphaSmoother,
    pub beta_state: BetaExit,
}

/// What the factors depend on besides time and the parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Situation<'a> {
    /// the robot was stopped before this sample
    pub stopped: bool,
    /// the supervisor holds the robot
    pub fault: bool,
    /// a `resume`'s homing leads the leg
    pub homing: bool,
    /// ‖e‖, rad
    pub e_norm: f64,
    /// F_h, N
    pub fh: &'a Vector2<f64>,
    /// r_∥ of the last cycle (Eq 4)
    pub r_par: f64,
}

/// β and α at t from the smoothers' states before the sample.
// Inlined always into the step, its one caller: the factors are built in place rather than
// returned through memory (18 instructions a sample).
#[inline(always)]
pub fn factors(
    alpha_state: AlphaSmoother,
    beta_state: BetaExit,
    t: f64,
    s: &Situation,
    p: &Params,
) -> Factors {
    let (mut alpha_state, mut beta_state) = (alpha_state, beta_state);
    // Eq 8. With adapt, no stop is left while the patient pushes harder than
    // release_force (the hold keeps the leg where the push stopped it, and q_d coming
    // round must not hand the leg back to that push), and a stop begins only at
    // ‖e‖ ≥ a + stop_hysteresis, so that sensor noise on ‖e‖ ≈ a cannot flicker it on
    // and off; below that β stays just under 1, where q̇_ref ≈ 0 as in a stop.
    let holding = p.adapt && s.stopped && s.fh.norm() > p.release_force;
    let band = p.adapt && !s.stopped && s.e_norm < p.a + p.stop_hysteresis;
    let beta_eq8 = if s.fault || holding {
        1.0
    } else if band {
        // β of Eq 8 is flat to rounding near a: held just under 1 explicitly
        modes::beta(s.e_norm, p.a, p.b).min(1.0 - 1e-12)
    } else {
        modes::beta(s.e_norm, p.a, p.b)
    };
    let beta = beta_state.update(t, beta_eq8, p.t_beta);
    let alpha_target = modes::alpha(s.r_par, p.c, p.d);
    let alpha = if beta >= 1.0 {
        alpha_state.reset_to_zero();
        0.0
    } else {
        // homing is robot-led; Eq 10 takes α from 1 to its Eq 9 value afterwards
        let target = if s.homing { 1.0 } else { alpha_target };
        if s.stopped {
            alpha_state.settle(t, target);
        }
        alpha_state.update(t, target, p.t_smo)
    };
    Factors {
        alpha,
        beta,
        alpha_state,
        beta_state,
    }
}

/// The factors of a stop the saturation forces this very sample, from β's state before it
/// (Eq 9: α = 0 at once).
pub fn forced_stop(beta_before: BetaExit, t: f64, p: &Params) -> Factors {
    let mut beta_state = beta_before;
    let beta = beta_state.update(t, 1.0, p.t_beta);
    Factors {
        alpha: 0.0,
        beta,
        alpha_state: AlphaSmoother::default(),
        beta_state,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn moving(e_norm: f64) -> Situation<'static> {
        const NO_FORCE: Vector2<f64> = Vector2::new(0.0, 0.0);
        Situation {
            stopped: false,
            fault: false,
            homing: false,
            e_norm,
            fh: &NO_FORCE,
            r_par: -1.0,
        }
    }

    fn run(s: &Situation, p: &Params) -> Factors {
        factors(AlphaSmoother::default(), BetaExit::default(), 10.0, s, p)
    }

    #[test]
    fn a_fault_stops_whatever_the_error() {
        let p = Params::default();
        let f = run(
            &Situation {
                fault: true,
                ..moving(0.0)
            },
            &p,
        );
        assert_eq!((f.alpha, f.beta), (0.0, 1.0), "Eq 9: α = 0 in a stop");
        let f = forced_stop(BetaExit::default(), 10.0, &p);
        assert_eq!((f.alpha, f.beta), (0.0, 1.0));
        assert_eq!(f.alpha_state, AlphaSmoother::default());
    }

    /// With adapt, a stop is not left while the patient pushes beyond release_force.
    #[test]
    fn a_push_keeps_the_stop() {
        let p = Params::default();
        let push = Vector2::new(p.release_force + 1.0, 0.0);
        let s = Situation {
            stopped: true,
            fh: &push,
            ..moving(0.0)
        };
        assert_eq!(run(&s, &p).beta, 1.0);
        let off = Params {
            adapt: false,
            ..Params::default()
        };
        assert_eq!(run(&s, &off).beta, 0.0, "the paper's law lets go");
        let light = Vector2::new(p.release_force - 1.0, 0.0);
        assert_eq!(run(&Situation { fh: &light, ..s }, &p).beta, 0.0);
    }

    /// With adapt, a stop begins only at ‖e‖ ≥ a + stop_hysteresis: just past a, β stays
    /// just under 1.
    #[test]
    fn the_stop_hysteresis_holds_beta_just_under_one() {
        let p = Params::default();
        let e = p.a + p.stop_hysteresis / 2.0;
        let f = run(&moving(e), &p);
        assert_eq!(f.beta, 1.0 - 1e-12);
        assert_eq!(run(&moving(p.a + p.stop_hysteresis), &p).beta, 1.0);
        let stopped = Situation {
            stopped: true,
            ..moving(e)
        };
        assert_eq!(run(&stopped, &p).beta, 1.0, "no band inside a stop");
    }

    /// α follows Eq 9 (r_par ≤ d: 1), settles at once when a stop is left, and is 1 while
    /// homing whatever the evaluation says.
    #[test]
    fn alpha_follows_its_target_and_homing_is_robot_led() {
        let p = Params::default();
        let patient = Situation {
            stopped: true,
            r_par: p.c + 1.0,
            ..moving(0.0)
        };
        let f = run(&patient, &p);
        assert_eq!((f.alpha, f.beta), (0.0, 0.0));
        assert_eq!(f.alpha_state.target(), 0.0);
        let homing = Situation {
            homing: true,
            ..patient
        };
        let f = run(&homing, &p);
        assert_eq!(f.alpha, 1.0, "settled at the homing's target");
        assert_eq!(run(&moving(0.0), &p).alpha, 0.0, "smoothing starts from 0");
    }
}
