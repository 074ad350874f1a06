//! The status a call ends with, in neither version's terms: the one both sides of the
//! boundary share, declared in `fmi-sys`. The faces turn it into `fmi2Status` and
//! `fmi3Status` at the C boundary; FMI 2.0's `fmi2Pending` has no use here, since every step
//! is synchronous.

pub use fmi_sys::Status;
