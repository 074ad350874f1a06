//! Leg2Dof: the leg of Eq 55 with its virtual patient, as an FMU. The scenario that drives the
//! patient is a parameter: a built-in name, or a file `<name>.toml` in the FMU's resources.

use super::table::{self, continuous, fixed_int, fixed_real, out_real, real_input};
use crate::dynamics::Robot;
use crate::param_spec::{out_of_range, ParamSpec};
use crate::plant::leg::{Leg, Q0};
use crate::plant::scenario::{Scenario, ScenarioError};
use crate::plant::sensor::MAX_DELAY;
use crate::range::Range;
use fmi_export::model::{EventSink, FmuModel, ModelError, ModelInfo, StepOutcome};
use fmi_export::variables::{Access, Causality, Variability, Variable};
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Leg2Dof {
    leg: Leg,
    scenario: String,
    q0: [f64; 2],
    #[serde(skip)]
    resources: Option<PathBuf>,
    /// The name of the scenario `leg.scenario` was loaded as, so that a file is read once per
    /// name and not on every set during initialization.
    #[serde(skip)]
    loaded: Option<String>,
}

/// Sub-steps per communication step: 250 s of simulated time at the default max_substep,
/// about a fifth of a second of computing.
const MAX_SUBSTEPS: f64 = 1e6;

static INFO: ModelInfo = ModelInfo {
    generation_tool: super::GENERATION_TOOL,
    model_name: "Leg2Dof",
    model_identifier: "Leg2Dof",
    description: "2-DOF human-robot leg (Eq 55 of Liang et al. 2024) with a virtual patient \
        that applies the interaction force at the robot end, driven by a scenario.",
    events: "none: the leg logs no events",
    units: table::UNITS,
    default_experiment: (0.0, 280.0, 0.001),
    can_handle_variable_communication_step_size: true,
    can_get_and_set_fmu_state: true,
    can_serialize_fmu_state: true,
};

/// The leg's outputs depend on its state only, on no input within a step.
const STATE: Option<&'static [&'static str]> = Some(&[]);

const SIGNALS: &[Variable<Leg2Dof>] = &[
    real_input("tau1", "N.m", "actuation torque, hip", |m| m.leg.tau[0], |m, x| m.leg.tau[0] = x),
    real_input("tau2", "N.m", "actuation torque, knee", |m| m.leg.tau[1], |m, x| m.leg.tau[1] = x),
    real_input("q_des1", "rad", "target hip angle the virtual patient sees", |m| m.leg.target.q[0], |m, x| m.leg.target.q[0] = x),
    real_input("q_des2", "rad", "target knee angle the virtual patient sees", |m| m.leg.target.q[1], |m, x| m.leg.target.q[1] = x),
    real_input("dq_des1", "rad/s", "target hip speed the virtual patient sees", |m| m.leg.target.dq[0], |m, x| m.leg.target.dq[0] = x),
    real_input("dq_des2", "rad/s", "target knee speed the virtual patient sees", |m| m.leg.target.dq[1], |m, x| m.leg.target.dq[1] = x),
    continuous(out_real("q1", "rad", "measured hip angle from the horizontal (Eq 55), with the sensor noise and delay", |m| m.leg.reading().q[0], STATE)),
    continuous(out_real("q2", "rad", "measured knee angle relative to the thigh (Eq 55), with the sensor noise and delay", |m| m.leg.reading().q[1], STATE)),
    continuous(out_real("dq1", "rad/s", "measured hip speed, with the sensor noise and delay", |m| m.leg.reading().dq[0], STATE)),
    continuous(out_real("dq2", "rad/s", "measured knee speed, with the sensor noise and delay", |m| m.leg.reading().dq[1], STATE)),
    out_real("Fh_x", "N", "interaction force of the patient at the robot end, x; sampled at each communication point and held over the step (delayed with the joint sensors)", |m| m.leg.reading().fh[0], STATE),
    out_real("Fh_y", "N", "interaction force of the patient at the robot end, y; sampled at each communication point and held over the step (delayed with the joint sensors)", |m| m.leg.reading().fh[1], STATE),
    continuous(out_real("x", "m", "end point x = l1 cos q1 + l2 cos(q1+q2)", |m| m.leg.end_point()[0], STATE)),
    continuous(out_real("y", "m", "end point y = l1 sin q1 + l2 sin(q1+q2)", |m| m.leg.end_point()[1], STATE)),
];

/// A Real parameter of the leg, fixed before a run (the leg's body and sensors do not change
/// during one): its FMU row (with the range as `min`/`max`) and its check before a run both
/// come from this declaration.
const fn fixed(
    name: &'static str,
    unit: &'static str,
    range: Range,
    description: &'static str,
    get: fn(&Leg2Dof) -> f64,
    set: fn(&mut Leg2Dof, f64),
) -> ParamSpec<Leg2Dof, f64> {
    ParamSpec {
        name,
        unit: Some(unit),
        tunable: false,
        range,
        description,
        get,
        set,
    }
}

/// Every Real parameter, in value-reference order (the Integer ones sit between the
/// sensors' and the initial posture's, as in the releases before).
const PARAMS: &[ParamSpec<Leg2Dof, f64>] = &[
    fixed(
        "m1",
        "kg",
        Range::above(0.0),
        "thigh mass",
        |m| m.leg.robot.m1,
        |m, v| m.leg.robot.m1 = v,
    ),
    fixed(
        "m2",
        "kg",
        Range::above(0.0),
        "calf mass",
        |m| m.leg.robot.m2,
        |m, v| m.leg.robot.m2 = v,
    ),
    fixed(
        "l1",
        "m",
        Range::above(0.0),
        "thigh length",
        |m| m.leg.robot.l1,
        |m, v| m.leg.robot.l1 = v,
    ),
    fixed(
        "l2",
        "m",
        Range::above(0.0),
        "calf length",
        |m| m.leg.robot.l2,
        |m, v| m.leg.robot.l2 = v,
    ),
    fixed(
        "lc1",
        "m",
        Range::above(0.0),
        "hip to thigh centre of mass",
        |m| m.leg.robot.lc1,
        |m, v| m.leg.robot.lc1 = v,
    ),
    fixed(
        "lc2",
        "m",
        Range::above(0.0),
        "knee to calf centre of mass",
        |m| m.leg.robot.lc2,
        |m, v| m.leg.robot.lc2 = v,
    ),
    fixed(
        "g",
        "m/s2",
        Range::at_least(0.0),
        "acceleration of gravity",
        |m| m.leg.robot.g,
        |m, v| m.leg.robot.g = v,
    ),
    fixed(
        "I1c",
        "kg.m2",
        Range::at_least(0.0),
        "thigh inertia about its centre of mass (Eq 55: 0, point masses)",
        |m| m.leg.robot.i1c,
        |m, v| m.leg.robot.i1c = v,
    ),
    fixed(
        "I2c",
        "kg.m2",
        Range::at_least(0.0),
        "calf inertia about its centre of mass (Eq 55: 0, point masses)",
        |m| m.leg.robot.i2c,
        |m, v| m.leg.robot.i2c = v,
    ),
    fixed(
        "b1",
        "N.m.s/rad",
        Range::at_least(0.0),
        "viscous damping of the hip",
        |m| m.leg.joints.b[0],
        |m, v| m.leg.joints.b[0] = v,
    ),
    fixed(
        "b2",
        "N.m.s/rad",
        Range::at_least(0.0),
        "viscous damping of the knee",
        |m| m.leg.joints.b[1],
        |m, v| m.leg.joints.b[1] = v,
    ),
    fixed(
        "fc1",
        "N.m",
        Range::at_least(0.0),
        "Coulomb friction of the hip, fc1 tanh(dq1/fc_speed)",
        |m| m.leg.joints.fc[0],
        |m, v| m.leg.joints.fc[0] = v,
    ),
    fixed(
        "fc2",
        "N.m",
        Range::at_least(0.0),
        "Coulomb friction of the knee, fc2 tanh(dq2/fc_speed)",
        |m| m.leg.joints.fc[1],
        |m, v| m.leg.joints.fc[1] = v,
    ),
    fixed(
        "fc_speed",
        "rad/s",
        Range::above(0.0),
        "speed over which the Coulomb friction rises to its full value",
        |m| m.leg.joints.fc_speed,
        |m, v| m.leg.joints.fc_speed = v,
    ),
    fixed(
        "k1",
        "N.m/rad",
        Range::at_least(0.0),
        "passive elastic moment of the hip, -k1 (q1 - q1_rest)",
        |m| m.leg.joints.k[0],
        |m, v| m.leg.joints.k[0] = v,
    ),
    fixed(
        "k2",
        "N.m/rad",
        Range::at_least(0.0),
        "passive elastic moment of the knee, -k2 (q2 - q2_rest)",
        |m| m.leg.joints.k[1],
        |m, v| m.leg.joints.k[1] = v,
    ),
    fixed(
        "q1_rest",
        "rad",
        Range::ANY,
        "hip angle where the passive moment vanishes",
        |m| m.leg.joints.q_rest[0],
        |m, v| m.leg.joints.q_rest[0] = v,
    ),
    fixed(
        "q2_rest",
        "rad",
        Range::ANY,
        "knee angle where the passive moment vanishes",
        |m| m.leg.joints.q_rest[1],
        |m, v| m.leg.joints.q_rest[1] = v,
    ),
    fixed(
        "noise_q",
        "rad",
        Range::at_least(0.0),
        "standard deviation of the Gaussian noise on the measured angles q1, q2",
        |m| m.leg.sensor.params.noise_q,
        |m, v| m.leg.sensor.params.noise_q = v,
    ),
    fixed(
        "noise_dq",
        "rad/s",
        Range::at_least(0.0),
        "standard deviation of the Gaussian noise on the measured speeds dq1, dq2",
        |m| m.leg.sensor.params.noise_dq,
        |m, v| m.leg.sensor.params.noise_dq = v,
    ),
    fixed(
        "q1_0",
        "rad",
        Range::ANY,
        "initial hip angle (7 pi/36)",
        |m| m.q0[0],
        |m, v| m.q0[0] = v,
    ),
    fixed(
        "q2_0",
        "rad",
        Range::ANY,
        "initial knee angle (-13 pi/36)",
        |m| m.q0[1],
        |m, v| m.q0[1] = v,
    ),
    fixed(
        "max_substep",
        "s",
        Range::above(0.0),
        "longest RK4 sub-step inside a communication step",
        |m| m.leg.max_substep,
        |m, v| m.leg.max_substep = v,
    ),
];

const fn param<const I: usize>() -> Variable<Leg2Dof> {
    let p = &PARAMS[I];
    // Checked when the table is built, at compile time: a row is a fixed Real with a unit,
    // so a declaration that says otherwise must not become one silently.
    assert!(!p.tunable, "a leg parameter is fixed");
    let Some(unit) = p.unit else {
        panic!("a leg parameter has a unit")
    };
    let mut v = fixed_real(p.name, unit, p.description, p.get, p.set);
    v.min = p.range.min();
    v.max = p.range.max();
    v
}

macro_rules! params {
    ($($i:literal)*) => { [$(param::<$i>(),)*] };
}

const BODY_JOINTS_SENSORS: [Variable<Leg2Dof>; 20] =
    params!(0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19);

const SENSOR_SETTINGS: &[Variable<Leg2Dof>] = &[
    fixed_int("noise_seed", "seed of the sensor noise (the same seed gives the same noise)", |m| m.leg.sensor.params.seed as i32, |m, v| m.leg.sensor.params.seed = v as u32 as u64),
    fixed_int("delay_steps", "sensor delay in communication steps (0 to 1000): the outputs q, dq, Fh are those of that many steps ago", |m| m.leg.sensor.params.delay as i32, |m, v| m.leg.sensor.params.delay = v as usize),
];

const START: [Variable<Leg2Dof>; 3] = params!(20 21 22);

const SCENARIO: &[Variable<Leg2Dof>] = &[
    Variable {
        name: "scenario",
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        initial: None,
        unit: None,
        description: "virtual patient scenario: paper, passive, weak, strong, or a file <name>.toml in resources/",
        min: None,
        max: None,
        depends_on: None,
        access: Access::String(|m| m.scenario.as_str(), Some(|m, s| m.scenario = s.to_string())),
    },
];

const ROWS: usize = SIGNALS.len()
    + BODY_JOINTS_SENSORS.len()
    + SENSOR_SETTINGS.len()
    + START.len()
    + SCENARIO.len();
const _: () = assert!(BODY_JOINTS_SENSORS.len() + START.len() == PARAMS.len());

static TABLE: [Variable<Leg2Dof>; ROWS] = table::concat(&[
    SIGNALS,
    &BODY_JOINTS_SENSORS,
    SENSOR_SETTINGS,
    &START,
    SCENARIO,
]);

impl Leg2Dof {
    fn check(&self) -> Result<(), ModelError> {
        if let Some((name, rule)) = out_of_range(PARAMS, self) {
            return Err(ModelError::parameter(name, rule));
        }
        let sp = &self.leg.sensor.params;
        if sp.delay > MAX_DELAY {
            return Err(ModelError::parameter(
                "delay_steps",
                format_args!("must lie in [0, {MAX_DELAY}], is {}", sp.delay as i64),
            ));
        }
        Ok(())
    }

    /// Loads the scenario the parameter names, unless it is the one loaded already.
    fn load_scenario(&mut self) -> Result<(), ScenarioError> {
        if self.loaded.as_deref() != Some(self.scenario.as_str()) {
            self.leg.scenario = Scenario::find(&self.scenario, self.resources.as_deref())?;
            self.loaded = Some(self.scenario.clone());
        }
        Ok(())
    }

    /// What a state restored from bytes must hold beyond valid parameters.
    fn check_state(&self) -> Result<(), ModelError> {
        self.check()?;
        if !self.leg.sensor.is_consistent() {
            return Err(ModelError::new(
                "the sensor delay line does not match delay_steps",
            ));
        }
        Ok(())
    }

    /// A snapshot's leg, with this instance's resources folder (which is not part of a state).
    fn decode(&self, bytes: &[u8]) -> Result<Leg2Dof, ModelError> {
        let mut m: Leg2Dof = postcard::from_bytes(bytes)
            .map_err(|e| ModelError::new(format!("Leg2Dof state does not decode: {e}")))?;
        m.resources = self.resources.clone();
        Ok(m)
    }

    /// The leg at rest at q0 at time t, with F_h sampled there.
    fn place(&mut self, t: f64) {
        self.leg.q = Vector2::new(self.q0[0], self.q0[1]);
        self.leg.dq = Vector2::zeros();
        self.leg.t = t;
        self.leg.sample_force();
        self.leg.restart_sensor();
    }
}

impl FmuModel for Leg2Dof {
    const INFO: &'static ModelInfo = &INFO;
    const VARIABLES: &'static [Variable<Self>] = &TABLE;

    fn instantiate(resources: Option<&Path>) -> Result<Self, ModelError> {
        let scenario = Scenario::built_in("paper").expect("the paper scenario is built in");
        Ok(Leg2Dof {
            leg: Leg::new(Robot::default(), scenario, 0.0),
            scenario: "paper".into(),
            q0: Q0,
            resources: resources.map(Path::to_path_buf),
            loaded: None,
        })
    }

    fn refresh_outputs(&mut self) {
        if self.check().is_ok() {
            // An unknown name is refused at exit_initialization; until then the outputs
            // follow the last scenario that loaded.
            let _ = self.load_scenario();
            self.place(self.leg.t);
        }
    }

    fn exit_initialization(&mut self, start_time: f64) -> Result<(), ModelError> {
        self.check()?;
        self.load_scenario()
            .map_err(|e| ModelError::parameter("scenario", e))?;
        self.place(start_time);
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64, _log: &mut dyn EventSink) -> StepOutcome {
        const NAMES: [&str; 6] = ["tau1", "tau2", "q_des1", "q_des2", "dq_des1", "dq_des2"];
        let l = &self.leg;
        let inputs = [
            l.tau[0],
            l.tau[1],
            l.target.q[0],
            l.target.q[1],
            l.target.dq[0],
            l.target.dq[1],
        ];
        if let Some(i) = inputs.iter().position(|v| !v.is_finite()) {
            return StepOutcome::Error(format!(
                "input {} is not a finite number ({})",
                NAMES[i], inputs[i]
            ));
        }
        // The sub-step count the integrator will use, checked first: a huge step (or a tiny
        // max_substep) would otherwise keep fmi2DoStep busy for hours.
        let substeps = (h / self.leg.max_substep).ceil();
        if substeps > MAX_SUBSTEPS {
            return StepOutcome::Error(format!(
                "communicationStepSize = {h} s needs {substeps} RK4 sub-steps of at most \
                 max_substep = {} s; at most {MAX_SUBSTEPS} are taken per step (take shorter \
                 steps)",
                self.leg.max_substep
            ));
        }
        self.leg.t = t;
        self.leg.step(h);
        StepOutcome::Ok
    }

    fn snapshot(&self) -> Vec<u8> {
        postcard::to_allocvec(self).expect("the leg state serializes")
    }

    fn restore(&mut self, bytes: &[u8]) -> Result<(), ModelError> {
        let m = self.decode(bytes)?;
        m.check_state()
            .map_err(|e| e.context("Leg2Dof state holds invalid parameters"))?;
        *self = m;
        Ok(())
    }

    fn restore_before_initialization(&mut self, bytes: &[u8]) -> Result<(), ModelError> {
        *self = self.decode(bytes)?;
        Ok(())
    }
}
