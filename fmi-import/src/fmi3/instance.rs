//! One FMI 3.0 Co-Simulation instance of a loaded library.
//!
//! As in the FMI 2.0 [`crate::Instance`], every wrapper returns the raw [`Status`] the FMU
//! answered, errors included (the FMI 3.0 statuses `fmi3OK` … `fmi3Fatal` have the values of
//! their FMI 2.0 namesakes).

use std::ffi::{c_char, CString};
use std::path::Path;
use std::ptr;
use std::sync::{Arc, Mutex};

use super::ffi::{
    fmi3FMUState, fmi3Instance, fmi3InstanceEnvironment, fmi3LogMessageCallback, fmi3Status,
    fmi3String, Functions,
};
use super::Library3;
use crate::fmu_state::{self, FmuStateCalls, State};
use crate::loaded::{c_str_to_string, same_length};
use crate::{Error, LogLine, LogSink, Status};

/// An `fmi3Status` as a [`Status`]; anything outside `fmi3OK` … `fmi3Fatal` stays a number.
#[inline]
pub fn status3(raw: fmi3Status) -> Status {
    Status::from_raw3(raw)
}

/// Where the logger of one instance records its messages, with the instance's name (FMI
/// 3.0's logger is not given it); boxed, since its address is the instance environment.
#[derive(Debug)]
struct Sink3 {
    instance: String,
    log: Box<LogSink>,
}

/// The recording `fmi3LogMessageCallback`: unlike FMI 2.0's, not variadic, so plain Rust.
///
/// # Safety
///
/// `env` is a live [`Sink3`]; the strings are NULL or NUL-terminated.
unsafe extern "C" fn record_message(
    env: fmi3InstanceEnvironment,
    status: fmi3Status,
    category: fmi3String,
    message: fmi3String,
) {
    if env.is_null() {
        return;
    }
    // SAFETY: the FMU passes back the environment it was given: the instance's boxed sink.
    let sink = unsafe { &*(env as *const Sink3) };
    // SAFETY: NULL or NUL-terminated, by the FMI 3.0 contract.
    let (category, message) = unsafe {
        (
            c_str_to_string(category).unwrap_or_default(),
            c_str_to_string(message).unwrap_or_default(),
        )
    };
    sink.log.record(LogLine {
        instance: sink.instance.clone(),
        status: status3(status),
        category,
        message,
    });
}

/// What `fmi3DoStep` answered: its status and its out-arguments.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DoStep {
    /// The returned status.
    pub status: Status,
    /// `eventHandlingNeeded`.
    pub event_handling_needed: bool,
    /// `terminateSimulation`.
    pub terminate_simulation: bool,
    /// `earlyReturn`.
    pub early_return: bool,
    /// `lastSuccessfulTime`.
    pub last_successful_time: f64,
}

/// A live `fmi3Instance` from `fmi3InstantiateCoSimulation`, freed with `fmi3FreeInstance`
/// on drop. `Send` but not `Sync`, which keeps calls from overlapping.
#[derive(Debug)]
pub struct Instance3 {
    library: Library3,
    instance: fmi3Instance,
    name: String,
    sink: Box<Sink3>,
    _strings: (CString, CString, Option<CString>),
}

// SAFETY: the instance pointer is only used through &Instance3, which is not Sync, so calls
// never overlap; FMI 3.0 does not tie an instance to a thread. The record is behind a Mutex.
unsafe impl Send for Instance3 {}

impl Instance3 {
    pub(crate) fn new(
        library: Library3,
        instance_name: &str,
        instantiation_token: &str,
        resource_path: Option<&Path>,
        logging_on: bool,
        logger: Option<(fmi3InstanceEnvironment, fmi3LogMessageCallback)>,
    ) -> Result<Instance3, Error> {
        let name_c = CString::new(instance_name)?;
        let token_c = CString::new(instantiation_token)?;
        let resource_c = resource_path
            .map(native_path_bytes)
            .transpose()?
            .map(CString::new)
            .transpose()?;
        let sink = Box::new(Sink3 {
            instance: instance_name.to_owned(),
            log: LogSink::new(),
        });
        let (env, log_message) = logger.unwrap_or((
            (&*sink as *const Sink3).cast_mut().cast(),
            record_message as fmi3LogMessageCallback,
        ));
        // SAFETY: the strings are NUL-terminated and kept alive in the instance, as is the
        // boxed sink the default environment points at; a caller's logger is valid for the
        // instance's life by the contract of instantiate_co_simulation_with_logger.
        let instance = unsafe {
            (library.functions().instantiate_co_simulation)(
                name_c.as_ptr(),
                token_c.as_ptr(),
                resource_c.as_ref().map_or(ptr::null(), |r| r.as_ptr()),
                false,
                logging_on,
                false,
                false,
                ptr::null(),
                0,
                env,
                Some(log_message),
                None,
            )
        };
        if instance.is_null() {
            let log = sink.log.take();
            return Err(Error::Instantiate3 {
                instance_name: instance_name.to_owned(),
                log,
            });
        }
        Ok(Instance3 {
            library,
            instance,
            name: instance_name.to_owned(),
            sink,
            _strings: (name_c, token_c, resource_c),
        })
    }

    /// The instance name given to `fmi3InstantiateCoSimulation`.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The library this instance came from.
    pub fn library(&self) -> &Library3 {
        &self.library
    }

    /// The raw function table; see [`Instance3::raw`].
    pub fn functions(&self) -> &Functions {
        self.library.functions()
    }

    /// The raw `fmi3Instance`, for calls the wrappers would refuse. Calling
    /// `fmi3FreeInstance` on it is a double free when the `Instance3` drops.
    pub fn raw(&self) -> fmi3Instance {
        self.instance
    }

    /// Every message logged so far (a copy; the record is kept).
    pub fn log_lines(&self) -> Vec<LogLine> {
        self.sink.log.lines()
    }

    /// Every message logged so far, clearing the record.
    pub fn take_log(&self) -> Vec<LogLine> {
        self.sink.log.take()
    }

    /// The shared record of log lines.
    pub fn log_handle(&self) -> Arc<Mutex<Vec<LogLine>>> {
        self.sink.log.handle()
    }

    /// `fmi3SetDebugLogging`. Fails before calling the FMU only if a category contains NUL.
    pub fn set_debug_logging(
        &self,
        logging_on: bool,
        categories: &[&str],
    ) -> Result<Status, Error> {
        let owned = categories
            .iter()
            .map(|c| CString::new(*c))
            .collect::<Result<Vec<_>, _>>()?;
        let pointers: Vec<*const c_char> = owned.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: pointers.len() NUL-terminated strings that outlive the call.
        Ok(status3(unsafe {
            (self.functions().set_debug_logging)(
                self.instance,
                logging_on,
                pointers.len(),
                pointers.as_ptr(),
            )
        }))
    }

    /// `fmi3EnterInitializationMode`; `None` means "not defined".
    pub fn enter_initialization_mode(
        &self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Status {
        // SAFETY: plain values; the instance is live.
        status3(unsafe {
            (self.functions().enter_initialization_mode)(
                self.instance,
                tolerance.is_some(),
                tolerance.unwrap_or(0.0),
                start_time,
                stop_time.is_some(),
                stop_time.unwrap_or(0.0),
            )
        })
    }

    /// `fmi3ExitInitializationMode`.
    pub fn exit_initialization_mode(&self) -> Status {
        // SAFETY: the instance is live.
        status3(unsafe { (self.functions().exit_initialization_mode)(self.instance) })
    }

    /// `fmi3Terminate`.
    pub fn terminate(&self) -> Status {
        // SAFETY: the instance is live.
        status3(unsafe { (self.functions().terminate)(self.instance) })
    }

    /// `fmi3Reset`.
    pub fn reset(&self) -> Status {
        // SAFETY: the instance is live.
        status3(unsafe { (self.functions().reset)(self.instance) })
    }

    /// `fmi3DoStep`, with its out-arguments. Inlined, so that a caller reading only some of
    /// them does not pay for copying the others out (a master of fixed steps reads the status
    /// and checks three flags).
    #[inline]
    pub fn do_step(
        &self,
        current_communication_point: f64,
        communication_step_size: f64,
        no_set_fmu_state_prior_to_current_point: bool,
    ) -> DoStep {
        let mut event_handling_needed = false;
        let mut terminate_simulation = false;
        let mut early_return = false;
        let mut last_successful_time = 0.0;
        // SAFETY: plain values and pointers to locals; the instance is live.
        let raw = unsafe {
            (self.functions().do_step)(
                self.instance,
                current_communication_point,
                communication_step_size,
                no_set_fmu_state_prior_to_current_point,
                &mut event_handling_needed,
                &mut terminate_simulation,
                &mut early_return,
                &mut last_successful_time,
            )
        };
        DoStep {
            status: status3(raw),
            event_handling_needed,
            terminate_simulation,
            early_return,
            last_successful_time,
        }
    }

    /// `fmi3GetFloat64` of scalars.
    ///
    /// # Panics
    ///
    /// If `vrs` and `values` differ in length (so for every getter and setter).
    pub fn get_float64(&self, vrs: &[u32], values: &mut [f64]) -> Status {
        same_length("fmi3GetFloat64", vrs.len(), values.len());
        // SAFETY: both arrays have vrs.len() elements.
        status3(unsafe {
            (self.functions().get_float64)(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                values.as_mut_ptr(),
                values.len(),
            )
        })
    }

    /// `fmi3SetFloat64` of scalars.
    pub fn set_float64(&self, vrs: &[u32], values: &[f64]) -> Status {
        same_length("fmi3SetFloat64", vrs.len(), values.len());
        // SAFETY: both arrays have vrs.len() elements.
        status3(unsafe {
            (self.functions().set_float64)(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        })
    }

    /// `fmi3GetInt32` of scalars.
    pub fn get_int32(&self, vrs: &[u32], values: &mut [i32]) -> Status {
        same_length("fmi3GetInt32", vrs.len(), values.len());
        // SAFETY: both arrays have vrs.len() elements.
        status3(unsafe {
            (self.functions().get_int32)(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                values.as_mut_ptr(),
                values.len(),
            )
        })
    }

    /// `fmi3SetInt32` of scalars.
    pub fn set_int32(&self, vrs: &[u32], values: &[i32]) -> Status {
        same_length("fmi3SetInt32", vrs.len(), values.len());
        // SAFETY: both arrays have vrs.len() elements.
        status3(unsafe {
            (self.functions().set_int32)(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        })
    }

    /// `fmi3GetBoolean` of scalars (C `bool` is Rust's `bool`: no conversion, no allocation;
    /// the FMU, as `fmi3Boolean` requires, writes 0 or 1 only).
    pub fn get_boolean(&self, vrs: &[u32], values: &mut [bool]) -> Status {
        same_length("fmi3GetBoolean", vrs.len(), values.len());
        // SAFETY: both arrays have vrs.len() elements.
        status3(unsafe {
            (self.functions().get_boolean)(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                values.as_mut_ptr(),
                values.len(),
            )
        })
    }

    /// `fmi3SetBoolean` of scalars.
    pub fn set_boolean(&self, vrs: &[u32], values: &[bool]) -> Status {
        same_length("fmi3SetBoolean", vrs.len(), values.len());
        // SAFETY: both arrays have vrs.len() elements.
        status3(unsafe {
            (self.functions().set_boolean)(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        })
    }

    /// `fmi3GetString` of scalars, copied (NULL becomes `None`).
    pub fn get_string(&self, vrs: &[u32], values: &mut [Option<String>]) -> Status {
        same_length("fmi3GetString", vrs.len(), values.len());
        let mut pointers: Vec<fmi3String> = vec![ptr::null(); vrs.len()];
        // SAFETY: both arrays have vrs.len() elements.
        let status = status3(unsafe {
            (self.functions().get_string)(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                pointers.as_mut_ptr(),
                pointers.len(),
            )
        });
        for (value, &p) in values.iter_mut().zip(&pointers) {
            // SAFETY: NULL or a string the FMU keeps valid until its next call.
            *value = unsafe { c_str_to_string(p) };
        }
        status
    }

    /// `fmi3SetString` of scalars. Fails before calling the FMU only if a value contains NUL.
    pub fn set_string(&self, vrs: &[u32], values: &[&str]) -> Result<Status, Error> {
        same_length("fmi3SetString", vrs.len(), values.len());
        let owned = values
            .iter()
            .map(|v| CString::new(*v))
            .collect::<Result<Vec<_>, _>>()?;
        let pointers: Vec<fmi3String> = owned.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: both arrays have vrs.len() elements; the strings outlive the call.
        Ok(status3(unsafe {
            (self.functions().set_string)(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                pointers.as_ptr(),
                pointers.len(),
            )
        }))
    }

    /// `fmi3GetFMUState` into a new state, owned by the returned handle.
    pub fn get_fmu_state(&self) -> (Status, Option<FmuState3<'_>>) {
        fmu_state::get(self)
    }

    /// `fmi3GetFMUState` into an existing state (the FMU overwrites it).
    ///
    /// # Panics
    ///
    /// If `state` belongs to another instance (so for every call on a state).
    pub fn update_fmu_state(&self, state: &mut FmuState3<'_>) -> Status {
        fmu_state::update(self, state)
    }

    /// `fmi3SetFMUState`.
    pub fn set_fmu_state(&self, state: &FmuState3<'_>) -> Status {
        fmu_state::set(self, state)
    }

    /// `fmi3FreeFMUState`, with its status (dropping the state frees it too, silently).
    pub fn free_fmu_state(&self, state: FmuState3<'_>) -> Status {
        fmu_state::free(self, state)
    }

    /// `fmi3SerializedFMUStateSize` then `fmi3SerializeFMUState`; the bytes are empty unless
    /// both succeed.
    pub fn serialize_fmu_state(&self, state: &FmuState3<'_>) -> (Status, Vec<u8>) {
        fmu_state::serialize(self, state)
    }

    /// `fmi3DeserializeFMUState` into a new state.
    pub fn deserialize_fmu_state(&self, bytes: &[u8]) -> (Status, Option<FmuState3<'_>>) {
        fmu_state::deserialize(self, bytes)
    }
}

impl FmuStateCalls for Instance3 {
    fn instance_name(&self) -> &str {
        &self.name
    }
    unsafe fn raw_get(&self, state: &mut fmi3FMUState) -> Status {
        // SAFETY: forwarded contract; the instance is live.
        status3(unsafe { (self.functions().get_fmu_state)(self.instance, state) })
    }
    unsafe fn raw_set(&self, state: fmi3FMUState) -> Status {
        // SAFETY: forwarded contract; the instance is live.
        status3(unsafe { (self.functions().set_fmu_state)(self.instance, state) })
    }
    unsafe fn raw_free(&self, state: &mut fmi3FMUState) -> Status {
        // SAFETY: forwarded contract; the instance is live.
        status3(unsafe { (self.functions().free_fmu_state)(self.instance, state) })
    }
    unsafe fn raw_size(&self, state: fmi3FMUState, size: &mut usize) -> Status {
        let f = self.functions().serialized_fmu_state_size;
        // SAFETY: forwarded contract; size is a valid place for the answer.
        status3(unsafe { f(self.instance, state, size) })
    }
    unsafe fn raw_serialize(&self, state: fmi3FMUState, bytes: &mut [u8]) -> Status {
        let f = self.functions().serialize_fmu_state;
        // SAFETY: forwarded contract; bytes has exactly its length of writable bytes.
        status3(unsafe { f(self.instance, state, bytes.as_mut_ptr(), bytes.len()) })
    }
    unsafe fn raw_deserialize(&self, bytes: &[u8], state: &mut fmi3FMUState) -> Status {
        let f = self.functions().deserialize_fmu_state;
        // SAFETY: forwarded contract; bytes is readable for its length.
        status3(unsafe { f(self.instance, bytes.as_ptr(), bytes.len(), state) })
    }
}

impl Drop for Instance3 {
    fn drop(&mut self) {
        // SAFETY: live and freed exactly once; every FmuState3 borrows self, so none is left.
        unsafe { (self.functions().free_instance)(self.instance) }
    }
}

/// An FMU state of one [`Instance3`], freed with `fmi3FreeFMUState` on drop.
pub type FmuState3<'a> = State<'a, Instance3>;

/// A path as the FMU's C code reads it: its bytes on Unix, UTF-8 on Windows (FMI 3.0's
/// `resourcePath` is a UTF-8 string).
fn native_path_bytes(path: &Path) -> Result<Vec<u8>, Error> {
    #[cfg(unix)]
    {
        Ok(std::os::unix::ffi::OsStrExt::as_bytes(path.as_os_str()).to_vec())
    }
    #[cfg(windows)]
    {
        path.to_str()
            .map(|s| s.as_bytes().to_vec())
            .ok_or_else(|| Error::Load {
                path: path.to_path_buf(),
                message: "the resource path is not Unicode".into(),
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmi3::ffi;

    #[test]
    fn fmi3_statuses_keep_their_names_and_values() {
        assert_eq!(status3(ffi::fmi3Discard), Status::Discard);
        assert_eq!(status3(5), Status::Unknown(5), "FMI 3.0 has no fmi3Pending");
        let err = status3(ffi::fmi3Error).check("fmi3DoStep").unwrap_err();
        assert_eq!(err.to_string(), "fmi3DoStep returned fmi3Error");
        let err = status3(9).check("fmi3DoStep").unwrap_err();
        assert_eq!(err.to_string(), "fmi3DoStep returned invalid fmi3Status 9");
    }
}
