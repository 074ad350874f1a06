//! Values built once and kept for the library's whole life — the variable tables, the GUIDs —
//! and given back when the importer unloads the library.
//!
//! A `static` of a shared library vanishes with it at `dlclose`, but the heap memory it points
//! to does not: a master that loads the FMU for each run and unloads it afterwards (fmpy's
//! `simulate_fmu` does) would lose the tables, some 20 kB, every run. So every [`Lasting`]
//! value, once built, is put on a list that one function of this library frees, and that
//! function is an entry of the library's own `.fini_array`: the dynamic loader calls it when
//! `dlclose` unmaps the library, or at process exit for a library that is never unloaded,
//! always while the library's code and data are still mapped.
//!
//! Why not the C runtime's exit handlers (`__cxa_atexit` with the library's `__dso_handle`, the
//! mechanism behind C++ static destructors), as before: a library registered there is only
//! taken off the process's handler list by `__cxa_finalize`, which the C runtime's start files
//! call from the library's own finalizer. A library linked without those start files (zig's
//! linker, which builds the shipped library against an old glibc, has none) is unloaded with its
//! handler still registered, and the host then jumps into unmapped memory at exit. A
//! `.fini_array` entry registers nothing anywhere: it is part of the library's image and leaves
//! with it.
//!
//! FMI 2.0 lets an importer unload a library only once every instance is freed, so the release
//! never races an FMI call; at exit it is skipped while instances are alive, in case another
//! thread is still inside one. After a release a value is built again if it is asked for.

use std::sync::atomic::{AtomicPtr, AtomicUsize, Ordering};

/// Instances created and not yet freed.
static LIVE_INSTANCES: AtomicUsize = AtomicUsize::new(0);

pub(crate) fn instance_created() {
    LIVE_INSTANCES.fetch_add(1, Ordering::AcqRel);
}

pub(crate) fn instance_dropped() {
    LIVE_INSTANCES.fetch_sub(1, Ordering::AcqRel);
}

/// The type-erased part of a [`Lasting`]: its place on the list of built values and the
/// function that frees its value.
struct Link {
    next: AtomicPtr<Link>,
    release: fn(&'static Link),
}

/// The built values, newest first; every entry is the `link` of a `static` Lasting.
static BUILT: AtomicPtr<Link> = AtomicPtr::new(std::ptr::null_mut());

/// A value built on first use, kept until the library is unloaded.
// `link` comes first so that a `&Link` on the list is also the address of its Lasting.
#[repr(C)]
pub(crate) struct Lasting<T: Send + Sync + 'static> {
    link: Link,
    value: AtomicPtr<T>,
}

impl<T: Send + Sync + 'static> Lasting<T> {
    #[allow(clippy::new_without_default)]
    pub(crate) const fn new() -> Self {
        Lasting {
            link: Link {
                next: AtomicPtr::new(std::ptr::null_mut()),
                release: release::<T>,
            },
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
                // Only the thread that stored the value links it, so a cell is on the list
                // at most once (the list is emptied before any value on it is freed).
                push(&self.link);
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

fn push(link: &'static Link) {
    let me = (link as *const Link).cast_mut();
    let mut head = BUILT.load(Ordering::Acquire);
    loop {
        link.next.store(head, Ordering::Relaxed);
        match BUILT.compare_exchange_weak(head, me, Ordering::AcqRel, Ordering::Acquire) {
            Ok(_) => return,
            Err(now) => head = now,
        }
    }
}

fn release<T: Send + Sync + 'static>(link: &'static Link) {
    // SAFETY: every Link on the list is the first field of a `static` Lasting<T> (repr(C)),
    // pushed by that Lasting<T>'s own `get_or_init`, which also chose this `release::<T>`.
    let cell = unsafe { &*(link as *const Link).cast::<Lasting<T>>() };
    let value = cell.value.swap(std::ptr::null_mut(), Ordering::AcqRel);
    if !value.is_null() {
        // SAFETY: the pointer came from Box::into_raw in `get_or_init` and, swapped out,
        // is freed exactly once.
        drop(unsafe { Box::from_raw(value) });
    }
}

/// Frees every built value; the library's finalizer (see the module documentation).
extern "C" fn release_all() {
    if LIVE_INSTANCES.load(Ordering::Acquire) != 0 {
        return;
    }
    let mut next = BUILT.swap(std::ptr::null_mut(), Ordering::AcqRel);
    while !next.is_null() {
        // SAFETY: list entries are `static` Links (see `push`), mapped until after this runs.
        let link: &'static Link = unsafe { &*next };
        next = link.next.swap(std::ptr::null_mut(), Ordering::AcqRel);
        (link.release)(link);
    }
}

/// The library's `.fini_array` entry: the loader calls it at `dlclose` and at exit.
#[cfg(target_os = "linux")]
#[used]
#[link_section = ".fini_array"]
static RELEASE_AT_UNLOAD: extern "C" fn() = release_all;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_value_is_built_once_and_put_on_the_list_the_finalizer_frees() {
        static CELL: Lasting<Vec<u32>> = Lasting::new();
        let first = CELL.get_or_init(|| vec![1, 2, 3]);
        assert_eq!(first, &[1, 2, 3]);
        // built once: a second init is not called
        assert_eq!(CELL.get_or_init(|| unreachable!()), &[1, 2, 3]);
        let list_has_it = {
            let mut p = BUILT.load(Ordering::Acquire);
            let mut found = false;
            while !p.is_null() {
                found |= std::ptr::eq(p, &CELL.link);
                // SAFETY: list entries are static Links.
                p = unsafe { &*p }.next.load(Ordering::Acquire);
            }
            found
        };
        assert!(
            list_has_it,
            "a built value is on the list the finalizer frees"
        );
    }
}
