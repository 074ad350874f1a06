//! The version-neutral instance: [`Instance`], one model value with the bookkeeping both
//! faces share (life-cycle state, experiment times, logger, strings handed out, saved FMU
//! states), moving through the one [`State`] machine of both versions and checking each
//! call against the face's matrix over it ([`Machine`], `machine.rs`); the calls
//! both versions answer alike ([`LifeCycle`]) and the parts of the others they share (the
//! experiment's checks, the step). The FMU-state calls are a further `impl` block in
//! `fmu_state_api.rs`; each face's values and call mapping are `impl` blocks on its own
//! instantiation (`instance.rs`, `fmi3/instance.rs`).
//!
//! Error policy, for both versions: every call answered with an error puts the instance in
//! the `Error` state, and no refused call changes a value, the time or the model:
//! each call checks everything before it writes anything.

use crate::assign::{no_getter, FAST_VALUES};
use crate::fmu_state_bytes::Saved;
use crate::guid::guid;
use crate::log::Logger;
use crate::machine::{Machine, State};
use crate::model::{FmuModel, ModelError, StepOutcome};
use crate::status::Status;
use crate::time::time_tolerance;
use crate::variables::{Access, Variable};
use std::collections::HashMap;
use std::ffi::{CStr, CString};
use std::fmt::Display;
use std::marker::PhantomData;
use std::path::PathBuf;

/// The calls both versions answer alike, a supertrait of each face's `AnyInstance` as
/// `FmuStates` is. Slices and references stand for the master's arrays and out-parameters;
/// `None` means the master passed NULL where something was needed, which the instance
/// reports after its state check.
pub(crate) trait LifeCycle {
    type Call;
    fn set_debug_logging(&mut self, on: bool, categories: Option<&[Option<&CStr>]>) -> Status;
    fn exit_initialization_mode(&mut self) -> Status;
    fn terminate(&mut self) -> Status;
    fn reset(&mut self) -> Status;
    /// True when freeing the instance is allowed; the caller then drops it.
    fn may_free(&mut self) -> bool;
    /// A panic escaped the model: log it and refuse everything but freeing the instance.
    fn panicked(&mut self, call: Self::Call, message: &str);
    /// A function this FMU declares absent: an error with the reason the state machine's
    /// table gives, after the state check if some state allows the call.
    fn unsupported(&mut self, call: Self::Call) -> Status;
}

/// One instance of the model `M` under the calling-sequence matrix `S` of one FMI version.
pub(crate) struct Instance<M: FmuModel, S: Machine> {
    pub(crate) log: Logger,
    pub(crate) resources: Option<PathBuf>,
    pub(crate) state: State,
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
    pub(crate) saved: HashMap<usize, Box<Saved<M>>>,
    face: PhantomData<S>,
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
            state: State::Instantiated,
            start_time: 0.0,
            stop_time: None,
            time: 0.0,
            step_size: None,
            model,
            strings: Vec::new(),
            saved: HashMap::new(),
            face: PhantomData,
        })
    }

    /// The state check every call starts with: inlined into every call (always: a call of
    /// its own costs the step's three calls more than the check), the refusal kept out of
    /// line (it is the rare path).
    #[inline(always)]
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
            S::state_name(self.state)
        );
        self.log.error(&message);
        self.enter_error();
        false
    }

    fn enter_error(&mut self) {
        if self.state != State::Fatal {
            self.state = State::Error;
        }
    }

    /// Whether the instance is in configuration mode (FMI 3.0), where only structural
    /// parameters can be set; a constant `false` for a version without it.
    #[inline(always)]
    pub(crate) fn configuring(&self) -> bool {
        S::CONFIGURES && self.state == State::ConfigurationMode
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

    /// The experiment's times, checked, from fmi2SetupExperiment or
    /// fmi3EnterInitializationMode (after the caller's state check).
    pub(crate) fn setup(
        &mut self,
        call: S::Call,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Status {
        if !start_time.is_finite() {
            return self.fail(call, format_args!("startTime = {start_time} is not finite"));
        }
        if let Some(stop) = stop_time {
            if !stop.is_finite() || stop < start_time {
                return self.fail(
                    call,
                    format_args!("stopTime = {stop} must be finite and ≥ startTime = {start_time}"),
                );
            }
        }
        self.start_time = start_time;
        self.time = start_time;
        self.stop_time = stop_time;
        Status::Ok
    }

    /// Enters initialization mode (after the caller's state check).
    pub(crate) fn initialize(&mut self) -> Status {
        self.state = State::InitializationMode;
        self.model.refresh_outputs();
        Status::Ok
    }

    /// The step from `t` to `t + h`, after the caller's state check: every argument is
    /// checked before the model steps, and the time moves only if it stepped.
    #[inline]
    pub(crate) fn step(&mut self, call: S::Call, t: f64, h: f64) -> Status {
        if !t.is_finite() {
            return self.fail(
                call,
                format_args!("currentCommunicationPoint = {t} is not finite"),
            );
        }
        if !(h.is_finite() && h > 0.0) {
            return self.fail(
                call,
                format_args!("communicationStepSize = {h} must be finite and > 0"),
            );
        }
        if (t - self.time).abs() > time_tolerance(self.time) {
            let expected = self.time;
            return self.fail(
                call,
                format_args!(
                    "currentCommunicationPoint = {t} is not where the last step ended \
                     ({expected}); every step must start where the previous one ended"
                ),
            );
        }
        if !M::INFO.can_handle_variable_communication_step_size {
            if let Some(h0) = self.step_size {
                if (h - h0).abs() > 1e-9 * h0 {
                    return self.fail(
                        call,
                        format_args!(
                            "communicationStepSize = {h} differs from the first step's {h0}; \
                             this FMU needs a constant step size \
                             (canHandleVariableCommunicationStepSize = false)"
                        ),
                    );
                }
            }
        }
        let end = t + h;
        if let Some(stop) = self.stop_time {
            if end > stop + time_tolerance(stop) {
                return self.fail(
                    call,
                    format_args!(
                        "the step would end at {end}, past stopTime = {stop} \
                         given to {}",
                        S::STOP_TIME_FROM
                    ),
                );
            }
        }
        let status = match self.model.do_step(t, h, &mut self.log) {
            StepOutcome::Ok => Status::Ok,
            StepOutcome::Warning => Status::Warning,
            StepOutcome::Error(message) => return self.fail(call, message),
        };
        self.time = end;
        self.step_size.get_or_insert(h);
        status
    }
}

impl<M: FmuModel, S: Machine> LifeCycle for Instance<M, S> {
    type Call = S::Call;

    fn set_debug_logging(&mut self, on: bool, categories: Option<&[Option<&CStr>]>) -> Status {
        let call = S::CALLS.set_debug_logging;
        if !self.enter(call) {
            return Status::Error;
        }
        let Some(categories) = categories else {
            return self.null(call, "categories[] with nCategories > 0");
        };
        let mut names = Vec::with_capacity(categories.len());
        for (i, c) in categories.iter().enumerate() {
            match c.map(|c| c.to_str()) {
                None => return self.null(call, &format!("categories[{i}]")),
                Some(Err(_)) => {
                    return self.fail(call, format_args!("categories[{i}] is not UTF-8"))
                }
                Some(Ok(name)) => names.push(name),
            }
        }
        match self.log.set_debug_logging(on, &names) {
            Ok(()) => Status::Ok,
            Err(message) => self.fail(call, message),
        }
    }

    fn exit_initialization_mode(&mut self) -> Status {
        let call = S::CALLS.exit_initialization_mode;
        if !self.enter(call) {
            return Status::Error;
        }
        // On Err the instance goes to Error, not back to InitializationMode: the standards
        // allow nothing but reading, a saved state, reset or free after an error. A master
        // that wants to retry resets (start values back) or restores a state it saved in
        // initialization mode, fixes the parameter and exits again. Without event mode
        // (FMI 3.0's eventModeUsed = false) the instance goes straight to stepping.
        match self.model.exit_initialization(self.start_time) {
            Ok(()) => {
                self.state = State::StepMode;
                self.time = self.start_time;
                Status::Ok
            }
            Err(message) => self.fail(call, message),
        }
    }

    fn terminate(&mut self) -> Status {
        if !self.enter(S::CALLS.terminate) {
            return Status::Error;
        }
        self.state = State::Terminated;
        Status::Ok
    }

    fn reset(&mut self) -> Status {
        let call = S::CALLS.reset;
        if !self.enter(call) {
            return Status::Error;
        }
        match M::instantiate(self.resources.as_deref()) {
            Ok(model) => {
                self.model = model;
                self.state = State::Instantiated;
                self.start_time = 0.0;
                self.time = 0.0;
                self.stop_time = None;
                self.step_size = None;
                self.strings.clear();
                Status::Ok
            }
            Err(message) => self.fail(call, message),
        }
    }

    fn may_free(&mut self) -> bool {
        self.enter(S::CALLS.free_instance)
    }

    fn unsupported(&mut self, call: S::Call) -> Status {
        let why = S::absent(call);
        if let (Some(why), false) = (why, S::allowed_somewhere(call)) {
            return self.fail(call, why);
        }
        if !self.enter(call) {
            return Status::Error;
        }
        self.fail(call, why.unwrap_or("not supported by this FMU"))
    }

    fn panicked(&mut self, call: S::Call, message: &str) {
        self.state = State::Fatal;
        self.log.fatal(&format!(
            "{}: internal error: {message}; the instance can only be freed",
            S::call_name(call)
        ));
    }
}

impl<M: FmuModel, S: Machine> Instance<M, S> {
    /// The fast path of the Real (Float64) get, the other call of every step, for both
    /// versions: every value reference checked (a Real of the table) and its getter kept
    /// before the first value is written, as the general get does. False, with nothing
    /// written, for a call the general get makes itself: one it refuses (it names the
    /// reason; FMI 3.0's `time`, one past the table, is among them) and one of more than
    /// [`FAST_VALUES`] values.
    #[inline]
    pub(crate) fn get_reals(&self, vr: &[u32], dst: &mut [f64]) -> bool {
        if vr.len() > FAST_VALUES {
            return false;
        }
        let table = M::VARIABLES;
        let mut getters: [fn(&M) -> f64; FAST_VALUES] = [no_getter::<M>; FAST_VALUES];
        for (&r, slot) in vr.iter().zip(&mut getters) {
            match table.get(r as usize) {
                Some(Variable {
                    access: Access::Real(get, _),
                    ..
                }) => *slot = *get,
                _ => return false,
            }
        }
        let model = &self.model;
        for (value, get) in dst.iter_mut().zip(&getters[..vr.len()]) {
            *value = get(model);
        }
        true
    }
}
