//! The Rust bodies of the FMI 3.0 API, with the header's argument types, each of the name
//! of the C function [`export_fmi3!`](crate::export_fmi3) exports to forward to it. Most are
//! generated here from the rows of the version's list (`fmi3_api!` of `fmi-sys`, by `body!`
//! below); the few that do not run on an instance (the version, the instantiation functions,
//! fmi3FreeInstance) are written out. As in the FMI 2.0 layer they only turn C pointers into
//! references and slices and call the instance, which checks and decides.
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

use super::instance::AnyInstance;
use super::state_machine::Call;
use super::*;
use crate::assign::SetValues;
use crate::boundary::{self, c_str, c_strings, on_instance, slice, slice_mut};
use crate::log::{LogSink, Logger};
use crate::registry::{self, ModelEntry};
use crate::status::Status;
use crate::values::GetValues;
use libc::c_char;
use std::ffi::CStr;
use std::panic::catch_unwind;
use std::path::PathBuf;
use std::ptr;
use std::rc::Rc;

/// What an `fmi3Instance` points to: a box of a box, as in the FMI 2.0 layer.
type Handle = Box<dyn AnyInstance>;

/// The body of each function of the FMI 3.0 list (`fmi3_api!`), by its C name: its
/// arguments after the instance bound to a tuple pattern and the core call on the instance
/// ([`on_instance!`]). The last two arms take every other function on an instance: a getter
/// or setter of a type this FMU has no variables of (it names the variable the master
/// meant), or a function of a capability or interface this FMU declares absent (Model
/// Exchange, Scheduled Execution, clocks, event mode, derivatives), which answers fmi3Error
/// with the reason ([`AnyInstance::refuse`]). The functions that do not act on an instance
/// are written out below; the Model Exchange and Scheduled Execution instantiations answer
/// NULL and say why.
macro_rules! body {
    (; $($field:ident: $t:ident = $name:ident $sig:tt $(-> $ret:ty)?;)*) => {
        $(body!($name $sig $(-> $ret)?);)*
    };
    (fmi3GetVersion $($written_out:tt)*) => {};
    (fmi3InstantiateCoSimulation $($written_out:tt)*) => {};
    (fmi3FreeInstance $($written_out:tt)*) => {};
    (fmi3InstantiateModelExchange $($f:tt)*) => {
        body!(@refused fmi3InstantiateModelExchange $($f)*);
    };
    (fmi3InstantiateScheduledExecution $($f:tt)*) => {
        body!(@refused fmi3InstantiateScheduledExecution $($f)*);
    };
    (fmi3SetDebugLogging $($f:tt)*) => { on_instance!(fmi3SetDebugLogging $($f)*,
        (on, n, categories) => |i, _| i.set_debug_logging(on,
            c_strings(categories, n).as_deref())); };
    // The tolerance is for the FMU's own integrator; the models step with fixed schemes.
    (fmi3EnterInitializationMode $($f:tt)*) => { on_instance!(fmi3EnterInitializationMode $($f)*,
        (_, _, start, stop_defined, stop) => |i, _| i.enter_initialization_mode(start,
            stop_defined.then_some(stop))); };
    (fmi3ExitInitializationMode $($f:tt)*) => { on_instance!(fmi3ExitInitializationMode $($f)*,
        () => |i, _| i.exit_initialization_mode()); };
    (fmi3Terminate $($f:tt)*) => {
        on_instance!(fmi3Terminate $($f)*, () => |i, _| i.terminate());
    };
    (fmi3Reset $($f:tt)*) => { on_instance!(fmi3Reset $($f)*, () => |i, _| i.reset()); };
    // The typed families of the tables' Float64, Int32, Boolean and String variables.
    (fmi3GetFloat64 $($f:tt)*) => { body!(@get fmi3GetFloat64 $($f)*, Real); };
    (fmi3GetInt32 $($f:tt)*) => { body!(@get fmi3GetInt32 $($f)*, Integer); };
    (fmi3GetBoolean $($f:tt)*) => { body!(@get fmi3GetBoolean $($f)*, Boolean); };
    (fmi3GetString $($f:tt)*) => { body!(@get fmi3GetString $($f)*, String); };
    (fmi3SetFloat64 $($f:tt)*) => { body!(@set fmi3SetFloat64 $($f)*, Real); };
    (fmi3SetInt32 $($f:tt)*) => { body!(@set fmi3SetInt32 $($f)*, Integer); };
    // Read as bytes, so that any byte the master passes is a value to check, not UB.
    (fmi3SetBoolean $($f:tt)*) => { body!(@set fmi3SetBoolean $($f)*, Boolean); };
    (fmi3SetString $($f:tt)*) => { on_instance!(fmi3SetString $($f)*, (vr, nvr, values, n) =>
        |i, call| i.set_values(call, slice(vr, nvr),
            c_strings(values, n).as_deref().map(SetValues::String))); };
    (fmi3GetNumberOfVariableDependencies $($f:tt)*) => {
        on_instance!(fmi3GetNumberOfVariableDependencies $($f)*,
            (vr, n) => |i, _| i.dependency_count(vr, n.as_mut()));
    };
    (fmi3GetVariableDependencies $($f:tt)*) => { on_instance!(fmi3GetVariableDependencies $($f)*,
        (vr, a, b, c, d, n) => |i, _| i.dependencies(vr, all_four((slice_mut(a, n),
            slice_mut(b, n), slice_mut(c, n), slice_mut(d, n)), &["elementIndicesOfDependent",
            "independents", "elementIndicesOfIndependents", "dependencyKinds"]))); };
    (fmi3GetFMUState $($f:tt)*) => { on_instance!(fmi3GetFMUState $($f)*,
        (state,) => |i, _| i.get_fmu_state(state.as_mut())); };
    (fmi3SetFMUState $($f:tt)*) => { on_instance!(fmi3SetFMUState $($f)*,
        (state,) => |i, _| i.set_fmu_state(state)); };
    (fmi3FreeFMUState $($f:tt)*) => { on_instance!(fmi3FreeFMUState $($f)*,
        (state,) => |i, _| i.free_fmu_state(state.as_mut())); };
    (fmi3SerializedFMUStateSize $($f:tt)*) => { on_instance!(fmi3SerializedFMUStateSize $($f)*,
        (state, size) => |i, _| i.serialized_fmu_state_size(state, size.as_mut())); };
    (fmi3SerializeFMUState $($f:tt)*) => { on_instance!(fmi3SerializeFMUState $($f)*,
        (state, bytes, size) => |i, _| i.serialize_fmu_state(state, slice_mut(bytes, size))); };
    (fmi3DeserializeFMUState $($f:tt)*) => { on_instance!(fmi3DeserializeFMUState $($f)*,
        (bytes, size, state) => |i, _| i.deserialize_fmu_state(slice(bytes, size),
            state.as_mut())); };
    (fmi3EnterConfigurationMode $($f:tt)*) => { on_instance!(fmi3EnterConfigurationMode $($f)*,
        () => |i, _| i.enter_configuration_mode()); };
    (fmi3ExitConfigurationMode $($f:tt)*) => { on_instance!(fmi3ExitConfigurationMode $($f)*,
        () => |i, _| i.exit_configuration_mode()); };
    (fmi3DoStep $($f:tt)*) => { on_instance!(fmi3DoStep $($f)*, (t, h, _, a, b, c, d) =>
        |i, _| i.do_step(t, h, all_four((a.as_mut(), b.as_mut(), c.as_mut(), d.as_mut()),
            &["eventHandlingNeeded", "terminateSimulation", "earlyReturn", "lastSuccessfulTime"])));
    };
    (@get $name:ident $sig:tt -> $ret:ty, $kind:ident) => { on_instance!($name $sig -> $ret,
        (vr, nvr, values, n) => |i, call| i.get_values(call, slice(vr, nvr),
            slice_mut(values, n).map(GetValues::$kind))); };
    // The cast is the identity but for Boolean, read as bytes.
    (@set $name:ident $sig:tt -> $ret:ty, $kind:ident) => { on_instance!($name $sig -> $ret,
        (vr, nvr, values, n) => |i, call| i.set_values(call, slice(vr, nvr),
            slice(values.cast(), n).map(SetValues::$kind))); };
    (@refused $name:ident ($($arg:ident: $ty:ty),*) -> $ret:ty) => {
        pub unsafe fn $name($($arg: $ty),*) -> $ret {
            let (name, _, _, _, logging_on, environment, logger, ..) = ($($arg,)*);
            // SAFETY: the module contract: the name is NULL or NUL-terminated.
            unsafe { refuse_interface(stringify!($name), name, environment, logger, logging_on) }
        }
    };
    ($name:ident ($instance:ident: $it:ty, $vr:ident: *const fmi3ValueReference, $n:ident: usize
        $(, $arg:ident: $ty:ty)*) -> $ret:ty) => {
        on_instance!($name ($instance: $it, $vr: *const fmi3ValueReference, $n: usize
            $(, $arg: $ty)*) -> $ret, (vr, n, ..) => |i, call| i.refuse(call, Some(slice(vr, n))));
    };
    ($name:ident $sig:tt -> $ret:ty) => { on_instance!($name $sig -> $ret,
        _ => |i, call| i.refuse(call, None)); };
}

fmi_sys::fmi3_api!(body);

/// Four out-arguments, or the name (`names`) of the first that is NULL.
fn all_four<A, B, C, D>(
    out: (Option<A>, Option<B>, Option<C>, Option<D>),
    names: &[&'static str; 4],
) -> Result<(A, B, C, D), &'static str> {
    match out {
        (Some(a), Some(b), Some(c), Some(d)) => Ok((a, b, c, d)),
        (None, ..) => Err(names[0]),
        (_, None, ..) => Err(names[1]),
        (_, _, None, _) => Err(names[2]),
        _ => Err(names[3]),
    }
}

pub fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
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
                status.raw(),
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
    log: Logger,
    instance_name: fmi3String,
    token: fmi3String,
    resource_path: fmi3String,
    event_mode_used: bool,
    n_required_intermediate_variables: usize,
    models: &'static [ModelEntry],
) -> fmi3Instance {
    let refuse = |message: &str| {
        log.error(&format!("fmi3InstantiateCoSimulation: {message}"));
        ptr::null_mut()
    };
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
    // SAFETY: NULL or NUL-terminated (contract), as for every string below.
    let entry = match unsafe {
        registry::pick(
            models,
            instance_name,
            ("instantiationToken", "instantiationToken"),
            token,
        )
    } {
        Ok(entry) => entry,
        Err(message) => return refuse(&message),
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
    // SAFETY (all three): the module contract: the strings are NULL or valid.
    let log = || unsafe { logger(instance_name, instance_environment, log_message, logging_on) };
    boundary::instantiating(
        "fmi3InstantiateCoSimulation",
        || unsafe {
            instantiate(
                log(),
                instance_name,
                instantiation_token,
                resource_path,
                event_mode_used,
                n_required_intermediate_variables,
                models,
            )
        },
        || Some(log()),
    )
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

pub unsafe fn fmi3FreeInstance(instance: fmi3Instance) {
    // SAFETY: the module contract: `instance` is NULL or a live instance, made from a Handle.
    unsafe { boundary::free_instance(instance.cast::<Handle>(), |i| i.may_free()) }
}
