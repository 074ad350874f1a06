//! Turning the master's raw pointers into references and slices, and a caught panic into a
//! message, for both faces. Every function here is `unsafe` with the contract stated in the
//! faces' `functions` modules: the pointers come from a master that keeps the FMI conventions.

use libc::{c_char, size_t};
use std::any::Any;
use std::ffi::CStr;

pub(super) fn panic_message(payload: &(dyn Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        format!("panic: {s}")
    } else if let Some(s) = payload.downcast_ref::<String>() {
        format!("panic: {s}")
    } else {
        "panic".to_string()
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
    p: *const *const c_char,
    n: size_t,
) -> Option<Vec<Option<&'a CStr>>> {
    // SAFETY: forwarded contract: `n` string pointers, each NULL or NUL-terminated (which
    // is also what makes each `c_str` call below sound).
    unsafe { slice(p, n) }.map(|s| s.iter().map(|&p| unsafe { c_str(p) }).collect())
}
