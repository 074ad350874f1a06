//! The FMU-state calls of both versions (get, set, free, size, serialize, deserialize) on the
//! core [`Instance`]; the bytes are `fmu_state_bytes.rs`. A face supplies only what is its
//! own through [`Machine`]: its states and which of them allow a call, its call names and
//! spelling of "FMU state", and the identity its bytes are stamped with, so that a state of
//! one version is refused by the other.
//!
//! Built on `FmuModel::snapshot`/`restore`, or, for a model that keeps in-memory copies
//! (`FmuModel::save_copy`/`restore_copy`), on those: then a state is encoded only when the
//! master serializes it (`fmu_state_bytes::Saved`).
//!
//! An FMU state handed to the master is the address of a `Saved` owned by the instance's
//! table. The layer only compares it with the table's keys; it never reads through a pointer
//! the master gives back.

use crate::fmu_state_bytes::{LayerState, Saved};
use crate::instance_core::Instance;
use crate::machine::Machine;
use crate::model::FmuModel;
use crate::status::Status;
use libc::c_void;

/// `fmi2FMUstate` and `fmi3FMUState`: both an opaque pointer.
pub(crate) type FmuState = *mut c_void;

fn key(state: FmuState) -> usize {
    state as usize
}

/// The FMU-state functions, a supertrait of each face's `AnyInstance`: what the extern
/// functions call.
pub(crate) trait FmuStates {
    fn get_fmu_state(&mut self, state: Option<&mut FmuState>) -> Status;
    fn set_fmu_state(&mut self, state: FmuState) -> Status;
    fn free_fmu_state(&mut self, state: Option<&mut FmuState>) -> Status;
    fn serialized_fmu_state_size(&mut self, state: FmuState, size: Option<&mut usize>) -> Status;
    fn serialize_fmu_state(&mut self, state: FmuState, out: Option<&mut [u8]>) -> Status;
    fn deserialize_fmu_state(
        &mut self,
        bytes: Option<&[u8]>,
        state: Option<&mut FmuState>,
    ) -> Status;
}

impl<M: FmuModel, S: Machine> Instance<M, S> {
    fn layer_state(&self) -> LayerState {
        LayerState {
            fmi_state: self.state,
            start_time: self.start_time,
            time: self.time,
            stop_time: self.stop_time,
            step_size: self.step_size,
        }
    }

    /// State check plus the capability flags; `serialize` asks for canSerializeFMUstate too.
    fn enter_fmu_state_call(&mut self, call: S::Call, serialize: bool) -> bool {
        if !self.enter(call) {
            return false;
        }
        let info = M::INFO;
        let missing = if !info.can_get_and_set_fmu_state {
            ("save and restore", "GetAndSet")
        } else if serialize && !info.can_serialize_fmu_state {
            ("serialize", "Serialize")
        } else {
            return true;
        };
        let (what, flag) = missing;
        let fmu_state = S::FMU_STATE;
        self.fail(
            call,
            format_args!(
                "not supported: this FMU cannot {what} its state (can{flag}{fmu_state} = false)"
            ),
        );
        false
    }

    /// The message for a `*slot` that is neither NULL nor ours.
    fn foreign_slot(&mut self, call: S::Call) -> Status {
        self.fail(
            call,
            format_args!(
                "*{} is neither NULL nor a state of this instance",
                S::FMU_STATE
            ),
        )
    }

    /// The message for a state (`*slot`, with `star` "*") that is not ours.
    fn unknown_handle(&mut self, call: S::Call, star: &str) -> Status {
        self.fail(
            call,
            format_args!(
                "{star}{} is not a state of this instance (or was freed)",
                S::FMU_STATE
            ),
        )
    }

    /// Keeps `saved` in the table and hands its address to the master in `*slot`.
    fn keep(&mut self, slot: &mut FmuState, mut saved: Box<Saved<M>>) {
        let handle = (&mut *saved as *mut Saved<M>).cast::<c_void>();
        self.saved.insert(key(handle), saved);
        *slot = handle;
    }

    fn saved_len(&mut self, call: S::Call, state: FmuState) -> Option<usize> {
        let len = self
            .saved
            .get_mut(&key(state))
            .map(|s| s.bytes(S::identity::<M>).len());
        if len.is_none() {
            self.unknown_handle(call, "");
        }
        len
    }
}

impl<M: FmuModel, S: Machine> FmuStates for Instance<M, S> {
    /// Saves the instance into `*slot` if it is one of ours (the standards let the FMU reuse
    /// it, and its memory is), as a new state if `*slot` is NULL.
    fn get_fmu_state(&mut self, state: Option<&mut FmuState>) -> Status {
        let call = S::CALLS.get_fmu_state;
        if !self.enter_fmu_state_call(call, false) {
            return Status::Error;
        }
        let Some(slot) = state else {
            return self.null(call, S::FMU_STATE);
        };
        let layer = self.layer_state();
        if slot.is_null() {
            let mut saved = Box::new(Saved::<M>::of_bytes(Vec::new()));
            saved.save(S::identity::<M>, layer, &mut self.model);
            self.keep(slot, saved);
            return Status::Ok;
        }
        match self.saved.get_mut(&key(*slot)) {
            Some(saved) => {
                saved.save(S::identity::<M>, layer, &mut self.model);
                Status::Ok
            }
            None => self.foreign_slot(call),
        }
    }

    fn set_fmu_state(&mut self, state: FmuState) -> Status {
        let call = S::CALLS.set_fmu_state;
        if !self.enter_fmu_state_call(call, false) {
            return Status::Error;
        }
        let restored = match self.saved.get_mut(&key(state)) {
            None => return self.unknown_handle(call, ""),
            Some(saved) => match saved.copy_mut() {
                // a state that never left the instance: nothing to decode or check
                Some((layer, copy)) => self
                    .model
                    .restore_copy(copy, layer.fmi_state.before_initialization())
                    .map(|()| layer)
                    .map_err(|e| e.to_string()),
                None => S::decode::<M>(saved.bytes(S::identity::<M>)).and_then(|(layer, model)| {
                    let restored = if layer.fmi_state.before_initialization() {
                        self.model.restore_before_initialization(model)
                    } else {
                        self.model.restore(model)
                    };
                    restored.map(|()| layer).map_err(|e| e.to_string())
                }),
            },
        };
        let layer = match restored {
            Ok(layer) => layer,
            Err(message) => return self.fail(call, message),
        };
        self.state = layer.fmi_state;
        self.start_time = layer.start_time;
        self.time = layer.time;
        self.stop_time = layer.stop_time;
        self.step_size = layer.step_size;
        if self.state.before_initialization() {
            self.model.refresh_outputs();
        }
        Status::Ok
    }

    fn free_fmu_state(&mut self, state: Option<&mut FmuState>) -> Status {
        let call = S::CALLS.free_fmu_state;
        if !self.enter_fmu_state_call(call, false) {
            return Status::Error;
        }
        let Some(slot) = state else {
            return self.null(call, S::FMU_STATE);
        };
        if slot.is_null() {
            return Status::Ok;
        }
        if self.saved.remove(&key(*slot)).is_none() {
            return self.unknown_handle(call, "*");
        }
        *slot = std::ptr::null_mut();
        Status::Ok
    }

    fn serialized_fmu_state_size(&mut self, state: FmuState, size: Option<&mut usize>) -> Status {
        let call = S::CALLS.serialized_fmu_state_size;
        if !self.enter_fmu_state_call(call, true) {
            return Status::Error;
        }
        let Some(len) = self.saved_len(call, state) else {
            return Status::Error;
        };
        let Some(size) = size else {
            return self.null(call, "size");
        };
        *size = len;
        Status::Ok
    }

    fn serialize_fmu_state(&mut self, state: FmuState, out: Option<&mut [u8]>) -> Status {
        let call = S::CALLS.serialize_fmu_state;
        if !self.enter_fmu_state_call(call, true) {
            return Status::Error;
        }
        let Some(len) = self.saved_len(call, state) else {
            return Status::Error;
        };
        let Some(out) = out else {
            return self.null(call, "serializedState");
        };
        if out.len() != len {
            return self.fail(
                call,
                format_args!(
                    "size = {} differs from the {len} bytes {} gave",
                    out.len(),
                    S::call_name(S::CALLS.serialized_fmu_state_size)
                ),
            );
        }
        if let Some(saved) = self.saved.get_mut(&key(state)) {
            out.copy_from_slice(saved.bytes(S::identity::<M>));
        }
        Status::Ok
    }

    /// The bytes are checked completely (format, version, model, length, checksum) before a
    /// state is made of them. The model's own part is checked by `restore` when the state is
    /// set, since only the model knows its format.
    fn deserialize_fmu_state(
        &mut self,
        bytes: Option<&[u8]>,
        state: Option<&mut FmuState>,
    ) -> Status {
        let call = S::CALLS.deserialize_fmu_state;
        if !self.enter_fmu_state_call(call, true) {
            return Status::Error;
        }
        let Some(bytes) = bytes else {
            return self.null(call, "serializedState");
        };
        let Some(slot) = state else {
            return self.null(call, S::FMU_STATE);
        };
        if let Err(message) = S::decode::<M>(bytes) {
            return self.fail(call, message);
        }
        let saved = Box::new(Saved::<M>::of_bytes(bytes.to_vec()));
        if slot.is_null() {
            self.keep(slot, saved);
            return Status::Ok;
        }
        match self.saved.get_mut(&key(*slot)) {
            Some(old) => {
                **old = *saved;
                Status::Ok
            }
            None => self.foreign_slot(call),
        }
    }
}
