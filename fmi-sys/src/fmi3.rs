//! The FMI 3.0 C types and function signatures, as `fmi3PlatformTypes.h` and
//! `fmi3FunctionTypes.h` of the standard declare them: every function of the API, Model
//! Exchange, Co-Simulation and Scheduled Execution alike, so that an exporter can be checked
//! against all of them and an importer can tell which ones a binary provides.
//!
//! As in [`fmi2`](crate::fmi2), C enums (`fmi3Status`, `fmi3DependencyKind`,
//! `fmi3IntervalQualifier`) are [`c_int`]: an out-of-range value from the other side stays a
//! number instead of becoming undefined behaviour. `fmi3Boolean` and `fmi3Clock` are C's
//! `bool`, one byte, which is Rust's [`bool`]; a foreign side must pass 0 or 1 only.

#![allow(non_camel_case_types, non_upper_case_globals)]

use std::ffi::{c_char, c_int, c_void};

/// `fmi3Instance`: the FMU's opaque instance pointer.
pub type fmi3Instance = *mut c_void;
/// `fmi3InstanceEnvironment`: the importer's opaque pointer handed back to callbacks.
pub type fmi3InstanceEnvironment = *mut c_void;
/// `fmi3FMUState`: an opaque saved state owned by the FMU.
pub type fmi3FMUState = *mut c_void;
/// `fmi3ValueReference`.
pub type fmi3ValueReference = u32;
/// `fmi3Float32`.
pub type fmi3Float32 = f32;
/// `fmi3Float64`.
pub type fmi3Float64 = f64;
/// `fmi3Int8`.
pub type fmi3Int8 = i8;
/// `fmi3UInt8`.
pub type fmi3UInt8 = u8;
/// `fmi3Int16`.
pub type fmi3Int16 = i16;
/// `fmi3UInt16`.
pub type fmi3UInt16 = u16;
/// `fmi3Int32`.
pub type fmi3Int32 = i32;
/// `fmi3UInt32`.
pub type fmi3UInt32 = u32;
/// `fmi3Int64`.
pub type fmi3Int64 = i64;
/// `fmi3UInt64`.
pub type fmi3UInt64 = u64;
/// `fmi3Boolean`: C `bool`.
pub type fmi3Boolean = bool;
/// `fmi3Char`.
pub type fmi3Char = c_char;
/// `fmi3String`: a NUL-terminated string owned by whoever passed it.
pub type fmi3String = *const fmi3Char;
/// `fmi3Byte`.
pub type fmi3Byte = u8;
/// `fmi3Binary`: a pointer to bytes whose length travels separately.
pub type fmi3Binary = *const fmi3Byte;
/// `fmi3Clock`: C `bool`, ticking or not.
pub type fmi3Clock = bool;

/// `fmi3True`.
pub const fmi3True: fmi3Boolean = true;
/// `fmi3False`.
pub const fmi3False: fmi3Boolean = false;
/// `fmi3ClockActive`.
pub const fmi3ClockActive: fmi3Clock = true;
/// `fmi3ClockInactive`.
pub const fmi3ClockInactive: fmi3Clock = false;

/// `fmi3Status` (`fmi3OK` = 0 … `fmi3Fatal` = 4).
pub type fmi3Status = c_int;
/// `fmi3OK`.
pub const fmi3OK: fmi3Status = 0;
/// `fmi3Warning`.
pub const fmi3Warning: fmi3Status = 1;
/// `fmi3Discard`.
pub const fmi3Discard: fmi3Status = 2;
/// `fmi3Error`.
pub const fmi3Error: fmi3Status = 3;
/// `fmi3Fatal`.
pub const fmi3Fatal: fmi3Status = 4;

/// `fmi3DependencyKind` (`fmi3Independent` = 0 … `fmi3Dependent` = 5).
pub type fmi3DependencyKind = c_int;
/// `fmi3Independent`.
pub const fmi3Independent: fmi3DependencyKind = 0;
/// `fmi3Constant`.
pub const fmi3Constant: fmi3DependencyKind = 1;
/// `fmi3Fixed`.
pub const fmi3Fixed: fmi3DependencyKind = 2;
/// `fmi3Tunable`.
pub const fmi3Tunable: fmi3DependencyKind = 3;
/// `fmi3Discrete`.
pub const fmi3Discrete: fmi3DependencyKind = 4;
/// `fmi3Dependent`.
pub const fmi3Dependent: fmi3DependencyKind = 5;

/// `fmi3IntervalQualifier`.
pub type fmi3IntervalQualifier = c_int;
/// `fmi3IntervalNotYetKnown`.
pub const fmi3IntervalNotYetKnown: fmi3IntervalQualifier = 0;
/// `fmi3IntervalUnchanged`.
pub const fmi3IntervalUnchanged: fmi3IntervalQualifier = 1;
/// `fmi3IntervalChanged`.
pub const fmi3IntervalChanged: fmi3IntervalQualifier = 2;

/// `fmi3LogMessageCallback`: unlike FMI 2.0's logger, not variadic and without the instance
/// name; the message is plain text.
pub type fmi3LogMessageCallback = unsafe extern "C" fn(
    instance_environment: fmi3InstanceEnvironment,
    status: fmi3Status,
    category: fmi3String,
    message: fmi3String,
);
/// `fmi3IntermediateUpdateCallback`: only for FMUs that provide intermediate updates.
pub type fmi3IntermediateUpdateCallback = unsafe extern "C" fn(
    instance_environment: fmi3InstanceEnvironment,
    intermediate_update_time: fmi3Float64,
    intermediate_variable_set_requested: fmi3Boolean,
    intermediate_variable_get_allowed: fmi3Boolean,
    intermediate_step_finished: fmi3Boolean,
    can_return_early: fmi3Boolean,
    early_return_requested: *mut fmi3Boolean,
    early_return_time: *mut fmi3Float64,
);
/// `fmi3ClockUpdateCallback` (Scheduled Execution).
pub type fmi3ClockUpdateCallback =
    unsafe extern "C" fn(instance_environment: fmi3InstanceEnvironment);
/// `fmi3LockPreemptionCallback` (Scheduled Execution).
pub type fmi3LockPreemptionCallback = unsafe extern "C" fn();
/// `fmi3UnlockPreemptionCallback` (Scheduled Execution).
pub type fmi3UnlockPreemptionCallback = unsafe extern "C" fn();

/// Every function of the FMI 3.0 API (common, Model Exchange, Co-Simulation and Scheduled
/// Execution), one row per function of the header, in its order.
///
/// `fmi3_api!(m)` expands to `m! { ; rows }` and `fmi3_api!(m, tokens…)` to
/// `m! { tokens… ; rows }`, each row `field: nameTYPE = name(arguments) [-> result];`: the
/// importer's field, the header's type name, the C name and its signature. This crate declares
/// its `…TYPE` aliases and [`Functions`] from it; an exporter generates its functions from it.
#[macro_export]
macro_rules! fmi3_api {
    ($m:path $(, $($pass:tt)*)?) => { $m! { $($($pass)*)?;
        get_version: fmi3GetVersionTYPE = fmi3GetVersion() -> *const c_char;
        set_debug_logging: fmi3SetDebugLoggingTYPE = fmi3SetDebugLogging(instance: fmi3Instance,
            logging_on: fmi3Boolean, n_categories: usize,
            categories: *const fmi3String) -> fmi3Status;
        instantiate_model_exchange: fmi3InstantiateModelExchangeTYPE = fmi3InstantiateModelExchange(
            instance_name: fmi3String, instantiation_token: fmi3String, resource_path: fmi3String,
            visible: fmi3Boolean, logging_on: fmi3Boolean,
            instance_environment: fmi3InstanceEnvironment,
            log_message: Option<fmi3LogMessageCallback>) -> fmi3Instance;
        instantiate_co_simulation: fmi3InstantiateCoSimulationTYPE = fmi3InstantiateCoSimulation(
            instance_name: fmi3String, instantiation_token: fmi3String, resource_path: fmi3String,
            visible: fmi3Boolean, logging_on: fmi3Boolean, event_mode_used: fmi3Boolean,
            early_return_allowed: fmi3Boolean,
            required_intermediate_variables: *const fmi3ValueReference,
            n_required_intermediate_variables: usize, instance_environment: fmi3InstanceEnvironment,
            log_message: Option<fmi3LogMessageCallback>,
            intermediate_update: Option<fmi3IntermediateUpdateCallback>) -> fmi3Instance;
        instantiate_scheduled_execution: fmi3InstantiateScheduledExecutionTYPE
            = fmi3InstantiateScheduledExecution(
            instance_name: fmi3String, instantiation_token: fmi3String, resource_path: fmi3String,
            visible: fmi3Boolean, logging_on: fmi3Boolean,
            instance_environment: fmi3InstanceEnvironment,
            log_message: Option<fmi3LogMessageCallback>,
            clock_update: Option<fmi3ClockUpdateCallback>,
            lock_preemption: Option<fmi3LockPreemptionCallback>,
            unlock_preemption: Option<fmi3UnlockPreemptionCallback>) -> fmi3Instance;
        free_instance: fmi3FreeInstanceTYPE = fmi3FreeInstance(instance: fmi3Instance);
        enter_initialization_mode: fmi3EnterInitializationModeTYPE = fmi3EnterInitializationMode(
            instance: fmi3Instance, tolerance_defined: fmi3Boolean, tolerance: fmi3Float64,
            start_time: fmi3Float64, stop_time_defined: fmi3Boolean,
            stop_time: fmi3Float64) -> fmi3Status;
        exit_initialization_mode: fmi3ExitInitializationModeTYPE = fmi3ExitInitializationMode(
            instance: fmi3Instance) -> fmi3Status;
        enter_event_mode: fmi3EnterEventModeTYPE = fmi3EnterEventMode(
            instance: fmi3Instance) -> fmi3Status;
        terminate: fmi3TerminateTYPE = fmi3Terminate(instance: fmi3Instance) -> fmi3Status;
        reset: fmi3ResetTYPE = fmi3Reset(instance: fmi3Instance) -> fmi3Status;
        get_float32: fmi3GetFloat32TYPE = fmi3GetFloat32(instance: fmi3Instance,
            value_references: *const fmi3ValueReference, n_value_references: usize,
            values: *mut fmi3Float32, n_values: usize) -> fmi3Status;
        get_float64: fmi3GetFloat64TYPE = fmi3GetFloat64(instance: fmi3Instance,
            value_references: *const fmi3ValueReference, n_value_references: usize,
            values: *mut fmi3Float64, n_values: usize) -> fmi3Status;
        get_int8: fmi3GetInt8TYPE = fmi3GetInt8(instance: fmi3Instance,
            value_references: *const fmi3ValueReference, n_value_references: usize,
            values: *mut fmi3Int8, n_values: usize) -> fmi3Status;
        get_uint8: fmi3GetUInt8TYPE = fmi3GetUInt8(instance: fmi3Instance,
            value_references: *const fmi3ValueReference, n_value_references: usize,
            values: *mut fmi3UInt8, n_values: usize) -> fmi3Status;
        get_int16: fmi3GetInt16TYPE = fmi3GetInt16(instance: fmi3Instance,
            value_references: *const fmi3ValueReference, n_value_references: usize,
            values: *mut fmi3Int16, n_values: usize) -> fmi3Status;
        get_uint16: fmi3GetUInt16TYPE = fmi3GetUInt16(instance: fmi3Instance,
            value_references: *const fmi3ValueReference, n_value_references: usize,
            values: *mut fmi3UInt16, n_values: usize) -> fmi3Status;
        get_int32: fmi3GetInt32TYPE = fmi3GetInt32(instance: fmi3Instance,
            value_references: *const fmi3ValueReference, n_value_references: usize,
            values: *mut fmi3Int32, n_values: usize) -> fmi3Status;
        get_uint32: fmi3GetUInt32TYPE = fmi3GetUInt32(instance: fmi3Instance,
            value_references: *const fmi3ValueReference, n_value_references: usize,
            values: *mut fmi3UInt32, n_values: usize) -> fmi3Status;
        get_int64: fmi3GetInt64TYPE = fmi3GetInt64(instance: fmi3Instance,
            value_references: *const fmi3ValueReference, n_value_references: usize,
            values: *mut fmi3Int64, n_values: usize) -> fmi3Status;
        get_uint64: fmi3GetUInt64TYPE = fmi3GetUInt64(instance: fmi3Instance,
            value_references: *const fmi3ValueReference, n_value_references: usize,
            values: *mut fmi3UInt64, n_values: usize) -> fmi3Status;
        get_boolean: fmi3GetBooleanTYPE = fmi3GetBoolean(instance: fmi3Instance,
            value_references: *const fmi3ValueReference, n_value_references: usize,
            values: *mut fmi3Boolean, n_values: usize) -> fmi3Status;
        get_string: fmi3GetStringTYPE = fmi3GetString(instance: fmi3Instance,
            value_references: *const fmi3ValueReference, n_value_references: usize,
            values: *mut fmi3String, n_values: usize) -> fmi3Status;
        get_binary: fmi3GetBinaryTYPE = fmi3GetBinary(instance: fmi3Instance,
            value_references: *const fmi3ValueReference, n_value_references: usize,
            value_sizes: *mut usize, values: *mut fmi3Binary, n_values: usize) -> fmi3Status;
        get_clock: fmi3GetClockTYPE = fmi3GetClock(instance: fmi3Instance,
            value_references: *const fmi3ValueReference, n_value_references: usize,
            values: *mut fmi3Clock) -> fmi3Status;
        set_float32: fmi3SetFloat32TYPE = fmi3SetFloat32(instance: fmi3Instance,
            value_references: *const fmi3ValueReference, n_value_references: usize,
            values: *const fmi3Float32, n_values: usize) -> fmi3Status;
        set_float64: fmi3SetFloat64TYPE = fmi3SetFloat64(instance: fmi3Instance,
            value_references: *const fmi3ValueReference, n_value_references: usize,
            values: *const fmi3Float64, n_values: usize) -> fmi3Status;
        set_int8: fmi3SetInt8TYPE = fmi3SetInt8(instance: fmi3Instance,
            value_references: *const fmi3ValueReference, n_value_references: usize,
            values: *const fmi3Int8, n_values: usize) -> fmi3Status;
        set_uint8: fmi3SetUInt8TYPE = fmi3SetUInt8(instance: fmi3Instance,
            value_references: *const fmi3ValueReference, n_value_references: usize,
            values: *const fmi3UInt8, n_values: usize) -> fmi3Status;
        set_int16: fmi3SetInt16TYPE = fmi3SetInt16(instance: fmi3Instance,
            value_references: *const fmi3ValueReference, n_value_references: usize,
            values: *const fmi3Int16, n_values: usize) -> fmi3Status;
        set_uint16: fmi3SetUInt16TYPE = fmi3SetUInt16(instance: fmi3Instance,
            value_references: *const fmi3ValueReference, n_value_references: usize,
            values: *const fmi3UInt16, n_values: usize) -> fmi3Status;
        set_int32: fmi3SetInt32TYPE = fmi3SetInt32(instance: fmi3Instance,
            value_references: *const fmi3ValueReference, n_value_references: usize,
            values: *const fmi3Int32, n_values: usize) -> fmi3Status;
        set_uint32: fmi3SetUInt32TYPE = fmi3SetUInt32(instance: fmi3Instance,
            value_references: *const fmi3ValueReference, n_value_references: usize,
            values: *const fmi3UInt32, n_values: usize) -> fmi3Status;
        set_int64: fmi3SetInt64TYPE = fmi3SetInt64(instance: fmi3Instance,
            value_references: *const fmi3ValueReference, n_value_references: usize,
            values: *const fmi3Int64, n_values: usize) -> fmi3Status;
        set_uint64: fmi3SetUInt64TYPE = fmi3SetUInt64(instance: fmi3Instance,
            value_references: *const fmi3ValueReference, n_value_references: usize,
            values: *const fmi3UInt64, n_values: usize) -> fmi3Status;
        set_boolean: fmi3SetBooleanTYPE = fmi3SetBoolean(instance: fmi3Instance,
            value_references: *const fmi3ValueReference, n_value_references: usize,
            values: *const fmi3Boolean, n_values: usize) -> fmi3Status;
        set_string: fmi3SetStringTYPE = fmi3SetString(instance: fmi3Instance,
            value_references: *const fmi3ValueReference, n_value_references: usize,
            values: *const fmi3String, n_values: usize) -> fmi3Status;
        set_binary: fmi3SetBinaryTYPE = fmi3SetBinary(instance: fmi3Instance,
            value_references: *const fmi3ValueReference, n_value_references: usize,
            value_sizes: *const usize, values: *const fmi3Binary, n_values: usize) -> fmi3Status;
        set_clock: fmi3SetClockTYPE = fmi3SetClock(instance: fmi3Instance,
            value_references: *const fmi3ValueReference, n_value_references: usize,
            values: *const fmi3Clock) -> fmi3Status;
        get_number_of_variable_dependencies: fmi3GetNumberOfVariableDependenciesTYPE
            = fmi3GetNumberOfVariableDependencies(
            instance: fmi3Instance, value_reference: fmi3ValueReference,
            n_dependencies: *mut usize) -> fmi3Status;
        get_variable_dependencies: fmi3GetVariableDependenciesTYPE = fmi3GetVariableDependencies(
            instance: fmi3Instance, dependent: fmi3ValueReference,
            element_indices_of_dependent: *mut usize, independents: *mut fmi3ValueReference,
            element_indices_of_independents: *mut usize, dependency_kinds: *mut fmi3DependencyKind,
            n_dependencies: usize) -> fmi3Status;
        get_fmu_state: fmi3GetFMUStateTYPE = fmi3GetFMUState(instance: fmi3Instance,
            fmu_state: *mut fmi3FMUState) -> fmi3Status;
        set_fmu_state: fmi3SetFMUStateTYPE = fmi3SetFMUState(instance: fmi3Instance,
            fmu_state: fmi3FMUState) -> fmi3Status;
        free_fmu_state: fmi3FreeFMUStateTYPE = fmi3FreeFMUState(instance: fmi3Instance,
            fmu_state: *mut fmi3FMUState) -> fmi3Status;
        serialized_fmu_state_size: fmi3SerializedFMUStateSizeTYPE = fmi3SerializedFMUStateSize(
            instance: fmi3Instance, fmu_state: fmi3FMUState, size: *mut usize) -> fmi3Status;
        serialize_fmu_state: fmi3SerializeFMUStateTYPE = fmi3SerializeFMUState(
            instance: fmi3Instance, fmu_state: fmi3FMUState, serialized_state: *mut fmi3Byte,
            size: usize) -> fmi3Status;
        deserialize_fmu_state: fmi3DeserializeFMUStateTYPE = fmi3DeserializeFMUState(
            instance: fmi3Instance, serialized_state: *const fmi3Byte, size: usize,
            fmu_state: *mut fmi3FMUState) -> fmi3Status;
        get_directional_derivative: fmi3GetDirectionalDerivativeTYPE = fmi3GetDirectionalDerivative(
            instance: fmi3Instance, unknowns: *const fmi3ValueReference, n_unknowns: usize,
            knowns: *const fmi3ValueReference, n_knowns: usize, seed: *const fmi3Float64,
            n_seed: usize, sensitivity: *mut fmi3Float64, n_sensitivity: usize) -> fmi3Status;
        get_adjoint_derivative: fmi3GetAdjointDerivativeTYPE = fmi3GetAdjointDerivative(
            instance: fmi3Instance, unknowns: *const fmi3ValueReference, n_unknowns: usize,
            knowns: *const fmi3ValueReference, n_knowns: usize, seed: *const fmi3Float64,
            n_seed: usize, sensitivity: *mut fmi3Float64, n_sensitivity: usize) -> fmi3Status;
        enter_configuration_mode: fmi3EnterConfigurationModeTYPE = fmi3EnterConfigurationMode(
            instance: fmi3Instance) -> fmi3Status;
        exit_configuration_mode: fmi3ExitConfigurationModeTYPE = fmi3ExitConfigurationMode(
            instance: fmi3Instance) -> fmi3Status;
        get_interval_decimal: fmi3GetIntervalDecimalTYPE = fmi3GetIntervalDecimal(
            instance: fmi3Instance, value_references: *const fmi3ValueReference,
            n_value_references: usize, intervals: *mut fmi3Float64,
            qualifiers: *mut fmi3IntervalQualifier) -> fmi3Status;
        get_interval_fraction: fmi3GetIntervalFractionTYPE = fmi3GetIntervalFraction(
            instance: fmi3Instance, value_references: *const fmi3ValueReference,
            n_value_references: usize, counters: *mut fmi3UInt64, resolutions: *mut fmi3UInt64,
            qualifiers: *mut fmi3IntervalQualifier) -> fmi3Status;
        get_shift_decimal: fmi3GetShiftDecimalTYPE = fmi3GetShiftDecimal(instance: fmi3Instance,
            value_references: *const fmi3ValueReference, n_value_references: usize,
            shifts: *mut fmi3Float64) -> fmi3Status;
        get_shift_fraction: fmi3GetShiftFractionTYPE = fmi3GetShiftFraction(instance: fmi3Instance,
            value_references: *const fmi3ValueReference, n_value_references: usize,
            counters: *mut fmi3UInt64, resolutions: *mut fmi3UInt64) -> fmi3Status;
        set_interval_decimal: fmi3SetIntervalDecimalTYPE = fmi3SetIntervalDecimal(
            instance: fmi3Instance, value_references: *const fmi3ValueReference,
            n_value_references: usize, intervals: *const fmi3Float64) -> fmi3Status;
        set_interval_fraction: fmi3SetIntervalFractionTYPE = fmi3SetIntervalFraction(
            instance: fmi3Instance, value_references: *const fmi3ValueReference,
            n_value_references: usize, counters: *const fmi3UInt64,
            resolutions: *const fmi3UInt64) -> fmi3Status;
        set_shift_decimal: fmi3SetShiftDecimalTYPE = fmi3SetShiftDecimal(instance: fmi3Instance,
            value_references: *const fmi3ValueReference, n_value_references: usize,
            shifts: *const fmi3Float64) -> fmi3Status;
        set_shift_fraction: fmi3SetShiftFractionTYPE = fmi3SetShiftFraction(instance: fmi3Instance,
            value_references: *const fmi3ValueReference, n_value_references: usize,
            counters: *const fmi3UInt64, resolutions: *const fmi3UInt64) -> fmi3Status;
        evaluate_discrete_states: fmi3EvaluateDiscreteStatesTYPE = fmi3EvaluateDiscreteStates(
            instance: fmi3Instance) -> fmi3Status;
        update_discrete_states: fmi3UpdateDiscreteStatesTYPE = fmi3UpdateDiscreteStates(
            instance: fmi3Instance, discrete_states_need_update: *mut fmi3Boolean,
            terminate_simulation: *mut fmi3Boolean,
            nominals_of_continuous_states_changed: *mut fmi3Boolean,
            values_of_continuous_states_changed: *mut fmi3Boolean,
            next_event_time_defined: *mut fmi3Boolean,
            next_event_time: *mut fmi3Float64) -> fmi3Status;
        enter_continuous_time_mode: fmi3EnterContinuousTimeModeTYPE = fmi3EnterContinuousTimeMode(
            instance: fmi3Instance) -> fmi3Status;
        completed_integrator_step: fmi3CompletedIntegratorStepTYPE = fmi3CompletedIntegratorStep(
            instance: fmi3Instance, no_set_fmu_state_prior_to_current_point: fmi3Boolean,
            enter_event_mode: *mut fmi3Boolean,
            terminate_simulation: *mut fmi3Boolean) -> fmi3Status;
        set_time: fmi3SetTimeTYPE = fmi3SetTime(instance: fmi3Instance,
            time: fmi3Float64) -> fmi3Status;
        set_continuous_states: fmi3SetContinuousStatesTYPE = fmi3SetContinuousStates(
            instance: fmi3Instance, continuous_states: *const fmi3Float64,
            n_continuous_states: usize) -> fmi3Status;
        get_continuous_state_derivatives: fmi3GetContinuousStateDerivativesTYPE
            = fmi3GetContinuousStateDerivatives(
            instance: fmi3Instance, derivatives: *mut fmi3Float64,
            n_continuous_states: usize) -> fmi3Status;
        get_event_indicators: fmi3GetEventIndicatorsTYPE = fmi3GetEventIndicators(
            instance: fmi3Instance, event_indicators: *mut fmi3Float64,
            n_event_indicators: usize) -> fmi3Status;
        get_continuous_states: fmi3GetContinuousStatesTYPE = fmi3GetContinuousStates(
            instance: fmi3Instance, continuous_states: *mut fmi3Float64,
            n_continuous_states: usize) -> fmi3Status;
        get_nominals_of_continuous_states: fmi3GetNominalsOfContinuousStatesTYPE
            = fmi3GetNominalsOfContinuousStates(
            instance: fmi3Instance, nominals: *mut fmi3Float64,
            n_continuous_states: usize) -> fmi3Status;
        get_number_of_event_indicators: fmi3GetNumberOfEventIndicatorsTYPE
            = fmi3GetNumberOfEventIndicators(
            instance: fmi3Instance, n_event_indicators: *mut usize) -> fmi3Status;
        get_number_of_continuous_states: fmi3GetNumberOfContinuousStatesTYPE
            = fmi3GetNumberOfContinuousStates(
            instance: fmi3Instance, n_continuous_states: *mut usize) -> fmi3Status;
        enter_step_mode: fmi3EnterStepModeTYPE = fmi3EnterStepMode(
            instance: fmi3Instance) -> fmi3Status;
        get_output_derivatives: fmi3GetOutputDerivativesTYPE = fmi3GetOutputDerivatives(
            instance: fmi3Instance, value_references: *const fmi3ValueReference,
            n_value_references: usize, orders: *const fmi3Int32, values: *mut fmi3Float64,
            n_values: usize) -> fmi3Status;
        do_step: fmi3DoStepTYPE = fmi3DoStep(instance: fmi3Instance,
            current_communication_point: fmi3Float64, communication_step_size: fmi3Float64,
            no_set_fmu_state_prior_to_current_point: fmi3Boolean,
            event_handling_needed: *mut fmi3Boolean, terminate_simulation: *mut fmi3Boolean,
            early_return: *mut fmi3Boolean, last_successful_time: *mut fmi3Float64) -> fmi3Status;
        activate_model_partition: fmi3ActivateModelPartitionTYPE = fmi3ActivateModelPartition(
            instance: fmi3Instance, clock_reference: fmi3ValueReference,
            activation_time: fmi3Float64) -> fmi3Status;
    } };
}

fmi3_api!(
    function_table,
    "FMI 3.0",
    "the FMI 3.0 API (common, Model Exchange, Co-Simulation and Scheduled Execution)",
    fmi3_table
);

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeSet;

    #[test]
    fn the_table_names_every_function_of_the_header_once() {
        let names: BTreeSet<&str> = FUNCTION_NAMES.iter().copied().collect();
        assert_eq!(names.len(), FUNCTION_NAMES.len(), "a name is listed twice");
        // 11 life-cycle, 28 getters and setters, 2 dependency, 6 FMU-state, 2 derivative,
        // 2 configuration, 8 clock, 2 discrete-state, 10 Model Exchange, 3 Co-Simulation,
        // 1 Scheduled Execution function.
        assert_eq!(names.len(), 75);
        assert!(names.iter().all(|n| n.starts_with("fmi3")));
        assert!(names.contains("fmi3InstantiateCoSimulation"));
        assert!(names.contains("fmi3DoStep"));
        assert!(names.contains("fmi3ActivateModelPartition"));
    }

    #[test]
    fn booleans_are_one_byte_as_c_bool() {
        assert_eq!(std::mem::size_of::<fmi3Boolean>(), 1);
        assert_eq!(std::mem::size_of::<fmi3Clock>(), 1);
    }
}
