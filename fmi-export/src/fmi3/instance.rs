//! One FMI 3.0 Co-Simulation instance: the core instance (`../instance_core.rs`) over the
//! FMI 3.0 state machine (`state_machine.rs`). Values live in `values.rs`, FMU states in
//! `../fmu_state_api.rs`, both further `impl` blocks of [`Instance`].
//!
//! Error policy, as in FMI 2.0: every call answered fmi3Error puts the instance in `Error`,
//! and no refused call changes a value, the time or the model.

use super::state_machine::{Call, State};
use super::values::{Dependencies, Get, Set};
use crate::fmu_state_api::FmuStates;
use crate::model::{FmuModel, StepOutcome};
use crate::status::Status;
use crate::time::time_tolerance;
use std::ffi::CStr;

/// The out-arguments of fmi3DoStep.
pub(crate) struct StepOut<'a> {
    pub(crate) event_handling_needed: &'a mut bool,
    pub(crate) terminate_simulation: &'a mut bool,
    pub(crate) early_return: &'a mut bool,
    pub(crate) last_successful_time: &'a mut f64,
}

/// The object-safe face of [`Instance`] the extern functions call through. `None` and `Err`
/// arguments stand for NULL pointers the master passed where something was needed, which the
/// instance reports after its state check.
pub(crate) trait AnyInstance: FmuStates {
    fn set_debug_logging(&mut self, on: bool, categories: Option<&[Option<&CStr>]>) -> Status;
    fn enter_initialization_mode(&mut self, start_time: f64, stop_time: Option<f64>) -> Status;
    fn exit_initialization_mode(&mut self) -> Status;
    fn enter_configuration_mode(&mut self) -> Status;
    fn exit_configuration_mode(&mut self) -> Status;
    fn terminate(&mut self) -> Status;
    fn reset(&mut self) -> Status;
    /// True when fmi3FreeInstance is allowed; the caller then drops the instance.
    fn may_free(&mut self) -> bool;
    fn get_values(&mut self, call: Call, vr: Option<&[u32]>, out: Option<Get<'_>>) -> Status;
    fn set_values(&mut self, call: Call, vr: Option<&[u32]>, values: Option<Set<'_>>) -> Status;
    /// A getter or setter of a type no variable of this FMU has (Float32, Int8 … UInt64 but
    /// Int32, Binary, Clock): fmi3Error naming the type and the variables asked for.
    fn other_type(&mut self, call: Call, type_name: &str, vr: Option<&[u32]>) -> Status;
    fn dependency_count(&mut self, vr: u32, out: Option<&mut usize>) -> Status;
    fn dependencies(&mut self, vr: u32, out: Result<Dependencies<'_>, &'static str>) -> Status;
    /// A function this FMU declares absent: fmi3Error with the reason (after the state check
    /// for functions of the Co-Simulation state machine).
    fn unsupported(&mut self, call: Call) -> Status;
    fn do_step(&mut self, t: f64, h: f64, out: Result<StepOut<'_>, &'static str>) -> Status;
    /// A panic escaped the model: log it and refuse everything but fmi3FreeInstance.
    fn panicked(&mut self, call: Call, message: &str);
}

/// An FMI 3.0 instance: the core instance over the FMI 3.0 state machine.
pub(crate) type Instance<M> = crate::instance_core::Instance<M, State>;

impl<M: FmuModel> AnyInstance for Instance<M> {
    fn set_debug_logging(&mut self, on: bool, categories: Option<&[Option<&CStr>]>) -> Status {
        let call = Call::SetDebugLogging;
        if !self.enter(call) {
            return Status::Error;
        }
        let Some(categories) = categories else {
            return self.null(call, "categories[] with nCategories > 0");
        };
        let mut names = Vec::with_capacity(categories.len());
        for (i, c) in categories.iter().enumerate() {
            match c.map(|c| c.to_str()) {
                None => return self.null(call, &format!("categories[{i}]")),
                Some(Err(_)) => {
                    return self.fail(call, format_args!("categories[{i}] is not UTF-8"))
                }
                Some(Ok(name)) => names.push(name),
            }
        }
        match self.log.set_debug_logging(on, &names) {
            Ok(()) => Status::Ok,
            Err(message) => self.fail(call, message),
        }
    }

    fn enter_initialization_mode(&mut self, start_time: f64, stop_time: Option<f64>) -> Status {
        let call = Call::EnterInitializationMode;
        if !self.enter(call) {
            return Status::Error;
        }
        if !start_time.is_finite() {
            return self.fail(call, format_args!("startTime = {start_time} is not finite"));
        }
        if let Some(stop) = stop_time {
            if !stop.is_finite() || stop < start_time {
                return self.fail(
                    call,
                    format_args!("stopTime = {stop} must be finite and ≥ startTime = {start_time}"),
                );
            }
        }
        self.start_time = start_time;
        self.time = start_time;
        self.stop_time = stop_time;
        self.state = State::InitializationMode;
        self.model.refresh_outputs();
        Status::Ok
    }

    fn exit_initialization_mode(&mut self) -> Status {
        let call = Call::ExitInitializationMode;
        if !self.enter(call) {
            return Status::Error;
        }
        // Without event mode (eventModeUsed = false) the instance goes straight to step mode.
        match self.model.exit_initialization(self.start_time) {
            Ok(()) => {
                self.state = State::StepMode;
                self.time = self.start_time;
                Status::Ok
            }
            Err(message) => self.fail(call, message),
        }
    }

    fn enter_configuration_mode(&mut self) -> Status {
        if !self.enter(Call::EnterConfigurationMode) {
            return Status::Error;
        }
        self.state = State::ConfigurationMode;
        Status::Ok
    }

    fn exit_configuration_mode(&mut self) -> Status {
        if !self.enter(Call::ExitConfigurationMode) {
            return Status::Error;
        }
        self.state = State::Instantiated;
        Status::Ok
    }

    fn terminate(&mut self) -> Status {
        if !self.enter(Call::Terminate) {
            return Status::Error;
        }
        self.state = State::Terminated;
        Status::Ok
    }

    fn reset(&mut self) -> Status {
        let call = Call::Reset;
        if !self.enter(call) {
            return Status::Error;
        }
        match M::instantiate(self.resources.as_deref()) {
            Ok(model) => {
                self.model = model;
                self.state = State::Instantiated;
                self.start_time = 0.0;
                self.time = 0.0;
                self.stop_time = None;
                self.step_size = None;
                self.strings.clear();
                Status::Ok
            }
            Err(message) => self.fail(call, message),
        }
    }

    fn may_free(&mut self) -> bool {
        self.enter(Call::FreeInstance)
    }

    fn get_values(&mut self, call: Call, vr: Option<&[u32]>, out: Option<Get<'_>>) -> Status {
        Instance::get_values(self, call, vr, out)
    }

    fn set_values(&mut self, call: Call, vr: Option<&[u32]>, values: Option<Set<'_>>) -> Status {
        Instance::set_values(self, call, vr, values)
    }

    fn other_type(&mut self, call: Call, type_name: &str, vr: Option<&[u32]>) -> Status {
        Instance::other_type(self, call, type_name, vr)
    }

    fn dependency_count(&mut self, vr: u32, out: Option<&mut usize>) -> Status {
        Instance::dependency_count(self, vr, out)
    }

    fn dependencies(&mut self, vr: u32, out: Result<Dependencies<'_>, &'static str>) -> Status {
        Instance::dependencies(self, vr, out)
    }

    fn unsupported(&mut self, call: Call) -> Status {
        if let Some(why) = call.foreign() {
            return self.fail(call, why);
        }
        if !self.enter(call) {
            return Status::Error;
        }
        let why = match call {
            Call::GetDirectionalDerivative => {
                "not supported: this FMU provides no directional derivatives \
                 (providesDirectionalDerivatives = false)"
            }
            Call::GetAdjointDerivative => {
                "not supported: this FMU provides no adjoint derivatives \
                 (providesAdjointDerivatives = false)"
            }
            Call::GetOutputDerivatives => {
                "not supported: this FMU provides no output derivatives \
                 (maxOutputDerivativeOrder = 0)"
            }
            Call::EnterEventMode => {
                "not supported: this FMU has no event mode (hasEventMode = false)"
            }
            _ => "not supported by this FMU",
        };
        self.fail(call, why)
    }

    fn do_step(&mut self, t: f64, h: f64, out: Result<StepOut<'_>, &'static str>) -> Status {
        let call = Call::DoStep;
        if !self.enter(call) {
            return Status::Error;
        }
        let out = match out {
            Ok(out) => out,
            Err(argument) => return self.null(call, argument),
        };
        *out.event_handling_needed = false;
        *out.terminate_simulation = false;
        *out.early_return = false;
        *out.last_successful_time = self.time;
        if !t.is_finite() {
            return self.fail(
                call,
                format_args!("currentCommunicationPoint = {t} is not finite"),
            );
        }
        if !(h.is_finite() && h > 0.0) {
            return self.fail(
                call,
                format_args!("communicationStepSize = {h} must be finite and > 0"),
            );
        }
        if (t - self.time).abs() > time_tolerance(self.time) {
            let expected = self.time;
            return self.fail(
                call,
                format_args!(
                    "currentCommunicationPoint = {t} is not where the last step ended \
                     ({expected}); every step must start where the previous one ended"
                ),
            );
        }
        if !M::INFO.can_handle_variable_communication_step_size {
            if let Some(h0) = self.step_size {
                if (h - h0).abs() > 1e-9 * h0 {
                    return self.fail(
                        call,
                        format_args!(
                            "communicationStepSize = {h} differs from the first step's {h0}; \
                             this FMU needs a constant step size \
                             (canHandleVariableCommunicationStepSize = false)"
                        ),
                    );
                }
            }
        }
        let end = t + h;
        if let Some(stop) = self.stop_time {
            if end > stop + time_tolerance(stop) {
                return self.fail(
                    call,
                    format_args!(
                        "the step would end at {end}, past stopTime = {stop} \
                         given to fmi3EnterInitializationMode"
                    ),
                );
            }
        }
        let status = match self.model.do_step(t, h, &mut self.log) {
            StepOutcome::Ok => Status::Ok,
            StepOutcome::Warning => Status::Warning,
            StepOutcome::Error(message) => return self.fail(call, message),
        };
        self.time = end;
        self.step_size.get_or_insert(h);
        *out.last_successful_time = end;
        status
    }

    fn panicked(&mut self, call: Call, message: &str) {
        self.state = State::Fatal;
        self.log.fatal(&format!(
            "{}: internal error: {message}; the instance can only be freed",
            call.name()
        ));
    }
}
