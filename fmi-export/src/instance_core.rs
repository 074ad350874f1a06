//! The version-neutral instance: [`Instance`], one model value with the bookkeeping both
//! faces share (life-cycle state, experiment times, logger, strings handed out, saved FMU
//! states), generic over the face's state machine ([`Machine`]). The FMU-state calls are a
//! further `impl` block in `fmu_state_api.rs`; each face's values and call mapping are
//! `impl` blocks on its own instantiation (`instance.rs`, `fmi3/instance.rs`).
//!
//! The two state machines stay two tables behind one trait rather than one superset table:
//! each is its standard's matrix verbatim (FMI 2.0's StepInProgress/StepFailed/StepCanceled,
//! FMI 3.0's ConfigurationMode and its calls of other interface types), which the tests pin
//! column by column, while everything the core needs of them is a handful of states and a
//! lookup. A superset would make every matrix carry the other version's columns and calls.
//!
//! Error policy, for both versions: every call answered with an error puts the instance in
//! the machine's `Error` state, and no refused call changes a value, the time or the model:
//! each call checks everything before it writes anything.

use crate::fmu_state_bytes::{self, LayerState, Saved, StateCode};
use crate::guid::guid;
use crate::log::Logger;
use crate::model::{FmuModel, ModelError};
use crate::status::Status;
use std::borrow::Cow;
use std::collections::HashMap;
use std::ffi::CString;
use std::fmt::Display;
use std::path::PathBuf;

/// What the core needs of a version's state machine; implemented by its state type.
pub(crate) trait Machine: StateCode + Eq + 'static {
    /// The version's functions that act on an instance.
    type Call: Copy;

    const INSTANTIATED: Self;
    const ERROR: Self;
    const FATAL: Self;

    /// The C function that creates an instance, and what it calls the GUID, for the trace.
    const INSTANTIATE: &'static str;
    const TOKEN: &'static str;

    /// How the version spells an FMU state in its names and messages (`FMUstate`, `FMUState`).
    const FMU_STATE: &'static str;
    /// The FMU-state calls, in the order get, set, free, size, serialize, deserialize.
    const FMU_STATE_CALLS: [Self::Call; 6];

    fn state_name(self) -> &'static str;
    fn call_name(call: Self::Call) -> &'static str;
    /// The calling-sequence matrix.
    fn allowed(call: Self::Call, state: Self) -> bool;

    /// Whether a state saved here is restored with `FmuModel::restore_before_initialization`.
    fn before_initialization(self) -> bool;

    /// What the FMU-state bytes store as their owner; it tells the versions' states apart.
    fn identity<M: FmuModel>() -> Cow<'static, str>;

    /// Checks `bytes` as a state of `M` saved by this version.
    fn decode<M: FmuModel>(bytes: &[u8]) -> Result<(LayerState<Self>, &[u8]), String> {
        fmu_state_bytes::decode(&Self::identity::<M>(), bytes).map_err(|e| e.to_string())
    }
}

pub(crate) struct Instance<M: FmuModel, S: Machine> {
    pub(crate) log: Logger,
    pub(crate) resources: Option<PathBuf>,
    pub(crate) state: S,
    pub(crate) start_time: f64,
    pub(crate) stop_time: Option<f64>,
    /// Where the next step must start; in FMI 3.0 also the value of the variable `time`.
    pub(crate) time: f64,
    /// The first step size, enforced for models that cannot vary it.
    pub(crate) step_size: Option<f64>,
    pub(crate) model: M,
    /// Backing store of the pointers the string getter handed out; cleared by the next
    /// string get, so they outlive the "until the next call" the standards ask for.
    pub(crate) strings: Vec<CString>,
    /// Saved FMU states, keyed by the address handed to the master. Owning them here means a
    /// pointer is only ever looked up, never dereferenced: a stale or foreign pointer is
    /// refused instead of read, and freeing the instance frees what the master forgot.
    pub(crate) saved: HashMap<usize, Box<Saved<M, S>>>,
}

impl<M: FmuModel, S: Machine> Instance<M, S> {
    pub(crate) fn new(log: Logger, resources: Option<PathBuf>) -> Result<Self, ModelError> {
        let model = M::instantiate(resources.as_deref())?;
        log.trace(|| {
            format!(
                "{}: {} ({} {}), resources {}",
                S::INSTANTIATE,
                M::INFO.model_identifier,
                S::TOKEN,
                guid::<M>(),
                resources
                    .as_deref()
                    .map_or("none".to_string(), |p| p.display().to_string())
            )
        });
        Ok(Instance {
            log,
            resources,
            state: S::INSTANTIATED,
            start_time: 0.0,
            stop_time: None,
            time: 0.0,
            step_size: None,
            model,
            strings: Vec::new(),
            saved: HashMap::new(),
        })
    }

    /// The state check every call starts with: inlined into every call, the refusal kept out
    /// of line (it is the rare path).
    #[inline]
    pub(crate) fn enter(&mut self, call: S::Call) -> bool {
        self.log.trace(|| S::call_name(call));
        if S::allowed(call, self.state) {
            return true;
        }
        self.refuse(call)
    }

    #[cold]
    #[inline(never)]
    fn refuse(&mut self, call: S::Call) -> bool {
        let message = format!(
            "illegal call sequence: {} in state {}",
            S::call_name(call),
            self.state.state_name()
        );
        self.log.error(&message);
        self.enter_error();
        false
    }

    fn enter_error(&mut self) {
        if self.state != S::FATAL {
            self.state = S::ERROR;
        }
    }

    /// Logs `message` under the function's name and answers with an error.
    pub(crate) fn fail(&mut self, call: S::Call, message: impl Display) -> Status {
        self.log
            .error(&format!("{}: {message}", S::call_name(call)));
        self.enter_error();
        Status::Error
    }

    pub(crate) fn null(&mut self, call: S::Call, argument: &str) -> Status {
        self.fail(call, format_args!("{argument} is NULL"))
    }
}
