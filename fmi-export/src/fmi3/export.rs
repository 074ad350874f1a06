//! The exported FMI 3.0 symbols. A product crate invokes [`export_fmi3!`](crate::export_fmi3)
//! once, naming its models, instead of `export_fmi2!`: the macro writes every function of the
//! FMI 3.0 header (Model Exchange and Scheduled Execution ones included, since importers
//! resolve them all) with its exact name and signature, each forwarding to its body in
//! [`functions`](crate::fmi3::functions).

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
        #[no_mangle]
        #[allow(non_snake_case)]
        pub extern "C" fn fmi3GetVersion() -> *const ::std::ffi::c_char {
            $crate::fmi3::functions::fmi3GetVersion()
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SetDebugLogging(
            instance: $crate::fmi3::fmi3Instance,
            logging_on: $crate::fmi3::fmi3Boolean,
            n_categories: usize,
            categories: *const $crate::fmi3::fmi3String,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3SetDebugLogging(
                    instance,
                    logging_on,
                    n_categories,
                    categories,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3InstantiateModelExchange(
            instance_name: $crate::fmi3::fmi3String,
            instantiation_token: $crate::fmi3::fmi3String,
            resource_path: $crate::fmi3::fmi3String,
            visible: $crate::fmi3::fmi3Boolean,
            logging_on: $crate::fmi3::fmi3Boolean,
            instance_environment: $crate::fmi3::fmi3InstanceEnvironment,
            log_message: Option<$crate::fmi3::fmi3LogMessageCallback>,
        ) -> $crate::fmi3::fmi3Instance {
            // Evaluated outside the unsafe block: it is the invoker's expression.
            let models: &'static [$crate::ModelEntry] = $models;
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3InstantiateModelExchange(
                    instance_name,
                    instantiation_token,
                    resource_path,
                    visible,
                    logging_on,
                    instance_environment,
                    log_message,
                    models,
                )
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
            instance_name: $crate::fmi3::fmi3String,
            instantiation_token: $crate::fmi3::fmi3String,
            resource_path: $crate::fmi3::fmi3String,
            visible: $crate::fmi3::fmi3Boolean,
            logging_on: $crate::fmi3::fmi3Boolean,
            event_mode_used: $crate::fmi3::fmi3Boolean,
            early_return_allowed: $crate::fmi3::fmi3Boolean,
            required_intermediate_variables: *const $crate::fmi3::fmi3ValueReference,
            n_required_intermediate_variables: usize,
            instance_environment: $crate::fmi3::fmi3InstanceEnvironment,
            log_message: Option<$crate::fmi3::fmi3LogMessageCallback>,
            intermediate_update: Option<$crate::fmi3::fmi3IntermediateUpdateCallback>,
        ) -> $crate::fmi3::fmi3Instance {
            // Evaluated outside the unsafe block: it is the invoker's expression.
            let models: &'static [$crate::ModelEntry] = $models;
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3InstantiateCoSimulation(
                    instance_name,
                    instantiation_token,
                    resource_path,
                    visible,
                    logging_on,
                    event_mode_used,
                    early_return_allowed,
                    required_intermediate_variables,
                    n_required_intermediate_variables,
                    instance_environment,
                    log_message,
                    intermediate_update,
                    models,
                )
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
            instance_name: $crate::fmi3::fmi3String,
            instantiation_token: $crate::fmi3::fmi3String,
            resource_path: $crate::fmi3::fmi3String,
            visible: $crate::fmi3::fmi3Boolean,
            logging_on: $crate::fmi3::fmi3Boolean,
            instance_environment: $crate::fmi3::fmi3InstanceEnvironment,
            log_message: Option<$crate::fmi3::fmi3LogMessageCallback>,
            clock_update: Option<$crate::fmi3::fmi3ClockUpdateCallback>,
            lock_preemption: Option<$crate::fmi3::fmi3LockPreemptionCallback>,
            unlock_preemption: Option<$crate::fmi3::fmi3UnlockPreemptionCallback>,
        ) -> $crate::fmi3::fmi3Instance {
            // Evaluated outside the unsafe block: it is the invoker's expression.
            let models: &'static [$crate::ModelEntry] = $models;
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3InstantiateScheduledExecution(
                    instance_name,
                    instantiation_token,
                    resource_path,
                    visible,
                    logging_on,
                    instance_environment,
                    log_message,
                    clock_update,
                    lock_preemption,
                    unlock_preemption,
                    models,
                )
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3FreeInstance(instance: $crate::fmi3::fmi3Instance) {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe { $crate::fmi3::functions::fmi3FreeInstance(instance) }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3EnterInitializationMode(
            instance: $crate::fmi3::fmi3Instance,
            tolerance_defined: $crate::fmi3::fmi3Boolean,
            tolerance: $crate::fmi3::fmi3Float64,
            start_time: $crate::fmi3::fmi3Float64,
            stop_time_defined: $crate::fmi3::fmi3Boolean,
            stop_time: $crate::fmi3::fmi3Float64,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3EnterInitializationMode(
                    instance,
                    tolerance_defined,
                    tolerance,
                    start_time,
                    stop_time_defined,
                    stop_time,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3ExitInitializationMode(
            instance: $crate::fmi3::fmi3Instance,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe { $crate::fmi3::functions::fmi3ExitInitializationMode(instance).raw() }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3EnterEventMode(
            instance: $crate::fmi3::fmi3Instance,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe { $crate::fmi3::functions::fmi3EnterEventMode(instance).raw() }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3Terminate(
            instance: $crate::fmi3::fmi3Instance,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe { $crate::fmi3::functions::fmi3Terminate(instance).raw() }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3Reset(
            instance: $crate::fmi3::fmi3Instance,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe { $crate::fmi3::functions::fmi3Reset(instance).raw() }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetFloat32(
            instance: $crate::fmi3::fmi3Instance,
            value_references: *const $crate::fmi3::fmi3ValueReference,
            n_value_references: usize,
            values: *mut $crate::fmi3::fmi3Float32,
            n_values: usize,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3GetFloat32(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetFloat64(
            instance: $crate::fmi3::fmi3Instance,
            value_references: *const $crate::fmi3::fmi3ValueReference,
            n_value_references: usize,
            values: *mut $crate::fmi3::fmi3Float64,
            n_values: usize,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3GetFloat64(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetInt8(
            instance: $crate::fmi3::fmi3Instance,
            value_references: *const $crate::fmi3::fmi3ValueReference,
            n_value_references: usize,
            values: *mut $crate::fmi3::fmi3Int8,
            n_values: usize,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3GetInt8(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetUInt8(
            instance: $crate::fmi3::fmi3Instance,
            value_references: *const $crate::fmi3::fmi3ValueReference,
            n_value_references: usize,
            values: *mut $crate::fmi3::fmi3UInt8,
            n_values: usize,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3GetUInt8(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetInt16(
            instance: $crate::fmi3::fmi3Instance,
            value_references: *const $crate::fmi3::fmi3ValueReference,
            n_value_references: usize,
            values: *mut $crate::fmi3::fmi3Int16,
            n_values: usize,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3GetInt16(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetUInt16(
            instance: $crate::fmi3::fmi3Instance,
            value_references: *const $crate::fmi3::fmi3ValueReference,
            n_value_references: usize,
            values: *mut $crate::fmi3::fmi3UInt16,
            n_values: usize,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3GetUInt16(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetInt32(
            instance: $crate::fmi3::fmi3Instance,
            value_references: *const $crate::fmi3::fmi3ValueReference,
            n_value_references: usize,
            values: *mut $crate::fmi3::fmi3Int32,
            n_values: usize,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3GetInt32(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetUInt32(
            instance: $crate::fmi3::fmi3Instance,
            value_references: *const $crate::fmi3::fmi3ValueReference,
            n_value_references: usize,
            values: *mut $crate::fmi3::fmi3UInt32,
            n_values: usize,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3GetUInt32(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetInt64(
            instance: $crate::fmi3::fmi3Instance,
            value_references: *const $crate::fmi3::fmi3ValueReference,
            n_value_references: usize,
            values: *mut $crate::fmi3::fmi3Int64,
            n_values: usize,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3GetInt64(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetUInt64(
            instance: $crate::fmi3::fmi3Instance,
            value_references: *const $crate::fmi3::fmi3ValueReference,
            n_value_references: usize,
            values: *mut $crate::fmi3::fmi3UInt64,
            n_values: usize,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3GetUInt64(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetBoolean(
            instance: $crate::fmi3::fmi3Instance,
            value_references: *const $crate::fmi3::fmi3ValueReference,
            n_value_references: usize,
            values: *mut $crate::fmi3::fmi3Boolean,
            n_values: usize,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3GetBoolean(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetString(
            instance: $crate::fmi3::fmi3Instance,
            value_references: *const $crate::fmi3::fmi3ValueReference,
            n_value_references: usize,
            values: *mut $crate::fmi3::fmi3String,
            n_values: usize,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3GetString(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetBinary(
            instance: $crate::fmi3::fmi3Instance,
            value_references: *const $crate::fmi3::fmi3ValueReference,
            n_value_references: usize,
            value_sizes: *mut usize,
            values: *mut $crate::fmi3::fmi3Binary,
            n_values: usize,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3GetBinary(
                    instance,
                    value_references,
                    n_value_references,
                    value_sizes,
                    values,
                    n_values,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetClock(
            instance: $crate::fmi3::fmi3Instance,
            value_references: *const $crate::fmi3::fmi3ValueReference,
            n_value_references: usize,
            values: *mut $crate::fmi3::fmi3Clock,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3GetClock(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SetFloat32(
            instance: $crate::fmi3::fmi3Instance,
            value_references: *const $crate::fmi3::fmi3ValueReference,
            n_value_references: usize,
            values: *const $crate::fmi3::fmi3Float32,
            n_values: usize,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3SetFloat32(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SetFloat64(
            instance: $crate::fmi3::fmi3Instance,
            value_references: *const $crate::fmi3::fmi3ValueReference,
            n_value_references: usize,
            values: *const $crate::fmi3::fmi3Float64,
            n_values: usize,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3SetFloat64(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SetInt8(
            instance: $crate::fmi3::fmi3Instance,
            value_references: *const $crate::fmi3::fmi3ValueReference,
            n_value_references: usize,
            values: *const $crate::fmi3::fmi3Int8,
            n_values: usize,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3SetInt8(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SetUInt8(
            instance: $crate::fmi3::fmi3Instance,
            value_references: *const $crate::fmi3::fmi3ValueReference,
            n_value_references: usize,
            values: *const $crate::fmi3::fmi3UInt8,
            n_values: usize,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3SetUInt8(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SetInt16(
            instance: $crate::fmi3::fmi3Instance,
            value_references: *const $crate::fmi3::fmi3ValueReference,
            n_value_references: usize,
            values: *const $crate::fmi3::fmi3Int16,
            n_values: usize,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3SetInt16(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SetUInt16(
            instance: $crate::fmi3::fmi3Instance,
            value_references: *const $crate::fmi3::fmi3ValueReference,
            n_value_references: usize,
            values: *const $crate::fmi3::fmi3UInt16,
            n_values: usize,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3SetUInt16(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SetInt32(
            instance: $crate::fmi3::fmi3Instance,
            value_references: *const $crate::fmi3::fmi3ValueReference,
            n_value_references: usize,
            values: *const $crate::fmi3::fmi3Int32,
            n_values: usize,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3SetInt32(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SetUInt32(
            instance: $crate::fmi3::fmi3Instance,
            value_references: *const $crate::fmi3::fmi3ValueReference,
            n_value_references: usize,
            values: *const $crate::fmi3::fmi3UInt32,
            n_values: usize,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3SetUInt32(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SetInt64(
            instance: $crate::fmi3::fmi3Instance,
            value_references: *const $crate::fmi3::fmi3ValueReference,
            n_value_references: usize,
            values: *const $crate::fmi3::fmi3Int64,
            n_values: usize,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3SetInt64(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SetUInt64(
            instance: $crate::fmi3::fmi3Instance,
            value_references: *const $crate::fmi3::fmi3ValueReference,
            n_value_references: usize,
            values: *const $crate::fmi3::fmi3UInt64,
            n_values: usize,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3SetUInt64(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SetBoolean(
            instance: $crate::fmi3::fmi3Instance,
            value_references: *const $crate::fmi3::fmi3ValueReference,
            n_value_references: usize,
            values: *const $crate::fmi3::fmi3Boolean,
            n_values: usize,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3SetBoolean(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SetString(
            instance: $crate::fmi3::fmi3Instance,
            value_references: *const $crate::fmi3::fmi3ValueReference,
            n_value_references: usize,
            values: *const $crate::fmi3::fmi3String,
            n_values: usize,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3SetString(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                    n_values,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SetBinary(
            instance: $crate::fmi3::fmi3Instance,
            value_references: *const $crate::fmi3::fmi3ValueReference,
            n_value_references: usize,
            value_sizes: *const usize,
            values: *const $crate::fmi3::fmi3Binary,
            n_values: usize,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3SetBinary(
                    instance,
                    value_references,
                    n_value_references,
                    value_sizes,
                    values,
                    n_values,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SetClock(
            instance: $crate::fmi3::fmi3Instance,
            value_references: *const $crate::fmi3::fmi3ValueReference,
            n_value_references: usize,
            values: *const $crate::fmi3::fmi3Clock,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3SetClock(
                    instance,
                    value_references,
                    n_value_references,
                    values,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
            instance: $crate::fmi3::fmi3Instance,
            value_reference: $crate::fmi3::fmi3ValueReference,
            n_dependencies: *mut usize,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3GetNumberOfVariableDependencies(
                    instance,
                    value_reference,
                    n_dependencies,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetVariableDependencies(
            instance: $crate::fmi3::fmi3Instance,
            dependent: $crate::fmi3::fmi3ValueReference,
            element_indices_of_dependent: *mut usize,
            independents: *mut $crate::fmi3::fmi3ValueReference,
            element_indices_of_independents: *mut usize,
            dependency_kinds: *mut $crate::fmi3::fmi3DependencyKind,
            n_dependencies: usize,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3GetVariableDependencies(
                    instance,
                    dependent,
                    element_indices_of_dependent,
                    independents,
                    element_indices_of_independents,
                    dependency_kinds,
                    n_dependencies,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetFMUState(
            instance: $crate::fmi3::fmi3Instance,
            fmu_state: *mut $crate::fmi3::fmi3FMUState,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe { $crate::fmi3::functions::fmi3GetFMUState(instance, fmu_state).raw() }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SetFMUState(
            instance: $crate::fmi3::fmi3Instance,
            fmu_state: $crate::fmi3::fmi3FMUState,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe { $crate::fmi3::functions::fmi3SetFMUState(instance, fmu_state).raw() }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3FreeFMUState(
            instance: $crate::fmi3::fmi3Instance,
            fmu_state: *mut $crate::fmi3::fmi3FMUState,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe { $crate::fmi3::functions::fmi3FreeFMUState(instance, fmu_state).raw() }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
            instance: $crate::fmi3::fmi3Instance,
            fmu_state: $crate::fmi3::fmi3FMUState,
            size: *mut usize,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3SerializedFMUStateSize(instance, fmu_state, size).raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SerializeFMUState(
            instance: $crate::fmi3::fmi3Instance,
            fmu_state: $crate::fmi3::fmi3FMUState,
            serialized_state: *mut $crate::fmi3::fmi3Byte,
            size: usize,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3SerializeFMUState(
                    instance,
                    fmu_state,
                    serialized_state,
                    size,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3DeserializeFMUState(
            instance: $crate::fmi3::fmi3Instance,
            serialized_state: *const $crate::fmi3::fmi3Byte,
            size: usize,
            fmu_state: *mut $crate::fmi3::fmi3FMUState,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3DeserializeFMUState(
                    instance,
                    serialized_state,
                    size,
                    fmu_state,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
            instance: $crate::fmi3::fmi3Instance,
            unknowns: *const $crate::fmi3::fmi3ValueReference,
            n_unknowns: usize,
            knowns: *const $crate::fmi3::fmi3ValueReference,
            n_knowns: usize,
            seed: *const $crate::fmi3::fmi3Float64,
            n_seed: usize,
            sensitivity: *mut $crate::fmi3::fmi3Float64,
            n_sensitivity: usize,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3GetDirectionalDerivative(
                    instance,
                    unknowns,
                    n_unknowns,
                    knowns,
                    n_knowns,
                    seed,
                    n_seed,
                    sensitivity,
                    n_sensitivity,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetAdjointDerivative(
            instance: $crate::fmi3::fmi3Instance,
            unknowns: *const $crate::fmi3::fmi3ValueReference,
            n_unknowns: usize,
            knowns: *const $crate::fmi3::fmi3ValueReference,
            n_knowns: usize,
            seed: *const $crate::fmi3::fmi3Float64,
            n_seed: usize,
            sensitivity: *mut $crate::fmi3::fmi3Float64,
            n_sensitivity: usize,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3GetAdjointDerivative(
                    instance,
                    unknowns,
                    n_unknowns,
                    knowns,
                    n_knowns,
                    seed,
                    n_seed,
                    sensitivity,
                    n_sensitivity,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3EnterConfigurationMode(
            instance: $crate::fmi3::fmi3Instance,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe { $crate::fmi3::functions::fmi3EnterConfigurationMode(instance).raw() }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3ExitConfigurationMode(
            instance: $crate::fmi3::fmi3Instance,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe { $crate::fmi3::functions::fmi3ExitConfigurationMode(instance).raw() }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetIntervalDecimal(
            instance: $crate::fmi3::fmi3Instance,
            value_references: *const $crate::fmi3::fmi3ValueReference,
            n_value_references: usize,
            intervals: *mut $crate::fmi3::fmi3Float64,
            qualifiers: *mut $crate::fmi3::fmi3IntervalQualifier,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3GetIntervalDecimal(
                    instance,
                    value_references,
                    n_value_references,
                    intervals,
                    qualifiers,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetIntervalFraction(
            instance: $crate::fmi3::fmi3Instance,
            value_references: *const $crate::fmi3::fmi3ValueReference,
            n_value_references: usize,
            counters: *mut $crate::fmi3::fmi3UInt64,
            resolutions: *mut $crate::fmi3::fmi3UInt64,
            qualifiers: *mut $crate::fmi3::fmi3IntervalQualifier,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3GetIntervalFraction(
                    instance,
                    value_references,
                    n_value_references,
                    counters,
                    resolutions,
                    qualifiers,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetShiftDecimal(
            instance: $crate::fmi3::fmi3Instance,
            value_references: *const $crate::fmi3::fmi3ValueReference,
            n_value_references: usize,
            shifts: *mut $crate::fmi3::fmi3Float64,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3GetShiftDecimal(
                    instance,
                    value_references,
                    n_value_references,
                    shifts,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetShiftFraction(
            instance: $crate::fmi3::fmi3Instance,
            value_references: *const $crate::fmi3::fmi3ValueReference,
            n_value_references: usize,
            counters: *mut $crate::fmi3::fmi3UInt64,
            resolutions: *mut $crate::fmi3::fmi3UInt64,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3GetShiftFraction(
                    instance,
                    value_references,
                    n_value_references,
                    counters,
                    resolutions,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SetIntervalDecimal(
            instance: $crate::fmi3::fmi3Instance,
            value_references: *const $crate::fmi3::fmi3ValueReference,
            n_value_references: usize,
            intervals: *const $crate::fmi3::fmi3Float64,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3SetIntervalDecimal(
                    instance,
                    value_references,
                    n_value_references,
                    intervals,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SetIntervalFraction(
            instance: $crate::fmi3::fmi3Instance,
            value_references: *const $crate::fmi3::fmi3ValueReference,
            n_value_references: usize,
            counters: *const $crate::fmi3::fmi3UInt64,
            resolutions: *const $crate::fmi3::fmi3UInt64,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3SetIntervalFraction(
                    instance,
                    value_references,
                    n_value_references,
                    counters,
                    resolutions,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SetShiftDecimal(
            instance: $crate::fmi3::fmi3Instance,
            value_references: *const $crate::fmi3::fmi3ValueReference,
            n_value_references: usize,
            shifts: *const $crate::fmi3::fmi3Float64,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3SetShiftDecimal(
                    instance,
                    value_references,
                    n_value_references,
                    shifts,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SetShiftFraction(
            instance: $crate::fmi3::fmi3Instance,
            value_references: *const $crate::fmi3::fmi3ValueReference,
            n_value_references: usize,
            counters: *const $crate::fmi3::fmi3UInt64,
            resolutions: *const $crate::fmi3::fmi3UInt64,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3SetShiftFraction(
                    instance,
                    value_references,
                    n_value_references,
                    counters,
                    resolutions,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(
            instance: $crate::fmi3::fmi3Instance,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe { $crate::fmi3::functions::fmi3EvaluateDiscreteStates(instance).raw() }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
            instance: $crate::fmi3::fmi3Instance,
            discrete_states_need_update: *mut $crate::fmi3::fmi3Boolean,
            terminate_simulation: *mut $crate::fmi3::fmi3Boolean,
            nominals_of_continuous_states_changed: *mut $crate::fmi3::fmi3Boolean,
            values_of_continuous_states_changed: *mut $crate::fmi3::fmi3Boolean,
            next_event_time_defined: *mut $crate::fmi3::fmi3Boolean,
            next_event_time: *mut $crate::fmi3::fmi3Float64,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3UpdateDiscreteStates(
                    instance,
                    discrete_states_need_update,
                    terminate_simulation,
                    nominals_of_continuous_states_changed,
                    values_of_continuous_states_changed,
                    next_event_time_defined,
                    next_event_time,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(
            instance: $crate::fmi3::fmi3Instance,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe { $crate::fmi3::functions::fmi3EnterContinuousTimeMode(instance).raw() }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
            instance: $crate::fmi3::fmi3Instance,
            no_set_fmu_state_prior_to_current_point: $crate::fmi3::fmi3Boolean,
            enter_event_mode: *mut $crate::fmi3::fmi3Boolean,
            terminate_simulation: *mut $crate::fmi3::fmi3Boolean,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3CompletedIntegratorStep(
                    instance,
                    no_set_fmu_state_prior_to_current_point,
                    enter_event_mode,
                    terminate_simulation,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SetTime(
            instance: $crate::fmi3::fmi3Instance,
            time: $crate::fmi3::fmi3Float64,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe { $crate::fmi3::functions::fmi3SetTime(instance, time).raw() }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3SetContinuousStates(
            instance: $crate::fmi3::fmi3Instance,
            continuous_states: *const $crate::fmi3::fmi3Float64,
            n_continuous_states: usize,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3SetContinuousStates(
                    instance,
                    continuous_states,
                    n_continuous_states,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(
            instance: $crate::fmi3::fmi3Instance,
            derivatives: *mut $crate::fmi3::fmi3Float64,
            n_continuous_states: usize,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3GetContinuousStateDerivatives(
                    instance,
                    derivatives,
                    n_continuous_states,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetEventIndicators(
            instance: $crate::fmi3::fmi3Instance,
            event_indicators: *mut $crate::fmi3::fmi3Float64,
            n_event_indicators: usize,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3GetEventIndicators(
                    instance,
                    event_indicators,
                    n_event_indicators,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetContinuousStates(
            instance: $crate::fmi3::fmi3Instance,
            continuous_states: *mut $crate::fmi3::fmi3Float64,
            n_continuous_states: usize,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3GetContinuousStates(
                    instance,
                    continuous_states,
                    n_continuous_states,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(
            instance: $crate::fmi3::fmi3Instance,
            nominals: *mut $crate::fmi3::fmi3Float64,
            n_continuous_states: usize,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3GetNominalsOfContinuousStates(
                    instance,
                    nominals,
                    n_continuous_states,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(
            instance: $crate::fmi3::fmi3Instance,
            n_event_indicators: *mut usize,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3GetNumberOfEventIndicators(
                    instance,
                    n_event_indicators,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(
            instance: $crate::fmi3::fmi3Instance,
            n_continuous_states: *mut usize,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3GetNumberOfContinuousStates(
                    instance,
                    n_continuous_states,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3EnterStepMode(
            instance: $crate::fmi3::fmi3Instance,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe { $crate::fmi3::functions::fmi3EnterStepMode(instance).raw() }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3GetOutputDerivatives(
            instance: $crate::fmi3::fmi3Instance,
            value_references: *const $crate::fmi3::fmi3ValueReference,
            n_value_references: usize,
            orders: *const $crate::fmi3::fmi3Int32,
            values: *mut $crate::fmi3::fmi3Float64,
            n_values: usize,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3GetOutputDerivatives(
                    instance,
                    value_references,
                    n_value_references,
                    orders,
                    values,
                    n_values,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3DoStep(
            instance: $crate::fmi3::fmi3Instance,
            current_communication_point: $crate::fmi3::fmi3Float64,
            communication_step_size: $crate::fmi3::fmi3Float64,
            no_set_fmu_state_prior_to_current_point: $crate::fmi3::fmi3Boolean,
            event_handling_needed: *mut $crate::fmi3::fmi3Boolean,
            terminate_simulation: *mut $crate::fmi3::fmi3Boolean,
            early_return: *mut $crate::fmi3::fmi3Boolean,
            last_successful_time: *mut $crate::fmi3::fmi3Float64,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3DoStep(
                    instance,
                    current_communication_point,
                    communication_step_size,
                    no_set_fmu_state_prior_to_current_point,
                    event_handling_needed,
                    terminate_simulation,
                    early_return,
                    last_successful_time,
                )
                .raw()
            }
        }

        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3ActivateModelPartition(
            instance: $crate::fmi3::fmi3Instance,
            clock_reference: $crate::fmi3::fmi3ValueReference,
            activation_time: $crate::fmi3::fmi3Float64,
        ) -> $crate::fmi3::fmi3Status {
            // SAFETY: forwarded; the importer keeps the FMI contract.
            unsafe {
                $crate::fmi3::functions::fmi3ActivateModelPartition(
                    instance,
                    clock_reference,
                    activation_time,
                )
                .raw()
            }
        }

        /// The exported FMI 3.0 functions, as the importer's function table.
        pub fn fmi3_functions() -> $crate::fmi3::Functions {
            $crate::fmi3::Functions {
                get_version: fmi3GetVersion,
                set_debug_logging: fmi3SetDebugLogging,
                instantiate_model_exchange: fmi3InstantiateModelExchange,
                instantiate_co_simulation: fmi3InstantiateCoSimulation,
                instantiate_scheduled_execution: fmi3InstantiateScheduledExecution,
                free_instance: fmi3FreeInstance,
                enter_initialization_mode: fmi3EnterInitializationMode,
                exit_initialization_mode: fmi3ExitInitializationMode,
                enter_event_mode: fmi3EnterEventMode,
                terminate: fmi3Terminate,
                reset: fmi3Reset,
                get_float32: fmi3GetFloat32,
                get_float64: fmi3GetFloat64,
                get_int8: fmi3GetInt8,
                get_uint8: fmi3GetUInt8,
                get_int16: fmi3GetInt16,
                get_uint16: fmi3GetUInt16,
                get_int32: fmi3GetInt32,
                get_uint32: fmi3GetUInt32,
                get_int64: fmi3GetInt64,
                get_uint64: fmi3GetUInt64,
                get_boolean: fmi3GetBoolean,
                get_string: fmi3GetString,
                get_binary: fmi3GetBinary,
                get_clock: fmi3GetClock,
                set_float32: fmi3SetFloat32,
                set_float64: fmi3SetFloat64,
                set_int8: fmi3SetInt8,
                set_uint8: fmi3SetUInt8,
                set_int16: fmi3SetInt16,
                set_uint16: fmi3SetUInt16,
                set_int32: fmi3SetInt32,
                set_uint32: fmi3SetUInt32,
                set_int64: fmi3SetInt64,
                set_uint64: fmi3SetUInt64,
                set_boolean: fmi3SetBoolean,
                set_string: fmi3SetString,
                set_binary: fmi3SetBinary,
                set_clock: fmi3SetClock,
                get_number_of_variable_dependencies: fmi3GetNumberOfVariableDependencies,
                get_variable_dependencies: fmi3GetVariableDependencies,
                get_fmu_state: fmi3GetFMUState,
                set_fmu_state: fmi3SetFMUState,
                free_fmu_state: fmi3FreeFMUState,
                serialized_fmu_state_size: fmi3SerializedFMUStateSize,
                serialize_fmu_state: fmi3SerializeFMUState,
                deserialize_fmu_state: fmi3DeserializeFMUState,
                get_directional_derivative: fmi3GetDirectionalDerivative,
                get_adjoint_derivative: fmi3GetAdjointDerivative,
                enter_configuration_mode: fmi3EnterConfigurationMode,
                exit_configuration_mode: fmi3ExitConfigurationMode,
                get_interval_decimal: fmi3GetIntervalDecimal,
                get_interval_fraction: fmi3GetIntervalFraction,
                get_shift_decimal: fmi3GetShiftDecimal,
                get_shift_fraction: fmi3GetShiftFraction,
                set_interval_decimal: fmi3SetIntervalDecimal,
                set_interval_fraction: fmi3SetIntervalFraction,
                set_shift_decimal: fmi3SetShiftDecimal,
                set_shift_fraction: fmi3SetShiftFraction,
                evaluate_discrete_states: fmi3EvaluateDiscreteStates,
                update_discrete_states: fmi3UpdateDiscreteStates,
                enter_continuous_time_mode: fmi3EnterContinuousTimeMode,
                completed_integrator_step: fmi3CompletedIntegratorStep,
                set_time: fmi3SetTime,
                set_continuous_states: fmi3SetContinuousStates,
                get_continuous_state_derivatives: fmi3GetContinuousStateDerivatives,
                get_event_indicators: fmi3GetEventIndicators,
                get_continuous_states: fmi3GetContinuousStates,
                get_nominals_of_continuous_states: fmi3GetNominalsOfContinuousStates,
                get_number_of_event_indicators: fmi3GetNumberOfEventIndicators,
                get_number_of_continuous_states: fmi3GetNumberOfContinuousStates,
                enter_step_mode: fmi3EnterStepMode,
                get_output_derivatives: fmi3GetOutputDerivatives,
                do_step: fmi3DoStep,
                activate_model_partition: fmi3ActivateModelPartition,
            }
        }
    };
}
