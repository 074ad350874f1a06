//! The FMI 2.0 face's state machine: its calling-sequence matrix over the core's states
//! (`machine.rs`), its names for them, and what the core needs of it (`Machine`); FMU states
//! are `fmu_state_api.rs` and `fmu_state_bytes.rs`.
//!
//! The FMI 2.0 Co-Simulation calling-sequence matrix (standard §4.2.4): columns Instantiated
//! … Terminated are the standard's table verbatim, the core's `StepMode` under FMI 2.0's name
//! StepComplete; `ConfigurationMode` is not FMI 2.0's, and no call leads there. Two states
//! are ours:
//!
//! * `Error`, entered by every call answered fmi2Error. The standard says that after fmi2Error
//!   the simulation cannot be continued with the instance except by restoring an FMU state
//!   taken earlier, resetting or freeing it; the master may still read values. So `Error`
//!   allows the value getters, fmi2SetFMUstate (the way back), fmi2Reset, fmi2FreeInstance,
//!   and the FMU-state bookkeeping calls that do not touch the model (free, serialize,
//!   deserialize). fmi2GetFMUstate is refused there: a state saved in `Error` is not the
//!   "formerly stored, non-erroneous" state the standard lets a master go back to.
//! * `Fatal`, entered on a panic: only fmi2FreeInstance.

use crate::assign::CBoolean;
use crate::guid::guid;
use crate::machine::{state_machine, Calls, Machine, State};
use crate::machine::{BUSY, CANCELED, ERROR, FAILED, FATAL, INIT, INST, STEP, TERM};
use crate::model::FmuModel;
use crate::types::{fmi2Boolean, fmi2False, fmi2True};
use crate::variables::VarType;
use std::borrow::Cow;

state_machine! {
    /// The FMI 2.0 face's state machine.
    face Fmi2;
    states {
        Instantiated,
        InitializationMode,
        StepMode = "StepComplete",
        StepInProgress,
        StepFailed,
        StepCanceled,
        Terminated,
        Error,
        Fatal,
    }

    /// Every FMI function that acts on an instance, with the states it is allowed in.
    calls Call("fmi2") {
        SetDebugLogging => ANY_BUT_BUSY | BUSY | ERROR,
        FreeInstance => ANY_BUT_BUSY | ERROR | FATAL,
        SetupExperiment => INST,
        EnterInitializationMode => INST,
        ExitInitializationMode => INIT,
        Terminate => STEP | FAILED,
        Reset => ANY_BUT_BUSY | ERROR,
        GetReal => GETTABLE,
        GetInteger => GETTABLE,
        GetBoolean => GETTABLE,
        GetString => GETTABLE,
        SetReal => INST | INIT | STEP,
        SetInteger => INST | INIT | STEP,
        SetBoolean => INST | INIT | STEP,
        SetString => INST | INIT | STEP,
        GetFMUstate => ANY_BUT_BUSY,
        SetFMUstate => ANY_BUT_BUSY | ERROR,
        FreeFMUstate => ANY_BUT_BUSY | ERROR,
        SerializedFMUstateSize => ANY_BUT_BUSY | ERROR,
        SerializeFMUstate => ANY_BUT_BUSY | ERROR,
        DeSerializeFMUstate => ANY_BUT_BUSY | ERROR,
        GetDirectionalDerivative [NO_DIRECTIONAL_DERIVATIVES] => GETTABLE,
        SetRealInputDerivatives [NO_INPUT_INTERPOLATION] => INST | INIT | STEP,
        GetRealOutputDerivatives [NO_OUTPUT_DERIVATIVES] => STEP | FAILED | CANCELED | TERM | ERROR,
        DoStep => STEP,
        CancelStep [SYNCHRONOUS] => BUSY,
        GetStatus => STATUS,
        GetRealStatus => STATUS,
        GetIntegerStatus => STATUS,
        GetBooleanStatus => STATUS,
        GetStringStatus => STATUS,
    }
}

const ANY_BUT_BUSY: u16 = INST | INIT | STEP | FAILED | CANCELED | TERM;
/// Where values (and directional derivatives) can be read.
const GETTABLE: u16 = INIT | STEP | FAILED | CANCELED | TERM | ERROR;
const STATUS: u16 = STEP | BUSY | FAILED | TERM;

// Why the functions of the capabilities this FMU declares absent are not supported.
const NO_DIRECTIONAL_DERIVATIVES: &str = "not supported: this FMU provides no directional \
     derivatives (providesDirectionalDerivative = false)";
const NO_INPUT_INTERPOLATION: &str =
    "not supported: this FMU cannot interpolate inputs (canInterpolateInputs = false)";
const NO_OUTPUT_DERIVATIVES: &str =
    "not supported: this FMU provides no output derivatives (maxOutputDerivativeOrder = 0)";
const SYNCHRONOUS: &str = "not supported: steps are synchronous, there is nothing to cancel \
     (canRunAsynchronuously = false)";

impl Machine for Fmi2 {
    const INSTANTIATE: &'static str = "fmi2Instantiate";
    const TOKEN: &'static str = "GUID";
    const FMU_STATE: &'static str = "FMUstate";
    const CALLS: Calls<Call> = Calls {
        set_debug_logging: Call::SetDebugLogging,
        exit_initialization_mode: Call::ExitInitializationMode,
        terminate: Call::Terminate,
        reset: Call::Reset,
        free_instance: Call::FreeInstance,
        get_fmu_state: Call::GetFMUstate,
        set_fmu_state: Call::SetFMUstate,
        free_fmu_state: Call::FreeFMUstate,
        serialized_fmu_state_size: Call::SerializedFMUstateSize,
        serialize_fmu_state: Call::SerializeFMUstate,
        deserialize_fmu_state: Call::DeSerializeFMUstate,
    };
    const STOP_TIME_FROM: &'static str = "fmi2SetupExperiment";

    type GetBoolean = fmi2Boolean;
    type SetBoolean = fmi2Boolean;
    const ONE_COUNT: bool = true;
    const TIME: bool = false;
    const NULL_VALUE_REFERENCES: &'static str = "vr[] is NULL but nvr > 0";
    const NULL_VALUES: &'static str = "value[] is NULL but nvr > 0";

    fn type_name(t: VarType) -> &'static str {
        t.xml_name()
    }

    /// The GUID alone: FMI 2.0 states predate the version tag FMI 3.0 adds, and an FMI 3.0
    /// state is refused here as a state of another model.
    fn identity<M: FmuModel>() -> Cow<'static, str> {
        Cow::Borrowed(guid::<M>())
    }
}

impl CBoolean for fmi2Boolean {
    fn truth(self) -> Option<bool> {
        if self == fmi2True {
            Some(true)
        } else if self == fmi2False {
            Some(false)
        } else {
            None
        }
    }

    fn refusal(self) -> String {
        format!("{self} is not an fmi2Boolean (fmi2False = 0, fmi2True = 1)")
    }
}

#[cfg(test)]
#[path = "tests/unit/state_machine.rs"]
mod tests;
