//! Every parameter of the controller as one declaration each: its name (as the FMU calls it),
//! unit, whether it may change while the controller runs, its range, its description and where
//! it lives in [`Params`]. The FMU's variable table, modelDescription.xml (with `min`/`max`)
//! and [`Params::validate`] all read this table, so a parameter's range is written once.
//!
//! Rules that tie several parameters together (b < a, d < c, T a whole number of ts, the
//! matrices positive definite, …) are not ranges; `validate` keeps them by hand.

pub use crate::range::{Bound, Range};

use super::params::Params;
use std::f64::consts::PI;

/// No interaction force a lower-limb rehabilitation robot meets comes near this; it bounds the
/// force thresholds (c, d, the bounds of Eqs 15 and 17) and the supervisor's force limit, N.
pub const FORCE_LIMIT: f64 = 2000.0;

/// One parameter, of type `T` (`f64` or `bool`).
pub struct ParamSpec<T: 'static> {
    /// The name the FMU gives it.
    pub name: &'static str,
    /// Unit of a Real; `None` for a Boolean.
    pub unit: Option<&'static str>,
    /// May it change while the controller runs (between steps)?
    pub tunable: bool,
    pub range: Range,
    pub description: &'static str,
    /// Where it lives in [`Params`].
    pub get: fn(&Params) -> T,
    pub set: fn(&mut Params, T),
}

const fn real(
    name: &'static str,
    unit: &'static str,
    tunable: bool,
    range: Range,
    description: &'static str,
    get: fn(&Params) -> f64,
    set: fn(&mut Params, f64),
) -> ParamSpec<f64> {
    ParamSpec {
        name,
        unit: Some(unit),
        tunable,
        range,
        description,
        get,
        set,
    }
}

const fn boolean(
    name: &'static str,
    description: &'static str,
    get: fn(&Params) -> bool,
    set: fn(&mut Params, bool),
) -> ParamSpec<bool> {
    ParamSpec {
        name,
        unit: None,
        tunable: false,
        range: Range::ANY,
        description,
        get,
        set,
    }
}

/// The Real parameters, in the FMU's value-reference order.
pub const REAL_PARAMS: &[ParamSpec<f64>] = &[
    real(
        "a",
        "rad",
        true,
        Range::open(0.0, PI),
        "safety-stop threshold on |e| (Eq 8)",
        |p| p.a,
        |p, v| p.a = v,
    ),
    real(
        "b",
        "rad",
        true,
        Range::open(0.0, PI),
        "lower edge of beta's band (Eq 8), b < a",
        |p| p.b,
        |p, v| p.b = v,
    ),
    real(
        "c",
        "N",
        true,
        Range::closed(-FORCE_LIMIT, FORCE_LIMIT),
        "r_par above which the patient leads (Eq 9)",
        |p| p.c,
        |p, v| p.c = v,
    ),
    real(
        "d",
        "N",
        true,
        Range::closed(-FORCE_LIMIT, FORCE_LIMIT),
        "r_par below which the robot leads fully (Eq 9), d < c",
        |p| p.d,
        |p, v| p.d = v,
    ),
    real(
        "T_smo",
        "s",
        false,
        Range::at_least(0.0),
        "smoothing time of alpha (Eq 10)",
        |p| p.t_smo,
        |p, v| p.t_smo = v,
    ),
    real(
        "r_par_min",
        "N",
        true,
        Range::closed(-FORCE_LIMIT, FORCE_LIMIT),
        "lower r_par bound of Eq 15",
        |p| p.r_par_min,
        |p, v| p.r_par_min = v,
    ),
    real(
        "r_par_max",
        "N",
        true,
        Range::closed(-FORCE_LIMIT, FORCE_LIMIT),
        "upper r_par bound of Eq 15",
        |p| p.r_par_max,
        |p, v| p.r_par_max = v,
    ),
    real(
        "eta_up",
        "1",
        false,
        Range::open(0.0, 1.0),
        "eta when r_par < r_par_min (Eq 57)",
        |p| p.eta_up,
        |p, v| p.eta_up = v,
    ),
    real(
        "eta_down",
        "1",
        false,
        Range::open(-1.0, 0.0),
        "eta when r_par > r_par_max (Eq 57)",
        |p| p.eta_down,
        |p, v| p.eta_down = v,
    ),
    real(
        "r_ort_min",
        "N",
        true,
        Range::closed(0.0, FORCE_LIMIT),
        "lower |r_ort| bound of Eq 17",
        |p| p.r_ort_min,
        |p, v| p.r_ort_min = v,
    ),
    real(
        "r_ort_max",
        "N",
        true,
        Range::closed(0.0, FORCE_LIMIT),
        "upper |r_ort| bound of Eq 17",
        |p| p.r_ort_max,
        |p, v| p.r_ort_max = v,
    ),
    real(
        "zeta_up",
        "1",
        false,
        Range::open(0.0, 1.0),
        "zeta when |r_ort| < r_ort_min (Eq 58)",
        |p| p.zeta_up,
        |p, v| p.zeta_up = v,
    ),
    real(
        "zeta_down",
        "1",
        false,
        Range::open(-1.0, 0.0),
        "zeta when |r_ort| > r_ort_max (Eq 58)",
        |p| p.zeta_down,
        |p, v| p.zeta_down = v,
    ),
    real(
        "T",
        "s",
        false,
        Range::above(0.0),
        "task period",
        |p| p.period,
        |p, v| p.period = v,
    ),
    real(
        "s_min",
        "rad/s",
        false,
        Range::above(0.0),
        "s_min of Eq 22",
        |p| p.s_min,
        |p, v| p.s_min = v,
    ),
    real(
        "theta_c",
        "rad",
        false,
        Range::open(0.0, PI / 2.0),
        "theta_c of Eq 23, in (0, pi/2)",
        |p| p.theta_c,
        |p, v| p.theta_c = v,
    ),
    real(
        "r1_par",
        "N",
        false,
        Range::closed(-FORCE_LIMIT, FORCE_LIMIT),
        "r_1^par, the evaluation of cycle 1 (Table 1)",
        |p| p.r1_par,
        |p, v| p.r1_par = v,
    ),
    real(
        "r1_ort",
        "N",
        false,
        Range::closed(-FORCE_LIMIT, FORCE_LIMIT),
        "r_1^ort, the evaluation of cycle 1 (Table 1)",
        |p| p.r1_ort,
        |p, v| p.r1_ort = v,
    ),
    real(
        "m1",
        "kg",
        false,
        Range::above(0.0),
        "thigh mass (reference term model)",
        |p| p.robot.m1,
        |p, v| p.robot.m1 = v,
    ),
    real(
        "m2",
        "kg",
        false,
        Range::above(0.0),
        "calf mass (reference term model)",
        |p| p.robot.m2,
        |p, v| p.robot.m2 = v,
    ),
    real(
        "l1",
        "m",
        false,
        Range::above(0.0),
        "thigh length",
        |p| p.robot.l1,
        |p, v| p.robot.l1 = v,
    ),
    real(
        "l2",
        "m",
        false,
        Range::above(0.0),
        "calf length",
        |p| p.robot.l2,
        |p, v| p.robot.l2 = v,
    ),
    real(
        "lc1",
        "m",
        false,
        Range::above(0.0),
        "hip to thigh centre of mass",
        |p| p.robot.lc1,
        |p, v| p.robot.lc1 = v,
    ),
    real(
        "lc2",
        "m",
        false,
        Range::above(0.0),
        "knee to calf centre of mass",
        |p| p.robot.lc2,
        |p, v| p.robot.lc2 = v,
    ),
    real(
        "g",
        "m/s2",
        false,
        Range::at_least(0.0),
        "acceleration of gravity",
        |p| p.robot.g,
        |p, v| p.robot.g = v,
    ),
    real(
        "qd_offset1",
        "rad",
        false,
        Range::closed(-PI, PI),
        "Eq 56: q_d1 = qd_offset1 - qd_amp1 cos(qd_omega t)",
        |p| p.trajectory.offset[0],
        |p, v| p.trajectory.offset[0] = v,
    ),
    real(
        "qd_offset2",
        "rad",
        false,
        Range::closed(-PI, PI),
        "Eq 56: q_d2 = qd_offset2 + qd_amp2 sin(qd_omega t)",
        |p| p.trajectory.offset[1],
        |p, v| p.trajectory.offset[1] = v,
    ),
    real(
        "qd_amp1",
        "rad",
        false,
        Range::closed(-PI, PI),
        "Eq 56 amplitude, hip",
        |p| p.trajectory.amplitude[0],
        |p, v| p.trajectory.amplitude[0] = v,
    ),
    real(
        "qd_amp2",
        "rad",
        false,
        Range::closed(-PI, PI),
        "Eq 56 amplitude, knee",
        |p| p.trajectory.amplitude[1],
        |p, v| p.trajectory.amplitude[1] = v,
    ),
    real(
        "qd_omega",
        "rad/s",
        false,
        Range::ANY,
        "Eq 56 angular frequency",
        |p| p.trajectory.omega,
        |p, v| p.trajectory.omega = v,
    ),
    real(
        "ts",
        "s",
        false,
        Range::above(0.0),
        "controller sample time: resolution of the learning buffers (T must be a whole number of ts)",
        |p| p.sample_time,
        |p, v| p.sample_time = v,
    ),
    real(
        "gamma_margin",
        "1",
        false,
        Range::open(0.0, 1.0),
        "gamma_j is kept in [-1 + margin, 1 - margin] (beyond the paper)",
        |p| p.gamma_margin,
        |p, v| p.gamma_margin = v,
    ),
    real(
        "L_max",
        "N.m.s/rad",
        false,
        Range::above(0.0),
        "bound on lambda_max(L); default m_min/(2 ts) from the smallest inertia (beyond the paper)",
        |p| p.l_max,
        |p, v| p.l_max = v,
    ),
    real(
        "T_beta",
        "s",
        false,
        Range::at_least(0.0),
        "time over which beta leaves 1 at the end of a stop (beyond the paper)",
        |p| p.t_beta,
        |p, v| p.t_beta = v,
    ),
    real(
        "T_brake",
        "s",
        false,
        Range::at_least(0.0),
        "time over which q_dot_ref is braked to 0 when a stop begins (beyond the paper)",
        |p| p.t_brake,
        |p, v| p.t_brake = v,
    ),
    real(
        "tau_max",
        "N.m",
        true,
        Range::above(0.0),
        "supervisor: per-joint torque limit",
        |p| p.tau_max,
        |p, v| p.tau_max = v,
    ),
    real(
        "q1_min",
        "rad",
        false,
        Range::closed(-PI, PI),
        "supervisor: hip range, lower",
        |p| p.q_min[0],
        |p, v| p.q_min[0] = v,
    ),
    real(
        "q1_max",
        "rad",
        false,
        Range::closed(-PI, PI),
        "supervisor: hip range, upper",
        |p| p.q_max[0],
        |p, v| p.q_max[0] = v,
    ),
    real(
        "q2_min",
        "rad",
        false,
        Range::closed(-PI, PI),
        "supervisor: knee range, lower",
        |p| p.q_min[1],
        |p, v| p.q_min[1] = v,
    ),
    real(
        "q2_max",
        "rad",
        false,
        Range::closed(-PI, PI),
        "supervisor: knee range, upper",
        |p| p.q_max[1],
        |p, v| p.q_max[1] = v,
    ),
    real(
        "dq_max",
        "rad/s",
        true,
        Range::above(0.0),
        "supervisor: per-joint speed limit",
        |p| p.dq_max,
        |p, v| p.dq_max = v,
    ),
    real(
        "Fh_max",
        "N",
        true,
        Range::open_closed(0.0, FORCE_LIMIT),
        "supervisor: interaction force limit",
        |p| p.fh_max,
        |p, v| p.fh_max = v,
    ),
    real(
        "resume_speed",
        "rad/s",
        false,
        Range::above(0.0),
        "speed of the return to the path after resume",
        |p| p.resume_speed,
        |p, v| p.resume_speed = v,
    ),
    real(
        "I1c",
        "kg.m2",
        false,
        Range::at_least(0.0),
        "thigh inertia about its centre of mass (reference term model; Eq 55: 0)",
        |p| p.robot.i1c,
        |p, v| p.robot.i1c = v,
    ),
    real(
        "I2c",
        "kg.m2",
        false,
        Range::at_least(0.0),
        "calf inertia about its centre of mass (reference term model; Eq 55: 0)",
        |p| p.robot.i2c,
        |p, v| p.robot.i2c = v,
    ),
    real(
        "Gamma_inertia",
        "N.m.s4/rad3",
        false,
        Range::at_least(0.0),
        "adaptation gain of the inertial estimates theta_hat1-3 (0: not adapted)",
        |p| p.adaptation.gain_inertia,
        |p, v| p.adaptation.gain_inertia = v,
    ),
    real(
        "Gamma_gravity",
        "N.m/rad",
        false,
        Range::at_least(0.0),
        "adaptation gain of the gravity estimates theta_hat4-5",
        |p| p.adaptation.gain_gravity,
        |p, v| p.adaptation.gain_gravity = v,
    ),
    real(
        "Gamma_friction",
        "N.m.s/rad3",
        false,
        Range::at_least(0.0),
        "adaptation gain of the viscous friction estimates theta_hat6-7",
        |p| p.adaptation.gain_friction,
        |p, v| p.adaptation.gain_friction = v,
    ),
    real(
        "Gamma_stiffness",
        "N.m/rad3",
        false,
        Range::at_least(0.0),
        "adaptation gain of the joint stiffness estimates theta_hat8-9",
        |p| p.adaptation.gain_stiffness,
        |p, v| p.adaptation.gain_stiffness = v,
    ),
    real(
        "Gamma_offset",
        "N.m/rad",
        false,
        Range::at_least(0.0),
        "adaptation gain of the constant joint torque estimates theta_hat10-11",
        |p| p.adaptation.gain_offset,
        |p, v| p.adaptation.gain_offset = v,
    ),
    real(
        "theta_ratio_min",
        "1",
        false,
        Range::open_closed(0.0, 1.0),
        "theta_hat1-5 stay at or above this ratio of their nominal values, in (0, 1]",
        |p| p.adaptation.ratio_min,
        |p, v| p.adaptation.ratio_min = v,
    ),
    real(
        "theta_ratio_max",
        "1",
        false,
        Range::at_least(1.0),
        "theta_hat1-5 stay at or below this ratio of their nominal values, >= 1",
        |p| p.adaptation.ratio_max,
        |p, v| p.adaptation.ratio_max = v,
    ),
    real(
        "friction_max",
        "N.m.s/rad",
        false,
        Range::at_least(0.0),
        "upper bound of the viscous friction estimates (lower bound 0)",
        |p| p.adaptation.friction_max,
        |p, v| p.adaptation.friction_max = v,
    ),
    real(
        "stiffness_max",
        "N.m/rad",
        false,
        Range::at_least(0.0),
        "upper bound of the joint stiffness estimates (lower bound 0)",
        |p| p.adaptation.stiffness_max,
        |p, v| p.adaptation.stiffness_max = v,
    ),
    real(
        "offset_max",
        "N.m",
        false,
        Range::at_least(0.0),
        "bound on the magnitude of the constant joint torque estimates",
        |p| p.adaptation.offset_max,
        |p, v| p.adaptation.offset_max = v,
    ),
    real(
        "hold_lambda",
        "1/s",
        false,
        Range::above(0.0),
        "position gain of the stop's hold: q_dot_ref = q_dot_brake + hold_lambda (q_hold - q)",
        |p| p.hold_lambda,
        |p, v| p.hold_lambda = v,
    ),
    real(
        "hold_bandwidth",
        "1/s",
        false,
        Range::above(0.0),
        "speed-loop bandwidth of the hold: L = hold_bandwidth * M_hat(q) in a stop; > hold_lambda, <= 1/(4 ts)",
        |p| p.hold_bandwidth,
        |p, v| p.hold_bandwidth = v,
    ),
    real(
        "observer_gain",
        "1/s",
        false,
        Range::at_least(0.0),
        "bandwidth of the momentum observer of the torque the estimated model does not explain (cancelled in patient-dominant mode), <= 1/(2 ts)",
        |p| p.observer_gain,
        |p, v| p.observer_gain = v,
    ),
    real(
        "release_force",
        "N",
        true,
        Range::above(0.0),
        "with adapt, no safety-stop is left while |Fh| exceeds this (a push that caused it goes on)",
        |p| p.release_force,
        |p, v| p.release_force = v,
    ),
    real(
        "stop_hysteresis",
        "rad",
        false,
        Range::at_least(0.0),
        "with adapt, a stop of Eq 8 begins at |e| >= a + stop_hysteresis (and ends at |e| < a), so that sensor noise cannot flicker it",
        |p| p.stop_hysteresis,
        |p, v| p.stop_hysteresis = v,
    ),
    real(
        "L0_11",
        "N.m.s/rad",
        true,
        Range::ANY,
        "L0, initial sliding gain (Table 1), symmetric positive definite",
        |p| p.l0[(0, 0)],
        |p, v| p.l0[(0, 0)] = v,
    ),
    real(
        "L0_12",
        "N.m.s/rad",
        true,
        Range::ANY,
        "L0, initial sliding gain (Table 1), symmetric positive definite",
        |p| p.l0[(0, 1)],
        |p, v| p.l0[(0, 1)] = v,
    ),
    real(
        "L0_21",
        "N.m.s/rad",
        true,
        Range::ANY,
        "L0, initial sliding gain (Table 1), symmetric positive definite",
        |p| p.l0[(1, 0)],
        |p, v| p.l0[(1, 0)] = v,
    ),
    real(
        "L0_22",
        "N.m.s/rad",
        true,
        Range::ANY,
        "L0, initial sliding gain (Table 1), symmetric positive definite",
        |p| p.l0[(1, 1)],
        |p, v| p.l0[(1, 1)] = v,
    ),
    real(
        "Q_K_11",
        "N.m.s/rad3",
        false,
        Range::ANY,
        "Q_K, stiffness learning rate (Eq 16)",
        |p| p.q_k[(0, 0)],
        |p, v| p.q_k[(0, 0)] = v,
    ),
    real(
        "Q_K_12",
        "N.m.s/rad3",
        false,
        Range::ANY,
        "Q_K, stiffness learning rate (Eq 16)",
        |p| p.q_k[(0, 1)],
        |p, v| p.q_k[(0, 1)] = v,
    ),
    real(
        "Q_K_21",
        "N.m.s/rad3",
        false,
        Range::ANY,
        "Q_K, stiffness learning rate (Eq 16)",
        |p| p.q_k[(1, 0)],
        |p, v| p.q_k[(1, 0)] = v,
    ),
    real(
        "Q_K_22",
        "N.m.s/rad3",
        false,
        Range::ANY,
        "Q_K, stiffness learning rate (Eq 16)",
        |p| p.q_k[(1, 1)],
        |p, v| p.q_k[(1, 1)] = v,
    ),
    real(
        "Q_D_11",
        "N.m.s2/rad3",
        false,
        Range::ANY,
        "Q_D, damping learning rate (Eq 16)",
        |p| p.q_d[(0, 0)],
        |p, v| p.q_d[(0, 0)] = v,
    ),
    real(
        "Q_D_12",
        "N.m.s2/rad3",
        false,
        Range::ANY,
        "Q_D, damping learning rate (Eq 16)",
        |p| p.q_d[(0, 1)],
        |p, v| p.q_d[(0, 1)] = v,
    ),
    real(
        "Q_D_21",
        "N.m.s2/rad3",
        false,
        Range::ANY,
        "Q_D, damping learning rate (Eq 16)",
        |p| p.q_d[(1, 0)],
        |p, v| p.q_d[(1, 0)] = v,
    ),
    real(
        "Q_D_22",
        "N.m.s2/rad3",
        false,
        Range::ANY,
        "Q_D, damping learning rate (Eq 16)",
        |p| p.q_d[(1, 1)],
        |p, v| p.q_d[(1, 1)] = v,
    ),
    real(
        "Q_tauc_11",
        "1",
        false,
        Range::ANY,
        "Q_tauc, compensation learning rate (Eq 16), applied to s in N.m per rad/s",
        |p| p.q_tc[(0, 0)],
        |p, v| p.q_tc[(0, 0)] = v,
    ),
    real(
        "Q_tauc_12",
        "1",
        false,
        Range::ANY,
        "Q_tauc, compensation learning rate (Eq 16), applied to s in N.m per rad/s",
        |p| p.q_tc[(0, 1)],
        |p, v| p.q_tc[(0, 1)] = v,
    ),
    real(
        "Q_tauc_21",
        "1",
        false,
        Range::ANY,
        "Q_tauc, compensation learning rate (Eq 16), applied to s in N.m per rad/s",
        |p| p.q_tc[(1, 0)],
        |p, v| p.q_tc[(1, 0)] = v,
    ),
    real(
        "Q_tauc_22",
        "1",
        false,
        Range::ANY,
        "Q_tauc, compensation learning rate (Eq 16), applied to s in N.m per rad/s",
        |p| p.q_tc[(1, 1)],
        |p, v| p.q_tc[(1, 1)] = v,
    ),
    real(
        "M_im_11",
        "kg.m2",
        false,
        Range::ANY,
        "M_im, admittance inertia (Eq 20)",
        |p| p.m_im[(0, 0)],
        |p, v| p.m_im[(0, 0)] = v,
    ),
    real(
        "M_im_12",
        "kg.m2",
        false,
        Range::ANY,
        "M_im, admittance inertia (Eq 20)",
        |p| p.m_im[(0, 1)],
        |p, v| p.m_im[(0, 1)] = v,
    ),
    real(
        "M_im_21",
        "kg.m2",
        false,
        Range::ANY,
        "M_im, admittance inertia (Eq 20)",
        |p| p.m_im[(1, 0)],
        |p, v| p.m_im[(1, 0)] = v,
    ),
    real(
        "M_im_22",
        "kg.m2",
        false,
        Range::ANY,
        "M_im, admittance inertia (Eq 20)",
        |p| p.m_im[(1, 1)],
        |p, v| p.m_im[(1, 1)] = v,
    ),
    real(
        "B_im_11",
        "N.m.s/rad",
        false,
        Range::ANY,
        "B_im, admittance damping (Eq 20)",
        |p| p.b_im[(0, 0)],
        |p, v| p.b_im[(0, 0)] = v,
    ),
    real(
        "B_im_12",
        "N.m.s/rad",
        false,
        Range::ANY,
        "B_im, admittance damping (Eq 20)",
        |p| p.b_im[(0, 1)],
        |p, v| p.b_im[(0, 1)] = v,
    ),
    real(
        "B_im_21",
        "N.m.s/rad",
        false,
        Range::ANY,
        "B_im, admittance damping (Eq 20)",
        |p| p.b_im[(1, 0)],
        |p, v| p.b_im[(1, 0)] = v,
    ),
    real(
        "B_im_22",
        "N.m.s/rad",
        false,
        Range::ANY,
        "B_im, admittance damping (Eq 20)",
        |p| p.b_im[(1, 1)],
        |p, v| p.b_im[(1, 1)] = v,
    ),
    real(
        "A_11",
        "1/s",
        false,
        Range::ANY,
        "A, error gain of q_dot_ref (Eq 3)",
        |p| p.a_gain[(0, 0)],
        |p, v| p.a_gain[(0, 0)] = v,
    ),
    real(
        "A_12",
        "1/s",
        false,
        Range::ANY,
        "A, error gain of q_dot_ref (Eq 3)",
        |p| p.a_gain[(0, 1)],
        |p, v| p.a_gain[(0, 1)] = v,
    ),
    real(
        "A_21",
        "1/s",
        false,
        Range::ANY,
        "A, error gain of q_dot_ref (Eq 3)",
        |p| p.a_gain[(1, 0)],
        |p, v| p.a_gain[(1, 0)] = v,
    ),
    real(
        "A_22",
        "1/s",
        false,
        Range::ANY,
        "A, error gain of q_dot_ref (Eq 3)",
        |p| p.a_gain[(1, 1)],
        |p, v| p.a_gain[(1, 1)] = v,
    ),
];

/// The Boolean parameters, in the FMU's value-reference order.
pub const BOOLEAN_PARAMS: &[ParamSpec<bool>] = &[
    boolean(
        "adapt",
        "estimate the leg's model online, hold the posture in every stop and cancel the torque the model misses in patient-dominant mode (true); false: the paper's law, whose stop only damps",
        |p| p.adapt,
        |p, v| p.adapt = v,
    ),
    boolean(
        "D_learning_consistent",
        "learn D from s*edot^T (consistent with D multiplying edot in Eq 3) instead of Eq 16's s*e^T (default false: the paper)",
        |p| p.d_learning_consistent,
        |p, v| p.d_learning_consistent = v,
    ),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_defaults_lie_in_their_ranges() {
        let p = Params::default();
        let mut names = std::collections::HashSet::new();
        for spec in REAL_PARAMS {
            assert!(names.insert(spec.name), "{} twice", spec.name);
            assert!(spec.range.contains((spec.get)(&p)), "{}", spec.name);
        }
        for spec in BOOLEAN_PARAMS {
            assert!(names.insert(spec.name), "{} twice", spec.name);
        }
    }

    #[test]
    fn every_setter_writes_what_its_getter_reads_and_nothing_else() {
        let d = Params::default();
        for (i, spec) in REAL_PARAMS.iter().enumerate() {
            let mut p = Params::default();
            let v = 1000.0 + i as f64;
            (spec.set)(&mut p, v);
            assert_eq!((spec.get)(&p), v, "{}", spec.name);
            for other in REAL_PARAMS.iter().filter(|o| o.name != spec.name) {
                let (now, before) = ((other.get)(&p), (other.get)(&d));
                assert_eq!(
                    now.to_bits(),
                    before.to_bits(),
                    "{} moved {}",
                    spec.name,
                    other.name
                );
            }
        }
        for spec in BOOLEAN_PARAMS {
            let mut p = Params::default();
            let v = !(spec.get)(&p);
            (spec.set)(&mut p, v);
            assert_eq!((spec.get)(&p), v, "{}", spec.name);
        }
    }

    #[test]
    fn ranges_read_as_their_rule() {
        assert!(Range::above(0.0).contains(1e-300));
        assert!(!Range::above(0.0).contains(0.0));
        assert!(Range::at_least(0.0).contains(0.0));
        assert!(!Range::ANY.contains(f64::NAN));
        assert!(!Range::open_closed(0.0, 1.0).contains(0.0));
        assert!(Range::open_closed(0.0, 1.0).contains(1.0));
        assert_eq!(Range::open(0.0, 1.0).to_string(), "must lie in (0, 1)");
        assert_eq!(Range::above(0.0).to_string(), "must be a finite number > 0");
        assert_eq!(Range::closed(-1.0, 2.0).max(), Some(2.0));
    }
}
