//! The FMI 2.0 C types and function signatures, exactly as `fmi2FunctionTypes.h`
//! and `fmi2TypesPlatform.h` declare them for the standard platforms. Both sides of the
//! boundary use them: the exporter's `extern "C"` functions are checked against the
//! `…TYPE` signatures below, and the importer calls through them.
//!
//! C enums (`fmi2Status`, `fmi2Type`, `fmi2StatusKind`) are passed as
//! [`c_int`] rather than as Rust enums: an FMU returning an out-of-range value
//! would otherwise be undefined behaviour on the Rust side.

#![allow(non_camel_case_types, non_upper_case_globals)]

use std::ffi::{c_char, c_int, c_uint, c_void};

/// `fmi2Component`: the FMU's opaque instance pointer.
pub type fmi2Component = *mut c_void;
/// `fmi2ComponentEnvironment`: the importer's opaque pointer handed back to callbacks.
pub type fmi2ComponentEnvironment = *mut c_void;
/// `fmi2FMUstate`: an opaque saved state owned by the FMU.
pub type fmi2FMUstate = *mut c_void;
/// `fmi2ValueReference`.
pub type fmi2ValueReference = c_uint;
/// `fmi2Real`.
pub type fmi2Real = f64;
/// `fmi2Integer`.
pub type fmi2Integer = c_int;
/// `fmi2Boolean`: `fmi2True` is 1, `fmi2False` is 0.
pub type fmi2Boolean = c_int;
/// `fmi2Char`.
pub type fmi2Char = c_char;
/// `fmi2String`: a NUL-terminated string owned by whoever passed it.
pub type fmi2String = *const fmi2Char;
/// `fmi2Byte`.
pub type fmi2Byte = c_char;
/// `fmi2Status` (`fmi2OK` = 0 … `fmi2Pending` = 5).
pub type fmi2Status = c_int;
/// `fmi2Type` (`fmi2ModelExchange` = 0, `fmi2CoSimulation` = 1).
pub type fmi2Type = c_int;
/// `fmi2StatusKind` (`fmi2DoStepStatus` = 0 … `fmi2Terminated` = 3).
pub type fmi2StatusKind = c_int;

/// `fmi2True`.
pub const fmi2True: fmi2Boolean = 1;
/// `fmi2False`.
pub const fmi2False: fmi2Boolean = 0;
/// `fmi2ModelExchange`.
pub const fmi2ModelExchange: fmi2Type = 0;
/// `fmi2CoSimulation`.
pub const fmi2CoSimulation: fmi2Type = 1;
/// `fmi2OK`.
pub const fmi2OK: fmi2Status = 0;
/// `fmi2Warning`.
pub const fmi2Warning: fmi2Status = 1;
/// `fmi2Discard`.
pub const fmi2Discard: fmi2Status = 2;
/// `fmi2Error`.
pub const fmi2Error: fmi2Status = 3;
/// `fmi2Fatal`.
pub const fmi2Fatal: fmi2Status = 4;
/// `fmi2Pending`.
pub const fmi2Pending: fmi2Status = 5;

/// `fmi2DoStepStatus`.
pub const fmi2DoStepStatus: fmi2StatusKind = 0;
/// `fmi2PendingStatus`.
pub const fmi2PendingStatus: fmi2StatusKind = 1;
/// `fmi2LastSuccessfulTime`.
pub const fmi2LastSuccessfulTime: fmi2StatusKind = 2;
/// `fmi2Terminated`.
pub const fmi2Terminated: fmi2StatusKind = 3;

/// `fmi2CallbackLogger`: C-variadic; the message is a `printf` format string.
pub type fmi2CallbackLogger = unsafe extern "C" fn(
    component_environment: fmi2ComponentEnvironment,
    instance_name: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    message: fmi2String,
    ...
);
/// `fmi2CallbackAllocateMemory`: `calloc`-like.
pub type fmi2CallbackAllocateMemory = unsafe extern "C" fn(nobj: usize, size: usize) -> *mut c_void;
/// `fmi2CallbackFreeMemory`: `free`-like.
pub type fmi2CallbackFreeMemory = unsafe extern "C" fn(obj: *mut c_void);
/// `fmi2StepFinished`: only used by FMUs that run `fmi2DoStep` asynchronously.
pub type fmi2StepFinished =
    unsafe extern "C" fn(component_environment: fmi2ComponentEnvironment, status: fmi2Status);

/// `fmi2CallbackFunctions`, passed by pointer to `fmi2Instantiate`.
///
/// Some FMUs keep the pointer rather than copying the struct, so it must stay
/// at a fixed address for the lifetime of the instance.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct fmi2CallbackFunctions {
    /// Receives every log message of the instance.
    pub logger: Option<fmi2CallbackLogger>,
    /// Memory the FMU allocates on the importer's behalf.
    pub allocate_memory: Option<fmi2CallbackAllocateMemory>,
    /// Frees what `allocate_memory` returned.
    pub free_memory: Option<fmi2CallbackFreeMemory>,
    /// May be NULL; this importer never runs steps asynchronously.
    pub step_finished: Option<fmi2StepFinished>,
    /// Handed back unchanged as the first argument of `logger` and `step_finished`.
    pub component_environment: fmi2ComponentEnvironment,
}

/// Every function of the FMI 2.0 common and Co-Simulation API, one row per function of the
/// header, in its order.
///
/// `fmi2_api!(m)` expands to `m! { ; rows }` and `fmi2_api!(m, tokens…)` to
/// `m! { tokens… ; rows }`, each row `field: nameTYPE = name(arguments) [-> result];`: the
/// importer's field, the header's type name, the C name and its signature. This crate declares
/// its `…TYPE` aliases and [`Functions`] from it; an exporter generates its functions from it.
#[macro_export]
macro_rules! fmi2_api {
    ($m:path $(, $($pass:tt)*)?) => { $m! { $($($pass)*)?;
        get_types_platform: fmi2GetTypesPlatformTYPE = fmi2GetTypesPlatform() -> *const c_char;
        get_version: fmi2GetVersionTYPE = fmi2GetVersion() -> *const c_char;
        set_debug_logging: fmi2SetDebugLoggingTYPE = fmi2SetDebugLogging(c: fmi2Component,
            logging_on: fmi2Boolean, n_categories: usize,
            categories: *const fmi2String) -> fmi2Status;
        instantiate: fmi2InstantiateTYPE = fmi2Instantiate(instance_name: fmi2String,
            fmu_type: fmi2Type, fmu_guid: fmi2String, fmu_resource_location: fmi2String,
            functions: *const fmi2CallbackFunctions, visible: fmi2Boolean,
            logging_on: fmi2Boolean) -> fmi2Component;
        free_instance: fmi2FreeInstanceTYPE = fmi2FreeInstance(c: fmi2Component);
        setup_experiment: fmi2SetupExperimentTYPE = fmi2SetupExperiment(c: fmi2Component,
            tolerance_defined: fmi2Boolean, tolerance: fmi2Real, start_time: fmi2Real,
            stop_time_defined: fmi2Boolean, stop_time: fmi2Real) -> fmi2Status;
        enter_initialization_mode: fmi2EnterInitializationModeTYPE = fmi2EnterInitializationMode(
            c: fmi2Component) -> fmi2Status;
        exit_initialization_mode: fmi2ExitInitializationModeTYPE = fmi2ExitInitializationMode(
            c: fmi2Component) -> fmi2Status;
        terminate: fmi2TerminateTYPE = fmi2Terminate(c: fmi2Component) -> fmi2Status;
        reset: fmi2ResetTYPE = fmi2Reset(c: fmi2Component) -> fmi2Status;
        get_real: fmi2GetRealTYPE = fmi2GetReal(c: fmi2Component, vr: *const fmi2ValueReference,
            nvr: usize, value: *mut fmi2Real) -> fmi2Status;
        get_integer: fmi2GetIntegerTYPE = fmi2GetInteger(c: fmi2Component,
            vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Integer) -> fmi2Status;
        get_boolean: fmi2GetBooleanTYPE = fmi2GetBoolean(c: fmi2Component,
            vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Boolean) -> fmi2Status;
        get_string: fmi2GetStringTYPE = fmi2GetString(c: fmi2Component,
            vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2String) -> fmi2Status;
        set_real: fmi2SetRealTYPE = fmi2SetReal(c: fmi2Component, vr: *const fmi2ValueReference,
            nvr: usize, value: *const fmi2Real) -> fmi2Status;
        set_integer: fmi2SetIntegerTYPE = fmi2SetInteger(c: fmi2Component,
            vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Integer) -> fmi2Status;
        set_boolean: fmi2SetBooleanTYPE = fmi2SetBoolean(c: fmi2Component,
            vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Boolean) -> fmi2Status;
        set_string: fmi2SetStringTYPE = fmi2SetString(c: fmi2Component,
            vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2String) -> fmi2Status;
        get_fmu_state: fmi2GetFMUstateTYPE = fmi2GetFMUstate(c: fmi2Component,
            fmu_state: *mut fmi2FMUstate) -> fmi2Status;
        set_fmu_state: fmi2SetFMUstateTYPE = fmi2SetFMUstate(c: fmi2Component,
            fmu_state: fmi2FMUstate) -> fmi2Status;
        free_fmu_state: fmi2FreeFMUstateTYPE = fmi2FreeFMUstate(c: fmi2Component,
            fmu_state: *mut fmi2FMUstate) -> fmi2Status;
        serialized_fmu_state_size: fmi2SerializedFMUstateSizeTYPE = fmi2SerializedFMUstateSize(
            c: fmi2Component, fmu_state: fmi2FMUstate, size: *mut usize) -> fmi2Status;
        serialize_fmu_state: fmi2SerializeFMUstateTYPE = fmi2SerializeFMUstate(c: fmi2Component,
            fmu_state: fmi2FMUstate, serialized_state: *mut fmi2Byte, size: usize) -> fmi2Status;
        deserialize_fmu_state: fmi2DeSerializeFMUstateTYPE = fmi2DeSerializeFMUstate(
            c: fmi2Component, serialized_state: *const fmi2Byte, size: usize,
            fmu_state: *mut fmi2FMUstate) -> fmi2Status;
        get_directional_derivative: fmi2GetDirectionalDerivativeTYPE = fmi2GetDirectionalDerivative(
            c: fmi2Component, v_unknown_ref: *const fmi2ValueReference, n_unknown: usize,
            v_known_ref: *const fmi2ValueReference, n_known: usize, dv_known: *const fmi2Real,
            dv_unknown: *mut fmi2Real) -> fmi2Status;
        set_real_input_derivatives: fmi2SetRealInputDerivativesTYPE = fmi2SetRealInputDerivatives(
            c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, order: *const fmi2Integer,
            value: *const fmi2Real) -> fmi2Status;
        get_real_output_derivatives: fmi2GetRealOutputDerivativesTYPE
            = fmi2GetRealOutputDerivatives(
            c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, order: *const fmi2Integer,
            value: *mut fmi2Real) -> fmi2Status;
        do_step: fmi2DoStepTYPE = fmi2DoStep(c: fmi2Component,
            current_communication_point: fmi2Real, communication_step_size: fmi2Real,
            no_set_fmu_state_prior_to_current_point: fmi2Boolean) -> fmi2Status;
        cancel_step: fmi2CancelStepTYPE = fmi2CancelStep(c: fmi2Component) -> fmi2Status;
        get_status: fmi2GetStatusTYPE = fmi2GetStatus(c: fmi2Component, s: fmi2StatusKind,
            value: *mut fmi2Status) -> fmi2Status;
        get_real_status: fmi2GetRealStatusTYPE = fmi2GetRealStatus(c: fmi2Component,
            s: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status;
        get_integer_status: fmi2GetIntegerStatusTYPE = fmi2GetIntegerStatus(c: fmi2Component,
            s: fmi2StatusKind, value: *mut fmi2Integer) -> fmi2Status;
        get_boolean_status: fmi2GetBooleanStatusTYPE = fmi2GetBooleanStatus(c: fmi2Component,
            s: fmi2StatusKind, value: *mut fmi2Boolean) -> fmi2Status;
        get_string_status: fmi2GetStringStatusTYPE = fmi2GetStringStatus(c: fmi2Component,
            s: fmi2StatusKind, value: *mut fmi2String) -> fmi2Status;
    } };
}

fmi2_api!(
    function_table,
    "FMI 2.0",
    "the FMI 2.0 common and Co-Simulation API",
    fmi2_table
);
