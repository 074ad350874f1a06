//! The exported C functions driven in-process by the importer, with a global allocator that
//! counts.
//!
//! A test binary's `#[global_allocator]` only sees the allocations of code linked into it, so
//! the FMUs are driven through the `extern "C"` functions of the rlib instead of a dlopened
//! shared library: the same code an importer calls, counted by the allocator below.
//!
//! Counts are per thread: the test harness allocates on its own threads (output capture, the
//! thread pool), and tests of one binary run in parallel, so a process-wide count would not be
//! deterministic.
#![allow(dead_code)]

pub mod fmi3;

use fmi_import::ffi::{self, fmi2Component};
use fmi_import::{Instance, Library, ModelDescription, Status};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::ffi::{c_char, c_int, c_void, CStr};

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
    unsafe { (*(env as *const Log)).record(status, category, message) }
}

impl Log {
    /// A fresh record, with the FMI 2.0 sink (FMI 3.0's logger calls [`Log::record`] itself).
    pub fn new() -> Box<Log> {
        Box::new(Log {
            sink: count_line,
            lines: Cell::new(0),
            events: Cell::new(0),
            warnings: Cell::new(0),
            errors: Cell::new(0),
            last: Cell::new([0; 160]),
        })
    }

    /// Counts one line (its status is the same number in both versions) and keeps the start
    /// of its message, without allocating.
    ///
    /// # Safety
    ///
    /// `category` and `message` are NULL or NUL-terminated.
    pub unsafe fn record(&self, status: c_int, category: *const c_char, message: *const c_char) {
        self.lines.set(self.lines.get() + 1);
        // SAFETY: NULL is checked; NUL-terminated by the contract.
        if !category.is_null() && unsafe { CStr::from_ptr(category) } == c"logEvents" {
            self.events.set(self.events.get() + 1);
        }
        match status {
            1 => self.warnings.set(self.warnings.get() + 1),
            3 | 4 => self.errors.set(self.errors.get() + 1),
            _ => {}
        }
        if !message.is_null() {
            // SAFETY: as above.
            let bytes = unsafe { CStr::from_ptr(message) }.to_bytes();
            let mut last = [0u8; 160];
            let n = bytes.len().min(last.len());
            last[..n].copy_from_slice(&bytes[..n]);
            self.last.set(last);
        }
    }

    pub fn last_message(&self) -> String {
        let last = self.last.get();
        let end = last.iter().position(|&b| b == 0).unwrap_or(last.len());
        String::from_utf8_lossy(&last[..end]).into_owned()
    }
}

/// One instance, created and driven through the exported functions of this process with the
/// importer the other tests use ([`Library::in_process`]), logging to the counting [`Log`].
pub struct Fmu {
    pub inst: Instance,
    pub md: ModelDescription,
    /// heap bytes fmi2Instantiate took and still holds, and the most it held during the call
    /// (the importer's own few small records included)
    pub instantiate_bytes: i64,
    pub instantiate_peak: i64,
    // Boxed: the instance keeps a pointer to it.
    pub log: Box<Log>,
}

pub fn check(status: Status, what: &str, log: &Log) {
    assert!(
        matches!(status, Status::Ok | Status::Warning),
        "{what} answered {status:?}: {}",
        log.last_message()
    );
}

impl Fmu {
    /// `identifier` is the modelIdentifier (`RehabController`, `Leg2Dof`).
    pub fn instantiate(identifier: &str, logging_on: bool) -> Fmu {
        let entry =
            rehab_fmu::models::find(identifier).unwrap_or_else(|| panic!("no model {identifier}"));
        let md = ModelDescription::parse(&entry.model_description().unwrap()).unwrap();
        let log = Log::new();
        // SAFETY: the table is this crate's own exports, the FMI 2.0 functions of its models.
        let library = unsafe { Library::in_process(rehab_fmu::fmi2_functions()) };
        // fmi-import's callbacks give the C logger and calloc/free; the environment is ours.
        let mut callbacks = fmi_import::LogSink::new().callbacks();
        callbacks.component_environment = (&*log as *const Log).cast_mut().cast();
        let before = live_bytes();
        take_peak_bytes();
        // SAFETY: the C logger and calloc/free of fmi-import, and a Log boxed in the returned
        // Fmu, alive as long as the instance.
        let inst = unsafe {
            library.instantiate_with_callbacks(identifier, &md.guid, None, logging_on, callbacks)
        }
        .unwrap_or_else(|e| panic!("fmi2Instantiate: {e} {}", log.last_message()));
        let (instantiate_bytes, instantiate_peak) =
            (live_bytes() - before, take_peak_bytes() - before);
        Fmu {
            inst,
            md,
            instantiate_bytes,
            instantiate_peak,
            log,
        }
    }

    /// The raw component and function table, for calls the importer wraps with allocations
    /// (Booleans are converted through vectors there) or not at all.
    pub fn c(&self) -> fmi2Component {
        self.inst.component()
    }

    pub fn fx(&self) -> &ffi::Functions {
        self.inst.functions()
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
        let s = Status::from_raw(unsafe {
            (self.fx().set_debug_logging)(self.c(), ffi::fmi2True, ptrs.len(), ptrs.as_ptr())
        });
        check(s, "fmi2SetDebugLogging", &self.log);
    }

    pub fn initialize(&self, start: f64, stop: Option<f64>) {
        let s = self.inst.setup_experiment(None, start, stop);
        check(s, "fmi2SetupExperiment", &self.log);
        let s = self.inst.enter_initialization_mode();
        check(s, "fmi2EnterInitializationMode", &self.log);
        let s = self.inst.exit_initialization_mode();
        check(s, "fmi2ExitInitializationMode", &self.log);
    }

    pub fn set_real(&self, vr: &[u32], v: &[f64]) {
        check(self.inst.set_real(vr, v), "fmi2SetReal", &self.log);
    }

    pub fn get_real(&self, vr: &[u32], v: &mut [f64]) {
        check(self.inst.get_real(vr, v), "fmi2GetReal", &self.log);
    }

    pub fn set_integer(&self, vr: &[u32], v: &[i32]) {
        check(self.inst.set_integer(vr, v), "fmi2SetInteger", &self.log);
    }

    pub fn get_integer(&self, vr: &[u32], v: &mut [i32]) {
        check(self.inst.get_integer(vr, v), "fmi2GetInteger", &self.log);
    }

    pub fn set_boolean(&self, vr: &[u32], v: &[c_int]) {
        assert_eq!(vr.len(), v.len());
        // SAFETY: live instance, arrays of equal length.
        let s = Status::from_raw(unsafe {
            (self.fx().set_boolean)(self.c(), vr.as_ptr(), vr.len(), v.as_ptr())
        });
        check(s, "fmi2SetBoolean", &self.log);
    }

    pub fn get_boolean(&self, vr: &[u32], v: &mut [c_int]) {
        assert_eq!(vr.len(), v.len());
        // SAFETY: live instance, arrays of equal length.
        let s = Status::from_raw(unsafe {
            (self.fx().get_boolean)(self.c(), vr.as_ptr(), vr.len(), v.as_mut_ptr())
        });
        check(s, "fmi2GetBoolean", &self.log);
    }

    /// fmi2DoStep; the status, since a supervisor stop answers fmi2Warning.
    pub fn do_step(&self, t: f64, h: f64) -> Status {
        let s = self.inst.do_step(t, h, true);
        check(s, "fmi2DoStep", &self.log);
        s
    }
}

/// Leg outputs that feed the controller, and the controller outputs that feed the leg (the
/// coupling of the interface contract).
pub const LEG_TO_CONTROLLER: [&str; 6] = ["q1", "q2", "dq1", "dq2", "Fh_x", "Fh_y"];
pub const CONTROLLER_TO_LEG: [&str; 6] = ["tau1", "tau2", "q_des1", "q_des2", "dq_des1", "dq_des2"];
