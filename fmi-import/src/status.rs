//! `fmi2Status` and `fmi2StatusKind` as Rust enums.

use std::ffi::c_int;
use std::fmt;

use crate::ffi;
use crate::Error;

/// The status an FMI function answered, or a log message carried.
///
/// FMUs are foreign code: a value outside the FMI 2.0 range is kept as
/// [`Status::Unknown`] instead of being mapped onto a neighbour, so a test can
/// see exactly what came back.
#[must_use = "an FMI call can fail; look at its status"]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Status {
    /// `fmi2OK`
    Ok,
    /// `fmi2Warning`
    Warning,
    /// `fmi2Discard`
    Discard,
    /// `fmi2Error`
    Error,
    /// `fmi2Fatal`
    Fatal,
    /// `fmi2Pending`
    Pending,
    /// A value that is not an `fmi2Status` at all.
    Unknown(c_int),
}

impl Status {
    /// Interprets a raw `fmi2Status`.
    pub fn from_raw(raw: ffi::fmi2Status) -> Status {
        match raw {
            ffi::fmi2OK => Status::Ok,
            ffi::fmi2Warning => Status::Warning,
            ffi::fmi2Discard => Status::Discard,
            ffi::fmi2Error => Status::Error,
            ffi::fmi2Fatal => Status::Fatal,
            ffi::fmi2Pending => Status::Pending,
            other => Status::Unknown(other),
        }
    }

    /// The raw `fmi2Status` value.
    pub fn to_raw(self) -> ffi::fmi2Status {
        match self {
            Status::Ok => ffi::fmi2OK,
            Status::Warning => ffi::fmi2Warning,
            Status::Discard => ffi::fmi2Discard,
            Status::Error => ffi::fmi2Error,
            Status::Fatal => ffi::fmi2Fatal,
            Status::Pending => ffi::fmi2Pending,
            Status::Unknown(other) => other,
        }
    }

    /// Whether the call did what was asked (`fmi2OK` or `fmi2Warning`).
    pub fn is_success(self) -> bool {
        matches!(self, Status::Ok | Status::Warning)
    }

    /// Turns anything but `fmi2OK` and `fmi2Warning` into
    /// [`Error::Status`], naming `function` so the error says which call it was.
    ///
    /// `fmi2Pending` counts as a failure: this importer gives the FMU no
    /// `stepFinished` callback, so an asynchronous step could never be awaited.
    pub fn check(self, function: &'static str) -> Result<Status, Error> {
        if self.is_success() {
            Ok(self)
        } else {
            Err(Error::Status {
                function,
                status: self,
            })
        }
    }
}

impl fmt::Display for Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Status::Ok => f.write_str("fmi2OK"),
            Status::Warning => f.write_str("fmi2Warning"),
            Status::Discard => f.write_str("fmi2Discard"),
            Status::Error => f.write_str("fmi2Error"),
            Status::Fatal => f.write_str("fmi2Fatal"),
            Status::Pending => f.write_str("fmi2Pending"),
            Status::Unknown(raw) => write!(f, "invalid fmi2Status {raw}"),
        }
    }
}

/// `fmi2StatusKind`: what `fmi2Get*Status` is asked about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum StatusKind {
    /// `fmi2DoStepStatus`, read with `fmi2GetStatus`.
    DoStepStatus,
    /// `fmi2PendingStatus`, read with `fmi2GetStringStatus`.
    PendingStatus,
    /// `fmi2LastSuccessfulTime`, read with `fmi2GetRealStatus`.
    LastSuccessfulTime,
    /// `fmi2Terminated`, read with `fmi2GetBooleanStatus`.
    Terminated,
}

impl StatusKind {
    /// The raw `fmi2StatusKind` value.
    pub fn to_raw(self) -> ffi::fmi2StatusKind {
        match self {
            StatusKind::DoStepStatus => 0,
            StatusKind::PendingStatus => 1,
            StatusKind::LastSuccessfulTime => 2,
            StatusKind::Terminated => 3,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn raw_values_round_trip() {
        for raw in -1..8 {
            assert_eq!(Status::from_raw(raw).to_raw(), raw);
        }
        assert_eq!(Status::from_raw(3), Status::Error);
        assert_eq!(Status::from_raw(9), Status::Unknown(9));
    }

    #[test]
    fn check_names_the_function() {
        assert_eq!(
            Status::Warning.check("fmi2DoStep").unwrap(),
            Status::Warning
        );
        let err = Status::Discard.check("fmi2DoStep").unwrap_err();
        assert_eq!(err.to_string(), "fmi2DoStep returned fmi2Discard");
        assert!(Status::Pending.check("fmi2DoStep").is_err());
    }
}
