//! The importer's logger, the instance name and the debug-logging settings, for both faces.
//!
//! Filtering rule: lines with status Error or Fatal always reach the logger, whatever the
//! debug-logging settings. The standards call the switch *debug* logging; an error message is
//! not a debug message, and without it a master that instantiated with `loggingOn = false`
//! (fmpy's default) would get a bare error status with no reason. Every other line is passed
//! only when its category (or `logAll`) is enabled.

use super::model::EventSink;
use super::status::Status;
use super::variables::LogCategory;
use std::cell::RefCell;
use std::ffi::{CStr, CString};
use std::fmt;
use std::rc::Rc;

/// Where the lines go: the importer's callback of one FMI version, which each face wraps.
pub(crate) trait LogSink {
    /// Passes one line on. Every string is NUL-terminated and alive for the whole call; the
    /// message is final text, never a format.
    fn emit(&self, instance_name: &CStr, status: Status, category: &CStr, message: &CStr);
}

pub(crate) struct Logger {
    name: CString,
    /// `None` when the importer gave no callback (FMI 3.0 allows that): nothing is told.
    sink: Option<Rc<dyn LogSink>>,
    /// Indexed like `LogCategory::ALL`.
    enabled: [bool; LogCategory::ALL.len()],
    /// The line being formatted, as the C string the callback receives, its memory reused.
    line: RefCell<String>,
}

/// Bytes reserved for a log line when a logger is made; every line the models log is far
/// shorter, so logging with events on allocates nothing either. A longer line grows it.
const LINE: usize = 512;

/// A clone has a line of its own, reserved as [`Logger::new`] reserves it.
impl Clone for Logger {
    fn clone(&self) -> Self {
        Logger {
            name: self.name.clone(),
            sink: self.sink.clone(),
            enabled: self.enabled,
            line: RefCell::new(String::with_capacity(LINE)),
        }
    }
}

/// `logAll`'s flag, which every call's trace reads. A category's flag is at its discriminant,
/// which is its place in `LogCategory::ALL` (the unit tests check that).
const ALL: usize = LogCategory::All as usize;

fn category_cstr(category: LogCategory) -> &'static CStr {
    match category {
        LogCategory::Events => c"logEvents",
        LogCategory::StatusWarning => c"logStatusWarning",
        LogCategory::StatusError => c"logStatusError",
        LogCategory::StatusFatal => c"logStatusFatal",
        LogCategory::All => c"logAll",
    }
}

/// A C string that can always be built: interior NULs would truncate the message in C, so
/// they are replaced rather than refused.
pub(crate) fn lossless_cstring(text: &str) -> CString {
    CString::new(text.replace('\0', "\u{FFFD}")).unwrap_or_default()
}

impl Logger {
    pub(crate) fn new(name: &str, sink: Option<Rc<dyn LogSink>>, logging_on: bool) -> Self {
        Logger {
            name: lossless_cstring(name),
            sink,
            enabled: [logging_on; LogCategory::ALL.len()],
            line: RefCell::new(String::with_capacity(LINE)),
        }
    }

    pub(crate) fn is_enabled(&self, category: LogCategory) -> bool {
        matches!(
            category,
            LogCategory::StatusError | LogCategory::StatusFatal
        ) || self.enabled[category as usize]
            || self.enabled[ALL]
    }

    /// SetDebugLogging, of either version: `categories` empty means all of them. All names are
    /// checked before any flag changes, so a refused call leaves the settings as they were.
    pub(crate) fn set_debug_logging(
        &mut self,
        on: bool,
        categories: &[&str],
    ) -> Result<(), String> {
        if categories.is_empty() {
            self.enabled = [on; LogCategory::ALL.len()];
            return Ok(());
        }
        let mut chosen = Vec::with_capacity(categories.len());
        for name in categories {
            match LogCategory::ALL.iter().find(|c| c.name() == *name) {
                Some(c) => chosen.push(*c),
                None => {
                    let known: Vec<&str> = LogCategory::ALL.iter().map(|c| c.name()).collect();
                    return Err(format!(
                        "unknown log category \"{name}\" (this FMU has {})",
                        known.join(", ")
                    ));
                }
            }
        }
        for c in chosen {
            self.enabled[c as usize] = on;
        }
        Ok(())
    }

    /// Passes the line to the importer if the filtering rule lets it through.
    pub(crate) fn line(&self, status: Status, category: LogCategory, message: &str) {
        if status >= Status::Error || self.is_enabled(category) {
            self.emit(status, category, format_args!("{message}"));
        }
    }

    pub(crate) fn error(&self, message: &str) {
        self.line(Status::Error, LogCategory::StatusError, message);
    }

    pub(crate) fn warning(&self, message: &str) {
        self.line(Status::Warning, LogCategory::StatusWarning, message);
    }

    pub(crate) fn fatal(&self, message: &str) {
        self.line(Status::Fatal, LogCategory::StatusFatal, message);
    }

    /// A call trace under `logAll`; formatted only when someone listens.
    #[inline]
    pub(crate) fn trace<D: fmt::Display>(&self, message: impl FnOnce() -> D) {
        if self.enabled[ALL] {
            self.emit(Status::Ok, LogCategory::All, format_args!("{}", message()));
        }
    }

    fn emit(&self, status: Status, category: LogCategory, message: fmt::Arguments<'_>) {
        let Some(sink) = &self.sink else {
            return;
        };
        // A callback that calls into the instance again (which no standard allows) finds the
        // line taken, and that line is formatted apart rather than refused.
        let (mut taken, mut apart) = (self.line.try_borrow_mut(), String::new());
        let line = taken.as_deref_mut().unwrap_or(&mut apart);
        line.clear();
        // Writing to a String cannot fail; a Display impl that errs leaves a partial line,
        // which is still worth passing on.
        let _ = fmt::Write::write_fmt(line, message);
        if line.contains('\0') {
            *line = line.replace('\0', "\u{FFFD}");
        }
        line.push('\0');
        // Exactly one NUL, at the end.
        let text = CStr::from_bytes_with_nul(line.as_bytes()).unwrap_or_default();
        sink.emit(&self.name, status, category_cstr(category), text);
    }
}

fn status_of(category: LogCategory) -> Status {
    match category {
        LogCategory::StatusWarning => Status::Warning,
        LogCategory::StatusError => Status::Error,
        LogCategory::StatusFatal => Status::Fatal,
        LogCategory::Events | LogCategory::All => Status::Ok,
    }
}

impl EventSink for Logger {
    fn enabled(&self, category: LogCategory) -> bool {
        self.is_enabled(category)
    }

    fn log(&mut self, category: LogCategory, message: fmt::Arguments<'_>) {
        if self.is_enabled(category) {
            self.emit(status_of(category), category, message);
        }
    }
}

#[cfg(test)]
#[path = "tests/unit/log.rs"]
mod tests;
