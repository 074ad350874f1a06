//! Every parameter of the controller: Table 1 and Eqs 56–58 as defaults, plus the few the
//! product adds where the paper is unsafe or silent (docs/paper-flaws.md). `validate` is run before a
//! run starts and names the parameter and the rule it breaks.

use super::adaptation::AdaptParams;
use super::param_table::REAL_PARAMS;
use crate::dynamics::{max_eigenvalue, min_eigenvalue, Robot};
use crate::param_spec::out_of_range;
use crate::trajectory::Trajectory;
use nalgebra::Matrix2;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use std::fmt;

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Params {
    // --- mode shift factors, Eq 8–9 ---
    /// safety-stop threshold on ‖e‖, rad
    pub a: f64,
    /// lower edge of β's transition band, rad
    pub b: f64,
    /// r_par above which the patient leads, N
    pub c: f64,
    /// r_par below which the robot leads fully, N
    pub d: f64,
    /// smoothing time of α, Eq 10, s
    pub t_smo: f64,

    // --- assistance level, Eq 14–15 and 57 ---
    /// L_0, N·m·s/rad
    pub l0: Matrix2<f64>,
    pub r_par_min: f64,
    pub r_par_max: f64,
    /// η when r_par < r_par_min (Eq 57: 0.2)
    pub eta_up: f64,
    /// η when r_par > r_par_max (Eq 57: −0.2)
    pub eta_down: f64,

    // --- impedance learning, Eq 16–17 and 58 ---
    pub q_k: Matrix2<f64>,
    pub q_d: Matrix2<f64>,
    pub q_tc: Matrix2<f64>,
    pub r_ort_min: f64,
    pub r_ort_max: f64,
    /// ζ when |r_ort| < r_ort_min (Eq 58: 0.3)
    pub zeta_up: f64,
    /// ζ when |r_ort| > r_ort_max (Eq 58: −0.3)
    pub zeta_down: f64,
    /// task period T, s
    pub period: f64,

    // --- patient-dominant mode, Eq 20–23 ---
    pub m_im: Matrix2<f64>,
    pub b_im: Matrix2<f64>,
    /// s_min of Eq 22, rad/s
    pub s_min: f64,
    /// θ_c of Eq 23, rad
    pub theta_c: f64,

    // --- evaluation, Eq 4–5 ---
    /// r_1^par, N
    pub r1_par: f64,
    /// r_1^ort, N
    pub r1_ort: f64,

    /// A of q̇_ref (under Eq 3), 1/s
    pub a_gain: Matrix2<f64>,
    /// robot model of the reference term (Eq 55)
    pub robot: Robot,
    /// desired trajectory (Eq 56), when no table replaces it
    pub trajectory: Trajectory,
    /// the task period a table trajectory is run at (time-scaled), s; 0: the table's own
    /// period (its last t). Only with a table: Eq 56's period is T (with qd_omega).
    pub trajectory_period: f64,

    // --- beyond the paper ---
    /// controller sample time t_s, s: the resolution of the learning buffers over one period
    pub sample_time: f64,
    /// γ_j is kept in [−1 + m, 1 − m] (docs/paper-flaws.md #1)
    pub gamma_margin: f64,
    /// upper bound on λ_max(L), N·m·s/rad (docs/paper-flaws.md #2)
    pub l_max: f64,
    /// time over which β leaves 1 when a stop ends, s (docs/paper-flaws.md #3)
    pub t_beta: f64,
    /// time over which q̇_ref is brought to zero when a stop begins, s (0: the paper's damping only)
    pub t_brake: f64,
    /// learn D from s·ėᵀ (the consistent gradient) instead of Eq 16's s·eᵀ (docs/paper-flaws.md #4)
    pub d_learning_consistent: bool,

    // --- safety supervisor ---
    /// per-joint torque limit, N·m
    pub tau_max: f64,
    /// joint range, rad
    pub q_min: [f64; 2],
    pub q_max: [f64; 2],
    /// per-joint speed limit, rad/s
    pub dq_max: f64,
    /// interaction-force limit on ‖F_h‖, N
    pub fh_max: f64,
    /// speed of the return to the path after `resume`, rad/s
    pub resume_speed: f64,

    // --- any leg: the model estimated online, the stop that holds (docs/paper-flaws.md) ---
    /// estimate the leg's model online, hold the posture in a stop and keep patient-dominant
    /// mode on the patient's path; false gives the paper's law (a stop that only damps)
    pub adapt: bool,
    /// gains and bounds of the estimation
    pub adaptation: AdaptParams,
    /// Λ of the position hold in a stop: q̇_ref = q̇_brake + Λ·(q_hold − q), 1/s
    pub hold_lambda: f64,
    /// κ of the hold's sliding gain L = κ·M̂(q) (L of Eq 25 in a stop), 1/s
    pub hold_bandwidth: f64,
    /// bandwidth K_o of the observer of unexplained torque, cancelled in patient-dominant mode, 1/s
    pub observer_gain: f64,
    /// with adapt, a stop of Eq 8 begins at ‖e‖ ≥ a + this (it still ends at ‖e‖ < a), so
    /// that noise on ‖e‖ ≈ a cannot flicker it, rad
    pub stop_hysteresis: f64,
    /// with adapt, no stop is left while ‖F_h‖ exceeds this, N
    pub release_force: f64,
    /// the delay of the measured inputs beyond the communication step (a sensor's, a
    /// network's), s: the hold, the estimation and the observer keep their phase margin for
    /// it (loop_gains.rs)
    pub loop_delay: f64,
}

/// The most samples one task period may hold. The learning buffers keep 80 bytes per sample
/// and every FMU state copies them, so this bounds both at 80 MB (the paper's T = 10 s at
/// 1 ms is 10 000); beyond it a mistyped T or ts would ask for more memory than any machine
/// has, and a failed allocation aborts the whole process instead of answering an error.
pub const MAX_SAMPLES_PER_PERIOD: usize = 1_000_000;

fn diag(a: f64, b: f64) -> Matrix2<f64> {
    Matrix2::new(a, 0.0, 0.0, b)
}

impl Default for Params {
    fn default() -> Self {
        let robot = Robot::default();
        let sample_time = 1e-3;
        Params {
            a: PI / 12.0,
            b: PI / 18.0,
            c: -0.1,
            d: -0.4,
            t_smo: 1.7,
            l0: diag(4.0, 4.0),
            r_par_min: -2.0,
            r_par_max: -1.0,
            eta_up: 0.2,
            eta_down: -0.2,
            q_k: diag(50.0, 50.0),
            q_d: diag(10.0, 10.0),
            q_tc: diag(30.0, 30.0),
            r_ort_min: 0.1,
            r_ort_max: 0.5,
            zeta_up: 0.3,
            zeta_down: -0.3,
            period: 10.0,
            m_im: diag(120.0, 60.0),
            b_im: diag(60.0, 30.0),
            s_min: 0.008,
            theta_c: 4.0 * PI / 9.0,
            r1_par: -1.0,
            r1_ort: 0.0,
            a_gain: diag(10.0, 10.0),
            robot,
            trajectory: Trajectory::default(),
            trajectory_period: 0.0,
            sample_time,
            gamma_margin: 0.05,
            l_max: default_l_max(&robot, sample_time),
            t_beta: 2.0,
            t_brake: 0.5,
            d_learning_consistent: false,
            tau_max: 200.0,
            q_min: [-30f64.to_radians(), -150f64.to_radians()],
            q_max: [110f64.to_radians(), -5f64.to_radians()],
            dq_max: 3.0,
            fh_max: 150.0,
            resume_speed: 0.3,
            adapt: true,
            adaptation: AdaptParams::default(),
            hold_lambda: 40.0,
            hold_bandwidth: 100.0,
            observer_gain: 60.0,
            loop_delay: 0.0,
            stop_hysteresis: 1e-3,
            release_force: 20.0,
        }
    }
}

/// The default bound on λ_max(L). The sliding term L·s is a velocity feedback sampled every
/// t_s and held: per sample the speed error shrinks by the factor (1 − t_s·L/m) along an
/// inertia direction m, which oscillates beyond t_s·L/m = 1 and diverges beyond 2. With m the
/// smallest inertia of any posture and a factor 2 of margin to the oscillation limit,
/// λ_max(L) ≤ m_min / (2·t_s) (≈ 55 N·m·s/rad for Table 1 at 1 kHz).
pub fn default_l_max(robot: &Robot, sample_time: f64) -> f64 {
    robot.smallest_inertia() / (2.0 * sample_time)
}

/// A parameter that breaks a rule: its name (as the FMU calls it) and the rule.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamError {
    pub name: &'static str,
    pub rule: String,
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "parameter {}: {}", self.name, self.rule)
    }
}

impl std::error::Error for ParamError {}

fn fail(name: &'static str, rule: String) -> Result<(), ParamError> {
    Err(ParamError { name, rule })
}

fn spd(name: &'static str, m: &Matrix2<f64>) -> Result<(), ParamError> {
    if m.iter().any(|v| !v.is_finite()) {
        return fail(name, format!("must be finite, is {m:?}"));
    }
    if m[(0, 1)] != m[(1, 0)] {
        return fail(
            name,
            format!(
                "must be symmetric, but [1,2] = {} and [2,1] = {}",
                m[(0, 1)],
                m[(1, 0)]
            ),
        );
    }
    let lo = min_eigenvalue(m);
    if lo > 0.0 {
        Ok(())
    } else {
        fail(
            name,
            format!("must be positive definite, its smallest eigenvalue is {lo}"),
        )
    }
}

/// Why a task period cannot be one: it must be a whole number of samples `sample_time` (the
/// learning buffers hold one slot per sample) and at most [`MAX_SAMPLES_PER_PERIOD`] of them.
/// Said of T, or of a table trajectory's period.
pub fn period_rule(period: f64, sample_time: f64) -> Option<String> {
    let n = period / sample_time;
    if (n - n.round()).abs() > 1e-6 * n.max(1.0) || n.round() < 1.0 {
        return Some(format!(
            "must be a whole number of samples ts = {sample_time}, is {period} ({n} samples)"
        ));
    }
    if n.round() > MAX_SAMPLES_PER_PERIOD as f64 {
        return Some(format!(
            "must be at most {MAX_SAMPLES_PER_PERIOD} samples ts = {sample_time} (the learning \
             buffers hold one entry per sample), is {period} ({n} samples)"
        ));
    }
    None
}

impl Params {
    /// Check every rule; the first broken one is reported. First each parameter against its
    /// own range (the table of [`super::param_table`]), then the rules that tie several
    /// together.
    pub fn validate(&self) -> Result<(), ParamError> {
        if let Some((name, rule)) = out_of_range(REAL_PARAMS, self) {
            fail(name, rule)?;
        }
        if self.b >= self.a {
            fail("b", format!("must be < a = {}, is {}", self.a, self.b))?;
        }
        if self.d >= self.c {
            fail("d", format!("must be < c = {}, is {}", self.c, self.d))?;
        }
        if self.r_par_min > self.r_par_max {
            fail(
                "r_par_min",
                format!(
                    "must be <= r_par_max = {}, is {}",
                    self.r_par_max, self.r_par_min
                ),
            )?;
        }
        if self.r_ort_min > self.r_ort_max {
            fail(
                "r_ort_min",
                format!(
                    "must be <= r_ort_max = {}, is {}",
                    self.r_ort_max, self.r_ort_min
                ),
            )?;
        }
        if let Some(rule) = period_rule(self.period, self.sample_time) {
            fail("T", rule)?;
        }
        spd("L0", &self.l0)?;
        spd("Q_K", &self.q_k)?;
        spd("Q_D", &self.q_d)?;
        spd("Q_tauc", &self.q_tc)?;
        spd("M_im", &self.m_im)?;
        spd("B_im", &self.b_im)?;
        spd("A", &self.a_gain)?;
        let l0_max = max_eigenvalue(&self.l0);
        if self.l_max < l0_max {
            fail(
                "L_max",
                format!("must be >= lambda_max(L0) = {l0_max}, is {}", self.l_max),
            )?;
        }
        for (i, name_lo, name_hi) in [(0, "q1_min", "q1_max"), (1, "q2_min", "q2_max")] {
            if self.q_min[i] >= self.q_max[i] {
                fail(
                    name_lo,
                    format!(
                        "must be < {name_hi} = {}, is {}",
                        self.q_max[i], self.q_min[i]
                    ),
                )?;
            }
        }
        // L = κ·M̂ shrinks the speed error by (1 − κ·ts) per sample in every direction;
        // a quarter of the oscillation limit leaves room for a few samples of delay.
        if self.hold_bandwidth * self.sample_time > 0.25 {
            fail(
                "hold_bandwidth",
                format!(
                    "must be <= 1/(4 ts) = {} 1/s, is {}",
                    0.25 / self.sample_time,
                    self.hold_bandwidth
                ),
            )?;
        }
        // The estimate's integral action is stable in the hold when the speed loop is faster
        // than the position loop it serves (κ > Λ).
        if self.hold_bandwidth <= self.hold_lambda {
            fail(
                "hold_bandwidth",
                format!(
                    "must be > hold_lambda = {}, is {}",
                    self.hold_lambda, self.hold_bandwidth
                ),
            )?;
        }
        // r follows the torque by (1 − K_o·ts) per sample; a quarter of the limit of 2
        if self.observer_gain * self.sample_time > 0.5 {
            fail(
                "observer_gain",
                format!(
                    "must be <= 1/(2 ts) = {} 1/s, is {}",
                    0.5 / self.sample_time,
                    self.observer_gain
                ),
            )?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid() {
        Params::default().validate().unwrap();
    }

    #[test]
    fn default_l_bound_follows_from_inertia_and_sample_time() {
        let p = Params::default();
        let expected = p.robot.smallest_inertia() / (2.0 * p.sample_time);
        assert_eq!(p.l_max, expected);
        assert!(p.l_max > 50.0 && p.l_max < 60.0, "{}", p.l_max);
    }

    fn refused(mutate: impl FnOnce(&mut Params)) -> ParamError {
        let mut p = Params::default();
        mutate(&mut p);
        p.validate().expect_err("should be refused")
    }

    #[test]
    fn every_rule_is_refused_with_its_name() {
        type Mutation = Box<dyn FnOnce(&mut Params)>;
        let cases: Vec<(&str, Mutation)> = vec![
            ("b", Box::new(|p| p.b = p.a)),
            ("b", Box::new(|p| p.b = 1.0)),
            ("a", Box::new(|p| p.a = -0.1)),
            ("d", Box::new(|p| p.d = p.c)),
            ("r_par_min", Box::new(|p| p.r_par_min = 0.0)),
            ("r_ort_min", Box::new(|p| p.r_ort_min = 0.9)),
            ("T", Box::new(|p| p.period = 0.0)),
            ("T", Box::new(|p| p.period = 10.0005)),
            ("T", Box::new(|p| p.period = 1e7)),
            ("T", Box::new(|p| p.sample_time = 1e-300)),
            ("ts", Box::new(|p| p.sample_time = -1e-3)),
            ("L0", Box::new(|p| p.l0[(0, 0)] = -1.0)),
            ("L0", Box::new(|p| p.l0[(0, 1)] = 1.0)),
            ("Q_K", Box::new(|p| p.q_k = Matrix2::zeros())),
            ("Q_D", Box::new(|p| p.q_d[(1, 1)] = 0.0)),
            ("Q_tauc_11", Box::new(|p| p.q_tc[(0, 0)] = f64::NAN)),
            ("M_im", Box::new(|p| p.m_im = diag(1.0, -1.0))),
            (
                "B_im",
                Box::new(|p| p.b_im = Matrix2::new(1.0, 2.0, 2.0, 1.0)),
            ),
            ("A", Box::new(|p| p.a_gain = diag(0.0, 1.0))),
            ("theta_c", Box::new(|p| p.theta_c = PI / 2.0)),
            ("theta_c", Box::new(|p| p.theta_c = 0.0)),
            ("s_min", Box::new(|p| p.s_min = 0.0)),
            ("m1", Box::new(|p| p.robot.m1 = 0.0)),
            ("m2", Box::new(|p| p.robot.m2 = -8.0)),
            ("l1", Box::new(|p| p.robot.l1 = 0.0)),
            ("l2", Box::new(|p| p.robot.l2 = f64::INFINITY)),
            ("lc1", Box::new(|p| p.robot.lc1 = 0.0)),
            ("lc2", Box::new(|p| p.robot.lc2 = -0.4)),
            ("eta_up", Box::new(|p| p.eta_up = 1.0)),
            ("eta_down", Box::new(|p| p.eta_down = 0.1)),
            ("zeta_up", Box::new(|p| p.zeta_up = 0.0)),
            ("zeta_down", Box::new(|p| p.zeta_down = -1.0)),
            ("L_max", Box::new(|p| p.l_max = 3.0)),
            ("gamma_margin", Box::new(|p| p.gamma_margin = 0.0)),
            ("T_smo", Box::new(|p| p.t_smo = -1.0)),
            ("tau_max", Box::new(|p| p.tau_max = 0.0)),
            ("q1_min", Box::new(|p| p.q_min[0] = p.q_max[0])),
            ("dq_max", Box::new(|p| p.dq_max = 0.0)),
            ("Fh_max", Box::new(|p| p.fh_max = f64::NAN)),
            (
                "Gamma_gravity",
                Box::new(|p| p.adaptation.gain_gravity = -1.0),
            ),
            (
                "Gamma_inertia",
                Box::new(|p| p.adaptation.gain_inertia = f64::NAN),
            ),
            (
                "Gamma_friction",
                Box::new(|p| p.adaptation.gain_friction = -0.1),
            ),
            (
                "Gamma_stiffness",
                Box::new(|p| p.adaptation.gain_stiffness = -5.0),
            ),
            (
                "Gamma_offset",
                Box::new(|p| p.adaptation.gain_offset = f64::INFINITY),
            ),
            (
                "theta_ratio_min",
                Box::new(|p| p.adaptation.ratio_min = 0.0),
            ),
            (
                "theta_ratio_min",
                Box::new(|p| p.adaptation.ratio_min = 1.5),
            ),
            (
                "theta_ratio_max",
                Box::new(|p| p.adaptation.ratio_max = 0.9),
            ),
            (
                "friction_max",
                Box::new(|p| p.adaptation.friction_max = -1.0),
            ),
            (
                "stiffness_max",
                Box::new(|p| p.adaptation.stiffness_max = f64::NAN),
            ),
            ("offset_max", Box::new(|p| p.adaptation.offset_max = -2.0)),
            ("hold_lambda", Box::new(|p| p.hold_lambda = 0.0)),
            ("hold_bandwidth", Box::new(|p| p.hold_bandwidth = -30.0)),
            ("hold_bandwidth", Box::new(|p| p.hold_bandwidth = 300.0)),
            (
                "hold_bandwidth",
                Box::new(|p| p.hold_bandwidth = p.hold_lambda),
            ),
            ("observer_gain", Box::new(|p| p.observer_gain = -1.0)),
            ("observer_gain", Box::new(|p| p.observer_gain = 1000.0)),
            ("stop_hysteresis", Box::new(|p| p.stop_hysteresis = -1e-3)),
            ("release_force", Box::new(|p| p.release_force = 0.0)),
            ("I1c", Box::new(|p| p.robot.i1c = -0.01)),
        ];
        for (name, mutate) in cases {
            let err = refused(mutate);
            assert_eq!(err.name, name, "{err}");
            assert!(err.to_string().contains(name));
        }
    }
}
