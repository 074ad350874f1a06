//! What a fixed-step co-simulation master needs of an FMU, in neither version's words: the
//! one face both importers wear ([`Fmu`]/[`Instance`] for FMI 2.0, [`Fmu3`]/[`Instance3`] for
//! FMI 3.0), so that a master is written once and runs either.
//!
//! Only the calls of a run of fixed steps are here: instantiate with logging on, set
//! parameters, initialize over an experiment, exchange Float64 (FMI 2.0's Real), Int32
//! (Integer) and Boolean values, step, terminate, and read what the FMU logged. Each face maps
//! them onto its own functions; what is particular to one version stays on its own types.

use std::sync::{Arc, Mutex};

use crate::fmi3::{Fmu3, Instance3, Library3, VarType3};
use crate::{
    Causality, DefaultExperiment, Error, Fmu, Instance, Library, LogLine, Status, VarType,
};

/// A variable's type as a master exchanges it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// FMI 2.0 Real, FMI 3.0 Float64.
    Float64,
    /// FMI 2.0 Integer or Enumeration, FMI 3.0 Int32.
    Int32,
    /// Boolean.
    Boolean,
    /// String.
    String,
    /// An FMI 3.0 type a master here does not exchange (Float32, Int8, …, Binary, Clock).
    Other,
}

/// An unpacked archive of one FMI version, as a master sees it.
pub trait CoSimFmu {
    /// The version's instance.
    type Instance: CoSimInstance;

    /// `modelName`.
    fn model_name(&self) -> &str;
    /// The value reference and kind of the variable called `name`.
    fn lookup(&self, name: &str) -> Option<(u32, Kind)>;
    /// The name of the type the variable called `name` declares ("Real", "Float64", …).
    fn type_name(&self, name: &str) -> Option<String>;
    /// The outputs, in document order, that are not Strings (what a master can record as
    /// numbers).
    fn numeric_outputs(&self) -> Vec<&str>;
    /// `DefaultExperiment`, if the description has one.
    fn default_experiment(&self) -> Option<DefaultExperiment>;
    /// Loads the binary and instantiates it for Co-Simulation, named `name`, with logging
    /// on and every message recorded in the instance. The library is returned beside the
    /// instance: the caller keeps it while the instance lives.
    #[allow(clippy::type_complexity)]
    fn instantiate(
        &self,
        name: &str,
    ) -> Result<(<Self::Instance as CoSimInstance>::Library, Self::Instance), Error>;
}

/// The version's function names, for the messages a master writes.
#[derive(Debug, Clone, Copy)]
pub struct Calls {
    pub set_debug_logging: &'static str,
    pub get_f64: &'static str,
    pub set_f64: &'static str,
    pub get_i32: &'static str,
    pub get_bool: &'static str,
    pub enter_initialization_mode: &'static str,
    pub exit_initialization_mode: &'static str,
    pub do_step: &'static str,
    pub terminate: &'static str,
}

/// A live instance of one FMI version, as a master drives it. Every call returns the FMU's
/// status; the typed ones take value references and values index for index (a length
/// mismatch panics, as the faces' own calls do).
pub trait CoSimInstance {
    /// The version's loaded library, which must outlive the instance.
    type Library;
    /// The version's function names.
    const CALLS: Calls;

    fn name(&self) -> &str;
    fn set_debug_logging(&self, logging_on: bool, categories: &[&str]) -> Result<Status, Error>;
    /// The instance's record of logged lines.
    fn log_handle(&self) -> Arc<Mutex<Vec<LogLine>>>;
    /// The logged lines, removed from the record.
    fn take_log(&self) -> Vec<LogLine>;
    fn get_f64(&self, vrs: &[u32], values: &mut [f64]) -> Status;
    fn set_f64(&self, vrs: &[u32], values: &[f64]) -> Status;
    fn get_i32(&self, vrs: &[u32], values: &mut [i32]) -> Status;
    fn set_i32(&self, vrs: &[u32], values: &[i32]) -> Status;
    fn get_bool(&self, vrs: &[u32], values: &mut [bool]) -> Status;
    fn set_bool(&self, vrs: &[u32], values: &[bool]) -> Status;
    /// Fails before calling the FMU only if a value contains NUL.
    fn set_str(&self, vrs: &[u32], values: &[&str]) -> Result<Status, Error>;
    /// Into initialization mode over [`start`, `stop`] (FMI 2.0: fmi2SetupExperiment, then
    /// fmi2EnterInitializationMode); on a status that is not a success, the function that
    /// answered it and the status.
    fn enter_initialization_mode(
        &self,
        start: f64,
        stop: Option<f64>,
    ) -> Result<(), (&'static str, Status)>;
    fn exit_initialization_mode(&self) -> Status;
    /// One step over [`t`, `t + h`] with no FMU state set back before `t`. An FMI 3.0 step
    /// that asks for what fixed steps do not do (an event, an early return, the end of the
    /// simulation) is an [`Error::Coupling`].
    fn do_step(&self, t: f64, h: f64) -> Result<Status, Error>;
    fn terminate(&self) -> Status;
}

impl CoSimFmu for Fmu {
    type Instance = Instance;

    fn model_name(&self) -> &str {
        &self.model_description().model_name
    }

    fn lookup(&self, name: &str) -> Option<(u32, Kind)> {
        let (vr, var_type) = self.model_description().vr(name)?;
        Some((vr, var_type.into()))
    }

    fn type_name(&self, name: &str) -> Option<String> {
        let var = self.model_description().variable(name)?;
        Some(format!("{:?}", var.var_type))
    }

    fn numeric_outputs(&self) -> Vec<&str> {
        let variables = &self.model_description().variables;
        let outputs = variables
            .iter()
            .filter(|v| v.causality == Causality::Output);
        outputs
            .filter(|v| v.var_type != VarType::String)
            .map(|v| v.name.as_str())
            .collect()
    }

    fn default_experiment(&self) -> Option<DefaultExperiment> {
        self.model_description().default_experiment
    }

    fn instantiate(&self, name: &str) -> Result<(Library, Instance), Error> {
        let library = self.load()?;
        let guid = &self.model_description().guid;
        let instance = library.instantiate(name, guid, Some(&self.resource_uri()), true)?;
        Ok((library, instance))
    }
}

impl CoSimInstance for Instance {
    type Library = Library;
    const CALLS: Calls = Calls {
        set_debug_logging: "fmi2SetDebugLogging",
        get_f64: "fmi2GetReal",
        set_f64: "fmi2SetReal",
        get_i32: "fmi2GetInteger",
        get_bool: "fmi2GetBoolean",
        enter_initialization_mode: "fmi2EnterInitializationMode",
        exit_initialization_mode: "fmi2ExitInitializationMode",
        do_step: "fmi2DoStep",
        terminate: "fmi2Terminate",
    };

    fn name(&self) -> &str {
        Instance::name(self)
    }
    fn set_debug_logging(&self, logging_on: bool, categories: &[&str]) -> Result<Status, Error> {
        Instance::set_debug_logging(self, logging_on, categories)
    }
    fn log_handle(&self) -> Arc<Mutex<Vec<LogLine>>> {
        Instance::log_handle(self)
    }
    fn take_log(&self) -> Vec<LogLine> {
        Instance::take_log(self)
    }
    fn get_f64(&self, vrs: &[u32], values: &mut [f64]) -> Status {
        self.get_real(vrs, values)
    }
    fn set_f64(&self, vrs: &[u32], values: &[f64]) -> Status {
        self.set_real(vrs, values)
    }
    fn get_i32(&self, vrs: &[u32], values: &mut [i32]) -> Status {
        self.get_integer(vrs, values)
    }
    fn set_i32(&self, vrs: &[u32], values: &[i32]) -> Status {
        self.set_integer(vrs, values)
    }
    fn get_bool(&self, vrs: &[u32], values: &mut [bool]) -> Status {
        self.get_boolean(vrs, values)
    }
    fn set_bool(&self, vrs: &[u32], values: &[bool]) -> Status {
        self.set_boolean(vrs, values)
    }
    fn set_str(&self, vrs: &[u32], values: &[&str]) -> Result<Status, Error> {
        self.set_string(vrs, values)
    }
    fn enter_initialization_mode(
        &self,
        start: f64,
        stop: Option<f64>,
    ) -> Result<(), (&'static str, Status)> {
        let s = self.setup_experiment(None, start, stop);
        if !s.is_success() {
            return Err(("fmi2SetupExperiment", s));
        }
        match Instance::enter_initialization_mode(self) {
            s if s.is_success() => Ok(()),
            s => Err((Self::CALLS.enter_initialization_mode, s)),
        }
    }
    fn exit_initialization_mode(&self) -> Status {
        Instance::exit_initialization_mode(self)
    }
    fn do_step(&self, t: f64, h: f64) -> Result<Status, Error> {
        Ok(Instance::do_step(self, t, h, true))
    }
    fn terminate(&self) -> Status {
        Instance::terminate(self)
    }
}

impl CoSimFmu for Fmu3 {
    type Instance = Instance3;

    fn model_name(&self) -> &str {
        &self.model_description().model_name
    }

    fn lookup(&self, name: &str) -> Option<(u32, Kind)> {
        let (vr, var_type) = self.model_description().vr(name)?;
        Some((vr, (&var_type).into()))
    }

    fn type_name(&self, name: &str) -> Option<String> {
        Some(match &self.model_description().variable(name)?.var_type {
            VarType3::Other(element) => element.clone(),
            known => format!("{known:?}"),
        })
    }

    fn numeric_outputs(&self) -> Vec<&str> {
        let variables = &self.model_description().variables;
        let outputs = variables.iter().filter(|v| v.causality == "output");
        outputs
            .filter(|v| v.var_type != VarType3::String)
            .map(|v| v.name.as_str())
            .collect()
    }

    fn default_experiment(&self) -> Option<DefaultExperiment> {
        self.model_description().default_experiment
    }

    fn instantiate(&self, name: &str) -> Result<(Library3, Instance3), Error> {
        let library = self.load()?;
        let token = &self.model_description().instantiation_token;
        let resources = self.resource_path();
        let instance = library.instantiate_co_simulation(name, token, Some(&resources), true)?;
        Ok((library, instance))
    }
}

impl CoSimInstance for Instance3 {
    type Library = Library3;
    const CALLS: Calls = Calls {
        set_debug_logging: "fmi3SetDebugLogging",
        get_f64: "fmi3GetFloat64",
        set_f64: "fmi3SetFloat64",
        get_i32: "fmi3GetInt32",
        get_bool: "fmi3GetBoolean",
        enter_initialization_mode: "fmi3EnterInitializationMode",
        exit_initialization_mode: "fmi3ExitInitializationMode",
        do_step: "fmi3DoStep",
        terminate: "fmi3Terminate",
    };

    fn name(&self) -> &str {
        Instance3::name(self)
    }
    fn set_debug_logging(&self, logging_on: bool, categories: &[&str]) -> Result<Status, Error> {
        Instance3::set_debug_logging(self, logging_on, categories)
    }
    fn log_handle(&self) -> Arc<Mutex<Vec<LogLine>>> {
        Instance3::log_handle(self)
    }
    fn take_log(&self) -> Vec<LogLine> {
        Instance3::take_log(self)
    }
    fn get_f64(&self, vrs: &[u32], values: &mut [f64]) -> Status {
        self.get_float64(vrs, values)
    }
    fn set_f64(&self, vrs: &[u32], values: &[f64]) -> Status {
        self.set_float64(vrs, values)
    }
    fn get_i32(&self, vrs: &[u32], values: &mut [i32]) -> Status {
        self.get_int32(vrs, values)
    }
    fn set_i32(&self, vrs: &[u32], values: &[i32]) -> Status {
        self.set_int32(vrs, values)
    }
    fn get_bool(&self, vrs: &[u32], values: &mut [bool]) -> Status {
        self.get_boolean(vrs, values)
    }
    fn set_bool(&self, vrs: &[u32], values: &[bool]) -> Status {
        self.set_boolean(vrs, values)
    }
    fn set_str(&self, vrs: &[u32], values: &[&str]) -> Result<Status, Error> {
        self.set_string(vrs, values)
    }
    fn enter_initialization_mode(
        &self,
        start: f64,
        stop: Option<f64>,
    ) -> Result<(), (&'static str, Status)> {
        match Instance3::enter_initialization_mode(self, None, start, stop) {
            s if s.is_success() => Ok(()),
            s => Err((Self::CALLS.enter_initialization_mode, s)),
        }
    }
    fn exit_initialization_mode(&self) -> Status {
        Instance3::exit_initialization_mode(self)
    }
    fn do_step(&self, t: f64, h: f64) -> Result<Status, Error> {
        let step = Instance3::do_step(self, t, h, true);
        let asks = step.terminate_simulation || step.early_return || step.event_handling_needed;
        if step.status.is_success() && asks {
            return Err(Error::Coupling(format!(
                "{}: fmi3DoStep at t = {t} asked for what a co-simulation of fixed steps does \
                 not do: {step:?}",
                self.name()
            )));
        }
        Ok(step.status)
    }
    fn terminate(&self) -> Status {
        Instance3::terminate(self)
    }
}
