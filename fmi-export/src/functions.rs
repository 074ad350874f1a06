//! The body of every function of the FMI 2.0 common and Co-Simulation API, with the header's
//! argument types; [`export_fmi2!`](crate::export_fmi2) exports them unmangled. They only turn
//! C pointers into Rust references and slices and call the instance; all checks and decisions
//! live in `instance.rs` and its siblings.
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
use super::boundary::{self, c_strings, panic_message, slice, slice_mut};
use super::instance::{AnyInstance, StatusOut};
use super::instantiate::{instantiate, logger_from};
use super::registry::ModelEntry;
use super::state_machine::Call;
use super::status::Status;
use super::types::*;
use super::values::GetValues;
use libc::{c_char, c_int, size_t};
use std::panic::catch_unwind;
use std::ptr;

/// What an `fmi2Component` points to: a box of a box, because a `dyn` pointer is two words
/// and `fmi2Component` is one.
type Handle = Box<dyn AnyInstance>;

/// Runs `body` on the instance behind `c` ([`boundary::with_instance`]), as an fmi2Status.
unsafe fn with_instance(
    c: fmi2Component,
    call: Call,
    body: impl FnOnce(&mut dyn AnyInstance) -> Status,
) -> Fmi2Status {
    // SAFETY: by the module contract `c` is NULL or came from fmi2Instantiate, which made it
    // with Box::into_raw of a Handle, and no other call on this instance is running.
    unsafe {
        boundary::with_instance(
            c.cast::<Handle>(),
            |i| body(i),
            |i, message| i.panicked(call, message),
        )
    }
    .into()
}

pub fn fmi2GetTypesPlatform() -> *const c_char {
    // Nothing here can panic, so there is nothing to catch.
    c"default".as_ptr()
}

pub fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

pub unsafe fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: size_t,
    categories: *const fmi2String,
) -> Fmi2Status {
    // SAFETY: the module contract: `c` and the pointers come from a conforming master.
    unsafe {
        with_instance(c, Call::SetDebugLogging, |i| {
            let names = c_strings(categories, nCategories);
            i.set_debug_logging(loggingOn != fmi2False, names.as_deref())
        })
    }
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
    // SAFETY: the module contract: the strings and the callback struct are NULL or valid.
    let outcome = catch_unwind(|| unsafe {
        instantiate(
            instanceName,
            fmuType,
            fmuGUID,
            fmuResourceLocation,
            functions,
            logging_on,
            models,
        )
    });
    match outcome {
        Ok(c) => c,
        Err(payload) => {
            let message = panic_message(payload.as_ref());
            let _ = catch_unwind(|| {
                // SAFETY: as for `instantiate` above.
                if let Some(log) = unsafe { logger_from(instanceName, functions, logging_on) } {
                    log.fatal(&format!("fmi2Instantiate: internal error: {message}"));
                }
            });
            ptr::null_mut()
        }
    }
}

pub unsafe fn fmi2FreeInstance(c: fmi2Component) {
    // SAFETY: the module contract: `c` is NULL or a live instance, made from a Handle.
    unsafe { boundary::free_instance(c.cast::<Handle>(), |i| i.may_free()) }
}

pub unsafe fn fmi2SetupExperiment(
    c: fmi2Component,
    _toleranceDefined: fmi2Boolean,
    _tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> Fmi2Status {
    // The tolerance is for the FMU's own integrator; the models step with fixed schemes.
    let stop = (stopTimeDefined != fmi2False).then_some(stopTime);
    // SAFETY: the module contract: `c` and the pointers come from a conforming master.
    unsafe {
        with_instance(c, Call::SetupExperiment, |i| {
            i.setup_experiment(startTime, stop)
        })
    }
}

pub unsafe fn fmi2EnterInitializationMode(c: fmi2Component) -> Fmi2Status {
    // SAFETY: the module contract: `c` and the pointers come from a conforming master.
    unsafe {
        with_instance(c, Call::EnterInitializationMode, |i| {
            i.enter_initialization_mode()
        })
    }
}

pub unsafe fn fmi2ExitInitializationMode(c: fmi2Component) -> Fmi2Status {
    // SAFETY: the module contract: `c` and the pointers come from a conforming master.
    unsafe {
        with_instance(c, Call::ExitInitializationMode, |i| {
            i.exit_initialization_mode()
        })
    }
}

pub unsafe fn fmi2Terminate(c: fmi2Component) -> Fmi2Status {
    // SAFETY: the module contract: `c` and the pointers come from a conforming master.
    unsafe { with_instance(c, Call::Terminate, |i| i.terminate()) }
}

pub unsafe fn fmi2Reset(c: fmi2Component) -> Fmi2Status {
    // SAFETY: the module contract: `c` and the pointers come from a conforming master.
    unsafe { with_instance(c, Call::Reset, |i| i.reset()) }
}

pub unsafe fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *mut fmi2Real,
) -> Fmi2Status {
    let call = Call::GetReal;
    // SAFETY: the module contract: `c` and the pointers come from a conforming master.
    unsafe {
        with_instance(c, call, |i| {
            i.get_values(
                call,
                slice(vr, nvr),
                slice_mut(value, nvr).map(GetValues::Real),
            )
        })
    }
}

pub unsafe fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *mut fmi2Integer,
) -> Fmi2Status {
    let call = Call::GetInteger;
    // SAFETY: the module contract: `c` and the pointers come from a conforming master.
    unsafe {
        with_instance(c, call, |i| {
            i.get_values(
                call,
                slice(vr, nvr),
                slice_mut(value, nvr).map(GetValues::Integer),
            )
        })
    }
}

pub unsafe fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *mut fmi2Boolean,
) -> Fmi2Status {
    let call = Call::GetBoolean;
    // SAFETY: the module contract: `c` and the pointers come from a conforming master.
    unsafe {
        with_instance(c, call, |i| {
            i.get_values(
                call,
                slice(vr, nvr),
                slice_mut(value, nvr).map(GetValues::Boolean),
            )
        })
    }
}

pub unsafe fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *mut fmi2String,
) -> Fmi2Status {
    let call = Call::GetString;
    // SAFETY: the module contract: `c` and the pointers come from a conforming master.
    unsafe {
        with_instance(c, call, |i| {
            i.get_values(
                call,
                slice(vr, nvr),
                slice_mut(value, nvr).map(GetValues::String),
            )
        })
    }
}

pub unsafe fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *const fmi2Real,
) -> Fmi2Status {
    let call = Call::SetReal;
    // SAFETY: the module contract: `c` and the pointers come from a conforming master.
    unsafe {
        with_instance(c, call, |i| {
            i.set_values(call, slice(vr, nvr), slice(value, nvr).map(SetValues::Real))
        })
    }
}

pub unsafe fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *const fmi2Integer,
) -> Fmi2Status {
    let call = Call::SetInteger;
    // SAFETY: the module contract: `c` and the pointers come from a conforming master.
    unsafe {
        with_instance(c, call, |i| {
            i.set_values(
                call,
                slice(vr, nvr),
                slice(value, nvr).map(SetValues::Integer),
            )
        })
    }
}

pub unsafe fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *const fmi2Boolean,
) -> Fmi2Status {
    let call = Call::SetBoolean;
    // SAFETY: the module contract: `c` and the pointers come from a conforming master.
    unsafe {
        with_instance(c, call, |i| {
            i.set_values(
                call,
                slice(vr, nvr),
                slice(value, nvr).map(SetValues::Boolean),
            )
        })
    }
}

pub unsafe fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: size_t,
    value: *const fmi2String,
) -> Fmi2Status {
    let call = Call::SetString;
    // SAFETY: the module contract: `c` and the pointers come from a conforming master.
    unsafe {
        with_instance(c, call, |i| {
            let strings = c_strings(value, nvr);
            i.set_values(
                call,
                slice(vr, nvr),
                strings.as_deref().map(SetValues::String),
            )
        })
    }
}

pub unsafe fn fmi2GetFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> Fmi2Status {
    // SAFETY: the module contract; `FMUstate` is NULL or writable.
    unsafe { with_instance(c, Call::GetFMUstate, |i| i.get_fmu_state(FMUstate.as_mut())) }
}

pub unsafe fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> Fmi2Status {
    // SAFETY: the module contract: `c` and the pointers come from a conforming master.
    unsafe { with_instance(c, Call::SetFMUstate, |i| i.set_fmu_state(FMUstate)) }
}

pub unsafe fn fmi2FreeFMUstate(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> Fmi2Status {
    // SAFETY: the module contract: `c` and the pointers come from a conforming master.
    unsafe {
        with_instance(c, Call::FreeFMUstate, |i| {
            i.free_fmu_state(FMUstate.as_mut())
        })
    }
}

pub unsafe fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut size_t,
) -> Fmi2Status {
    // SAFETY: the module contract: `c` and the pointers come from a conforming master.
    unsafe {
        with_instance(c, Call::SerializedFMUstateSize, |i| {
            i.serialized_fmu_state_size(FMUstate, size.as_mut())
        })
    }
}

pub unsafe fn fmi2SerializeFMUstate(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: size_t,
) -> Fmi2Status {
    // SAFETY: the module contract: `c` and the pointers come from a conforming master.
    unsafe {
        with_instance(c, Call::SerializeFMUstate, |i| {
            i.serialize_fmu_state(FMUstate, slice_mut(serializedState.cast::<u8>(), size))
        })
    }
}

pub unsafe fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: size_t,
    FMUstate: *mut fmi2FMUstate,
) -> Fmi2Status {
    // SAFETY: the module contract: `c` and the pointers come from a conforming master.
    unsafe {
        with_instance(c, Call::DeSerializeFMUstate, |i| {
            i.deserialize_fmu_state(slice(serializedState.cast::<u8>(), size), FMUstate.as_mut())
        })
    }
}

pub unsafe fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    _vUnknown_ref: *const fmi2ValueReference,
    _nUnknown: size_t,
    _vKnown_ref: *const fmi2ValueReference,
    _nKnown: size_t,
    _dvKnown: *const fmi2Real,
    _dvUnknown: *mut fmi2Real,
) -> Fmi2Status {
    let call = Call::GetDirectionalDerivative;
    // SAFETY: the module contract: `c` and the pointers come from a conforming master.
    unsafe { with_instance(c, call, |i| i.unsupported(call)) }
}

pub unsafe fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: size_t,
    _order: *const fmi2Integer,
    _value: *const fmi2Real,
) -> Fmi2Status {
    let call = Call::SetRealInputDerivatives;
    // SAFETY: the module contract: `c` and the pointers come from a conforming master.
    unsafe { with_instance(c, call, |i| i.unsupported(call)) }
}

pub unsafe fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: size_t,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> Fmi2Status {
    let call = Call::GetRealOutputDerivatives;
    // SAFETY: the module contract: `c` and the pointers come from a conforming master.
    unsafe { with_instance(c, call, |i| i.unsupported(call)) }
}

pub unsafe fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> Fmi2Status {
    // SAFETY: the module contract: `c` and the pointers come from a conforming master.
    unsafe {
        with_instance(c, Call::DoStep, |i| {
            i.do_step(currentCommunicationPoint, communicationStepSize)
        })
    }
}

pub unsafe fn fmi2CancelStep(c: fmi2Component) -> Fmi2Status {
    let call = Call::CancelStep;
    // SAFETY: the module contract: `c` and the pointers come from a conforming master.
    unsafe { with_instance(c, call, |i| i.unsupported(call)) }
}

/// `fmi2Status*` in C: an int-sized enum, written as the int it is.
pub unsafe fn fmi2GetStatus(c: fmi2Component, s: c_int, value: *mut c_int) -> Fmi2Status {
    let call = Call::GetStatus;
    // SAFETY: the module contract: `c` and the pointers come from a conforming master.
    unsafe {
        with_instance(c, call, |i| {
            i.get_status(call, s, StatusOut::Status(value.as_mut()))
        })
    }
}

pub unsafe fn fmi2GetRealStatus(c: fmi2Component, s: c_int, value: *mut fmi2Real) -> Fmi2Status {
    let call = Call::GetRealStatus;
    // SAFETY: the module contract: `c` and the pointers come from a conforming master.
    unsafe {
        with_instance(c, call, |i| {
            i.get_status(call, s, StatusOut::Real(value.as_mut()))
        })
    }
}

pub unsafe fn fmi2GetIntegerStatus(
    c: fmi2Component,
    s: c_int,
    _value: *mut fmi2Integer,
) -> Fmi2Status {
    let call = Call::GetIntegerStatus;
    // SAFETY: the module contract: `c` and the pointers come from a conforming master.
    unsafe { with_instance(c, call, |i| i.get_status(call, s, StatusOut::Integer)) }
}

pub unsafe fn fmi2GetBooleanStatus(
    c: fmi2Component,
    s: c_int,
    value: *mut fmi2Boolean,
) -> Fmi2Status {
    let call = Call::GetBooleanStatus;
    // SAFETY: the module contract: `c` and the pointers come from a conforming master.
    unsafe {
        with_instance(c, call, |i| {
            i.get_status(call, s, StatusOut::Boolean(value.as_mut()))
        })
    }
}

pub unsafe fn fmi2GetStringStatus(
    c: fmi2Component,
    s: c_int,
    _value: *mut fmi2String,
) -> Fmi2Status {
    let call = Call::GetStringStatus;
    // SAFETY: the module contract: `c` and the pointers come from a conforming master.
    unsafe { with_instance(c, call, |i| i.get_status(call, s, StatusOut::String)) }
}
