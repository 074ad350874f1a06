//! One FMI 2.0 instance: the core instance (`instance_core.rs`) over the FMI 2.0 state
//! machine. Value access lives in `values.rs`, FMU states in `fmu_state_api.rs`; both are
//! further `impl` blocks of [`Instance`].
//!
//! Error policy: every call answered fmi2Error puts the instance in the `Error` state (see
//! `state_machine.rs` for what is still allowed there), and no refused call changes a value, the
//! time or the model: each call checks everything before it writes anything.

use super::fmu_state_api::FmuStates;
use super::model::{FmuModel, StepOutcome};
use super::state_machine::{Call, FmiState};
use super::status::Status;
use super::time::time_tolerance;
use super::types::{
    fmi2DoStepStatus, fmi2False, fmi2LastSuccessfulTime, fmi2Terminated, Fmi2Status,
};
use super::values::Values;
use libc::c_int;
use std::ffi::CStr;

/// Where the value of fmi2GetStatus & co. goes; `None` is a NULL pointer from the master.
pub(crate) enum StatusOut<'a> {
    Status(Option<&'a mut c_int>),
    Real(Option<&'a mut f64>),
    /// No Integer or String status kind exists, so these never write.
    Integer,
    Boolean(Option<&'a mut c_int>),
    String,
}

/// The object-safe face of `Instance<M>` that the extern functions call through; the value
/// and FMU-state functions are its supertraits, implemented in `values.rs` and
/// `fmu_state_api.rs`. Slices and references stand for the master's arrays and
/// out-parameters; `None` means the master passed NULL where something was needed, which the
/// instance reports after its state check.
pub(crate) trait AnyInstance: Values + FmuStates {
    fn set_debug_logging(&mut self, on: bool, categories: Option<&[Option<&CStr>]>) -> Status;
    fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> Status;
    fn enter_initialization_mode(&mut self) -> Status;
    fn exit_initialization_mode(&mut self) -> Status;
    fn terminate(&mut self) -> Status;
    fn reset(&mut self) -> Status;
    /// True when fmi2FreeInstance is allowed; the caller then drops the instance.
    fn may_free(&mut self) -> bool;
    /// Directional derivatives, input/output derivatives, asynchronous steps.
    fn unsupported(&mut self, call: Call) -> Status;
    fn do_step(&mut self, t: f64, h: f64) -> Status;
    fn get_status(&mut self, call: Call, kind: c_int, out: StatusOut<'_>) -> Status;
    /// A panic escaped the model: log it and refuse everything but fmi2FreeInstance.
    fn panicked(&mut self, call: Call, message: &str);
}

/// An FMI 2.0 instance: the core instance over the FMI 2.0 state machine.
pub(crate) type Instance<M> = crate::instance_core::Instance<M, FmiState>;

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

    fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> Status {
        let call = Call::SetupExperiment;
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
        Status::Ok
    }

    fn enter_initialization_mode(&mut self) -> Status {
        if !self.enter(Call::EnterInitializationMode) {
            return Status::Error;
        }
        self.state = FmiState::InitializationMode;
        self.model.refresh_outputs();
        Status::Ok
    }

    fn exit_initialization_mode(&mut self) -> Status {
        let call = Call::ExitInitializationMode;
        if !self.enter(call) {
            return Status::Error;
        }
        // On Err the instance goes to Error, not back to InitializationMode: the standard
        // allows nothing but reading, a saved state, reset or free after fmi2Error. A master
        // that wants to retry resets (start values back) or restores a state it saved in
        // initialization mode, fixes the parameter and exits again.
        match self.model.exit_initialization(self.start_time) {
            Ok(()) => {
                self.state = FmiState::StepComplete;
                self.time = self.start_time;
                Status::Ok
            }
            Err(message) => self.fail(call, message),
        }
    }

    fn terminate(&mut self) -> Status {
        if !self.enter(Call::Terminate) {
            return Status::Error;
        }
        self.state = FmiState::Terminated;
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
                self.state = FmiState::Instantiated;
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

    fn unsupported(&mut self, call: Call) -> Status {
        if !self.enter(call) {
            return Status::Error;
        }
        let why = match call {
            Call::GetDirectionalDerivative => {
                "not supported: this FMU provides no directional derivatives \
                 (providesDirectionalDerivative = false)"
            }
            Call::SetRealInputDerivatives => {
                "not supported: this FMU cannot interpolate inputs (canInterpolateInputs = false)"
            }
            Call::GetRealOutputDerivatives => {
                "not supported: this FMU provides no output derivatives \
                 (maxOutputDerivativeOrder = 0)"
            }
            Call::CancelStep => {
                "not supported: steps are synchronous, there is nothing to cancel \
                 (canRunAsynchronuously = false)"
            }
            _ => "not supported by this FMU",
        };
        self.fail(call, why)
    }

    fn do_step(&mut self, t: f64, h: f64) -> Status {
        let call = Call::DoStep;
        if !self.enter(call) {
            return Status::Error;
        }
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
                         given to fmi2SetupExperiment"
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
        status
    }

    fn get_status(&mut self, call: Call, kind: c_int, out: StatusOut<'_>) -> Status {
        if !self.enter(call) {
            return Status::Error;
        }
        match (out, kind) {
            (StatusOut::Status(value), k) if k == fmi2DoStepStatus => {
                // Every step is synchronous, so the last one is always finished and fine.
                let Some(value) = value else {
                    return self.null(call, "value");
                };
                *value = Fmi2Status::Ok.raw();
                Status::Ok
            }
            (StatusOut::Real(value), k) if k == fmi2LastSuccessfulTime => {
                let Some(value) = value else {
                    return self.null(call, "value");
                };
                *value = self.time;
                Status::Ok
            }
            (StatusOut::Boolean(value), k) if k == fmi2Terminated => {
                let Some(value) = value else {
                    return self.null(call, "value");
                };
                *value = fmi2False;
                Status::Ok
            }
            _ => {
                // fmi2Discard: "the information is not available", which is not an error and
                // leaves the state as it is.
                self.log.line(
                    Status::Discard,
                    super::variables::LogCategory::StatusWarning,
                    &format!(
                        "{}: status kind {kind} is not available here (the FMU steps synchronously)",
                        call.name()
                    ),
                );
                Status::Discard
            }
        }
    }

    fn panicked(&mut self, call: Call, message: &str) {
        self.state = FmiState::Fatal;
        self.log.fatal(&format!(
            "{}: internal error: {message}; the instance can only be freed",
            call.name()
        ));
    }
}
