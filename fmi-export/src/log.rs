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

/// The importer's callback: FMI 2.0's variadic logger, FMI 3.0's plain one, or none (FMI 3.0
/// lets an importer pass NULL, and then nothing is told).
#[derive(Clone, Copy)]
enum Callback {
    Fmi2(fmi2CallbackLogger),
    Fmi3(fmi_sys::fmi3::fmi3LogMessageCallback),
    Silent,
}

#[derive(Clone)]
pub(crate) struct Logger {
    name: CString,
    callback: Callback,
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
            callback: Callback::Fmi2(callback),
            environment,
            enabled: [logging_on; LogCategory::ALL.len()],
        }
    }

    /// The logger of an FMI 3.0 instance: `fmi3LogMessageCallback`, which may be absent.
    pub(crate) fn new_fmi3(
        name: &str,
        callback: Option<fmi_sys::fmi3::fmi3LogMessageCallback>,
        environment: fmi2ComponentEnvironment,
        logging_on: bool,
    ) -> Self {
        Logger {
            name: lossless_cstring(name),
            callback: callback.map_or(Callback::Silent, Callback::Fmi3),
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
            self.emit(status, category, format_args!("{message}"));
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
    pub(crate) fn trace<D: fmt::Display>(&self, message: impl FnOnce() -> D) {
        if self.enabled[index(LogCategory::All)] {
            self.emit(
                Fmi2Status::Ok,
                LogCategory::All,
                format_args!("{}", message()),
            );
        }
    }

    fn emit(&self, status: Fmi2Status, category: LogCategory, message: fmt::Arguments<'_>) {
        if matches!(self.callback, Callback::Silent) {
            return;
        }
        let mut text = LineBuffer::new();
        // Writing to a LineBuffer cannot fail; a Display impl that errs leaves a partial line,
        // which is still worth passing on.
        let _ = fmt::Write::write_fmt(&mut text, message);
        let text = text.as_c_str();
        // SAFETY: the callback is the non-NULL logger the importer gave to fmi2Instantiate,
        // which must stay callable until fmi2FreeInstance. The message goes in as the
        // argument of a constant "%s" format, so a '%' in it is never interpreted; every
        // pointer passed points to a NUL-terminated string alive for the whole call.
        match self.callback {
            Callback::Fmi2(callback) => unsafe {
                callback(
                    self.environment,
                    self.name.as_ptr(),
                    status.raw(),
                    category_cstr(category).as_ptr(),
                    c"%s".as_ptr(),
                    text.as_ptr(),
                );
            },
            // SAFETY: as above; FMI 3.0's callback is not variadic and takes the text as is.
            // The status values 0 (OK) to 4 (Fatal) are the same in both versions.
            Callback::Fmi3(callback) => unsafe {
                callback(
                    self.environment,
                    status.raw(),
                    category_cstr(category).as_ptr(),
                    text.as_ptr(),
                );
            },
            Callback::Silent => {}
        }
    }
}

/// Bytes of a log line kept on the stack, the NUL included; every line the models log is far
/// shorter, so logging with events on allocates nothing either. Longer lines move to the heap
/// whole rather than being cut.
const STACK_LINE: usize = 512;

/// A log line being formatted, as the C string the callback receives: interior NULs become
/// U+FFFD, as in [`lossless_cstring`].
struct LineBuffer {
    stack: [u8; STACK_LINE],
    len: usize,
    heap: Option<Vec<u8>>,
}

impl LineBuffer {
    fn new() -> Self {
        LineBuffer {
            stack: [0; STACK_LINE],
            len: 0,
            heap: None,
        }
    }

    fn push(&mut self, bytes: &[u8]) {
        if let Some(heap) = &mut self.heap {
            heap.extend_from_slice(bytes);
        } else if self.len + bytes.len() < STACK_LINE {
            self.stack[self.len..self.len + bytes.len()].copy_from_slice(bytes);
            self.len += bytes.len();
        } else {
            let mut heap = Vec::with_capacity(2 * (self.len + bytes.len()) + 1);
            heap.extend_from_slice(&self.stack[..self.len]);
            heap.extend_from_slice(bytes);
            self.heap = Some(heap);
        }
    }

    fn as_c_str(&mut self) -> &CStr {
        self.push(&[0]);
        let bytes = match &self.heap {
            Some(heap) => &heap[..],
            None => &self.stack[..self.len],
        };
        // Exactly one NUL, at the end: `write_str` replaced every other.
        CStr::from_bytes_with_nul(bytes).unwrap_or_default()
    }
}

impl fmt::Write for LineBuffer {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        let mut parts = s.split('\0');
        if let Some(first) = parts.next() {
            self.push(first.as_bytes());
        }
        for part in parts {
            self.push("\u{FFFD}".as_bytes());
            self.push(part.as_bytes());
        }
        Ok(())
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
            self.emit(status_of(category), category, message);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(args: fmt::Arguments<'_>) -> Vec<u8> {
        let mut b = LineBuffer::new();
        fmt::Write::write_fmt(&mut b, args).unwrap();
        b.as_c_str().to_bytes_with_nul().to_vec()
    }

    #[test]
    fn a_line_is_the_lossless_c_string_of_its_text_at_any_length() {
        for len in [0, 1, 510, 511, 512, 513, 5000] {
            for text in ["m".repeat(len), format!("a\0{}\0", "b".repeat(len))] {
                let expected = lossless_cstring(&text);
                assert_eq!(
                    line(format_args!("{text}")),
                    expected.as_bytes_with_nul(),
                    "{len}"
                );
                // Pieces that cross the stack's end one at a time.
                assert_eq!(
                    line(format_args!(
                        "{}{}{}",
                        &text[..text.len() / 2],
                        "",
                        &text[text.len() / 2..]
                    )),
                    expected.as_bytes_with_nul(),
                    "{len}, in pieces"
                );
            }
        }
    }
}
