//! What both faces do at the C boundary: run a call on the instance behind the master's
//! handle (and free it) with every panic caught, and turn the master's raw pointers into
//! references and slices. Every function here is `unsafe` with the contract stated in the
//! faces' `functions` modules: the pointers come from a master that keeps the FMI conventions.

use crate::log::Logger;
use crate::status::Status;
use libc::{c_char, size_t};
use std::any::Any;
use std::ffi::CStr;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Runs `body` on the instance behind `handle`, for either face: a NULL handle answers
/// `Error` (there is no logger to tell), and a panic, which must not unwind into C, answers
/// `Fatal` after `panicked` has told the instance (itself caught: a second panic is dropped).
/// Each face passes its own instance type and turns the status into its C one.
///
/// # Safety
///
/// `handle` is NULL or was made by `Box::into_raw` of a `Box<I>` that is still alive, and no
/// other call on that instance is running.
pub(super) unsafe fn with_instance<I: ?Sized>(
    handle: *mut Box<I>,
    body: impl FnOnce(&mut I) -> Status,
    panicked: impl FnOnce(&mut I, &str),
) -> Status {
    if handle.is_null() {
        return Status::Error;
    }
    // SAFETY: by this function's contract.
    let outcome = catch_unwind(AssertUnwindSafe(|| body(unsafe { &mut **handle })));
    match outcome {
        Ok(status) => status,
        Err(payload) => {
            let message = panic_message(payload.as_ref());
            // SAFETY: as above; the borrow inside the closure ended with the unwind.
            let _ = catch_unwind(AssertUnwindSafe(|| {
                panicked(unsafe { &mut **handle }, &message)
            }));
            Status::Fatal
        }
    }
}

pub(super) fn panic_message(payload: &(dyn Any + Send)) -> String {
    let text = (payload.downcast_ref::<&str>().copied())
        .or_else(|| payload.downcast_ref::<String>().map(String::as_str));
    text.map_or("panic".to_string(), |s| format!("panic: {s}"))
}

/// Runs an instantiation function's `body` with every panic caught, for either face: a panic
/// answers NULL and is logged as Fatal to the logger `log` makes, if it makes one (itself
/// caught: a second panic is dropped).
pub(super) fn instantiating<T>(
    function: &str,
    body: impl FnOnce() -> *mut T,
    log: impl FnOnce() -> Option<Logger>,
) -> *mut T {
    match catch_unwind(AssertUnwindSafe(body)) {
        Ok(instance) => instance,
        Err(payload) => {
            let message = panic_message(payload.as_ref());
            let _ = catch_unwind(AssertUnwindSafe(|| {
                if let Some(log) = log() {
                    log.fatal(&format!("{function}: internal error: {message}"));
                }
            }));
            std::ptr::null_mut()
        }
    }
}

/// Frees the instance behind `handle` if `may_free` allows it (the state machine's say), for
/// either face; NULL is a no-op and a panic is caught, since the call has no status to answer.
///
/// # Safety
///
/// As for [`with_instance`]; after a successful free nothing may use `handle` again.
pub(super) unsafe fn free_instance<I: ?Sized>(
    handle: *mut Box<I>,
    may_free: impl FnOnce(&mut I) -> bool,
) {
    if handle.is_null() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: a live instance (contract); after a successful state check it is turned
        // back into the Box it was made from, exactly once.
        if may_free(unsafe { &mut **handle }) {
            // SAFETY: see above; nothing uses `handle` after this.
            drop(unsafe { Box::from_raw(handle) });
        }
    }));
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

/// One body generated from a version's list of functions: `$name` with the list's arguments,
/// the instance first. The other arguments are bound to `$args` (a tuple pattern, in the
/// list's order) and `$body` runs on the instance ([`with_instance`]) as the call of the
/// function's C name (the invoking face's `Call`, and its `Handle`, what the instance pointer
/// points to); the exported function turns the status into the C value ([`ToC`]).
macro_rules! on_instance {
    ($name:ident ($instance:ident: $it:ty $(, $arg:ident: $ty:ty)*) -> $ret:ty,
        $args:pat => |$i:ident, $call:tt| $body:expr) => {
        pub unsafe fn $name($instance: $it $(, $arg: $ty)*) -> Status {
            const CALL: Call = Call::named(stringify!($name));
            let $args = ($($arg,)*);
            // SAFETY: the module contract: the instance is NULL or was made by the face's
            // instantiation function with Box::into_raw of a Handle, no other call on it is
            // running, and the pointers come from a conforming master.
            unsafe {
                $crate::boundary::with_instance(
                    $instance.cast::<Handle>(),
                    |$i| {
                        let $call = CALL;
                        $body
                    },
                    |i, message| i.panicked(CALL, message),
                )
            }
        }
    };
}
pub(crate) use on_instance;

/// What a body answers, as its exported function answers it: a status enum as its C value,
/// everything else as it is.
#[doc(hidden)]
pub trait ToC {
    type C;
    fn to_c(self) -> Self::C;
}

/// `fmi2Status` and `fmi3Status` are the same C values.
impl ToC for Status {
    type C = libc::c_int;
    fn to_c(self) -> libc::c_int {
        self.raw()
    }
}

/// The instances, strings and nothing the other bodies answer.
macro_rules! as_is {
    ($($t:ty),*) => {
        $(impl ToC for $t {
            type C = $t;
            fn to_c(self) -> $t {
                self
            }
        })*
    };
}
as_is!((), *mut std::ffi::c_void, *const c_char);
