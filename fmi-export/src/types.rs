//! The C types of the FMI 2.0 API, from the one declaration both sides of the boundary share,
//! and the status as a Rust enum for the layer's own use.
#![allow(non_camel_case_types)]

pub use fmi_sys::fmi2::{
    fmi2Boolean, fmi2Byte, fmi2CallbackFunctions, fmi2CallbackLogger, fmi2CoSimulation,
    fmi2Component, fmi2ComponentEnvironment, fmi2DoStepStatus, fmi2FMUstate, fmi2False,
    fmi2Integer, fmi2LastSuccessfulTime, fmi2ModelExchange, fmi2PendingStatus, fmi2Real,
    fmi2Status, fmi2String, fmi2Terminated, fmi2True, fmi2ValueReference,
};

/// `fmi2Status`, as the layer produces it. Only ever passed *out* of the FMU (return values,
/// the logger's status), as its raw value ([`Fmi2Status::raw`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Fmi2Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
    Pending = 5,
}

impl Fmi2Status {
    /// The C value (`fmi2OK` = 0 … `fmi2Pending` = 5).
    pub const fn raw(self) -> fmi2Status {
        self as fmi2Status
    }
}

impl From<crate::status::Status> for Fmi2Status {
    fn from(status: crate::status::Status) -> Self {
        use crate::status::Status;
        match status {
            Status::Ok => Fmi2Status::Ok,
            Status::Warning => Fmi2Status::Warning,
            Status::Discard => Fmi2Status::Discard,
            Status::Error => Fmi2Status::Error,
            Status::Fatal => Fmi2Status::Fatal,
        }
    }
}
