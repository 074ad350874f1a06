//! The C types of the FMI 2.0 API, from the one declaration both sides of the boundary share,
//! and the status by its FMI 2.0 name.
#![allow(non_camel_case_types)]

pub use fmi_sys::fmi2::{
    fmi2Boolean, fmi2Byte, fmi2CallbackFunctions, fmi2CallbackLogger, fmi2CoSimulation,
    fmi2Component, fmi2ComponentEnvironment, fmi2DoStepStatus, fmi2FMUstate, fmi2False,
    fmi2Integer, fmi2LastSuccessfulTime, fmi2ModelExchange, fmi2PendingStatus, fmi2Real,
    fmi2Status, fmi2String, fmi2Terminated, fmi2True, fmi2ValueReference,
};

/// `fmi2Status` as the layer answers it: the shared [`Status`](crate::status::Status), whose
/// C values are FMI 2.0's ([`raw`](crate::status::Status::raw)); `fmi2Pending`, the answer of
/// an asynchronous step, is never given, since every step is synchronous.
pub type Fmi2Status = crate::status::Status;
