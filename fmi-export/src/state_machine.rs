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

use crate::fmu_state_bytes::StateCode;
use crate::guid::guid;
use crate::instance_core::{Calls, Machine};
use crate::model::FmuModel;
use std::borrow::Cow;

/// Where an instance is in its life cycle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum FmiState {
    Instantiated,
    InitializationMode,
    StepComplete,
    /// Only after an asynchronous fmi2DoStep returned fmi2Pending; this FMU is synchronous and
    /// never enters it, but the matrix keeps the column so the table stays the standard's.
    StepInProgress,
    /// Only after fmi2DoStep returned fmi2Discard, which this layer never answers.
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
    Fatal,
}

impl FmiState {
    pub(crate) const ALL: [FmiState; 9] = [
        FmiState::Instantiated,
        FmiState::InitializationMode,
        FmiState::StepComplete,
        FmiState::StepInProgress,
        FmiState::StepFailed,
        FmiState::StepCanceled,
        FmiState::Terminated,
        FmiState::Error,
        FmiState::Fatal,
    ];

    pub(crate) fn name(self) -> &'static str {
        match self {
            FmiState::Instantiated => "Instantiated",
            FmiState::InitializationMode => "InitializationMode",
            FmiState::StepComplete => "StepComplete",
            FmiState::StepInProgress => "StepInProgress",
            FmiState::StepFailed => "StepFailed",
            FmiState::StepCanceled => "StepCanceled",
            FmiState::Terminated => "Terminated",
            FmiState::Error => "Error",
            FmiState::Fatal => "Fatal",
        }
    }

    fn bit(self) -> u16 {
        1 << (self as u16)
    }
}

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
    type Call = Call;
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

    fn state_name(self) -> &'static str {
        self.name()
    }

    fn call_name(call: Call) -> &'static str {
        call.name()
    }

    #[inline]
    fn allowed(call: Call, state: FmiState) -> bool {
        call.allowed_in(state)
    }

    fn before_initialization(self) -> bool {
        matches!(self, FmiState::Instantiated | FmiState::InitializationMode)
    }

    /// The GUID alone: FMI 2.0 states predate the version tag FMI 3.0 adds, and an FMI 3.0
    /// state is refused here as a state of another model.
    fn identity<M: FmuModel>() -> Cow<'static, str> {
        Cow::Borrowed(guid::<M>())
    }
}

/// Every FMI function that acts on an instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Call {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

const INST: u16 = 1 << FmiState::Instantiated as u16;
const INIT: u16 = 1 << FmiState::InitializationMode as u16;
const DONE: u16 = 1 << FmiState::StepComplete as u16;
const BUSY: u16 = 1 << FmiState::StepInProgress as u16;
const FAILED: u16 = 1 << FmiState::StepFailed as u16;
const CANCELED: u16 = 1 << FmiState::StepCanceled as u16;
const TERM: u16 = 1 << FmiState::Terminated as u16;
const ERROR: u16 = 1 << FmiState::Error as u16;
const FATAL: u16 = 1 << FmiState::Fatal as u16;

impl Call {
    #[cfg(test)]
    pub(crate) const ALL: [Call; 31] = [
        Call::SetDebugLogging,
        Call::FreeInstance,
        Call::SetupExperiment,
        Call::EnterInitializationMode,
        Call::ExitInitializationMode,
        Call::Terminate,
        Call::Reset,
        Call::GetReal,
        Call::GetInteger,
        Call::GetBoolean,
        Call::GetString,
        Call::SetReal,
        Call::SetInteger,
        Call::SetBoolean,
        Call::SetString,
        Call::GetFMUstate,
        Call::SetFMUstate,
        Call::FreeFMUstate,
        Call::SerializedFMUstateSize,
        Call::SerializeFMUstate,
        Call::DeSerializeFMUstate,
        Call::GetDirectionalDerivative,
        Call::SetRealInputDerivatives,
        Call::GetRealOutputDerivatives,
        Call::DoStep,
        Call::CancelStep,
        Call::GetStatus,
        Call::GetRealStatus,
        Call::GetIntegerStatus,
        Call::GetBooleanStatus,
        Call::GetStringStatus,
    ];

    pub(crate) fn name(self) -> &'static str {
        match self {
            Call::SetDebugLogging => "fmi2SetDebugLogging",
            Call::FreeInstance => "fmi2FreeInstance",
            Call::SetupExperiment => "fmi2SetupExperiment",
            Call::EnterInitializationMode => "fmi2EnterInitializationMode",
            Call::ExitInitializationMode => "fmi2ExitInitializationMode",
            Call::Terminate => "fmi2Terminate",
            Call::Reset => "fmi2Reset",
            Call::GetReal => "fmi2GetReal",
            Call::GetInteger => "fmi2GetInteger",
            Call::GetBoolean => "fmi2GetBoolean",
            Call::GetString => "fmi2GetString",
            Call::SetReal => "fmi2SetReal",
            Call::SetInteger => "fmi2SetInteger",
            Call::SetBoolean => "fmi2SetBoolean",
            Call::SetString => "fmi2SetString",
            Call::GetFMUstate => "fmi2GetFMUstate",
            Call::SetFMUstate => "fmi2SetFMUstate",
            Call::FreeFMUstate => "fmi2FreeFMUstate",
            Call::SerializedFMUstateSize => "fmi2SerializedFMUstateSize",
            Call::SerializeFMUstate => "fmi2SerializeFMUstate",
            Call::DeSerializeFMUstate => "fmi2DeSerializeFMUstate",
            Call::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            Call::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            Call::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            Call::DoStep => "fmi2DoStep",
            Call::CancelStep => "fmi2CancelStep",
            Call::GetStatus => "fmi2GetStatus",
            Call::GetRealStatus => "fmi2GetRealStatus",
            Call::GetIntegerStatus => "fmi2GetIntegerStatus",
            Call::GetBooleanStatus => "fmi2GetBooleanStatus",
            Call::GetStringStatus => "fmi2GetStringStatus",
        }
    }

    fn mask(self) -> u16 {
        const ANY_BUT_BUSY: u16 = INST | INIT | DONE | FAILED | CANCELED | TERM;
        match self {
            Call::SetDebugLogging => ANY_BUT_BUSY | BUSY | ERROR,
            Call::FreeInstance => ANY_BUT_BUSY | ERROR | FATAL,
            Call::Reset => ANY_BUT_BUSY | ERROR,
            Call::SetupExperiment | Call::EnterInitializationMode => INST,
            Call::ExitInitializationMode => INIT,
            Call::Terminate => DONE | FAILED,
            Call::GetReal | Call::GetInteger | Call::GetBoolean | Call::GetString => {
                INIT | DONE | FAILED | CANCELED | TERM | ERROR
            }
            Call::SetReal | Call::SetInteger | Call::SetBoolean | Call::SetString => {
                INST | INIT | DONE
            }
            Call::GetFMUstate => ANY_BUT_BUSY,
            Call::SetFMUstate
            | Call::FreeFMUstate
            | Call::SerializedFMUstateSize
            | Call::SerializeFMUstate
            | Call::DeSerializeFMUstate => ANY_BUT_BUSY | ERROR,
            Call::GetDirectionalDerivative => INIT | DONE | FAILED | CANCELED | TERM | ERROR,
            Call::SetRealInputDerivatives => INST | INIT | DONE,
            Call::GetRealOutputDerivatives => DONE | FAILED | CANCELED | TERM | ERROR,
            Call::DoStep => DONE,
            Call::CancelStep => BUSY,
            Call::GetStatus
            | Call::GetRealStatus
            | Call::GetIntegerStatus
            | Call::GetBooleanStatus
            | Call::GetStringStatus => DONE | BUSY | FAILED | TERM,
        }
    }

    #[inline]
    pub(crate) fn allowed_in(self, state: FmiState) -> bool {
        self.mask() & state.bit() != 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_state_saved_in_error_or_fatal_or_mid_step_does_not_read_back() {
        for s in FmiState::ALL {
            let readable = FmiState::from_code(s.code()) == Some(s);
            assert_eq!(readable, Call::GetFMUstate.allowed_in(s), "{}", s.name());
        }
        for s in [FmiState::StepInProgress, FmiState::Error, FmiState::Fatal] {
            assert_eq!(FmiState::from_code(s.code()), None, "{}", s.name());
        }
    }
}
