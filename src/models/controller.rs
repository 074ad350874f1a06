//! RehabController: the FMU face of [`MultiModeController`]. Its variable table is the one
//! source of truth for the value references, the getters and setters, and
//! modelDescription.xml.

use super::table::{self, fixed_bool, out_int, out_real, real_input};
use crate::controller::adaptation::PARAMETERS;
use crate::controller::events::{EventKind, Reason};
use crate::controller::params::Params;
use crate::controller::supervisor::Sample;
use crate::controller::{Command, MultiModeController};
use crate::fmi::lasting::Lasting;
use crate::fmi::model::{EventSink, FmuModel, ModelInfo, StepOutcome};
use crate::fmi::variables::{Access, Causality, Initial, LogCategory, Variability, Variable};
use crate::plant::leg::Q0;
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};
use std::path::Path;

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RehabController {
    ctrl: MultiModeController,
    input: Sample,
    out: Command,
}

impl RehabController {
    fn decode(bytes: &[u8]) -> Result<RehabController, String> {
        postcard::from_bytes(bytes)
            .map_err(|e| format!("RehabController state does not decode: {e}"))
    }

    fn p(&self) -> &Params {
        self.ctrl.params()
    }
    fn pm(&mut self) -> &mut Params {
        self.ctrl.params_mut()
    }
}

static INFO: ModelInfo = ModelInfo {
    model_name: "RehabController",
    model_identifier: "RehabController",
    description: "Multi-mode adaptive controller for a lower-limb rehabilitation robot \
        (Liang et al. 2024): robot-dominant, patient-dominant and safety-stop modes. \
        Samples its inputs at the start of each step and holds tau over the step.",
    units: table::UNITS,
    default_experiment: (0.0, 280.0, 0.001),
    can_handle_variable_communication_step_size: true,
    can_get_and_set_fmu_state: true,
    can_serialize_fmu_state: true,
};

/// A Real parameter bound to a field of `Params`.
macro_rules! par {
    ($name:literal, $var:ident, $unit:expr, $desc:literal, |$p:ident| $place:expr) => {
        Variable {
            name: $name,
            causality: Causality::Parameter,
            variability: Variability::$var,
            initial: None,
            unit: $unit,
            description: $desc,
            min: None,
            max: None,
            depends_on: None,
            access: Access::Real(
                |m: &RehabController| {
                    let $p = m.p();
                    $place
                },
                Some(|m: &mut RehabController, v: f64| {
                    let $p = m.pm();
                    $place = v;
                }),
            ),
        }
    };
}

/// The four entries of a 2×2 matrix parameter, `NAME_11` … `NAME_22`.
macro_rules! mat {
    ($v:ident, $var:ident, $unit:expr, $desc:literal, $field:ident, $n11:literal, $n12:literal, $n21:literal, $n22:literal) => {{
        $v.push(par!($n11, $var, $unit, $desc, |p| p.$field[(0, 0)]));
        $v.push(par!($n12, $var, $unit, $desc, |p| p.$field[(0, 1)]));
        $v.push(par!($n21, $var, $unit, $desc, |p| p.$field[(1, 0)]));
        $v.push(par!($n22, $var, $unit, $desc, |p| p.$field[(1, 1)]));
    }};
}

fn table() -> Vec<Variable<RehabController>> {
    let none: Option<&'static [&'static str]> = Some(&[]);
    let mut v: Vec<Variable<RehabController>> = vec![
        real_input(
            "q1",
            "rad",
            "measured hip angle (from the horizontal)",
            |m| m.input.q[0],
            |m, x| m.input.q[0] = x,
        ),
        real_input(
            "q2",
            "rad",
            "measured knee angle (relative to the thigh)",
            |m| m.input.q[1],
            |m, x| m.input.q[1] = x,
        ),
        real_input(
            "dq1",
            "rad/s",
            "measured hip speed",
            |m| m.input.dq[0],
            |m, x| m.input.dq[0] = x,
        ),
        real_input(
            "dq2",
            "rad/s",
            "measured knee speed",
            |m| m.input.dq[1],
            |m, x| m.input.dq[1] = x,
        ),
        real_input(
            "Fh_x",
            "N",
            "interaction force at the robot end, x (sagittal plane)",
            |m| m.input.fh[0],
            |m, x| m.input.fh[0] = x,
        ),
        real_input(
            "Fh_y",
            "N",
            "interaction force at the robot end, y (sagittal plane)",
            |m| m.input.fh[1],
            |m, x| m.input.fh[1] = x,
        ),
        Variable {
            name: "resume",
            causality: Causality::Input,
            variability: Variability::Discrete,
            initial: None,
            unit: None,
            description: "request to leave a safety-stop by returning to the path at limited speed",
            min: None,
            max: None,
            depends_on: None,
            access: Access::Boolean(|m| m.input.resume, Some(|m, x| m.input.resume = x)),
        },
        out_real(
            "tau1",
            "N.m",
            "actuation torque tau_r, hip (Eq 3), held over the step",
            |m| m.out.tau[0],
            none,
        ),
        out_real(
            "tau2",
            "N.m",
            "actuation torque tau_r, knee (Eq 3), held over the step",
            |m| m.out.tau[1],
            none,
        ),
        out_real(
            "q_des1",
            "rad",
            "desired hip angle (Eq 56)",
            |m| m.out.q_des[0],
            none,
        ),
        out_real(
            "q_des2",
            "rad",
            "desired knee angle (Eq 56)",
            |m| m.out.q_des[1],
            none,
        ),
        out_real(
            "dq_des1",
            "rad/s",
            "desired hip speed (Eq 56)",
            |m| m.out.dq_des[0],
            none,
        ),
        out_real(
            "dq_des2",
            "rad/s",
            "desired knee speed (Eq 56)",
            |m| m.out.dq_des[1],
            none,
        ),
        out_real(
            "alpha",
            "1",
            "robot-patient mode shift factor (Eq 9-10)",
            |m| m.out.alpha,
            none,
        ),
        out_real(
            "beta",
            "1",
            "stop mode shift factor (Eq 8, gentle exit)",
            |m| m.out.beta,
            none,
        ),
        out_int(
            "mode",
            "0 safety-stop, 1 robot-dominant, 2 patient-dominant",
            |m| m.out.mode as i32,
            none,
        ),
        out_int(
            "cycle",
            "task cycle index j, from 1",
            |m| m.out.cycle as i32,
            none,
        ),
        out_real(
            "r_par",
            "N",
            "force evaluation along the path of the last completed cycle (Eq 4)",
            |m| m.out.r_par,
            none,
        ),
        out_real(
            "r_ort",
            "N",
            "force evaluation across the path of the last completed cycle (Eq 5)",
            |m| m.out.r_ort,
            none,
        ),
        out_real(
            "eta",
            "1",
            "assistance factor eta_j (Eq 14)",
            |m| m.out.eta,
            none,
        ),
        out_real(
            "gamma",
            "1",
            "iterative learning factor gamma_j (Eq 17), kept in (-1, 1)",
            |m| m.out.gamma,
            none,
        ),
        out_real(
            "e_norm",
            "rad",
            "tracking error norm |q_d - q|",
            |m| m.out.e_norm,
            none,
        ),
        out_real(
            "lambda_min_L",
            "N.m.s/rad",
            "smallest eigenvalue of the sliding gain L",
            |m| m.out.lambda_min_l,
            none,
        ),
        out_real(
            "lambda_max_L",
            "N.m.s/rad",
            "largest eigenvalue of the sliding gain L",
            |m| m.out.lambda_max_l,
            none,
        ),
        out_real(
            "K_norm",
            "N.m/rad",
            "Frobenius norm of the learned stiffness K(t) (Eq 16)",
            |m| m.out.k_norm,
            none,
        ),
        out_real(
            "D_norm",
            "N.m.s/rad",
            "Frobenius norm of the learned damping D(t) (Eq 16)",
            |m| m.out.d_norm,
            none,
        ),
        out_real(
            "tauc_norm",
            "N.m",
            "norm of the compensation torque tau_c",
            |m| m.out.tau_c_norm,
            none,
        ),
        out_real(
            "dq_h1",
            "rad/s",
            "admittance speed q_dot_h, hip (Eq 20)",
            |m| m.out.dq_h[0],
            none,
        ),
        out_real(
            "dq_h2",
            "rad/s",
            "admittance speed q_dot_h, knee (Eq 20)",
            |m| m.out.dq_h[1],
            none,
        ),
        out_real(
            "dq_ref1",
            "rad/s",
            "reference speed q_dot_ref, hip",
            |m| m.out.dq_ref[0],
            none,
        ),
        out_real(
            "dq_ref2",
            "rad/s",
            "reference speed q_dot_ref, knee",
            |m| m.out.dq_ref[1],
            none,
        ),
        Variable {
            name: "supervisor_stop",
            causality: Causality::Output,
            variability: Variability::Discrete,
            initial: Some(Initial::Calculated),
            unit: None,
            description: "true while the safety supervisor holds the robot in safety-stop",
            min: None,
            max: None,
            depends_on: none,
            access: Access::Boolean(|m| m.out.fault.is_some(), None),
        },
    ];
    v.extend([
        par!("a", Tunable, Some("rad"), "safety-stop threshold on |e| (Eq 8)", |p| p.a),
        par!("b", Tunable, Some("rad"), "lower edge of beta's band (Eq 8), b < a", |p| p.b),
        par!("c", Tunable, Some("N"), "r_par above which the patient leads (Eq 9)", |p| p.c),
        par!("d", Tunable, Some("N"), "r_par below which the robot leads fully (Eq 9), d < c", |p| p.d),
        par!("T_smo", Fixed, Some("s"), "smoothing time of alpha (Eq 10)", |p| p.t_smo),
        par!("r_par_min", Tunable, Some("N"), "lower r_par bound of Eq 15", |p| p.r_par_min),
        par!("r_par_max", Tunable, Some("N"), "upper r_par bound of Eq 15", |p| p.r_par_max),
        par!("eta_up", Fixed, Some("1"), "eta when r_par < r_par_min (Eq 57)", |p| p.eta_up),
        par!("eta_down", Fixed, Some("1"), "eta when r_par > r_par_max (Eq 57)", |p| p.eta_down),
        par!("r_ort_min", Tunable, Some("N"), "lower |r_ort| bound of Eq 17", |p| p.r_ort_min),
        par!("r_ort_max", Tunable, Some("N"), "upper |r_ort| bound of Eq 17", |p| p.r_ort_max),
        par!("zeta_up", Fixed, Some("1"), "zeta when |r_ort| < r_ort_min (Eq 58)", |p| p.zeta_up),
        par!("zeta_down", Fixed, Some("1"), "zeta when |r_ort| > r_ort_max (Eq 58)", |p| p.zeta_down),
        par!("T", Fixed, Some("s"), "task period", |p| p.period),
        par!("s_min", Fixed, Some("rad/s"), "s_min of Eq 22", |p| p.s_min),
        par!("theta_c", Fixed, Some("rad"), "theta_c of Eq 23, in (0, pi/2)", |p| p.theta_c),
        par!("r1_par", Fixed, Some("N"), "r_1^par, the evaluation of cycle 1 (Table 1)", |p| p.r1_par),
        par!("r1_ort", Fixed, Some("N"), "r_1^ort, the evaluation of cycle 1 (Table 1)", |p| p.r1_ort),
        par!("m1", Fixed, Some("kg"), "thigh mass (reference term model)", |p| p.robot.m1),
        par!("m2", Fixed, Some("kg"), "calf mass (reference term model)", |p| p.robot.m2),
        par!("l1", Fixed, Some("m"), "thigh length", |p| p.robot.l1),
        par!("l2", Fixed, Some("m"), "calf length", |p| p.robot.l2),
        par!("lc1", Fixed, Some("m"), "hip to thigh centre of mass", |p| p.robot.lc1),
        par!("lc2", Fixed, Some("m"), "knee to calf centre of mass", |p| p.robot.lc2),
        par!("g", Fixed, Some("m/s2"), "acceleration of gravity", |p| p.robot.g),
        par!("qd_offset1", Fixed, Some("rad"), "Eq 56: q_d1 = qd_offset1 - qd_amp1 cos(qd_omega t)", |p| p.trajectory.offset[0]),
        par!("qd_offset2", Fixed, Some("rad"), "Eq 56: q_d2 = qd_offset2 + qd_amp2 sin(qd_omega t)", |p| p.trajectory.offset[1]),
        par!("qd_amp1", Fixed, Some("rad"), "Eq 56 amplitude, hip", |p| p.trajectory.amplitude[0]),
        par!("qd_amp2", Fixed, Some("rad"), "Eq 56 amplitude, knee", |p| p.trajectory.amplitude[1]),
        par!("qd_omega", Fixed, Some("rad/s"), "Eq 56 angular frequency", |p| p.trajectory.omega),
        par!("ts", Fixed, Some("s"), "controller sample time: resolution of the learning buffers (T must be a whole number of ts)", |p| p.sample_time),
        par!("gamma_margin", Fixed, Some("1"), "gamma_j is kept in [-1 + margin, 1 - margin] (beyond the paper)", |p| p.gamma_margin),
        par!("L_max", Fixed, Some("N.m.s/rad"), "bound on lambda_max(L); default m_min/(2 ts) from the smallest inertia (beyond the paper)", |p| p.l_max),
        par!("T_beta", Fixed, Some("s"), "time over which beta leaves 1 at the end of a stop (beyond the paper)", |p| p.t_beta),
        par!("T_brake", Fixed, Some("s"), "time over which q_dot_ref is braked to 0 when a stop begins (beyond the paper)", |p| p.t_brake),
        par!("tau_max", Tunable, Some("N.m"), "supervisor: per-joint torque limit", |p| p.tau_max),
        par!("q1_min", Fixed, Some("rad"), "supervisor: hip range, lower", |p| p.q_min[0]),
        par!("q1_max", Fixed, Some("rad"), "supervisor: hip range, upper", |p| p.q_max[0]),
        par!("q2_min", Fixed, Some("rad"), "supervisor: knee range, lower", |p| p.q_min[1]),
        par!("q2_max", Fixed, Some("rad"), "supervisor: knee range, upper", |p| p.q_max[1]),
        par!("dq_max", Tunable, Some("rad/s"), "supervisor: per-joint speed limit", |p| p.dq_max),
        par!("Fh_max", Tunable, Some("N"), "supervisor: interaction force limit", |p| p.fh_max),
        par!("resume_speed", Fixed, Some("rad/s"), "speed of the return to the path after resume", |p| p.resume_speed),
        par!("I1c", Fixed, Some("kg.m2"), "thigh inertia about its centre of mass (reference term model; Eq 55: 0)", |p| p.robot.i1c),
        par!("I2c", Fixed, Some("kg.m2"), "calf inertia about its centre of mass (reference term model; Eq 55: 0)", |p| p.robot.i2c),
        par!("Gamma_inertia", Fixed, Some("N.m.s4/rad3"), "adaptation gain of the inertial estimates theta_hat1-3 (0: not adapted)", |p| p.adaptation.gain_inertia),
        par!("Gamma_gravity", Fixed, Some("N.m/rad"), "adaptation gain of the gravity estimates theta_hat4-5", |p| p.adaptation.gain_gravity),
        par!("Gamma_friction", Fixed, Some("N.m.s/rad3"), "adaptation gain of the viscous friction estimates theta_hat6-7", |p| p.adaptation.gain_friction),
        par!("Gamma_stiffness", Fixed, Some("N.m/rad3"), "adaptation gain of the joint stiffness estimates theta_hat8-9", |p| p.adaptation.gain_stiffness),
        par!("Gamma_offset", Fixed, Some("N.m/rad"), "adaptation gain of the constant joint torque estimates theta_hat10-11", |p| p.adaptation.gain_offset),
        par!("theta_ratio_min", Fixed, Some("1"), "theta_hat1-5 stay at or above this ratio of their nominal values, in (0, 1]", |p| p.adaptation.ratio_min),
        par!("theta_ratio_max", Fixed, Some("1"), "theta_hat1-5 stay at or below this ratio of their nominal values, >= 1", |p| p.adaptation.ratio_max),
        par!("friction_max", Fixed, Some("N.m.s/rad"), "upper bound of the viscous friction estimates (lower bound 0)", |p| p.adaptation.friction_max),
        par!("stiffness_max", Fixed, Some("N.m/rad"), "upper bound of the joint stiffness estimates (lower bound 0)", |p| p.adaptation.stiffness_max),
        par!("offset_max", Fixed, Some("N.m"), "bound on the magnitude of the constant joint torque estimates", |p| p.adaptation.offset_max),
        par!("hold_lambda", Fixed, Some("1/s"), "position gain of the stop's hold: q_dot_ref = q_dot_brake + hold_lambda (q_hold - q)", |p| p.hold_lambda),
        par!("hold_bandwidth", Fixed, Some("1/s"), "speed-loop bandwidth of the hold: L = hold_bandwidth * M_hat(q) in a stop; > hold_lambda, <= 1/(4 ts)", |p| p.hold_bandwidth),
        par!("observer_gain", Fixed, Some("1/s"), "bandwidth of the momentum observer of the torque the estimated model does not explain (cancelled in patient-dominant mode), <= 1/(2 ts)", |p| p.observer_gain),
        par!("release_force", Tunable, Some("N"), "with adapt, no safety-stop is left while |Fh| exceeds this (a push that caused it goes on)", |p| p.release_force),
        par!("stop_hysteresis", Fixed, Some("rad"), "with adapt, a stop of Eq 8 begins at |e| >= a + stop_hysteresis (and ends at |e| < a), so that sensor noise cannot flicker it", |p| p.stop_hysteresis),
    ]);
    mat!(
        v,
        Tunable,
        Some("N.m.s/rad"),
        "L0, initial sliding gain (Table 1), symmetric positive definite",
        l0,
        "L0_11",
        "L0_12",
        "L0_21",
        "L0_22"
    );
    mat!(
        v,
        Fixed,
        Some("N.m.s/rad3"),
        "Q_K, stiffness learning rate (Eq 16)",
        q_k,
        "Q_K_11",
        "Q_K_12",
        "Q_K_21",
        "Q_K_22"
    );
    mat!(
        v,
        Fixed,
        Some("N.m.s2/rad3"),
        "Q_D, damping learning rate (Eq 16)",
        q_d,
        "Q_D_11",
        "Q_D_12",
        "Q_D_21",
        "Q_D_22"
    );
    mat!(
        v,
        Fixed,
        Some("1"),
        "Q_tauc, compensation learning rate (Eq 16), applied to s in N.m per rad/s",
        q_tc,
        "Q_tauc_11",
        "Q_tauc_12",
        "Q_tauc_21",
        "Q_tauc_22"
    );
    mat!(
        v,
        Fixed,
        Some("kg.m2"),
        "M_im, admittance inertia (Eq 20)",
        m_im,
        "M_im_11",
        "M_im_12",
        "M_im_21",
        "M_im_22"
    );
    mat!(
        v,
        Fixed,
        Some("N.m.s/rad"),
        "B_im, admittance damping (Eq 20)",
        b_im,
        "B_im_11",
        "B_im_12",
        "B_im_21",
        "B_im_22"
    );
    mat!(
        v,
        Fixed,
        Some("1/s"),
        "A, error gain of q_dot_ref (Eq 3)",
        a_gain,
        "A_11",
        "A_12",
        "A_21",
        "A_22"
    );
    macro_rules! theta_out {
        ($($i:literal $name:literal),*) => {$(
            v.push(out_real(
                $name,
                PARAMETERS[$i].1,
                PARAMETERS[$i].2,
                |m| m.ctrl.theta()[$i],
                none,
            ));
        )*};
    }
    v.push(out_real(
        "tau_dist1",
        "N.m",
        "torque on the hip that the estimated model does not explain (momentum observer); cancelled in patient-dominant mode",
        |m| m.ctrl.unexplained_torque()[0],
        none,
    ));
    v.push(out_real(
        "tau_dist2",
        "N.m",
        "torque on the knee that the estimated model does not explain (momentum observer); cancelled in patient-dominant mode",
        |m| m.ctrl.unexplained_torque()[1],
        none,
    ));
    theta_out!(
        0 "theta_hat1", 1 "theta_hat2", 2 "theta_hat3", 3 "theta_hat4", 4 "theta_hat5",
        5 "theta_hat6", 6 "theta_hat7", 7 "theta_hat8", 8 "theta_hat9", 9 "theta_hat10",
        10 "theta_hat11"
    );
    v.push(fixed_bool(
        "adapt",
        "estimate the leg's model online, hold the posture in every stop and cancel the torque the model misses in patient-dominant mode (true); false: the paper's law, whose stop only damps",
        |m| m.p().adapt,
        |m, x| m.pm().adapt = x,
    ));
    v.push(Variable {
        name: "D_learning_consistent",
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        initial: None,
        unit: None,
        description: "learn D from s*edot^T (consistent with D multiplying edot in Eq 3) instead of Eq 16's s*e^T (default false: the paper)",
        min: None,
        max: None,
        depends_on: None,
        access: Access::Boolean(
            |m| m.p().d_learning_consistent,
            Some(|m, x| m.pm().d_learning_consistent = x),
        ),
    });
    v
}

impl FmuModel for RehabController {
    fn info() -> &'static ModelInfo {
        &INFO
    }

    fn variables() -> &'static [Variable<Self>] {
        static VARS: Lasting<Vec<Variable<RehabController>>> = Lasting::new();
        VARS.get_or_init(table)
    }

    fn instantiate(_resources: Option<&Path>) -> Result<Self, String> {
        let mut ctrl = MultiModeController::new_unchecked(Params::default(), 0.0);
        let input = Sample {
            q: Vector2::new(Q0[0], Q0[1]),
            dq: Vector2::zeros(),
            fh: Vector2::zeros(),
            resume: false,
        };
        let out = ctrl.preview(0.0, &input);
        Ok(RehabController { ctrl, input, out })
    }

    fn refresh_outputs(&mut self) {
        // Parameters may be half-set in initialization mode; outputs follow once they are valid.
        if self.p().validate().is_ok() {
            self.out = self.ctrl.preview(0.0, &self.input);
        }
    }

    fn exit_initialization(&mut self, start_time: f64) -> Result<(), String> {
        self.ctrl
            .initialize(start_time)
            .map_err(|e| e.to_string())?;
        self.out = self.ctrl.preview(start_time, &self.input);
        Ok(())
    }

    fn validate_tunable(&self) -> Result<(), String> {
        self.p().validate().map_err(|e| e.to_string())
    }

    fn do_step(&mut self, t: f64, h: f64, log: &mut dyn EventSink) -> StepOutcome {
        let period = self.p().period;
        if h > period {
            return StepOutcome::Error(format!(
                "communicationStepSize = {h} s exceeds the task period T = {period} s: the \
                 controller samples once per step, and a longer step would skip whole cycles \
                 of evaluation and learning"
            ));
        }
        let into_cycle = self.ctrl.periods_into_cycle(t);
        if !(into_cycle > -1e-6 && into_cycle < 2.0) {
            return StepOutcome::Error(format!(
                "the communication point t = {t} s lies {into_cycle} task periods into cycle \
                 {} of the controller's state; a restored FMU state must be one this FMU saved",
                self.ctrl.cycle()
            ));
        }
        let cmd = self.ctrl.step(t, h, &self.input);
        let mut outcome = StepOutcome::Ok;
        for e in cmd.events.iter() {
            let supervisor = matches!(
                e.kind,
                EventKind::ModeSwitch {
                    reason: Reason::Supervisor(_),
                    ..
                } | EventKind::SupervisorFault { .. }
            );
            if supervisor {
                outcome = StepOutcome::Warning;
                if log.enabled(LogCategory::StatusWarning) {
                    log.log(LogCategory::StatusWarning, format_args!("{e}"));
                }
            }
            if log.enabled(LogCategory::Events) {
                log.log(LogCategory::Events, format_args!("{e}"));
            }
        }
        self.out = cmd;
        outcome
    }

    fn snapshot(&self) -> Vec<u8> {
        postcard::to_allocvec(self).expect("the controller state serializes")
    }

    fn restore(&mut self, bytes: &[u8]) -> Result<(), String> {
        let m = Self::decode(bytes)?;
        m.p()
            .validate()
            .map_err(|e| format!("RehabController state holds invalid parameters: {e}"))?;
        *self = m;
        Ok(())
    }

    fn restore_before_initialization(&mut self, bytes: &[u8]) -> Result<(), String> {
        *self = Self::decode(bytes)?;
        Ok(())
    }
}
