//! RehabController: the FMU face of [`MultiModeController`]. Its variable table is the one
//! source of truth for the value references, the getters and setters, and
//! modelDescription.xml.

use super::table::{self, out_int, out_real, real_input};
use crate::controller::adaptation::PARAMETERS;
use crate::controller::events::{EventKind, Reason};
use crate::controller::param_table::{BOOLEAN_PARAMS, REAL_PARAMS};
use crate::controller::params::{ParamError, Params};
use crate::controller::sample::Sample;
use crate::controller::{Command, MultiModeController};
use crate::plant::leg::Q0;
use crate::trajectory::table::{Table, TableTrajectory};
use fmi_export::model::{EventSink, FmuModel, ModelError, ModelInfo, StepOutcome};
use fmi_export::variables::{Access, Causality, Initial, LogCategory, Variability, Variable};
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::sync::Arc;

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RehabController {
    ctrl: MultiModeController,
    input: Sample,
    out: Command,
    /// the `trajectory` parameter: "" for Eq 56, else the table's file (in resources/, or an
    /// absolute path)
    trajectory: String,
    #[serde(skip)]
    resources: Option<PathBuf>,
    /// The table `trajectory` was last read as (`None`: it could not be), so that the outputs
    /// of initialization mode follow it without a file read on every set. Not part of a
    /// state: fmi2ExitInitializationMode reads the file afresh.
    #[serde(skip)]
    read: Option<(String, Option<Arc<Table>>)>,
}

impl RehabController {
    /// A snapshot's controller, with this instance's resources folder (which is not part of a
    /// state).
    fn decode(&self, bytes: &[u8]) -> Result<RehabController, ModelError> {
        let mut m: RehabController = postcard::from_bytes(bytes)
            .map_err(|e| ModelError::new(format!("RehabController state does not decode: {e}")))?;
        m.resources = self.resources.clone();
        Ok(m)
    }

    /// The spline of `table` at the period in force on the controller (`None`: Eq 56), unless
    /// it is the one the controller has already.
    fn install(&mut self, table: Option<&Table>) -> Result<(), ModelError> {
        let Some(table) = table else {
            self.ctrl.set_table(None);
            return Ok(());
        };
        let p = self.p();
        let period = if p.trajectory_period > 0.0 {
            p.trajectory_period
        } else {
            table.period()
        };
        let current = self.ctrl.table().is_some_and(|tr| {
            tr.file() == self.trajectory
                && tr.period() == period
                && tr.table_period() == table.period()
        });
        if !current {
            let tr = TableTrajectory::new(&self.trajectory, table, period)
                .map_err(|e| ModelError::parameter("trajectory", e))?;
            self.ctrl.set_table(Some(Arc::new(tr)));
        }
        Ok(())
    }

    /// The table the parameter names, as last read (read now if the name changed).
    fn read_once(&mut self) -> Option<Option<Arc<Table>>> {
        if self.trajectory.is_empty() {
            return Some(None);
        }
        if self.read.as_ref().map(|(n, _)| n) != Some(&self.trajectory) {
            let table = Table::find(&self.trajectory, self.resources.as_deref()).ok();
            self.read = Some((self.trajectory.clone(), table.map(Arc::new)));
        }
        let (_, table) = self.read.as_ref()?;
        table.clone().map(Some)
    }

    fn p(&self) -> &Params {
        self.ctrl.params()
    }
    fn pm(&mut self) -> &mut Params {
        self.ctrl.params_mut()
    }
}

/// A parameter that breaks a rule, as the layer logs it: "parameter {name}: {rule}", naming
/// the parameter.
impl From<ParamError> for ModelError {
    fn from(e: ParamError) -> ModelError {
        ModelError::parameter(e.name, e.rule)
    }
}

static INFO: ModelInfo = ModelInfo {
    generation_tool: super::GENERATION_TOOL,
    model_name: "RehabController",
    model_identifier: "RehabController",
    description: "Multi-mode adaptive controller for a lower-limb rehabilitation robot \
        (Liang et al. 2024): robot-dominant, patient-dominant and safety-stop modes. \
        Samples its inputs at the start of each step and holds tau over the step.",
    events: "mode switches, cycle evaluations, supervisor stops",
    units: table::UNITS,
    default_experiment: (0.0, 280.0, 0.001),
    can_handle_variable_communication_step_size: true,
    can_get_and_set_fmu_state: true,
    can_serialize_fmu_state: true,
};

/// No direct dependency on any input within a step: the outputs are sampled at the step's
/// start and held.
const NONE: Option<&'static [&'static str]> = Some(&[]);

/// A Real parameter of [`REAL_PARAMS`], by its index there.
const fn real_param<const I: usize>() -> Variable<RehabController> {
    let spec = &REAL_PARAMS[I];
    Variable {
        name: spec.name,
        causality: Causality::Parameter,
        variability: if spec.tunable {
            Variability::Tunable
        } else {
            Variability::Fixed
        },
        initial: None,
        unit: spec.unit,
        description: spec.description,
        min: spec.range.min(),
        max: spec.range.max(),
        depends_on: None,
        access: Access::Real(
            |m| (REAL_PARAMS[I].get)(m.p()),
            Some(|m, v| (REAL_PARAMS[I].set)(m.pm(), v)),
        ),
    }
}

/// A Boolean parameter of [`BOOLEAN_PARAMS`], by its index there.
const fn boolean_param<const I: usize>() -> Variable<RehabController> {
    let spec = &BOOLEAN_PARAMS[I];
    Variable {
        name: spec.name,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        initial: None,
        unit: None,
        description: spec.description,
        min: None,
        max: None,
        depends_on: None,
        access: Access::Boolean(
            |m| (BOOLEAN_PARAMS[I].get)(m.p()),
            Some(|m, v| (BOOLEAN_PARAMS[I].set)(m.pm(), v)),
        ),
    }
}

macro_rules! real_params {
    ($($i:literal)*) => { [$(real_param::<$i>(),)*] };
}

/// The inputs and the outputs of the paper's law, value references 0… .
const SIGNALS: &[Variable<RehabController>] = &[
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
        NONE,
    ),
    out_real(
        "tau2",
        "N.m",
        "actuation torque tau_r, knee (Eq 3), held over the step",
        |m| m.out.tau[1],
        NONE,
    ),
    out_real(
        "q_des1",
        "rad",
        "desired hip angle (Eq 56, or the trajectory table's spline)",
        |m| m.out.q_des[0],
        NONE,
    ),
    out_real(
        "q_des2",
        "rad",
        "desired knee angle (Eq 56, or the trajectory table's spline)",
        |m| m.out.q_des[1],
        NONE,
    ),
    out_real(
        "dq_des1",
        "rad/s",
        "desired hip speed (Eq 56, or the trajectory table's spline)",
        |m| m.out.dq_des[0],
        NONE,
    ),
    out_real(
        "dq_des2",
        "rad/s",
        "desired knee speed (Eq 56, or the trajectory table's spline)",
        |m| m.out.dq_des[1],
        NONE,
    ),
    out_real(
        "alpha",
        "1",
        "robot-patient mode shift factor (Eq 9-10)",
        |m| m.out.alpha,
        NONE,
    ),
    out_real(
        "beta",
        "1",
        "stop mode shift factor (Eq 8, gentle exit)",
        |m| m.out.beta,
        NONE,
    ),
    out_int(
        "mode",
        "0 safety-stop, 1 robot-dominant, 2 patient-dominant",
        |m| m.out.mode as i32,
        NONE,
    ),
    out_int(
        "cycle",
        "task cycle index j, from 1",
        |m| m.out.cycle as i32,
        NONE,
    ),
    out_real(
        "r_par",
        "N",
        "force evaluation along the path of the last completed cycle (Eq 4)",
        |m| m.out.r_par,
        NONE,
    ),
    out_real(
        "r_ort",
        "N",
        "force evaluation across the path of the last completed cycle (Eq 5)",
        |m| m.out.r_ort,
        NONE,
    ),
    out_real(
        "eta",
        "1",
        "assistance factor eta_j (Eq 14)",
        |m| m.out.eta,
        NONE,
    ),
    out_real(
        "gamma",
        "1",
        "iterative learning factor gamma_j (Eq 17), kept in (-1, 1)",
        |m| m.out.gamma,
        NONE,
    ),
    out_real(
        "e_norm",
        "rad",
        "tracking error norm |q_d - q|",
        |m| m.out.e_norm,
        NONE,
    ),
    out_real(
        "lambda_min_L",
        "N.m.s/rad",
        "smallest eigenvalue of the sliding gain L",
        |m| m.out.lambda_min_l,
        NONE,
    ),
    out_real(
        "lambda_max_L",
        "N.m.s/rad",
        "largest eigenvalue of the sliding gain L",
        |m| m.out.lambda_max_l,
        NONE,
    ),
    out_real(
        "K_norm",
        "N.m/rad",
        "Frobenius norm of the learned stiffness K(t) (Eq 16)",
        |m| m.out.k_norm,
        NONE,
    ),
    out_real(
        "D_norm",
        "N.m.s/rad",
        "Frobenius norm of the learned damping D(t) (Eq 16)",
        |m| m.out.d_norm,
        NONE,
    ),
    out_real(
        "tauc_norm",
        "N.m",
        "norm of the compensation torque tau_c",
        |m| m.out.tau_c_norm,
        NONE,
    ),
    out_real(
        "dq_h1",
        "rad/s",
        "admittance speed q_dot_h, hip (Eq 20)",
        |m| m.out.dq_h[0],
        NONE,
    ),
    out_real(
        "dq_h2",
        "rad/s",
        "admittance speed q_dot_h, knee (Eq 20)",
        |m| m.out.dq_h[1],
        NONE,
    ),
    out_real(
        "dq_ref1",
        "rad/s",
        "reference speed q_dot_ref, hip",
        |m| m.out.dq_ref[0],
        NONE,
    ),
    out_real(
        "dq_ref2",
        "rad/s",
        "reference speed q_dot_ref, knee",
        |m| m.out.dq_ref[1],
        NONE,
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
        depends_on: NONE,
        access: Access::Boolean(|m| m.out.fault.is_some(), None),
    },
];

/// The Real parameters of the releases before `loop_delay`, in [`REAL_PARAMS`]' order.
/// The macro lists the indices; together with [`LATER`] a count that differs from the table's
/// does not compile.
const PARAMETERS_REAL: [Variable<RehabController>; 88] = real_params!(0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87);

/// The outputs of the estimated model (the issue of legs that are not the model).
const ESTIMATES: [Variable<RehabController>; 13] = [
    out_real(
        "tau_dist1",
        "N.m",
        "torque on the hip that the estimated model does not explain (momentum observer); cancelled in patient-dominant mode",
        |m| m.ctrl.unexplained_torque()[0],
        NONE,
    ),
    out_real(
        "tau_dist2",
        "N.m",
        "torque on the knee that the estimated model does not explain (momentum observer); cancelled in patient-dominant mode",
        |m| m.ctrl.unexplained_torque()[1],
        NONE,
    ),
    out_real(
        "theta_hat1",
        PARAMETERS[0].1,
        PARAMETERS[0].2,
        |m| m.ctrl.theta()[0],
        NONE,
    ),
    out_real(
        "theta_hat2",
        PARAMETERS[1].1,
        PARAMETERS[1].2,
        |m| m.ctrl.theta()[1],
        NONE,
    ),
    out_real(
        "theta_hat3",
        PARAMETERS[2].1,
        PARAMETERS[2].2,
        |m| m.ctrl.theta()[2],
        NONE,
    ),
    out_real(
        "theta_hat4",
        PARAMETERS[3].1,
        PARAMETERS[3].2,
        |m| m.ctrl.theta()[3],
        NONE,
    ),
    out_real(
        "theta_hat5",
        PARAMETERS[4].1,
        PARAMETERS[4].2,
        |m| m.ctrl.theta()[4],
        NONE,
    ),
    out_real(
        "theta_hat6",
        PARAMETERS[5].1,
        PARAMETERS[5].2,
        |m| m.ctrl.theta()[5],
        NONE,
    ),
    out_real(
        "theta_hat7",
        PARAMETERS[6].1,
        PARAMETERS[6].2,
        |m| m.ctrl.theta()[6],
        NONE,
    ),
    out_real(
        "theta_hat8",
        PARAMETERS[7].1,
        PARAMETERS[7].2,
        |m| m.ctrl.theta()[7],
        NONE,
    ),
    out_real(
        "theta_hat9",
        PARAMETERS[8].1,
        PARAMETERS[8].2,
        |m| m.ctrl.theta()[8],
        NONE,
    ),
    out_real(
        "theta_hat10",
        PARAMETERS[9].1,
        PARAMETERS[9].2,
        |m| m.ctrl.theta()[9],
        NONE,
    ),
    out_real(
        "theta_hat11",
        PARAMETERS[10].1,
        PARAMETERS[10].2,
        |m| m.ctrl.theta()[10],
        NONE,
    ),
];

const PARAMETERS_BOOLEAN: [Variable<RehabController>; BOOLEAN_PARAMS.len()] =
    [boolean_param::<0>(), boolean_param::<1>()];

/// Rows added since, after every older one so that no value reference moves: the declared
/// loop delay and the one the gains respect (slow loops, loop_gains.rs); the desired
/// trajectory from a table, its time scale and the task period in force.
const LATER: [Variable<RehabController>; 5] = [
    real_param::<88>(),
    out_real(
        "loop_delay_used",
        "s",
        "the loop delay the hold, the estimation and L_max respect now: loop_delay + 1.5 h, or the delay an oscillation of the loop showed if that is longer",
        |m| m.out.loop_delay,
        NONE,
    ),
    Variable {
        name: "trajectory",
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        initial: None,
        unit: None,
        description: "desired trajectory: \"\" for Eq 56, or a CSV file of one period (header t,q1,q2 in s and rad; t rising from 0; the last row closes the period), a file in resources/ (gait.csv, knee_flexion.csv) or an absolute path; interpolated by a periodic C2 cubic spline",
        min: None,
        max: None,
        depends_on: None,
        access: Access::String(
            |m| m.trajectory.as_str(),
            Some(|m, s| m.trajectory = s.to_string()),
        ),
    },
    real_param::<89>(),
    out_real(
        "task_period",
        "s",
        "the task period in force: T on Eq 56, the trajectory table's period (its last t, or trajectory_period) otherwise",
        |m| m.ctrl.period(),
        NONE,
    ),
];
const _: () = assert!(PARAMETERS_REAL.len() + 2 == REAL_PARAMS.len());

/// The whole table, in value-reference order: signals, Real parameters, estimates, Boolean
/// parameters, the later rows (the order of the releases before the table was data, so value references and
/// the GUID stay as they were).
const ROWS: usize = SIGNALS.len()
    + PARAMETERS_REAL.len()
    + ESTIMATES.len()
    + PARAMETERS_BOOLEAN.len()
    + LATER.len();

static TABLE: [Variable<RehabController>; ROWS] = table::concat(&[
    SIGNALS,
    &PARAMETERS_REAL,
    &ESTIMATES,
    &PARAMETERS_BOOLEAN,
    &LATER,
]);

impl FmuModel for RehabController {
    const INFO: &'static ModelInfo = &INFO;
    const VARIABLES: &'static [Variable<Self>] = &TABLE;

    fn instantiate(resources: Option<&Path>) -> Result<Self, ModelError> {
        let mut ctrl = MultiModeController::new_unchecked(Params::default(), 0.0);
        let input = Sample {
            q: Vector2::new(Q0[0], Q0[1]),
            dq: Vector2::zeros(),
            fh: Vector2::zeros(),
            resume: false,
        };
        let out = ctrl.preview(0.0, &input);
        Ok(RehabController {
            ctrl,
            input,
            out,
            trajectory: String::new(),
            resources: resources.map(Path::to_path_buf),
            read: None,
        })
    }

    fn refresh_outputs(&mut self) {
        // Parameters may be half-set in initialization mode; outputs follow once they are
        // valid. A table that cannot be had is refused at exit_initialization; until then the
        // outputs follow the last trajectory that could.
        if let Some(table) = self.read_once() {
            if self.install(table.as_deref()).is_err() {
                return;
            }
        }
        if self.ctrl.validate().is_ok() {
            self.out = self.ctrl.preview(0.0, &self.input);
        }
    }

    /// The table is read here, afresh, and checked with every other parameter: the
    /// parameters may be set in any order before this call (its period, the joint limits and
    /// dq_max it must keep to among them), so this is the first moment all of them are known.
    fn exit_initialization(&mut self, start_time: f64) -> Result<(), ModelError> {
        let table = if self.trajectory.is_empty() {
            None
        } else {
            let table = Table::find(&self.trajectory, self.resources.as_deref())
                .map_err(|e| ModelError::parameter("trajectory", e))?;
            let table = Arc::new(table);
            self.read = Some((self.trajectory.clone(), Some(table.clone())));
            Some(table)
        };
        // a spline made in initialization mode is made again from the file as it is now
        self.ctrl.set_table(None);
        self.install(table.as_deref())?;
        self.ctrl.initialize(start_time)?;
        self.out = self.ctrl.preview(start_time, &self.input);
        Ok(())
    }

    fn validate_tunable(&self) -> Result<(), ModelError> {
        Ok(self.ctrl.validate()?)
    }

    fn do_step(&mut self, t: f64, h: f64, log: &mut dyn EventSink) -> StepOutcome {
        let period = self.ctrl.period();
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
        // Straight into the outputs: the command is 480 bytes, not worth a copy.
        self.ctrl.step_into(t, h, &self.input, &mut self.out);
        let mut outcome = StepOutcome::Ok;
        for e in self.out.events.iter() {
            // The supervisor's stops, and gains lowered for a loop slower than declared: what
            // a master must not miss.
            let warns = matches!(
                e.kind,
                EventKind::ModeSwitch {
                    reason: Reason::Supervisor(_),
                    ..
                } | EventKind::SupervisorFault { .. }
                    | EventKind::GainsLowered { .. }
            );
            if warns {
                outcome = StepOutcome::Warning;
                if log.enabled(LogCategory::StatusWarning) {
                    log.log(LogCategory::StatusWarning, format_args!("{e}"));
                }
            }
            if log.enabled(LogCategory::Events) {
                log.log(LogCategory::Events, format_args!("{e}"));
            }
        }
        outcome
    }

    fn snapshot(&self) -> Vec<u8> {
        postcard::to_allocvec(self).expect("the controller state serializes")
    }

    fn restore(&mut self, bytes: &[u8]) -> Result<(), ModelError> {
        let m = self.decode(bytes)?;
        m.restorable()?;
        *self = m;
        Ok(())
    }

    fn restore_before_initialization(&mut self, bytes: &[u8]) -> Result<(), ModelError> {
        *self = self.decode(bytes)?;
        Ok(())
    }

    fn save_copy(&mut self, copy: &mut Option<Self>) -> bool {
        match copy {
            Some(c) => c.copy_state_from(self),
            None => *copy = Some(self.clone()),
        }
        true
    }

    fn restore_copy(
        &mut self,
        copy: &mut Self,
        before_initialization: bool,
    ) -> Result<(), ModelError> {
        if !before_initialization {
            copy.restorable()?;
        }
        self.copy_state_from(copy);
        Ok(())
    }
}

impl RehabController {
    /// Whether a state saved after initialization may be restored: the checks `restore` makes
    /// of a decoded state.
    fn restorable(&self) -> Result<(), ModelError> {
        self.ctrl.validate().map_err(|e| {
            ModelError::from(e).context("RehabController state holds invalid parameters")
        })?;
        let follows = self.ctrl.table().map_or("", |tr| tr.file());
        if follows != self.trajectory {
            return Err(ModelError::parameter(
                "trajectory",
                format_args!(
                    "the RehabController state follows the trajectory `{follows}` but names \
                     `{}`",
                    self.trajectory
                ),
            ));
        }
        Ok(())
    }

    /// `self` becomes what decoding a snapshot of `source` gives ([`RehabController::decode`]):
    /// every serialized field copied, the learning buffers into the memory `self` holds, the
    /// fields a state skips as a decoded state has them (this instance's resources folder, no
    /// table read, no events). `source` is as it was when this returns.
    fn copy_state_from(&mut self, source: &mut RehabController) {
        // Naming every field: one added to the struct must be placed here too.
        let RehabController {
            ctrl,
            input,
            out,
            trajectory,
            resources: _,
            read: _,
        } = source;
        self.ctrl.copy_from(ctrl);
        self.input = *input;
        self.out = *out;
        self.out.events = Default::default();
        self.trajectory.clone_from(trajectory);
        self.read = None;
    }
}
