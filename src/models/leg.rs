//! Leg2Dof: the leg of Eq 55 with its virtual patient, as an FMU. The scenario that drives the
//! patient is a parameter: a built-in name, or a file `<name>.toml` in the FMU's resources.

use super::table::{self, continuous, fixed_int, fixed_real, out_real, real_input};
use crate::dynamics::Robot;
use crate::plant::leg::{Leg, Q0};
use crate::plant::scenario::{Scenario, ScenarioError};
use crate::plant::sensor::MAX_DELAY;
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
    model_name: "Leg2Dof",
    model_identifier: "Leg2Dof",
    description: "2-DOF human-robot leg (Eq 55 of Liang et al. 2024) with a virtual patient \
        that applies the interaction force at the robot end, driven by a scenario.",
    units: table::UNITS,
    default_experiment: (0.0, 280.0, 0.001),
    can_handle_variable_communication_step_size: true,
    can_get_and_set_fmu_state: true,
    can_serialize_fmu_state: true,
};

macro_rules! robot_par {
    ($name:literal, $unit:literal, $desc:literal, $field:ident) => {
        fixed_real(
            $name,
            $unit,
            $desc,
            |m: &Leg2Dof| m.leg.robot.$field,
            |m: &mut Leg2Dof, v: f64| m.leg.robot.$field = v,
        )
    };
}

/// The leg's outputs depend on its state only, on no input within a step.
const STATE: Option<&'static [&'static str]> = Some(&[]);

const TABLE: &[Variable<Leg2Dof>] = &[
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
        robot_par!("m1", "kg", "thigh mass", m1),
        robot_par!("m2", "kg", "calf mass", m2),
        robot_par!("l1", "m", "thigh length", l1),
        robot_par!("l2", "m", "calf length", l2),
        robot_par!("lc1", "m", "hip to thigh centre of mass", lc1),
        robot_par!("lc2", "m", "knee to calf centre of mass", lc2),
        robot_par!("g", "m/s2", "acceleration of gravity", g),
        robot_par!("I1c", "kg.m2", "thigh inertia about its centre of mass (Eq 55: 0, point masses)", i1c),
        robot_par!("I2c", "kg.m2", "calf inertia about its centre of mass (Eq 55: 0, point masses)", i2c),
        fixed_real("b1", "N.m.s/rad", "viscous damping of the hip", |m| m.leg.joints.b[0], |m, v| m.leg.joints.b[0] = v),
        fixed_real("b2", "N.m.s/rad", "viscous damping of the knee", |m| m.leg.joints.b[1], |m, v| m.leg.joints.b[1] = v),
        fixed_real("fc1", "N.m", "Coulomb friction of the hip, fc1 tanh(dq1/fc_speed)", |m| m.leg.joints.fc[0], |m, v| m.leg.joints.fc[0] = v),
        fixed_real("fc2", "N.m", "Coulomb friction of the knee, fc2 tanh(dq2/fc_speed)", |m| m.leg.joints.fc[1], |m, v| m.leg.joints.fc[1] = v),
        fixed_real("fc_speed", "rad/s", "speed over which the Coulomb friction rises to its full value", |m| m.leg.joints.fc_speed, |m, v| m.leg.joints.fc_speed = v),
        fixed_real("k1", "N.m/rad", "passive elastic moment of the hip, -k1 (q1 - q1_rest)", |m| m.leg.joints.k[0], |m, v| m.leg.joints.k[0] = v),
        fixed_real("k2", "N.m/rad", "passive elastic moment of the knee, -k2 (q2 - q2_rest)", |m| m.leg.joints.k[1], |m, v| m.leg.joints.k[1] = v),
        fixed_real("q1_rest", "rad", "hip angle where the passive moment vanishes", |m| m.leg.joints.q_rest[0], |m, v| m.leg.joints.q_rest[0] = v),
        fixed_real("q2_rest", "rad", "knee angle where the passive moment vanishes", |m| m.leg.joints.q_rest[1], |m, v| m.leg.joints.q_rest[1] = v),
        fixed_real("noise_q", "rad", "standard deviation of the Gaussian noise on the measured angles q1, q2", |m| m.leg.sensor.params.noise_q, |m, v| m.leg.sensor.params.noise_q = v),
        fixed_real("noise_dq", "rad/s", "standard deviation of the Gaussian noise on the measured speeds dq1, dq2", |m| m.leg.sensor.params.noise_dq, |m, v| m.leg.sensor.params.noise_dq = v),
        fixed_int("noise_seed", "seed of the sensor noise (the same seed gives the same noise)", |m| m.leg.sensor.params.seed as i32, |m, v| m.leg.sensor.params.seed = v as u32 as u64),
        fixed_int("delay_steps", "sensor delay in communication steps (0 to 1000): the outputs q, dq, Fh are those of that many steps ago", |m| m.leg.sensor.params.delay as i32, |m, v| m.leg.sensor.params.delay = v as usize),
        fixed_real("q1_0", "rad", "initial hip angle (7 pi/36)", |m| m.q0[0], |m, v| m.q0[0] = v),
        fixed_real("q2_0", "rad", "initial knee angle (-13 pi/36)", |m| m.q0[1], |m, v| m.q0[1] = v),
        fixed_real("max_substep", "s", "longest RK4 sub-step inside a communication step", |m| m.leg.max_substep, |m, v| m.leg.max_substep = v),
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

impl Leg2Dof {
    fn check(&self) -> Result<(), ModelError> {
        let r: &Robot = &self.leg.robot;
        for (name, v) in [
            ("m1", r.m1),
            ("m2", r.m2),
            ("l1", r.l1),
            ("l2", r.l2),
            ("lc1", r.lc1),
            ("lc2", r.lc2),
            ("max_substep", self.leg.max_substep),
            ("fc_speed", self.leg.joints.fc_speed),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(ModelError::parameter(
                    name,
                    format_args!("must be a finite number > 0, is {v}"),
                ));
            }
        }
        if !(r.g.is_finite() && r.g >= 0.0) {
            return Err(ModelError::parameter(
                "g",
                format_args!("must be a finite number >= 0, is {}", r.g),
            ));
        }
        let j = &self.leg.joints;
        let sp = &self.leg.sensor.params;
        for (name, v) in [
            ("I1c", r.i1c),
            ("I2c", r.i2c),
            ("b1", j.b[0]),
            ("b2", j.b[1]),
            ("fc1", j.fc[0]),
            ("fc2", j.fc[1]),
            ("k1", j.k[0]),
            ("k2", j.k[1]),
            ("noise_q", sp.noise_q),
            ("noise_dq", sp.noise_dq),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(ModelError::parameter(
                    name,
                    format_args!("must be a finite number >= 0, is {v}"),
                ));
            }
        }
        if sp.delay > MAX_DELAY {
            return Err(ModelError::parameter(
                "delay_steps",
                format_args!("must lie in [0, {MAX_DELAY}], is {}", sp.delay as i64),
            ));
        }
        for (name, v) in [
            ("q1_0", self.q0[0]),
            ("q2_0", self.q0[1]),
            ("q1_rest", j.q_rest[0]),
            ("q2_rest", j.q_rest[1]),
        ] {
            if !v.is_finite() {
                return Err(ModelError::parameter(
                    name,
                    format_args!("must be finite, is {v}"),
                ));
            }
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
    const VARIABLES: &'static [Variable<Self>] = TABLE;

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
