//! The FMI 3.0 state machine and what the core needs of it (`Machine`); FMU states are
//! `../fmu_state_api.rs` and `../fmu_state_bytes.rs`.
//!
//! The FMI 3.0 Co-Simulation calling-sequence matrix this layer implements (the standard's
//! state machine of §4.3, restricted to what a Co-Simulation FMU without event mode, clocks
//! or intermediate updates can reach); `docs/fmi3-cs-states.md` shows it as a table.
//!
//! As in the FMI 2.0 layer, two states are ours: `Error`, entered by every call answered
//! fmi3Error (the getters, fmi3SetFMUState and the FMU-state bookkeeping, fmi3Reset and
//! fmi3FreeInstance stay allowed), and `Fatal`, entered on a panic (only fmi3FreeInstance).
//! Functions of Model Exchange, Scheduled Execution, clocks and event mode are refused in
//! every state with the reason, and the XML declares the capabilities they need absent.

use crate::fmu_state_bytes::{self, LayerState, StateCode};
use crate::guid::guid;
use crate::instance_core::{Calls, Machine};
use crate::model::FmuModel;
use std::borrow::Cow;

/// Where an FMI 3.0 instance is in its life cycle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum State {
    Instantiated,
    ConfigurationMode,
    InitializationMode,
    StepMode,
    Terminated,
    Error,
    Fatal,
}

impl State {
    #[cfg(test)]
    pub(crate) const ALL: [State; 7] = [
        State::Instantiated,
        State::ConfigurationMode,
        State::InitializationMode,
        State::StepMode,
        State::Terminated,
        State::Error,
        State::Fatal,
    ];

    pub(crate) fn name(self) -> &'static str {
        match self {
            State::Instantiated => "Instantiated",
            State::ConfigurationMode => "ConfigurationMode",
            State::InitializationMode => "InitializationMode",
            State::StepMode => "StepMode",
            State::Terminated => "Terminated",
            State::Error => "Error",
            State::Fatal => "Fatal",
        }
    }

    fn bit(self) -> u16 {
        1 << (self as u16)
    }
}

/// The FMU-state bytes store the life-cycle state as one byte from a table both faces share;
/// FMI 3.0's states take the codes of their FMI 2.0 counterparts: Instantiated,
/// InitializationMode and Terminated those of the same names, StepMode that of StepComplete
/// (the state a step leaves an FMI 2.0 instance in). Configuration mode cannot be saved.
impl StateCode for State {
    fn code(self) -> u8 {
        match self {
            State::Instantiated => 0,
            State::InitializationMode => 1,
            State::Terminated => 6,
            // GetFMUState is refused in every other state before it gets here.
            _ => 2,
        }
    }

    fn from_code(code: u8) -> Option<State> {
        match code {
            0 => Some(State::Instantiated),
            1 => Some(State::InitializationMode),
            2 => Some(State::StepMode),
            6 => Some(State::Terminated),
            _ => None,
        }
    }
}

impl Machine for State {
    type Call = Call;
    const INSTANTIATED: Self = State::Instantiated;
    const ERROR: Self = State::Error;
    const FATAL: Self = State::Fatal;
    const INSTANTIATE: &'static str = "fmi3InstantiateCoSimulation";
    const TOKEN: &'static str = "instantiationToken";
    const FMU_STATE: &'static str = "FMUState";
    const CALLS: Calls<Call> = Calls {
        set_debug_logging: Call::SetDebugLogging,
        exit_initialization_mode: Call::ExitInitializationMode,
        terminate: Call::Terminate,
        reset: Call::Reset,
        free_instance: Call::FreeInstance,
        get_fmu_state: Call::GetFMUState,
        set_fmu_state: Call::SetFMUState,
        free_fmu_state: Call::FreeFMUState,
        serialized_fmu_state_size: Call::SerializedFMUStateSize,
        serialize_fmu_state: Call::SerializeFMUState,
        deserialize_fmu_state: Call::DeserializeFMUState,
    };
    const INITIALIZATION_MODE: Self = State::InitializationMode;
    const STEPPING: Self = State::StepMode;
    const TERMINATED: Self = State::Terminated;
    const STOP_TIME_FROM: &'static str = "fmi3EnterInitializationMode";

    fn state_name(self) -> &'static str {
        self.name()
    }

    fn call_name(call: Call) -> &'static str {
        call.name()
    }

    #[inline]
    fn allowed(call: Call, state: State) -> bool {
        call.allowed_in(state)
    }

    fn before_initialization(self) -> bool {
        matches!(self, State::Instantiated | State::InitializationMode)
    }

    /// The FMI version is part of the identity the bytes store in place of the GUID, so an
    /// FMI 2.0 state is refused here by name, and an FMI 3.0 state by an FMI 2.0 instance as
    /// a state of another model.
    fn identity<M: FmuModel>() -> Cow<'static, str> {
        Cow::Owned(format!("FMI 3.0 {}", guid::<M>()))
    }

    /// An FMI 2.0 state of the same model is named as such.
    fn decode<M: FmuModel>(bytes: &[u8]) -> Result<(LayerState<State>, &[u8]), String> {
        match fmu_state_bytes::decode(&Self::identity::<M>(), bytes) {
            Ok(decoded) => Ok(decoded),
            Err(_) if fmu_state_bytes::decode::<State>(guid::<M>(), bytes).is_ok() => Err(
                "this is an FMI 2.0 FMU state of this model; an FMI 3.0 instance restores \
                 FMI 3.0 states only"
                    .to_string(),
            ),
            Err(e) => Err(e.to_string()),
        }
    }
}

/// Every FMI 3.0 function that acts on an instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Call {
    SetDebugLogging,
    FreeInstance,
    EnterInitializationMode,
    ExitInitializationMode,
    EnterEventMode,
    Terminate,
    Reset,
    GetFloat32,
    GetFloat64,
    GetInt8,
    GetUInt8,
    GetInt16,
    GetUInt16,
    GetInt32,
    GetUInt32,
    GetInt64,
    GetUInt64,
    GetBoolean,
    GetString,
    GetBinary,
    GetClock,
    SetFloat32,
    SetFloat64,
    SetInt8,
    SetUInt8,
    SetInt16,
    SetUInt16,
    SetInt32,
    SetUInt32,
    SetInt64,
    SetUInt64,
    SetBoolean,
    SetString,
    SetBinary,
    SetClock,
    GetNumberOfVariableDependencies,
    GetVariableDependencies,
    GetFMUState,
    SetFMUState,
    FreeFMUState,
    SerializedFMUStateSize,
    SerializeFMUState,
    DeserializeFMUState,
    GetDirectionalDerivative,
    GetAdjointDerivative,
    EnterConfigurationMode,
    ExitConfigurationMode,
    GetIntervalDecimal,
    GetIntervalFraction,
    GetShiftDecimal,
    GetShiftFraction,
    SetIntervalDecimal,
    SetIntervalFraction,
    SetShiftDecimal,
    SetShiftFraction,
    EvaluateDiscreteStates,
    UpdateDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetContinuousStateDerivatives,
    GetEventIndicators,
    GetContinuousStates,
    GetNominalsOfContinuousStates,
    GetNumberOfEventIndicators,
    GetNumberOfContinuousStates,
    EnterStepMode,
    GetOutputDerivatives,
    DoStep,
    ActivateModelPartition,
}

const INST: u16 = 1 << State::Instantiated as u16;
const CONF: u16 = 1 << State::ConfigurationMode as u16;
const INIT: u16 = 1 << State::InitializationMode as u16;
const STEP: u16 = 1 << State::StepMode as u16;
const TERM: u16 = 1 << State::Terminated as u16;
const ERROR: u16 = 1 << State::Error as u16;
const FATAL: u16 = 1 << State::Fatal as u16;

impl Call {
    #[cfg(test)]
    pub(crate) const ALL: [Call; 71] = [
        Call::SetDebugLogging,
        Call::FreeInstance,
        Call::EnterInitializationMode,
        Call::ExitInitializationMode,
        Call::EnterEventMode,
        Call::Terminate,
        Call::Reset,
        Call::GetFloat32,
        Call::GetFloat64,
        Call::GetInt8,
        Call::GetUInt8,
        Call::GetInt16,
        Call::GetUInt16,
        Call::GetInt32,
        Call::GetUInt32,
        Call::GetInt64,
        Call::GetUInt64,
        Call::GetBoolean,
        Call::GetString,
        Call::GetBinary,
        Call::GetClock,
        Call::SetFloat32,
        Call::SetFloat64,
        Call::SetInt8,
        Call::SetUInt8,
        Call::SetInt16,
        Call::SetUInt16,
        Call::SetInt32,
        Call::SetUInt32,
        Call::SetInt64,
        Call::SetUInt64,
        Call::SetBoolean,
        Call::SetString,
        Call::SetBinary,
        Call::SetClock,
        Call::GetNumberOfVariableDependencies,
        Call::GetVariableDependencies,
        Call::GetFMUState,
        Call::SetFMUState,
        Call::FreeFMUState,
        Call::SerializedFMUStateSize,
        Call::SerializeFMUState,
        Call::DeserializeFMUState,
        Call::GetDirectionalDerivative,
        Call::GetAdjointDerivative,
        Call::EnterConfigurationMode,
        Call::ExitConfigurationMode,
        Call::GetIntervalDecimal,
        Call::GetIntervalFraction,
        Call::GetShiftDecimal,
        Call::GetShiftFraction,
        Call::SetIntervalDecimal,
        Call::SetIntervalFraction,
        Call::SetShiftDecimal,
        Call::SetShiftFraction,
        Call::EvaluateDiscreteStates,
        Call::UpdateDiscreteStates,
        Call::EnterContinuousTimeMode,
        Call::CompletedIntegratorStep,
        Call::SetTime,
        Call::SetContinuousStates,
        Call::GetContinuousStateDerivatives,
        Call::GetEventIndicators,
        Call::GetContinuousStates,
        Call::GetNominalsOfContinuousStates,
        Call::GetNumberOfEventIndicators,
        Call::GetNumberOfContinuousStates,
        Call::EnterStepMode,
        Call::GetOutputDerivatives,
        Call::DoStep,
        Call::ActivateModelPartition,
    ];

    pub(crate) fn name(self) -> &'static str {
        match self {
            Call::SetDebugLogging => "fmi3SetDebugLogging",
            Call::FreeInstance => "fmi3FreeInstance",
            Call::EnterInitializationMode => "fmi3EnterInitializationMode",
            Call::ExitInitializationMode => "fmi3ExitInitializationMode",
            Call::EnterEventMode => "fmi3EnterEventMode",
            Call::Terminate => "fmi3Terminate",
            Call::Reset => "fmi3Reset",
            Call::GetFloat32 => "fmi3GetFloat32",
            Call::GetFloat64 => "fmi3GetFloat64",
            Call::GetInt8 => "fmi3GetInt8",
            Call::GetUInt8 => "fmi3GetUInt8",
            Call::GetInt16 => "fmi3GetInt16",
            Call::GetUInt16 => "fmi3GetUInt16",
            Call::GetInt32 => "fmi3GetInt32",
            Call::GetUInt32 => "fmi3GetUInt32",
            Call::GetInt64 => "fmi3GetInt64",
            Call::GetUInt64 => "fmi3GetUInt64",
            Call::GetBoolean => "fmi3GetBoolean",
            Call::GetString => "fmi3GetString",
            Call::GetBinary => "fmi3GetBinary",
            Call::GetClock => "fmi3GetClock",
            Call::SetFloat32 => "fmi3SetFloat32",
            Call::SetFloat64 => "fmi3SetFloat64",
            Call::SetInt8 => "fmi3SetInt8",
            Call::SetUInt8 => "fmi3SetUInt8",
            Call::SetInt16 => "fmi3SetInt16",
            Call::SetUInt16 => "fmi3SetUInt16",
            Call::SetInt32 => "fmi3SetInt32",
            Call::SetUInt32 => "fmi3SetUInt32",
            Call::SetInt64 => "fmi3SetInt64",
            Call::SetUInt64 => "fmi3SetUInt64",
            Call::SetBoolean => "fmi3SetBoolean",
            Call::SetString => "fmi3SetString",
            Call::SetBinary => "fmi3SetBinary",
            Call::SetClock => "fmi3SetClock",
            Call::GetNumberOfVariableDependencies => "fmi3GetNumberOfVariableDependencies",
            Call::GetVariableDependencies => "fmi3GetVariableDependencies",
            Call::GetFMUState => "fmi3GetFMUState",
            Call::SetFMUState => "fmi3SetFMUState",
            Call::FreeFMUState => "fmi3FreeFMUState",
            Call::SerializedFMUStateSize => "fmi3SerializedFMUStateSize",
            Call::SerializeFMUState => "fmi3SerializeFMUState",
            Call::DeserializeFMUState => "fmi3DeserializeFMUState",
            Call::GetDirectionalDerivative => "fmi3GetDirectionalDerivative",
            Call::GetAdjointDerivative => "fmi3GetAdjointDerivative",
            Call::EnterConfigurationMode => "fmi3EnterConfigurationMode",
            Call::ExitConfigurationMode => "fmi3ExitConfigurationMode",
            Call::GetIntervalDecimal => "fmi3GetIntervalDecimal",
            Call::GetIntervalFraction => "fmi3GetIntervalFraction",
            Call::GetShiftDecimal => "fmi3GetShiftDecimal",
            Call::GetShiftFraction => "fmi3GetShiftFraction",
            Call::SetIntervalDecimal => "fmi3SetIntervalDecimal",
            Call::SetIntervalFraction => "fmi3SetIntervalFraction",
            Call::SetShiftDecimal => "fmi3SetShiftDecimal",
            Call::SetShiftFraction => "fmi3SetShiftFraction",
            Call::EvaluateDiscreteStates => "fmi3EvaluateDiscreteStates",
            Call::UpdateDiscreteStates => "fmi3UpdateDiscreteStates",
            Call::EnterContinuousTimeMode => "fmi3EnterContinuousTimeMode",
            Call::CompletedIntegratorStep => "fmi3CompletedIntegratorStep",
            Call::SetTime => "fmi3SetTime",
            Call::SetContinuousStates => "fmi3SetContinuousStates",
            Call::GetContinuousStateDerivatives => "fmi3GetContinuousStateDerivatives",
            Call::GetEventIndicators => "fmi3GetEventIndicators",
            Call::GetContinuousStates => "fmi3GetContinuousStates",
            Call::GetNominalsOfContinuousStates => "fmi3GetNominalsOfContinuousStates",
            Call::GetNumberOfEventIndicators => "fmi3GetNumberOfEventIndicators",
            Call::GetNumberOfContinuousStates => "fmi3GetNumberOfContinuousStates",
            Call::EnterStepMode => "fmi3EnterStepMode",
            Call::GetOutputDerivatives => "fmi3GetOutputDerivatives",
            Call::DoStep => "fmi3DoStep",
            Call::ActivateModelPartition => "fmi3ActivateModelPartition",
        }
    }

    /// Functions of another interface type or of a capability this FMU declares absent
    /// (clocks, discrete-state updates of event mode, Model Exchange, Scheduled Execution):
    /// refused in every state, with the reason instead of "illegal call sequence".
    pub(crate) fn foreign(self) -> Option<&'static str> {
        match self {
            Call::EnterContinuousTimeMode
            | Call::CompletedIntegratorStep
            | Call::SetTime
            | Call::SetContinuousStates
            | Call::GetContinuousStateDerivatives
            | Call::GetEventIndicators
            | Call::GetContinuousStates
            | Call::GetNominalsOfContinuousStates
            | Call::GetNumberOfEventIndicators
            | Call::GetNumberOfContinuousStates => Some(
                "not supported: a Model Exchange function, and this FMU implements \
                 Co-Simulation only (no <ModelExchange> element)",
            ),
            Call::ActivateModelPartition => Some(
                "not supported: a Scheduled Execution function, and this FMU implements \
                 Co-Simulation only (no <ScheduledExecution> element)",
            ),
            Call::EvaluateDiscreteStates | Call::UpdateDiscreteStates => Some(
                "not supported: this FMU has no event mode (hasEventMode = false) and no \
                 clocks, so there are no discrete states to update",
            ),
            Call::GetIntervalDecimal
            | Call::GetIntervalFraction
            | Call::GetShiftDecimal
            | Call::GetShiftFraction
            | Call::SetIntervalDecimal
            | Call::SetIntervalFraction
            | Call::SetShiftDecimal
            | Call::SetShiftFraction => Some("not supported: this FMU has no clocks"),
            _ => None,
        }
    }

    fn mask(self) -> u16 {
        match self {
            Call::SetDebugLogging => INST | CONF | INIT | STEP | TERM | ERROR,
            Call::FreeInstance => INST | CONF | INIT | STEP | TERM | ERROR | FATAL,
            Call::EnterInitializationMode => INST,
            Call::ExitInitializationMode => INIT,
            Call::EnterEventMode => STEP,
            Call::Terminate => STEP,
            Call::Reset => INST | CONF | INIT | STEP | TERM | ERROR,
            Call::GetFloat32 => INIT | STEP | TERM | ERROR,
            Call::GetFloat64 => INIT | STEP | TERM | ERROR,
            Call::GetInt8 => INIT | STEP | TERM | ERROR,
            Call::GetUInt8 => INIT | STEP | TERM | ERROR,
            Call::GetInt16 => INIT | STEP | TERM | ERROR,
            Call::GetUInt16 => INIT | STEP | TERM | ERROR,
            Call::GetInt32 => INIT | STEP | TERM | ERROR,
            Call::GetUInt32 => INIT | STEP | TERM | ERROR,
            Call::GetInt64 => INIT | STEP | TERM | ERROR,
            Call::GetUInt64 => INIT | STEP | TERM | ERROR,
            Call::GetBoolean => INIT | STEP | TERM | ERROR,
            Call::GetString => INIT | STEP | TERM | ERROR,
            Call::GetBinary => INIT | STEP | TERM | ERROR,
            Call::GetClock => INIT | STEP | TERM | ERROR,
            Call::SetFloat32 => INST | CONF | INIT | STEP,
            Call::SetFloat64 => INST | CONF | INIT | STEP,
            Call::SetInt8 => INST | CONF | INIT | STEP,
            Call::SetUInt8 => INST | CONF | INIT | STEP,
            Call::SetInt16 => INST | CONF | INIT | STEP,
            Call::SetUInt16 => INST | CONF | INIT | STEP,
            Call::SetInt32 => INST | CONF | INIT | STEP,
            Call::SetUInt32 => INST | CONF | INIT | STEP,
            Call::SetInt64 => INST | CONF | INIT | STEP,
            Call::SetUInt64 => INST | CONF | INIT | STEP,
            Call::SetBoolean => INST | CONF | INIT | STEP,
            Call::SetString => INST | CONF | INIT | STEP,
            Call::SetBinary => INST | CONF | INIT | STEP,
            Call::SetClock => INST | CONF | INIT | STEP,
            Call::GetNumberOfVariableDependencies => INST | INIT | STEP | TERM | ERROR,
            Call::GetVariableDependencies => INST | INIT | STEP | TERM | ERROR,
            Call::GetFMUState => INST | INIT | STEP | TERM,
            Call::SetFMUState => INST | INIT | STEP | TERM | ERROR,
            Call::FreeFMUState => INST | INIT | STEP | TERM | ERROR,
            Call::SerializedFMUStateSize => INST | INIT | STEP | TERM | ERROR,
            Call::SerializeFMUState => INST | INIT | STEP | TERM | ERROR,
            Call::DeserializeFMUState => INST | INIT | STEP | TERM | ERROR,
            Call::GetDirectionalDerivative => INIT | STEP | TERM | ERROR,
            Call::GetAdjointDerivative => INIT | STEP | TERM | ERROR,
            Call::EnterConfigurationMode => INST,
            Call::ExitConfigurationMode => CONF,
            Call::EnterStepMode => 0,
            Call::GetOutputDerivatives => STEP | TERM | ERROR,
            Call::DoStep => STEP,
            Call::GetIntervalDecimal
            | Call::GetIntervalFraction
            | Call::GetShiftDecimal
            | Call::GetShiftFraction
            | Call::SetIntervalDecimal
            | Call::SetIntervalFraction
            | Call::SetShiftDecimal
            | Call::SetShiftFraction
            | Call::EvaluateDiscreteStates
            | Call::UpdateDiscreteStates
            | Call::EnterContinuousTimeMode
            | Call::CompletedIntegratorStep
            | Call::SetTime
            | Call::SetContinuousStates
            | Call::GetContinuousStateDerivatives
            | Call::GetEventIndicators
            | Call::GetContinuousStates
            | Call::GetNominalsOfContinuousStates
            | Call::GetNumberOfEventIndicators
            | Call::GetNumberOfContinuousStates
            | Call::ActivateModelPartition => 0,
        }
    }

    #[inline]
    pub(crate) fn allowed_in(self, state: State) -> bool {
        self.mask() & state.bit() != 0
    }
}
