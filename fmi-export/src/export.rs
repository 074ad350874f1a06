//! The exported FMI 2.0 symbols, from one list. A product crate invokes
//! [`export_fmi2!`](crate::export_fmi2) once, naming its models; the macro writes every function
//! of the FMI 2.0 Co-Simulation API with the header's exact name and signature. The bodies live
//! in this crate and know no model; only `fmi2Instantiate` is given the list to pick from by
//! GUID.
//!
//! The list is [`__fmi2_api!`](crate::__fmi2_api), one row per C function, with the same kinds
//! of rows as the FMI 3.0 one (`fmi3/export.rs`): `with` (the core call on the instance),
//! `get`/`set` (a typed value family: C type and `GetValues`/`SetValues` kind),
//! `unsupported`, and `safe`/`plain`/`models` (forwarded to a body written out in
//! [`functions`](crate::functions)). The rows expand in this crate into the Rust bodies of
//! `functions` (`__fmi2_body!`) and in the product crate into the `extern "C"` functions that
//! forward to them (`__fmi2_extern!`).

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
        /// The models `export_fmi2!` serves: the invoker's expression, evaluated where it wrote
        /// it, each time fmi2Instantiate runs.
        #[doc(hidden)]
        fn __fmi2_models() -> &'static [$crate::ModelEntry] {
            $models
        }

        // A module of its own, so that the rows can name the fmi-sys types unqualified.
        #[doc(hidden)]
        #[allow(non_snake_case, clippy::too_many_arguments, clippy::missing_safety_doc)]
        mod __fmi2_exports {
            use ::std::ffi::{c_char, c_int};
            use $crate::fmi2::*;

            $crate::__fmi2_api!(__fmi2_extern);

            /// The exported functions, as the importer's function table.
            pub fn fmi2_functions() -> Functions {
                $crate::fmi2_table!()
            }
        }
        pub use __fmi2_exports::*;
    };
}

/// One `extern "C"` function per row of [`__fmi2_api!`](crate::__fmi2_api), forwarding to
/// the body of the same name in [`functions`](crate::functions).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_extern {
    (safe $name:ident () -> $ret:ty) => {
        #[no_mangle]
        pub extern "C" fn $name() -> $ret {
            $crate::functions::$name()
        }
    };
    (plain $name:ident ($($arg:ident: $ty:ty),*)) => {
        #[no_mangle]
        pub unsafe extern "C" fn $name($($arg: $ty),*) {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe { $crate::functions::$name($($arg),*) }
        }
    };
    (models $name:ident ($($arg:ident: $ty:ty),*) -> $ret:ty) => {
        #[no_mangle]
        pub unsafe extern "C" fn $name($($arg: $ty),*) -> $ret {
            let models = super::__fmi2_models();
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe { $crate::functions::$name($($arg,)* models) }
        }
    };
    (get $name:ident ($t:ty, $kind:ident) = $call:ident) => {
        $crate::__fmi2_extern!(with $name(c: fmi2Component, vr: *const fmi2ValueReference,
            nvr: usize, value: *mut $t) = $call);
    };
    (set $name:ident ($t:ty, $kind:ident) = $call:ident) => {
        $crate::__fmi2_extern!(with $name(c: fmi2Component, vr: *const fmi2ValueReference,
            nvr: usize, value: *const $t) = $call);
    };
    ($kind:ident $name:ident ($($arg:ident: $ty:ty),*) = $call:ident $($body:tt)?) => {
        #[no_mangle]
        pub unsafe extern "C" fn $name($($arg: $ty),*) -> fmi2Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe { $crate::functions::$name($($arg),*).raw() }
        }
    };
}

/// The FMI 2.0 common and Co-Simulation API, one row per function of the header, in its
/// order; `$gen` is the macro that expands each row (see the module header).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_api {
    ($gen:ident) => { $crate::__fmi2_api! { @rows $gen
        safe fmi2GetTypesPlatform() -> *const c_char;
        safe fmi2GetVersion() -> *const c_char;
        with fmi2SetDebugLogging(c: fmi2Component, loggingOn: fmi2Boolean, nCategories: usize,
            categories: *const fmi2String) = SetDebugLogging {
            |i, _| i.set_debug_logging(loggingOn != fmi2False,
                c_strings(categories, nCategories).as_deref())
        };
        models fmi2Instantiate(instanceName: fmi2String, fmuType: c_int, fmuGUID: fmi2String,
            fmuResourceLocation: fmi2String, functions: *const fmi2CallbackFunctions,
            visible: fmi2Boolean, loggingOn: fmi2Boolean) -> fmi2Component;
        plain fmi2FreeInstance(c: fmi2Component);
        with fmi2SetupExperiment(c: fmi2Component, toleranceDefined: fmi2Boolean,
            tolerance: fmi2Real, startTime: fmi2Real, stopTimeDefined: fmi2Boolean,
            stopTime: fmi2Real) = SetupExperiment {
            // The tolerance is for the FMU's own integrator; the models step with fixed schemes.
            |i, _| i.setup_experiment(startTime, (stopTimeDefined != fmi2False).then_some(stopTime))
        };
        with fmi2EnterInitializationMode(c: fmi2Component) = EnterInitializationMode {
            |i, _| i.enter_initialization_mode()
        };
        with fmi2ExitInitializationMode(c: fmi2Component) = ExitInitializationMode {
            |i, _| i.exit_initialization_mode()
        };
        with fmi2Terminate(c: fmi2Component) = Terminate { |i, _| i.terminate() };
        with fmi2Reset(c: fmi2Component) = Reset { |i, _| i.reset() };

        // The typed families, all of them served.
        get fmi2GetReal(fmi2Real, Real) = GetReal;
        get fmi2GetInteger(fmi2Integer, Integer) = GetInteger;
        get fmi2GetBoolean(fmi2Boolean, Boolean) = GetBoolean;
        get fmi2GetString(fmi2String, String) = GetString;
        set fmi2SetReal(fmi2Real, Real) = SetReal;
        set fmi2SetInteger(fmi2Integer, Integer) = SetInteger;
        set fmi2SetBoolean(fmi2Boolean, Boolean) = SetBoolean;
        with fmi2SetString(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize,
            value: *const fmi2String) = SetString {
            |i, call| i.set_values(call, slice(vr, nvr),
                c_strings(value, nvr).as_deref().map(SetValues::String))
        };

        with fmi2GetFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) = GetFMUstate {
            |i, _| i.get_fmu_state(FMUstate.as_mut())
        };
        with fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) = SetFMUstate {
            |i, _| i.set_fmu_state(FMUstate)
        };
        with fmi2FreeFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) = FreeFMUstate {
            |i, _| i.free_fmu_state(FMUstate.as_mut())
        };
        with fmi2SerializedFMUstateSize(c: fmi2Component, FMUstate: fmi2FMUstate,
            size: *mut usize) = SerializedFMUstateSize {
            |i, _| i.serialized_fmu_state_size(FMUstate, size.as_mut())
        };
        with fmi2SerializeFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate,
            serializedState: *mut fmi2Byte, size: usize) = SerializeFMUstate {
            |i, _| i.serialize_fmu_state(FMUstate, slice_mut(serializedState.cast::<u8>(), size))
        };
        with fmi2DeSerializeFMUstate(c: fmi2Component, serializedState: *const fmi2Byte,
            size: usize, FMUstate: *mut fmi2FMUstate) = DeSerializeFMUstate {
            |i, _| i.deserialize_fmu_state(slice(serializedState.cast::<u8>(), size),
                FMUstate.as_mut())
        };

        // No directional derivatives, input interpolation or output derivatives (the
        // capability flags say so).
        unsupported fmi2GetDirectionalDerivative(c: fmi2Component,
            vUnknown_ref: *const fmi2ValueReference, nUnknown: usize,
            vKnown_ref: *const fmi2ValueReference, nKnown: usize, dvKnown: *const fmi2Real,
            dvUnknown: *mut fmi2Real) = GetDirectionalDerivative;
        unsupported fmi2SetRealInputDerivatives(c: fmi2Component,
            vr: *const fmi2ValueReference, nvr: usize, order: *const fmi2Integer,
            value: *const fmi2Real) = SetRealInputDerivatives;
        unsupported fmi2GetRealOutputDerivatives(c: fmi2Component,
            vr: *const fmi2ValueReference, nvr: usize, order: *const fmi2Integer,
            value: *mut fmi2Real) = GetRealOutputDerivatives;

        with fmi2DoStep(c: fmi2Component, currentCommunicationPoint: fmi2Real,
            communicationStepSize: fmi2Real, noSetFMUStatePriorToCurrentPoint: fmi2Boolean)
            = DoStep {
            |i, _| i.do_step(currentCommunicationPoint, communicationStepSize)
        };
        // Steps are synchronous: there is nothing to cancel.
        unsupported fmi2CancelStep(c: fmi2Component) = CancelStep;
        // `fmi2Status*` in C: an int-sized enum, written as the int it is.
        with fmi2GetStatus(c: fmi2Component, s: c_int, value: *mut c_int) = GetStatus {
            |i, call| i.get_status(call, s, StatusOut::Status(value.as_mut()))
        };
        with fmi2GetRealStatus(c: fmi2Component, s: c_int, value: *mut fmi2Real)
            = GetRealStatus { |i, call| i.get_status(call, s, StatusOut::Real(value.as_mut())) };
        with fmi2GetIntegerStatus(c: fmi2Component, s: c_int, value: *mut fmi2Integer)
            = GetIntegerStatus { |i, call| i.get_status(call, s, StatusOut::Integer) };
        with fmi2GetBooleanStatus(c: fmi2Component, s: c_int, value: *mut fmi2Boolean)
            = GetBooleanStatus {
            |i, call| i.get_status(call, s, StatusOut::Boolean(value.as_mut()))
        };
        with fmi2GetStringStatus(c: fmi2Component, s: c_int, value: *mut fmi2String)
            = GetStringStatus { |i, call| i.get_status(call, s, StatusOut::String) };
    } };
    (@rows $gen:ident $($kind:ident $name:ident ($($sig:tt)*) $(-> $ret:ty)?
        $(= $call:ident)? $({ $($body:tt)* })?;)*) => {
        $($crate::$gen!($kind $name ($($sig)*) $(-> $ret)? $(= $call)? $({ $($body)* })?);)*
    };
}
