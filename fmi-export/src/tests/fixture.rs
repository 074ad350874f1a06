//! Models that exist only to exercise the layer: a first-order lag with every kind of
//! variable the layer treats differently, a gain that cannot save its state or vary its step,
//! and a table full of mistakes for `check_variables`.

use crate::model::{EventSink, FmuModel, ModelError, ModelInfo, StepOutcome};
use crate::variables::{Access, Causality, Initial, LogCategory, Unit, Variability, Variable};
use crate::{entry, ModelEntry};
use std::path::Path;

pub(crate) fn registry() -> &'static [ModelEntry] {
    static FIXTURES: &[ModelEntry] = &[entry::<Lag>(), entry::<Gain>()];
    FIXTURES
}

const UNITS: &[Unit] = &[
    Unit {
        name: "N",
        kg: 1,
        m: 1,
        s: -2,
        rad: 0,
    },
    Unit {
        name: "s",
        kg: 0,
        m: 0,
        s: 1,
        rad: 0,
    },
    Unit {
        name: "1/s",
        kg: 0,
        m: 0,
        s: -1,
        rad: 0,
    },
    Unit {
        name: "1",
        kg: 0,
        m: 0,
        s: 0,
        rad: 0,
    },
];

/// Input value that makes `do_step` panic, to test the boundary's catch_unwind.
pub(crate) const PANIC_INPUT: f64 = -999.0;
/// Inputs above this make `do_step` refuse the step.
pub(crate) const REFUSED_INPUT: f64 = 1e6;
/// `validate_tunable` refuses a gain above this.
pub(crate) const MAX_GAIN: f64 = 100.0;

/// y' = (k·u − y)/T, stepped exactly; `y_ff = y + u` feeds the input straight through.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Lag {
    pub(crate) u: f64,
    pub(crate) enabled: bool,
    pub(crate) t_const: f64,
    pub(crate) k: f64,
    pub(crate) n_sub: i32,
    pub(crate) label: String,
    pub(crate) y: f64,
    pub(crate) y_ff: f64,
    pub(crate) count: i32,
    pub(crate) rate: f64,
    pub(crate) resources: String,
}

/// Value references of [`Lag`], in table order.
pub(crate) mod vr {
    pub(crate) const U: u32 = 0;
    pub(crate) const ENABLED: u32 = 1;
    pub(crate) const T: u32 = 2;
    pub(crate) const K: u32 = 3;
    pub(crate) const N_SUB: u32 = 4;
    pub(crate) const LABEL: u32 = 5;
    pub(crate) const Y: u32 = 6;
    pub(crate) const Y_FF: u32 = 7;
    pub(crate) const COUNT: u32 = 8;
    pub(crate) const RATE: u32 = 9;
    pub(crate) const ORDER: u32 = 10;
    pub(crate) const RESOURCES: u32 = 11;
}

/// The fixtures' generating product: a name of their own, so that the layer's tests show it
/// writes whatever a product hands it.
pub(crate) const FIXTURE_TOOL: &str = "fmi-export test fixture";

static LAG_INFO: ModelInfo = ModelInfo {
    generation_tool: FIXTURE_TOOL,
    model_name: "Lag",
    model_identifier: "Lag",
    description: "First-order lag <test fixture> & friends",
    events: "none: a test model",
    units: UNITS,
    default_experiment: (0.0, 10.0, 0.01),
    can_handle_variable_communication_step_size: true,
    can_get_and_set_fmu_state: true,
    can_serialize_fmu_state: true,
};

const fn real(
    name: &'static str,
    causality: Causality,
    variability: Variability,
    unit: &'static str,
    get: fn(&Lag) -> f64,
    set: Option<fn(&mut Lag, f64)>,
) -> Variable<Lag> {
    Variable {
        name,
        causality,
        variability,
        initial: None,
        unit: Some(unit),
        description: "",
        min: None,
        max: None,
        depends_on: None,
        access: Access::Real(get, set),
    }
}

const LAG_TABLE: &[Variable<Lag>] = {
    use Causality::*;
    use Variability::*;
    &[
        Variable {
            description: "input \"u\" & <friends>\nsecond line",
            ..real("u", Input, Continuous, "N", |m| m.u, Some(|m, v| m.u = v))
        },
        Variable {
            name: "enabled",
            causality: Input,
            variability: Discrete,
            initial: None,
            unit: None,
            description: "integrate when true",
            min: None,
            max: None,
            depends_on: None,
            access: Access::Boolean(|m| m.enabled, Some(|m, v| m.enabled = v)),
        },
        Variable {
            min: Some(0.0),
            ..real(
                "T",
                Parameter,
                Fixed,
                "s",
                |m| m.t_const,
                Some(|m, v| m.t_const = v),
            )
        },
        real("k", Parameter, Tunable, "1", |m| m.k, Some(|m, v| m.k = v)),
        Variable {
            name: "n_sub",
            causality: Parameter,
            variability: Fixed,
            initial: None,
            unit: None,
            description: "",
            min: Some(1.0),
            max: Some(100.0),
            depends_on: None,
            access: Access::Integer(|m| m.n_sub, Some(|m, v| m.n_sub = v)),
        },
        Variable {
            name: "label",
            causality: Parameter,
            variability: Fixed,
            initial: None,
            unit: None,
            description: "",
            min: None,
            max: None,
            depends_on: None,
            access: Access::String(|m| &m.label, Some(|m, v| m.label = v.to_string())),
        },
        Variable {
            depends_on: Some(&[]),
            initial: Some(Initial::Calculated),
            ..real("y", Output, Continuous, "N", |m| m.y, None)
        },
        Variable {
            depends_on: Some(&["u"]),
            ..real("y_ff", Output, Continuous, "N", |m| m.y_ff, None)
        },
        Variable {
            name: "count",
            causality: Output,
            variability: Discrete,
            initial: None,
            unit: None,
            description: "steps taken",
            min: None,
            max: None,
            depends_on: None,
            access: Access::Integer(|m| m.count, None),
        },
        real("rate", CalculatedParameter, Fixed, "1/s", |m| m.rate, None),
        Variable {
            name: "order",
            causality: Output,
            variability: Constant,
            initial: None,
            unit: None,
            description: "",
            min: None,
            max: None,
            depends_on: Some(&[]),
            access: Access::Integer(|_| 1, None),
        },
        Variable {
            name: "resources",
            causality: Local,
            variability: Fixed,
            initial: None,
            unit: None,
            description: "the resources folder the importer passed",
            min: None,
            max: None,
            depends_on: None,
            access: Access::String(|m| &m.resources, None),
        },
    ]
};

impl Lag {
    fn outputs(&mut self) {
        self.y_ff = self.y + self.u;
        self.rate = 1.0 / self.t_const;
    }
}

fn put_f64(out: &mut Vec<u8>, v: f64) {
    out.extend_from_slice(&v.to_le_bytes());
}

fn take<const N: usize>(bytes: &mut &[u8]) -> Result<[u8; N], String> {
    if bytes.len() < N {
        return Err("Lag snapshot too short".to_string());
    }
    let (head, rest) = bytes.split_at(N);
    *bytes = rest;
    let mut a = [0u8; N];
    a.copy_from_slice(head);
    Ok(a)
}

impl FmuModel for Lag {
    const INFO: &'static ModelInfo = &LAG_INFO;
    const VARIABLES: &'static [Variable<Self>] = LAG_TABLE;

    fn instantiate(resources: Option<&Path>) -> Result<Self, ModelError> {
        let mut m = Lag {
            u: 0.0,
            enabled: true,
            t_const: 0.5,
            k: 2.0,
            n_sub: 1,
            label: "lag".to_string(),
            y: 0.0,
            y_ff: 0.0,
            count: 0,
            rate: 0.0,
            resources: resources.map_or(String::new(), |p| p.display().to_string()),
        };
        m.outputs();
        Ok(m)
    }

    fn refresh_outputs(&mut self) {
        self.outputs();
    }

    fn exit_initialization(&mut self, _start_time: f64) -> Result<(), ModelError> {
        if self.t_const.is_nan() || self.t_const <= 0.0 {
            return Err(ModelError {
                message: format!("parameter T = {} must be > 0", self.t_const),
                variable: Some("T".to_string()),
            });
        }
        self.outputs();
        Ok(())
    }

    fn validate_tunable(&self) -> Result<(), ModelError> {
        if self.k > MAX_GAIN {
            return Err(ModelError {
                message: format!("parameter k = {} exceeds {MAX_GAIN}", self.k),
                variable: Some("k".to_string()),
            });
        }
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64, log: &mut dyn EventSink) -> StepOutcome {
        if self.u == PANIC_INPUT {
            panic!("fixture asked to panic");
        }
        if self.u > REFUSED_INPUT {
            return StepOutcome::Error(format!("input u = {} is out of range", self.u));
        }
        self.count += 1;
        if !self.u.is_finite() {
            log.log(
                LogCategory::Events,
                format_args!("u is not finite at t = {t}; holding y"),
            );
            return StepOutcome::Warning;
        }
        if self.enabled {
            self.y += (self.k * self.u - self.y) * (1.0 - (-h / self.t_const).exp());
        }
        self.outputs();
        if log.enabled(LogCategory::Events) {
            log.log(
                LogCategory::Events,
                format_args!("step {} ended at t = {}", self.count, t + h),
            );
        }
        StepOutcome::Ok
    }

    fn snapshot(&self) -> Vec<u8> {
        let mut out = Vec::new();
        for v in [self.u, self.t_const, self.k, self.y, self.y_ff, self.rate] {
            put_f64(&mut out, v);
        }
        out.push(u8::from(self.enabled));
        out.extend_from_slice(&self.n_sub.to_le_bytes());
        out.extend_from_slice(&self.count.to_le_bytes());
        out.extend_from_slice(&(self.label.len() as u32).to_le_bytes());
        out.extend_from_slice(self.label.as_bytes());
        out
    }

    fn restore(&mut self, bytes: &[u8]) -> Result<(), ModelError> {
        let mut b = bytes;
        let mut f = [0.0; 6];
        for v in &mut f {
            *v = f64::from_le_bytes(take(&mut b)?);
        }
        let enabled = take::<1>(&mut b)?[0] != 0;
        let n_sub = i32::from_le_bytes(take(&mut b)?);
        let count = i32::from_le_bytes(take(&mut b)?);
        let len = u32::from_le_bytes(take(&mut b)?) as usize;
        if b.len() != len {
            return Err("Lag snapshot has a bad label length".into());
        }
        let label = String::from_utf8(b.to_vec()).map_err(|e| e.to_string())?;
        let [u, t_const, k, y, y_ff, rate] = f;
        *self = Lag {
            u,
            enabled,
            t_const,
            k,
            n_sub,
            label,
            y,
            y_ff,
            count,
            rate,
            resources: std::mem::take(&mut self.resources),
        };
        Ok(())
    }
}

/// y = g·u; no FMU state, constant step size only.
pub(crate) struct Gain {
    u: f64,
    g: f64,
    y: f64,
}

static GAIN_INFO: ModelInfo = ModelInfo {
    generation_tool: FIXTURE_TOOL,
    model_name: "Gain",
    model_identifier: "Gain",
    description: "y = g u",
    events: "none: a test model",
    units: &[],
    default_experiment: (0.0, 1.0, 0.1),
    can_handle_variable_communication_step_size: false,
    can_get_and_set_fmu_state: false,
    can_serialize_fmu_state: false,
};

const fn gain_var(
    name: &'static str,
    causality: Causality,
    variability: Variability,
    access: Access<Gain>,
    depends_on: Option<&'static [&'static str]>,
) -> Variable<Gain> {
    Variable {
        name,
        causality,
        variability,
        initial: None,
        unit: None,
        description: "",
        min: None,
        max: None,
        depends_on,
        access,
    }
}

impl FmuModel for Gain {
    const INFO: &'static ModelInfo = &GAIN_INFO;
    const VARIABLES: &'static [Variable<Self>] = &[
        gain_var(
            "u",
            Causality::Input,
            Variability::Continuous,
            Access::Real(|m| m.u, Some(|m, v| m.u = v)),
            None,
        ),
        gain_var(
            "y",
            Causality::Output,
            Variability::Continuous,
            Access::Real(|m| m.y, None),
            Some(&["u"]),
        ),
        gain_var(
            "g",
            Causality::Parameter,
            Variability::Fixed,
            Access::Real(|m| m.g, Some(|m, v| m.g = v)),
            None,
        ),
    ];

    fn instantiate(_resources: Option<&Path>) -> Result<Self, ModelError> {
        Ok(Gain {
            u: 0.0,
            g: 3.0,
            y: 0.0,
        })
    }

    fn refresh_outputs(&mut self) {
        self.y = self.g * self.u;
    }

    fn exit_initialization(&mut self, _start_time: f64) -> Result<(), ModelError> {
        self.refresh_outputs();
        Ok(())
    }

    fn do_step(&mut self, _t: f64, _h: f64, _log: &mut dyn EventSink) -> StepOutcome {
        self.refresh_outputs();
        StepOutcome::Ok
    }

    fn snapshot(&self) -> Vec<u8> {
        Vec::new()
    }

    fn restore(&mut self, _bytes: &[u8]) -> Result<(), ModelError> {
        Err("Gain has no state to restore".into())
    }
}

/// A table with one of each mistake `check_variables` must catch.
pub(crate) struct Broken;

static BROKEN_INFO: ModelInfo = ModelInfo {
    generation_tool: FIXTURE_TOOL,
    model_name: "Broken",
    model_identifier: "Broken model",
    description: "",
    events: "none: a test model",
    units: &[Unit {
        name: "m",
        kg: 0,
        m: 1,
        s: 0,
        rad: 0,
    }],
    default_experiment: (0.0, -1.0, 0.1),
    can_handle_variable_communication_step_size: true,
    can_get_and_set_fmu_state: false,
    can_serialize_fmu_state: false,
};

const fn broken_base(name: &'static str) -> Variable<Broken> {
    Variable {
        name,
        causality: Causality::Local,
        variability: Variability::Continuous,
        initial: None,
        unit: None,
        description: "",
        min: None,
        max: None,
        depends_on: None,
        access: Access::Real(|_| 0.0, None),
    }
}

impl FmuModel for Broken {
    const INFO: &'static ModelInfo = &BROKEN_INFO;
    const VARIABLES: &'static [Variable<Self>] = &[
        Variable {
            causality: Causality::Input,
            variability: Variability::Fixed,
            ..broken_base("dup")
        },
        broken_base("dup"),
        Variable {
            access: Access::Integer(|_: &Broken| 0, None),
            ..broken_base("int_continuous")
        },
        Variable {
            unit: Some("furlong"),
            ..broken_base("unknown_unit")
        },
        Variable {
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            initial: Some(Initial::Calculated),
            ..broken_base("param_calculated")
        },
        Variable {
            causality: Causality::Input,
            ..broken_base("input_without_setter")
        },
        Variable {
            min: Some(2.0),
            max: Some(1.0),
            ..broken_base("min_above_max")
        },
        Variable {
            causality: Causality::Output,
            depends_on: Some(&["dup_missing"]),
            ..broken_base("depends_on_nothing")
        },
    ];

    fn instantiate(_resources: Option<&Path>) -> Result<Self, ModelError> {
        Ok(Broken)
    }

    fn refresh_outputs(&mut self) {}

    fn exit_initialization(&mut self, _start_time: f64) -> Result<(), ModelError> {
        Ok(())
    }

    fn do_step(&mut self, _t: f64, _h: f64, _log: &mut dyn EventSink) -> StepOutcome {
        StepOutcome::Ok
    }

    fn snapshot(&self) -> Vec<u8> {
        Vec::new()
    }

    fn restore(&mut self, _bytes: &[u8]) -> Result<(), ModelError> {
        Ok(())
    }
}
