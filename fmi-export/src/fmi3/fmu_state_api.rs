//! The FMI 3.0 FMU-state calls; bytes: `../fmu_state_bytes.rs`; life cycle: `state_machine.rs`.
//!
//! fmi3GetFMUState & co., on `FmuModel::snapshot`/`restore` and the versioned byte format of
//! `fmu_state_bytes.rs`, the one FMI 2.0 uses, or on a model's in-memory copies
//! (`FmuModel::save_copy`/`restore_copy`) as there: a copy is encoded only when serialized. The FMI version is part of the identity the
//! format stores in place of the GUID (`FMI 3.0 {…}`), so an FMI 2.0 state is refused by an
//! FMI 3.0 instance by name, and an FMI 3.0 state by an FMI 2.0 instance as a state of another
//! model.
//!
//! The format stores the life-cycle state as one byte from a table both faces share; FMI 3.0's
//! states take the codes of their FMI 2.0 counterparts: Instantiated, InitializationMode and
//! Terminated those of the same names, StepMode that of StepComplete (the state a step leaves
//! an FMI 2.0 instance in). Configuration mode cannot be saved.

use super::fmi3FMUState;
use super::instance::{Instance, Saved};
use super::state_machine::{Call, State};
use crate::fmu_state_bytes::Saved as SavedState;
use crate::fmu_state_bytes::{self, LayerState, StateCode};
use crate::guid::guid;
use crate::model::FmuModel;
use crate::status::Status;

/// What the format stores as the owner of an FMI 3.0 state.
pub(crate) fn identity<M: FmuModel>() -> String {
    format!("FMI 3.0 {}", guid::<M>())
}

fn key(state: fmi3FMUState) -> usize {
    state as usize
}

impl StateCode for State {
    fn code(self) -> u8 {
        match self {
            State::Instantiated => 0,
            State::InitializationMode => 1,
            State::Terminated => 6,
            // GetFMUState is refused in every other state before it gets here.
            _ => 2,
        }
    }

    fn from_code(code: u8) -> Option<State> {
        match code {
            0 => Some(State::Instantiated),
            1 => Some(State::InitializationMode),
            2 => Some(State::StepMode),
            6 => Some(State::Terminated),
            _ => None,
        }
    }
}

fn before_initialization(state: State) -> bool {
    matches!(state, State::Instantiated | State::InitializationMode)
}

/// Checks `bytes` as an FMI 3.0 state of `M`; an FMI 2.0 state of the same model is named.
fn decode<M: FmuModel>(bytes: &[u8]) -> Result<(LayerState<State>, &[u8]), String> {
    match fmu_state_bytes::decode(&identity::<M>(), bytes) {
        Ok(decoded) => Ok(decoded),
        Err(_) if fmu_state_bytes::decode::<State>(guid::<M>(), bytes).is_ok() => Err(
            "this is an FMI 2.0 FMU state of this model; an FMI 3.0 instance restores FMI 3.0 \
             states only"
                .to_string(),
        ),
        Err(e) => Err(e.to_string()),
    }
}

impl<M: FmuModel> Instance<M> {
    fn enter_fmu_state_call(&mut self, call: Call, serialize: bool) -> bool {
        if !self.enter(call) {
            return false;
        }
        let info = M::INFO;
        if !info.can_get_and_set_fmu_state {
            self.fail(
                call,
                "not supported: this FMU cannot save and restore its state \
                 (canGetAndSetFMUState = false)",
            );
            return false;
        }
        if serialize && !info.can_serialize_fmu_state {
            self.fail(
                call,
                "not supported: this FMU cannot serialize its state (canSerializeFMUState = false)",
            );
            return false;
        }
        true
    }

    /// Saves the instance into `*slot` if it is one of ours (its memory is reused), as a new
    /// state if `*slot` is NULL.
    fn save_into(
        &mut self,
        call: Call,
        slot: &mut fmi3FMUState,
        layer: LayerState<State>,
    ) -> Status {
        if slot.is_null() {
            let mut saved = Box::new(SavedState::empty());
            saved.save(identity::<M>, layer, &mut self.model);
            self.keep(slot, saved);
            return Status::Ok;
        }
        match self.saved.get_mut(&key(*slot)) {
            Some(saved) => {
                saved.save(identity::<M>, layer, &mut self.model);
                Status::Ok
            }
            None => self.fail(
                call,
                "*FMUState is neither NULL nor a state of this instance",
            ),
        }
    }

    /// Keeps `saved` in the table and hands its address to the master in `*slot`.
    fn keep(&mut self, slot: &mut fmi3FMUState, mut saved: Box<Saved<M>>) {
        let handle = (&mut *saved as *mut Saved<M>).cast::<libc::c_void>();
        self.saved.insert(key(handle), saved);
        *slot = handle;
    }

    pub(crate) fn get_fmu_state(&mut self, state: Option<&mut fmi3FMUState>) -> Status {
        let call = Call::GetFMUState;
        if !self.enter_fmu_state_call(call, false) {
            return Status::Error;
        }
        let Some(slot) = state else {
            return self.null(call, "FMUState");
        };
        let layer = LayerState {
            fmi_state: self.state,
            start_time: self.start_time,
            time: self.time,
            stop_time: self.stop_time,
            step_size: self.step_size,
        };
        self.save_into(call, slot, layer)
    }

    pub(crate) fn set_fmu_state(&mut self, state: fmi3FMUState) -> Status {
        let call = Call::SetFMUState;
        if !self.enter_fmu_state_call(call, false) {
            return Status::Error;
        }
        let restored = match self.saved.get_mut(&key(state)) {
            None => Err("FMUState is not a state of this instance (or was freed)".to_string()),
            Some(saved) => match saved.copy_mut() {
                // a state that never left the instance: nothing to decode or check
                Some((layer, copy)) => self
                    .model
                    .restore_copy(copy, before_initialization(layer.fmi_state))
                    .map(|()| layer)
                    .map_err(|e| e.to_string()),
                None => decode::<M>(saved.bytes(identity::<M>)).and_then(|(layer, model)| {
                    let restored = if before_initialization(layer.fmi_state) {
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
        if before_initialization(self.state) {
            self.model.refresh_outputs();
        }
        Status::Ok
    }

    pub(crate) fn free_fmu_state(&mut self, state: Option<&mut fmi3FMUState>) -> Status {
        let call = Call::FreeFMUState;
        if !self.enter_fmu_state_call(call, false) {
            return Status::Error;
        }
        let Some(slot) = state else {
            return self.null(call, "FMUState");
        };
        if slot.is_null() {
            return Status::Ok;
        }
        if self.saved.remove(&key(*slot)).is_none() {
            return self.fail(
                call,
                "*FMUState is not a state of this instance (or was freed)",
            );
        }
        *slot = std::ptr::null_mut();
        Status::Ok
    }

    fn saved_len(&mut self, call: Call, state: fmi3FMUState) -> Option<usize> {
        let len = self
            .saved
            .get_mut(&key(state))
            .map(|s| s.bytes(identity::<M>).len());
        if len.is_none() {
            self.fail(
                call,
                "FMUState is not a state of this instance (or was freed)",
            );
        }
        len
    }

    pub(crate) fn serialized_fmu_state_size(
        &mut self,
        state: fmi3FMUState,
        size: Option<&mut usize>,
    ) -> Status {
        let call = Call::SerializedFMUStateSize;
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

    pub(crate) fn serialize_fmu_state(
        &mut self,
        state: fmi3FMUState,
        out: Option<&mut [u8]>,
    ) -> Status {
        let call = Call::SerializeFMUState;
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
                    "size = {} differs from the {len} bytes fmi3SerializedFMUStateSize gave",
                    out.len()
                ),
            );
        }
        if let Some(saved) = self.saved.get_mut(&key(state)) {
            out.copy_from_slice(saved.bytes(identity::<M>));
        }
        Status::Ok
    }

    pub(crate) fn deserialize_fmu_state(
        &mut self,
        bytes: Option<&[u8]>,
        state: Option<&mut fmi3FMUState>,
    ) -> Status {
        let call = Call::DeserializeFMUState;
        if !self.enter_fmu_state_call(call, true) {
            return Status::Error;
        }
        let Some(bytes) = bytes else {
            return self.null(call, "serializedState");
        };
        let Some(slot) = state else {
            return self.null(call, "FMUState");
        };
        if let Err(message) = decode::<M>(bytes) {
            return self.fail(call, message);
        }
        let saved = Box::new(SavedState::of_bytes(bytes.to_vec()));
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
                "*FMUState is neither NULL nor a state of this instance",
            ),
        }
    }
}
