//! Values built once and kept for the library's whole life — the variable tables, the GUIDs —
//! and given back when the importer unloads the library.
//!
//! A `static` of a shared library vanishes with it at `dlclose`, but the heap memory it points
//! to does not: a master that loads the FMU for each run and unloads it afterwards (fmpy's
//! `simulate_fmu` does) would lose the tables, some 20 kB, every run. So a [`Lasting`] value
//! registers its own release with the C runtime for this library (`__cxa_atexit` with the
//! library's `__dso_handle`, the mechanism behind C++ static destructors), which runs it when
//! the library is unloaded, or at process exit for a library that never is.
//!
//! FMI 2.0 lets an importer unload a library only once every instance is freed, so the release
//! never races an FMI call; at exit it is skipped while instances are alive, in case another
//! thread is still inside one. After a release the value is built again if it is asked for.

use std::sync::atomic::{AtomicPtr, AtomicUsize, Ordering};

/// Instances created and not yet freed.
static LIVE_INSTANCES: AtomicUsize = AtomicUsize::new(0);

pub(crate) fn instance_created() {
    LIVE_INSTANCES.fetch_add(1, Ordering::AcqRel);
}

pub(crate) fn instance_dropped() {
    LIVE_INSTANCES.fetch_sub(1, Ordering::AcqRel);
}

/// A value built on first use, kept until the library is unloaded.
pub(crate) struct Lasting<T: Send + Sync + 'static> {
    value: AtomicPtr<T>,
}

impl<T: Send + Sync + 'static> Lasting<T> {
    #[allow(clippy::new_without_default)]
    pub(crate) const fn new() -> Self {
        Lasting {
            value: AtomicPtr::new(std::ptr::null_mut()),
        }
    }

    /// The value, built with `init` the first time.
    pub(crate) fn get_or_init(&'static self, init: impl FnOnce() -> T) -> &'static T {
        let current = self.value.load(Ordering::Acquire);
        if !current.is_null() {
            // SAFETY: a non-NULL pointer is a Box leaked below and freed only by `release`,
            // which runs when no FMI call of this library can be running (see the module
            // documentation).
            return unsafe { &*current };
        }
        let fresh = Box::into_raw(Box::new(init()));
        match self.value.compare_exchange(
            std::ptr::null_mut(),
            fresh,
            Ordering::AcqRel,
            Ordering::Acquire,
        ) {
            Ok(_) => {
                release_at_unload(self);
                // SAFETY: as above; `fresh` is now the stored pointer.
                unsafe { &*fresh }
            }
            Err(theirs) => {
                // Another thread built it first: keep theirs.
                // SAFETY: `fresh` came from Box::into_raw above and was never shared.
                drop(unsafe { Box::from_raw(fresh) });
                // SAFETY: as above.
                unsafe { &*theirs }
            }
        }
    }
}

#[cfg_attr(not(target_os = "linux"), allow(dead_code))]
extern "C" fn release<T: Send + Sync + 'static>(cell: *mut std::ffi::c_void) {
    if LIVE_INSTANCES.load(Ordering::Acquire) != 0 {
        return;
    }
    // SAFETY: `cell` is the address of a `static` Lasting<T> registered by
    // `release_at_unload`, and the library holding it is still mapped while its exit
    // handlers run.
    let cell = unsafe { &*cell.cast::<Lasting<T>>() };
    let value = cell.value.swap(std::ptr::null_mut(), Ordering::AcqRel);
    if !value.is_null() {
        // SAFETY: the pointer came from Box::into_raw in `get_or_init` and, swapped out,
        // is freed exactly once.
        drop(unsafe { Box::from_raw(value) });
    }
}

#[cfg(target_os = "linux")]
fn release_at_unload<T: Send + Sync + 'static>(cell: &'static Lasting<T>) {
    use std::ffi::{c_int, c_void};
    extern "C" {
        /// Defined by the C runtime's start files in every shared object and executable; its
        /// address identifies this one to `__cxa_atexit`.
        static __dso_handle: u8;
        fn __cxa_atexit(
            func: extern "C" fn(*mut c_void),
            arg: *mut c_void,
            dso: *mut c_void,
        ) -> c_int;
    }
    // SAFETY: `release::<T>` may run at any time after this with the address of a `static`,
    // which stays valid until the object holding it is unmapped, after the handlers ran.
    // If registration fails the value is simply kept, as it would be without it.
    unsafe {
        __cxa_atexit(
            release::<T>,
            (cell as *const Lasting<T>).cast_mut().cast(),
            (&raw const __dso_handle).cast_mut().cast(),
        );
    }
}

#[cfg(not(target_os = "linux"))]
fn release_at_unload<T: Send + Sync + 'static>(_cell: &'static Lasting<T>) {}
