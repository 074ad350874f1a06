//! The FMI 3.0 Co-Simulation layer: the same models, variable tables, value checks, FMU-state
//! bytes, logging categories and GUID (as `instantiationToken`) as the FMI 2.0 layer, behind
//! the FMI 3.0 C API and state machine.
//!
//! * the C types of the standard's headers, re-exported from `fmi-sys` (this module's
//!   `fmi3*` items, [`Functions`], [`FUNCTION_NAMES`]);
//! * [`export_fmi3!`](crate::export_fmi3) and the bodies of the functions it exports
//!   ([`functions`]), both from the one list of rows in `export.rs`;
//! * modelDescription.xml for FMI 3.0 ([`model_description`]).
//!
//! One binary exports both versions: the product crate invokes `export_fmi2!` and
//! `export_fmi3!` once each, and the two sets of C names do not overlap.

pub use fmi_sys::fmi3::*;

mod describe;
pub mod functions;
mod instance;
mod state_machine;
mod values;

#[cfg(test)]
pub(crate) mod tests;

pub use describe::model_description;
pub(crate) use instance::{AnyInstance, Instance};

/// `fmi3Status`, as this face answers: the core's [`Status`](crate::status::Status) at the C
/// boundary, passed out as its raw value ([`Fmi3Status::raw`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Fmi3Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

impl Fmi3Status {
    /// The C value (`fmi3OK` = 0 … `fmi3Fatal` = 4).
    pub const fn raw(self) -> fmi3Status {
        self as fmi3Status
    }
}

impl From<crate::status::Status> for Fmi3Status {
    fn from(status: crate::status::Status) -> Self {
        use crate::status::Status;
        match status {
            Status::Ok => Fmi3Status::Ok,
            Status::Warning => Fmi3Status::Warning,
            Status::Discard => Fmi3Status::Discard,
            Status::Error => Fmi3Status::Error,
            Status::Fatal => Fmi3Status::Fatal,
        }
    }
}
