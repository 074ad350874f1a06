//! The FMI 3.0 face of a Co-Simulation instance: the core instance (`../instance_core.rs`)
//! over the FMI 3.0 state machine (`state_machine.rs`), and the calls FMI 3.0 has or answers
//! its own way (initialization with the experiment's times, configuration mode, fmi3DoStep's
//! out-arguments, its unsupported functions). What FMI 3.0 adds to the values is `values.rs`;
//! the values, FMU-state calls, shared life cycle and error policy are the core's
//! (`../values.rs`, `../fmu_state_api.rs`, `../instance_core.rs`).

use super::state_machine::{Call, Fmi3};
use super::values::Fmi3Values;
use crate::fmu_state_api::FmuStates;
use crate::instance_core::LifeCycle;
use crate::machine::State;
use crate::model::FmuModel;
use crate::status::Status;
use crate::values::Values;

/// The out-arguments of fmi3DoStep: eventHandlingNeeded, terminateSimulation, earlyReturn
/// and lastSuccessfulTime.
pub(crate) type StepOut<'a> = (&'a mut bool, &'a mut bool, &'a mut bool, &'a mut f64);

/// The object-safe face of [`Instance`] the extern functions call through; the FMU-state and
/// life-cycle functions are its supertraits. `None` and `Err` arguments stand for NULL
/// pointers the master passed where something was needed, which the instance reports after
/// its state check.
pub(crate) trait AnyInstance:
    Values<Fmi3> + Fmi3Values + FmuStates + LifeCycle<Call = Call>
{
    fn enter_initialization_mode(&mut self, start_time: f64, stop_time: Option<f64>) -> Status;
    fn enter_configuration_mode(&mut self) -> Status;
    fn exit_configuration_mode(&mut self) -> Status;
    fn do_step(&mut self, t: f64, h: f64, out: Result<StepOut<'_>, &'static str>) -> Status;

    /// A function without a body of its own: a getter or setter of a type no variable of
    /// this FMU has, given the value references the master passed (`vr`), or else a function
    /// this FMU declares absent.
    fn refuse(&mut self, call: Call, vr: Option<Option<&[u32]>>) -> Status {
        match (vr, other_type(call)) {
            (Some(vr), Some(type_name)) => self.other_type(call, type_name, vr),
            _ => self.unsupported(call),
        }
    }
}

/// The type of a getter's or setter's family when no variable of the tables is of it (all
/// but Float64, Int32, Boolean and String).
fn other_type(call: Call) -> Option<&'static str> {
    const OTHER_TYPES: [&str; 10] = [
        "Float32", "Int8", "UInt8", "Int16", "UInt16", "UInt32", "Int64", "UInt64", "Binary",
        "Clock",
    ];
    let name = call.name();
    let t = name
        .strip_prefix("fmi3Get")
        .or_else(|| name.strip_prefix("fmi3Set"))?;
    OTHER_TYPES.into_iter().find(|o| *o == t)
}

/// An FMI 3.0 instance: the core instance over the FMI 3.0 state machine.
pub(crate) type Instance<M> = crate::instance_core::Instance<M, Fmi3>;

impl<M: FmuModel> AnyInstance for Instance<M> {
    fn enter_initialization_mode(&mut self, start_time: f64, stop_time: Option<f64>) -> Status {
        let call = Call::EnterInitializationMode;
        if !self.enter(call) {
            return Status::Error;
        }
        match self.setup(call, start_time, stop_time) {
            Status::Ok => self.initialize(),
            refused => refused,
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

    fn do_step(&mut self, t: f64, h: f64, out: Result<StepOut<'_>, &'static str>) -> Status {
        let call = Call::DoStep;
        if !self.enter(call) {
            return Status::Error;
        }
        let (event_handling_needed, terminate_simulation, early_return, last_successful_time) =
            match out {
                Ok(out) => out,
                Err(argument) => return self.null(call, argument),
            };
        *event_handling_needed = false;
        *terminate_simulation = false;
        *early_return = false;
        let status = self.step(call, t, h);
        // the step's end if it stepped
        *last_successful_time = self.time;
        status
    }
}
