//! Turning the master's raw pointers into references and slices, and keeping panics from
//! unwinding into C. Every function here is `unsafe` with the contract stated in the
//! `functions` module: the pointers come from a master that keeps the FMI 2.0 conventions.

use super::instance::AnyInstance;
use super::state::Call;
use super::types::{fmi2Component, fmi2String, Fmi2Status};
use libc::{c_char, size_t};
use std::any::Any;
use std::ffi::CStr;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// What an `fmi2Component` points to: a box of a box, because a `dyn` pointer is two words
/// and `fmi2Component` is one.
pub(super) type Handle = Box<dyn AnyInstance>;

pub(super) fn panic_message(payload: &(dyn Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        format!("panic: {s}")
    } else if let Some(s) = payload.downcast_ref::<String>() {
        format!("panic: {s}")
    } else {
        "panic".to_string()
    }
}

/// Runs `body` on the instance behind `c`.
pub(super) unsafe fn with_instance(
    c: fmi2Component,
    call: Call,
    body: impl FnOnce(&mut dyn AnyInstance) -> Fmi2Status,
) -> Fmi2Status {
    if c.is_null() {
        return Fmi2Status::Error;
    }
    let handle = c.cast::<Handle>();
    // SAFETY: by the module contract `c` came from fmi2Instantiate, which made it with
    // Box::into_raw of a Handle, and no other call on this instance is running.
    let outcome = catch_unwind(AssertUnwindSafe(|| body(unsafe { &mut **handle })));
    match outcome {
        Ok(status) => status,
        Err(payload) => {
            let message = panic_message(payload.as_ref());
            // SAFETY: as above; the borrow inside the closure ended with the unwind.
            let _ = catch_unwind(AssertUnwindSafe(|| unsafe {
                (**handle).panicked(call, &message)
            }));
            Fmi2Status::Fatal
        }
    }
}

/// The `n` elements at `ptr`: `Some(&[])` for `n == 0` whatever `ptr` is, `None` for NULL.
pub(super) unsafe fn slice<'a, T>(ptr: *const T, n: size_t) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if ptr.is_null() {
        None
    } else {
        // SAFETY: non-NULL and, by the module contract, `n` initialized elements.
        Some(unsafe { std::slice::from_raw_parts(ptr, n) })
    }
}

pub(super) unsafe fn slice_mut<'a, T>(ptr: *mut T, n: size_t) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if ptr.is_null() {
        None
    } else {
        // SAFETY: non-NULL and, by the module contract, writable for `n` elements that
        // nothing else accesses during the call.
        Some(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
    }
}

pub(super) unsafe fn c_str<'a>(p: *const c_char) -> Option<&'a CStr> {
    // SAFETY: NULL is checked; otherwise NUL-terminated by the module contract.
    (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) })
}

pub(super) unsafe fn c_strings<'a>(
    p: *const fmi2String,
    n: size_t,
) -> Option<Vec<Option<&'a CStr>>> {
    // SAFETY: forwarded contract: `n` string pointers, each NULL or NUL-terminated (which
    // is also what makes each `c_str` call below sound).
    unsafe { slice(p, n) }.map(|s| s.iter().map(|&p| unsafe { c_str(p) }).collect())
}
