//! The FMI 3.0 face's state machine: its calling-sequence matrix over the core's states
//! (`../machine.rs`) and what the core needs of it (`Machine`); FMU states are
//! `../fmu_state_api.rs` and `../fmu_state_bytes.rs`.
//!
//! The FMI 3.0 Co-Simulation calling-sequence matrix this layer implements (the standard's
//! state machine of §4.3, restricted to what a Co-Simulation FMU without event mode, clocks
//! or intermediate updates can reach); `docs/fmi3-cs-states.md` shows it as a table. FMI
//! 2.0's StepInProgress, StepFailed and StepCanceled are not FMI 3.0's, and no call leads
//! there.
//!
//! As in the FMI 2.0 layer, two states are ours: `Error`, entered by every call answered
//! fmi3Error (the getters, fmi3SetFMUState and the FMU-state bookkeeping, fmi3Reset and
//! fmi3FreeInstance stay allowed), and `Fatal`, entered on a panic (only fmi3FreeInstance).
//! Functions of Model Exchange, Scheduled Execution, clocks and event mode are refused in
//! every state with the reason, and the XML declares the capabilities they need absent.

use crate::assign::CBoolean;
use crate::fmu_state_bytes::{self, LayerState};
use crate::guid::guid;
use crate::machine::{state_machine, Calls, Machine, State};
use crate::machine::{CONF, ERROR, FATAL, INIT, INST, STEP, TERM};
use crate::model::FmuModel;
use crate::variables::VarType;
use std::borrow::Cow;

state_machine! {
    /// The FMI 3.0 face's state machine.
    face Fmi3;
    states {
        Instantiated,
        ConfigurationMode,
        InitializationMode,
        StepMode,
        Terminated,
        Error,
        Fatal,
    }

    /// Every FMI 3.0 function that acts on an instance, with the states it is allowed in
    /// (none: refused in every state, with the reason in brackets where it has one).
    calls Call("fmi3") {
        SetDebugLogging => INST | CONF | INIT | STEP | TERM | ERROR,
        FreeInstance => INST | CONF | INIT | STEP | TERM | ERROR | FATAL,
        EnterInitializationMode => INST,
        ExitInitializationMode => INIT,
        EnterEventMode [NO_EVENT_MODE] => STEP,
        Terminate => STEP,
        Reset => INST | CONF | INIT | STEP | TERM | ERROR,
        GetFloat32 => GETTABLE,
        GetFloat64 => GETTABLE,
        GetInt8 => GETTABLE,
        GetUInt8 => GETTABLE,
        GetInt16 => GETTABLE,
        GetUInt16 => GETTABLE,
        GetInt32 => GETTABLE,
        GetUInt32 => GETTABLE,
        GetInt64 => GETTABLE,
        GetUInt64 => GETTABLE,
        GetBoolean => GETTABLE,
        GetString => GETTABLE,
        GetBinary => GETTABLE,
        GetClock => GETTABLE,
        SetFloat32 => SETTABLE,
        SetFloat64 => SETTABLE,
        SetInt8 => SETTABLE,
        SetUInt8 => SETTABLE,
        SetInt16 => SETTABLE,
        SetUInt16 => SETTABLE,
        SetInt32 => SETTABLE,
        SetUInt32 => SETTABLE,
        SetInt64 => SETTABLE,
        SetUInt64 => SETTABLE,
        SetBoolean => SETTABLE,
        SetString => SETTABLE,
        SetBinary => SETTABLE,
        SetClock => SETTABLE,
        GetNumberOfVariableDependencies => INST | INIT | STEP | TERM | ERROR,
        GetVariableDependencies => INST | INIT | STEP | TERM | ERROR,
        GetFMUState => INST | INIT | STEP | TERM,
        SetFMUState => INST | INIT | STEP | TERM | ERROR,
        FreeFMUState => INST | INIT | STEP | TERM | ERROR,
        SerializedFMUStateSize => INST | INIT | STEP | TERM | ERROR,
        SerializeFMUState => INST | INIT | STEP | TERM | ERROR,
        DeserializeFMUState => INST | INIT | STEP | TERM | ERROR,
        GetDirectionalDerivative [NO_DIRECTIONAL_DERIVATIVES] => GETTABLE,
        GetAdjointDerivative [NO_ADJOINT_DERIVATIVES] => GETTABLE,
        EnterConfigurationMode => INST,
        ExitConfigurationMode => CONF,
        GetIntervalDecimal [NO_CLOCKS] => 0,
        GetIntervalFraction [NO_CLOCKS] => 0,
        GetShiftDecimal [NO_CLOCKS] => 0,
        GetShiftFraction [NO_CLOCKS] => 0,
        SetIntervalDecimal [NO_CLOCKS] => 0,
        SetIntervalFraction [NO_CLOCKS] => 0,
        SetShiftDecimal [NO_CLOCKS] => 0,
        SetShiftFraction [NO_CLOCKS] => 0,
        EvaluateDiscreteStates [NO_DISCRETE_STATES] => 0,
        UpdateDiscreteStates [NO_DISCRETE_STATES] => 0,
        EnterContinuousTimeMode [MODEL_EXCHANGE] => 0,
        CompletedIntegratorStep [MODEL_EXCHANGE] => 0,
        SetTime [MODEL_EXCHANGE] => 0,
        SetContinuousStates [MODEL_EXCHANGE] => 0,
        GetContinuousStateDerivatives [MODEL_EXCHANGE] => 0,
        GetEventIndicators [MODEL_EXCHANGE] => 0,
        GetContinuousStates [MODEL_EXCHANGE] => 0,
        GetNominalsOfContinuousStates [MODEL_EXCHANGE] => 0,
        GetNumberOfEventIndicators [MODEL_EXCHANGE] => 0,
        GetNumberOfContinuousStates [MODEL_EXCHANGE] => 0,
        EnterStepMode => 0,
        GetOutputDerivatives [NO_OUTPUT_DERIVATIVES] => STEP | TERM | ERROR,
        DoStep => STEP,
        ActivateModelPartition [SCHEDULED_EXECUTION] => 0,
    }
}

/// Where values (and derivatives) can be read.
const GETTABLE: u16 = INIT | STEP | TERM | ERROR;
/// Where values can be set.
const SETTABLE: u16 = INST | CONF | INIT | STEP;

// Why the functions of the capabilities and interface types this FMU declares absent are not
// supported; those no state allows are refused with it in every state.
const MODEL_EXCHANGE: &str = "not supported: a Model Exchange function, and this FMU implements \
     Co-Simulation only (no <ModelExchange> element)";
const SCHEDULED_EXECUTION: &str = "not supported: a Scheduled Execution function, and this FMU \
     implements Co-Simulation only (no <ScheduledExecution> element)";
const NO_DISCRETE_STATES: &str = "not supported: this FMU has no event mode (hasEventMode = \
     false) and no clocks, so there are no discrete states to update";
const NO_CLOCKS: &str = "not supported: this FMU has no clocks";
const NO_EVENT_MODE: &str = "not supported: this FMU has no event mode (hasEventMode = false)";
const NO_DIRECTIONAL_DERIVATIVES: &str = "not supported: this FMU provides no directional \
     derivatives (providesDirectionalDerivatives = false)";
const NO_ADJOINT_DERIVATIVES: &str = "not supported: this FMU provides no adjoint derivatives \
     (providesAdjointDerivatives = false)";
const NO_OUTPUT_DERIVATIVES: &str = "not supported: this FMU provides no output derivatives \
     (maxOutputDerivativeOrder = 0)";

impl Machine for Fmi3 {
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
    const STOP_TIME_FROM: &'static str = "fmi3EnterInitializationMode";

    type GetBoolean = bool;
    /// Booleans arrive as the bytes of C `bool`s, read as `u8` so that a byte other than 0
    /// or 1 is a value, not undefined behaviour.
    type SetBoolean = u8;
    const ONE_COUNT: bool = false;
    const TIME: bool = true;
    const NULL_VALUE_REFERENCES: &'static str =
        "valueReferences[] is NULL but nValueReferences > 0";
    const NULL_VALUES: &'static str = "values[] is NULL but nValues > 0";

    /// FMI 3.0 names the types differently (Real → Float64, Integer → Int32).
    fn type_name(t: VarType) -> &'static str {
        match t {
            VarType::Real => "Float64",
            VarType::Integer => "Int32",
            VarType::Boolean => "Boolean",
            VarType::String => "String",
            // No table row has this type (`Access` has no such variant).
            VarType::Enumeration => "Enumeration",
        }
    }

    /// The FMI version is part of the identity the bytes store in place of the GUID, so an
    /// FMI 2.0 state is refused here by name, and an FMI 3.0 state by an FMI 2.0 instance as
    /// a state of another model.
    fn identity<M: FmuModel>() -> Cow<'static, str> {
        Cow::Owned(format!("FMI 3.0 {}", guid::<M>()))
    }

    /// An FMI 2.0 state of the same model is named as such.
    fn decode<M: FmuModel>(bytes: &[u8]) -> Result<(LayerState, &[u8]), String> {
        fmu_state_bytes::decode(&Self::identity::<M>(), bytes, Self::savable).map_err(|e| {
            match fmu_state_bytes::decode(guid::<M>(), bytes, |_| true) {
                Ok(_) => "this is an FMI 2.0 FMU state of this model; an FMI 3.0 instance \
                          restores FMI 3.0 states only"
                    .to_string(),
                Err(_) => e,
            }
        })
    }
}

/// FMI 3.0's `bool`, read as its byte: any byte but 0 is true, as C reads it.
impl CBoolean for u8 {
    fn truth(self) -> Option<bool> {
        Some(self != 0)
    }

    fn refusal(self) -> String {
        format!("{self} is not a Boolean")
    }
}
