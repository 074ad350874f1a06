//! FMU states held by the importer, for either FMI version: the one home of their rules (a
//! state belongs to the instance that made it and cannot outlive it, it is freed exactly once,
//! a state the FMU failed to produce is never adopted, serialized bytes are empty unless the
//! FMU succeeded). Each version's instance supplies its raw calls ([`FmuStateCalls`]) and
//! offers the typed calls by name ([`crate::Instance::get_fmu_state`],
//! [`crate::fmi3::Instance3::get_fmu_state`], …), which are the functions here.

use std::ffi::c_void;
use std::ptr;

use crate::Status;

/// The raw FMU-state calls of one version's instance (`fmi2GetFMUstate` … or
/// `fmi3GetFMUState` …), with the FMU's status. Implemented by [`crate::Instance`] and
/// [`crate::fmi3::Instance3`].
pub trait FmuStateCalls {
    /// The instance's name, for messages.
    fn instance_name(&self) -> &str;

    /// GetFMUState into `state` (NULL asks for a new one).
    ///
    /// # Safety
    ///
    /// `*state` is NULL or a live state of this instance.
    unsafe fn raw_get(&self, state: &mut *mut c_void) -> Status;
    /// SetFMUState.
    ///
    /// # Safety
    ///
    /// `state` is a live state of this instance.
    unsafe fn raw_set(&self, state: *mut c_void) -> Status;
    /// FreeFMUState.
    ///
    /// # Safety
    ///
    /// `*state` is a live state of this instance, not freed again after this.
    unsafe fn raw_free(&self, state: &mut *mut c_void) -> Status;
    /// SerializedFMUStateSize.
    ///
    /// # Safety
    ///
    /// `state` is a live state of this instance.
    unsafe fn raw_size(&self, state: *mut c_void, size: &mut usize) -> Status;
    /// SerializeFMUState into all of `bytes`.
    ///
    /// # Safety
    ///
    /// `state` is a live state of this instance.
    unsafe fn raw_serialize(&self, state: *mut c_void, bytes: &mut [u8]) -> Status;
    /// DeserializeFMUState of all of `bytes` into `state` (NULL asks for a new one).
    ///
    /// # Safety
    ///
    /// `*state` is NULL.
    unsafe fn raw_deserialize(&self, bytes: &[u8], state: &mut *mut c_void) -> Status;
}

/// An FMU state owned by the importer, freed with the version's FreeFMUState on drop. It
/// borrows its instance, so it can neither outlive it nor cross threads: [`crate::FmuState`]
/// for FMI 2.0, [`crate::fmi3::FmuState3`] for FMI 3.0.
#[derive(Debug)]
pub struct State<'a, I: FmuStateCalls> {
    instance: &'a I,
    raw: *mut c_void,
    /// Freed already (by [`State::free`], or by the FMU, which wrote NULL over it).
    freed: bool,
}

impl<I: FmuStateCalls> State<'_, I> {
    /// The raw pointer, still owned by this value (NULL once freed).
    pub fn as_raw(&self) -> *mut c_void {
        self.raw
    }

    /// Gives up ownership: the caller must free the pointer (or leak it).
    pub fn into_raw(mut self) -> *mut c_void {
        self.freed = true;
        self.raw
    }

    /// FreeFMUState, with its status.
    pub fn free(mut self) -> Status {
        self.free_now()
    }

    fn free_now(&mut self) -> Status {
        if self.freed {
            return Status::Ok;
        }
        self.freed = true;
        // SAFETY: the state is live, belongs to this instance (which outlives self) and is
        // freed only here, once.
        unsafe { self.instance.raw_free(&mut self.raw) }
    }
}

impl<I: FmuStateCalls> Drop for State<'_, I> {
    fn drop(&mut self) {
        // Drop cannot report; callers who care use `free`.
        let _ = self.free_now();
    }
}

/// Takes ownership of a state the FMU produced. After a failed call the pointer is not
/// trusted enough to free, so it is left alone.
fn adopt<I: FmuStateCalls>(instance: &I, status: Status, raw: *mut c_void) -> Option<State<'_, I>> {
    (status.is_success() && !raw.is_null()).then_some(State {
        instance,
        raw,
        freed: false,
    })
}

#[track_caller]
fn assert_owns<I: FmuStateCalls>(instance: &I, state: &State<'_, I>) {
    assert!(
        ptr::eq(state.instance, instance),
        "FMU state of instance {:?} used with instance {:?}",
        state.instance.instance_name(),
        instance.instance_name()
    );
}

/// GetFMUState into a new state, returned only if the call succeeded and produced one.
pub(crate) fn get<I: FmuStateCalls>(instance: &I) -> (Status, Option<State<'_, I>>) {
    let mut raw = ptr::null_mut();
    // SAFETY: a NULL state asks the FMU for a new one.
    let status = unsafe { instance.raw_get(&mut raw) };
    (status, adopt(instance, status, raw))
}

/// GetFMUState overwriting an existing state, as both versions allow. A state the FMU
/// answers NULL for is no longer the importer's to free.
#[track_caller]
pub(crate) fn update<I: FmuStateCalls>(instance: &I, state: &mut State<'_, I>) -> Status {
    assert_owns(instance, state);
    // SAFETY: the state is live (or NULL once freed, which asks for a new one) and this
    // instance's; the FMU may overwrite it in place or replace it.
    let status = unsafe { instance.raw_get(&mut state.raw) };
    state.freed = state.raw.is_null();
    status
}

/// SetFMUState.
#[track_caller]
pub(crate) fn set<I: FmuStateCalls>(instance: &I, state: &State<'_, I>) -> Status {
    assert_owns(instance, state);
    // SAFETY: the state is live and this instance's.
    unsafe { instance.raw_set(state.raw) }
}

/// FreeFMUState, with its status.
#[track_caller]
pub(crate) fn free<I: FmuStateCalls>(instance: &I, state: State<'_, I>) -> Status {
    assert_owns(instance, &state);
    state.free()
}

/// SerializedFMUStateSize.
#[track_caller]
pub(crate) fn size<I: FmuStateCalls>(instance: &I, state: &State<'_, I>) -> (Status, usize) {
    assert_owns(instance, state);
    let mut size = 0;
    // SAFETY: the state is live and this instance's; size is a local.
    let status = unsafe { instance.raw_size(state.raw, &mut size) };
    (status, size)
}

/// SerializedFMUStateSize then SerializeFMUState. The status is the size query's if that
/// failed, else the serialization's; the bytes are empty unless both succeed.
#[track_caller]
pub(crate) fn serialize<I: FmuStateCalls>(instance: &I, state: &State<'_, I>) -> (Status, Vec<u8>) {
    let (status, size) = self::size(instance, state);
    if !status.is_success() {
        return (status, Vec::new());
    }
    let mut bytes = vec![0u8; size];
    // SAFETY: the state is live and this instance's.
    let status = unsafe { instance.raw_serialize(state.raw, &mut bytes) };
    if !status.is_success() {
        bytes.clear();
    }
    (status, bytes)
}

/// DeserializeFMUState into a new state.
pub(crate) fn deserialize<'a, I: FmuStateCalls>(
    instance: &'a I,
    bytes: &[u8],
) -> (Status, Option<State<'a, I>>) {
    let mut raw = ptr::null_mut();
    // SAFETY: a NULL state asks the FMU for a new one.
    let status = unsafe { instance.raw_deserialize(bytes, &mut raw) };
    (status, adopt(instance, status, raw))
}
