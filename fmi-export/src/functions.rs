//! The Rust bodies of the FMI 2.0 common and Co-Simulation API, with the header's argument
//! types, each of the name of the C function [`export_fmi2!`](crate::export_fmi2) exports to
//! forward to it. Most are generated here from the rows of [`__fmi2_api!`](crate::__fmi2_api)
//! (by `__fmi2_body!` below); the few that do not run on an instance (the platform, the
//! version, fmi2Instantiate, fmi2FreeInstance) are written out. They only turn C pointers into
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
use super::boundary::{self, c_strings, panic_message, slice, slice_mut};
use super::instance::{AnyInstance, StatusOut};
use super::instantiate::{instantiate, logger_from};
use super::registry::ModelEntry;
use super::state_machine::Call;
use super::status::Status;
use super::types::*;
use super::values::GetValues;
use libc::{c_char, c_int};
use std::panic::catch_unwind;
use std::ptr;

/// What an `fmi2Component` points to: a box of a box, because a `dyn` pointer is two words
/// and `fmi2Component` is one.
type Handle = Box<dyn AnyInstance>;

/// Runs `body` on the instance behind `c` ([`boundary::with_instance`]) as `call`, which it is
/// handed too, and answers an fmi2Status.
unsafe fn with_instance(
    c: fmi2Component,
    call: Call,
    body: impl FnOnce(&mut dyn AnyInstance, Call) -> Status,
) -> Fmi2Status {
    // SAFETY: by the module contract `c` is NULL or came from fmi2Instantiate, which made it
    // with Box::into_raw of a Handle, and no other call on this instance is running.
    unsafe {
        boundary::with_instance(
            c.cast::<Handle>(),
            |i| body(i, call),
            |i, message| i.panicked(call, message),
        )
    }
    .into()
}

/// The body of one row of [`__fmi2_api!`](crate::__fmi2_api): `with` runs the row's closure
/// on the instance, `get`/`set` pass the values as the row's `GetValues`/`SetValues` kind,
/// `unsupported` answers with the reason the instance gives for the call; the other kinds are
/// written out below.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_body {
    (safe $($row:tt)*) => {};
    (plain $($row:tt)*) => {};
    (models $($row:tt)*) => {};
    (get $name:ident ($t:ty, $kind:ident) = $call:ident) => {
        $crate::__fmi2_body!(with $name(c: fmi2Component, vr: *const fmi2ValueReference,
            nvr: usize, value: *mut $t) = $call {
            |i, call| i.get_values(call, slice(vr, nvr), slice_mut(value, nvr).map(GetValues::$kind))
        });
    };
    (set $name:ident ($t:ty, $kind:ident) = $call:ident) => {
        $crate::__fmi2_body!(with $name(c: fmi2Component, vr: *const fmi2ValueReference,
            nvr: usize, value: *const $t) = $call {
            |i, call| i.set_values(call, slice(vr, nvr), slice(value, nvr).map(SetValues::$kind))
        });
    };
    (unsupported $name:ident ($($arg:ident: $ty:ty),*) = $call:ident) => {
        $crate::__fmi2_body!(with $name($($arg: $ty),*) = $call {
            |i, call| i.unsupported(call)
        });
    };
    (with $name:ident ($c:ident: $ct:ty $(, $arg:ident: $ty:ty)*) = $call:ident {
        $body:expr
    }) => {
        #[allow(unused_variables)]
        pub unsafe fn $name($c: $ct $(, $arg: $ty)*) -> Fmi2Status {
            debug_assert_eq!(Call::$call.name(), stringify!($name), "a row names its Call");
            // SAFETY: the module contract: `c` and the pointers come from a conforming master.
            unsafe { with_instance($c, Call::$call, $body) }
        }
    };
}

crate::__fmi2_api!(__fmi2_body);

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
