//! The exported FMI 3.0 symbols, from one list. A product crate invokes
//! [`export_fmi3!`](crate::export_fmi3) once, naming its models; the macro writes every
//! function of the FMI 3.0 header (Model Exchange and Scheduled Execution ones included, since
//! importers resolve them all) with its exact name and signature.
//!
//! The list is [`__fmi3_api!`](crate::__fmi3_api): one row per C function with its name, its
//! arguments (the `fmi-sys` types) and what it does. The same rows are expanded twice: in this
//! crate into the Rust bodies of [`functions`](crate::fmi3::functions) (by `__fmi3_body!`), and
//! in the product crate into the `extern "C"` functions that forward to them (by
//! `__fmi3_extern!`), so a signature is written once. A row is one of
//!
//! * `with name(args) = Call { |i, call| … }`: the core call on the instance, run by
//!   `functions::with_instance` (NULL instance → Error, panic → Fatal);
//! * `get`/`set name(C type, kind) = Call`: a typed value family with the standard's
//!   `(instance, valueReferences, nValueReferences, values, nValues)` arguments; `kind` is the
//!   `GetValues`/`SetValues` variant that carries the values, or the type's name in quotes when this FMU
//!   has no variables of it (the instance says which variable the master meant);
//! * `unsupported name(args) = Call`: answers Error with the reason the instance logs for that
//!   `Call` (the functions of a capability this FMU declares absent);
//! * `safe`/`plain`/`models name(args) [-> T]`: forwarded to the hand-written body of the same
//!   name (`models` adds the models the invoker named, for the instantiation functions);
//! * `refused name(args) -> fmi3Instance { name, environment, logger, logging }`: an
//!   instantiation function of an interface this FMU does not implement: NULL, and the
//!   logger told why.

/// Exports the FMI 3.0 API from the crate that invokes it, serving the given models (an
/// expression of type `&'static [fmi_export::ModelEntry]`) as Co-Simulation FMUs.
///
/// It also defines `fmi3_functions()`, the exported functions as the importer's table
/// ([`Functions`](crate::fmi3::Functions)): building it checks every exported signature
/// against the standard's at compile time, and tests use it to call them in-process.
///
/// Invoke it once per binary: the symbols are unmangled. It may stand beside `export_fmi2!`
/// (the names do not clash), so that one binary serves an FMI 2.0 and an FMI 3.0 archive.
#[macro_export]
macro_rules! export_fmi3 {
    ($models:expr) => {
        /// The models `export_fmi3!` serves: the invoker's expression, evaluated where it wrote
        /// it, each time an instantiation function runs.
        #[doc(hidden)]
        fn __fmi3_models() -> &'static [$crate::ModelEntry] {
            $models
        }

        // A module of its own, so that the rows can name the fmi-sys types unqualified.
        #[doc(hidden)]
        #[allow(non_snake_case, clippy::too_many_arguments, clippy::missing_safety_doc)]
        mod __fmi3_exports {
            use ::std::ffi::c_char;
            use $crate::fmi3::*;

            $crate::__fmi3_api!(__fmi3_extern);

            /// The exported FMI 3.0 functions, as the importer's function table.
            pub fn fmi3_functions() -> Functions {
                $crate::fmi3_table!()
            }
        }
        pub use __fmi3_exports::*;
    };
}

/// One `extern "C"` function per row of [`__fmi3_api!`](crate::__fmi3_api), forwarding to
/// the body of the same name in [`functions`](crate::fmi3::functions).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_extern {
    (safe $name:ident () -> $ret:ty) => {
        #[no_mangle]
        pub extern "C" fn $name() -> $ret {
            $crate::fmi3::functions::$name()
        }
    };
    (plain $name:ident ($($arg:ident: $ty:ty),*)) => {
        #[no_mangle]
        pub unsafe extern "C" fn $name($($arg: $ty),*) {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe { $crate::fmi3::functions::$name($($arg),*) }
        }
    };
    (refused $name:ident ($($arg:ident: $ty:ty),*) -> $ret:ty { $($pass:tt)* }) => {
        #[no_mangle]
        pub unsafe extern "C" fn $name($($arg: $ty),*) -> $ret {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe { $crate::fmi3::functions::$name($($arg),*) }
        }
    };
    (models $name:ident ($($arg:ident: $ty:ty),*) -> $ret:ty) => {
        #[no_mangle]
        pub unsafe extern "C" fn $name($($arg: $ty),*) -> $ret {
            let models = super::__fmi3_models();
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe { $crate::fmi3::functions::$name($($arg,)* models) }
        }
    };
    (get $name:ident ($t:ty, $kind:tt) = $call:ident) => {
        $crate::__fmi3_extern!(with $name(
            instance: fmi3Instance,
            value_references: *const fmi3ValueReference,
            n_value_references: usize,
            values: *mut $t,
            n_values: usize
        ) = $call);
    };
    (set $name:ident ($t:ty, $kind:tt) = $call:ident) => {
        $crate::__fmi3_extern!(with $name(
            instance: fmi3Instance,
            value_references: *const fmi3ValueReference,
            n_value_references: usize,
            values: *const $t,
            n_values: usize
        ) = $call);
    };
    ($kind:ident $name:ident ($($arg:ident: $ty:ty),*) = $call:ident $($body:tt)?) => {
        #[no_mangle]
        pub unsafe extern "C" fn $name($($arg: $ty),*) -> fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe { $crate::fmi3::functions::$name($($arg),*).raw() }
        }
    };
}

/// The FMI 3.0 API, one row per function of the header, in its order; `$gen` is the macro
/// that expands each row (see the module header for the kinds of rows).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_api {
    ($gen:ident) => { $crate::__fmi3_api! { @rows $gen
        safe fmi3GetVersion() -> *const c_char;
        with fmi3SetDebugLogging(instance: fmi3Instance, logging_on: fmi3Boolean,
            n_categories: usize, categories: *const fmi3String) = SetDebugLogging {
            |i, _| i.set_debug_logging(logging_on, c_strings(categories, n_categories).as_deref())
        };
        // This FMU implements Co-Simulation only: the others answer NULL and say why.
        refused fmi3InstantiateModelExchange(instance_name: fmi3String,
            instantiation_token: fmi3String, resource_path: fmi3String, visible: fmi3Boolean,
            logging_on: fmi3Boolean, instance_environment: fmi3InstanceEnvironment,
            log_message: Option<fmi3LogMessageCallback>) -> fmi3Instance {
            instance_name, instance_environment, log_message, logging_on
        };
        models fmi3InstantiateCoSimulation(instance_name: fmi3String,
            instantiation_token: fmi3String, resource_path: fmi3String, visible: fmi3Boolean,
            logging_on: fmi3Boolean, event_mode_used: fmi3Boolean,
            early_return_allowed: fmi3Boolean,
            required_intermediate_variables: *const fmi3ValueReference,
            n_required_intermediate_variables: usize,
            instance_environment: fmi3InstanceEnvironment,
            log_message: Option<fmi3LogMessageCallback>,
            intermediate_update: Option<fmi3IntermediateUpdateCallback>) -> fmi3Instance;
        refused fmi3InstantiateScheduledExecution(instance_name: fmi3String,
            instantiation_token: fmi3String, resource_path: fmi3String, visible: fmi3Boolean,
            logging_on: fmi3Boolean, instance_environment: fmi3InstanceEnvironment,
            log_message: Option<fmi3LogMessageCallback>,
            clock_update: Option<fmi3ClockUpdateCallback>,
            lock_preemption: Option<fmi3LockPreemptionCallback>,
            unlock_preemption: Option<fmi3UnlockPreemptionCallback>) -> fmi3Instance {
            instance_name, instance_environment, log_message, logging_on
        };
        plain fmi3FreeInstance(instance: fmi3Instance);
        with fmi3EnterInitializationMode(instance: fmi3Instance, tolerance_defined: fmi3Boolean,
            tolerance: fmi3Float64, start_time: fmi3Float64, stop_time_defined: fmi3Boolean,
            stop_time: fmi3Float64) = EnterInitializationMode {
            // The tolerance is for the FMU's own integrator; the models step with fixed schemes.
            |i, _| i.enter_initialization_mode(start_time, stop_time_defined.then_some(stop_time))
        };
        with fmi3ExitInitializationMode(instance: fmi3Instance) = ExitInitializationMode {
            |i, _| i.exit_initialization_mode()
        };
        // No event mode (hasEventMode = false).
        unsupported fmi3EnterEventMode(instance: fmi3Instance) = EnterEventMode;
        with fmi3Terminate(instance: fmi3Instance) = Terminate { |i, _| i.terminate() };
        with fmi3Reset(instance: fmi3Instance) = Reset { |i, _| i.reset() };

        // The typed families. The tables have Float64, Int32, Boolean and String variables;
        // a call of another type names the variable the master meant and its real type.
        get fmi3GetFloat32(fmi3Float32, "Float32") = GetFloat32;
        get fmi3GetFloat64(fmi3Float64, Real) = GetFloat64;
        get fmi3GetInt8(fmi3Int8, "Int8") = GetInt8;
        get fmi3GetUInt8(fmi3UInt8, "UInt8") = GetUInt8;
        get fmi3GetInt16(fmi3Int16, "Int16") = GetInt16;
        get fmi3GetUInt16(fmi3UInt16, "UInt16") = GetUInt16;
        get fmi3GetInt32(fmi3Int32, Integer) = GetInt32;
        get fmi3GetUInt32(fmi3UInt32, "UInt32") = GetUInt32;
        get fmi3GetInt64(fmi3Int64, "Int64") = GetInt64;
        get fmi3GetUInt64(fmi3UInt64, "UInt64") = GetUInt64;
        get fmi3GetBoolean(fmi3Boolean, Boolean) = GetBoolean;
        get fmi3GetString(fmi3String, String) = GetString;
        with fmi3GetBinary(instance: fmi3Instance, value_references: *const fmi3ValueReference,
            n_value_references: usize, value_sizes: *mut usize, values: *mut fmi3Binary,
            n_values: usize) = GetBinary {
            |i, call| i.other_type(call, "Binary", slice(value_references, n_value_references))
        };
        with fmi3GetClock(instance: fmi3Instance, value_references: *const fmi3ValueReference,
            n_value_references: usize, values: *mut fmi3Clock) = GetClock {
            |i, call| i.other_type(call, "Clock", slice(value_references, n_value_references))
        };
        set fmi3SetFloat32(fmi3Float32, "Float32") = SetFloat32;
        set fmi3SetFloat64(fmi3Float64, Real) = SetFloat64;
        set fmi3SetInt8(fmi3Int8, "Int8") = SetInt8;
        set fmi3SetUInt8(fmi3UInt8, "UInt8") = SetUInt8;
        set fmi3SetInt16(fmi3Int16, "Int16") = SetInt16;
        set fmi3SetUInt16(fmi3UInt16, "UInt16") = SetUInt16;
        set fmi3SetInt32(fmi3Int32, Integer) = SetInt32;
        set fmi3SetUInt32(fmi3UInt32, "UInt32") = SetUInt32;
        set fmi3SetInt64(fmi3Int64, "Int64") = SetInt64;
        set fmi3SetUInt64(fmi3UInt64, "UInt64") = SetUInt64;
        // Read as bytes, so that any byte the master passes is a value to check, not UB.
        set fmi3SetBoolean(fmi3Boolean, Boolean) = SetBoolean;
        with fmi3SetString(instance: fmi3Instance, value_references: *const fmi3ValueReference,
            n_value_references: usize, values: *const fmi3String, n_values: usize) = SetString {
            |i, call| i.set_values(call, slice(value_references, n_value_references),
                c_strings(values, n_values).as_deref().map(SetValues::String))
        };
        with fmi3SetBinary(instance: fmi3Instance, value_references: *const fmi3ValueReference,
            n_value_references: usize, value_sizes: *const usize, values: *const fmi3Binary,
            n_values: usize) = SetBinary {
            |i, call| i.other_type(call, "Binary", slice(value_references, n_value_references))
        };
        with fmi3SetClock(instance: fmi3Instance, value_references: *const fmi3ValueReference,
            n_value_references: usize, values: *const fmi3Clock) = SetClock {
            |i, call| i.other_type(call, "Clock", slice(value_references, n_value_references))
        };

        with fmi3GetNumberOfVariableDependencies(instance: fmi3Instance,
            value_reference: fmi3ValueReference, n_dependencies: *mut usize)
            = GetNumberOfVariableDependencies {
            |i, _| i.dependency_count(value_reference, n_dependencies.as_mut())
        };
        with fmi3GetVariableDependencies(instance: fmi3Instance, dependent: fmi3ValueReference,
            element_indices_of_dependent: *mut usize, independents: *mut fmi3ValueReference,
            element_indices_of_independents: *mut usize,
            dependency_kinds: *mut fmi3DependencyKind, n_dependencies: usize)
            = GetVariableDependencies {
            |i, _| i.dependencies(dependent, dependencies(element_indices_of_dependent,
                independents, element_indices_of_independents, dependency_kinds, n_dependencies))
        };

        with fmi3GetFMUState(instance: fmi3Instance, fmu_state: *mut fmi3FMUState)
            = GetFMUState { |i, _| i.get_fmu_state(fmu_state.as_mut()) };
        with fmi3SetFMUState(instance: fmi3Instance, fmu_state: fmi3FMUState)
            = SetFMUState { |i, _| i.set_fmu_state(fmu_state) };
        with fmi3FreeFMUState(instance: fmi3Instance, fmu_state: *mut fmi3FMUState)
            = FreeFMUState { |i, _| i.free_fmu_state(fmu_state.as_mut()) };
        with fmi3SerializedFMUStateSize(instance: fmi3Instance, fmu_state: fmi3FMUState,
            size: *mut usize) = SerializedFMUStateSize {
            |i, _| i.serialized_fmu_state_size(fmu_state, size.as_mut())
        };
        with fmi3SerializeFMUState(instance: fmi3Instance, fmu_state: fmi3FMUState,
            serialized_state: *mut fmi3Byte, size: usize) = SerializeFMUState {
            |i, _| i.serialize_fmu_state(fmu_state, slice_mut(serialized_state, size))
        };
        with fmi3DeserializeFMUState(instance: fmi3Instance, serialized_state: *const fmi3Byte,
            size: usize, fmu_state: *mut fmi3FMUState) = DeserializeFMUState {
            |i, _| i.deserialize_fmu_state(slice(serialized_state, size), fmu_state.as_mut())
        };

        // No derivatives (providesDirectionalDerivatives/providesAdjointDerivatives = false).
        unsupported fmi3GetDirectionalDerivative(instance: fmi3Instance,
            unknowns: *const fmi3ValueReference, n_unknowns: usize,
            knowns: *const fmi3ValueReference, n_knowns: usize, seed: *const fmi3Float64,
            n_seed: usize, sensitivity: *mut fmi3Float64, n_sensitivity: usize)
            = GetDirectionalDerivative;
        unsupported fmi3GetAdjointDerivative(instance: fmi3Instance,
            unknowns: *const fmi3ValueReference, n_unknowns: usize,
            knowns: *const fmi3ValueReference, n_knowns: usize, seed: *const fmi3Float64,
            n_seed: usize, sensitivity: *mut fmi3Float64, n_sensitivity: usize)
            = GetAdjointDerivative;

        with fmi3EnterConfigurationMode(instance: fmi3Instance) = EnterConfigurationMode {
            |i, _| i.enter_configuration_mode()
        };
        with fmi3ExitConfigurationMode(instance: fmi3Instance) = ExitConfigurationMode {
            |i, _| i.exit_configuration_mode()
        };

        // No clocks.
        unsupported fmi3GetIntervalDecimal(instance: fmi3Instance,
            value_references: *const fmi3ValueReference, n_value_references: usize,
            intervals: *mut fmi3Float64, qualifiers: *mut fmi3IntervalQualifier)
            = GetIntervalDecimal;
        unsupported fmi3GetIntervalFraction(instance: fmi3Instance,
            value_references: *const fmi3ValueReference, n_value_references: usize,
            counters: *mut fmi3UInt64, resolutions: *mut fmi3UInt64,
            qualifiers: *mut fmi3IntervalQualifier) = GetIntervalFraction;
        unsupported fmi3GetShiftDecimal(instance: fmi3Instance,
            value_references: *const fmi3ValueReference, n_value_references: usize,
            shifts: *mut fmi3Float64) = GetShiftDecimal;
        unsupported fmi3GetShiftFraction(instance: fmi3Instance,
            value_references: *const fmi3ValueReference, n_value_references: usize,
            counters: *mut fmi3UInt64, resolutions: *mut fmi3UInt64) = GetShiftFraction;
        unsupported fmi3SetIntervalDecimal(instance: fmi3Instance,
            value_references: *const fmi3ValueReference, n_value_references: usize,
            intervals: *const fmi3Float64) = SetIntervalDecimal;
        unsupported fmi3SetIntervalFraction(instance: fmi3Instance,
            value_references: *const fmi3ValueReference, n_value_references: usize,
            counters: *const fmi3UInt64, resolutions: *const fmi3UInt64) = SetIntervalFraction;
        unsupported fmi3SetShiftDecimal(instance: fmi3Instance,
            value_references: *const fmi3ValueReference, n_value_references: usize,
            shifts: *const fmi3Float64) = SetShiftDecimal;
        unsupported fmi3SetShiftFraction(instance: fmi3Instance,
            value_references: *const fmi3ValueReference, n_value_references: usize,
            counters: *const fmi3UInt64, resolutions: *const fmi3UInt64) = SetShiftFraction;
        // No event mode and no clocks: no discrete states to update.
        unsupported fmi3EvaluateDiscreteStates(instance: fmi3Instance) = EvaluateDiscreteStates;
        unsupported fmi3UpdateDiscreteStates(instance: fmi3Instance,
            discrete_states_need_update: *mut fmi3Boolean, terminate_simulation: *mut fmi3Boolean,
            nominals_of_continuous_states_changed: *mut fmi3Boolean,
            values_of_continuous_states_changed: *mut fmi3Boolean,
            next_event_time_defined: *mut fmi3Boolean, next_event_time: *mut fmi3Float64)
            = UpdateDiscreteStates;

        // Model Exchange: this FMU implements Co-Simulation only.
        unsupported fmi3EnterContinuousTimeMode(instance: fmi3Instance) = EnterContinuousTimeMode;
        unsupported fmi3CompletedIntegratorStep(instance: fmi3Instance,
            no_set_fmu_state_prior_to_current_point: fmi3Boolean,
            enter_event_mode: *mut fmi3Boolean, terminate_simulation: *mut fmi3Boolean)
            = CompletedIntegratorStep;
        unsupported fmi3SetTime(instance: fmi3Instance, time: fmi3Float64) = SetTime;
        unsupported fmi3SetContinuousStates(instance: fmi3Instance,
            continuous_states: *const fmi3Float64, n_continuous_states: usize)
            = SetContinuousStates;
        unsupported fmi3GetContinuousStateDerivatives(instance: fmi3Instance,
            derivatives: *mut fmi3Float64, n_continuous_states: usize)
            = GetContinuousStateDerivatives;
        unsupported fmi3GetEventIndicators(instance: fmi3Instance,
            event_indicators: *mut fmi3Float64, n_event_indicators: usize) = GetEventIndicators;
        unsupported fmi3GetContinuousStates(instance: fmi3Instance,
            continuous_states: *mut fmi3Float64, n_continuous_states: usize)
            = GetContinuousStates;
        unsupported fmi3GetNominalsOfContinuousStates(instance: fmi3Instance,
            nominals: *mut fmi3Float64, n_continuous_states: usize)
            = GetNominalsOfContinuousStates;
        unsupported fmi3GetNumberOfEventIndicators(instance: fmi3Instance,
            n_event_indicators: *mut usize) = GetNumberOfEventIndicators;
        unsupported fmi3GetNumberOfContinuousStates(instance: fmi3Instance,
            n_continuous_states: *mut usize) = GetNumberOfContinuousStates;

        // Co-Simulation without event mode never leaves step mode.
        unsupported fmi3EnterStepMode(instance: fmi3Instance) = EnterStepMode;
        // No output derivatives (maxOutputDerivativeOrder = 0).
        unsupported fmi3GetOutputDerivatives(instance: fmi3Instance,
            value_references: *const fmi3ValueReference, n_value_references: usize,
            orders: *const fmi3Int32, values: *mut fmi3Float64, n_values: usize)
            = GetOutputDerivatives;
        with fmi3DoStep(instance: fmi3Instance, current_communication_point: fmi3Float64,
            communication_step_size: fmi3Float64,
            no_set_fmu_state_prior_to_current_point: fmi3Boolean,
            event_handling_needed: *mut fmi3Boolean, terminate_simulation: *mut fmi3Boolean,
            early_return: *mut fmi3Boolean, last_successful_time: *mut fmi3Float64) = DoStep {
            |i, _| i.do_step(current_communication_point, communication_step_size,
                step_out(event_handling_needed, terminate_simulation, early_return,
                    last_successful_time))
        };
        // Scheduled Execution: this FMU implements Co-Simulation only.
        unsupported fmi3ActivateModelPartition(instance: fmi3Instance,
            clock_reference: fmi3ValueReference, activation_time: fmi3Float64)
            = ActivateModelPartition;
    } };
    (@rows $gen:ident $($kind:ident $name:ident ($($sig:tt)*) $(-> $ret:ty)?
        $(= $call:ident)? $({ $($body:tt)* })?;)*) => {
        $($crate::$gen!($kind $name ($($sig)*) $(-> $ret)? $(= $call)? $({ $($body)* })?);)*
    };
}
