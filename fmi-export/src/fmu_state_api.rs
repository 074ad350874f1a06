//! The FMI 2.0 FMU-state calls; bytes: `fmu_state_bytes.rs`; life cycle: `state_machine.rs`.
//!
//! fmi2GetFMUstate & co. for every model, built on `FmuModel::snapshot`/`restore` and the
//! byte format of `fmu_state_bytes.rs`, or, for a model that keeps in-memory copies
//! (`FmuModel::save_copy`/`restore_copy`), on those: then a state is encoded only when the
//! master serializes it (`fmu_state_bytes::Saved`).
//!
//! An `fmi2FMUstate` handed to the master is the address of a `SavedState` owned by the
//! instance's table. The layer only compares it with the table's keys; it never reads
//! through a pointer the master gives back.

use super::fmu_state_bytes::{self, LayerState, Saved, StateError};
use super::guid::guid;
use super::instance::Instance;
use super::model::FmuModel;
use super::state_machine::{Call, FmiState};
use super::status::Status;
use super::types::fmi2FMUstate;

/// A saved FMI 2.0 state of a model `M`.
pub(crate) type SavedState<M> = Saved<M, FmiState>;

fn key(state: fmi2FMUstate) -> usize {
    state as usize
}

fn before_initialization(state: FmiState) -> bool {
    matches!(state, FmiState::Instantiated | FmiState::InitializationMode)
}

/// The FMU-state functions: what the extern functions call.
pub(crate) trait FmuStates {
    fn get_fmu_state(&mut self, state: Option<&mut fmi2FMUstate>) -> Status;
    fn set_fmu_state(&mut self, state: fmi2FMUstate) -> Status;
    fn free_fmu_state(&mut self, state: Option<&mut fmi2FMUstate>) -> Status;
    fn serialized_fmu_state_size(
        &mut self,
        state: fmi2FMUstate,
        size: Option<&mut usize>,
    ) -> Status;
    fn serialize_fmu_state(&mut self, state: fmi2FMUstate, out: Option<&mut [u8]>) -> Status;
    fn deserialize_fmu_state(
        &mut self,
        bytes: Option<&[u8]>,
        state: Option<&mut fmi2FMUstate>,
    ) -> Status;
}

impl<M: FmuModel> Instance<M> {
    fn layer_state(&self) -> LayerState<FmiState> {
        LayerState {
            fmi_state: self.state,
            start_time: self.start_time,
            time: self.time,
            stop_time: self.stop_time,
            step_size: self.step_size,
        }
    }

    /// State check plus the capability flags; `serialize` asks for canSerializeFMUstate too.
    fn enter_fmu_state_call(&mut self, call: Call, serialize: bool) -> bool {
        if !self.enter(call) {
            return false;
        }
        let info = M::INFO;
        if !info.can_get_and_set_fmu_state {
            self.fail(
                call,
                "not supported: this FMU cannot save and restore its state \
                 (canGetAndSetFMUstate = false)",
            );
            return false;
        }
        if serialize && !info.can_serialize_fmu_state {
            self.fail(
                call,
                "not supported: this FMU cannot serialize its state (canSerializeFMUstate = false)",
            );
            return false;
        }
        true
    }

    /// Saves the instance into `*slot` if it is one of ours (the standard lets the FMU reuse
    /// it, and its memory is), as a new state if `*slot` is NULL.
    fn save_into(&mut self, call: Call, slot: &mut fmi2FMUstate) -> Status {
        let layer = self.layer_state();
        if slot.is_null() {
            let mut saved = Box::new(SavedState::<M>::empty());
            saved.save(guid::<M>, layer, &mut self.model);
            self.keep(slot, saved);
            return Status::Ok;
        }
        match self.saved.get_mut(&key(*slot)) {
            Some(saved) => {
                saved.save(guid::<M>, layer, &mut self.model);
                Status::Ok
            }
            None => self.fail(
                call,
                "*FMUstate is neither NULL nor a state of this instance",
            ),
        }
    }

    /// Keeps `saved` in the table and hands its address to the master in `*slot`.
    fn keep(&mut self, slot: &mut fmi2FMUstate, mut saved: Box<SavedState<M>>) {
        let handle = (&mut *saved as *mut SavedState<M>).cast::<libc::c_void>();
        self.saved.insert(key(handle), saved);
        *slot = handle;
    }

    fn saved_len(&mut self, call: Call, state: fmi2FMUstate) -> Option<usize> {
        let len = self
            .saved
            .get_mut(&key(state))
            .map(|s| s.bytes(guid::<M>).len());
        if len.is_none() {
            self.fail(call, StateError::UnknownHandle);
        }
        len
    }
}

impl<M: FmuModel> FmuStates for Instance<M> {
    fn get_fmu_state(&mut self, state: Option<&mut fmi2FMUstate>) -> Status {
        let call = Call::GetFMUstate;
        if !self.enter_fmu_state_call(call, false) {
            return Status::Error;
        }
        let Some(slot) = state else {
            return self.fail(call, "FMUstate is NULL");
        };
        self.save_into(call, slot)
    }

    fn set_fmu_state(&mut self, state: fmi2FMUstate) -> Status {
        let call = Call::SetFMUstate;
        if !self.enter_fmu_state_call(call, false) {
            return Status::Error;
        }
        let restored = match self.saved.get_mut(&key(state)) {
            None => Err(StateError::UnknownHandle),
            Some(saved) => match saved.copy_mut() {
                // a state that never left the instance: nothing to decode or check
                Some((layer, copy)) => self
                    .model
                    .restore_copy(copy, before_initialization(layer.fmi_state))
                    .map(|()| layer)
                    .map_err(StateError::Model),
                None => fmu_state_bytes::decode(guid::<M>(), saved.bytes(guid::<M>)).and_then(
                    |(layer, model)| {
                        let restored = if before_initialization(layer.fmi_state) {
                            self.model.restore_before_initialization(model)
                        } else {
                            self.model.restore(model)
                        };
                        restored.map(|()| layer).map_err(StateError::Model)
                    },
                ),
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
        if before_initialization(self.state) {
            self.model.refresh_outputs();
        }
        Status::Ok
    }

    fn free_fmu_state(&mut self, state: Option<&mut fmi2FMUstate>) -> Status {
        let call = Call::FreeFMUstate;
        if !self.enter_fmu_state_call(call, false) {
            return Status::Error;
        }
        let Some(slot) = state else {
            return self.fail(call, "FMUstate is NULL");
        };
        if slot.is_null() {
            return Status::Ok;
        }
        if self.saved.remove(&key(*slot)).is_none() {
            return self.fail(
                call,
                "*FMUstate is not a state of this instance (or was freed)",
            );
        }
        *slot = std::ptr::null_mut();
        Status::Ok
    }

    fn serialized_fmu_state_size(
        &mut self,
        state: fmi2FMUstate,
        size: Option<&mut usize>,
    ) -> Status {
        let call = Call::SerializedFMUstateSize;
        if !self.enter_fmu_state_call(call, true) {
            return Status::Error;
        }
        let Some(len) = self.saved_len(call, state) else {
            return Status::Error;
        };
        let Some(size) = size else {
            return self.fail(call, "size is NULL");
        };
        *size = len;
        Status::Ok
    }

    fn serialize_fmu_state(&mut self, state: fmi2FMUstate, out: Option<&mut [u8]>) -> Status {
        let call = Call::SerializeFMUstate;
        if !self.enter_fmu_state_call(call, true) {
            return Status::Error;
        }
        let Some(len) = self.saved_len(call, state) else {
            return Status::Error;
        };
        let Some(out) = out else {
            return self.fail(call, "serializedState is NULL");
        };
        if out.len() != len {
            return self.fail(
                call,
                format_args!(
                    "size = {} differs from the {len} bytes fmi2SerializedFMUstateSize gave",
                    out.len()
                ),
            );
        }
        if let Some(saved) = self.saved.get_mut(&key(state)) {
            out.copy_from_slice(saved.bytes(guid::<M>));
        }
        Status::Ok
    }

    /// The bytes are checked completely (format, version, model, length, checksum) before a
    /// state is made of them. The model's own part is checked by `restore` when the state is
    /// set, since only the model knows its format.
    fn deserialize_fmu_state(
        &mut self,
        bytes: Option<&[u8]>,
        state: Option<&mut fmi2FMUstate>,
    ) -> Status {
        let call = Call::DeSerializeFMUstate;
        if !self.enter_fmu_state_call(call, true) {
            return Status::Error;
        }
        let Some(bytes) = bytes else {
            return self.fail(call, "serializedState is NULL");
        };
        let Some(slot) = state else {
            return self.fail(call, "FMUstate is NULL");
        };
        if let Err(message) = fmu_state_bytes::decode::<FmiState>(guid::<M>(), bytes) {
            return self.fail(call, message);
        }
        let saved = Box::new(SavedState::<M>::of_bytes(bytes.to_vec()));
        if slot.is_null() {
            self.keep(slot, saved);
            return Status::Ok;
        }
        match self.saved.get_mut(&key(*slot)) {
            Some(old) => {
                **old = *saved;
                Status::Ok
            }
            None => self.fail(
                call,
                "*FMUstate is neither NULL nor a state of this instance",
            ),
        }
    }
}
