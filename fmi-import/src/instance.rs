//! One Co-Simulation instance of a loaded FMU.
//!
//! Every wrapper returns the raw [`Status`] the FMU answered, errors included,
//! so that callers (tests in particular) see exactly what happened. Where a
//! call also yields a value it returns `(Status, value)`; the value is
//! meaningful only if [`Status::is_success`].

use std::ffi::{c_int, CString};
use std::ptr;
use std::sync::{Arc, Mutex};

use crate::ffi::{self, fmi2Boolean, fmi2Component, fmi2FMUstate, Functions};
use crate::fmu_state::{self, FmuStateCalls, State};
use crate::loaded::{c_str_to_string, same_length};
use crate::{Error, Library, LogLine, LogSink, Status, StatusKind};

fn fmi_bool(value: bool) -> fmi2Boolean {
    if value {
        ffi::fmi2True
    } else {
        ffi::fmi2False
    }
}

/// A live `fmi2Component` created with `fmi2Instantiate(…, fmi2CoSimulation, …)`.
///
/// Freed with `fmi2FreeInstance` on drop. `Send` (FMI 2.0 allows an instance
/// to be driven from any thread as long as calls do not overlap) but not
/// `Sync`, which is what keeps calls from overlapping.
#[derive(Debug)]
pub struct Instance {
    library: Library,
    component: fmi2Component,
    name: String,
    // Boxed so their addresses survive moves of the Instance: the FMU may keep
    // the callbacks pointer, and the callbacks point at the sink.
    callbacks: Box<ffi::fmi2CallbackFunctions>,
    sink: Box<LogSink>,
    // Some FMUs keep the pointers they were instantiated with instead of
    // copying the strings.
    _strings: (CString, CString, Option<CString>),
}

// SAFETY: the component pointer is only used through &Instance, and Instance
// is not Sync, so calls never overlap; FMI 2.0 does not tie an instance to the
// thread that created it. The log sink is behind a Mutex.
unsafe impl Send for Instance {}

impl Instance {
    pub(crate) fn new(
        library: Library,
        instance_name: &str,
        guid: &str,
        resource_uri: Option<&str>,
        logging_on: bool,
        callbacks: Option<ffi::fmi2CallbackFunctions>,
    ) -> Result<Instance, Error> {
        let name_c = CString::new(instance_name)?;
        let guid_c = CString::new(guid)?;
        let resource_c = resource_uri.map(CString::new).transpose()?;
        let sink = LogSink::new();
        let callbacks = Box::new(callbacks.unwrap_or_else(|| sink.callbacks()));
        // SAFETY: every string is NUL-terminated and, like the callbacks
        // (which point at the boxed sink), kept alive in the returned Instance
        // for as long as the component exists.
        let component = unsafe {
            (library.functions().instantiate)(
                name_c.as_ptr(),
                ffi::fmi2CoSimulation,
                guid_c.as_ptr(),
                resource_c.as_ref().map_or(ptr::null(), |r| r.as_ptr()),
                &*callbacks,
                ffi::fmi2False,
                fmi_bool(logging_on),
            )
        };
        if component.is_null() {
            return Err(Error::Instantiate {
                instance_name: instance_name.to_owned(),
                log: sink.take(),
            });
        }
        Ok(Instance {
            library,
            component,
            name: instance_name.to_owned(),
            callbacks,
            sink,
            _strings: (name_c, guid_c, resource_c),
        })
    }

    /// The instance name given to `fmi2Instantiate`.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The library this instance came from.
    pub fn library(&self) -> &Library {
        &self.library
    }

    /// The raw function table; see [`Instance::component`].
    pub fn functions(&self) -> &Functions {
        self.library.functions()
    }

    /// The raw `fmi2Component`, for calling [`Instance::functions`] with
    /// arguments the safe wrappers would refuse. Calling
    /// `fmi2FreeInstance` on it is a double free when the Instance drops.
    pub fn component(&self) -> fmi2Component {
        self.component
    }

    /// The callbacks the instance was created with; `component_environment`
    /// is this instance's log sink, so calling `logger` records a line here.
    pub fn callbacks(&self) -> &ffi::fmi2CallbackFunctions {
        &self.callbacks
    }

    /// Every message logged so far (a copy; the record is kept).
    pub fn log_lines(&self) -> Vec<LogLine> {
        self.sink.lines()
    }

    /// Every message logged so far, clearing the record.
    pub fn take_log(&self) -> Vec<LogLine> {
        self.sink.take()
    }

    /// The shared record of log lines, for reading while the instance is busy elsewhere.
    pub fn log_handle(&self) -> Arc<Mutex<Vec<LogLine>>> {
        self.sink.handle()
    }

    /// `fmi2SetDebugLogging`. Fails before calling the FMU only if a category
    /// contains a NUL byte.
    pub fn set_debug_logging(
        &self,
        logging_on: bool,
        categories: &[&str],
    ) -> Result<Status, Error> {
        let owned = categories
            .iter()
            .map(|c| CString::new(*c))
            .collect::<Result<Vec<_>, _>>()?;
        let pointers: Vec<ffi::fmi2String> = owned.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: pointers holds pointers.len() NUL-terminated strings that
        // outlive the call.
        let raw = unsafe {
            (self.functions().set_debug_logging)(
                self.component,
                fmi_bool(logging_on),
                pointers.len(),
                pointers.as_ptr(),
            )
        };
        Ok(Status::from_raw(raw))
    }

    /// `fmi2SetupExperiment`; `None` means "not defined".
    pub fn setup_experiment(
        &self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Status {
        // SAFETY: plain values; the component is live.
        Status::from_raw(unsafe {
            (self.functions().setup_experiment)(
                self.component,
                fmi_bool(tolerance.is_some()),
                tolerance.unwrap_or(0.0),
                start_time,
                fmi_bool(stop_time.is_some()),
                stop_time.unwrap_or(0.0),
            )
        })
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization_mode(&self) -> Status {
        // SAFETY: the component is live.
        Status::from_raw(unsafe { (self.functions().enter_initialization_mode)(self.component) })
    }

    /// `fmi2ExitInitializationMode`.
    pub fn exit_initialization_mode(&self) -> Status {
        // SAFETY: the component is live.
        Status::from_raw(unsafe { (self.functions().exit_initialization_mode)(self.component) })
    }

    /// `fmi2Terminate`.
    pub fn terminate(&self) -> Status {
        // SAFETY: the component is live.
        Status::from_raw(unsafe { (self.functions().terminate)(self.component) })
    }

    /// `fmi2Reset`.
    pub fn reset(&self) -> Status {
        // SAFETY: the component is live.
        Status::from_raw(unsafe { (self.functions().reset)(self.component) })
    }

    /// `fmi2DoStep`.
    pub fn do_step(
        &self,
        current_communication_point: f64,
        communication_step_size: f64,
        no_set_fmu_state_prior_to_current_point: bool,
    ) -> Status {
        // SAFETY: plain values; the component is live.
        Status::from_raw(unsafe {
            (self.functions().do_step)(
                self.component,
                current_communication_point,
                communication_step_size,
                fmi_bool(no_set_fmu_state_prior_to_current_point),
            )
        })
    }

    /// `fmi2CancelStep`.
    pub fn cancel_step(&self) -> Status {
        // SAFETY: the component is live.
        Status::from_raw(unsafe { (self.functions().cancel_step)(self.component) })
    }

    /// `fmi2GetReal`.
    ///
    /// # Panics
    ///
    /// If `vrs` and `values` differ in length.
    pub fn get_real(&self, vrs: &[u32], values: &mut [f64]) -> Status {
        same_length("fmi2GetReal", vrs.len(), values.len());
        // SAFETY: both arrays have vrs.len() elements.
        Status::from_raw(unsafe {
            (self.functions().get_real)(
                self.component,
                vrs.as_ptr(),
                vrs.len(),
                values.as_mut_ptr(),
            )
        })
    }

    /// `fmi2SetReal`.
    ///
    /// # Panics
    ///
    /// If `vrs` and `values` differ in length.
    pub fn set_real(&self, vrs: &[u32], values: &[f64]) -> Status {
        same_length("fmi2SetReal", vrs.len(), values.len());
        // SAFETY: both arrays have vrs.len() elements.
        Status::from_raw(unsafe {
            (self.functions().set_real)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr())
        })
    }

    /// `fmi2GetInteger`.
    ///
    /// # Panics
    ///
    /// If `vrs` and `values` differ in length.
    pub fn get_integer(&self, vrs: &[u32], values: &mut [i32]) -> Status {
        same_length("fmi2GetInteger", vrs.len(), values.len());
        // SAFETY: both arrays have vrs.len() elements; i32 is c_int here.
        Status::from_raw(unsafe {
            (self.functions().get_integer)(
                self.component,
                vrs.as_ptr(),
                vrs.len(),
                values.as_mut_ptr(),
            )
        })
    }

    /// `fmi2SetInteger`.
    ///
    /// # Panics
    ///
    /// If `vrs` and `values` differ in length.
    pub fn set_integer(&self, vrs: &[u32], values: &[i32]) -> Status {
        same_length("fmi2SetInteger", vrs.len(), values.len());
        // SAFETY: both arrays have vrs.len() elements; i32 is c_int here.
        Status::from_raw(unsafe {
            (self.functions().set_integer)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr())
        })
    }

    /// `fmi2GetBoolean`; any non-zero `fmi2Boolean` reads as `true`.
    ///
    /// # Panics
    ///
    /// If `vrs` and `values` differ in length.
    pub fn get_boolean(&self, vrs: &[u32], values: &mut [bool]) -> Status {
        same_length("fmi2GetBoolean", vrs.len(), values.len());
        let mut raw = vec![ffi::fmi2False; vrs.len()];
        // SAFETY: both arrays have vrs.len() elements.
        let status = Status::from_raw(unsafe {
            (self.functions().get_boolean)(
                self.component,
                vrs.as_ptr(),
                vrs.len(),
                raw.as_mut_ptr(),
            )
        });
        for (value, raw) in values.iter_mut().zip(raw) {
            *value = raw != ffi::fmi2False;
        }
        status
    }

    /// `fmi2SetBoolean`.
    ///
    /// # Panics
    ///
    /// If `vrs` and `values` differ in length.
    pub fn set_boolean(&self, vrs: &[u32], values: &[bool]) -> Status {
        same_length("fmi2SetBoolean", vrs.len(), values.len());
        let raw: Vec<fmi2Boolean> = values.iter().map(|&v| fmi_bool(v)).collect();
        // SAFETY: both arrays have vrs.len() elements.
        Status::from_raw(unsafe {
            (self.functions().set_boolean)(self.component, vrs.as_ptr(), vrs.len(), raw.as_ptr())
        })
    }

    /// `fmi2GetString`; the strings are copied at once (the FMU's pointers
    /// are only valid until its next call). A NULL string reads as `None`.
    ///
    /// # Panics
    ///
    /// If `vrs` and `values` differ in length.
    pub fn get_string(&self, vrs: &[u32], values: &mut [Option<String>]) -> Status {
        same_length("fmi2GetString", vrs.len(), values.len());
        let mut raw: Vec<ffi::fmi2String> = vec![ptr::null(); vrs.len()];
        // SAFETY: both arrays have vrs.len() elements.
        let status = Status::from_raw(unsafe {
            (self.functions().get_string)(self.component, vrs.as_ptr(), vrs.len(), raw.as_mut_ptr())
        });
        for (value, raw) in values.iter_mut().zip(raw) {
            // SAFETY: the FMU filled in NULL or NUL-terminated strings that are
            // valid until its next call, and they are copied before that.
            *value = unsafe { c_str_to_string(raw) };
        }
        status
    }

    /// `fmi2SetString`. Fails before calling the FMU only if a value contains
    /// a NUL byte.
    ///
    /// # Panics
    ///
    /// If `vrs` and `values` differ in length.
    pub fn set_string(&self, vrs: &[u32], values: &[&str]) -> Result<Status, Error> {
        same_length("fmi2SetString", vrs.len(), values.len());
        let owned = values
            .iter()
            .map(|v| CString::new(*v))
            .collect::<Result<Vec<_>, _>>()?;
        let pointers: Vec<ffi::fmi2String> = owned.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: both arrays have vrs.len() elements; the strings are
        // NUL-terminated and outlive the call (the FMU must copy them).
        Ok(Status::from_raw(unsafe {
            (self.functions().set_string)(
                self.component,
                vrs.as_ptr(),
                vrs.len(),
                pointers.as_ptr(),
            )
        }))
    }

    /// `fmi2GetDirectionalDerivative`.
    ///
    /// # Panics
    ///
    /// If `dv_known` does not match `known` or `dv_unknown` does not match `unknown` in length.
    pub fn get_directional_derivative(
        &self,
        unknown: &[u32],
        known: &[u32],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> Status {
        same_length("fmi2GetDirectionalDerivative", known.len(), dv_known.len());
        same_length(
            "fmi2GetDirectionalDerivative",
            unknown.len(),
            dv_unknown.len(),
        );
        // SAFETY: each array has the length passed with it.
        Status::from_raw(unsafe {
            (self.functions().get_directional_derivative)(
                self.component,
                unknown.as_ptr(),
                unknown.len(),
                known.as_ptr(),
                known.len(),
                dv_known.as_ptr(),
                dv_unknown.as_mut_ptr(),
            )
        })
    }

    /// `fmi2SetRealInputDerivatives`.
    ///
    /// # Panics
    ///
    /// If `vrs`, `orders` and `values` differ in length.
    pub fn set_real_input_derivatives(
        &self,
        vrs: &[u32],
        orders: &[i32],
        values: &[f64],
    ) -> Status {
        same_length("fmi2SetRealInputDerivatives", vrs.len(), orders.len());
        same_length("fmi2SetRealInputDerivatives", vrs.len(), values.len());
        // SAFETY: all three arrays have vrs.len() elements.
        Status::from_raw(unsafe {
            (self.functions().set_real_input_derivatives)(
                self.component,
                vrs.as_ptr(),
                vrs.len(),
                orders.as_ptr(),
                values.as_ptr(),
            )
        })
    }

    /// `fmi2GetRealOutputDerivatives`.
    ///
    /// # Panics
    ///
    /// If `vrs`, `orders` and `values` differ in length.
    pub fn get_real_output_derivatives(
        &self,
        vrs: &[u32],
        orders: &[i32],
        values: &mut [f64],
    ) -> Status {
        same_length("fmi2GetRealOutputDerivatives", vrs.len(), orders.len());
        same_length("fmi2GetRealOutputDerivatives", vrs.len(), values.len());
        // SAFETY: all three arrays have vrs.len() elements.
        Status::from_raw(unsafe {
            (self.functions().get_real_output_derivatives)(
                self.component,
                vrs.as_ptr(),
                vrs.len(),
                orders.as_ptr(),
                values.as_mut_ptr(),
            )
        })
    }

    /// `fmi2GetStatus`: the call's status and the status value read.
    pub fn get_status(&self, kind: StatusKind) -> (Status, Status) {
        let mut value = ffi::fmi2Status::default();
        // SAFETY: value is a valid place for one fmi2Status.
        let status =
            unsafe { (self.functions().get_status)(self.component, kind.to_raw(), &mut value) };
        (Status::from_raw(status), Status::from_raw(value))
    }

    /// `fmi2GetRealStatus`.
    pub fn get_real_status(&self, kind: StatusKind) -> (Status, f64) {
        let mut value = 0.0;
        // SAFETY: value is a valid place for one fmi2Real.
        let status = unsafe {
            (self.functions().get_real_status)(self.component, kind.to_raw(), &mut value)
        };
        (Status::from_raw(status), value)
    }

    /// `fmi2GetIntegerStatus`.
    pub fn get_integer_status(&self, kind: StatusKind) -> (Status, i32) {
        let mut value: c_int = 0;
        // SAFETY: value is a valid place for one fmi2Integer.
        let status = unsafe {
            (self.functions().get_integer_status)(self.component, kind.to_raw(), &mut value)
        };
        (Status::from_raw(status), value)
    }

    /// `fmi2GetBooleanStatus`.
    pub fn get_boolean_status(&self, kind: StatusKind) -> (Status, bool) {
        let mut value = ffi::fmi2False;
        // SAFETY: value is a valid place for one fmi2Boolean.
        let status = unsafe {
            (self.functions().get_boolean_status)(self.component, kind.to_raw(), &mut value)
        };
        (Status::from_raw(status), value != ffi::fmi2False)
    }

    /// `fmi2GetStringStatus`; a NULL string reads as `None`.
    pub fn get_string_status(&self, kind: StatusKind) -> (Status, Option<String>) {
        let mut value: ffi::fmi2String = ptr::null();
        // SAFETY: value is a valid place for one fmi2String.
        let status = unsafe {
            (self.functions().get_string_status)(self.component, kind.to_raw(), &mut value)
        };
        // SAFETY: the FMU wrote NULL or a NUL-terminated string valid until
        // its next call; it is copied now.
        (Status::from_raw(status), unsafe { c_str_to_string(value) })
    }

    /// `fmi2GetFMUstate` into a new state. The state is returned only if the
    /// call succeeded and produced one.
    pub fn get_fmu_state(&self) -> (Status, Option<FmuState<'_>>) {
        fmu_state::get(self)
    }

    /// `fmi2GetFMUstate` overwriting an existing state, as FMI 2.0 allows.
    ///
    /// # Panics
    ///
    /// If `state` belongs to another instance (so for every call on a state).
    pub fn update_fmu_state(&self, state: &mut FmuState<'_>) -> Status {
        fmu_state::update(self, state)
    }

    /// `fmi2SetFMUstate`.
    pub fn set_fmu_state(&self, state: &FmuState<'_>) -> Status {
        fmu_state::set(self, state)
    }

    /// `fmi2FreeFMUstate`, reporting its status (dropping the state frees it
    /// too, silently).
    pub fn free_fmu_state(&self, state: FmuState<'_>) -> Status {
        fmu_state::free(self, state)
    }

    /// `fmi2SerializedFMUstateSize`.
    pub fn serialized_fmu_state_size(&self, state: &FmuState<'_>) -> (Status, usize) {
        fmu_state::size(self, state)
    }

    /// `fmi2SerializedFMUstateSize` then `fmi2SerializeFMUstate`. The status
    /// is the size query's if that failed, else the serialisation's; the bytes
    /// are empty unless both succeed.
    pub fn serialize_fmu_state(&self, state: &FmuState<'_>) -> (Status, Vec<u8>) {
        fmu_state::serialize(self, state)
    }

    /// `fmi2DeSerializeFMUstate` into a new state.
    pub fn deserialize_fmu_state(&self, bytes: &[u8]) -> (Status, Option<FmuState<'_>>) {
        fmu_state::deserialize(self, bytes)
    }
}

impl FmuStateCalls for Instance {
    fn instance_name(&self) -> &str {
        &self.name
    }
    unsafe fn raw_get(&self, state: &mut fmi2FMUstate) -> Status {
        // SAFETY: forwarded contract; the component is live.
        Status::from_raw(unsafe { (self.functions().get_fmu_state)(self.component, state) })
    }
    unsafe fn raw_set(&self, state: fmi2FMUstate) -> Status {
        // SAFETY: forwarded contract; the component is live.
        Status::from_raw(unsafe { (self.functions().set_fmu_state)(self.component, state) })
    }
    unsafe fn raw_free(&self, state: &mut fmi2FMUstate) -> Status {
        // SAFETY: forwarded contract; the component is live.
        Status::from_raw(unsafe { (self.functions().free_fmu_state)(self.component, state) })
    }
    unsafe fn raw_size(&self, state: fmi2FMUstate, size: &mut usize) -> Status {
        // SAFETY: forwarded contract; size is valid for the answer.
        let f = self.functions().serialized_fmu_state_size;
        Status::from_raw(unsafe { f(self.component, state, size) })
    }
    unsafe fn raw_serialize(&self, state: fmi2FMUstate, bytes: &mut [u8]) -> Status {
        let f = self.functions().serialize_fmu_state;
        // SAFETY: forwarded contract; bytes has exactly its length of writable bytes.
        Status::from_raw(unsafe {
            f(
                self.component,
                state,
                bytes.as_mut_ptr().cast(),
                bytes.len(),
            )
        })
    }
    unsafe fn raw_deserialize(&self, bytes: &[u8], state: &mut fmi2FMUstate) -> Status {
        let f = self.functions().deserialize_fmu_state;
        // SAFETY: forwarded contract; bytes is readable for its length.
        Status::from_raw(unsafe { f(self.component, bytes.as_ptr().cast(), bytes.len(), state) })
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        // SAFETY: the component is live and freed exactly once; no FmuState
        // can outlive this (they borrow the Instance). The callbacks and the
        // sink are fields, so they are dropped only after this returns.
        unsafe { (self.functions().free_instance)(self.component) }
    }
}

/// An `fmi2FMUstate` owned by the importer, freed with `fmi2FreeFMUstate` on
/// drop. It borrows its instance, so it can neither outlive it nor cross threads.
pub type FmuState<'a> = State<'a, Instance>;
