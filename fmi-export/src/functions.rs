//! The Rust bodies of the FMI 2.0 common and Co-Simulation API, with the header's argument
//! types, each of the name of the C function [`export_fmi2!`](crate::export_fmi2) exports to
//! forward to it. Most are generated here from the rows of the version's list (`fmi2_api!`
//! of `fmi-sys`, by `body!` below); the few that do not run on an instance (the platform,
//! the version, fmi2Instantiate, fmi2FreeInstance) are written out. They only turn C pointers into
//! Rust references and slices and call the instance; all checks and decisions live in
//! `instance.rs` and its siblings.
//!
//! Shared rules: a NULL instance answers fmi2Error (there is no logger to tell); a panic is
//! caught at the boundary — unwinding into C is undefined behaviour — and answers fmi2Fatal;
//! an array that is NULL while its length is > 0 is reported by the instance, while a length
//! of 0 never touches the pointer.
//!
//! # Safety
//!
//! Every function here relies on the importer keeping the FMI contract: `c` is NULL or a
//! component returned by `fmi2Instantiate` and not yet passed to `fmi2FreeInstance`;
//! each array holds at least the number of elements passed with it; each out-pointer is NULL
//! or valid for writes; each string is NULL or NUL-terminated. No call on one instance runs
//! concurrently with another call on the same instance.
#![allow(non_snake_case, clippy::missing_safety_doc)]

use super::assign::SetValues;
use super::boundary::{self, c_strings, on_instance, slice, slice_mut};
use super::instance::{AnyInstance, StatusOut};
use super::instantiate::{instantiate, logger_from};
use super::registry::ModelEntry;
use super::state_machine::Call;
use super::status::Status;
use super::values::GetValues;
use fmi_sys::fmi2::*;
use libc::{c_char, c_int};

/// What an `fmi2Component` points to: a box of a box, because a `dyn` pointer is two words
/// and `fmi2Component` is one.
type Handle = Box<dyn AnyInstance>;

/// The body of each function of the FMI 2.0 list (`fmi2_api!`), by its C name: its
/// arguments after the instance bound to a tuple pattern and the core call on the instance
/// ([`on_instance!`]). A function of a capability this FMU declares absent (directional
/// derivatives, input interpolation, output derivatives, fmi2CancelStep: the flags say so)
/// falls to the last arm and answers fmi2Error with the instance's reason. The four that do
/// not act on an instance are written out below.
macro_rules! body {
    (; $($field:ident: $t:ident = $name:ident $sig:tt $(-> $ret:ty)?;)*) => {
        $(body!($name $sig $(-> $ret)?);)*
    };
    (fmi2GetTypesPlatform $($written_out:tt)*) => {};
    (fmi2GetVersion $($written_out:tt)*) => {};
    (fmi2Instantiate $($written_out:tt)*) => {};
    (fmi2FreeInstance $($written_out:tt)*) => {};
    (fmi2SetDebugLogging $($f:tt)*) => { on_instance!(fmi2SetDebugLogging $($f)*,
        (on, n, categories) => |i, _| i.set_debug_logging(on != fmi2False,
            c_strings(categories, n).as_deref())); };
    // The tolerance is for the FMU's own integrator; the models step with fixed schemes.
    (fmi2SetupExperiment $($f:tt)*) => { on_instance!(fmi2SetupExperiment $($f)*,
        (_, _, start, stop_defined, stop) => |i, _| i.setup_experiment(start,
            (stop_defined != fmi2False).then_some(stop))); };
    (fmi2EnterInitializationMode $($f:tt)*) => { on_instance!(fmi2EnterInitializationMode
        $($f)*, () => |i, _| i.enter_initialization_mode()); };
    (fmi2ExitInitializationMode $($f:tt)*) => { on_instance!(fmi2ExitInitializationMode
        $($f)*, () => |i, _| i.exit_initialization_mode()); };
    (fmi2Terminate $($f:tt)*) => {
        on_instance!(fmi2Terminate $($f)*, () => |i, _| i.terminate());
    };
    (fmi2Reset $($f:tt)*) => { on_instance!(fmi2Reset $($f)*, () => |i, _| i.reset()); };
    (fmi2GetReal $($f:tt)*) => { body!(@get fmi2GetReal $($f)*, Real); };
    (fmi2GetInteger $($f:tt)*) => { body!(@get fmi2GetInteger $($f)*, Integer); };
    (fmi2GetBoolean $($f:tt)*) => { body!(@get fmi2GetBoolean $($f)*, Boolean); };
    (fmi2GetString $($f:tt)*) => { body!(@get fmi2GetString $($f)*, String); };
    (fmi2SetReal $($f:tt)*) => { body!(@set fmi2SetReal $($f)*, Real); };
    (fmi2SetInteger $($f:tt)*) => { body!(@set fmi2SetInteger $($f)*, Integer); };
    (fmi2SetBoolean $($f:tt)*) => { body!(@set fmi2SetBoolean $($f)*, Boolean); };
    (fmi2SetString $($f:tt)*) => { on_instance!(fmi2SetString $($f)*, (vr, n, value) => |i, call|
        i.set_values(call, slice(vr, n), c_strings(value, n).as_deref().map(SetValues::String))); };
    (fmi2GetFMUstate $($f:tt)*) => { on_instance!(fmi2GetFMUstate $($f)*,
        (state,) => |i, _| i.get_fmu_state(state.as_mut())); };
    (fmi2SetFMUstate $($f:tt)*) => { on_instance!(fmi2SetFMUstate $($f)*,
        (state,) => |i, _| i.set_fmu_state(state)); };
    (fmi2FreeFMUstate $($f:tt)*) => { on_instance!(fmi2FreeFMUstate $($f)*,
        (state,) => |i, _| i.free_fmu_state(state.as_mut())); };
    (fmi2SerializedFMUstateSize $($f:tt)*) => { on_instance!(fmi2SerializedFMUstateSize $($f)*,
        (state, size) => |i, _| i.serialized_fmu_state_size(state, size.as_mut())); };
    (fmi2SerializeFMUstate $($f:tt)*) => { on_instance!(fmi2SerializeFMUstate $($f)*,
        (state, bytes, size) => |i, _| i.serialize_fmu_state(state,
            slice_mut(bytes.cast::<u8>(), size))); };
    (fmi2DeSerializeFMUstate $($f:tt)*) => { on_instance!(fmi2DeSerializeFMUstate $($f)*,
        (bytes, size, state) => |i, _| i.deserialize_fmu_state(slice(bytes.cast::<u8>(), size),
            state.as_mut())); };
    (fmi2DoStep $($f:tt)*) => {
        on_instance!(fmi2DoStep $($f)*, (t, h, _) => |i, _| i.do_step(t, h));
    };
    (fmi2GetStatus $($f:tt)*) => { on_instance!(fmi2GetStatus $($f)*,
        (s, value) => |i, call| i.get_status(call, s, StatusOut::Status(value.as_mut()))); };
    (fmi2GetRealStatus $($f:tt)*) => { on_instance!(fmi2GetRealStatus $($f)*,
        (s, value) => |i, call| i.get_status(call, s, StatusOut::Real(value.as_mut()))); };
    (fmi2GetIntegerStatus $($f:tt)*) => { on_instance!(fmi2GetIntegerStatus $($f)*,
        (s, _) => |i, call| i.get_status(call, s, StatusOut::Integer)); };
    (fmi2GetBooleanStatus $($f:tt)*) => { on_instance!(fmi2GetBooleanStatus $($f)*,
        (s, value) => |i, call| i.get_status(call, s, StatusOut::Boolean(value.as_mut()))); };
    (fmi2GetStringStatus $($f:tt)*) => { on_instance!(fmi2GetStringStatus $($f)*,
        (s, _) => |i, call| i.get_status(call, s, StatusOut::String)); };
    (@get $name:ident $sig:tt -> $ret:ty, $kind:ident) => { on_instance!($name $sig -> $ret,
        (vr, n, value) => |i, call| i.get_values(call, slice(vr, n),
            slice_mut(value, n).map(GetValues::$kind))); };
    (@set $name:ident $sig:tt -> $ret:ty, $kind:ident) => { on_instance!($name $sig -> $ret,
        (vr, n, value) => |i, call| i.set_values(call, slice(vr, n),
            slice(value, n).map(SetValues::$kind))); };
    ($name:ident $sig:tt -> $ret:ty) => { on_instance!($name $sig -> $ret,
        _ => |i, call| i.unsupported(call)); };
}

fmi_sys::fmi2_api!(body);

pub fn fmi2GetTypesPlatform() -> *const c_char {
    // Nothing here can panic, so there is nothing to catch.
    c"default".as_ptr()
}

pub fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

// The header's seven arguments, and the models to pick from.
#[allow(clippy::too_many_arguments)]
pub unsafe fn fmi2Instantiate(
    instanceName: fmi2String,
    fmuType: c_int,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
    models: &'static [ModelEntry],
) -> fmi2Component {
    let logging_on = loggingOn != fmi2False;
    // SAFETY (both closures): the module contract: the strings and the callback struct are
    // NULL or valid.
    boundary::instantiating(
        "fmi2Instantiate",
        || unsafe {
            instantiate(
                instanceName,
                fmuType,
                fmuGUID,
                fmuResourceLocation,
                functions,
                logging_on,
                models,
            )
        },
        || unsafe { logger_from(instanceName, functions, logging_on) },
    )
}

pub unsafe fn fmi2FreeInstance(c: fmi2Component) {
    // SAFETY: the module contract: `c` is NULL or a live instance, made from a Handle.
    unsafe { boundary::free_instance(c.cast::<Handle>(), |i| i.may_free()) }
}
