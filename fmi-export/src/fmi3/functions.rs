//! The body of every function of the FMI 3.0 API, with the header's argument types;
//! [`export_fmi3!`](crate::export_fmi3) exports them unmangled. As in the FMI 2.0 layer they
//! only turn C pointers into references and slices and call the instance, which checks and
//! decides.
//!
//! Shared rules: a NULL instance answers fmi3Error (there is no logger to tell); a panic is
//! caught at the boundary and answers fmi3Fatal; an array that is NULL while its length is
//! not 0 is reported by the instance, a length of 0 never touches the pointer. Functions
//! this FMU declares absent (Model Exchange, Scheduled Execution, clocks, event mode,
//! derivatives) answer fmi3Error with the reason; their instantiation functions answer NULL.
//!
//! # Safety
//!
//! Every function here relies on the importer keeping the FMI 3.0 contract: `instance` is NULL
//! or an instance returned by `fmi3InstantiateCoSimulation` and not yet freed; each array holds
//! at least the number of elements passed with it; each out-pointer is NULL or valid for
//! writes; each string is NULL or NUL-terminated; no two calls on one instance run at once.
#![allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]

use super::instance::{AnyInstance, StepOut};
use super::state_machine::Call;
use super::values::{Dependencies, Get, Set};
use super::*;
use crate::boundary::{self, c_str, c_strings, panic_message, slice, slice_mut};
use crate::log::{LogSink, Logger};
use crate::registry::{self, ModelEntry};
use crate::status::Status;
use libc::c_char;
use std::ffi::CStr;
use std::panic::catch_unwind;
use std::path::PathBuf;
use std::ptr;
use std::rc::Rc;

/// What an `fmi3Instance` points to: a box of a box, as in the FMI 2.0 layer.
type Handle = Box<dyn AnyInstance>;

/// Runs `body` on the instance behind `instance` ([`boundary::with_instance`]), as an
/// fmi3Status.
unsafe fn with_instance(
    instance: fmi3Instance,
    call: Call,
    body: impl FnOnce(&mut dyn AnyInstance) -> Status,
) -> Fmi3Status {
    // SAFETY: by the module contract `instance` is NULL or came from
    // fmi3InstantiateCoSimulation, which made it with Box::into_raw of a Handle, and no other
    // call on it is running.
    unsafe {
        boundary::with_instance(
            instance.cast::<Handle>(),
            |i| body(i),
            |i, message| i.panicked(call, message),
        )
    }
    .into()
}

pub fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

pub unsafe fn fmi3SetDebugLogging(
    instance: fmi3Instance,
    logging_on: fmi3Boolean,
    n_categories: usize,
    categories: *const fmi3String,
) -> Fmi3Status {
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe {
        with_instance(instance, Call::SetDebugLogging, |i| {
            let names = c_strings(categories, n_categories);
            i.set_debug_logging(logging_on, names.as_deref())
        })
    }
}

/// FMI 3.0's logger, with the environment it is handed back.
struct Fmi3Log {
    callback: fmi3LogMessageCallback,
    environment: fmi3InstanceEnvironment,
}

impl LogSink for Fmi3Log {
    fn emit(&self, _instance_name: &CStr, status: Status, category: &CStr, message: &CStr) {
        // SAFETY: the callback is the logger the importer gave to the instantiation function,
        // which must stay callable until fmi3FreeInstance; it is not variadic and takes the
        // text as is, and every pointer passed points to a NUL-terminated string alive for
        // the whole call.
        unsafe {
            (self.callback)(
                self.environment,
                Fmi3Status::from(status).raw(),
                category.as_ptr(),
                message.as_ptr(),
            );
        }
    }
}

/// The logger of a new instance.
unsafe fn logger(
    instance_name: fmi3String,
    environment: fmi3InstanceEnvironment,
    log_message: Option<fmi3LogMessageCallback>,
    logging_on: bool,
) -> Logger {
    // SAFETY: NULL or NUL-terminated, by the module contract.
    let name = unsafe { c_str(instance_name) }.map(|n| n.to_string_lossy().into_owned());
    let sink = log_message.map(|callback| {
        Rc::new(Fmi3Log {
            callback,
            environment,
        }) as Rc<dyn LogSink>
    });
    Logger::new(name.as_deref().unwrap_or(""), sink, logging_on)
}

unsafe fn instantiate(
    instance_name: fmi3String,
    token: fmi3String,
    resource_path: fmi3String,
    logging_on: bool,
    event_mode_used: bool,
    n_required_intermediate_variables: usize,
    log: Logger,
    models: &'static [ModelEntry],
) -> fmi3Instance {
    let refuse = |message: &str| {
        log.error(&format!("fmi3InstantiateCoSimulation: {message}"));
        ptr::null_mut()
    };
    let _ = logging_on;
    // SAFETY: NULL or NUL-terminated (contract), as for every string below.
    match unsafe { c_str(instance_name) } {
        None => return refuse("instanceName is NULL"),
        Some(n) if n.to_string_lossy().trim().is_empty() => return refuse("instanceName is empty"),
        Some(_) => {}
    }
    if event_mode_used {
        return refuse(
            "eventModeUsed = true, but this FMU has no event mode (hasEventMode = false)",
        );
    }
    if n_required_intermediate_variables > 0 {
        return refuse(
            "intermediate variables were requested, but this FMU provides no intermediate \
             updates (providesIntermediateUpdate = false)",
        );
    }
    // SAFETY: as above.
    let Some(token) = (unsafe { c_str(token) }) else {
        return refuse("instantiationToken is NULL");
    };
    let token = token.to_string_lossy();
    let Some(entry) = registry::find(models, &token) else {
        let known: Vec<String> = models
            .iter()
            .map(|m| format!("{} {}", m.identifier(), m.guid()))
            .collect();
        let known = if known.is_empty() {
            "none".to_string()
        } else {
            known.join(", ")
        };
        return refuse(&format!(
            "unknown instantiationToken {token}; the models of this binary are: {known}"
        ));
    };
    // FMI 3.0 passes the resources folder as a native path, not as a URI.
    // SAFETY: as above.
    let resources = match unsafe { c_str(resource_path) } {
        None => None,
        Some(path) => {
            let path = PathBuf::from(path.to_string_lossy().into_owned());
            if path.as_os_str().is_empty() {
                None
            } else if path.is_dir() {
                Some(path)
            } else {
                log.warning(&format!(
                    "fmi3InstantiateCoSimulation: resourcePath {} is not a folder; continuing \
                     without the resources folder",
                    path.display()
                ));
                None
            }
        }
    };
    match entry.instantiate_fmi3(log.clone(), resources) {
        Ok(instance) => Box::into_raw(Box::new(instance)).cast(),
        Err(message) => refuse(&format!("{}: {message}", entry.identifier())),
    }
}

pub unsafe fn fmi3InstantiateCoSimulation(
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    event_mode_used: fmi3Boolean,
    _early_return_allowed: fmi3Boolean,
    _required_intermediate_variables: *const fmi3ValueReference,
    n_required_intermediate_variables: usize,
    instance_environment: fmi3InstanceEnvironment,
    log_message: Option<fmi3LogMessageCallback>,
    _intermediate_update: Option<fmi3IntermediateUpdateCallback>,
    models: &'static [ModelEntry],
) -> fmi3Instance {
    let outcome = catch_unwind(|| {
        // SAFETY: the module contract: the strings are NULL or valid.
        unsafe {
            let log = logger(instance_name, instance_environment, log_message, logging_on);
            instantiate(
                instance_name,
                instantiation_token,
                resource_path,
                logging_on,
                event_mode_used,
                n_required_intermediate_variables,
                log,
                models,
            )
        }
    });
    match outcome {
        Ok(instance) => instance,
        Err(payload) => {
            let message = panic_message(payload.as_ref());
            let _ = catch_unwind(|| {
                // SAFETY: as above.
                let log =
                    unsafe { logger(instance_name, instance_environment, log_message, logging_on) };
                log.fatal(&format!(
                    "fmi3InstantiateCoSimulation: internal error: {message}"
                ));
            });
            ptr::null_mut()
        }
    }
}

/// fmi3InstantiateModelExchange and fmi3InstantiateScheduledExecution: NULL, and why.
unsafe fn refuse_interface(
    function: &str,
    instance_name: fmi3String,
    environment: fmi3InstanceEnvironment,
    log_message: Option<fmi3LogMessageCallback>,
    logging_on: bool,
) -> fmi3Instance {
    let _ = catch_unwind(|| {
        // SAFETY: the module contract: the name is NULL or NUL-terminated.
        let log = unsafe { logger(instance_name, environment, log_message, logging_on) };
        log.error(&format!(
            "{function}: this FMU implements Co-Simulation only; use fmi3InstantiateCoSimulation"
        ));
    });
    ptr::null_mut()
}

pub unsafe fn fmi3InstantiateModelExchange(
    instance_name: fmi3String,
    _instantiation_token: fmi3String,
    _resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    instance_environment: fmi3InstanceEnvironment,
    log_message: Option<fmi3LogMessageCallback>,
    _models: &'static [ModelEntry],
) -> fmi3Instance {
    // SAFETY: forwarded contract.
    unsafe {
        refuse_interface(
            "fmi3InstantiateModelExchange",
            instance_name,
            instance_environment,
            log_message,
            logging_on,
        )
    }
}

pub unsafe fn fmi3InstantiateScheduledExecution(
    instance_name: fmi3String,
    _instantiation_token: fmi3String,
    _resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    instance_environment: fmi3InstanceEnvironment,
    log_message: Option<fmi3LogMessageCallback>,
    _clock_update: Option<fmi3ClockUpdateCallback>,
    _lock_preemption: Option<fmi3LockPreemptionCallback>,
    _unlock_preemption: Option<fmi3UnlockPreemptionCallback>,
    _models: &'static [ModelEntry],
) -> fmi3Instance {
    // SAFETY: forwarded contract.
    unsafe {
        refuse_interface(
            "fmi3InstantiateScheduledExecution",
            instance_name,
            instance_environment,
            log_message,
            logging_on,
        )
    }
}

pub unsafe fn fmi3FreeInstance(instance: fmi3Instance) {
    // SAFETY: the module contract: `instance` is NULL or a live instance, made from a Handle.
    unsafe { boundary::free_instance(instance.cast::<Handle>(), |i| i.may_free()) }
}

pub unsafe fn fmi3EnterInitializationMode(
    instance: fmi3Instance,
    _tolerance_defined: fmi3Boolean,
    _tolerance: fmi3Float64,
    start_time: fmi3Float64,
    stop_time_defined: fmi3Boolean,
    stop_time: fmi3Float64,
) -> Fmi3Status {
    // The tolerance is for the FMU's own integrator; the models step with fixed schemes.
    let stop = stop_time_defined.then_some(stop_time);
    // SAFETY: the module contract.
    unsafe {
        with_instance(instance, Call::EnterInitializationMode, |i| {
            i.enter_initialization_mode(start_time, stop)
        })
    }
}

pub unsafe fn fmi3ExitInitializationMode(instance: fmi3Instance) -> Fmi3Status {
    // SAFETY: the module contract.
    unsafe {
        with_instance(instance, Call::ExitInitializationMode, |i| {
            i.exit_initialization_mode()
        })
    }
}

pub unsafe fn fmi3EnterConfigurationMode(instance: fmi3Instance) -> Fmi3Status {
    // SAFETY: the module contract.
    unsafe {
        with_instance(instance, Call::EnterConfigurationMode, |i| {
            i.enter_configuration_mode()
        })
    }
}

pub unsafe fn fmi3ExitConfigurationMode(instance: fmi3Instance) -> Fmi3Status {
    // SAFETY: the module contract.
    unsafe {
        with_instance(instance, Call::ExitConfigurationMode, |i| {
            i.exit_configuration_mode()
        })
    }
}

pub unsafe fn fmi3Terminate(instance: fmi3Instance) -> Fmi3Status {
    // SAFETY: the module contract.
    unsafe { with_instance(instance, Call::Terminate, |i| i.terminate()) }
}

pub unsafe fn fmi3Reset(instance: fmi3Instance) -> Fmi3Status {
    // SAFETY: the module contract.
    unsafe { with_instance(instance, Call::Reset, |i| i.reset()) }
}

pub unsafe fn fmi3GetFloat64(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    values: *mut fmi3Float64,
    n_values: usize,
) -> Fmi3Status {
    let call = Call::GetFloat64;
    // SAFETY: the module contract.
    unsafe {
        with_instance(instance, call, |i| {
            i.get_values(
                call,
                slice(value_references, n_value_references),
                slice_mut(values, n_values).map(Get::Float64),
            )
        })
    }
}

pub unsafe fn fmi3GetInt32(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    values: *mut fmi3Int32,
    n_values: usize,
) -> Fmi3Status {
    let call = Call::GetInt32;
    // SAFETY: the module contract.
    unsafe {
        with_instance(instance, call, |i| {
            i.get_values(
                call,
                slice(value_references, n_value_references),
                slice_mut(values, n_values).map(Get::Int32),
            )
        })
    }
}

pub unsafe fn fmi3GetBoolean(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    values: *mut fmi3Boolean,
    n_values: usize,
) -> Fmi3Status {
    let call = Call::GetBoolean;
    // SAFETY: the module contract; the FMU only writes `bool`s into the array.
    unsafe {
        with_instance(instance, call, |i| {
            i.get_values(
                call,
                slice(value_references, n_value_references),
                slice_mut(values, n_values).map(Get::Boolean),
            )
        })
    }
}

pub unsafe fn fmi3GetString(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    values: *mut fmi3String,
    n_values: usize,
) -> Fmi3Status {
    let call = Call::GetString;
    // SAFETY: the module contract.
    unsafe {
        with_instance(instance, call, |i| {
            i.get_values(
                call,
                slice(value_references, n_value_references),
                slice_mut(values, n_values).map(Get::String),
            )
        })
    }
}

pub unsafe fn fmi3SetFloat64(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    values: *const fmi3Float64,
    n_values: usize,
) -> Fmi3Status {
    let call = Call::SetFloat64;
    // SAFETY: the module contract.
    unsafe {
        with_instance(instance, call, |i| {
            i.set_values(
                call,
                slice(value_references, n_value_references),
                slice(values, n_values).map(Set::Float64),
            )
        })
    }
}

pub unsafe fn fmi3SetInt32(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    values: *const fmi3Int32,
    n_values: usize,
) -> Fmi3Status {
    let call = Call::SetInt32;
    // SAFETY: the module contract.
    unsafe {
        with_instance(instance, call, |i| {
            i.set_values(
                call,
                slice(value_references, n_value_references),
                slice(values, n_values).map(Set::Int32),
            )
        })
    }
}

pub unsafe fn fmi3SetBoolean(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    values: *const fmi3Boolean,
    n_values: usize,
) -> Fmi3Status {
    let call = Call::SetBoolean;
    // SAFETY: the module contract; read as bytes, so any byte is a value.
    unsafe {
        with_instance(instance, call, |i| {
            i.set_values(
                call,
                slice(value_references, n_value_references),
                slice(values.cast::<u8>(), n_values).map(Set::Boolean),
            )
        })
    }
}

pub unsafe fn fmi3SetString(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    values: *const fmi3String,
    n_values: usize,
) -> Fmi3Status {
    let call = Call::SetString;
    // SAFETY: the module contract.
    unsafe {
        with_instance(instance, call, |i| {
            let strings = c_strings(values, n_values);
            i.set_values(
                call,
                slice(value_references, n_value_references),
                strings.as_deref().map(Set::String),
            )
        })
    }
}

pub unsafe fn fmi3GetNumberOfVariableDependencies(
    instance: fmi3Instance,
    value_reference: fmi3ValueReference,
    n_dependencies: *mut usize,
) -> Fmi3Status {
    // SAFETY: the module contract.
    unsafe {
        with_instance(instance, Call::GetNumberOfVariableDependencies, |i| {
            i.dependency_count(value_reference, n_dependencies.as_mut())
        })
    }
}

pub unsafe fn fmi3GetVariableDependencies(
    instance: fmi3Instance,
    dependent: fmi3ValueReference,
    element_indices_of_dependent: *mut usize,
    independents: *mut fmi3ValueReference,
    element_indices_of_independents: *mut usize,
    dependency_kinds: *mut fmi3DependencyKind,
    n_dependencies: usize,
) -> Fmi3Status {
    // SAFETY: the module contract.
    unsafe {
        with_instance(instance, Call::GetVariableDependencies, |i| {
            let n = n_dependencies;
            let out = match (
                slice_mut(element_indices_of_dependent, n),
                slice_mut(independents, n),
                slice_mut(element_indices_of_independents, n),
                slice_mut(dependency_kinds, n),
            ) {
                (None, ..) => Err("elementIndicesOfDependent"),
                (_, None, ..) => Err("independents"),
                (_, _, None, _) => Err("elementIndicesOfIndependents"),
                (_, _, _, None) => Err("dependencyKinds"),
                (Some(a), Some(b), Some(c), Some(d)) => Ok(Dependencies {
                    element_indices_of_dependent: a,
                    independents: b,
                    element_indices_of_independents: c,
                    kinds: d,
                }),
            };
            i.dependencies(dependent, out)
        })
    }
}

pub unsafe fn fmi3GetFMUState(instance: fmi3Instance, fmu_state: *mut fmi3FMUState) -> Fmi3Status {
    // SAFETY: the module contract; `fmu_state` is NULL or writable.
    unsafe {
        with_instance(instance, Call::GetFMUState, |i| {
            i.get_fmu_state(fmu_state.as_mut())
        })
    }
}

pub unsafe fn fmi3SetFMUState(instance: fmi3Instance, fmu_state: fmi3FMUState) -> Fmi3Status {
    // SAFETY: the module contract.
    unsafe { with_instance(instance, Call::SetFMUState, |i| i.set_fmu_state(fmu_state)) }
}

pub unsafe fn fmi3FreeFMUState(instance: fmi3Instance, fmu_state: *mut fmi3FMUState) -> Fmi3Status {
    // SAFETY: the module contract.
    unsafe {
        with_instance(instance, Call::FreeFMUState, |i| {
            i.free_fmu_state(fmu_state.as_mut())
        })
    }
}

pub unsafe fn fmi3SerializedFMUStateSize(
    instance: fmi3Instance,
    fmu_state: fmi3FMUState,
    size: *mut usize,
) -> Fmi3Status {
    // SAFETY: the module contract.
    unsafe {
        with_instance(instance, Call::SerializedFMUStateSize, |i| {
            i.serialized_fmu_state_size(fmu_state, size.as_mut())
        })
    }
}

pub unsafe fn fmi3SerializeFMUState(
    instance: fmi3Instance,
    fmu_state: fmi3FMUState,
    serialized_state: *mut fmi3Byte,
    size: usize,
) -> Fmi3Status {
    // SAFETY: the module contract.
    unsafe {
        with_instance(instance, Call::SerializeFMUState, |i| {
            i.serialize_fmu_state(fmu_state, slice_mut(serialized_state, size))
        })
    }
}

pub unsafe fn fmi3DeserializeFMUState(
    instance: fmi3Instance,
    serialized_state: *const fmi3Byte,
    size: usize,
    fmu_state: *mut fmi3FMUState,
) -> Fmi3Status {
    // SAFETY: the module contract.
    unsafe {
        with_instance(instance, Call::DeserializeFMUState, |i| {
            i.deserialize_fmu_state(slice(serialized_state, size), fmu_state.as_mut())
        })
    }
}

pub unsafe fn fmi3DoStep(
    instance: fmi3Instance,
    current_communication_point: fmi3Float64,
    communication_step_size: fmi3Float64,
    _no_set_fmu_state_prior_to_current_point: fmi3Boolean,
    event_handling_needed: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    early_return: *mut fmi3Boolean,
    last_successful_time: *mut fmi3Float64,
) -> Fmi3Status {
    // SAFETY: the module contract: each out-pointer is NULL or writable.
    unsafe {
        with_instance(instance, Call::DoStep, |i| {
            let out = match (
                event_handling_needed.as_mut(),
                terminate_simulation.as_mut(),
                early_return.as_mut(),
                last_successful_time.as_mut(),
            ) {
                (None, ..) => Err("eventHandlingNeeded"),
                (_, None, ..) => Err("terminateSimulation"),
                (_, _, None, _) => Err("earlyReturn"),
                (_, _, _, None) => Err("lastSuccessfulTime"),
                (Some(a), Some(b), Some(c), Some(d)) => Ok(StepOut {
                    event_handling_needed: a,
                    terminate_simulation: b,
                    early_return: c,
                    last_successful_time: d,
                }),
            };
            i.do_step(current_communication_point, communication_step_size, out)
        })
    }
}

pub unsafe fn fmi3EnterEventMode(instance: fmi3Instance) -> Fmi3Status {
    let call = Call::EnterEventMode;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe { with_instance(instance, call, |i| i.unsupported(call)) }
}

pub unsafe fn fmi3GetFloat32(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    _values: *mut fmi3Float32,
    _n_values: usize,
) -> Fmi3Status {
    let call = Call::GetFloat32;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe {
        with_instance(instance, call, |i| {
            i.other_type(call, "Float32", slice(value_references, n_value_references))
        })
    }
}

pub unsafe fn fmi3GetInt8(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    _values: *mut fmi3Int8,
    _n_values: usize,
) -> Fmi3Status {
    let call = Call::GetInt8;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe {
        with_instance(instance, call, |i| {
            i.other_type(call, "Int8", slice(value_references, n_value_references))
        })
    }
}

pub unsafe fn fmi3GetUInt8(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    _values: *mut fmi3UInt8,
    _n_values: usize,
) -> Fmi3Status {
    let call = Call::GetUInt8;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe {
        with_instance(instance, call, |i| {
            i.other_type(call, "UInt8", slice(value_references, n_value_references))
        })
    }
}

pub unsafe fn fmi3GetInt16(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    _values: *mut fmi3Int16,
    _n_values: usize,
) -> Fmi3Status {
    let call = Call::GetInt16;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe {
        with_instance(instance, call, |i| {
            i.other_type(call, "Int16", slice(value_references, n_value_references))
        })
    }
}

pub unsafe fn fmi3GetUInt16(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    _values: *mut fmi3UInt16,
    _n_values: usize,
) -> Fmi3Status {
    let call = Call::GetUInt16;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe {
        with_instance(instance, call, |i| {
            i.other_type(call, "UInt16", slice(value_references, n_value_references))
        })
    }
}

pub unsafe fn fmi3GetUInt32(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    _values: *mut fmi3UInt32,
    _n_values: usize,
) -> Fmi3Status {
    let call = Call::GetUInt32;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe {
        with_instance(instance, call, |i| {
            i.other_type(call, "UInt32", slice(value_references, n_value_references))
        })
    }
}

pub unsafe fn fmi3GetInt64(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    _values: *mut fmi3Int64,
    _n_values: usize,
) -> Fmi3Status {
    let call = Call::GetInt64;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe {
        with_instance(instance, call, |i| {
            i.other_type(call, "Int64", slice(value_references, n_value_references))
        })
    }
}

pub unsafe fn fmi3GetUInt64(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    _values: *mut fmi3UInt64,
    _n_values: usize,
) -> Fmi3Status {
    let call = Call::GetUInt64;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe {
        with_instance(instance, call, |i| {
            i.other_type(call, "UInt64", slice(value_references, n_value_references))
        })
    }
}

pub unsafe fn fmi3GetBinary(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    _value_sizes: *mut usize,
    _values: *mut fmi3Binary,
    _n_values: usize,
) -> Fmi3Status {
    let call = Call::GetBinary;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe {
        with_instance(instance, call, |i| {
            i.other_type(call, "Binary", slice(value_references, n_value_references))
        })
    }
}

pub unsafe fn fmi3GetClock(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    _values: *mut fmi3Clock,
) -> Fmi3Status {
    let call = Call::GetClock;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe {
        with_instance(instance, call, |i| {
            i.other_type(call, "Clock", slice(value_references, n_value_references))
        })
    }
}

pub unsafe fn fmi3SetFloat32(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    _values: *const fmi3Float32,
    _n_values: usize,
) -> Fmi3Status {
    let call = Call::SetFloat32;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe {
        with_instance(instance, call, |i| {
            i.other_type(call, "Float32", slice(value_references, n_value_references))
        })
    }
}

pub unsafe fn fmi3SetInt8(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    _values: *const fmi3Int8,
    _n_values: usize,
) -> Fmi3Status {
    let call = Call::SetInt8;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe {
        with_instance(instance, call, |i| {
            i.other_type(call, "Int8", slice(value_references, n_value_references))
        })
    }
}

pub unsafe fn fmi3SetUInt8(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    _values: *const fmi3UInt8,
    _n_values: usize,
) -> Fmi3Status {
    let call = Call::SetUInt8;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe {
        with_instance(instance, call, |i| {
            i.other_type(call, "UInt8", slice(value_references, n_value_references))
        })
    }
}

pub unsafe fn fmi3SetInt16(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    _values: *const fmi3Int16,
    _n_values: usize,
) -> Fmi3Status {
    let call = Call::SetInt16;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe {
        with_instance(instance, call, |i| {
            i.other_type(call, "Int16", slice(value_references, n_value_references))
        })
    }
}

pub unsafe fn fmi3SetUInt16(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    _values: *const fmi3UInt16,
    _n_values: usize,
) -> Fmi3Status {
    let call = Call::SetUInt16;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe {
        with_instance(instance, call, |i| {
            i.other_type(call, "UInt16", slice(value_references, n_value_references))
        })
    }
}

pub unsafe fn fmi3SetUInt32(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    _values: *const fmi3UInt32,
    _n_values: usize,
) -> Fmi3Status {
    let call = Call::SetUInt32;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe {
        with_instance(instance, call, |i| {
            i.other_type(call, "UInt32", slice(value_references, n_value_references))
        })
    }
}

pub unsafe fn fmi3SetInt64(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    _values: *const fmi3Int64,
    _n_values: usize,
) -> Fmi3Status {
    let call = Call::SetInt64;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe {
        with_instance(instance, call, |i| {
            i.other_type(call, "Int64", slice(value_references, n_value_references))
        })
    }
}

pub unsafe fn fmi3SetUInt64(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    _values: *const fmi3UInt64,
    _n_values: usize,
) -> Fmi3Status {
    let call = Call::SetUInt64;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe {
        with_instance(instance, call, |i| {
            i.other_type(call, "UInt64", slice(value_references, n_value_references))
        })
    }
}

pub unsafe fn fmi3SetBinary(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    _value_sizes: *const usize,
    _values: *const fmi3Binary,
    _n_values: usize,
) -> Fmi3Status {
    let call = Call::SetBinary;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe {
        with_instance(instance, call, |i| {
            i.other_type(call, "Binary", slice(value_references, n_value_references))
        })
    }
}

pub unsafe fn fmi3SetClock(
    instance: fmi3Instance,
    value_references: *const fmi3ValueReference,
    n_value_references: usize,
    _values: *const fmi3Clock,
) -> Fmi3Status {
    let call = Call::SetClock;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe {
        with_instance(instance, call, |i| {
            i.other_type(call, "Clock", slice(value_references, n_value_references))
        })
    }
}

pub unsafe fn fmi3GetDirectionalDerivative(
    instance: fmi3Instance,
    _unknowns: *const fmi3ValueReference,
    _n_unknowns: usize,
    _knowns: *const fmi3ValueReference,
    _n_knowns: usize,
    _seed: *const fmi3Float64,
    _n_seed: usize,
    _sensitivity: *mut fmi3Float64,
    _n_sensitivity: usize,
) -> Fmi3Status {
    let call = Call::GetDirectionalDerivative;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe { with_instance(instance, call, |i| i.unsupported(call)) }
}

pub unsafe fn fmi3GetAdjointDerivative(
    instance: fmi3Instance,
    _unknowns: *const fmi3ValueReference,
    _n_unknowns: usize,
    _knowns: *const fmi3ValueReference,
    _n_knowns: usize,
    _seed: *const fmi3Float64,
    _n_seed: usize,
    _sensitivity: *mut fmi3Float64,
    _n_sensitivity: usize,
) -> Fmi3Status {
    let call = Call::GetAdjointDerivative;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe { with_instance(instance, call, |i| i.unsupported(call)) }
}

pub unsafe fn fmi3GetIntervalDecimal(
    instance: fmi3Instance,
    _value_references: *const fmi3ValueReference,
    _n_value_references: usize,
    _intervals: *mut fmi3Float64,
    _qualifiers: *mut fmi3IntervalQualifier,
) -> Fmi3Status {
    let call = Call::GetIntervalDecimal;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe { with_instance(instance, call, |i| i.unsupported(call)) }
}

pub unsafe fn fmi3GetIntervalFraction(
    instance: fmi3Instance,
    _value_references: *const fmi3ValueReference,
    _n_value_references: usize,
    _counters: *mut fmi3UInt64,
    _resolutions: *mut fmi3UInt64,
    _qualifiers: *mut fmi3IntervalQualifier,
) -> Fmi3Status {
    let call = Call::GetIntervalFraction;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe { with_instance(instance, call, |i| i.unsupported(call)) }
}

pub unsafe fn fmi3GetShiftDecimal(
    instance: fmi3Instance,
    _value_references: *const fmi3ValueReference,
    _n_value_references: usize,
    _shifts: *mut fmi3Float64,
) -> Fmi3Status {
    let call = Call::GetShiftDecimal;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe { with_instance(instance, call, |i| i.unsupported(call)) }
}

pub unsafe fn fmi3GetShiftFraction(
    instance: fmi3Instance,
    _value_references: *const fmi3ValueReference,
    _n_value_references: usize,
    _counters: *mut fmi3UInt64,
    _resolutions: *mut fmi3UInt64,
) -> Fmi3Status {
    let call = Call::GetShiftFraction;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe { with_instance(instance, call, |i| i.unsupported(call)) }
}

pub unsafe fn fmi3SetIntervalDecimal(
    instance: fmi3Instance,
    _value_references: *const fmi3ValueReference,
    _n_value_references: usize,
    _intervals: *const fmi3Float64,
) -> Fmi3Status {
    let call = Call::SetIntervalDecimal;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe { with_instance(instance, call, |i| i.unsupported(call)) }
}

pub unsafe fn fmi3SetIntervalFraction(
    instance: fmi3Instance,
    _value_references: *const fmi3ValueReference,
    _n_value_references: usize,
    _counters: *const fmi3UInt64,
    _resolutions: *const fmi3UInt64,
) -> Fmi3Status {
    let call = Call::SetIntervalFraction;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe { with_instance(instance, call, |i| i.unsupported(call)) }
}

pub unsafe fn fmi3SetShiftDecimal(
    instance: fmi3Instance,
    _value_references: *const fmi3ValueReference,
    _n_value_references: usize,
    _shifts: *const fmi3Float64,
) -> Fmi3Status {
    let call = Call::SetShiftDecimal;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe { with_instance(instance, call, |i| i.unsupported(call)) }
}

pub unsafe fn fmi3SetShiftFraction(
    instance: fmi3Instance,
    _value_references: *const fmi3ValueReference,
    _n_value_references: usize,
    _counters: *const fmi3UInt64,
    _resolutions: *const fmi3UInt64,
) -> Fmi3Status {
    let call = Call::SetShiftFraction;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe { with_instance(instance, call, |i| i.unsupported(call)) }
}

pub unsafe fn fmi3EvaluateDiscreteStates(instance: fmi3Instance) -> Fmi3Status {
    let call = Call::EvaluateDiscreteStates;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe { with_instance(instance, call, |i| i.unsupported(call)) }
}

pub unsafe fn fmi3UpdateDiscreteStates(
    instance: fmi3Instance,
    _discrete_states_need_update: *mut fmi3Boolean,
    _terminate_simulation: *mut fmi3Boolean,
    _nominals_of_continuous_states_changed: *mut fmi3Boolean,
    _values_of_continuous_states_changed: *mut fmi3Boolean,
    _next_event_time_defined: *mut fmi3Boolean,
    _next_event_time: *mut fmi3Float64,
) -> Fmi3Status {
    let call = Call::UpdateDiscreteStates;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe { with_instance(instance, call, |i| i.unsupported(call)) }
}

pub unsafe fn fmi3EnterContinuousTimeMode(instance: fmi3Instance) -> Fmi3Status {
    let call = Call::EnterContinuousTimeMode;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe { with_instance(instance, call, |i| i.unsupported(call)) }
}

pub unsafe fn fmi3CompletedIntegratorStep(
    instance: fmi3Instance,
    _no_set_fmu_state_prior_to_current_point: fmi3Boolean,
    _enter_event_mode: *mut fmi3Boolean,
    _terminate_simulation: *mut fmi3Boolean,
) -> Fmi3Status {
    let call = Call::CompletedIntegratorStep;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe { with_instance(instance, call, |i| i.unsupported(call)) }
}

pub unsafe fn fmi3SetTime(instance: fmi3Instance, _time: fmi3Float64) -> Fmi3Status {
    let call = Call::SetTime;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe { with_instance(instance, call, |i| i.unsupported(call)) }
}

pub unsafe fn fmi3SetContinuousStates(
    instance: fmi3Instance,
    _continuous_states: *const fmi3Float64,
    _n_continuous_states: usize,
) -> Fmi3Status {
    let call = Call::SetContinuousStates;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe { with_instance(instance, call, |i| i.unsupported(call)) }
}

pub unsafe fn fmi3GetContinuousStateDerivatives(
    instance: fmi3Instance,
    _derivatives: *mut fmi3Float64,
    _n_continuous_states: usize,
) -> Fmi3Status {
    let call = Call::GetContinuousStateDerivatives;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe { with_instance(instance, call, |i| i.unsupported(call)) }
}

pub unsafe fn fmi3GetEventIndicators(
    instance: fmi3Instance,
    _event_indicators: *mut fmi3Float64,
    _n_event_indicators: usize,
) -> Fmi3Status {
    let call = Call::GetEventIndicators;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe { with_instance(instance, call, |i| i.unsupported(call)) }
}

pub unsafe fn fmi3GetContinuousStates(
    instance: fmi3Instance,
    _continuous_states: *mut fmi3Float64,
    _n_continuous_states: usize,
) -> Fmi3Status {
    let call = Call::GetContinuousStates;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe { with_instance(instance, call, |i| i.unsupported(call)) }
}

pub unsafe fn fmi3GetNominalsOfContinuousStates(
    instance: fmi3Instance,
    _nominals: *mut fmi3Float64,
    _n_continuous_states: usize,
) -> Fmi3Status {
    let call = Call::GetNominalsOfContinuousStates;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe { with_instance(instance, call, |i| i.unsupported(call)) }
}

pub unsafe fn fmi3GetNumberOfEventIndicators(
    instance: fmi3Instance,
    _n_event_indicators: *mut usize,
) -> Fmi3Status {
    let call = Call::GetNumberOfEventIndicators;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe { with_instance(instance, call, |i| i.unsupported(call)) }
}

pub unsafe fn fmi3GetNumberOfContinuousStates(
    instance: fmi3Instance,
    _n_continuous_states: *mut usize,
) -> Fmi3Status {
    let call = Call::GetNumberOfContinuousStates;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe { with_instance(instance, call, |i| i.unsupported(call)) }
}

pub unsafe fn fmi3EnterStepMode(instance: fmi3Instance) -> Fmi3Status {
    let call = Call::EnterStepMode;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe { with_instance(instance, call, |i| i.unsupported(call)) }
}

pub unsafe fn fmi3GetOutputDerivatives(
    instance: fmi3Instance,
    _value_references: *const fmi3ValueReference,
    _n_value_references: usize,
    _orders: *const fmi3Int32,
    _values: *mut fmi3Float64,
    _n_values: usize,
) -> Fmi3Status {
    let call = Call::GetOutputDerivatives;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe { with_instance(instance, call, |i| i.unsupported(call)) }
}

pub unsafe fn fmi3ActivateModelPartition(
    instance: fmi3Instance,
    _clock_reference: fmi3ValueReference,
    _activation_time: fmi3Float64,
) -> Fmi3Status {
    let call = Call::ActivateModelPartition;
    // SAFETY: the module contract: the instance and the pointers come from a conforming master.
    unsafe { with_instance(instance, call, |i| i.unsupported(call)) }
}
