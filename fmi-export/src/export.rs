//! The exported symbols. A product crate invokes [`export_fmi2!`](crate::export_fmi2) once,
//! naming its models; the macro writes every function of the FMI 2.0 Co-Simulation API with
//! the header's exact name and signature, each forwarding to the generic body in
//! [`functions`](crate::functions). The bodies live in this crate and know no model; only
//! `fmi2Instantiate` is given the list to pick from by GUID.

/// Exports the FMI 2.0 Co-Simulation API from the crate that invokes it, serving the given
/// models (an expression of type `&'static [fmi_export::ModelEntry]`).
///
/// It also defines `fmi2_functions()`, the exported functions as the importer's table
/// ([`Functions`](crate::fmi2::Functions)): building it checks every exported signature
/// against the standard's at compile time, and tests use it to call the functions in-process.
///
/// Invoke it once per binary: the symbols are unmangled.
#[macro_export]
macro_rules! export_fmi2 {
    ($models:expr) => {
        #[no_mangle]
        #[allow(non_snake_case)]
        pub extern "C" fn fmi2GetTypesPlatform() -> *const ::std::ffi::c_char {
            $crate::functions::fmi2GetTypesPlatform()
        }

        #[no_mangle]
        #[allow(non_snake_case)]
        pub extern "C" fn fmi2GetVersion() -> *const ::std::ffi::c_char {
            $crate::functions::fmi2GetVersion()
        }

        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SetDebugLogging(
            c: $crate::fmi2::fmi2Component,
            loggingOn: $crate::fmi2::fmi2Boolean,
            nCategories: usize,
            categories: *const $crate::fmi2::fmi2String,
        ) -> $crate::fmi2::fmi2Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::functions::fmi2SetDebugLogging(c, loggingOn, nCategories, categories).raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2Instantiate(
            instanceName: $crate::fmi2::fmi2String,
            fmuType: ::std::ffi::c_int,
            fmuGUID: $crate::fmi2::fmi2String,
            fmuResourceLocation: $crate::fmi2::fmi2String,
            functions: *const $crate::fmi2::fmi2CallbackFunctions,
            _visible: $crate::fmi2::fmi2Boolean,
            loggingOn: $crate::fmi2::fmi2Boolean,
        ) -> $crate::fmi2::fmi2Component {
            // Evaluated outside the unsafe block: it is the invoker's expression.
            let models: &'static [$crate::ModelEntry] = $models;
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::functions::fmi2Instantiate(
                    instanceName,
                    fmuType,
                    fmuGUID,
                    fmuResourceLocation,
                    functions,
                    _visible,
                    loggingOn,
                    models,
                )
            }
        }

        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2FreeInstance(c: $crate::fmi2::fmi2Component) {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe { $crate::functions::fmi2FreeInstance(c) }
        }

        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SetupExperiment(
            c: $crate::fmi2::fmi2Component,
            _toleranceDefined: $crate::fmi2::fmi2Boolean,
            _tolerance: $crate::fmi2::fmi2Real,
            startTime: $crate::fmi2::fmi2Real,
            stopTimeDefined: $crate::fmi2::fmi2Boolean,
            stopTime: $crate::fmi2::fmi2Real,
        ) -> $crate::fmi2::fmi2Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::functions::fmi2SetupExperiment(
                    c,
                    _toleranceDefined,
                    _tolerance,
                    startTime,
                    stopTimeDefined,
                    stopTime,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2EnterInitializationMode(
            c: $crate::fmi2::fmi2Component,
        ) -> $crate::fmi2::fmi2Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe { $crate::functions::fmi2EnterInitializationMode(c).raw() }
        }

        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2ExitInitializationMode(
            c: $crate::fmi2::fmi2Component,
        ) -> $crate::fmi2::fmi2Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe { $crate::functions::fmi2ExitInitializationMode(c).raw() }
        }

        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2Terminate(
            c: $crate::fmi2::fmi2Component,
        ) -> $crate::fmi2::fmi2Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe { $crate::functions::fmi2Terminate(c).raw() }
        }

        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2Reset(
            c: $crate::fmi2::fmi2Component,
        ) -> $crate::fmi2::fmi2Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe { $crate::functions::fmi2Reset(c).raw() }
        }

        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetReal(
            c: $crate::fmi2::fmi2Component,
            vr: *const $crate::fmi2::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::fmi2::fmi2Real,
        ) -> $crate::fmi2::fmi2Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe { $crate::functions::fmi2GetReal(c, vr, nvr, value).raw() }
        }

        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetInteger(
            c: $crate::fmi2::fmi2Component,
            vr: *const $crate::fmi2::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::fmi2::fmi2Integer,
        ) -> $crate::fmi2::fmi2Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe { $crate::functions::fmi2GetInteger(c, vr, nvr, value).raw() }
        }

        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetBoolean(
            c: $crate::fmi2::fmi2Component,
            vr: *const $crate::fmi2::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::fmi2::fmi2Boolean,
        ) -> $crate::fmi2::fmi2Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe { $crate::functions::fmi2GetBoolean(c, vr, nvr, value).raw() }
        }

        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetString(
            c: $crate::fmi2::fmi2Component,
            vr: *const $crate::fmi2::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::fmi2::fmi2String,
        ) -> $crate::fmi2::fmi2Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe { $crate::functions::fmi2GetString(c, vr, nvr, value).raw() }
        }

        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SetReal(
            c: $crate::fmi2::fmi2Component,
            vr: *const $crate::fmi2::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::fmi2::fmi2Real,
        ) -> $crate::fmi2::fmi2Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe { $crate::functions::fmi2SetReal(c, vr, nvr, value).raw() }
        }

        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SetInteger(
            c: $crate::fmi2::fmi2Component,
            vr: *const $crate::fmi2::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::fmi2::fmi2Integer,
        ) -> $crate::fmi2::fmi2Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe { $crate::functions::fmi2SetInteger(c, vr, nvr, value).raw() }
        }

        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SetBoolean(
            c: $crate::fmi2::fmi2Component,
            vr: *const $crate::fmi2::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::fmi2::fmi2Boolean,
        ) -> $crate::fmi2::fmi2Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe { $crate::functions::fmi2SetBoolean(c, vr, nvr, value).raw() }
        }

        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SetString(
            c: $crate::fmi2::fmi2Component,
            vr: *const $crate::fmi2::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::fmi2::fmi2String,
        ) -> $crate::fmi2::fmi2Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe { $crate::functions::fmi2SetString(c, vr, nvr, value).raw() }
        }

        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetFMUstate(
            c: $crate::fmi2::fmi2Component,
            FMUstate: *mut $crate::fmi2::fmi2FMUstate,
        ) -> $crate::fmi2::fmi2Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe { $crate::functions::fmi2GetFMUstate(c, FMUstate).raw() }
        }

        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SetFMUstate(
            c: $crate::fmi2::fmi2Component,
            FMUstate: $crate::fmi2::fmi2FMUstate,
        ) -> $crate::fmi2::fmi2Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe { $crate::functions::fmi2SetFMUstate(c, FMUstate).raw() }
        }

        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2FreeFMUstate(
            c: $crate::fmi2::fmi2Component,
            FMUstate: *mut $crate::fmi2::fmi2FMUstate,
        ) -> $crate::fmi2::fmi2Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe { $crate::functions::fmi2FreeFMUstate(c, FMUstate).raw() }
        }

        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
            c: $crate::fmi2::fmi2Component,
            FMUstate: $crate::fmi2::fmi2FMUstate,
            size: *mut usize,
        ) -> $crate::fmi2::fmi2Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe { $crate::functions::fmi2SerializedFMUstateSize(c, FMUstate, size).raw() }
        }

        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SerializeFMUstate(
            c: $crate::fmi2::fmi2Component,
            FMUstate: $crate::fmi2::fmi2FMUstate,
            serializedState: *mut $crate::fmi2::fmi2Byte,
            size: usize,
        ) -> $crate::fmi2::fmi2Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::functions::fmi2SerializeFMUstate(c, FMUstate, serializedState, size).raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
            c: $crate::fmi2::fmi2Component,
            serializedState: *const $crate::fmi2::fmi2Byte,
            size: usize,
            FMUstate: *mut $crate::fmi2::fmi2FMUstate,
        ) -> $crate::fmi2::fmi2Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::functions::fmi2DeSerializeFMUstate(c, serializedState, size, FMUstate).raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
            c: $crate::fmi2::fmi2Component,
            _vUnknown_ref: *const $crate::fmi2::fmi2ValueReference,
            _nUnknown: usize,
            _vKnown_ref: *const $crate::fmi2::fmi2ValueReference,
            _nKnown: usize,
            _dvKnown: *const $crate::fmi2::fmi2Real,
            _dvUnknown: *mut $crate::fmi2::fmi2Real,
        ) -> $crate::fmi2::fmi2Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::functions::fmi2GetDirectionalDerivative(
                    c,
                    _vUnknown_ref,
                    _nUnknown,
                    _vKnown_ref,
                    _nKnown,
                    _dvKnown,
                    _dvUnknown,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
            c: $crate::fmi2::fmi2Component,
            _vr: *const $crate::fmi2::fmi2ValueReference,
            _nvr: usize,
            _order: *const $crate::fmi2::fmi2Integer,
            _value: *const $crate::fmi2::fmi2Real,
        ) -> $crate::fmi2::fmi2Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::functions::fmi2SetRealInputDerivatives(c, _vr, _nvr, _order, _value).raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
            c: $crate::fmi2::fmi2Component,
            _vr: *const $crate::fmi2::fmi2ValueReference,
            _nvr: usize,
            _order: *const $crate::fmi2::fmi2Integer,
            _value: *mut $crate::fmi2::fmi2Real,
        ) -> $crate::fmi2::fmi2Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::functions::fmi2GetRealOutputDerivatives(c, _vr, _nvr, _order, _value).raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2DoStep(
            c: $crate::fmi2::fmi2Component,
            currentCommunicationPoint: $crate::fmi2::fmi2Real,
            communicationStepSize: $crate::fmi2::fmi2Real,
            _noSetFMUStatePriorToCurrentPoint: $crate::fmi2::fmi2Boolean,
        ) -> $crate::fmi2::fmi2Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::functions::fmi2DoStep(
                    c,
                    currentCommunicationPoint,
                    communicationStepSize,
                    _noSetFMUStatePriorToCurrentPoint,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2CancelStep(
            c: $crate::fmi2::fmi2Component,
        ) -> $crate::fmi2::fmi2Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe { $crate::functions::fmi2CancelStep(c).raw() }
        }

        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetStatus(
            c: $crate::fmi2::fmi2Component,
            s: ::std::ffi::c_int,
            value: *mut ::std::ffi::c_int,
        ) -> $crate::fmi2::fmi2Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe { $crate::functions::fmi2GetStatus(c, s, value).raw() }
        }

        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetRealStatus(
            c: $crate::fmi2::fmi2Component,
            s: ::std::ffi::c_int,
            value: *mut $crate::fmi2::fmi2Real,
        ) -> $crate::fmi2::fmi2Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe { $crate::functions::fmi2GetRealStatus(c, s, value).raw() }
        }

        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetIntegerStatus(
            c: $crate::fmi2::fmi2Component,
            s: ::std::ffi::c_int,
            _value: *mut $crate::fmi2::fmi2Integer,
        ) -> $crate::fmi2::fmi2Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe { $crate::functions::fmi2GetIntegerStatus(c, s, _value).raw() }
        }

        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetBooleanStatus(
            c: $crate::fmi2::fmi2Component,
            s: ::std::ffi::c_int,
            value: *mut $crate::fmi2::fmi2Boolean,
        ) -> $crate::fmi2::fmi2Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe { $crate::functions::fmi2GetBooleanStatus(c, s, value).raw() }
        }

        #[no_mangle]
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetStringStatus(
            c: $crate::fmi2::fmi2Component,
            s: ::std::ffi::c_int,
            _value: *mut $crate::fmi2::fmi2String,
        ) -> $crate::fmi2::fmi2Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe { $crate::functions::fmi2GetStringStatus(c, s, _value).raw() }
        }

        /// The exported functions, as the importer's function table.
        pub fn fmi2_functions() -> $crate::fmi2::Functions {
            $crate::fmi2::Functions {
                get_types_platform: fmi2GetTypesPlatform,
                get_version: fmi2GetVersion,
                set_debug_logging: fmi2SetDebugLogging,
                instantiate: fmi2Instantiate,
                free_instance: fmi2FreeInstance,
                setup_experiment: fmi2SetupExperiment,
                enter_initialization_mode: fmi2EnterInitializationMode,
                exit_initialization_mode: fmi2ExitInitializationMode,
                terminate: fmi2Terminate,
                reset: fmi2Reset,
                get_real: fmi2GetReal,
                get_integer: fmi2GetInteger,
                get_boolean: fmi2GetBoolean,
                get_string: fmi2GetString,
                set_real: fmi2SetReal,
                set_integer: fmi2SetInteger,
                set_boolean: fmi2SetBoolean,
                set_string: fmi2SetString,
                get_fmu_state: fmi2GetFMUstate,
                set_fmu_state: fmi2SetFMUstate,
                free_fmu_state: fmi2FreeFMUstate,
                serialized_fmu_state_size: fmi2SerializedFMUstateSize,
                serialize_fmu_state: fmi2SerializeFMUstate,
                deserialize_fmu_state: fmi2DeSerializeFMUstate,
                get_directional_derivative: fmi2GetDirectionalDerivative,
                set_real_input_derivatives: fmi2SetRealInputDerivatives,
                get_real_output_derivatives: fmi2GetRealOutputDerivatives,
                do_step: fmi2DoStep,
                cancel_step: fmi2CancelStep,
                get_status: fmi2GetStatus,
                get_real_status: fmi2GetRealStatus,
                get_integer_status: fmi2GetIntegerStatus,
                get_boolean_status: fmi2GetBooleanStatus,
                get_string_status: fmi2GetStringStatus,
            }
        }
    };
}
