//! The importer's logger callback, the instance name and the debug-logging settings.
//!
//! Filtering rule: lines with status fmi2Error or fmi2Fatal always reach the logger, whatever
//! the debug-logging settings. FMI 2.0 calls the switch *debug* logging; an error message is
//! not a debug message, and without it a master that instantiated with `loggingOn = false`
//! (fmpy's default) would get a bare fmi2Error with no reason. Every other line is passed only
//! when its category (or `logAll`) is enabled.

use super::model::EventSink;
use super::types::{fmi2CallbackLogger, fmi2ComponentEnvironment, Fmi2Status};
use super::variables::LogCategory;
use std::ffi::{CStr, CString};
use std::fmt;

#[derive(Clone)]
pub(crate) struct Logger {
    name: CString,
    callback: fmi2CallbackLogger,
    environment: fmi2ComponentEnvironment,
    /// Indexed like `LogCategory::ALL`.
    enabled: [bool; LogCategory::ALL.len()],
}

fn index(category: LogCategory) -> usize {
    LogCategory::ALL
        .iter()
        .position(|c| *c == category)
        .unwrap_or(LogCategory::ALL.len() - 1)
}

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
    pub(crate) fn new(
        name: &str,
        callback: fmi2CallbackLogger,
        environment: fmi2ComponentEnvironment,
        logging_on: bool,
    ) -> Self {
        Logger {
            name: lossless_cstring(name),
            callback,
            environment,
            enabled: [logging_on; LogCategory::ALL.len()],
        }
    }

    pub(crate) fn is_enabled(&self, category: LogCategory) -> bool {
        matches!(
            category,
            LogCategory::StatusError | LogCategory::StatusFatal
        ) || self.enabled[index(category)]
            || self.enabled[index(LogCategory::All)]
    }

    /// fmi2SetDebugLogging: `categories` empty means all of them. All names are checked before
    /// any flag changes, so a refused call leaves the settings as they were.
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
            self.enabled[index(c)] = on;
        }
        Ok(())
    }

    /// Passes the line to the importer if the filtering rule lets it through.
    pub(crate) fn line(&self, status: Fmi2Status, category: LogCategory, message: &str) {
        if status >= Fmi2Status::Error || self.is_enabled(category) {
            self.emit(status, category, message);
        }
    }

    pub(crate) fn error(&self, message: &str) {
        self.line(Fmi2Status::Error, LogCategory::StatusError, message);
    }

    pub(crate) fn warning(&self, message: &str) {
        self.line(Fmi2Status::Warning, LogCategory::StatusWarning, message);
    }

    pub(crate) fn fatal(&self, message: &str) {
        self.line(Fmi2Status::Fatal, LogCategory::StatusFatal, message);
    }

    /// A call trace under `logAll`; formatted only when someone listens.
    pub(crate) fn trace(&self, message: impl FnOnce() -> String) {
        if self.enabled[index(LogCategory::All)] {
            self.emit(Fmi2Status::Ok, LogCategory::All, &message());
        }
    }

    fn emit(&self, status: Fmi2Status, category: LogCategory, message: &str) {
        let text = lossless_cstring(message);
        // SAFETY: the callback is the non-NULL logger the importer gave to fmi2Instantiate,
        // which must stay callable until fmi2FreeInstance. The message goes in as the
        // argument of a constant "%s" format, so a '%' in it is never interpreted; every
        // pointer passed points to a NUL-terminated string alive for the whole call.
        unsafe {
            (self.callback)(
                self.environment,
                self.name.as_ptr(),
                status,
                category_cstr(category).as_ptr(),
                c"%s".as_ptr(),
                text.as_ptr(),
            );
        }
    }
}

fn status_of(category: LogCategory) -> Fmi2Status {
    match category {
        LogCategory::StatusWarning => Fmi2Status::Warning,
        LogCategory::StatusError => Fmi2Status::Error,
        LogCategory::StatusFatal => Fmi2Status::Fatal,
        LogCategory::Events | LogCategory::All => Fmi2Status::Ok,
    }
}

impl EventSink for Logger {
    fn enabled(&self, category: LogCategory) -> bool {
        self.is_enabled(category)
    }

    fn log(&mut self, category: LogCategory, message: fmt::Arguments<'_>) {
        if self.is_enabled(category) {
            self.line(status_of(category), category, &message.to_string());
        }
    }
}
