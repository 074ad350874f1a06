//! In-process access to the exported C functions, with a global allocator that counts.
//!
//! A test binary's `#[global_allocator]` only sees the allocations of code linked into it, so
//! the FMUs are driven through the `extern "C"` functions of the rlib instead of a dlopened
//! shared library: the same code an importer calls, counted by the allocator below.
//!
//! Counts are per thread: the test harness allocates on its own threads (output capture, the
//! thread pool), and tests of one binary run in parallel, so a process-wide count would not be
//! deterministic.
#![allow(dead_code)]

use fmi_export::functions as f;
use fmi_export::types::{
    fmi2CallbackFunctions, fmi2CoSimulation, fmi2Component, fmi2False, fmi2True, Fmi2Status,
};
use fmi_import::ModelDescription;
use rehab_fmu::models::REGISTRY;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::ffi::{c_char, c_int, c_void, CStr, CString};

thread_local! {
    // `const` and without a destructor: reading them never allocates, even from inside the
    // allocator.
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
    static LIVE_BYTES: Cell<i64> = const { Cell::new(0) };
    static PEAK_BYTES: Cell<i64> = const { Cell::new(0) };
}

fn on_alloc(bytes: usize) {
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
    let _ = LIVE_BYTES.try_with(|c| {
        c.set(c.get() + bytes as i64);
        let _ = PEAK_BYTES.try_with(|p| p.set(p.get().max(c.get())));
    });
}

fn on_free(bytes: usize) {
    let _ = LIVE_BYTES.try_with(|c| c.set(c.get() - bytes as i64));
}

/// The system allocator, counting every allocation (a `realloc` counts as one) and the bytes
/// held, on the calling thread.
pub struct Counting;

// SAFETY: every call is forwarded unchanged to the system allocator; the counters only read
// the layout.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        on_alloc(layout.size());
        // SAFETY: forwarded contract.
        unsafe { System.alloc(layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        on_alloc(layout.size());
        // SAFETY: forwarded contract.
        unsafe { System.alloc_zeroed(layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        on_free(layout.size());
        on_alloc(new_size);
        // SAFETY: forwarded contract.
        unsafe { System.realloc(ptr, layout, new_size) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        on_free(layout.size());
        // SAFETY: forwarded contract.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// Allocations made on this thread so far.
pub fn allocations() -> u64 {
    ALLOCATIONS.with(Cell::get)
}

/// Heap bytes this thread holds (allocated minus freed).
pub fn live_bytes() -> i64 {
    LIVE_BYTES.with(Cell::get)
}

/// The most `live_bytes` reached since the last call (which resets it to the current value).
pub fn take_peak_bytes() -> i64 {
    let live = live_bytes();
    PEAK_BYTES.with(|p| p.replace(live))
}

/// What the logger saw. `#[repr(C)]` with the sink first: fmi-import's C logger (the variadic
/// function, which stable Rust cannot define) formats the message into a stack buffer and
/// calls the function in the first field of the environment with the finished text. The sink
/// below only counts, so the logging path allocates nothing on the importer's side and every
/// allocation counted is the FMU's own.
#[repr(C)]
pub struct Log {
    sink: unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char),
    pub lines: Cell<u64>,
    pub events: Cell<u64>,
    pub warnings: Cell<u64>,
    pub errors: Cell<u64>,
    /// the first bytes of the last message, for failure reports
    pub last: Cell<[u8; 160]>,
}

unsafe extern "C" fn count_line(
    env: *mut c_void,
    _instance: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: the environment is the `Log` the instance was created with, alive for as long
    // as the instance is; the strings are NULL or NUL-terminated.
    let log = unsafe { &*(env as *const Log) };
    log.lines.set(log.lines.get() + 1);
    if !category.is_null() && unsafe { CStr::from_ptr(category) } == c"logEvents" {
        log.events.set(log.events.get() + 1);
    }
    match status {
        1 => log.warnings.set(log.warnings.get() + 1),
        3 | 4 => log.errors.set(log.errors.get() + 1),
        _ => {}
    }
    if !message.is_null() {
        let bytes = unsafe { CStr::from_ptr(message) }.to_bytes();
        let mut last = [0u8; 160];
        let n = bytes.len().min(last.len());
        last[..n].copy_from_slice(&bytes[..n]);
        log.last.set(last);
    }
}

impl Log {
    pub fn last_message(&self) -> String {
        let last = self.last.get();
        let end = last.iter().position(|&b| b == 0).unwrap_or(last.len());
        String::from_utf8_lossy(&last[..end]).into_owned()
    }
}

/// One instance, created and driven through the exported functions.
pub struct Fmu {
    pub c: fmi2Component,
    pub md: ModelDescription,
    /// heap bytes fmi2Instantiate took and still holds, and the most it held during the call
    pub instantiate_bytes: i64,
    pub instantiate_peak: i64,
    // Boxed: the instance keeps pointers to both.
    pub log: Box<Log>,
    _callbacks: Box<fmi2CallbackFunctions>,
}

fn check(status: Fmi2Status, what: &str, log: &Log) {
    assert!(
        matches!(status, Fmi2Status::Ok | Fmi2Status::Warning),
        "{what} answered {status:?}: {}",
        log.last_message()
    );
}

impl Fmu {
    /// `identifier` is the modelIdentifier (`RehabController`, `Leg2Dof`).
    pub fn instantiate(identifier: &str, logging_on: bool) -> Fmu {
        let entry = REGISTRY
            .iter()
            .find(|e| e.identifier() == identifier)
            .unwrap_or_else(|| panic!("no model {identifier}"));
        let md = ModelDescription::parse(&entry.model_description().unwrap()).unwrap();
        let log = Box::new(Log {
            sink: count_line,
            lines: Cell::new(0),
            events: Cell::new(0),
            warnings: Cell::new(0),
            errors: Cell::new(0),
            last: Cell::new([0; 160]),
        });
        // fmi-import's callbacks give the C logger and calloc/free; the environment is ours.
        let theirs = fmi_import::LogSink::new().callbacks();
        // One declaration of the C struct serves both sides.
        let mut callbacks: Box<fmi2CallbackFunctions> = Box::new(theirs);
        callbacks.component_environment = (&*log as *const Log).cast_mut().cast();
        let name = CString::new(identifier).unwrap();
        let guid = CString::new(md.guid.clone()).unwrap();
        let before = live_bytes();
        take_peak_bytes();
        // SAFETY: valid NUL-terminated strings and a callback struct that outlives the instance.
        let c = unsafe {
            f::fmi2Instantiate(
                name.as_ptr(),
                fmi2CoSimulation,
                guid.as_ptr(),
                std::ptr::null(),
                &*callbacks,
                fmi2False,
                if logging_on { fmi2True } else { fmi2False },
                rehab_fmu::models::REGISTRY,
            )
        };
        let (instantiate_bytes, instantiate_peak) =
            (live_bytes() - before, take_peak_bytes() - before);
        assert!(!c.is_null(), "fmi2Instantiate: {}", log.last_message());
        Fmu {
            c,
            md,
            instantiate_bytes,
            instantiate_peak,
            log,
            _callbacks: callbacks,
        }
    }

    pub fn vr(&self, name: &str) -> u32 {
        self.md
            .vr(name)
            .unwrap_or_else(|| panic!("no variable {name}"))
            .0
    }

    pub fn vrs<const N: usize>(&self, names: [&str; N]) -> [u32; N] {
        names.map(|n| self.vr(n))
    }

    pub fn enable_log_categories(&self, categories: &[&CStr]) {
        let ptrs: Vec<*const c_char> = categories.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: a live instance and `ptrs.len()` valid strings.
        let s = unsafe { f::fmi2SetDebugLogging(self.c, fmi2True, ptrs.len(), ptrs.as_ptr()) };
        check(s, "fmi2SetDebugLogging", &self.log);
    }

    pub fn initialize(&self, start: f64, stop: Option<f64>) {
        // SAFETY: a live instance, in the order the standard prescribes.
        unsafe {
            let defined = if stop.is_some() { fmi2True } else { fmi2False };
            let s =
                f::fmi2SetupExperiment(self.c, fmi2False, 0.0, start, defined, stop.unwrap_or(0.0));
            check(s, "fmi2SetupExperiment", &self.log);
            check(
                f::fmi2EnterInitializationMode(self.c),
                "fmi2EnterInitializationMode",
                &self.log,
            );
            check(
                f::fmi2ExitInitializationMode(self.c),
                "fmi2ExitInitializationMode",
                &self.log,
            );
        }
    }

    pub fn set_real(&self, vr: &[u32], v: &[f64]) {
        assert_eq!(vr.len(), v.len());
        // SAFETY: live instance, arrays of equal length.
        let s = unsafe { f::fmi2SetReal(self.c, vr.as_ptr(), vr.len(), v.as_ptr()) };
        check(s, "fmi2SetReal", &self.log);
    }

    pub fn get_real(&self, vr: &[u32], v: &mut [f64]) {
        assert_eq!(vr.len(), v.len());
        // SAFETY: live instance, arrays of equal length.
        let s = unsafe { f::fmi2GetReal(self.c, vr.as_ptr(), vr.len(), v.as_mut_ptr()) };
        check(s, "fmi2GetReal", &self.log);
    }

    pub fn set_integer(&self, vr: &[u32], v: &[i32]) {
        assert_eq!(vr.len(), v.len());
        // SAFETY: live instance, arrays of equal length.
        let s = unsafe { f::fmi2SetInteger(self.c, vr.as_ptr(), vr.len(), v.as_ptr()) };
        check(s, "fmi2SetInteger", &self.log);
    }

    pub fn get_integer(&self, vr: &[u32], v: &mut [i32]) {
        assert_eq!(vr.len(), v.len());
        // SAFETY: live instance, arrays of equal length.
        let s = unsafe { f::fmi2GetInteger(self.c, vr.as_ptr(), vr.len(), v.as_mut_ptr()) };
        check(s, "fmi2GetInteger", &self.log);
    }

    pub fn set_boolean(&self, vr: &[u32], v: &[c_int]) {
        assert_eq!(vr.len(), v.len());
        // SAFETY: live instance, arrays of equal length.
        let s = unsafe { f::fmi2SetBoolean(self.c, vr.as_ptr(), vr.len(), v.as_ptr()) };
        check(s, "fmi2SetBoolean", &self.log);
    }

    pub fn get_boolean(&self, vr: &[u32], v: &mut [c_int]) {
        assert_eq!(vr.len(), v.len());
        // SAFETY: live instance, arrays of equal length.
        let s = unsafe { f::fmi2GetBoolean(self.c, vr.as_ptr(), vr.len(), v.as_mut_ptr()) };
        check(s, "fmi2GetBoolean", &self.log);
    }

    /// fmi2DoStep; the status, since a supervisor stop answers fmi2Warning.
    pub fn do_step(&self, t: f64, h: f64) -> Fmi2Status {
        // SAFETY: live instance.
        let s = unsafe { f::fmi2DoStep(self.c, t, h, fmi2True) };
        check(s, "fmi2DoStep", &self.log);
        s
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: the instance is live and freed exactly once.
        unsafe { f::fmi2FreeInstance(self.c) };
    }
}

/// Leg outputs that feed the controller, and the controller outputs that feed the leg (the
/// coupling of the interface contract).
pub const LEG_TO_CONTROLLER: [&str; 6] = ["q1", "q2", "dq1", "dq2", "Fh_x", "Fh_y"];
pub const CONTROLLER_TO_LEG: [&str; 6] = ["tau1", "tau2", "q_des1", "q_des2", "dq_des1", "dq_des2"];
