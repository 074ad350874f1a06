//! The status an FMU answered, as a Rust enum: the five values both FMI versions share
//! ([`fmi_sys::Status`], the exporter's own), and what only a foreign FMU can answer beyond
//! them; and `fmi2StatusKind`.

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

impl From<fmi_sys::Status> for Status {
    fn from(status: fmi_sys::Status) -> Status {
        match status {
            fmi_sys::Status::Ok => Status::Ok,
            fmi_sys::Status::Warning => Status::Warning,
            fmi_sys::Status::Discard => Status::Discard,
            fmi_sys::Status::Error => Status::Error,
            fmi_sys::Status::Fatal => Status::Fatal,
        }
    }
}

impl Status {
    /// Interprets a raw `fmi2Status`.
    pub fn from_raw(raw: ffi::fmi2Status) -> Status {
        match fmi_sys::Status::from_raw(raw) {
            Some(status) => status.into(),
            None if raw == ffi::fmi2Pending => Status::Pending,
            None => Status::Unknown(raw),
        }
    }

    /// Interprets a raw `fmi3Status`: the shared five, and no `Pending` (FMI 3.0 has none).
    #[inline]
    pub(crate) fn from_raw3(raw: fmi_sys::fmi3::fmi3Status) -> Status {
        fmi_sys::Status::from_raw(raw).map_or(Status::Unknown(raw), Status::from)
    }

    /// The status both versions share that this is; `None` for `Pending` and `Unknown`.
    pub fn shared(self) -> Option<fmi_sys::Status> {
        match self {
            Status::Ok => Some(fmi_sys::Status::Ok),
            Status::Warning => Some(fmi_sys::Status::Warning),
            Status::Discard => Some(fmi_sys::Status::Discard),
            Status::Error => Some(fmi_sys::Status::Error),
            Status::Fatal => Some(fmi_sys::Status::Fatal),
            Status::Pending | Status::Unknown(_) => None,
        }
    }

    /// The raw `fmi2Status` value.
    pub fn to_raw(self) -> ffi::fmi2Status {
        match self {
            Status::Pending => ffi::fmi2Pending,
            Status::Unknown(other) => other,
            shared => shared
                .shared()
                .map_or(ffi::fmi2Pending, fmi_sys::Status::raw),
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
        match (self, self.shared()) {
            (_, Some(status)) => write!(f, "fmi2{}", status.name()),
            (Status::Pending, _) => f.write_str("fmi2Pending"),
            (_, None) => write!(f, "invalid fmi2Status {}", self.to_raw()),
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
