//! The FMI 2.0 FMU-state calls; bytes: `fmu_state_bytes.rs`; life cycle: `state_machine.rs`.
//!
//! fmi2GetFMUstate & co. for every model, built on `FmuModel::snapshot`/`restore` and the
//! byte format of `fmu_state_bytes.rs`.
//!
//! An `fmi2FMUstate` handed to the master is the address of a `SavedState` owned by the
//! instance's table. The layer only compares it with the table's keys; it never reads
//! through a pointer the master gives back.

use super::describe::guid;
use super::fmu_state_bytes::{self, LayerState, StateError};
use super::instance::Instance;
use super::model::FmuModel;
use super::state_machine::{Call, FmiState};
use super::status::Status;
use super::types::fmi2FMUstate;

pub(crate) struct SavedState {
    bytes: Vec<u8>,
}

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

    /// Stores `bytes` as a saved state: into `*slot` if it is one of ours (the standard lets
    /// the FMU reuse it), as a new state if `*slot` is NULL.
    fn store(&mut self, call: Call, slot: &mut fmi2FMUstate, bytes: Vec<u8>) -> Status {
        if slot.is_null() {
            let mut saved = Box::new(SavedState { bytes });
            let handle = (&mut *saved as *mut SavedState).cast::<libc::c_void>();
            self.saved.insert(key(handle), saved);
            *slot = handle;
            return Status::Ok;
        }
        match self.saved.get_mut(&key(*slot)) {
            Some(saved) => {
                saved.bytes = bytes;
                Status::Ok
            }
            None => self.fail(
                call,
                "*FMUstate is neither NULL nor a state of this instance",
            ),
        }
    }

    fn saved_len(&mut self, call: Call, state: fmi2FMUstate) -> Option<usize> {
        let len = self.saved.get(&key(state)).map(|s| s.bytes.len());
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
        let bytes =
            fmu_state_bytes::encode(guid::<M>(), &self.layer_state(), &self.model.snapshot());
        self.store(call, slot, bytes)
    }

    fn set_fmu_state(&mut self, state: fmi2FMUstate) -> Status {
        let call = Call::SetFMUstate;
        if !self.enter_fmu_state_call(call, false) {
            return Status::Error;
        }
        let restored = match self.saved.get(&key(state)) {
            None => Err(StateError::UnknownHandle),
            Some(saved) => {
                fmu_state_bytes::decode(guid::<M>(), &saved.bytes).and_then(|(layer, model)| {
                    let restored = if before_initialization(layer.fmi_state) {
                        self.model.restore_before_initialization(model)
                    } else {
                        self.model.restore(model)
                    };
                    restored.map(|()| layer).map_err(StateError::Model)
                })
            }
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
        if let Some(saved) = self.saved.get(&key(state)) {
            out.copy_from_slice(&saved.bytes);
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
        self.store(call, slot, bytes.to_vec())
    }
}
