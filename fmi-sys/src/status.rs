//! The status an FMI call ends with, in neither version's terms: `fmi2OK` … `fmi2Fatal` and
//! `fmi3OK` … `fmi3Fatal` are the same five values with the same meaning and the same
//! numbers, so the exporter's core decides in this type and each version names it at the C
//! boundary. What only one version has (FMI 2.0's `fmi2Pending`) stays with that version.

use std::ffi::c_int;

/// How a call went, from the importer's point of view; ordered by severity.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Status {
    /// `fmi2OK`, `fmi3OK`
    Ok,
    /// `fmi2Warning`, `fmi3Warning`
    Warning,
    /// `fmi2Discard`, `fmi3Discard`
    Discard,
    /// `fmi2Error`, `fmi3Error`
    Error,
    /// `fmi2Fatal`, `fmi3Fatal`
    Fatal,
}

impl Status {
    /// Every status, in the order of its C value.
    pub const ALL: [Status; 5] = [
        Status::Ok,
        Status::Warning,
        Status::Discard,
        Status::Error,
        Status::Fatal,
    ];

    /// The C value, the same in both versions (`fmi2OK` = `fmi3OK` = 0 … `Fatal` = 4).
    pub const fn raw(self) -> c_int {
        self as c_int
    }

    /// The status whose C value is `raw`, or `None` outside 0 … 4 (a value foreign code may
    /// still pass, which a caller keeps as the number it is).
    pub fn from_raw(raw: c_int) -> Option<Status> {
        Status::ALL.into_iter().find(|s| s.raw() == raw)
    }

    /// The name after the version prefix: `OK`, `Warning`, `Discard`, `Error`, `Fatal`
    /// (`fmi2` or `fmi3` in front makes the C name).
    pub const fn name(self) -> &'static str {
        match self {
            Status::Ok => "OK",
            Status::Warning => "Warning",
            Status::Discard => "Discard",
            Status::Error => "Error",
            Status::Fatal => "Fatal",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{fmi2, fmi3};

    #[test]
    fn the_values_are_both_headers_values() {
        let fmi2 = [
            fmi2::fmi2OK,
            fmi2::fmi2Warning,
            fmi2::fmi2Discard,
            fmi2::fmi2Error,
            fmi2::fmi2Fatal,
        ];
        let fmi3 = [
            fmi3::fmi3OK,
            fmi3::fmi3Warning,
            fmi3::fmi3Discard,
            fmi3::fmi3Error,
            fmi3::fmi3Fatal,
        ];
        for ((s, two), three) in Status::ALL.into_iter().zip(fmi2).zip(fmi3) {
            assert_eq!((s.raw(), s.raw()), (two, three), "{s:?}");
            assert_eq!(Status::from_raw(two), Some(s));
        }
        assert_eq!(Status::from_raw(fmi2::fmi2Pending), None);
        assert_eq!(Status::from_raw(-1), None);
        assert!(Status::Warning < Status::Discard, "ordered by severity");
    }
}
