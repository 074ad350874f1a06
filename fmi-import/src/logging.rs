//! The callbacks handed to `fmi2Instantiate`: a logger that records every
//! message, and `calloc`/`free` for the FMU's memory; the record ([`LogSink`]) is also
//! the one FMI 3.0's logger keeps (`fmi3/instance.rs`).

use std::ffi::{c_char, c_int, c_void};
use std::io::Write;
use std::sync::{Arc, Mutex, MutexGuard};

use crate::ffi;
use crate::loaded::c_str_to_string;
use crate::Status;

/// Set to anything but empty or `0` to echo every FMU log message to stderr.
pub const ECHO_ENV_VAR: &str = "FMI_IMPORT_LOG";

/// One message an FMU passed to the logger callback.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LogLine {
    /// The instance name the FMU reported (empty if it passed NULL).
    pub instance: String,
    /// The status the message was logged with.
    pub status: Status,
    /// The log category (empty if the FMU passed NULL).
    pub category: String,
    /// The message after `printf` formatting.
    pub message: String,
}

/// Where the logger callback of one instance records its messages.
///
/// Its address is the `componentEnvironment` of the callbacks it hands out,
/// so it must not move while an FMU may call them; [`LogSink::new`] therefore
/// boxes it.
#[derive(Debug)]
// The C logger reads `sink` through the environment pointer.
#[repr(C)]
pub struct LogSink {
    sink: SinkFn,
    lines: Arc<Mutex<Vec<LogLine>>>,
    echo: bool,
}

type SinkFn = unsafe extern "C" fn(
    env: *mut c_void,
    instance_name: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
);

extern "C" {
    /// The variadic logger, defined in C because stable Rust cannot define
    /// C-variadic functions.
    fn fmi_import_logger(
        env: ffi::fmi2ComponentEnvironment,
        instance_name: ffi::fmi2String,
        status: ffi::fmi2Status,
        category: ffi::fmi2String,
        message: ffi::fmi2String,
        ...
    );
}

impl LogSink {
    /// A sink that echoes to stderr if [`ECHO_ENV_VAR`] is set.
    pub fn new() -> Box<LogSink> {
        let echo = std::env::var_os(ECHO_ENV_VAR).is_some_and(|v| !v.is_empty() && v != "0");
        Box::new(LogSink {
            sink: log_sink,
            lines: Arc::default(),
            echo,
        })
    }

    /// The callbacks to pass to `fmi2Instantiate`, with this sink as the
    /// component environment.
    ///
    /// The struct holds a raw pointer to `self`: the sink must outlive every
    /// instance (and every direct logger call) that uses it.
    pub fn callbacks(&self) -> ffi::fmi2CallbackFunctions {
        ffi::fmi2CallbackFunctions {
            logger: Some(fmi_import_logger),
            allocate_memory: Some(allocate_memory),
            free_memory: Some(free_memory),
            step_finished: None,
            component_environment: self as *const LogSink as *mut c_void,
        }
    }

    /// A copy of every line recorded so far.
    pub fn lines(&self) -> Vec<LogLine> {
        self.lock().clone()
    }

    /// Removes and returns every line recorded so far.
    pub fn take(&self) -> Vec<LogLine> {
        std::mem::take(&mut *self.lock())
    }

    /// The shared record itself, for watching it from another thread.
    pub fn handle(&self) -> Arc<Mutex<Vec<LogLine>>> {
        Arc::clone(&self.lines)
    }

    // A panic while the lock was held cannot leave a Vec<LogLine> half-built,
    // and the logger runs inside foreign code where a panic must not happen.
    fn lock(&self) -> MutexGuard<'_, Vec<LogLine>> {
        self.lines
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
    }

    /// Keeps `line`, echoing it first if asked to; for both versions' loggers.
    pub(crate) fn record(&self, line: LogLine) {
        if self.echo {
            // Not eprintln!: it panics if stderr is gone, and a panic cannot
            // unwind out of the FMU's call into this callback.
            let _ = writeln!(
                std::io::stderr(),
                "[{}] {} {}: {}",
                line.status,
                line.instance,
                line.category,
                line.message
            );
        }
        self.lock().push(line);
    }
}

/// Copies a C string the FMU owns; NULL becomes empty.
///
/// # Safety
///
/// `ptr` is NULL or points to a NUL-terminated string.
unsafe fn lossy(ptr: *const c_char) -> String {
    // SAFETY: forwarded contract.
    unsafe { c_str_to_string(ptr) }.unwrap_or_default()
}

/// Called by the C logger with the already formatted message.
///
/// # Safety
///
/// `env` is a live `LogSink`; the strings are NULL or NUL-terminated.
unsafe extern "C" fn log_sink(
    env: *mut c_void,
    instance_name: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: the C logger only calls this through a non-null environment,
    // which the FMU must pass back exactly as it was given: a live LogSink.
    let sink = unsafe { &*(env as *const LogSink) };
    // SAFETY: the C side passes the FMU's strings (or its own buffer) through,
    // each NULL or NUL-terminated.
    let line = unsafe {
        LogLine {
            instance: lossy(instance_name),
            status: Status::from_raw(status),
            category: lossy(category),
            message: lossy(message),
        }
    };
    sink.record(line);
}

unsafe extern "C" fn allocate_memory(nobj: usize, size: usize) -> *mut c_void {
    // SAFETY: calloc has no preconditions; it checks nobj * size for overflow.
    unsafe { libc::calloc(nobj, size) }
}

unsafe extern "C" fn free_memory(obj: *mut c_void) {
    // SAFETY: the FMU only frees what allocate_memory (calloc) gave it, or NULL.
    unsafe { libc::free(obj) }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Calls the logger the way an FMU would, through the callback struct.
    macro_rules! log {
        ($sink:expr, $status:expr, $category:expr, $format:expr $(, $arg:expr)*) => {{
            let callbacks = $sink.callbacks();
            let logger = callbacks.logger.expect("logger is set");
            // SAFETY: the sink outlives the call, the strings are C literals and
            // the arguments match the format string.
            unsafe {
                logger(
                    callbacks.component_environment,
                    c"inst".as_ptr(),
                    $status,
                    $category,
                    $format $(, $arg)*
                )
            }
        }};
    }

    #[test]
    fn formats_printf_arguments() {
        let sink = LogSink::new();
        log!(
            sink,
            1,
            c"logStatusWarning".as_ptr(),
            c"%s %d %.2f %c%%".as_ptr(),
            c"hello".as_ptr(),
            -42 as c_int,
            1.5f64,
            b'x' as c_int
        );
        assert_eq!(
            sink.lines(),
            vec![LogLine {
                instance: "inst".into(),
                status: Status::Warning,
                category: "logStatusWarning".into(),
                message: "hello -42 1.50 x%".into(),
            }]
        );
    }

    #[test]
    fn long_messages_are_not_truncated() {
        let sink = LogSink::new();
        let long = "abcdefghij".repeat(1000);
        let long_c = std::ffi::CString::new(long.clone()).unwrap();
        log!(
            sink,
            0,
            c"cat".as_ptr(),
            c"[%s] %u".as_ptr(),
            long_c.as_ptr(),
            7 as std::ffi::c_uint
        );
        let lines = sink.take();
        assert_eq!(lines.len(), 1);
        assert_eq!(lines[0].message, format!("[{long}] 7"));
        assert!(sink.lines().is_empty(), "take() empties the record");
    }

    #[test]
    fn messages_around_the_stack_buffer_size_are_exact() {
        // The C side formats into 512 bytes first and falls back to the heap.
        for len in [510, 511, 512, 513] {
            let sink = LogSink::new();
            let text = std::ffi::CString::new("m".repeat(len)).unwrap();
            log!(sink, 0, c"cat".as_ptr(), c"%s".as_ptr(), text.as_ptr());
            assert_eq!(sink.lines()[0].message.len(), len);
        }
    }

    #[test]
    fn null_strings_and_odd_statuses_are_recorded() {
        let sink = LogSink::new();
        log!(sink, 17, std::ptr::null(), std::ptr::null());
        let line = &sink.lines()[0];
        assert_eq!(line.status, Status::Unknown(17));
        assert_eq!(line.category, "");
        assert_eq!(line.message, "");
    }

    #[test]
    fn invalid_utf8_is_replaced_not_dropped() {
        let sink = LogSink::new();
        log!(
            sink,
            0,
            c"cat".as_ptr(),
            c"%s".as_ptr(),
            c"caf\xe9".as_ptr()
        );
        assert_eq!(sink.lines()[0].message, "caf\u{fffd}");
    }

    #[test]
    fn memory_callbacks_zero_and_free() {
        let callbacks = LogSink::new().callbacks();
        let (alloc, free) = (
            callbacks.allocate_memory.unwrap(),
            callbacks.free_memory.unwrap(),
        );
        // SAFETY: the block is used within its 16 bytes and freed once.
        unsafe {
            let p = alloc(4, 4) as *mut u8;
            assert!(!p.is_null());
            assert!(std::slice::from_raw_parts(p, 16).iter().all(|&b| b == 0));
            free(p.cast());
            free(std::ptr::null_mut());
        }
    }
}
