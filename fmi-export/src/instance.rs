//! The FMI 2.0 face of an instance: the core instance (`instance_core.rs`) over the FMI 2.0
//! state machine (`state_machine.rs`), and the calls only FMI 2.0 has or answers its own way
//! (fmi2SetupExperiment, initialization without arguments, fmi2Get*Status). Values, the
//! FMU-state calls, the shared life cycle and the error policy are the core's (`values.rs`,
//! `fmu_state_api.rs`, `instance_core.rs`); `state_machine.rs` says what `Error` allows.

use super::fmu_state_api::FmuStates;
use super::instance_core::LifeCycle;
use super::model::FmuModel;
use super::state_machine::{Call, Fmi2};
use super::status::Status;
use super::types::{fmi2DoStepStatus, fmi2False, fmi2LastSuccessfulTime, fmi2Terminated};
use super::values::Values;
use libc::c_int;

/// Where the value of fmi2GetStatus & co. goes; `None` is a NULL pointer from the master.
pub(crate) enum StatusOut<'a> {
    Status(Option<&'a mut c_int>),
    Real(Option<&'a mut f64>),
    /// No Integer or String status kind exists, so these never write.
    Integer,
    Boolean(Option<&'a mut c_int>),
    String,
}

/// The object-safe face of `Instance<M>` that the extern functions call through; the value,
/// FMU-state and life-cycle functions are its supertraits, implemented in `values.rs`,
/// `fmu_state_api.rs` and `instance_core.rs`. Slices and references stand for the master's
/// arrays and out-parameters; `None` means the master passed NULL where something was needed,
/// which the instance reports after its state check.
pub(crate) trait AnyInstance: Values<Fmi2> + FmuStates + LifeCycle<Call = Call> {
    fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> Status;
    fn enter_initialization_mode(&mut self) -> Status;
    fn do_step(&mut self, t: f64, h: f64) -> Status;
    fn get_status(&mut self, call: Call, kind: c_int, out: StatusOut<'_>) -> Status;
}

/// An FMI 2.0 instance: the core instance over the FMI 2.0 state machine.
pub(crate) type Instance<M> = crate::instance_core::Instance<M, Fmi2>;

// The status kinds are matched by the header's names.
#[allow(non_upper_case_globals)]
impl<M: FmuModel> AnyInstance for Instance<M> {
    fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> Status {
        let call = Call::SetupExperiment;
        if !self.enter(call) {
            return Status::Error;
        }
        self.setup(call, start_time, stop_time)
    }

    fn enter_initialization_mode(&mut self) -> Status {
        if !self.enter(Call::EnterInitializationMode) {
            return Status::Error;
        }
        self.initialize()
    }

    fn do_step(&mut self, t: f64, h: f64) -> Status {
        let call = Call::DoStep;
        if !self.enter(call) {
            return Status::Error;
        }
        self.step(call, t, h)
    }

    fn get_status(&mut self, call: Call, kind: c_int, out: StatusOut<'_>) -> Status {
        if !self.enter(call) {
            return Status::Error;
        }
        // Every step is synchronous, so the last one is always finished and fine.
        let written = match (out, kind) {
            (StatusOut::Status(value), fmi2DoStepStatus) => value.map(|v| *v = Status::Ok.raw()),
            (StatusOut::Real(value), fmi2LastSuccessfulTime) => value.map(|v| *v = self.time),
            (StatusOut::Boolean(value), fmi2Terminated) => value.map(|v| *v = fmi2False),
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
                return Status::Discard;
            }
        };
        match written {
            Some(()) => Status::Ok,
            None => self.null(call, "value"),
        }
    }
}
