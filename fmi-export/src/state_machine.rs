//! The FMI 2.0 state machine and what the core needs of it (`Machine`); FMU states are
//! `fmu_state_api.rs` and `fmu_state_bytes.rs`.
//!
//! The FMI 2.0 Co-Simulation calling-sequence matrix (standard §4.2.4).
//!
//! Columns Instantiated … Terminated are the standard's table verbatim. Two states are ours:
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
use crate::fmu_state_bytes::StateCode;
use crate::guid::guid;
use crate::machine::{state_machine, Calls, Machine};
use crate::model::FmuModel;
use crate::types::{fmi2Boolean, fmi2False, fmi2True};
use crate::variables::VarType;
use std::borrow::Cow;

state_machine! {
    /// Where an instance is in its life cycle.
    states FmiState {
        Instantiated = INST,
        InitializationMode = INIT,
        StepComplete = DONE,
        /// Only after an asynchronous fmi2DoStep returned fmi2Pending; this FMU is synchronous
        /// and never enters it, but the matrix keeps the column so the table stays the
        /// standard's.
        StepInProgress = BUSY,
        /// Only after fmi2DoStep returned fmi2Discard, which this layer never answers.
        StepFailed = FAILED,
        StepCanceled = CANCELED,
        Terminated = TERM,
        Error = ERROR,
        Fatal = FATAL,
    }

    /// Every FMI function that acts on an instance, with the states it is allowed in.
    calls Call("fmi2") {
        SetDebugLogging => ANY_BUT_BUSY | BUSY | ERROR,
        FreeInstance => ANY_BUT_BUSY | ERROR | FATAL,
        SetupExperiment => INST,
        EnterInitializationMode => INST,
        ExitInitializationMode => INIT,
        Terminate => DONE | FAILED,
        Reset => ANY_BUT_BUSY | ERROR,
        GetReal => GETTABLE,
        GetInteger => GETTABLE,
        GetBoolean => GETTABLE,
        GetString => GETTABLE,
        SetReal => INST | INIT | DONE,
        SetInteger => INST | INIT | DONE,
        SetBoolean => INST | INIT | DONE,
        SetString => INST | INIT | DONE,
        GetFMUstate => ANY_BUT_BUSY,
        SetFMUstate => ANY_BUT_BUSY | ERROR,
        FreeFMUstate => ANY_BUT_BUSY | ERROR,
        SerializedFMUstateSize => ANY_BUT_BUSY | ERROR,
        SerializeFMUstate => ANY_BUT_BUSY | ERROR,
        DeSerializeFMUstate => ANY_BUT_BUSY | ERROR,
        GetDirectionalDerivative [NO_DIRECTIONAL_DERIVATIVES] => GETTABLE,
        SetRealInputDerivatives [NO_INPUT_INTERPOLATION] => INST | INIT | DONE,
        GetRealOutputDerivatives [NO_OUTPUT_DERIVATIVES] => DONE | FAILED | CANCELED | TERM | ERROR,
        DoStep => DONE,
        CancelStep [SYNCHRONOUS] => BUSY,
        GetStatus => STATUS,
        GetRealStatus => STATUS,
        GetIntegerStatus => STATUS,
        GetBooleanStatus => STATUS,
        GetStringStatus => STATUS,
    }
}

const ANY_BUT_BUSY: u16 = INST | INIT | DONE | FAILED | CANCELED | TERM;
/// Where values (and directional derivatives) can be read.
const GETTABLE: u16 = INIT | DONE | FAILED | CANCELED | TERM | ERROR;
const STATUS: u16 = DONE | BUSY | FAILED | TERM;

// Why the functions of the capabilities this FMU declares absent are not supported.
const NO_DIRECTIONAL_DERIVATIVES: &str = "not supported: this FMU provides no directional \
     derivatives (providesDirectionalDerivative = false)";
const NO_INPUT_INTERPOLATION: &str =
    "not supported: this FMU cannot interpolate inputs (canInterpolateInputs = false)";
const NO_OUTPUT_DERIVATIVES: &str =
    "not supported: this FMU provides no output derivatives (maxOutputDerivativeOrder = 0)";
const SYNCHRONOUS: &str = "not supported: steps are synchronous, there is nothing to cancel \
     (canRunAsynchronuously = false)";

impl StateCode for FmiState {
    /// The state's place in the matrix; the format's table of codes is this one.
    fn code(self) -> u8 {
        self as u8
    }

    /// Only states a snapshot can be taken in.
    fn from_code(code: u8) -> Option<FmiState> {
        FmiState::ALL
            .into_iter()
            .find(|s| s.code() == code)
            .filter(|s| Call::GetFMUstate.allowed_in(*s))
    }
}

impl Machine for FmiState {
    const INSTANTIATED: Self = FmiState::Instantiated;
    const ERROR: Self = FmiState::Error;
    const FATAL: Self = FmiState::Fatal;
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
    const INITIALIZATION_MODE: Self = FmiState::InitializationMode;
    const STEPPING: Self = FmiState::StepComplete;
    const TERMINATED: Self = FmiState::Terminated;
    const STOP_TIME_FROM: &'static str = "fmi2SetupExperiment";

    #[inline(always)]
    fn before_initialization(self) -> bool {
        matches!(self, FmiState::Instantiated | FmiState::InitializationMode)
    }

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
