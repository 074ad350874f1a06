//! The layer's C functions driven in-process by the importer the product's tests use
//! (`fmi_import::Library::in_process` over the functions `export_fmi2!` exported into this
//! test binary), with the importer's logger recording every line.

use crate::functions::*;
use crate::guid;
use crate::state_machine::Call;
use crate::tests::fixture::{Gain, Lag};
use crate::types::*;
use fmi_import::{Instance, Library, LogLine, Status};
use std::ffi::CString;
use std::ptr;

/// The layer's status for the importer's.
pub(crate) fn status(s: Status) -> Fmi2Status {
    match s {
        Status::Ok => Fmi2Status::Ok,
        Status::Warning => Fmi2Status::Warning,
        Status::Discard => Fmi2Status::Discard,
        Status::Error => Fmi2Status::Error,
        Status::Fatal => Fmi2Status::Fatal,
        other => panic!("not an fmi2Status: {other:?}"),
    }
}

/// The fixtures' functions, as the importer sees a loaded library.
pub(crate) fn library() -> Library {
    // SAFETY: the table holds this binary's own exports of the layer.
    unsafe { Library::in_process(crate::tests::exported::fmi2_functions()) }
}

pub(crate) fn lag_guid() -> &'static str {
    guid::<Lag>()
}

pub(crate) fn gain_guid() -> &'static str {
    guid::<Gain>()
}

/// One instance and its log; `None` when fmi2Instantiate refused (its log is kept).
pub(crate) struct Fmu {
    inst: Option<Instance>,
    refused: Vec<LogLine>,
}

impl Fmu {
    pub(crate) fn try_new(guid: &str, resources: Option<&str>, logging_on: bool) -> Fmu {
        match library().instantiate("inst", guid, resources, logging_on) {
            Ok(inst) => Fmu {
                inst: Some(inst),
                refused: Vec::new(),
            },
            Err(fmi_import::Error::Instantiate { log, .. }) => Fmu {
                inst: None,
                refused: log,
            },
            Err(e) => panic!("fmi2Instantiate: {e}"),
        }
    }

    /// No instance at all: every call gets a NULL component.
    pub(crate) fn null() -> Fmu {
        Fmu {
            inst: None,
            refused: Vec::new(),
        }
    }

    pub(crate) fn new(guid: &str) -> Fmu {
        let f = Fmu::try_new(guid, None, true);
        assert!(!f.c().is_null(), "instantiate failed: {:?}", f.lines());
        f
    }

    pub(crate) fn lag() -> Fmu {
        Fmu::new(lag_guid())
    }

    /// A Lag instance in StepComplete at t = 0.
    pub(crate) fn lag_running() -> Fmu {
        let f = Fmu::lag();
        f.ok(f.setup(0.0, None));
        f.ok(f.enter_init());
        f.ok(f.exit_init());
        f
    }

    /// The component, NULL when there is none.
    pub(crate) fn c(&self) -> fmi2Component {
        self.inst
            .as_ref()
            .map_or(ptr::null_mut(), |i| i.component())
    }

    fn inst(&self) -> &Instance {
        self.inst.as_ref().expect("a live instance")
    }

    pub(crate) fn lines(&self) -> Vec<LogLine> {
        match &self.inst {
            Some(i) => i.log_lines(),
            None => self.refused.clone(),
        }
    }

    pub(crate) fn clear_log(&self) {
        if let Some(i) = &self.inst {
            i.take_log();
        }
    }

    pub(crate) fn logged(&self, needle: &str) -> bool {
        self.lines().iter().any(|l| l.message.contains(needle))
    }

    /// Asserts OK and shows the log otherwise.
    pub(crate) fn ok(&self, status: Fmi2Status) {
        assert_eq!(status, Fmi2Status::Ok, "log: {:#?}", self.lines());
    }

    pub(crate) fn setup(&self, start: f64, stop: Option<f64>) -> Fmi2Status {
        status(self.inst().setup_experiment(None, start, stop))
    }

    pub(crate) fn enter_init(&self) -> Fmi2Status {
        status(self.inst().enter_initialization_mode())
    }

    pub(crate) fn exit_init(&self) -> Fmi2Status {
        status(self.inst().exit_initialization_mode())
    }

    pub(crate) fn step(&self, t: f64, h: f64) -> Fmi2Status {
        status(self.inst().do_step(t, h, true))
    }

    pub(crate) fn get_real(&self, vr: u32) -> f64 {
        let mut v = f64::NAN;
        // SAFETY: a live component from fmi2Instantiate and pointers to locals of this frame.
        let status = unsafe { fmi2GetReal(self.c(), &vr, 1, &mut v) };
        self.ok(status);
        v
    }

    pub(crate) fn get_int(&self, vr: u32) -> i32 {
        let mut v = i32::MIN;
        // SAFETY: a live component from fmi2Instantiate and pointers to locals of this frame.
        let status = unsafe { fmi2GetInteger(self.c(), &vr, 1, &mut v) };
        self.ok(status);
        v
    }

    pub(crate) fn get_bool(&self, vr: u32) -> fmi2Boolean {
        let mut v = -1;
        // SAFETY: a live component from fmi2Instantiate and pointers to locals of this frame.
        let status = unsafe { fmi2GetBoolean(self.c(), &vr, 1, &mut v) };
        self.ok(status);
        v
    }

    pub(crate) fn get_string(&self, vr: u32) -> String {
        let mut p: fmi2String = ptr::null();
        // SAFETY: a live component from fmi2Instantiate and pointers to locals of this frame.
        let status = unsafe { fmi2GetString(self.c(), &vr, 1, &mut p) };
        self.ok(status);
        assert!(!p.is_null());
        // SAFETY: non-NULL, and the layer hands out NUL-terminated strings.
        unsafe { std::ffi::CStr::from_ptr(p) }
            .to_string_lossy()
            .into_owned()
    }

    pub(crate) fn set_reals(&self, vrs: &[u32], values: &[f64]) -> Fmi2Status {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: a live component from fmi2Instantiate and pointers to locals of this frame.
        unsafe { fmi2SetReal(self.c(), vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    pub(crate) fn set_real(&self, vr: u32, value: f64) -> Fmi2Status {
        self.set_reals(&[vr], &[value])
    }

    pub(crate) fn set_int(&self, vr: u32, value: i32) -> Fmi2Status {
        // SAFETY: a live component from fmi2Instantiate and pointers to locals of this frame.
        unsafe { fmi2SetInteger(self.c(), &vr, 1, &value) }
    }

    pub(crate) fn set_bool(&self, vr: u32, value: fmi2Boolean) -> Fmi2Status {
        // SAFETY: a live component from fmi2Instantiate and pointers to locals of this frame.
        unsafe { fmi2SetBoolean(self.c(), &vr, 1, &value) }
    }

    pub(crate) fn set_string(&self, vr: u32, value: &str) -> Fmi2Status {
        let value = CString::new(value).unwrap();
        let p = value.as_ptr();
        // SAFETY: a live component from fmi2Instantiate and pointers to locals of this frame.
        unsafe { fmi2SetString(self.c(), &vr, 1, &p) }
    }

    pub(crate) fn last_time(&self) -> f64 {
        let mut t = f64::NAN;
        // SAFETY: a live component from fmi2Instantiate and pointers to locals of this frame.
        let status = unsafe { fmi2GetRealStatus(self.c(), fmi2LastSuccessfulTime, &mut t) };
        self.ok(status);
        t
    }

    pub(crate) fn get_state(&self) -> fmi2FMUstate {
        let mut s: fmi2FMUstate = ptr::null_mut();
        // SAFETY: a live component from fmi2Instantiate and pointers to locals of this frame.
        self.ok(unsafe { fmi2GetFMUstate(self.c(), &mut s) });
        assert!(!s.is_null());
        s
    }

    pub(crate) fn set_state(&self, s: fmi2FMUstate) -> Fmi2Status {
        // SAFETY: a live component from fmi2Instantiate and pointers to locals of this frame.
        unsafe { fmi2SetFMUstate(self.c(), s) }
    }

    pub(crate) fn serialize(&self, s: fmi2FMUstate) -> Vec<u8> {
        let mut size = 0;
        // SAFETY: a live component from fmi2Instantiate and pointers to locals of this frame.
        self.ok(unsafe { fmi2SerializedFMUstateSize(self.c(), s, &mut size) });
        let mut bytes = vec![0u8; size];
        // SAFETY: a live component from fmi2Instantiate and pointers to locals of this frame.
        self.ok(unsafe {
            fmi2SerializeFMUstate(self.c(), s, bytes.as_mut_ptr().cast(), bytes.len())
        });
        bytes
    }

    pub(crate) fn deserialize(&self, bytes: &[u8]) -> (Fmi2Status, fmi2FMUstate) {
        let mut s: fmi2FMUstate = ptr::null_mut();
        let status =
            // SAFETY: a live component from fmi2Instantiate and pointers to locals of this frame.
            unsafe { fmi2DeSerializeFMUstate(self.c(), bytes.as_ptr().cast(), bytes.len(), &mut s) };
        (status, s)
    }

    /// Calls `call` with arguments a well-behaved master would pass (value references of
    /// the right type, the saved state `saved`, its serialized `bytes`). FreeInstance is the
    /// caller's business, since it ends the instance.
    pub(crate) fn invoke(&self, call: Call, saved: fmi2FMUstate, bytes: &[u8]) -> Fmi2Status {
        use crate::tests::fixture::vr;
        let c = self.c();
        // SAFETY: live component; every pointer below points into locals of this frame.
        unsafe {
            let mut real = 0.0;
            let mut int = 0;
            let mut boolean = 0;
            let mut string: fmi2String = ptr::null();
            match call {
                Call::SetDebugLogging => fmi2SetDebugLogging(c, fmi2True, 0, ptr::null()),
                Call::FreeInstance => panic!("FreeInstance is not invoked generically"),
                Call::SetupExperiment => {
                    fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0)
                }
                Call::EnterInitializationMode => fmi2EnterInitializationMode(c),
                Call::ExitInitializationMode => fmi2ExitInitializationMode(c),
                Call::Terminate => fmi2Terminate(c),
                Call::Reset => fmi2Reset(c),
                Call::GetReal => fmi2GetReal(c, &vr::U, 1, &mut real),
                Call::GetInteger => fmi2GetInteger(c, &vr::COUNT, 1, &mut int),
                Call::GetBoolean => fmi2GetBoolean(c, &vr::ENABLED, 1, &mut boolean),
                Call::GetString => fmi2GetString(c, &vr::LABEL, 1, &mut string),
                Call::SetReal => fmi2SetReal(c, &vr::U, 1, &1.0),
                Call::SetInteger => fmi2SetInteger(c, &vr::N_SUB, 1, &2),
                Call::SetBoolean => fmi2SetBoolean(c, &vr::ENABLED, 1, &fmi2True),
                Call::SetString => {
                    let s = c"text".as_ptr();
                    fmi2SetString(c, &vr::LABEL, 1, &s)
                }
                Call::GetFMUstate => {
                    let mut s = ptr::null_mut();
                    fmi2GetFMUstate(c, &mut s)
                }
                Call::SetFMUstate => fmi2SetFMUstate(c, saved),
                Call::FreeFMUstate => {
                    let mut s = saved;
                    fmi2FreeFMUstate(c, &mut s)
                }
                Call::SerializedFMUstateSize => {
                    let mut size = 0;
                    fmi2SerializedFMUstateSize(c, saved, &mut size)
                }
                Call::SerializeFMUstate => {
                    let mut out = vec![0u8; bytes.len()];
                    fmi2SerializeFMUstate(c, saved, out.as_mut_ptr().cast(), out.len())
                }
                Call::DeSerializeFMUstate => {
                    let mut s = ptr::null_mut();
                    fmi2DeSerializeFMUstate(c, bytes.as_ptr().cast(), bytes.len(), &mut s)
                }
                Call::GetDirectionalDerivative => fmi2GetDirectionalDerivative(
                    c,
                    ptr::null(),
                    0,
                    ptr::null(),
                    0,
                    ptr::null(),
                    ptr::null_mut(),
                ),
                Call::SetRealInputDerivatives => {
                    fmi2SetRealInputDerivatives(c, ptr::null(), 0, ptr::null(), ptr::null())
                }
                Call::GetRealOutputDerivatives => {
                    fmi2GetRealOutputDerivatives(c, ptr::null(), 0, ptr::null(), ptr::null_mut())
                }
                Call::DoStep => fmi2DoStep(c, 0.0, 0.01, fmi2True),
                Call::CancelStep => fmi2CancelStep(c),
                Call::GetStatus => fmi2GetStatus(c, fmi2DoStepStatus, &mut int),
                Call::GetRealStatus => fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &mut real),
                Call::GetIntegerStatus => fmi2GetIntegerStatus(c, fmi2DoStepStatus, &mut int),
                Call::GetBooleanStatus => fmi2GetBooleanStatus(c, fmi2Terminated, &mut boolean),
                Call::GetStringStatus => fmi2GetStringStatus(c, fmi2PendingStatus, &mut string),
            }
        }
    }

    /// fmi2FreeInstance, through the importer.
    pub(crate) fn free(&mut self) {
        self.inst = None;
    }
}
